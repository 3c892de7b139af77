// A light's transmittance T_l(x) from a sample to the light (CONTRACT §10): through the
// visible part of the volume only (box, crop, clip plane), as the primary ray sees it.
//   shadow ray:   post-interpolative midpoint samples every shadowStep mm, each segment's
//                 opacity corrected for its length: T_l = prod (1 - alpha_k);
//   light volume: the same shadow rays from the texels of a coarser grid
//                 (compute_light_volume.comp), channel l per light, sampled trilinearly.
#include "lib/latch.glsl"
#include "lib/crop.glsl"
#include "lib/lights.glsl"
#include "lib/ray.glsl"
#include "lib/sample.glsl"
#include "lib/skip.glsl"
#include "lib/transfer_function.glsl"

#if MODEL == MODEL_SINGLE_SCATTERING

// Segment k is [t0 + k d, t0 + (k + 1) d], the last one cut at the span's end. With
// empty-space skipping the segments inside a transparent brick are passed over and the
// march resumes on the same cuts (as lib/skip.glsl's primary rays do), so T_l is unchanged.
float shadowRayTransmittance(vec3 x, LightPath light) {
  Ray ray = makeRay(x, light.toward);
  vec2 span = visibleSpan(ray);
  float t0 = max(span.x, 0.0), end = min(span.y, light.distance);
  float transmittance = 1.0;
#if SKIP_EMPTY
  float checkAfter = -1.0;
#endif
  for (int k = 0; k < gScattering.maxShadowSegments; ++k) {
    float t = t0 + float(k) * gScattering.shadowStep;
    if (t >= end) break;
    float tb = min(t + gScattering.shadowStep, end);
#if SKIP_EMPTY
    if (t >= checkAfter) {
      Brick brick = brickAt(ray, 0.5 * (t + tb));
      float reach = brick.info.r;  // transparent: leap its box
      vec2 box = brickSpan(ray, brick.cell, max(reach, 1.0));
      if (reach == 0.0) {
        checkAfter = box.y;
      } else if (t >= box.x && tb <= box.y) {
        int last = int(floor((box.y - t0) / gScattering.shadowStep));  // segments k .. last - 1 lie inside
        if (last > k) {
          k = last - 1;
          continue;
        }
      }
    }
#endif
    vec3 midpoint = indexAt(ray, 0.5 * (t + tb));
    float a = validIndex(midpoint) ? transferFunction(sampleIndex(midpoint)).a : 0.0;
    transmittance *= 1.0 - correctedOpacity(a, tb - t);
    if (transmittance < gScattering.shadowTermination) break;
  }
  return transmittance;
}

#if LIGHT_VOLUME
layout(binding = TEXTURE_UNIT_LIGHT_VOLUME) uniform sampler3D uLightVolume;
// Texel k's centre sits at voxel index k (dims - 1) / (size - 1).
#endif

float lightTransmittance(int l, vec3 x, LightPath light) {
#if LIGHT_VOLUME
  vec3 u = indexOf(x) / max(gVolume.dims - 1.0, vec3(1.0));
  return texture(uLightVolume, (u * (gScattering.lightVolumeSize - 1.0) + 0.5) / gScattering.lightVolumeSize)[l];
#else
  return shadowRayTransmittance(x, light);
#endif
}
#endif
