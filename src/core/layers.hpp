// The volumes of a frame beyond the first (CONTRACT §12), resolved: each is sampled in its
// own index coordinates along the one world ray and is a medium of its own, mixed with
// the first volume's at every sample by the rule for overlapping media:
//   kappa = sum_i kappa_i,   c = sum_i kappa_i c_i / kappa,
// each c_i shaded with its own volume's gradient. A label map in `tint` mode is no
// medium: it colours the first volume's samples. The CPU reference (core/reference.cpp)
// evaluates these functions; the GPU's shaders/lib/layers.glsl computes the same.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/labels.hpp"
#include "core/scene.hpp"
#include "core/transfer_function.hpp"
#include "core/volume.hpp"

namespace volray {

struct FrameLayer {
  std::shared_ptr<const Volume> volume;
  std::string source;  // the file, for messages
  bool isLabels = false;
  // An intensity volume's TF, its opacity factor applied (the unit distance divided by it:
  // kappa = -ln(1 - a) / u scales by the factor).
  TransferFunction tf;
  // A label map's entries: every value the volume holds, resolved (colour, opacity at
  // unitDistance with the factor applied, visibility), sorted by value.
  LabelTable labels;
  LabelMode mode = LabelMode::medium;
  LabelInterpolation interpolation = LabelInterpolation::vote;
  double unitDistance = 1;  // mm

  // Extinction per mm of a label entry (0 where it is hidden; +inf where its opacity is 1).
  double extinction(const LabelEntry& e) const;
  bool operator==(const FrameLayer& o) const {
    return volume == o.volume && isLabels == o.isLabels && tf == o.tf && labels == o.labels &&
           mode == o.mode && interpolation == o.interpolation && unitDistance == o.unitDistance;
  }
};

// The label map's reconstruction at index-space point x (CONTRACT §12): the label whose
// trilinear weights over the 8 voxels around x sum highest (ties: the smaller value), or
// the nearest voxel's; `indicator` is that label's trilinear indicator (its summed weight)
// and `gradient` the indicator's gradient in index space (the trilinear interpolant's
// derivative), which shades it. Outside the box of voxel centres: label 0.
// The label of a label map's non-finite voxels (CONTRACT §12): none of the table's, larger
// than every label (so it loses the vote's ties), never drawn.
inline constexpr int kNoLabel = kMaxLabelValue + 1;
// The label of voxel (i, j, k), clamped to the grid (edges repeat, as clamp-to-edge), and
// kNoLabel where the voxel is not finite: the reference's vote and the GPU's stencil alike.
int voxelLabel(const Volume& labels, int i, int j, int k);
struct LabelSample {
  int label = 0;
  double indicator = 0;
  glm::dvec3 gradient{0.0};
};
LabelSample labelAt(const Volume& labels, const glm::dvec3& x, LabelInterpolation interpolation);

// True where index point x lies in the box of voxel centres (a layer is empty outside it).
bool insideVoxelBox(const Volume& v, const glm::dvec3& x);

// Which bricks of a grid over the first volume a layer's medium may reach (1), for
// empty-space skipping with several volumes (a brick may be passed only where every
// volume is empty): `indexFromWorld` is the first volume's grid, whose brick b covers index
// points [edge b, edge b + edge]. A layer voxel reaches the samples within one voxel of it
// (their reconstruction reads it); it counts where its label is drawn (a label map) or
// where the TF's opacity over the value range of the voxels reaching a brick, widened by
// `margin`, is not 0 (an intensity volume). A tint reaches none (it is no medium).
std::vector<std::uint8_t> layerOccupancy(const FrameLayer& layer, const glm::dmat4& indexFromWorld,
                                         int edge, glm::ivec3 count, double margin);

// The frame's layers for the scene's (visible) volumes after the first: `volumes[k]` is
// scene.layers[k]'s volume. Label tables are read here; errors name the scene's field.
std::vector<FrameLayer> resolveLayers(const Scene& scene,
                                      const std::vector<std::shared_ptr<const Volume>>& volumes);
// The same with every volume shown and at opacity 1, for a caller that applies each one's
// `visible` and `opacity` itself (the viewer's volumes panel edits them; the slices weigh
// their colours by them).
std::vector<FrameLayer> resolveLayersAtFullOpacity(
    const Scene& scene, const std::vector<std::shared_ptr<const Volume>>& volumes);

}  // namespace volray
