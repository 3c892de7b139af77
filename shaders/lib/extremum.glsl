// BLEND_MIP, BLEND_MINIP, BLEND_AVERAGE (CONTRACT §4): the max, the min, or the length-weighted
// mean m of f over the segments' midpoints; the pixel is c(m) a(m) + (1 - a(m)) background
// with alpha a(m), a not corrected for the step. No shading.
#include "lib/latch.glsl"
#include "lib/blend.glsl"
#include "lib/constants.glsl"
#include "lib/image.glsl"
#include "lib/ray.glsl"
#include "lib/sample.glsl"
#include "lib/transfer_function.glsl"
#include "lib/skip.glsl"

// These blends need of a segment only its midpoint's sample, so they walk the span's full
// segments themselves (blendMidpoints) with one sample and one compare each; the walk in
// raycast.frag keeps the two segments that may be shorter than d.
#define BLEND_WALKS_MIDPOINTS 1

#if SKIP_EMPTY && (BLEND == BLEND_AVERAGE || MASKED)
#error "the average needs every sample, a masked MIP every sample's validity: no skipping"
#endif
// With SKIP_EMPTY, MIP and MinIP start from the TF's flat end (gSkip.extremumStart), the
// value beyond which the TF table is constant (render/uniforms.cpp): a max below it maps to
// the same colour as the end itself, so the blend may take it as already reached
// (CONTRACT §4).

struct BlendState {
  float value;   // running max / min, or the length-weighted sum
  float length;  // length covered
};

BlendState beginBlend(Ray ray, float t0) {
#if SKIP_EMPTY
  return BlendState(gSkip.extremumStart, 0.0);
#elif BLEND == BLEND_MIP
  return BlendState(-3.0e38, 0.0);
#elif BLEND == BLEND_MINIP
  return BlendState(3.0e38, 0.0);
#else
  return BlendState(0.0, 0.0);
#endif
}

// The sample v of a segment of length l, taken into the max, the min or the weighted sum.
void takeSample(inout BlendState s, float v, float l) {
#if BLEND == BLEND_MIP
  s.value = max(s.value, v);
#elif BLEND == BLEND_MINIP
  s.value = min(s.value, v);
#else
  s.value += v * l;
#endif
  s.length += l;
}

// A midpoint that is not valid (CONTRACT §11) is no extremum and no part of the average.
bool blendSegment(inout BlendState s, Ray ray, float ta, float tb, bool fullLength) {
  vec3 midpoint = indexAt(ray, 0.5 * (ta + tb));
  if (validIndex(midpoint)) takeSample(s, sampleIndex(midpoint), tb - ta);
  return false;
}

// The n full segments whose midpoints are tMid + i d, i = 0 .. n - 1. With skipping, they
// are taken in runs of at most `run` segments, each asked once of the brick grid: a run's
// samples span less than one brick edge per axis, so they lie in the 2 x 2 x 2 block of
// bricks whose low corner holds the run's lowest corner, and that brick's texel holds the
// range of f over the block (render/derived_textures.cpp). A run whose range cannot beat the
// running extremum is passed without sampling. Returns the samples taken.
int blendMidpoints(inout BlendState s, Ray ray, float tMid, float d, int n) {
  vec3 first = indexAt(ray, tMid), delta = ray.indexDirection * d;
#if SKIP_EMPTY
  vec3 reach = abs(delta) * gInverseBrickSize;  // brick edges per segment, per axis
  float perSegment = max(max(reach.x, reach.y), max(reach.z, 1e-30));
  int run = 1 + int(min(0.999 / perSegment, 4096.0));
  int taken = 0;
  for (int i = 0; i < n; i += run) {
    int count = min(run, n - i);
    vec3 a = first + float(i) * delta, b = first + float(i + count - 1) * delta;
    vec2 range = brickInfoAt(min(a, b)).rg;
#if BLEND == BLEND_MIP
    bool passed = range.y + gSkip.skipMargin <= s.value;
#else
    bool passed = range.x - gSkip.skipMargin >= s.value;
#endif
    if (passed) {
      s.length += float(count) * d;  // covered, though its samples cannot change the extremum
      continue;
    }
    taken += count;
    for (int j = i; j < i + count; ++j) takeSample(s, sampleIndex(first + float(j) * delta), d);
  }
  return taken;
#else
  for (int i = 0; i < n; ++i) {
    vec3 index = first + float(i) * delta;
    if (validIndex(index)) takeSample(s, sampleIndex(index), d);
  }
  return n;
#endif
}

vec4 endBlend(BlendState s, Ray ray) {
  if (s.length <= 0.0) return vec4(gCamera.background, 0.0);
#if BLEND == BLEND_AVERAGE
  float m = s.value / s.length;
#else
  float m = s.value;
#endif
  vec4 tf = transferFunction(m);
  return vec4(tf.rgb * tf.a + (1.0 - tf.a) * gCamera.background, tf.a);
}
