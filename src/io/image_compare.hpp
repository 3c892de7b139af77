// Image differences on the RGB channels: RMSE, PSNR and max error through OpenImageIO's
// ImageBufAlgo::compare, the share of pixels whose worst channel differs by more than
// 1/255 and 8/255, SSIM as a perceptual metric (OpenImageIO has none; no Debian package
// offers SSIM or FLIP for C++), and a false-colour error image.
#pragma once

#include "core/image.hpp"

namespace volray {

struct ImageDifference {
  double rmse = 0, psnr = 0, maxError = 0;
  int maxX = 0, maxY = 0;  // where the largest error is
  double shareAbove1 = 0;  // of pixels, worst channel > 1/255
  double shareAbove8 = 0;  // of pixels, worst channel > 8/255
  double ssim = 1;         // mean SSIM of the luminance (Wang et al. 2004)
};

// Throws Error when the sizes differ.
ImageDifference compareImages(const Image& a, const Image& b);
// Per pixel the worst channel's |a - b| / fullScale, through a black-blue-yellow-white ramp.
Image errorImage(const Image& a, const Image& b, double fullScale);

}  // namespace volray
