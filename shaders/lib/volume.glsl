// The volume texture and its frame (CONTRACT §1): world mm -> voxel index, voxels per
// axis, and the affine map from texels back to data units (value = texel * valueScale +
// valueOffset; R32F: 1 and 0, R16: the 16-bit normalised range); and the map of index-space
// differences to world gradients (CONTRACT §3). TEXTURE_UNIT_* and UNIFORM_BLOCK_* come from
// render/bindings.hpp, the one list of binding points.
#include "lib/latch.glsl"
layout(binding = TEXTURE_UNIT_VOLUME) uniform sampler3D uVolume;

struct VolumeUniforms {           // render/uniforms.hpp
  mat4 indexFromWorld;            // world mm -> voxel index (i, j, k)
  mat3 worldFromIndexGradient;    // R * diag(1 / spacing)
  vec3 dims;                      // voxels per axis
  float valueScale;
  float valueOffset;
  float gradientVolumeScale;      // the gradient texture holds grad f / this (a power of two)
  float gradientThreshold;        // |grad f| at or below it has no direction
};
layout(std140, binding = UNIFORM_BLOCK_VOLUME) uniform VolumeBlock { VolumeUniforms uVolumeUniforms; };  // uVolume: the texture
VolumeUniforms latched(VolumeUniforms u) {
  return LATCH_KEEPS ? u : VolumeUniforms(mat4(0.0), mat3(0.0), vec3(0.0), 0.0, 0.0, 0.0, 0.0);
}
VolumeUniforms gVolume = latched(uVolumeUniforms);
vec3 gInverseDims = 1.0 / gVolume.dims;  // index -> texture coordinate by a multiply

vec3 indexOf(vec3 world) { return (gVolume.indexFromWorld * vec4(world, 1.0)).xyz; }

// Voxel p's texel, p clamped to the grid (as the sampler's clamp-to-edge), and its value in
// data units.
float voxelTexel(ivec3 p) {
  return texelFetch(uVolume, clamp(p, ivec3(0), ivec3(gVolume.dims) - 1), 0).r;
}
float voxelValue(ivec3 p) { return voxelTexel(p) * gVolume.valueScale + gVolume.valueOffset; }
