// BLEND_ISOSURFACE (CONTRACT §4): the first crossing of f = iso along the ray, in either
// direction: the walk stops at the first segment whose cuts bracket it, and endBlend
// refines it by bisection (outside the walk: llvmpipe runs masked inner loops for every
// lane). The pixel is opaque with colour c(iso), shaded as CONTRACT §3 with the gradient at
// the hit when the scene shades.
#include "lib/latch.glsl"
#include "lib/blend.glsl"
#include "lib/constants.glsl"
#include "lib/gradient.glsl"
#include "lib/image.glsl"
#include "lib/ray.glsl"
#include "lib/sample.glsl"
#include "lib/shade.glsl"
#include "lib/transfer_function.glsl"


struct BlendState {
  float previous;      // f - iso at the last cut
  float tPrevious;     // that cut
  float tBracket;      // < 0: no crossing yet; else the cut after the crossing
  bool previousValid;  // the last cut's sample is valid (CONTRACT §11)
};

BlendState beginBlend(Ray ray, float t0) {
  float d = sampleAt(ray, t0) - gBlend.isoValue;
  bool valid = validAlong(ray, t0);
  return BlendState(d, t0, d == 0.0 && valid ? t0 : -1.0, valid);
}

// A crossing counts between two valid cuts only.
bool blendSegment(inout BlendState s, Ray ray, float ta, float tb, bool fullLength) {
  if (s.tBracket >= 0.0) return true;
  float d = sampleAt(ray, tb) - gBlend.isoValue;
  bool valid = validAlong(ray, tb);
  if (valid && s.previousValid && ((s.previous < 0.0) != (d < 0.0) || d == 0.0)) {
    s.tBracket = tb;
    return true;
  }
  s.previous = d;
  s.tPrevious = tb;
  s.previousValid = valid;
  return false;
}

#if SKIP_EMPTY
// A brick whose value range excludes the iso value holds no crossing (the leap distance
// is the TF's, so only the brick itself).
float skipReach(BlendState s, vec4 brick) {
  return s.tBracket < 0.0 && (brick.r > gBlend.isoValue || brick.g < gBlend.isoValue) ? 1.0 : 0.0;
}
// The walk resumes with the last skipped segment (SKIP_PRIMING): its front cut was not
// sampled, so it brackets nothing (it lies in the skipped brick) and samples its back cut.
#define SKIP_PRIMING 1
#define BLEND_SKIPS_BY_ITSELF 1
void resumeAfterSkip(inout BlendState s) { s.previousValid = false; }
#endif

vec4 endBlend(BlendState s, Ray ray) {
  if (s.tBracket < 0.0) return vec4(gCamera.background, 0.0);
  float lo = s.tPrevious, hi = s.tBracket, dLo = s.previous;
  for (int i = 0; i < 12 && hi > lo; ++i) {  // to 2^-12 of a step
    float mid = 0.5 * (lo + hi);
    float dMid = sampleAt(ray, mid) - gBlend.isoValue;
    if ((dLo < 0.0) == (dMid < 0.0)) {
      lo = mid;
      dLo = dMid;
    } else {
      hi = mid;
    }
  }
  vec3 color = transferFunction(gBlend.isoValue).rgb;
#if SHADING != SHADING_NONE
  color = shade(color, gradientAtIndex(indexAt(ray, 0.5 * (lo + hi))), -ray.direction);
#endif
  return vec4(color, 1.0);
}
