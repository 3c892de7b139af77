// Reconstruction of the field f(x) in data units (CONTRACT §1): nearest, trilinear or cubic
// B-spline of the voxel values, clamp-to-edge at the faces.
#include "lib/constants.glsl"
#include "lib/volume.glsl"

#if INTERP == INTERP_CUBIC
// Uniform cubic B-spline of the voxel values (not prefiltered: it smooths), as 8 trilinear
// fetches (Sigg & Hadwiger 2005, GPU Gems 2 ch. 20).
float cubicTexel(vec3 index) {
  vec3 i = floor(index), f = index - i;
  vec3 f2 = f * f, f3 = f2 * f;
  vec3 w0 = (1.0 - 3.0 * f + 3.0 * f2 - f3) / 6.0;
  vec3 w1 = (4.0 - 6.0 * f2 + 3.0 * f3) / 6.0;
  vec3 w2 = (1.0 + 3.0 * f + 3.0 * f2 - 3.0 * f3) / 6.0;
  vec3 w3 = f3 / 6.0;
  vec3 g0 = w0 + w1, g1 = w2 + w3;
  // Sample positions (voxel index space) where one linear fetch gives two weighted taps.
  vec3 p0 = (i - 1.0 + w1 / g0 + 0.5) / uDims, p1 = (i + 1.0 + w3 / g1 + 0.5) / uDims;
  float v000 = texture(uVolume, vec3(p0.x, p0.y, p0.z)).r, v100 = texture(uVolume, vec3(p1.x, p0.y, p0.z)).r;
  float v010 = texture(uVolume, vec3(p0.x, p1.y, p0.z)).r, v110 = texture(uVolume, vec3(p1.x, p1.y, p0.z)).r;
  float v001 = texture(uVolume, vec3(p0.x, p0.y, p1.z)).r, v101 = texture(uVolume, vec3(p1.x, p0.y, p1.z)).r;
  float v011 = texture(uVolume, vec3(p0.x, p1.y, p1.z)).r, v111 = texture(uVolume, vec3(p1.x, p1.y, p1.z)).r;
  return g0.z * (g0.y * (g0.x * v000 + g1.x * v100) + g1.y * (g0.x * v010 + g1.x * v110)) +
         g1.z * (g0.y * (g0.x * v001 + g1.x * v101) + g1.y * (g0.x * v011 + g1.x * v111));
}
#endif

float sampleIndex(vec3 index) {
#if INTERP == INTERP_NEAREST
  return voxelValue(ivec3(floor(index + 0.5)));
#elif INTERP == INTERP_CUBIC
  float texel = cubicTexel(index);
#else
  // Voxel i's centre is at texture coordinate (i + 0.5) / dims: trilinear between centres.
  float texel = texture(uVolume, (index + 0.5) / uDims).r;
#endif
#if INTERP != INTERP_NEAREST
  return texel * uValueScale + uValueOffset;
#endif
}

float sampleVolume(vec3 world) { return sampleIndex(indexOf(world)); }
