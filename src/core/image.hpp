// A linear-RGB image with alpha, top row first (CONTRACT §5): pixel (i, j), i to the right,
// j down from the top.
#pragma once

#include <algorithm>
#include <cmath>
#include <glm/glm.hpp>
#include <vector>

namespace volray {

struct Image {
  int width = 0, height = 0;
  std::vector<glm::vec4> pixels;  // (L.r, L.g, L.b, alpha), row-major from the top

  Image() = default;
  Image(int w, int h) : width(w), height(h), pixels(std::size_t(w) * h, glm::vec4(0)) {}
  glm::vec4& at(int i, int j) { return pixels[std::size_t(j) * width + i]; }
  const glm::vec4& at(int i, int j) const { return pixels[std::size_t(j) * width + i]; }
};

// A channel in [0, 1] (clamped) as the nearest code of 0 .. maxCode: what an 8-bit (255) or
// 16-bit (65535) file or texture holds.
inline double quantised(double value, double maxCode) {
  return std::floor(maxCode * std::clamp(value, 0.0, 1.0) + 0.5);
}

}  // namespace volray
