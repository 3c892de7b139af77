// Image checks shared by the tests: the largest channel difference, and an image quantised
// as the 8-bit PNG writer quantises it (CONTRACT §5), so a comparison sees what a file holds.
#pragma once

#include <algorithm>
#include <cmath>

#include "core/image.hpp"

namespace volray::test {

// max |a - b| over pixels and the first `channels` channels (3: RGB, 4: RGB and alpha).
inline double maxDifference(const Image& a, const Image& b, int channels = 3) {
  double worst = 0;
  for (std::size_t p = 0; p < a.pixels.size() && p < b.pixels.size(); ++p)
    for (int c = 0; c < channels; ++c)
      worst = std::max(worst, double(std::abs(a.pixels[p][c] - b.pixels[p][c])));
  return a.pixels.size() == b.pixels.size() ? worst : INFINITY;
}

inline Image quantised8(Image im) {
  for (auto& p : im.pixels)
    for (int c = 0; c < 4; ++c)
      p[c] = float(std::floor(255.0 * std::clamp(double(p[c]), 0.0, 1.0) + 0.5) / 255.0);
  return im;
}

}  // namespace volray::test
