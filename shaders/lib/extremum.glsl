// BLEND_MIP, BLEND_MINIP, BLEND_AVERAGE (CONTRACT §4): the max, the min, or the length-weighted
// mean m of f over the segments' midpoints; the pixel is c(m) a(m) + (1 - a(m)) background
// with alpha a(m), a not corrected for the step. No shading.
#include "lib/constants.glsl"
#include "lib/image.glsl"
#include "lib/ray.glsl"
#include "lib/sample.glsl"
#include "lib/transfer_function.glsl"

struct BlendState {
  float value;   // running max / min, or the length-weighted sum
  float length;  // length covered
};

BlendState beginBlend(Ray ray, float t0) {
#if BLEND == BLEND_MIP
  return BlendState(-3.0e38, 0.0);
#elif BLEND == BLEND_MINIP
  return BlendState(3.0e38, 0.0);
#else
  return BlendState(0.0, 0.0);
#endif
}

// A midpoint that is not valid (CONTRACT §11) is no extremum and no part of the average.
bool blendSegment(inout BlendState s, Ray ray, float ta, float tb, bool fullLength) {
  vec3 midpoint = indexAt(ray, 0.5 * (ta + tb));
  if (!validIndex(midpoint)) return false;
  float v = sampleIndex(midpoint);
#if BLEND == BLEND_MIP
  s.value = max(s.value, v);
#elif BLEND == BLEND_MINIP
  s.value = min(s.value, v);
#else
  s.value += v * (tb - ta);
#endif
  s.length += tb - ta;
  return false;
}

vec4 endBlend(BlendState s, Ray ray) {
  if (s.length <= 0.0) return vec4(uBackground, 0.0);
#if BLEND == BLEND_AVERAGE
  float m = s.value / s.length;
#else
  float m = s.value;
#endif
  vec4 tf = transferFunction(m);
  return vec4(tf.rgb * tf.a + (1.0 - tf.a) * uBackground, tf.a);
}
