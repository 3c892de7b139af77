// DICOM series written in the test (vtk-dicom's writer), read back through the folder.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <numeric>
#include <random>

#include "core/error.hpp"
#include "io/volume_reader.hpp"
#include "support/phantoms.hpp"
#include "support/temp_dir.hpp"

namespace volray {
namespace {

namespace fs = std::filesystem;

// int16 HU, 12 slices of 0.5 x 0.75 mm pixels 2.5 mm apart, rotated 90 degrees about z.
Volume ct() {
  Volume v = test::makeVolume(
      {6, 5, 12}, {0.5, 0.75, 2.5}, glm::dvec3(0),
      [](const glm::dvec3& p) { return std::round(-1000 + 120 * p.x + 40 * p.y + 9 * p.z); },
      ScalarType::i16);
  v.direction = glm::dmat3(glm::dvec3(0, 1, 0), glm::dvec3(-1, 0, 0), glm::dvec3(0, 0, 1));
  v.origin = {-20, 35, 100};
  v.finalize("ct");
  return v;
}

void expectSameGeometryAndValues(const Volume& a, const Volume& b) {
  ASSERT_EQ(a.dims, b.dims);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(a.spacing[k], b.spacing[k], 1e-4) << k;
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(a.origin[k], b.origin[k], 1e-3) << k;
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) EXPECT_NEAR(a.direction[c][r], b.direction[c][r], 1e-6);
  ASSERT_EQ(a.storedCount(), b.storedCount());
  for (std::size_t k = 0; k < a.storedCount(); ++k) ASSERT_EQ(a.value(k), b.value(k)) << k;
}

std::vector<fs::path> files(const std::string& folder) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(folder)) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

TEST(Dicom, SeriesRoundTripAppliesRescaleAndPatientMatrix) {
  test::TempDir dir;
  fs::create_directories(dir.file("s"));
  Volume v = ct();
  writeDicomSeries(dir.file("s"), "IM", v, 1.0, -1024);  // stored = HU + 1024
  Volume r = readVolume(dir.file("s"));
  expectSameGeometryAndValues(v, r);
  EXPECT_TRUE(r.warnings.empty());
  EXPECT_EQ(r.anatomicalAxes(), "i: A->P, j: L->R, k: I->S");
  // Any one file of the series reads the whole series.
  expectSameGeometryAndValues(v, readVolume(files(dir.file("s"))[3].string()));
}

TEST(Dicom, SlicesAreOrderedByPositionNotByFileName) {
  test::TempDir dir;
  fs::create_directories(dir.file("s"));
  Volume v = ct();
  writeDicomSeries(dir.file("s"), "IM", v);
  auto names = files(dir.file("s"));
  std::vector<int> order(names.size());
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), std::mt19937(11));
  for (std::size_t k = 0; k < names.size(); ++k)
    fs::rename(names[k], dir.file("s/tmp" + std::to_string(k)));
  for (std::size_t k = 0; k < names.size(); ++k)
    fs::rename(dir.file("s/tmp" + std::to_string(k)),
               dir.file("s/x" + std::to_string(order[k]) + ".dcm"));
  expectSameGeometryAndValues(v, readVolume(dir.file("s")));
}

TEST(Dicom, AMissingSliceIsAWarningWithTheNumbers) {
  test::TempDir dir;
  fs::create_directories(dir.file("s"));
  writeDicomSeries(dir.file("s"), "IM", ct());
  fs::remove(files(dir.file("s"))[5]);
  Volume r = readVolume(dir.file("s"));
  EXPECT_EQ(r.dims.z, 11);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find(
                "slices 4 and 5 are 5 mm apart where the series' spacing is 2.5 mm (a gap"),
            std::string::npos)
      << r.warnings[0];
}

