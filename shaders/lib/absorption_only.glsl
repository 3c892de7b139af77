// BLEND_COMPOSITE with MODEL_ABSORPTION_ONLY (CONTRACT §10): an attenuation image, the
// background as the light source behind the volume (an X-ray-like picture):
//   L_ch = background_ch exp(-sum_i kappa_ch,i l_i),  alpha = 1 - exp(-sum_i kappa_i l_i),
// kappa_ch = kappa (1 - c_ch) when the TF's colour is not grey (uTinted), else kappa.
// a = 1 is opaque: T_ch = 0 wherever kappa_ch's factor is positive.
#include "lib/latch.glsl"
#include "lib/blend.glsl"
#include "lib/classify.glsl"
#include "lib/image.glsl"
#include "lib/transfer_function.glsl"


struct BlendState {
  vec3 transmittance;  // T per channel
  float alphaTransmittance;
};

BlendState beginBlend(Ray ray, float t0) {
  beginSegments(ray, t0);
  return BlendState(vec3(1.0), 1.0);
}

bool blendSegment(inout BlendState s, Ray ray, float ta, float tb, bool fullLength) {
  vec4 ca = classifyPoint(ray, ta, tb);
  if (ca.a > 0.0) {
    vec3 share = gTransfer.tinted != 0 ? 1.0 - clamp(ca.rgb, 0.0, 1.0) : vec3(1.0);
    if (ca.a >= 1.0) {
      s.transmittance *= vec3(lessThanEqual(share, vec3(0.0)));
      s.alphaTransmittance = 0.0;
    } else {
      float depth = -log2(1.0 - ca.a) * (tb - ta) / gTransfer.unitDistance;  // in units of ln 2
      s.transmittance *= exp2(-depth * share);
      s.alphaTransmittance *= exp2(-depth);
    }
  }
#if EARLY_TERMINATION
  return max(s.transmittance.r, max(s.transmittance.g, s.transmittance.b)) < gBlend.termination;
#else
  return false;
#endif
}

vec4 endBlend(BlendState s, Ray ray) {
  return vec4(s.transmittance * gCamera.background, 1.0 - s.alphaTransmittance);
}
