// Reconstruction of the field f(x) in data units (CONTRACT §1): nearest, trilinear or cubic
// B-spline of the voxel values, clamp-to-edge at the faces; and, for a volume with NaN or
// infinite voxels (MASKED), whether a sample is valid (CONTRACT §11).
#include "lib/constants.glsl"
#include "lib/ray.glsl"
#include "lib/volume.glsl"

#if INTERP == INTERP_CUBIC
// Uniform cubic B-spline of the voxel values (not prefiltered: it smooths), as 8 trilinear
// fetches (Sigg & Hadwiger 2005, GPU Gems 2 ch. 20).
float cubicTexel(sampler3D field, vec3 index) {
  vec3 i = floor(index), f = index - i;
  vec3 f2 = f * f, f3 = f2 * f;
  vec3 w0 = (1.0 - 3.0 * f + 3.0 * f2 - f3) / 6.0;
  vec3 w1 = (4.0 - 6.0 * f2 + 3.0 * f3) / 6.0;
  vec3 w2 = (1.0 + 3.0 * f + 3.0 * f2 - 3.0 * f3) / 6.0;
  vec3 w3 = f3 / 6.0;
  vec3 g0 = w0 + w1, g1 = w2 + w3;
  // Sample positions (voxel index space) where one linear fetch gives two weighted taps.
  vec3 p0 = (i - 1.0 + w1 / g0 + 0.5) * gInverseDims, p1 = (i + 1.0 + w3 / g1 + 0.5) * gInverseDims;
  float v000 = texture(field, vec3(p0.x, p0.y, p0.z)).r, v100 = texture(field, vec3(p1.x, p0.y, p0.z)).r;
  float v010 = texture(field, vec3(p0.x, p1.y, p0.z)).r, v110 = texture(field, vec3(p1.x, p1.y, p0.z)).r;
  float v001 = texture(field, vec3(p0.x, p0.y, p1.z)).r, v101 = texture(field, vec3(p1.x, p0.y, p1.z)).r;
  float v011 = texture(field, vec3(p0.x, p1.y, p1.z)).r, v111 = texture(field, vec3(p1.x, p1.y, p1.z)).r;
  return g0.z * (g0.y * (g0.x * v000 + g1.x * v100) + g1.y * (g0.x * v010 + g1.x * v110)) +
         g1.z * (g0.y * (g0.x * v001 + g1.x * v101) + g1.y * (g0.x * v011 + g1.x * v111));
}
#endif

float sampleIndex(vec3 index) {
#if INTERP == INTERP_NEAREST
  return voxelValue(ivec3(floor(index + 0.5)));
#elif INTERP == INTERP_CUBIC
  float texel = cubicTexel(uVolume, index);
#else
  // Voxel i's centre is at texture coordinate (i + 0.5) / dims: trilinear between centres.
  float texel = texture(uVolume, (index + 0.5) * gInverseDims).r;
#endif
#if INTERP != INTERP_NEAREST
  return texel * gVolume.valueScale + gVolume.valueOffset;
#endif
}

float sampleVolume(vec3 world) { return sampleIndex(indexOf(world)); }
float sampleAt(Ray ray, float t) { return sampleIndex(indexAt(ray, t)); }

#if MASKED
// 1 where the voxel is finite, 0 where it was NaN or infinite (its texel in uVolume holds
// the smallest finite value, so filtering stays finite).
layout(binding = TEXTURE_UNIT_VALIDITY) uniform sampler3D uValidity;
#endif

// A sample is valid unless its reconstruction weighs the non-finite voxels by 1/512 or
// more (half a step of 8-bit filtering weights); nearest: unless its voxel is non-finite.
bool validIndex(vec3 index) {
#if !MASKED
  return true;
#elif INTERP == INTERP_NEAREST
  return texelFetch(uValidity, clamp(ivec3(floor(index + 0.5)), ivec3(0), ivec3(gVolume.dims) - 1), 0).r > 0.5;
#elif INTERP == INTERP_CUBIC
  return cubicTexel(uValidity, index) > 1.0 - 1.0 / 512.0;
#else
  return texture(uValidity, (index + 0.5) * gInverseDims).r > 1.0 - 1.0 / 512.0;
#endif
}

bool validAt(vec3 world) { return validIndex(indexOf(world)); }
bool validAlong(Ray ray, float t) { return validIndex(indexAt(ray, t)); }
