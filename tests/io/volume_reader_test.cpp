#include "io/volume_reader.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <functional>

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

std::string nrrd(const std::string& sizes, const std::string& extra) {
  return "NRRD0004\ntype: short\ndimension: 3\nsizes: " + sizes +
         "\nencoding: raw\nendian: little\n" + extra + "\n";
}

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

TEST(VolumeReader, RawFilesWithAGivenLayout) {
  test::TempDir dir;
  std::string big;
  for (std::int16_t x : {1, -2, 300, 4}) {  // big-endian int16
    big.push_back(char((std::uint16_t(x) >> 8) & 0xff));
    big.push_back(char(std::uint16_t(x) & 0xff));
  }
  dir.write("v.raw", big);
  RawLayout layout;
  layout.dims = {2, 2, 1};
  layout.type = ScalarType::i16;
  layout.spacing = {0.5, 0.5, 1};
  layout.bigEndian = true;
  VolumeLoadOptions o;
  o.raw = layout;
  Volume v = readVolume(dir.file("v.raw"), o);
  EXPECT_EQ(v.at(0, 1, 0), 300);
  EXPECT_EQ(v.at(1, 0, 0), -2);
  EXPECT_EQ(v.spacing.x, 0.5);
  o.raw->dims = {3, 2, 1};
  try {
    readVolume(dir.file("v.raw"), o);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("holds 8 bytes; 3 x 2 x 1 int16 voxels need 12"),
              std::string::npos)
        << e.what();
  }
}

TEST(VolumeReader, NiftiIsConvertedFromRasToLps) {
  std::filesystem::path mri = std::filesystem::path(VOLRAY_SOURCE_DIR) / "data/mri/ch2.nii.gz";
  if (!std::filesystem::exists(mri)) GTEST_SKIP() << mri << " is absent: run tools/fetch_data.sh";
  // The ch2 template is stored in RAS with identity axes and origin (-90, -125, -71).
  Volume v = readVolume(mri.string());
  EXPECT_EQ(v.direction[0], glm::dvec3(-1, 0, 0));
  EXPECT_EQ(v.direction[1], glm::dvec3(0, -1, 0));
  EXPECT_EQ(v.direction[2], glm::dvec3(0, 0, 1));
  EXPECT_NEAR(v.origin.x, 90, 1e-4);
  EXPECT_NEAR(v.origin.y, 125, 1e-4);
  EXPECT_NEAR(v.origin.z, -71, 1e-4);
  EXPECT_EQ(v.anatomicalAxes(), "i: L->R, j: P->A, k: I->S");
}

// A NIfTI-1 header for 2 x 2 x 2 int16 with 8 voxels after it; `patch` breaks a field.
std::string nifti(const std::function<void(std::string&)>& patch) {
  std::string h(352, '\0');
  auto put16 = [&](std::size_t at, std::int16_t v) { std::memcpy(&h[at], &v, 2); };
  auto put32 = [&](std::size_t at, std::int32_t v) { std::memcpy(&h[at], &v, 4); };
  auto putf = [&](std::size_t at, float v) { std::memcpy(&h[at], &v, 4); };
  put32(0, 348);
  for (int k = 0; k < 8; ++k) put16(40 + 2 * k, k == 0 ? 3 : (k <= 3 ? 2 : 1));
  put16(70, 4);   // int16
  put16(72, 16);  // bitpix
  for (int k = 0; k < 8; ++k) putf(76 + 4 * k, 1.0f);
  putf(108, 352);
  h.replace(344, 4, std::string("n+1\0", 4));
  patch(h);
  return h + shorts({0, 1, 2, 3, 4, 5, 6, 7});
}

