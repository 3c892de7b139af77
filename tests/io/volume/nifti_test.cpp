#include <gtest/gtest.h>
#include <zlib.h>

#include <algorithm>
#include <cstring>

#include "core/labels.hpp"
#include "support/temp_dir.hpp"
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
      // what tools/dev/fuzz.sh found: VTK reads a .nii without the n+1 magic as Analyze and crashes
      {[](std::string& h) { h[344] = 'x'; }, "its magic is not \"n+1\""},
      {[](std::string& h) { h[40] = 0; }, "dim[0] = 0 is not in 1..7"},
      {[](std::string& h) { h[42] = 0; }, "dim[1] = 0 is not positive"},
      {[](std::string& h) { std::memset(&h[80], 0, 4); },
       "pixdim[1] = 0.000000 is not a positive spacing"},
      {[](std::string& h) { h[70] = 99; }, "unsupported NIfTI datatype 99"},
      {[](std::string& h) { h[72] = 8; }, "bitpix 8 does not match datatype 4"},
      {[](std::string& h) { h[42] = 100; },
       "truncated: the header promises 1152 bytes, the file has 368"},
      {[](std::string& h) { h[0] = 1; }, "not a NIfTI file (sizeof_hdr is 257, not 348 or 540)"},
  };
  for (const auto& [patch, message] : cases) {
    dir.write("bad.nii", nifti(patch));
    std::string e = errorOf(dir.file("bad.nii"));
    EXPECT_NE(e.find(message), std::string::npos) << e;
  }
}

// The same 2 x 2 x 2 int16 volume (voxel index = value, spacing 1, 2, 3 mm) as NIfTI-1
// big-endian, as NIfTI-2 (540-byte header, 64-bit dims, double pixdims) both byte orders,
// and as an Analyze 7.5 pair (.hdr without a magic + .img): each header written here by hand.
std::string bigEndian(std::string h) {  // the 348-byte NIfTI-1 header's fields and the voxels
  auto flip = [&](std::size_t at, std::size_t n) {
    std::reverse(h.begin() + at, h.begin() + at + n);
  };
  flip(0, 4);
  for (int k = 0; k < 8; ++k) flip(40 + 2 * k, 2), flip(76 + 4 * k, 4);
  flip(70, 2), flip(72, 2), flip(108, 4);
  for (std::size_t at = 352; at + 2 <= h.size(); at += 2) flip(at, 2);
  return h;
}

std::string nifti2(bool big) {
  std::string h(544, '\0');
  auto put = [&](std::size_t at, auto v) {
    unsigned char* b = reinterpret_cast<unsigned char*>(&v);
    if (big) std::reverse(b, b + sizeof v);
    std::memcpy(&h[at], b, sizeof v);
  };
  put(0, std::int32_t(540));
  h.replace(4, 8, std::string("n+2\0\r\n\032\n", 8));
  put(12, std::int16_t(4));   // int16
  put(14, std::int16_t(16));  // bitpix
  for (int k = 0; k < 8; ++k) put(16 + 8 * k, std::int64_t(k == 0 ? 3 : (k <= 3 ? 2 : 1)));
  for (int k = 0; k < 8; ++k) put(104 + 8 * k, double(k >= 1 && k <= 3 ? k : 1));
  put(168, std::int64_t(544));  // vox_offset
  for (std::int16_t v = 0; v < 8; ++v) {
    std::string s(2, '\0');
    std::memcpy(&s[0], &v, 2);
    if (big) std::reverse(s.begin(), s.end());
    h += s;
  }
  return h;
}

