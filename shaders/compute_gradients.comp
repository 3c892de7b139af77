#version 450 core
// Precomputed gradients at the voxels, in world units (CONTRACT §3's central differences, or
// the 3x3x3 Sobel-smoothed gradient when SOBEL is 1), for gradient sources precomputed / sobel,
// divided by the power of two the ray caster scales them back with (render/volume_gpu.hpp, gradientVolumeScale).
// FIELD 1: f itself in alpha, for shaded frames that take both in one fetch
// (GpuPlan::fieldWithGradient).
#include "lib/volume.glsl"

layout(local_size_x = 8, local_size_y = 8, local_size_z = 1) in;
#if FIELD
layout(rgba32f, binding = 0) uniform writeonly image3D uGradients;
#else
layout(rgba16f, binding = 0) uniform writeonly image3D uGradients;
#endif
uniform mat3 uWorldFromIndexGradient;  // R * diag(1 / spacing) / scale

// Differences only: the offset of the texel map cancels, and adding it would cost digits.
float voxel(ivec3 p) { return voxelTexel(p) * gVolume.valueScale; }

void main() {
  ivec3 p = ivec3(gl_GlobalInvocationID);
  if (any(greaterThanEqual(p, ivec3(gVolume.dims)))) return;
  vec3 g = vec3(0.0);
#if SOBEL
  // d/dx = [-1 0 1] x [1 2 1] x [1 2 1] / 32: equals the central difference on linear fields.
  for (int k = -1; k <= 1; ++k)
    for (int j = -1; j <= 1; ++j)
      for (int i = -1; i <= 1; ++i) {
        float v = voxel(p + ivec3(i, j, k));
        vec3 smoothing = vec3((2 - abs(j)) * (2 - abs(k)), (2 - abs(i)) * (2 - abs(k)),
                              (2 - abs(i)) * (2 - abs(j)));
        g += vec3(i, j, k) * smoothing * v;
      }
  g /= 32.0;
#else
  g = 0.5 * vec3(voxel(p + ivec3(1, 0, 0)) - voxel(p - ivec3(1, 0, 0)),
                 voxel(p + ivec3(0, 1, 0)) - voxel(p - ivec3(0, 1, 0)),
                 voxel(p + ivec3(0, 0, 1)) - voxel(p - ivec3(0, 0, 1)));
#endif
#if FIELD
  imageStore(uGradients, p, vec4(uWorldFromIndexGradient * g, voxelValue(p)));
#else
  imageStore(uGradients, p, vec4(uWorldFromIndexGradient * g, 0.0));
#endif
}
