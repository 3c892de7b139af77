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

// CONTRACT §11: NaN and infinite voxels are counted, masked and replaced by the smallest
// finite value; the range and the histogram are over the finite voxels.
TEST(Volume, FinalizeMasksNonFiniteVoxelsAndCountsThem) {
  Volume v = test::makeVolume({3, 3, 3}, glm::dvec3(1.0), glm::dvec3(0.0), [](const glm::dvec3& p) {
    return p.x + 10 * p.y + 100 * p.z;
  });  // 0 .. 222
  std::vector<float>& values = v.editValues();
  values[13] = NAN;       // (1, 1, 1)
  values[26] = INFINITY;  // (2, 2, 2): would be the maximum
  values[0] = -INFINITY;  // (0, 0, 0): would be the minimum
  values[1] = NAN;        // (1, 0, 0)
  v.finalize("x.vti");
  EXPECT_EQ(v.nanCount, 2u);
  EXPECT_EQ(v.positiveInfCount, 1u);
  EXPECT_EQ(v.negativeInfCount, 1u);
  ASSERT_TRUE(v.masked());
  EXPECT_FALSE(v.finiteAt(1, 1, 1));
  EXPECT_FALSE(v.finiteAt(2, 2, 2));
  EXPECT_TRUE(v.finiteAt(2, 1, 1));
  EXPECT_EQ(v.minValue, 2.0f);    // (2, 0, 0)
  EXPECT_EQ(v.maxValue, 221.0f);  // (1, 2, 2)
  for (std::size_t n = 0; n < v.storedCount(); ++n) EXPECT_TRUE(std::isfinite(v.value(n)));
  EXPECT_EQ(v.value(13), 2.0f);  // the stand-in: the smallest finite value
  std::uint64_t counted = 0;
  for (auto c : v.histogram(8).counts) counted += c;
  EXPECT_EQ(counted, 23u);  // 27 voxels, 4 not finite
  ASSERT_EQ(v.warnings.size(), 1u);
  EXPECT_EQ(v.warnings[0],
            "4 of 27 voxels are not finite (2 NaN, 1 +inf, 1 -inf): rendered as empty; the value "
            "range and histogram are over the finite ones");
  v.finalize("again");  // a second finalize keeps the mask and says nothing new
  EXPECT_FALSE(v.finiteAt(1, 1, 1));
  EXPECT_EQ(v.warnings.size(), 1u);
  EXPECT_EQ(v.minValue, 2.0f);
  // A volume with no finite voxel is refused.
  Volume none = test::constantCube(2, 1.0, 0);
  for (float& x : none.editValues()) x = NAN;
  try {
    none.finalize("n.vti");
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "n.vti: no voxel is finite (8 NaN, 0 +inf, 0 -inf)");
  }
  EXPECT_FALSE(test::constantCube(2, 1.0, 0).masked());  // no mask when every voxel is finite
}

TEST(Volume, FinalizeRejectsBadVolumesByName) {
  Volume o = test::constantCube(2, 1.0, 0);
  o.origin.y = NAN;
  try {
    o.finalize("o.vti");
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "o.vti: origin or direction holds a number that is not finite");
  }
  Volume d = test::constantCube(2, 1.0, 0);
  d.direction[1].z = INFINITY;
  EXPECT_THROW(d.finalize("d"), Error);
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
  v.editValues()[3] = 3.5f;
  EXPECT_FALSE(v.integerValued());
}

// Integer values within 65536 steps are held as 16-bit codes (value = codeOrigin + code),
// exactly; anything else stays floats. editValues() gives floats back to change.
TEST(Volume, IntegerValuesAreHeldAsExactCodes) {
  Volume ct = test::makeVolume({4, 3, 2}, glm::dvec3(1), glm::dvec3(0), [](const glm::dvec3& p) {
    return -1024 + 1000 * p.x + 7 * p.y - 3 * p.z;
  });  // -1027 .. 1990
  ASSERT_TRUE(ct.compact());
  EXPECT_TRUE(ct.values.empty());
  EXPECT_EQ(ct.codes.size(), 24u);
  EXPECT_EQ(ct.minValue, -1027.0f);
  EXPECT_EQ(ct.maxValue, 1990.0f);
  EXPECT_EQ(ct.at(0, 0, 0), -1024.0f);
  EXPECT_EQ(ct.at(3, 2, 1), -1024.0f + 3000 + 14 - 3);
  EXPECT_EQ(ct.at(1, 1, 1), -1024.0f + 1000 + 7 - 3);
  std::vector<float>& edit = ct.editValues();
  EXPECT_FALSE(ct.compact());
  ASSERT_EQ(edit.size(), 24u);
  EXPECT_EQ(edit[1], -24.0f);  // voxel (1, 0, 0)
  edit[1] = 0.25f;             // not an integer: floats from now on
  ct.finalize("edited");
  EXPECT_FALSE(ct.compact());
  EXPECT_EQ(ct.at(1, 0, 0), 0.25f);
  // 65536 steps and more, or integers past 2^24, stay floats.
  auto wide = test::makeVolume({2, 1, 1}, glm::dvec3(1), glm::dvec3(0),
                               [](const glm::dvec3& p) { return 65536 * p.x; });
  EXPECT_FALSE(wide.compact());
  EXPECT_EQ(wide.at(1, 0, 0), 65536.0f);
  auto narrow = test::makeVolume({2, 1, 1}, glm::dvec3(1), glm::dvec3(0),
                                 [](const glm::dvec3& p) { return 65535 * p.x - 7; });
  EXPECT_TRUE(narrow.compact());
  EXPECT_EQ(narrow.at(1, 0, 0), 65528.0f);
  auto far = test::makeVolume({2, 1, 1}, glm::dvec3(1), glm::dvec3(0),
                              [](const glm::dvec3& p) { return 33554432 + 2 * p.x; });
  EXPECT_FALSE(far.compact());
  // A masked integer volume is held as codes too, its mask kept.
  Volume masked = test::constantCube(3, 1.0, 5);
  masked.editValues()[4] = NAN;
  masked.finalize("masked");
  EXPECT_TRUE(masked.compact());
  EXPECT_FALSE(masked.finiteAt(1, 1, 0));
  EXPECT_EQ(masked.minValue, 5.0f);
  EXPECT_EQ(masked.histogram(4).counts[0], 26u);
}

}  // namespace
}  // namespace volray
