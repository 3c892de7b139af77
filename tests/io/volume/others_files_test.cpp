// Files other tools wrote, as a new user would open them (Debian's python3-pydicom and
// python3-nibabel ship their test files; tools/setup.sh installs both). The expected values
// are those files' own headers as pydicom and nibabel read them:
// - pydicom's rtdose.dcm: 10 x 10 pixels of 10 mm, 15 frames at GridFrameOffsetVector
//   0, 5, ..., 70 mm, stored 795000 .. 1254000 with DoseGridScaling 1e-6, DoseUnits RELATIVE;
// - pydicom's CT_small.dcm: 128 x 128, in a folder of files of other kinds;
// - pydicom's image_dfl.dcm: Deflated Explicit VR Little Endian;
// - nibabel's 0.dcm: a Siemens mosaic (ImageType ... MOSAIC, 48 images in 256 x 256).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "core/error.hpp"
#include "io/volume_reader.hpp"

namespace volray {
namespace {

namespace fs = std::filesystem;
const fs::path kPydicom = "/usr/lib/python3/dist-packages/pydicom/data/test_files";
const fs::path kNibabel = "/usr/lib/python3/dist-packages/nibabel/tests/data";

bool present(const fs::path& file) {
  if (fs::exists(file)) return true;
  // Under CI the packages are installed (tools/setup.sh): absent is a failure there.
  if (const char* ci = std::getenv("CI"); ci && std::string(ci) == "true")
    ADD_FAILURE() << file
                  << " is absent: tools/setup.sh installs python3-pydicom and python3-nibabel";
  return false;
}

std::string errorOf(const fs::path& file) {
  try {
    readVolume(file.string());
  } catch (const Error& e) {
    return e.what();
  }
  return "(read)";
}

TEST(OthersFiles, AnRtDoseIsTenByTenByFifteenInItsScaledUnits) {
  fs::path file = kPydicom / "rtdose.dcm";
  if (!present(file)) GTEST_SKIP() << file << " absent";
  Volume v = readVolume(file.string());
  EXPECT_EQ(v.dims, glm::ivec3(10, 10, 15));
  EXPECT_DOUBLE_EQ(v.spacing.x, 10);
  EXPECT_DOUBLE_EQ(v.spacing.z, 5);
  EXPECT_EQ(v.components, 1);
  EXPECT_NEAR(v.minValue, 0.795, 1e-6);
  EXPECT_NEAR(v.maxValue, 1.254, 1e-6);
  EXPECT_NEAR(v.bounds().hi.z - v.bounds().lo.z, 70, 1e-9);
  EXPECT_EQ(v.units, "");  // RELATIVE, not Gy
}

TEST(OthersFiles, OneFileReadsItsOwnSeriesAndLeavesStrangersOut) {
  fs::path file = kPydicom / "CT_small.dcm";
  if (!present(file)) GTEST_SKIP() << file << " absent";
  Volume v = readVolume(file.string());
  EXPECT_EQ(v.dims, glm::ivec3(128, 128, 1));
  EXPECT_EQ(v.units, "HU");
  bool told = false;
  for (const std::string& w : v.warnings)
    told |= w.find("could not be read and were left out") != std::string::npos;
  EXPECT_TRUE(told) << "the strangers of its folder are named in one warning";
}

TEST(OthersFiles, UnreadableTransferSyntaxAndMosaicAreNamed) {
  fs::path deflated = kPydicom / "image_dfl.dcm", mosaic = kNibabel / "0.dcm";
  if (!present(deflated) || !present(mosaic)) GTEST_SKIP() << "test files absent";
  EXPECT_NE(errorOf(deflated).find("Deflated Explicit VR Little Endian (1.2.840.10008.1.2.1.99)"),
            std::string::npos)
      << errorOf(deflated);
  std::string m = errorOf(mosaic);
  EXPECT_NE(m.find("0.dcm: a Siemens mosaic (ImageType MOSAIC: 48 slices tiled in each 256 x 256"),
            std::string::npos)
      << m;
}

}  // namespace
}  // namespace volray
