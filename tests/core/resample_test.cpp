#include "core/resample.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "support/phantoms.hpp"

namespace volray {
namespace {

// A field linear in k over 3 x 2 x 101 voxels of 0.5 mm, resampled along k to 41 voxels:
// the box is the same (spacing 0.5 * 100 / 40 = 1.25 mm), and away from the ends, where
// taps clamp, a box filter of a linear field is the field at the new voxel's centre.
TEST(Resample, ALinearFieldKeepsItsValuesAndItsBox) {
  Volume v = test::makeVolume({3, 2, 101}, glm::dvec3(0.5), glm::dvec3(1, 2, 3),
                              [](const glm::dvec3& p) { return 7 * p.x - 2 * (p.z - 3) + 0.25; });
  Volume w = resampled(v, {3, 2, 41});
  EXPECT_EQ(w.dims, glm::ivec3(3, 2, 41));
  EXPECT_DOUBLE_EQ(w.spacing.z, 1.25);
  EXPECT_DOUBLE_EQ(w.spacing.x, 0.5);
  EXPECT_EQ(w.origin, v.origin);
  EXPECT_EQ(w.bounds().hi, v.bounds().hi);
  for (int k = 1; k < 40; ++k)
    for (int i = 0; i < 3; ++i)
      EXPECT_NEAR(w.at(i, 1, k), 7 * (1 + 0.5 * i) - 2 * 1.25 * k + 0.25, 1e-4) << i << " " << k;
  // The first: taps at -5/6 (clamped to 0), 0 and 5/6 old voxels, where f falls 1 a voxel.
  EXPECT_NEAR(w.at(2, 0, 0), v.at(2, 0, 0) - 5.0 / 18, 1e-5);
  // No aliasing: a field alternating voxel by voxel averages out (taps spread over the
  // new voxel's width, not one point of it).
  Volume stripes = test::makeVolume({2, 2, 101}, glm::dvec3(1), glm::dvec3(0),
                                    [](const glm::dvec3& p) { return int(p.z) % 2 ? 100 : 0; });
  Volume smooth = resampled(stripes, {2, 2, 26});  // 4 old voxels each
  for (int k = 1; k < 25; ++k) EXPECT_NEAR(smooth.at(0, 0, k), 50, 1e-3) << k;
  EXPECT_THROW(resampled(v, {3, 2, 102}), Error);
  EXPECT_THROW(resampled(v, {3, 2, 1}), Error);
  EXPECT_EQ(dimsWithin(v, 64), glm::ivec3(3, 2, 64));
}

// A masked voxel masks every new voxel one of whose taps touches it, and no other.
TEST(Resample, MaskedVoxelsMaskWhatTouchesThem) {
  Volume v = test::constantCube(9, 1.0, 3);
  v.editValues()[(std::size_t(4) * 9 + 4) * 9 + 4] = NAN;  // the centre
  v.finalize("masked");
  Volume w = resampled(v, {9, 9, 5});  // two old voxels each along k: taps at 2k +- 0.5
  ASSERT_TRUE(w.masked());
  EXPECT_FALSE(w.finiteAt(4, 4, 2));  // taps at 3.5 and 4.5 touch voxel 4
  EXPECT_TRUE(w.finiteAt(4, 4, 1));   // taps at 1.5 and 2.5: voxels 1 to 3
  EXPECT_TRUE(w.finiteAt(3, 4, 2));
  EXPECT_EQ(w.minValue, 3.0f);
  EXPECT_EQ(w.maxValue, 3.0f);
}

}  // namespace
}  // namespace volray