TEST(VolumeReader, NiftiTwoBigEndianAndAnalyzePairsRead) {
  test::TempDir dir;
  auto spacing123 = [](std::string& h) {
    for (int k = 1; k <= 3; ++k) {
      float s = float(k);
      std::memcpy(&h[76 + 4 * k], &s, 4);
    }
  };
  dir.write("big.nii", bigEndian(nifti(spacing123)));
  dir.write("two.nii", nifti2(false));
  dir.write("twobig.nii", nifti2(true));
  std::string analyze = nifti(spacing123);
  analyze.replace(344, 4, std::string(4, '\0'));  // Analyze 7.5: no magic
  float zero = 0;
  std::memcpy(&analyze[108], &zero, 4);  // vox_offset 0: the voxels start the .img
  dir.write("old.hdr", analyze.substr(0, 348));
  dir.write("old.img", analyze.substr(352));
  for (const char* name : {"big.nii", "two.nii", "twobig.nii", "old.hdr", "old.img"}) {
    Volume v = readVolume(dir.file(name));
    EXPECT_EQ(v.dims, glm::ivec3(2, 2, 2)) << name;
    EXPECT_EQ(v.spacing, glm::dvec3(1, 2, 3)) << name;
    for (int k = 0; k < 8; ++k) EXPECT_EQ(v.value(k), float(k)) << name << " voxel " << k;
    // No transform in these headers: identity RAS axes, as LPS i: L->R, j: P->A.
    EXPECT_EQ(v.anatomicalAxes(), "i: L->R, j: P->A, k: I->S") << name;
  }
  // A pair's image file is checked against the header too.
  dir.write("short.hdr", analyze.substr(0, 348));
  dir.write("short.img", analyze.substr(352, 6));
  EXPECT_NE(errorOf(dir.file("short.hdr")).find("the image file has 6"), std::string::npos);
  dir.write("alone.hdr", analyze.substr(0, 348));
  EXPECT_NE(errorOf(dir.file("alone.hdr")).find("alone.img does not exist"), std::string::npos);
}

// An sform that holds NaN is not used: the qform (here a pure offset) places the volume.
TEST(VolumeReader, ANonFiniteSformFallsBackToTheQform) {
  test::TempDir dir;
  dir.write("s.nii", nifti([](std::string& h) {
              std::int16_t one = 1;
              std::memcpy(&h[252], &one, 2);  // qform_code
              std::memcpy(&h[254], &one, 2);  // sform_code
              float offset[3] = {5, 6, 7}, nan = NAN;
              std::memcpy(&h[268], offset, 12);  // qoffset_x, y, z (quaternion b = c = d = 0)
              for (int k = 0; k < 12; ++k) std::memcpy(&h[280 + 4 * k], &nan, 4);  // srow_x, y, z
            }));
  Volume v = readVolume(dir.file("s.nii"));
  EXPECT_NEAR(v.origin.x, -5, 1e-5);  // RAS (5, 6, 7) is LPS (-5, -6, 7)
  EXPECT_NEAR(v.origin.y, -6, 1e-5);
  EXPECT_NEAR(v.origin.z, 7, 1e-5);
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
  // A file cut after its first time point is cut: refused whichever time point is asked.
  dir.write("cut.nii", nifti(fourD));
  EXPECT_NE(errorOf(dir.file("cut.nii")).find("truncated"), std::string::npos);
  last.frame = 1;
  EXPECT_NE(errorOf(dir.file("cut.nii"), last).find("truncated"), std::string::npos);
}

