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

// Brick b covers index points [B b, B b + B] per axis. Nearest and trilinear samples there
// read voxels B b .. B b + B + 1, the voxels of their cells: the ranges cover those. One
// pass over the voxels (each read once per brick that covers it).
BrickGrid buildBrickGrid(const Volume& volume, int edge = kBrickVoxels);

// For cubic B-splines, which read one voxel more on each side: each brick's range merged
// with its 26 neighbours' (which hold those voxels). Wider than needed, never too narrow.
BrickGrid mergedWithNeighbours(const BrickGrid& grid);

// Each brick's range merged with those of the bricks one step up in x, y and z (the
// 2 x 2 x 2 block it is the low corner of): a run of segments whose samples span less than
// one brick edge per axis lies in the block of the brick holding its lowest corner.
BrickGrid mergedWithUpperNeighbours(const BrickGrid& grid);

// The grid of bricks twice the edge: brick b's range is that of the fine bricks 2b and
// 2b + 1 per axis, which read the same voxels (2B b .. 2B b + 2B + 1). Equal to
// buildBrickGrid(volume, 2B) without a second pass over the voxels.
BrickGrid coarsenedByTwo(const BrickGrid& fine);

// Brick k is empty (1) when the opacity the shader can see for any value in its range
// (widened by `margin`: a TF table texel and a pre-integration node, so that filtering
// between table entries cannot reach an opaque value) is exactly 0: then every segment in
// it has alpha 0 and skipping it leaves the image unchanged.
std::vector<std::uint8_t> emptyBricks(const BrickGrid& grid, const TransferFunction& tf,
                                      double margin);

// The chessboard distance, in bricks, from each brick to the nearest brick that is not
// empty (0 for those; bricks beyond the grid count as empty). Every brick within D - 1 of
// a brick at distance D is empty, so a ray there may leap the whole box of them at once.
// Two chamfer passes over the 26-neighbourhood with unit weights, exact for this metric
// (Rosenfeld & Pfaltz 1966); where no brick is occupied, the grid's largest count.
std::vector<float> leapDistances(const std::vector<std::uint8_t>& empty, glm::ivec3 count);

// The largest opacity of the piecewise-linear TF over [lo, hi] (exact: the ends and the
// control points inside).
double maxOpacity(const TransferFunction& tf, double lo, double hi);

}  // namespace volray
