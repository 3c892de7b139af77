#include "core/volume.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "support/phantoms.hpp"

namespace volray {
namespace {

TEST(Volume, IndexAndWorldAreInverse) {
  Volume v;
  v.dims = {4, 5, 6};
  v.spacing = {0.5, 2, 3};
  v.origin = {10, -5, 1};
  // 90 degrees about z: i runs along +y, j along -x.
  v.direction = glm::dmat3(glm::dvec3(0, 1, 0), glm::dvec3(-1, 0, 0), glm::dvec3(0, 0, 1));
  glm::dvec3 p = v.worldFromIndex({1, 2, 3});
  EXPECT_NEAR(p.x, 10 - 4, 1e-12);
  EXPECT_NEAR(p.y, -5 + 0.5, 1e-12);
  EXPECT_NEAR(p.z, 1 + 9, 1e-12);
  glm::dvec3 ijk = v.indexFromWorld(p);
  EXPECT_NEAR(ijk.x, 1, 1e-12);
  EXPECT_NEAR(ijk.y, 2, 1e-12);
  EXPECT_NEAR(ijk.z, 3, 1e-12);
  Box b = v.bounds();  // spans first to last voxel centre
  EXPECT_NEAR(b.lo.x, 10 - 8, 1e-12);
  EXPECT_NEAR(b.hi.y, -5 + 1.5, 1e-12);
  EXPECT_NEAR(b.hi.z, 1 + 15, 1e-12);
}

TEST(Volume, FinalizeRejectsBadVolumesByName) {
  Volume v = test::constantCube(3, 1.0, 2.0);
  v.values[13] = NAN;
  try {
    v.finalize("x.vti");
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(),
                 "x.vti: voxel (1, 1, 1) is nan; NaN and infinite values are not supported");
  }
  Volume z;
  z.dims = {0, 3, 3};
  EXPECT_THROW(z.finalize("z"), Error);
  Volume s = test::constantCube(2, 1.0, 0);
  s.spacing.y = 0;
  EXPECT_THROW(s.finalize("s"), Error);
}

TEST(Volume, RangeHistogramAndIntegers) {
  Volume v = test::makeVolume({10, 1, 1}, glm::dvec3(1), glm::dvec3(0),
                              [](const glm::dvec3& p) { return p.x; });
  EXPECT_EQ(v.minValue, 0);
  EXPECT_EQ(v.maxValue, 9);
  EXPECT_TRUE(v.integerValued());
  Histogram h = v.histogram(10);
  for (auto c : h.counts) EXPECT_EQ(c, 1u);
  EXPECT_NEAR(h.percentile(0.5), 4.5, 1e-9);
  v.values[3] = 3.5f;
  EXPECT_FALSE(v.integerValued());
}

}  // namespace
}  // namespace volray
