// The coarse grid of bricks that empty-space skipping walks (shaders/lib/skip.glsl): per
// brick of kBrickVoxels^3 voxels, the range of f over every voxel a sample inside it can
// touch, and, for a transfer function, whether every sample in it is transparent. Plain C++.
#pragma once

#include <cstdint>
#include <glm/glm.hpp>
#include <vector>

#include "core/transfer_function.hpp"
#include "core/volume.hpp"

namespace volray {

inline constexpr int kBrickVoxels = 8;
// MIP / MinIP's finer grid: their runs of segments ask a 2 x 2 x 2 block of these, so a
// run's range is bounded over 8^3 voxels (shaders/lib/extremum.glsl).
inline constexpr int kExtremumBrickVoxels = 4;

struct BrickGrid {
  int edge = kBrickVoxels;       // voxels per brick edge, B
  glm::ivec3 count{0};           // bricks per axis
  std::vector<glm::vec2> range;  // (min, max) of f per brick, x fastest
};

// Bricks per axis of a grid of `edge` voxels a brick over `dims` voxels.
glm::ivec3 brickCount(glm::ivec3 dims, int edge);

// Brick b covers index points [B b, B b + B] per axis. Nearest and trilinear samples there
// read voxels B b .. B b + B + 1, the voxels of their cells: the ranges cover those. One
// pass over the voxels (each read once per brick that covers it).
BrickGrid buildBrickGrid(const Volume& volume, int edge = kBrickVoxels);

// The same grid from z-slices given in order (x fastest), value = origin + scale * stored:
// from a volume's storage or from texels read back a slab at a time, so that no second
// copy of the voxels is needed.
class BrickGridBuilder {
 public:
  BrickGridBuilder(glm::ivec3 dims, int edge);
  void addSlice(const float* slice, double origin = 0, double scale = 1);
  void addSlice(const std::uint16_t* slice, double origin, double scale = 1);
  // Throws std::logic_error unless every slice was given.
  BrickGrid finish() &&;

 private:
  template <class T>
  void add(const T* slice, double origin, double scale);
  glm::ivec3 dims_;
  BrickGrid grid_;
  std::vector<glm::vec2> rx_, ry_;  // one slice's ranges along x, then over y
  int nextSlice_ = 0;
};

// For cubic B-splines, which read one voxel more on each side: each brick's range merged
// with its 26 neighbours' (which hold those voxels). Wider than needed, never too narrow.
BrickGrid mergedWithNeighbours(const BrickGrid& grid);

// Each brick's range merged with those of the bricks one step up in x, y and z (the
// 2 x 2 x 2 block it is the low corner of): a run of segments whose samples span less than
// one brick edge per axis lies in the block of the brick holding its lowest corner.
BrickGrid mergedWithUpperNeighbours(const BrickGrid& grid);

// Brick k is empty (1) when the opacity the shader can see for any value in its range
// (widened by `margin`: a TF table texel and a pre-integration node, so that filtering
// between table entries cannot reach an opaque value) is exactly 0: then every segment in
// it has alpha 0 and skipping it leaves the image unchanged.
std::vector<std::uint8_t> emptyBricks(const BrickGrid& grid, const TransferFunction& tf,
                                      double margin);

// The largest whole number a half float holds with every smaller one (2^11): the leap
// texture is R16F, and a distance rounded up would leap a brick that is not empty.
inline constexpr int kLargestLeapDistance = 2048;

// Leap distances by octant (the anisotropic Chebyshev distance of Deakin & Knackstedt
// 2020, "Efficient ray casting of volumetric images using distance maps for empty space
// skipping"): a ray whose index direction has the signs s (octant o: bit a set where
// component a is negative) only meets bricks ahead of it, so for each octant and brick p,
// D_o(p) = 0 where p is not empty, else the largest D such that every brick p + s v,
// v in [0, D - 1]^3, is empty (bricks beyond the grid count as empty). The box a ray
// leaps reaches D - 1 bricks ahead on every axis and none behind: for a ray heading into
// open space much further than the symmetric box of the chessboard distance, which must
// also hold the bricks behind. One sweep per octant, against s (D_o(p) = 1 + the least
// D_o of the 7 neighbours p + s e, e in {0, 1}^3 \ 0: exact for this metric); capped at
// the grid's largest count and at kLargestLeapDistance. Octant o (0..7) a call: the
// texture stacks them along z, uploaded one at a time.
std::vector<float> octantLeapDistances(const std::vector<std::uint8_t>& empty, glm::ivec3 count,
                                       int octant);

// The largest opacity of the piecewise-linear TF over [lo, hi] (exact: the ends and the
// control points inside).
double maxOpacity(const TransferFunction& tf, double lo, double hi);

}  // namespace volray
