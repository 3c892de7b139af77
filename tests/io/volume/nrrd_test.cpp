#include <gtest/gtest.h>

#include "support/volume_files.hpp"

namespace volray {
namespace {

using namespace volray::test;

// A 2 x 2 x 2 NRRD (vtkNrrdReader takes a first axis this small for vector components)
// with a negative space direction (whose sign vtkNrrdReader drops).
TEST(VolumeReader, NrrdKeepsItsGridAndTheSignOfItsDirections) {
  test::TempDir dir;
  dir.write("s.nrrd",
            nrrd("2 2 2",
                 "space: left-posterior-superior\nspace directions: (-0.5,0,0) (0,2,0) (0,0,3)\n"
                 "space origin: (10,20,30)\n") +
                shorts({0, 1, 2, 3, 4, 5, 6, 7}));
  Volume v = readVolume(dir.file("s.nrrd"));
  EXPECT_EQ(v.dims, glm::ivec3(2, 2, 2));
  EXPECT_EQ(v.at(1, 0, 0), 1);
  EXPECT_EQ(v.at(0, 1, 0), 2);
  EXPECT_EQ(v.at(1, 1, 1), 7);
  EXPECT_EQ(v.spacing, glm::dvec3(0.5, 2, 3));
  EXPECT_EQ(v.direction[0], glm::dvec3(-1, 0, 0));
  EXPECT_EQ(v.origin, glm::dvec3(10, 20, 30));
  EXPECT_EQ(v.anatomicalAxes(), "i: L->R, j: A->P, k: I->S");
  // RAS space is converted to LPS; a detached header finds its data file.
  dir.write("d.raw", shorts({0, 1, 2, 3, 4, 5, 6, 7}));
  dir.write("d.nhdr",
            nrrd("2 2 2",
                 "space: right-anterior-superior\nspace directions: (1,0,0) (0,1,0) (0,0,1)\n"
                 "space origin: (1,2,3)\ndata file: d.raw\n"));
  Volume d = readVolume(dir.file("d.nhdr"));
  EXPECT_EQ(d.direction[0], glm::dvec3(-1, 0, 0));
  EXPECT_EQ(d.direction[1], glm::dvec3(0, -1, 0));
  EXPECT_EQ(d.origin, glm::dvec3(-1, -2, 3));
  EXPECT_EQ(d.at(1, 1, 1), 7);
}

}  // namespace
}  // namespace volray
