// A light's transmittance T_l(x) from a sample to the light (CONTRACT §10): through the
// visible part of the volume only (box, crop, clip plane), as the primary ray sees it.
//   shadow ray:   post-interpolative midpoint samples every uShadowStep mm, each segment's
//                 opacity corrected for its length: T_l = prod (1 - alpha_k);
//   light volume: the same shadow rays from the texels of a coarser grid
//                 (compute_light_volume.comp), channel l per light, sampled trilinearly.
#include "lib/crop.glsl"
#include "lib/lights.glsl"
#include "lib/ray.glsl"
#include "lib/sample.glsl"
#include "lib/transfer_function.glsl"

#if MODEL == MODEL_SINGLE_SCATTERING
uniform float uShadowStep;         // mm
uniform int uMaxShadowSegments;    // the box diagonal / uShadowStep, and 2 more
uniform float uShadowTermination;  // a shadow ray stops once T_l is below this (0: never)

float shadowRayTransmittance(vec3 x, LightPath light) {
  Ray ray = Ray(x, light.toward);
  vec2 span = visibleSpan(ray);
  float t = max(span.x, 0.0), end = min(span.y, light.distance);
  float transmittance = 1.0;
  for (int k = 0; k < uMaxShadowSegments && t < end; ++k) {
    float tb = min(t + uShadowStep, end);
    float a = transferFunction(sampleVolume(x + 0.5 * (t + tb) * light.toward)).a;
    transmittance *= 1.0 - correctedOpacity(a, tb - t);
    if (transmittance < uShadowTermination) break;
    t = tb;
  }
  return transmittance;
}

#if LIGHT_VOLUME
layout(binding = TEXTURE_UNIT_LIGHT_VOLUME) uniform sampler3D uLightVolume;
uniform vec3 uLightVolumeSize;  // texels per axis; texel k's centre sits at voxel index k (dims - 1) / (size - 1)
#endif

float lightTransmittance(int l, vec3 x, LightPath light) {
#if LIGHT_VOLUME
  vec3 u = indexOf(x) / max(uDims - 1.0, vec3(1.0));
  return texture(uLightVolume, (u * (uLightVolumeSize - 1.0) + 0.5) / uLightVolumeSize)[l];
#else
  return shadowRayTransmittance(x, light);
#endif
}
#endif
