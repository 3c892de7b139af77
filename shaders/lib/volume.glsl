// The volume texture and its frame (CONTRACT §1): world mm -> voxel index, voxels per
// axis, and the affine map from texels back to data units (value = texel * uValueScale +
// uValueOffset; R32F: 1 and 0, R16: the 16-bit normalised range). TEXTURE_UNIT_* come from
// render/texture_units.hpp, the one list of texture units.
#include "lib/latch.glsl"
layout(binding = TEXTURE_UNIT_VOLUME) uniform sampler3D uVolume;
uniform mat4 uIndexFromWorld;  // world mm -> voxel index (i, j, k)
mat4 gIndexFromWorld;
uniform vec3 uDims;            // voxels per axis
vec3 gDims;
vec3 gInverseDims;  // 1 / dims: index -> texture coordinate by a multiply
uniform float uValueScale;
float gValueScale;
uniform float uValueOffset;
float gValueOffset;

vec3 indexOf(vec3 world) { return (gIndexFromWorld * vec4(world, 1.0)).xyz; }

// Voxel p's texel, p clamped to the grid (as the sampler's clamp-to-edge), and its value in
// data units.
float voxelTexel(ivec3 p) { return texelFetch(uVolume, clamp(p, ivec3(0), ivec3(gDims) - 1), 0).r; }
float voxelValue(ivec3 p) { return voxelTexel(p) * gValueScale + gValueOffset; }

// The uniforms above, latched into their copies (lib/latch.glsl).
void latchVolume() {
  gIndexFromWorld = latched(uIndexFromWorld);
  gDims = latched(uDims);
  gInverseDims = 1.0 / gDims;
  gValueScale = latched(uValueScale);
  gValueOffset = latched(uValueOffset);
}
