#include "io/image_io.hpp"

#include <gtest/gtest.h>

#include <filesystem>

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
