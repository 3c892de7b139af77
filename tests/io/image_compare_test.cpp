#include "io/image_compare.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"

namespace volray {
namespace {

Image pattern(int w, int h) {
  Image im(w, h);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      float v = 0.5f + 0.4f * std::sin(i * 0.3f) * std::cos(j * 0.2f);
      im.at(i, j) = {v, v * 0.8f, 1 - v, 1};
    }
  return im;
}

TEST(ImageCompare, IdenticalImagesAreIdentical) {
  Image a = pattern(40, 30);
  ImageDifference d = compareImages(a, a);
  EXPECT_EQ(d.rmse, 0);
  EXPECT_EQ(d.maxError, 0);
  EXPECT_EQ(d.shareAbove1, 0);
  EXPECT_NEAR(d.ssim, 1.0, 1e-12);
}

TEST(ImageCompare, KnownDifferences) {
  Image a = pattern(40, 30), b = a;
  for (auto& p : b.pixels) p.g += 0.03f;  // one channel of three, everywhere
  b.at(7, 9).r += 0.5f;
  ImageDifference d = compareImages(a, b);
  // RMSE over RGB: sqrt((N * 0.03^2 + 0.5^2) / 3N)
  double n = 40 * 30;
  EXPECT_NEAR(d.rmse, std::sqrt((n * 0.03 * 0.03 + 0.25) / (3 * n)), 1e-6);
  EXPECT_NEAR(d.maxError, 0.5, 1e-6);
  EXPECT_EQ(d.maxX, 7);
  EXPECT_EQ(d.maxY, 9);
  EXPECT_DOUBLE_EQ(d.shareAbove1, 1.0);      // 0.03 > 1/255 everywhere
  EXPECT_DOUBLE_EQ(d.shareAbove8, 1.0 / n);  // only the one pixel exceeds 8/255
  EXPECT_LT(d.ssim, 1.0);
  EXPECT_GT(d.ssim, 0.9);
  Image noisy = a;
  for (std::size_t p = 0; p < noisy.pixels.size(); ++p)
    noisy.pixels[p] += float((p * 7919 % 13) - 6) * 0.03f;
  EXPECT_LT(compareImages(a, noisy).ssim, d.ssim);  // structure lost costs more than an offset
}

TEST(ImageCompare, SizesMustMatch) {
  EXPECT_THROW(compareImages(Image(3, 3), Image(3, 4)), Error);
}

}  // namespace
}  // namespace volray
