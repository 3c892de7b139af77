#version 450 core
// Pre-interpolative classification: (c, a) of every voxel through the TF table, written
// to an RGBA texture that the ray caster then interpolates (CONTRACT §2, the legacy model).
#include "lib/transfer_function.glsl"

layout(local_size_x = 8, local_size_y = 8, local_size_z = 1) in;
layout(rgba16f, binding = 0) uniform writeonly image3D uClassified;
uniform sampler3D uVolume;
uniform float uValueScale;
uniform float uValueOffset;
uniform ivec3 uVoxels;

void main() {
  ivec3 voxel = ivec3(gl_GlobalInvocationID);
  if (any(greaterThanEqual(voxel, uVoxels))) return;
  float value = texelFetch(uVolume, voxel, 0).r * uValueScale + uValueOffset;
  imageStore(uClassified, voxel, transferFunction(value));
}
