#include "io/volume_reader.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>

#include "core/error.hpp"
#include "support/phantoms.hpp"
#include "support/temp_dir.hpp"

namespace volray {
namespace {

// int16 values over the CT range, different in every voxel.
Volume ctLike() {
  Volume v = test::makeVolume(
      {5, 4, 3}, {0.5, 0.75, 2.0}, {10, -20, 30},
      [](const glm::dvec3& p) { return std::round(-1024 + 37 * p.x + 11 * p.y + 3 * p.z); },
      ScalarType::i16);
  return v;
}

void expectSameVoxels(const Volume& a, const Volume& b) {
  ASSERT_EQ(a.dims, b.dims);
  ASSERT_EQ(a.values.size(), b.values.size());
  for (std::size_t k = 0; k < a.values.size(); ++k) ASSERT_EQ(a.values[k], b.values[k]) << k;
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(a.spacing[c], b.spacing[c], 1e-6);
}

std::string errorOf(const std::string& path) {
  try {
    readVolume(path);
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(VolumeReader, VtiRoundTripKeepsEverything) {
  test::TempDir dir;
  Volume v = ctLike();
  v.direction = glm::dmat3(glm::dvec3(0, 1, 0), glm::dvec3(-1, 0, 0), glm::dvec3(0, 0, 1));
  writeVolume(dir.file("v.vti"), v);
  Volume r = readVolume(dir.file("v.vti"));
  expectSameVoxels(v, r);
  EXPECT_EQ(r.storedType, ScalarType::i16);
  EXPECT_EQ(r.origin, v.origin);
  EXPECT_EQ(r.direction, v.direction);
  EXPECT_EQ(r.minValue, v.minValue);
  EXPECT_EQ(r.maxValue, v.maxValue);
}

TEST(VolumeReader, NiftiRoundTripAppliesTheQformThatVtkLeavesOut) {
  test::TempDir dir;
  Volume v = ctLike();
  v.direction = glm::dmat3(glm::dvec3(0, 0, 1), glm::dvec3(1, 0, 0), glm::dvec3(0, 1, 0));
  for (const char* name : {"v.nii", "v.nii.gz"}) {
    writeVolume(dir.file(name), v);
    Volume r = readVolume(dir.file(name));
    expectSameVoxels(v, r);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(r.origin[c], v.origin[c], 1e-4) << name;
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(r.direction[c][k], v.direction[c][k], 1e-6) << name;
  }
}

TEST(VolumeReader, MetaImageRoundTripOfVoxelsAndSpacing) {
  test::TempDir dir;
  Volume v = ctLike();
  writeVolume(dir.file("v.mhd"), v);
  expectSameVoxels(v, readVolume(dir.file("v.mhd")));
}

// A header written by hand, as ITK and 3D Slicer write them, with the TransformMatrix
// that vtkMetaImageReader ignores.
std::string mhaHeader(const std::string& dims, const std::string& dataFile) {
  return "ObjectType = Image\nNDims = 3\nBinaryData = True\nBinaryDataByteOrderMSB = False\n"
         "CompressedData = False\nTransformMatrix = 0 1 0 -1 0 0 0 0 1\nOffset = 1 2 3\n"
         "ElementSpacing = 0.5 0.5 2\nDimSize = " +
         dims +
         "\nElementType = MET_SHORT\n"
         "ElementDataFile = " +
         dataFile + "\n";
}

std::string shorts(std::initializer_list<std::int16_t> values) {
  std::string s;
  for (std::int16_t v : values) s.append(reinterpret_cast<const char*>(&v), 2);
  return s;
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

TEST(VolumeReader, BadFilesGetOneClearError) {
  test::TempDir dir;
  dir.write("empty.vti", "");
  dir.write("text.vti", "this is not XML at all");
  dir.write("mesh.vti", "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\"></VTKFile>\n");
  dir.write("short.nii", "0123456789");
  dir.write("trunc.mha", mhaHeader("2 2 2", "LOCAL") + shorts({1, 2, 3}));
  dir.write("nodata.mhd", mhaHeader("2 2 2", "gone.raw"));
  dir.write("zero.mha", mhaHeader("0 2 2", "LOCAL"));
  dir.write("huge.mha", mhaHeader("100000 100000 100000", "LOCAL"));
  dir.write("vol.xyz", "1234");
  const std::pair<std::string, std::string> cases[] = {
      {"missing.vti", "missing.vti: no such file"},
      {"empty.vti", "empty.vti: the file is empty"},
      {"text.vti", "text.vti: not a VTK XML file (no <VTKFile> element)"},
      {"mesh.vti", "mesh.vti: not a VTK XML image (.vti files hold ImageData)"},
      {"short.nii", "short.nii: too short for a NIfTI header (348 bytes)"},
      {"trunc.mha", "trunc.mha: truncated: the header promises 16 bytes of voxels, the data has 6"},
      {"nodata.mhd", "gone.raw does not exist"},
      {"zero.mha", "zero.mha: dimensions 0 x 2 x 2 are not positive"},
      {"huge.mha", "exceed the supported"},
      {"vol.xyz",
       "vol.xyz: unsupported volume format (expected one of .vti, .nii, .nii.gz, .mha, .mhd)"},
  };
  for (const auto& [name, message] : cases) {
    std::string e = errorOf(dir.file(name));
    EXPECT_NE(e.find(message), std::string::npos) << name << " gave: " << e;
  }
}

TEST(VolumeReader, TruncatedVtiIsAnErrorNotGarbage) {
  test::TempDir dir;
  Volume v = test::constantCube(16, 1.0, 7.0);
  writeVolume(dir.file("full.vti"), v);
  std::ifstream in(dir.file("full.vti"), std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), {});
  dir.write("cut.vti", bytes.substr(0, bytes.size() / 2));
  std::string e = errorOf(dir.file("cut.vti"));
  EXPECT_EQ(e.rfind(dir.file("cut.vti") + ": ", 0), 0u) << e;
}

}  // namespace
}  // namespace volray