// A .nii.gz cut short: the header check reads the whole stream and says what zlib said
// (the message was read after the stream was closed, and came out as garbage).
TEST(VolumeReader, ACutGzipStreamIsNamedAsSuch) {
  test::TempDir dir;
  std::string file = dir.file("cut.nii.gz");
  gzFile f = gzopen(file.c_str(), "wb");
  ASSERT_TRUE(f);
  std::string bytes = nifti([](std::string&) {});
  ASSERT_EQ(gzwrite(f, bytes.data(), unsigned(bytes.size())), int(bytes.size()));
  gzclose(f);
  std::filesystem::resize_file(file, std::filesystem::file_size(file) - 12);
  std::string e = errorOf(file);
  EXPECT_NE(e.find("corrupt gzip stream: "), std::string::npos) << e;
  EXPECT_NE(e.find("unexpected end of file"), std::string::npos) << e;
}

}  // namespace
// The reader holds integer voxels whose rescaled values are integers as 16-bit codes,
// exactly (the memory bound at scale), and anything else as floats.
TEST(VolumeReader, IntegerVoxelsAreReadAsCodesAndTheRestAsFloats) {
  test::TempDir dir;
  auto rescale = [](float slope, float intercept) {
    return [=](std::string& h) {
      std::memcpy(&h[112], &slope, 4);
      std::memcpy(&h[116], &intercept, 4);
    };
  };
  dir.write("hu.nii", nifti(rescale(1, -1024)));
  dir.write("twice.nii", nifti(rescale(-2, 3)));
  dir.write("half.nii", nifti(rescale(0.5f, 0)));
  Volume hu = readVolume(dir.file("hu.nii")), twice = readVolume(dir.file("twice.nii")),
         half = readVolume(dir.file("half.nii"));
  EXPECT_TRUE(hu.compact());
  EXPECT_TRUE(hu.values.empty());
  EXPECT_TRUE(twice.compact());
  EXPECT_FALSE(half.compact());
  for (int k = 0; k < 8; ++k) {
    EXPECT_EQ(hu.value(k), float(k - 1024)) << k;
    EXPECT_EQ(twice.value(k), float(3 - 2 * k)) << k;
    EXPECT_EQ(half.value(k), 0.5f * float(k)) << k;
  }
  EXPECT_EQ(hu.minValue, -1024.0f);
  EXPECT_EQ(hu.codeOrigin, -1024.0);  // the least code is 0 (finalize)
  EXPECT_EQ(hu.codes[0], 0);
  EXPECT_EQ(twice.minValue, -11.0f);
  EXPECT_EQ(twice.maxValue, 3.0f);
}

// qfac = -1 (pixdim[0]): NIfTI's k runs against a right-handed grid; volray's k is the
// file's nz - 1 - k (VTK's rule), and the qform places voxel (0, 0, 0) at the file's last
// slice. Values k * 100 + i in a 2 x 2 x 3 grid, the qform an offset (3, -2, 5) mm.
TEST(VolumeReader, ALeftHandedQformReversesTheSlices) {
  test::TempDir dir;
  std::string h = nifti([](std::string& header) {
    auto put16 = [&](std::size_t at, std::int16_t v) { std::memcpy(&header[at], &v, 2); };
    auto putf = [&](std::size_t at, float v) { std::memcpy(&header[at], &v, 4); };
    put16(46, 3);    // dim[3] = 3
    putf(76, -1);    // qfac
    putf(84, 1.5f);  // pixdim[2]
    putf(88, 2);     // pixdim[3]
    put16(252, 1);   // qform_code
    putf(268, 3), putf(272, -2), putf(276, 5);
  });
  h.resize(352);
  for (std::int16_t k = 0; k < 3; ++k)
    for (std::int16_t i = 0; i < 4; ++i) h += shorts({std::int16_t(k * 100 + i % 2)});
  for (const char* name : {"q.nii", "q.nii.gz"}) {
    if (std::string(name) == "q.nii") {
      dir.write(name, h);
    } else {
      gzFile f = gzopen(dir.file(name).c_str(), "wb");
      ASSERT_TRUE(f);
      ASSERT_EQ(gzwrite(f, h.data(), unsigned(h.size())), int(h.size()));
      gzclose(f);
    }
    Volume v = readVolume(dir.file(name));
    ASSERT_EQ(v.dims, glm::ivec3(2, 2, 3)) << name;
    EXPECT_EQ(v.at(0, 0, 0), 200.0f) << name;
    EXPECT_EQ(v.at(1, 1, 0), 201.0f) << name;
    EXPECT_EQ(v.at(1, 0, 2), 1.0f) << name;
    // RAS (3, -2, 5 - 2 * 2) of the file's last slice, in LPS.
    glm::dvec3 first = v.worldFromIndex({0, 0, 0}), last = v.worldFromIndex({0, 0, 2});
    EXPECT_NEAR(first.x, -3, 1e-5);
    EXPECT_NEAR(first.y, 2, 1e-5);
    EXPECT_NEAR(first.z, 1, 1e-5);
    EXPECT_NEAR(last.z, 5, 1e-5);
  }
}

