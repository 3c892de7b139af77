// BLEND_COMPOSITE: emission-absorption, front to back with early termination (CONTRACT §2):
//   C += T * C_i,  T *= 1 - alpha_i;  stop when T < epsilon.
// The pixel is L = C + T * background, alpha = 1 - T. Each segment is classified
// (lib/classify.glsl), then, where it is not transparent, optionally modulated by the
// gradient magnitude and shaded with the gradient at its midpoint. Single scattering
// (MODEL_SINGLE_SCATTERING) composites the same way; its segments' colour is the source
// term of lib/scattering.glsl at the midpoint (for a constant segment, the integral of
// S T over it is (S / kappa) alpha_i).
#include "lib/latch.glsl"
#include "lib/blend.glsl"
#include "lib/classify.glsl"
#include "lib/gradient.glsl"
#include "lib/image.glsl"
#include "lib/shade.glsl"
#include "lib/scattering.glsl"
#if LAYERS > 0
#include "lib/layers.glsl"
#endif


struct BlendState {
  vec3 radiance;        // C
  float transmittance;  // T
};

BlendState beginBlend(Ray ray, float t0) {
  beginSegments(ray, t0);
  return BlendState(vec3(0.0), 1.0);
}

// C += T C_i, T *= 1 - alpha_i for a premultiplied segment; true when the ray may stop.
bool composite(inout BlendState s, vec4 segment) {
  s.radiance += s.transmittance * segment.rgb;
  s.transmittance *= 1.0 - segment.a;
#if EARLY_TERMINATION
  return s.transmittance < gBlend.termination;
#else
  return false;
#endif
}

// The classified segment (premultiplied C, alpha) of length l with the gradient at its
// midpoint blended; true when the ray may stop.
bool blendWithGradient(inout BlendState s, Ray ray, vec4 segment, vec3 gradient, float tMid,
                       float segmentLength) {
#if GRADIENT_OPACITY
  // Surface enhancement: scales the segment's (corrected) opacity.
  segment *= clamp((length(gradient) - gBlend.gradientOpacityLow) /
                       max(gBlend.gradientOpacityHigh - gBlend.gradientOpacityLow, 1e-30), 0.0, 1.0);
#endif
#if MODEL == MODEL_SINGLE_SCATTERING
  if (segment.a > 0.0)
    segment.rgb = scatteredColor(segment.rgb / segment.a, pointAt(ray, tMid), ray.direction, gradient) * segment.a;
#else
#if LAYERS > 0 && LAYER_TINTS
  if (segment.a > 0.0) segment.rgb = tinted(segment.rgb / segment.a, pointAt(ray, tMid)) * segment.a;
#endif
#if SHADING != SHADING_NONE
  if (segment.a > 0.0) segment.rgb = shade(segment.rgb / segment.a, gradient, -ray.direction) * segment.a;
#endif
#endif
#if LAYERS > 0 && LAYER_MEDIA
  // CONTRACT §12: the other volumes' media at the midpoint (lib/layers.glsl).
  segment = withLayers(segment, pointAt(ray, tMid), -ray.direction, segmentLength);
#endif
  return composite(s, segment);
}

#if LAYERS > 0 && LAYER_MEDIA
// The other volumes' media over [ta, tb] where the first volume's segment is zero: what
// blendWithGradient makes of that segment (its gradient is never needed); true when the
// ray may stop.
bool blendLayersAlone(inout BlendState s, Ray ray, float ta, float tb) {
  return composite(s, withLayers(vec4(0.0), pointAt(ray, 0.5 * (ta + tb)), -ray.direction, tb - ta));
}
#endif

// The classified segment of [ta, tb] blended; true when the ray may stop. A zero segment
// blends to nothing (C += T 0, T *= 1), so a walk that defers the costly part (the normal,
// shading, the scattered source; raycast.frag, DEFERRED_BLEND) may pass it.
bool blendClassified(inout BlendState s, Ray ray, vec4 segment, float ta, float tb) {
  float tMid = 0.5 * (ta + tb);
  vec3 gradient = vec3(0.0);
#if NEEDS_GRADIENT
  if (segment.a > 0.0) gradient = gradientAtIndex(indexAt(ray, tMid));
#endif
  return blendWithGradient(s, ray, segment, gradient, tMid, tb - ta);
}

// Returns true when the ray may stop.
#if FIELD_WITH_GRADIENT
// f and its gradient at the midpoint in one fetch (render/gpu_plan.cpp: a trilinear field that
// is not masked, classified post-interpolatively).
bool blendSegment(inout BlendState s, Ray ray, float ta, float tb, bool fullLength) {
  float tMid = 0.5 * (ta + tb);
  vec4 field = fieldWithGradientAt(indexAt(ray, tMid));
  return blendWithGradient(s, ray, segmentOfValue(field.w, tb - ta, fullLength), field.xyz, tMid,
                           tb - ta);
}
#else
bool blendSegment(inout BlendState s, Ray ray, float ta, float tb, bool fullLength) {
  return blendClassified(s, ray, classifySegment(ray, ta, tb, fullLength), ta, tb);
}
#endif

vec4 endBlend(BlendState s, Ray ray) {
  return vec4(s.radiance + s.transmittance * gCamera.background, 1.0 - s.transmittance);
}
