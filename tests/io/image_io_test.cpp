#include "io/image_io.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>

#include "core/error.hpp"
#include "support/temp_dir.hpp"

namespace volray {
namespace {

Image gradient() {
  Image im(4, 3);
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 4; ++i) im.at(i, j) = {i / 3.0f, j / 2.0f, 0.5f, 0.25f + 0.25f * i};
  im.at(0, 0) = {1.7f, -0.2f, 0.5f / 255.0f, 1.0f};  // clamps, and rounds half up
  return im;
}

TEST(ImageIo, PngIsEightBitRgbRoundedAsTheSpecSays) {
  test::TempDir dir;
  writeImage(dir.file("a.png"), gradient());
  Image r = readImage(dir.file("a.png"));
  ASSERT_EQ(r.width, 4);
  ASSERT_EQ(r.height, 3);
  EXPECT_FLOAT_EQ(r.at(0, 0).r, 1.0f);
  EXPECT_FLOAT_EQ(r.at(0, 0).g, 0.0f);
  EXPECT_FLOAT_EQ(r.at(0, 0).b, 1.0f / 255.0f);    // floor(0.5 + 0.5) = 1
  EXPECT_FLOAT_EQ(r.at(1, 0).r, 85.0f / 255.0f);   // floor(255 / 3 + 0.5)
  EXPECT_FLOAT_EQ(r.at(2, 2).b, 128.0f / 255.0f);  // floor(127.5 + 0.5)
  EXPECT_FLOAT_EQ(r.at(3, 2).a, 1.0f);             // no alpha channel in 8-bit files
}

TEST(ImageIo, TiffIsSixteenBit) {
  test::TempDir dir;
  writeImage(dir.file("a.tif"), gradient());
  Image r = readImage(dir.file("a.tif"));
  EXPECT_FLOAT_EQ(r.at(1, 0).r, 21845.0f / 65535.0f);
}

// An uncompressed TIFF's directory may lie anywhere in the file (libtiff writes it after
// the data): one 70 MB in (a sparse file) is read, and a strip past the end is refused.
TEST(ImageIo, TiffStripsAreCheckedWhereverTheDirectoryLies) {
  test::TempDir dir;
  auto tiff = [&](const std::string& name, std::uint32_t stripOffset) {
    const std::uint32_t ifd = 70u << 20;
    std::string bytes =
        std::string("II*\0", 4) + std::string(reinterpret_cast<const char*>(&ifd), 4);
    for (int p = 0; p < 4; ++p) bytes += std::string("\x10\x20\x30", 3);  // 2 x 2 RGB8
    std::ofstream out(dir.file(name), std::ios::binary);
    out << bytes;
    out.seekp(ifd);
    auto put16 = [&](std::uint16_t v) { out.write(reinterpret_cast<const char*>(&v), 2); };
    auto put32 = [&](std::uint32_t v) { out.write(reinterpret_cast<const char*>(&v), 4); };
    const std::uint16_t shorts[][2] = {{256, 2}, {257, 2}, {259, 1}, {262, 2}, {277, 3}, {278, 2}};
    put16(9);
    for (auto [tag, value] : shorts) put16(tag), put16(3), put32(1), put16(value), put16(0);
    put16(258), put16(3), put32(1), put16(8), put16(0);  // 8 bits (all samples)
    put16(273), put16(4), put32(1), put32(stripOffset);
    put16(279), put16(4), put32(1), put32(12);
    put32(0);
  };
  tiff("far.tif", 8);
  Image im = readImage(dir.file("far.tif"));
  ASSERT_EQ(im.width, 2);
  EXPECT_NEAR(im.at(1, 1).g, 0x20 / 255.0f, 1e-6);
  tiff("past.tif", (70u << 20) + 1000);  // the strip lies past the directory, past the end
  EXPECT_THROW(readImage(dir.file("past.tif")), Error);
}

TEST(ImageIo, ExrKeepsFloatsAndAlpha) {
  test::TempDir dir;
  Image g = gradient();
  writeImage(dir.file("a.exr"), g);
  Image r = readImage(dir.file("a.exr"));
  EXPECT_FLOAT_EQ(r.at(0, 0).r, 1.7f);  // unclamped
  EXPECT_FLOAT_EQ(r.at(3, 1).a, g.at(3, 1).a);
  EXPECT_FLOAT_EQ(r.at(1, 2).g, g.at(1, 2).g);
}

TEST(ImageIo, FailuresLeaveNoFile) {
  test::TempDir dir;
  EXPECT_THROW(writeImage(dir.file("a.bmpx"), gradient()), Error);
  EXPECT_THROW(writeImage(dir.file("no/such/dir/a.png"), gradient()), Error);
  EXPECT_FALSE(std::filesystem::exists(dir.file("a.bmpx")));
  EXPECT_THROW(readImage(dir.file("missing.png")), Error);
}

}  // namespace
}  // namespace volray
