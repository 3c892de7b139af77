#include <gtest/gtest.h>

#include "support/volume_files.hpp"

namespace volray {
namespace {

using namespace volray::test;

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

}  // namespace
}  // namespace volray
