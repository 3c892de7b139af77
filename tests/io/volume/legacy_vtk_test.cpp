#include <gtest/gtest.h>

#include "support/volume_files.hpp"

namespace volray {
namespace {

using namespace volray::test;

TEST(VolumeReader, LegacyVtkRoundTripAndAComponentOfAnAsciiFile) {
  test::TempDir dir;
  Volume v = ctLike();
  writeVolume(dir.file("v.vtk"), v);
  Volume r = readVolume(dir.file("v.vtk"));
  expectSameVoxels(v, r);
  EXPECT_EQ(r.origin, v.origin);
  // Two components per voxel, written by hand; --component picks one.
  dir.write("two.vtk",
            "# vtk DataFile Version 3.0\ntwo components\nASCII\nDATASET STRUCTURED_POINTS\n"
            "DIMENSIONS 2 1 1\nORIGIN 0 0 0\nSPACING 1 1 1\nPOINT_DATA 2\n"
            "SCALARS v float 2\nLOOKUP_TABLE default\n1 10 2 20\n");
  VolumeLoadOptions second;
  second.component = 1;
  EXPECT_EQ(readVolume(dir.file("two.vtk")).at(1, 0, 0), 2);
  EXPECT_EQ(readVolume(dir.file("two.vtk"), second).at(1, 0, 0), 20);
  second.component = 2;
  EXPECT_THROW(readVolume(dir.file("two.vtk"), second), Error);
  // Not chosen: component 0, and a warning that names the count; the magnitude on request.
  Volume plain = readVolume(dir.file("two.vtk"));
  EXPECT_EQ(plain.components, 2);
  ASSERT_EQ(plain.warnings.size(), 1u);
  EXPECT_EQ(plain.warnings[0],
            "2 components per voxel: rendering component 0 (--component N picks another, "
            "--component magnitude their length)");
  dir.write("vectors.vtk",
            "# vtk DataFile Version 3.0\nvectors\nASCII\nDATASET STRUCTURED_POINTS\n"
            "DIMENSIONS 2 1 1\nORIGIN 0 0 0\nSPACING 1 1 1\nPOINT_DATA 2\n"
            "SCALARS v float 3\nLOOKUP_TABLE default\n3 4 0 1 2 2\n");
  VolumeLoadOptions magnitude;
  magnitude.component = ComponentChoice::length();
  Volume length = readVolume(dir.file("vectors.vtk"), magnitude);
  EXPECT_FLOAT_EQ(length.at(0, 0, 0), 5);
  EXPECT_FLOAT_EQ(length.at(1, 0, 0), 3);
  EXPECT_EQ(length.componentShown, -1);
  EXPECT_TRUE(length.warnings.empty());
}

}  // namespace
}  // namespace volray
