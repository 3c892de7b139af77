#include "core/bricks.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

namespace volray {

namespace {

// The range of row[lo .. hi] in data units (value = origin + scale * stored, scale > 0).
template <class T>
glm::vec2 rangeOf(const T* row, int lo, int hi, double origin, double scale) {
  auto [mn, mx] = std::minmax_element(row + lo, row + hi + 1);
  return {float(origin + scale * *mn), float(origin + scale * *mx)};
}

const glm::vec2 kNoRange(std::numeric_limits<float>::max(), std::numeric_limits<float>::lowest());

void merge(glm::vec2& r, glm::vec2 o) {
  r.x = std::min(r.x, o.x);
  r.y = std::max(r.y, o.y);
}

}  // namespace

glm::ivec3 brickCount(glm::ivec3 dims, int edge) {
  return glm::max((dims + edge - 1) / edge, glm::ivec3(1));
}

BrickGridBuilder::BrickGridBuilder(glm::ivec3 dims, int edge) : dims_(dims) {
  grid_.edge = std::max(edge, 1);
  grid_.count = brickCount(dims, grid_.edge);
  const glm::ivec3 c = grid_.count;
  grid_.range.assign(std::size_t(c.x) * c.y * c.z, kNoRange);
  rx_.resize(std::size_t(c.x) * dims.y);
  ry_.resize(std::size_t(c.x) * c.y);
}

void BrickGridBuilder::addSlice(const float* slice, double origin, double scale) {
  add(slice, origin, scale);
}

void BrickGridBuilder::addSlice(const std::uint16_t* slice, double origin, double scale) {
  add(slice, origin, scale);
}

template <class T>
void BrickGridBuilder::add(const T* slice, double origin, double scale) {
  // Brick b covers index points [B b, B b + B]; samples there touch voxels B b ..
  // B b + B + 1. The ranges are separable: per z-slice, min / max along x per row, then
  // along y over those, merged into the (one or two) brick layers whose voxels hold that
  // slice; each voxel is read once per brick row that covers it, and what is kept beside
  // the grid is one slice's ranges.
  const int B = grid_.edge, k = nextSlice_++;
  const glm::ivec3 n = dims_, c = grid_.count;
  auto reach = [B](int b, int size, int& lo, int& hi) {
    lo = std::min(size - 1, B * b);
    hi = std::min(size - 1, B * b + B + 1);
  };
  // x: per (bx, j) of this slice
  for (int j = 0; j < n.y; ++j)
    for (int bx = 0; bx < c.x; ++bx) {
      int lo, hi;
      reach(bx, n.x, lo, hi);
      rx_[std::size_t(j) * c.x + bx] = rangeOf(slice + std::size_t(j) * n.x, lo, hi, origin, scale);
    }
  // y: per (bx, by) of this slice
  std::fill(ry_.begin(), ry_.end(), kNoRange);
  for (int by = 0; by < c.y; ++by) {
    int lo, hi;
    reach(by, n.y, lo, hi);
    for (int j = lo; j <= hi; ++j)
      for (int bx = 0; bx < c.x; ++bx)
        merge(ry_[std::size_t(by) * c.x + bx], rx_[std::size_t(j) * c.x + bx]);
  }
  // z: into every brick layer whose voxels hold slice k, B bz <= k <= B bz + B + 1: from
  // the first with B bz + B + 1 >= k, i.e. bz >= ceil((k - B - 1) / B) = floor((k - 2) / B)
  for (int bz = std::max(0, (k - 2) / B); bz <= std::min(c.z - 1, k / B); ++bz) {
    int lo, hi;
    reach(bz, n.z, lo, hi);
    if (k < lo || k > hi) continue;
    glm::vec2* layer = &grid_.range[std::size_t(bz) * c.y * c.x];
    for (std::size_t b = 0; b < ry_.size(); ++b) merge(layer[b], ry_[b]);
  }
}

BrickGrid BrickGridBuilder::finish() && {
  if (nextSlice_ != dims_.z)
    throw std::logic_error("brick grid: " + std::to_string(nextSlice_) + " of " +
                           std::to_string(dims_.z) + " slices given");
  return std::move(grid_);
}

BrickGrid buildBrickGrid(const Volume& v, int edge) {
  BrickGridBuilder builder(v.dims, edge);
  const std::size_t slice = std::size_t(v.dims.x) * v.dims.y;
  for (int k = 0; k < v.dims.z; ++k) {
    if (v.compact())
      builder.addSlice(&v.codes[slice * k], v.codeOrigin);
    else
      builder.addSlice(v.values.data() + slice * k);
  }
  return std::move(builder).finish();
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

std::vector<float> octantLeapDistances(const std::vector<std::uint8_t>& empty, glm::ivec3 c,
                                       int o) {
  const float far = float(std::min(std::max({c.x, c.y, c.z}), kLargestLeapDistance));
  std::vector<float> slice(empty.size());
  auto at = [&](int x, int y, int z) { return (std::size_t(z) * c.y + y) * c.x + x; };
  const glm::ivec3 s((o & 1) ? -1 : 1, (o & 2) ? -1 : 1, (o & 4) ? -1 : 1);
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
  return slice;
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
