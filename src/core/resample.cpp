#include "core/resample.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/error.hpp"

namespace volray {

namespace {

// One axis: `in` on grid `from` becomes `out` on `from` with axis a of n' voxels.
void resampleAxis(const std::vector<float>& in, const std::vector<std::uint8_t>& inValid,
                  glm::ivec3 from, int a, int n2, std::vector<float>& out,
                  std::vector<std::uint8_t>& outValid) {
  const int n = from[a];
  glm::ivec3 to = from;
  to[a] = n2;
  const double r = n2 > 1 ? double(n - 1) / double(n2 - 1) : 0.0;
  const int taps = std::max(1, int(std::ceil(r)));
  // Strides of the axis and of the rest, in the input and the output.
  const std::size_t stride =
      a == 0 ? 1 : (a == 1 ? std::size_t(from.x) : std::size_t(from.x) * from.y);
  const std::size_t count = std::size_t(to.x) * to.y * to.z;
  out.assign(count, 0.0f);
  if (!inValid.empty()) outValid.assign(count, 1);
  for (std::size_t o = 0; o < count; ++o) {
    glm::ivec3 p(int(o % to.x), int(o / to.x % to.y), int(o / (std::size_t(to.x) * to.y)));
    const int i2 = p[a];
    p[a] = 0;
    const std::size_t base = (std::size_t(p.z) * from.y + p.y) * from.x + p.x;
    double sum = 0;
    bool valid = true;
    for (int m = 0; m < taps; ++m) {
      double x = std::clamp(i2 * r + ((m + 0.5) / taps - 0.5) * r, 0.0, double(n - 1));
      int i = std::min(int(x), n - 2 < 0 ? 0 : n - 2);
      double t = n > 1 ? x - i : 0.0;
      std::size_t lo = base + std::size_t(i) * stride, hi = n > 1 ? lo + stride : lo;
      sum += (1 - t) * in[lo] + t * in[hi];
      if (!inValid.empty() && ((t < 1 && !inValid[lo]) || (t > 0 && !inValid[hi]))) valid = false;
    }
    out[o] = float(sum / taps);
    if (!inValid.empty()) outValid[o] = valid;
  }
}

}  // namespace

glm::ivec3 dimsWithin(const Volume& v, int maxSize) {
  return glm::min(v.dims, glm::ivec3(maxSize));
}

Volume resampled(const Volume& v, glm::ivec3 dims) {
  for (int a = 0; a < 3; ++a)
    if (dims[a] > v.dims[a] || dims[a] < std::min(v.dims[a], 2))
      throw Error("resample", "a grid must shrink to at least 2 voxels per axis");
  std::vector<float> values(v.storedCount());
  for (std::size_t n = 0; n < values.size(); ++n) values[n] = v.value(n);
  std::vector<std::uint8_t> valid = v.finite;
  glm::ivec3 grid = v.dims;
  Volume w;
  w.spacing = v.spacing;
  for (int a = 0; a < 3; ++a) {
    if (dims[a] == grid[a]) continue;
    std::vector<float> out;
    std::vector<std::uint8_t> outValid;
    resampleAxis(values, valid, grid, a, dims[a], out, outValid);
    w.spacing[a] = v.spacing[a] * double(grid[a] - 1) / double(dims[a] - 1);
    grid[a] = dims[a];
    values = std::move(out);
    valid = std::move(outValid);
  }
  w.dims = grid;
  w.origin = v.origin;
  w.direction = v.direction;
  w.storedType = v.storedType;
  w.components = v.components, w.componentShown = v.componentShown;
  w.frames = v.frames, w.frameShown = v.frameShown;
  w.values = std::move(values);
  w.finite = std::move(valid);
  w.nanCount = v.nanCount, w.positiveInfCount = v.positiveInfCount;
  w.negativeInfCount = v.negativeInfCount;
  w.finalize("resampled volume");
  return w;
}

}  // namespace volray
