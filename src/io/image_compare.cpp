#include "io/image_compare.hpp"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace volray {

namespace {

OIIO::ImageBuf toBuffer(const Image& im) {
  OIIO::ImageSpec spec(im.width, im.height, 4, OIIO::TypeDesc::FLOAT);
  OIIO::ImageBuf buf(spec);
  buf.set_pixels(OIIO::ROI::All(), OIIO::TypeDesc::FLOAT, im.pixels.data());
  return buf;
}

double worstChannel(const glm::vec4& a, const glm::vec4& b) {
  return std::max({std::abs(a.r - b.r), std::abs(a.g - b.g), std::abs(a.b - b.b)});
}

// Mean SSIM (Wang, Bovik, Sheikh & Simoncelli 2004) of the Rec. 709 luminance, with their
// 11 x 11 Gaussian window (sigma 1.5), K1 = 0.01, K2 = 0.03 and a dynamic range of 1.
double meanSsim(const Image& a, const Image& b) {
  const int W = a.width, H = a.height, r = 5;
  auto luma = [](const glm::vec4& p) {
    return 0.2126 * std::clamp(double(p.r), 0.0, 1.0) + 0.7152 * std::clamp(double(p.g), 0.0, 1.0) +
           0.0722 * std::clamp(double(p.b), 0.0, 1.0);
  };
  std::vector<double> x(a.pixels.size()), y(b.pixels.size());
  for (std::size_t p = 0; p < x.size(); ++p) x[p] = luma(a.pixels[p]), y[p] = luma(b.pixels[p]);
  double g[2 * r + 1], gsum = 0;
  for (int k = -r; k <= r; ++k) gsum += g[k + r] = std::exp(-k * k / (2 * 1.5 * 1.5));
  for (double& w : g) w /= gsum;
  // Separable blur of a field, clamped at the borders.
  auto blur = [&](const std::vector<double>& f) {
    std::vector<double> tmp(f.size()), out(f.size());
    for (int j = 0; j < H; ++j)
      for (int i = 0; i < W; ++i) {
        double s = 0;
        for (int k = -r; k <= r; ++k)
          s += g[k + r] * f[std::size_t(j) * W + std::clamp(i + k, 0, W - 1)];
        tmp[std::size_t(j) * W + i] = s;
      }
    for (int j = 0; j < H; ++j)
      for (int i = 0; i < W; ++i) {
        double s = 0;
        for (int k = -r; k <= r; ++k)
          s += g[k + r] * tmp[std::size_t(std::clamp(j + k, 0, H - 1)) * W + i];
        out[std::size_t(j) * W + i] = s;
      }
    return out;
  };
  std::vector<double> xx(x.size()), yy(x.size()), xy(x.size());
  for (std::size_t p = 0; p < x.size(); ++p)
    xx[p] = x[p] * x[p], yy[p] = y[p] * y[p], xy[p] = x[p] * y[p];
  auto mx = blur(x), my = blur(y), sxx = blur(xx), syy = blur(yy), sxy = blur(xy);
  const double C1 = 0.01 * 0.01, C2 = 0.03 * 0.03;
  double sum = 0;
  for (std::size_t p = 0; p < x.size(); ++p) {
    double vx = sxx[p] - mx[p] * mx[p], vy = syy[p] - my[p] * my[p], cxy = sxy[p] - mx[p] * my[p];
    sum += ((2 * mx[p] * my[p] + C1) * (2 * cxy + C2)) /
           ((mx[p] * mx[p] + my[p] * my[p] + C1) * (vx + vy + C2));
  }
  return sum / x.size();
}

}  // namespace

ImageDifference compareImages(const Image& a, const Image& b) {
  if (a.width != b.width || a.height != b.height)
    throw Error("compare", "the images differ in size: " + std::to_string(a.width) + "x" +
                               std::to_string(a.height) + " and " + std::to_string(b.width) + "x" +
                               std::to_string(b.height));
  OIIO::ImageBuf A = toBuffer(a), B = toBuffer(b);
  OIIO::ROI rgb(0, a.width, 0, a.height, 0, 1, 0, 3);
  auto r = OIIO::ImageBufAlgo::compare(A, B, 1.0f, 1.0f, rgb);
  ImageDifference d;
  d.rmse = r.rms_error;
  d.psnr = r.PSNR;
  d.maxError = r.maxerror;
  d.maxX = r.maxx;
  d.maxY = r.maxy;
  std::size_t above1 = 0, above8 = 0;
  for (std::size_t p = 0; p < a.pixels.size(); ++p) {
    double e = worstChannel(a.pixels[p], b.pixels[p]);
    above1 += e > 1.0 / 255.0;
    above8 += e > 8.0 / 255.0;
  }
  d.shareAbove1 = double(above1) / a.pixels.size();
  d.shareAbove8 = double(above8) / a.pixels.size();
  d.ssim = meanSsim(a, b);
  return d;
}

Image errorImage(const Image& a, const Image& b, double fullScale) {
  Image out(a.width, a.height);
  for (std::size_t p = 0; p < a.pixels.size(); ++p) {
    float x = float(std::clamp(worstChannel(a.pixels[p], b.pixels[p]) / fullScale, 0.0, 1.0));
    // black -> blue -> yellow -> white, monotone in luminance
    glm::vec3 c =
        x < 0.33f   ? glm::mix(glm::vec3(0), glm::vec3(0.1f, 0.2f, 0.9f), x / 0.33f)
        : x < 0.66f ? glm::mix(glm::vec3(0.1f, 0.2f, 0.9f), glm::vec3(1.0f, 0.85f, 0.1f),
                               (x - 0.33f) / 0.33f)
                    : glm::mix(glm::vec3(1.0f, 0.85f, 0.1f), glm::vec3(1.0f), (x - 0.66f) / 0.34f);
    out.pixels[p] = glm::vec4(c, 1.0f);
  }
  return out;
}

}  // namespace volray