// A gzip stream is read to its end with the voxels, once: its CRC and its length are
// checked there (a stream cut within or past the voxels is named elsewhere).
TEST(VolumeReader, AGzipStreamsCheckSumsAreChecked) {
  test::TempDir dir;
  std::string file = dir.file("v.nii.gz");
  std::string bytes = nifti([](std::string&) {});
  gzFile f = gzopen(file.c_str(), "wb");
  ASSERT_TRUE(f);
  ASSERT_EQ(gzwrite(f, bytes.data(), unsigned(bytes.size())), int(bytes.size()));
  gzclose(f);
  ASSERT_EQ(readVolume(file).at(1, 1, 1), 7.0f);
  std::string gz = dir.read("v.nii.gz");
  for (auto [at, what] :
       {std::pair<std::size_t, const char*>{gz.size() - 8, "incorrect data check"},
        {gz.size() - 4, "incorrect length check"}}) {
    std::string bad = gz;
    bad[at] = char(bad[at] ^ 0x5a);
    dir.write("bad.nii.gz", bad);
    std::string e = errorOf(dir.file("bad.nii.gz"));
    EXPECT_NE(e.find(std::string("corrupt gzip stream: ") + what), std::string::npos) << e;
    EXPECT_EQ(e.find("bad.nii.gz"), e.rfind("bad.nii.gz")) << "the file named once: " << e;
  }
}

}  // namespace volray

namespace volray {
namespace {

// TotalSegmentator's multilabel NIfTI: the label names in a header extension as Caret XML
// (CONTRACT §12). The reader hands the text over; core reads the table from it.
TEST(VolumeReader, NiftiCarriesItsCaretLabelTable) {
  std::string xml =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?> <CaretExtension> <VolumeInformation Index=\"0\">"
      " <LabelTable>\n<Label Key=\"1\" Red=\"1.0\" Green=\"0.0\" Blue=\"0.0\" Alpha=\"1\">"
      "<![CDATA[spleen]]></Label>\n<Label Key=\"5\" Red=\"0.0\" Green=\"0.5\" Blue=\"1.0\" "
      "Alpha=\"1\"><![CDATA[liver]]></Label>\n </LabelTable> </VolumeInformation></CaretExtension>";
  xml.resize((xml.size() + 8 + 15) / 16 * 16 - 8, ' ');  // esize: a multiple of 16
  std::int32_t esize = std::int32_t(xml.size() + 8), ecode = 0;
  std::string plain = test::nifti([](std::string&) {});
  std::string header = plain.substr(0, 348), voxels = plain.substr(352);
  float offset = float(352 + esize);
  std::memcpy(&header[108], &offset, 4);
  std::string extension(8, '\0');
  std::memcpy(&extension[0], &esize, 4);
  std::memcpy(&extension[4], &ecode, 4);
  std::string file = header + std::string("\1\0\0\0", 4) + extension + xml + voxels;
  test::TempDir dir;
  dir.write("seg.nii", file);
  Volume v = readVolume(dir.file("seg.nii"));
  ASSERT_NE(v.labelTableText.find("spleen"), std::string::npos);
  EXPECT_EQ(v.at(1, 0, 0), 1.0f);  // the voxels after the extension
  LabelTable t = labelTableOf(dir.file("seg.nii"), v);
  ASSERT_EQ(t.entries.size(), 2u);
  EXPECT_EQ(t.find(5)->name, "liver");
  EXPECT_NEAR(t.find(5)->color.b, 1.0, 1e-12);
  // An extension whose size runs past vox_offset is refused by name.
  std::string bad = file;
  std::int32_t huge = 4096;
  std::memcpy(&bad[352], &huge, 4);
  dir.write("bad.nii", bad);
  EXPECT_THROW(readVolume(dir.file("bad.nii")), Error);
}

}  // namespace
}  // namespace volray
