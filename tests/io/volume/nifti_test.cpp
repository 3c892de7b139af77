#include <gtest/gtest.h>

#include "support/volume_files.hpp"

namespace volray {
namespace {

using namespace volray::test;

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

// A 4D NIfTI (2 x 2 x 2 voxels, 3 time points, int16 100 t + voxel index): the first time
// point with a warning naming the count, any other by --frame, and a missing one refused.
TEST(VolumeReader, FourDimensionalNiftiReadsTheAskedTimePoint) {
  test::TempDir dir;
  auto fourD = [](std::string& h) {
    std::int16_t rank = 4, frames = 3;
    std::memcpy(&h[40], &rank, 2);
    std::memcpy(&h[48], &frames, 2);
  };
  dir.write("t.nii", nifti(fourD) + shorts({100, 101, 102, 103, 104, 105, 106, 107}) +
                         shorts({200, 201, 202, 203, 204, 205, 206, 207}));
  Volume first = readVolume(dir.file("t.nii"));
  EXPECT_EQ(first.at(1, 1, 1), 7);
  EXPECT_EQ(first.frames, 3);
  ASSERT_EQ(first.warnings.size(), 1u);
  EXPECT_EQ(first.warnings[0], "3 time points: rendering the first (--frame T picks another)");
  VolumeLoadOptions last;
  last.frame = 2;
  Volume third = readVolume(dir.file("t.nii"), last);
  EXPECT_EQ(third.at(0, 0, 0), 200);
  EXPECT_EQ(third.at(1, 1, 1), 207);
  EXPECT_EQ(third.frameShown, 2);
  EXPECT_TRUE(third.warnings.empty());
  last.frame = 1;
  EXPECT_EQ(readVolume(dir.file("t.nii"), last).at(1, 0, 0), 101);
  last.frame = 3;
  EXPECT_NE(errorOf(dir.file("t.nii"), last).find("has 3 time point(s); frame 3 does not exist"),
            std::string::npos);
  // A file cut after its first time point still reads that one, and refuses the others.
  dir.write("cut.nii", nifti(fourD));
  EXPECT_EQ(readVolume(dir.file("cut.nii")).at(1, 1, 1), 7);
  last.frame = 1;
  EXPECT_NE(errorOf(dir.file("cut.nii"), last).find("truncated"), std::string::npos);
}

}  // namespace
}  // namespace volray
