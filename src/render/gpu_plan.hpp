// The GPU's plan for a resolved frame: every decision only the ray caster makes (which
// derived textures it builds, which walk the shader takes, how it skips empty space). The
// Frame (core/frame.hpp) holds what an image means, which the CPU reference reads too; the
// plan holds how this renderer computes it on llvmpipe and on GPUs. `plan` is the one
// place these are decided: the shader variant (render/shader_variant.cpp), the derived
// textures (render/volume_gpu.cpp) and the draw read them from here.
#pragma once

#include <array>
#include <cstddef>
#include <glm/glm.hpp>

#include "core/frame.hpp"

namespace volray {

struct GpuPlan {
  // A texture of per-voxel gradients (precomputed or Sobel) instead of central
  // differences, or the same texture holding f too (fieldWithGradient).
  bool gradientVolume = false;
  // The per-voxel gradient that texture holds: precomputed (central differences) or Sobel.
  GradientSource gradientVolumeSource = GradientSource::precomputed;
  // The gradient texture holds f too, RGBA32F (world grad f, f): a frame that takes the
  // gradient (central or precomputed) of a trilinear field that is not masked, up to
  // kFieldWithGradientVoxels. Central differences of a trilinear field, one voxel apart,
  // are the trilinear interpolation of the voxels' central differences (CONTRACT §3), so
  // one fetch gives the gradient that six samples would.
  bool fieldWithGradient = false;
  // And the walk takes f from that fetch too, shading each segment as it goes instead of
  // deferring: post-interpolative emission-absorption compositing, which classifies at the
  // midpoint it shades at.
  bool samplesFieldWithGradient = false;
  // The volume classified per voxel (pre-interpolative classification).
  bool classifiedVolume = false;
  bool preintegrationTable = false;
  // The TF corrected for a segment of the step's length: post-interpolative compositing.
  bool segmentTable = false;
  bool earlyTermination = false;
  // Compositing whose segments have a costly part after classification (a normal, shading,
  // the scattered source): the walk classifies first and blends only the segments that are
  // not zero, in a second loop (shaders/raycast.frag, DEFERRED_BLEND).
  bool defersBlend = false;
  // The brick grid of empty-space skipping (compositing, the isosurface, MIP and MinIP).
  bool emptySpaceSkipping = false;
  // MIP / MinIP's skipping, which asks the ranges of blocks of the fine brick grid.
  bool skipsByExtremum = false;
  // Skipping by leap distances per octant (core/bricks.hpp): compositing and its shadow
  // rays; the isosurface skips by value ranges, MIP / MinIP by their blocks' ranges.
  bool skipsByLeapDistance = false;
  // The texture of which voxels are finite (CONTRACT §11): the volume has NaN or inf voxels.
  bool validityMask = false;
  // The light volume of single scattering's shadows (CONTRACT §10).
  bool lightVolume = false;
  // The layers (CONTRACT §12) whose grid is the first volume's texture's: the shader takes
  // the first volume's transform and dims for them (shaders/lib/layers.glsl).
  std::array<bool, kMaxLayers> layerOnFirstGrid{};
};

// The most voxels for which a shaded frame holds f with its gradient (16 bytes a voxel: at
// most 128 MiB more, the CT's 113 MB); a larger volume takes six samples per gradient, as
// memory matters more there (docs/performance.md: a 512^3 render holds 2x its voxel bytes).
inline constexpr std::size_t kFieldWithGradientVoxels = std::size_t(1) << 23;

// The plan of `frame` over a volume of `voxelCount` voxels (the volume the frame was
// resolved against, before any resampling for the GPU's limits).
GpuPlan plan(const Frame& frame, std::size_t voxelCount);
inline GpuPlan plan(const Frame& frame, const Volume& volume) {
  return plan(frame, volume.voxelCount());
}
// The plan with each layer's layerOnFirstGrid: its dims are `dims` and its index-from-world
// transform is `indexFromWorld` (to 1e-9 of each entry), the first volume's texture's.
GpuPlan planOnGrid(const Frame& frame, std::size_t voxelCount, glm::ivec3 dims,
                   const glm::dmat4& indexFromWorld);

}  // namespace volray
