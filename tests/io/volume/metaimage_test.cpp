#include <gtest/gtest.h>
#include <zlib.h>

#include "support/volume_files.hpp"

namespace volray {
namespace {

using namespace volray::test;

TEST(VolumeReader, MetaImageRoundTripOfVoxelsAndSpacing) {
  test::TempDir dir;
  Volume v = ctLike();
  writeVolume(dir.file("v.mhd"), v);
  expectSameVoxels(v, readVolume(dir.file("v.mhd")));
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

// Compressed data is inflated and counted before VTK sees it: VTK's MetaIO renders a cut or
// corrupt stream without a word.
TEST(VolumeReader, MetaImageCompressedDataIsCheckedAgainstItsHeader) {
  test::TempDir dir;
  std::string raw = shorts({-1000, 0, 10, 20, 30, 40, 50, 3000});
  std::vector<unsigned char> packed(compressBound(uLong(raw.size())));
  uLongf size = uLongf(packed.size());
  ASSERT_EQ(
      compress(packed.data(), &size, reinterpret_cast<const Bytef*>(raw.data()), uLong(raw.size())),
      Z_OK);
  std::string z(reinterpret_cast<const char*>(packed.data()), size);
  std::string header = mhaHeader("2 2 2", "LOCAL");
  header.replace(header.find("CompressedData = False"), 22,
                 "CompressedData = True\nCompressedDataSize = " + std::to_string(size));
  dir.write("good.mha", header + z);
  EXPECT_EQ(readVolume(dir.file("good.mha")).at(1, 1, 1), 3000);
  dir.write("cut.mha", header + z.substr(0, z.size() / 2));  // shorter than it declares
  EXPECT_NE(errorOf(dir.file("cut.mha")).find("is not within the"), std::string::npos)
      << errorOf(dir.file("cut.mha"));
  std::string half = mhaHeader("2 2 2", "LOCAL");  // declares the half it holds
  half.replace(half.find("CompressedData = False"), 22,
               "CompressedData = True\nCompressedDataSize = " + std::to_string(size / 2));
  dir.write("half.mha", half + z.substr(0, size / 2));
  EXPECT_NE(errorOf(dir.file("half.mha")).find("its compressed data inflates to"),
            std::string::npos)
      << errorOf(dir.file("half.mha"));
  std::string unsized = mhaHeader("2 2 2", "LOCAL");
  unsized.replace(unsized.find("CompressedData = False"), 22, "CompressedData = True");
  dir.write("unsized.mha", unsized + z);  // VTK read this as zeros
  EXPECT_NE(errorOf(dir.file("unsized.mha")).find("without CompressedDataSize"), std::string::npos);
  std::string bad = z;
  for (std::size_t k = 2; k < bad.size(); ++k) bad[k] = char(0xFF);
  dir.write("bad.mha", header + bad);
  EXPECT_NE(errorOf(dir.file("bad.mha")).find("compressed data"), std::string::npos)
      << errorOf(dir.file("bad.mha"));
}

// Numbers a header declares are checked as every format's are: a negative spacing (which
// VTK's MetaIO silently makes positive) and a non-finite offset are refused with the field.
TEST(VolumeReader, MetaImageNumbersAreValidatedLikeEveryFormats) {
  test::TempDir dir;
  auto withField = [&](const std::string& from, const std::string& to) {
    std::string h = mhaHeader("2 2 2", "LOCAL");
    h.replace(h.find(from), from.size(), to);
    return h + shorts({0, 1, 2, 3, 4, 5, 6, 7});
  };
  dir.write("neg.mha", withField("ElementSpacing = 0.5 0.5 2", "ElementSpacing = 0.5 -0.5 2"));
  EXPECT_NE(errorOf(dir.file("neg.mha")).find("ElementSpacing -0.500000 is not a positive spacing"),
            std::string::npos)
      << errorOf(dir.file("neg.mha"));
  dir.write("nan.mha", withField("Offset = 1 2 3", "Offset = 1 nan 3"));
  EXPECT_NE(errorOf(dir.file("nan.mha")).find("Offset needs 3 numbers"), std::string::npos)
      << errorOf(dir.file("nan.mha"));
}

}  // namespace
}  // namespace volray
