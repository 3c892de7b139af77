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
}

}  // namespace
}  // namespace volray
