#include <gtest/gtest.h>

#include <fstream>

#include "support/volume_files.hpp"

namespace volray {
namespace {

using namespace volray::test;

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

// VTK reads an appended block cut short as zeros without a word: the block headers are
// checked against the file first. Every layout VTK writes reads back whole; each one with
// its data cut by 10 bytes, or in half, before the closing tags is refused naming the array.
TEST(VolumeReader, VtiAppendedBlocksMustHoldWhatTheirHeadersDeclare) {
  test::TempDir dir;
  Volume v = ctLike();
  for (bool base64 : {false, true})
    for (bool compressed : {false, true}) {
      std::string label = std::string(base64 ? "base64" : "raw") + (compressed ? " zlib" : "");
      std::string full = dir.file("full.vti");
      writeVtiWithLayout(full, v, {base64, compressed});
      expectSameVoxels(v, readVolume(full));
      std::ifstream in(full, std::ios::binary);
      std::string bytes((std::istreambuf_iterator<char>(in)), {});
      auto tail = bytes.rfind("</AppendedData>");
      ASSERT_NE(tail, std::string::npos) << label;
      // The data ends before the newline and spaces that precede the closing tag.
      auto dataEnd = bytes.find_last_not_of(" \n\r\t", tail - 1) + 1;
      auto dataStart = bytes.find('_', bytes.find("<AppendedData")) + 1;
      for (std::size_t keep : {dataEnd - 10, (dataStart + dataEnd) / 2}) {
        std::string cut = bytes.substr(0, keep) + bytes.substr(tail);
        dir.write("cut.vti", cut);
        std::string e = errorOf(dir.file("cut.vti"));
        EXPECT_NE(e.find("truncated: DataArray \""), std::string::npos) << label << ": " << e;
      }
      // A block header's numbers that are not numbers are refused, naming the file.
      std::string garbled = bytes;
      garbled.replace(garbled.find("offset=\"0\""), 10, "offset=\"x\"");
      dir.write("garbled.vti", garbled);
      std::string e = errorOf(dir.file("garbled.vti"));
      EXPECT_NE(
          e.find(dir.file("garbled.vti") + ": a DataArray's offset \"x\" is not a whole number"),
          std::string::npos)
          << label << ": " << e;
    }
}

}  // namespace
}  // namespace volray
