// A volume on a coarser grid over the same box: what the ray caster shows when the grid is
// larger than the GPU takes (GL_MAX_3D_TEXTURE_SIZE). Per axis that shrinks from n to
// n' voxels the new spacing is r = (n - 1) / (n' - 1) old voxels, so the first and last
// voxel centres stay where they were, and each new voxel is the mean of ceil(r) trilinear
// taps spread evenly over its own width r (a box prefilter: no aliasing of detail finer
// than the new grid). A new voxel is masked (CONTRACT §11) when a tap touches a masked one.
#pragma once

#include <glm/glm.hpp>

#include "core/volume.hpp"

namespace volray {

// `dims`: at most v.dims per axis, at least 2 where v.dims is (1 stays 1). Finalized.
Volume resampled(const Volume& v, glm::ivec3 dims);

// The grid resampled() should make for `maxSize` voxels per axis: v.dims clamped to it.
glm::ivec3 dimsWithin(const Volume& v, int maxSize);

}  // namespace volray
