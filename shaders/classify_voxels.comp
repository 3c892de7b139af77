#version 450 core
// Pre-interpolative classification: (c, a) of every voxel through the TF table, written
// to an RGBA texture that the ray caster then interpolates (CONTRACT §2, the legacy model).
#include "lib/transfer_function.glsl"
#include "lib/volume.glsl"

layout(local_size_x = 8, local_size_y = 8, local_size_z = 1) in;
layout(rgba16f, binding = 0) uniform writeonly image3D uClassified;

void main() {
  ivec3 voxel = ivec3(gl_GlobalInvocationID);
  if (any(greaterThanEqual(voxel, ivec3(gVolume.dims)))) return;
  imageStore(uClassified, voxel, transferFunction(voxelValue(voxel)));
}
