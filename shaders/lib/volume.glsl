// The volume texture and its frame (CONTRACT §1): world mm -> voxel index, voxels per
// axis, and the affine map from texels back to data units (value = texel * uValueScale +
// uValueOffset; R32F: 1 and 0, R16: the 16-bit normalised range). TEXTURE_UNIT_* come from
// render/texture_units.hpp, the one list of texture units.
layout(binding = TEXTURE_UNIT_VOLUME) uniform sampler3D uVolume;
uniform mat4 uIndexFromWorld;  // world mm -> voxel index (i, j, k)
uniform vec3 uDims;            // voxels per axis
uniform float uValueScale;
uniform float uValueOffset;

vec3 indexOf(vec3 world) { return (uIndexFromWorld * vec4(world, 1.0)).xyz; }

// Voxel p's texel, p clamped to the grid (as the sampler's clamp-to-edge), and its value in
// data units.
float voxelTexel(ivec3 p) { return texelFetch(uVolume, clamp(p, ivec3(0), ivec3(uDims) - 1), 0).r; }
float voxelValue(ivec3 p) { return voxelTexel(p) * uValueScale + uValueOffset; }
