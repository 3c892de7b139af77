#include <gtest/gtest.h>

#include "support/volume_files.hpp"

namespace volray {
namespace {

using namespace volray::test;

TEST(VolumeReader, MetaImageRoundTripOfVoxelsAndSpacing) {
  test::TempDir dir;
  Volume v = ctLike();
  writeVolume(dir.file("v.mhd"), v);
  expectSameVoxels(v, readVolume(dir.file("v.mhd")));
}

TEST(VolumeReader, MetaImageHeaderOrientationIsApplied) {
  test::TempDir dir;
  dir.write("h.mha", mhaHeader("2 2 2", "LOCAL") + shorts({-1000, 0, 10, 20, 30, 40, 50, 3000}));
  Volume r = readVolume(dir.file("h.mha"));
  EXPECT_EQ(r.dims, glm::ivec3(2, 2, 2));
  EXPECT_EQ(r.at(1, 1, 1), 3000);
  EXPECT_EQ(r.at(1, 0, 0), 0);
  EXPECT_EQ(r.direction[0], glm::dvec3(0, 1, 0));  // the i axis: the first three numbers
  EXPECT_EQ(r.direction[1], glm::dvec3(-1, 0, 0));
  EXPECT_EQ(r.origin, glm::dvec3(1, 2, 3));
  EXPECT_EQ(r.spacing, glm::dvec3(0.5, 0.5, 2));
}

}  // namespace
}  // namespace volray
