#include "core/bricks.hpp"

#include <algorithm>
#include <limits>

namespace volray {

BrickGrid buildBrickGrid(const Volume& v) {
  BrickGrid g;
  g.count = (v.dims + kBrickVoxels - 1) / kBrickVoxels;
  g.count = glm::max(g.count, glm::ivec3(1));
  g.range.assign(
      std::size_t(g.count.x) * g.count.y * g.count.z,
      glm::vec2(std::numeric_limits<float>::max(), std::numeric_limits<float>::lowest()));
  // Brick b covers index points [B b, B b + B]; samples there touch voxels B b - 1 .. B b + B + 2
  // (cubic reconstruction's reach), so voxel i belongs to bricks ceil((i - B - 2) / B) ..
  // floor((i + 1) / B).
  constexpr int B = kBrickVoxels;
  auto bricksOf = [&](int i, int axis, int& first, int& last) {
    int reach = i - B - 2;
    first = reach <= 0 ? 0 : (reach + B - 1) / B;
    last = std::min(g.count[axis] - 1, (i + 1) / B);
  };
  for (int k = 0; k < v.dims.z; ++k) {
    int k0, k1;
    bricksOf(k, 2, k0, k1);
    for (int j = 0; j < v.dims.y; ++j) {
      int j0, j1;
      bricksOf(j, 1, j0, j1);
      const float* row = &v.values[(std::size_t(k) * v.dims.y + j) * v.dims.x];
      for (int i = 0; i < v.dims.x; ++i) {
        int i0, i1;
        bricksOf(i, 0, i0, i1);
        float f = row[i];
        for (int bk = k0; bk <= k1; ++bk)
          for (int bj = j0; bj <= j1; ++bj)
            for (int bi = i0; bi <= i1; ++bi) {
              glm::vec2& r = g.range[(std::size_t(bk) * g.count.y + bj) * g.count.x + bi];
              r.x = std::min(r.x, f);
              r.y = std::max(r.y, f);
            }
      }
    }
  }
  return g;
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
