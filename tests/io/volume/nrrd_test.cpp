#include <gtest/gtest.h>
#include <zlib.h>

#include "core/error.hpp"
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

// A 4D NRRD (the layers of a 3D Slicer segmentation, vectors, time points): Debian's VTK 9.1
// vtkNrrdReader drops the fourth axis, so volray streams these voxels itself. A list axis
// first is components (interleaved, voxel by voxel); last, time points.
TEST(VolumeReader, FourDimensionalNrrdsReadEachComponentAndTimePoint) {
  test::TempDir dir;
  // Voxel n of component c holds 10 * n + c: 2 components of a 2 x 2 x 2 grid.
  std::string interleaved;
  for (int n = 0; n < 8; ++n)
    interleaved += shorts({std::int16_t(10 * n), std::int16_t(10 * n + 1)});
  const std::string header =
      "NRRD0004\ntype: short\ndimension: 4\nsizes: 2 2 2 2\nendian: little\n"
      "kinds: list domain domain domain\nspace: left-posterior-superior\n"
      "space directions: none (0.5,0,0) (0,2,0) (0,0,-3)\nspace origin: (1,2,3)\n";
  dir.write("c.nrrd", header + "encoding: raw\n\n" + interleaved);
  for (int c = 0; c < 2; ++c) {
    VolumeLoadOptions o;
    o.component = c;
    Volume v = readVolume(dir.file("c.nrrd"), o);
    EXPECT_EQ(v.dims, glm::ivec3(2, 2, 2));
    EXPECT_EQ(v.components, 2);
    EXPECT_EQ(v.at(1, 0, 0), 10 + c);
    EXPECT_EQ(v.at(1, 1, 1), 70 + c);
    EXPECT_EQ(v.spacing, glm::dvec3(0.5, 2, 3));
    EXPECT_EQ(v.direction[2], glm::dvec3(0, 0, -1));
    EXPECT_EQ(v.origin, glm::dvec3(1, 2, 3));
  }
  VolumeLoadOptions magnitude;
  magnitude.component = ComponentChoice::length();
  EXPECT_NEAR(readVolume(dir.file("c.nrrd"), magnitude).at(1, 0, 0), std::hypot(10.0, 11.0), 1e-4);
  // The same voxels attached as a gzip stream after the header (whose length zlib checks),
  // and big-endian.
  {
    std::string big = interleaved;
    for (std::size_t i = 0; i < big.size(); i += 2) std::swap(big[i], big[i + 1]);
    gzFile g = gzopen(dir.file("v.gz").c_str(), "wb");
    ASSERT_TRUE(g);
    ASSERT_EQ(gzwrite(g, big.data(), unsigned(big.size())), int(big.size()));
    ASSERT_EQ(gzclose(g), Z_OK);
    std::string h = header;
    h.replace(h.find("little"), 6, "big");
    dir.write("g.nrrd", h + "encoding: gzip\n\n" + dir.read("v.gz"));
    VolumeLoadOptions o;
    o.component = 1;
    EXPECT_EQ(readVolume(dir.file("g.nrrd"), o).at(1, 1, 1), 71);
    std::string gz = dir.read("v.gz");
    dir.write("cut.nrrd", h + "encoding: gzip\n\n" + gz.substr(0, gz.size() - 6));
    EXPECT_THROW(readVolume(dir.file("cut.nrrd"), o), Error);
  }
  // A time axis last: frame t is the t-th block.
  std::string frames;
  for (int t = 0; t < 3; ++t)
    for (int n = 0; n < 8; ++n) frames += shorts({std::int16_t(100 * t + n)});
  dir.write("t.nrrd",
            "NRRD0004\ntype: short\ndimension: 4\nsizes: 2 2 2 3\nendian: little\n"
            "kinds: domain domain domain time\nspacings: 1 1 1 nan\nencoding: raw\n\n" +
                frames);
  VolumeLoadOptions second;
  second.frame = 2;
  Volume t = readVolume(dir.file("t.nrrd"), second);
  EXPECT_EQ(t.frames, 3);
  EXPECT_EQ(t.at(1, 1, 1), 207);
  // Refused by name: a time point past the end, a cut file, a non-spatial axis between.
  second.frame = 3;
  EXPECT_THROW(readVolume(dir.file("t.nrrd"), second), Error);
  dir.write("short.nrrd", header + "encoding: raw\n\n" + interleaved.substr(0, 20));
  try {
    readVolume(dir.file("short.nrrd"));
    ADD_FAILURE() << "a cut 4D NRRD was read";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
  }
  dir.write("mid.nrrd",
            "NRRD0004\ntype: short\ndimension: 4\nsizes: 2 2 2 2\nendian: little\n"
            "kinds: domain list domain domain\nencoding: raw\n\n" +
                interleaved);
  try {
    readVolume(dir.file("mid.nrrd"));
    ADD_FAILURE() << "a list axis in the middle was read";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("first or last"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace volray