TEST(Dicom, TwoSeriesInOneFolderAreChosenByUid) {
  test::TempDir dir;
  fs::create_directories(dir.file("s"));
  Volume a = ct(), b = ct();
  for (auto& x : b.editValues()) x += 500;
  b.finalize("b");
  std::string uidA = writeDicomSeries(dir.file("s"), "A", a);
  std::string uidB = writeDicomSeries(dir.file("s"), "B", b);
  EXPECT_EQ(listDicomSeries(dir.file("s")).size(), 2u);
  try {
    readVolume(dir.file("s"));
    FAIL();
  } catch (const Error& e) {
    std::string m = e.what();
    EXPECT_NE(m.find("holds 2 series: choose one with --series UID"), std::string::npos) << m;
    EXPECT_NE(m.find(uidA), std::string::npos) << m;
    EXPECT_NE(m.find(uidB), std::string::npos) << m;
  }
  VolumeLoadOptions o;
  o.series = uidB;
  expectSameGeometryAndValues(b, readVolume(dir.file("s"), o));
  o.series = "1.2.3";
  EXPECT_THROW(readVolume(dir.file("s"), o), Error);
}

// Compressed transfer syntaxes, made by GDCM's gdcmconv (Debian's libgdcm-tools): vtk-dicom
// reads JPEG-LS, JPEG lossless and RLE through GDCM.
TEST(Dicom, CompressedTransferSyntaxesAreRead) {
  if (std::system("command -v gdcmconv > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "gdcmconv is absent";
  test::TempDir dir;
  fs::create_directories(dir.file("plain"));
  Volume v = ct();
  writeDicomSeries(dir.file("plain"), "IM", v);
  for (const char* syntax : {"--jpegls", "--jpeg", "--rle"}) {
    std::string out = dir.file(std::string("c") + (syntax + 2));
    fs::create_directories(out);
    for (const auto& f : files(dir.file("plain"))) {
      std::string cmd = std::string("gdcmconv ") + syntax + " '" + f.string() + "' '" + out + "/" +
                        f.filename().string() + "' > /dev/null 2>&1";
      ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    }
    expectSameGeometryAndValues(v, readVolume(out));
  }
}

// An enhanced multi-frame object (one file: every frame, its position in the per-frame
// functional groups), made from a written series by GDCM's `gdcmtar --enhance`. gdcmtar
// places the frames 1 mm apart whatever the series' positions (it reads only
// SpacingBetweenSlices, which a CT series does not carry), so this series is 1 mm apart.
TEST(Dicom, EnhancedMultiFrameIsRead) {
  if (std::system("command -v gdcmtar > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "gdcmtar is absent (libgdcm-tools)";
  test::TempDir dir;
  fs::create_directories(dir.file("plain"));
  Volume v = test::makeVolume(
      {6, 5, 9}, {0.5, 0.75, 1.0}, glm::dvec3(0),
      [](const glm::dvec3& p) { return std::round(-1000 + 120 * p.x + 40 * p.y + 90 * p.z); },
      ScalarType::i16);
  v.direction = glm::dmat3(glm::dvec3(0, 1, 0), glm::dvec3(-1, 0, 0), glm::dvec3(0, 0, 1));
  v.origin = {-20, 35, 100};
  v.finalize("ct");
  writeDicomSeries(dir.file("plain"), "IM", v);
  std::string cmd = "gdcmtar --enhance -i '" + dir.file("plain") + "' -o '" + dir.file("enhanced") +
                    "' > /dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  // gdcmtar writes a folder tree ending in new.dcm (the enhanced object) beside copies of
  // the old files: the object alone goes into a folder of its own.
  std::string object;
  for (const auto& e : fs::recursive_directory_iterator(dir.file("enhanced")))
    if (e.path().filename() == "new.dcm") object = e.path().string();
  ASSERT_FALSE(object.empty());
  fs::create_directories(dir.file("one"));
  fs::copy_file(object, dir.file("one/ct.dcm"));
  ASSERT_EQ(files(dir.file("one")).size(), 1u);
  Volume r = readVolume(dir.file("one/ct.dcm"));
  expectSameGeometryAndValues(v, r);
  EXPECT_TRUE(r.warnings.empty());
}

TEST(Dicom, AFolderWithoutDicomIsAClearError) {
  test::TempDir dir;
  fs::create_directories(dir.file("empty"));
  dir.write("empty/readme.txt", "not an image");
  try {
    readVolume(dir.file("empty"));
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no DICOM series with pixel data"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace volray
