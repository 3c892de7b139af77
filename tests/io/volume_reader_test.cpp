// The dispatcher: every bad file gets one clear error naming it, whatever its format.
#include "io/volume_reader.hpp"

#include <gtest/gtest.h>

#include "support/volume_files.hpp"

namespace volray {
namespace {

using namespace volray::test;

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
  dir.write("few.vtk",
            "# vtk DataFile Version 3.0\nx\nASCII\nDATASET STRUCTURED_POINTS\nDIMENSIONS 2 2 2\n"
            "ORIGIN 0 0 0\nSPACING 1 1 1\nPOINT_DATA 8\nSCALARS v float 1\nLOOKUP_TABLE "
            "default\n1 2 3 4 5\n");
  {  // a piece smaller than the whole extent
    writeVolume(dir.file("whole.vti"), test::constantCube(4, 1.0, 2.0));
    std::ifstream in(dir.file("whole.vti"), std::ios::binary);
    std::string text((std::istreambuf_iterator<char>(in)), {});
    auto at = text.find("<Piece Extent=\"0 3 0 3 0 3\"");
    ASSERT_NE(at, std::string::npos);
    text.replace(at, 28, "<Piece Extent=\"0 3 0 3 0 1\"");
    dir.write("piece.vti", text);
  }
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
      {"few.vtk", "few.vtk: holds 5 values; its header declares 8"},
      {"piece.vti", "piece.vti: its Piece extent is not its WholeExtent"},
      {"vol.xyz",
       "vol.xyz: unsupported volume format (expected one of .vti, .vtk, .nii, .nii.gz, .mha, "
       ".mhd, .nrrd, .nhdr, .mnc, .hdr, .img, .hdr.gz, .img.gz)"},
  };
  for (const auto& [name, message] : cases) {
    std::string e = errorOf(dir.file(name));
    EXPECT_NE(e.find(message), std::string::npos) << name << " gave: " << e;
  }
}

TEST(VolumeReader, TheExtensionListIsTheDispatchersTable) {
  std::vector<std::string> e = supportedVolumeExtensions();
  EXPECT_EQ(e.size(), 13u);
  // Every listed extension reaches a reader: an empty file is refused as empty, not as an
  // unsupported format.
  test::TempDir dir;
  for (const auto& ext : e) {
    dir.write("empty" + ext, "");
    EXPECT_NE(errorOf(dir.file("empty" + ext)).find("the file is empty"), std::string::npos) << ext;
  }
}

TEST(VolumeReader, TheMemoryLimitVariableIsValidated) {
  test::TempDir dir;
  writeVolume(dir.file("v.vti"), test::constantCube(4, 1.0, 1.0));
  setenv("VOLRAY_MAX_VOLUME_MB", "lots", 1);
  std::string e = errorOf(dir.file("v.vti"));
  unsetenv("VOLRAY_MAX_VOLUME_MB");
  EXPECT_EQ(e, "VOLRAY_MAX_VOLUME_MB: \"lots\" is not a positive number");
}

// The memory guard charges what a load holds at its peak: a NIfTI file, which volray
// streams, 7 bytes a voxel (floats, codes, mask); a file VTK reads whose type the header
// check does not know, 12 (a float64 array beside volray's copy).
TEST(VolumeReader, TheMemoryGuardChargesWhatTheLoadHolds) {
  test::TempDir dir;
  Volume cube = test::constantCube(40, 1.0, 1.0);  // 64000 voxels
  writeVolume(dir.file("v.nii"), cube);
  writeVolume(dir.file("v.vti"), cube);
  setenv("VOLRAY_MAX_VOLUME_MB", "0.6", 1);  // 64000 x 7 B = 0.43 MiB; x 12 B = 0.73 MiB
  Volume nifti = readVolume(dir.file("v.nii"));
  std::string vti = errorOf(dir.file("v.vti"));
  setenv("VOLRAY_MAX_VOLUME_MB", "0.3", 1);
  std::string small = errorOf(dir.file("v.nii"));
  unsetenv("VOLRAY_MAX_VOLUME_MB");
  EXPECT_EQ(nifti.dims, glm::ivec3(40));
  EXPECT_NE(vti.find("need about 0.7324 MiB to load; the limit is 0.6 MiB"), std::string::npos)
      << vti;
  EXPECT_NE(small.find("need about 0.4272 MiB to load; the limit is 0.3 MiB"), std::string::npos)
      << small;
}

}  // namespace
}  // namespace volray
