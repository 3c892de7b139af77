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
  return d;
}

Image errorImage(const Image& a, const Image& b, double fullScale) {
  Image out(a.width, a.height);
  for (std::size_t p = 0; p < a.pixels.size(); ++p) {
    float x = float(std::clamp(worstChannel(a.pixels[p], b.pixels[p]) / fullScale, 0.0, 1.0));
    // black -> blue -> yellow -> white, monotone in luminance
    glm::vec3 c = x < 0.33f ? glm::mix(glm::vec3(0), glm::vec3(0.1f, 0.2f, 0.9f), x / 0.33f)
                  : x < 0.66f
                      ? glm::mix(glm::vec3(0.1f, 0.2f, 0.9f), glm::vec3(1.0f, 0.85f, 0.1f), (x - 0.33f) / 0.33f)
                      : glm::mix(glm::vec3(1.0f, 0.85f, 0.1f), glm::vec3(1.0f), (x - 0.66f) / 0.34f);
    out.pixels[p] = glm::vec4(c, 1.0f);
  }
  return out;
}

}  // namespace volray