TEST(VolumeReader, NiftiHeadersAreCheckedBeforeVtkSeesThem) {
  test::TempDir dir;
  dir.write("ok.nii", nifti([](std::string&) {}));
  EXPECT_EQ(readVolume(dir.file("ok.nii")).at(1, 1, 1), 7);
  const std::pair<std::function<void(std::string&)>, std::string> cases[] = {
      // what tools/fuzz.sh found: VTK reads a .nii without the n+1 magic as Analyze and crashes
      {[](std::string& h) { h[344] = 'x'; }, "its magic is not \"n+1\""},
      {[](std::string& h) { h[40] = 0; }, "dim[0] = 0 is not in 1..7"},
      {[](std::string& h) { h[42] = 0; }, "dim[1] = 0 is not positive"},
      {[](std::string& h) { std::memset(&h[80], 0, 4); },
       "pixdim[1] = 0.000000 is not a positive spacing"},
      {[](std::string& h) { h[70] = 99; }, "unsupported NIfTI datatype 99"},
      {[](std::string& h) { h[72] = 8; }, "bitpix 8 does not match datatype 4"},
      {[](std::string& h) { h[42] = 100; },
       "truncated: the header promises 1152 bytes, the file has 368"},
      {[](std::string& h) {
         h[0] = 0;
         h[1] = 0;
         h[2] = 1;
         h[3] = 0x5c;
       },
       "big-endian NIfTI files are not supported"},
  };
  for (const auto& [patch, message] : cases) {
    dir.write("bad.nii", nifti(patch));
    std::string e = errorOf(dir.file("bad.nii"));
    EXPECT_NE(e.find(message), std::string::npos) << e;
  }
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
  dir.write("big.mha", mhaHeader("1500 1500 1500", "LOCAL"));  // 3.4e9 voxels: 40 GB to load
  dir.write("vol.xyz", "1234");
  dir.write(
      "cut.vtk",
      "# vtk DataFile Version 3.0\nx\nBINARY\nDATASET STRUCTURED_POINTS\nDIMENSIONS 4 4 4\n"
      "ORIGIN 0 0 0\nSPACING 1 1 1\nPOINT_DATA 64\nSCALARS v short 1\nLOOKUP_TABLE default\n0123");
  dir.write("mesh.vtk", "# vtk DataFile Version 3.0\nx\nASCII\nDATASET POLYDATA\nPOINTS 0 float\n");
  dir.write("cut.nrrd", nrrd("4 4 4", "") + shorts({1, 2, 3}));
  dir.write("magic.nrrd", "NRRX0004\n");
  dir.write("gone.nhdr", nrrd("2 2 2", "data file: nowhere.raw\n"));
  dir.write("long.mha", "ObjectType = Image\nNDims = 3\n" + std::string(300, 'T') +
                            " = 1\n");  // overflowed MetaIO
  dir.write("nul.nrrd",
            std::string("NRRD0004\ntype: short\nendia\0\0n: little\n\n", 40));  // hung VTK
  dir.write("zip.nrrd", "NRRD0004\ntype: short\ndimension: 3\nsizes: 2 2 2\nencoding: bzip2\n\n");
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
      {"big.mha", "need about 3.862e+04 MiB to load; the limit is"},
      {"cut.vtk", "cut.vtk: truncated: the header promises 128 bytes of voxels, the data has 4"},
      {"mesh.vtk", "mesh.vtk: holds a POLYDATA dataset; volumes are STRUCTURED_POINTS"},
      {"cut.nrrd", "cut.nrrd: truncated: the header promises 128 bytes of voxels, the data has 6"},
      {"magic.nrrd", "magic.nrrd: not a NRRD file (no NRRD000x magic)"},
      {"gone.nhdr", "nowhere.raw does not exist"},
      {"long.mha", "long.mha: not a MetaImage header (bad field name \"TTTT"},
      {"nul.nrrd", "nul.nrrd: a NRRD header line holds control characters"},
      {"zip.nrrd", "zip.nrrd: encoding \"bzip2\" is not supported (raw or gzip)"},
      {"vol.xyz",
       "vol.xyz: unsupported volume format (expected one of .vti, .vtk, .nii, .nii.gz, .mha, "
       ".mhd, .nrrd, .nhdr)"},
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
