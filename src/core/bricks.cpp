#include "core/bricks.hpp"

#include <algorithm>
#include <limits>

namespace volray {

namespace {

// The range of row[lo .. hi] in data units (value = origin + stored).
template <class T>
glm::vec2 rangeOf(const T* row, int lo, int hi, double origin) {
  auto [mn, mx] = std::minmax_element(row + lo, row + hi + 1);
  return {float(origin + *mn), float(origin + *mx)};
}

}  // namespace

BrickGrid buildBrickGrid(const Volume& v, int edge) {
  // Brick b covers index points [B b, B b + B]; samples there touch voxels B b ..
  // B b + B + 1. The ranges are separable: per z-slice, min / max along x per row, then
  // along y over those, merged into the (one or two) brick layers whose voxels hold that
  // slice; each voxel is read once per brick row that covers it, and what is kept beside
  // the grid is one slice's ranges.
  const int B = std::max(edge, 1);
  BrickGrid g;
  g.edge = B;
  g.count = glm::max((v.dims + B - 1) / B, glm::ivec3(1));
  const glm::ivec3 n = v.dims, c = g.count;
  auto reach = [B](int b, int size, int& lo, int& hi) {
    lo = std::min(size - 1, B * b);
    hi = std::min(size - 1, B * b + B + 1);
  };
  using Range = glm::vec2;
  const Range empty(std::numeric_limits<float>::max(), std::numeric_limits<float>::lowest());
  auto merge = [](Range& r, Range o) {
    r.x = std::min(r.x, o.x);
    r.y = std::max(r.y, o.y);
  };
  g.range.assign(std::size_t(c.x) * c.y * c.z, empty);
  std::vector<Range> rx(std::size_t(c.x) * n.y), ry(std::size_t(c.x) * c.y);
  for (int k = 0; k < n.z; ++k) {
    // x: per (bx, j) of this slice
    for (int j = 0; j < n.y; ++j) {
      const std::size_t row = (std::size_t(k) * n.y + j) * n.x;
      for (int bx = 0; bx < c.x; ++bx) {
        int lo, hi;
        reach(bx, n.x, lo, hi);
        rx[std::size_t(j) * c.x + bx] = v.compact() ? rangeOf(&v.codes[row], lo, hi, v.codeOrigin)
                                                    : rangeOf(&v.values[row], lo, hi, 0.0);
      }
    }
    // y: per (bx, by) of this slice
    std::fill(ry.begin(), ry.end(), empty);
    for (int by = 0; by < c.y; ++by) {
      int lo, hi;
      reach(by, n.y, lo, hi);
      for (int j = lo; j <= hi; ++j)
        for (int bx = 0; bx < c.x; ++bx)
          merge(ry[std::size_t(by) * c.x + bx], rx[std::size_t(j) * c.x + bx]);
    }
    // z: into every brick layer whose voxels hold slice k, B bz <= k <= B bz + B + 1: from
    // the first with B bz + B + 1 >= k, i.e. bz >= ceil((k - B - 1) / B) = floor((k - 2) / B)
    for (int bz = std::max(0, (k - 2) / B); bz <= std::min(c.z - 1, k / B); ++bz) {
      int lo, hi;
      reach(bz, n.z, lo, hi);
      if (k < lo || k > hi) continue;
      Range* layer = &g.range[std::size_t(bz) * c.y * c.x];
      for (std::size_t b = 0; b < ry.size(); ++b) merge(layer[b], ry[b]);
    }
  }
  return g;
}

namespace {

// Each brick's range merged with those of the bricks at offsets lo .. hi per axis that lie
// in the grid.
BrickGrid mergedOver(const BrickGrid& grid, int lo, int hi) {
  BrickGrid merged = grid;
  const glm::ivec3 c = grid.count;
  auto at = [&](int x, int y, int z) { return (std::size_t(z) * c.y + y) * c.x + x; };
  for (int z = 0; z < c.z; ++z)
    for (int y = 0; y < c.y; ++y)
      for (int x = 0; x < c.x; ++x) {
        glm::vec2& r = merged.range[at(x, y, z)];
        for (int nz = std::max(0, z + lo); nz <= std::min(c.z - 1, z + hi); ++nz)
          for (int ny = std::max(0, y + lo); ny <= std::min(c.y - 1, y + hi); ++ny)
            for (int nx = std::max(0, x + lo); nx <= std::min(c.x - 1, x + hi); ++nx) {
              glm::vec2 o = grid.range[at(nx, ny, nz)];
              r = glm::vec2(std::min(r.x, o.x), std::max(r.y, o.y));
            }
      }
  return merged;
}

}  // namespace

BrickGrid mergedWithNeighbours(const BrickGrid& grid) {
  return mergedOver(grid, -1, 1);
}

BrickGrid mergedWithUpperNeighbours(const BrickGrid& grid) {
  return mergedOver(grid, 0, 1);
}

BrickGrid coarsenedByTwo(const BrickGrid& fine) {
  BrickGrid block = mergedWithUpperNeighbours(fine), coarse;
  coarse.edge = 2 * fine.edge;
  coarse.count = (fine.count + 1) / 2;
  const glm::ivec3 c = coarse.count, f = fine.count;
  coarse.range.resize(std::size_t(c.x) * c.y * c.z);
  for (int z = 0; z < c.z; ++z)
    for (int y = 0; y < c.y; ++y)
      for (int x = 0; x < c.x; ++x)
        coarse.range[(std::size_t(z) * c.y + y) * c.x + x] =
            block.range[(std::size_t(2 * z) * f.y + 2 * y) * f.x + 2 * x];
  return coarse;
}

std::vector<float> octantLeapDistances(const std::vector<std::uint8_t>& empty, glm::ivec3 c) {
  const float far = float(std::max({c.x, c.y, c.z}));
  const std::size_t n = empty.size();
  std::vector<float> d(8 * n);
  auto at = [&](int x, int y, int z) { return (std::size_t(z) * c.y + y) * c.x + x; };
  for (int o = 0; o < 8; ++o) {
    const glm::ivec3 s((o & 1) ? -1 : 1, (o & 2) ? -1 : 1, (o & 4) ? -1 : 1);
    float* slice = d.data() + o * n;
    // Against s, so that the neighbours ahead (p + s e) come first.
    for (int i = 0; i < c.z; ++i)
      for (int j = 0; j < c.y; ++j)
        for (int k = 0; k < c.x; ++k) {
          int x = s.x > 0 ? c.x - 1 - k : k, y = s.y > 0 ? c.y - 1 - j : j,
              z = s.z > 0 ? c.z - 1 - i : i;
          float& here = slice[at(x, y, z)];
          if (!empty[at(x, y, z)]) {
            here = 0;
            continue;
          }
          float least = far;  // no neighbour ahead inside the grid: open space
          for (int e = 1; e < 8; ++e) {
            int nx = x + ((e & 1) ? s.x : 0), ny = y + ((e & 2) ? s.y : 0),
                nz = z + ((e & 4) ? s.z : 0);
            if (nx < 0 || ny < 0 || nz < 0 || nx >= c.x || ny >= c.y || nz >= c.z) continue;
            least = std::min(least, slice[at(nx, ny, nz)]);
          }
          here = std::min(far, least + 1.0f);
        }
  }
  return d;
}

double maxOpacity(const TransferFunction& tf, double lo, double hi) {
  double m = std::max(tf.opacityAt(lo), tf.opacityAt(hi));
  for (const OpacityPoint& p : tf.opacity)
    if (p.x >= lo && p.x <= hi) m = std::max(m, p.a);
  return m;
}

std::vector<std::uint8_t> emptyBricks(const BrickGrid& grid, const TransferFunction& tf,
                                      double margin) {
  std::vector<std::uint8_t> empty(grid.range.size());
  for (std::size_t b = 0; b < empty.size(); ++b)
    empty[b] = maxOpacity(tf, grid.range[b].x - margin, grid.range[b].y + margin) == 0 ? 1 : 0;
  return empty;
}

}  // namespace volray
