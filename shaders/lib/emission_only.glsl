// BLEND_COMPOSITE with MODEL_EMISSION_ONLY (CONTRACT §10): matter emits and nothing
// attenuates, the lecture's first integrator:
//   L = sum_i c_i kappa_i l_i + background,  alpha = 1 - exp(-sum_i kappa_i l_i),
// kappa u capped at -ln(1e-6) = 13.8155, the opacity 1 - 1e-6 (an opaque TF value would
// emit without bound).
// No early termination: nothing in front hides what lies behind.
#include "lib/latch.glsl"
#include "lib/blend.glsl"
#include "lib/classify.glsl"
#include "lib/image.glsl"
#include "lib/transfer_function.glsl"

struct BlendState {
  vec3 radiance;        // sum c kappa l
  float transmittance;  // exp(-sum kappa l), for alpha only
};

BlendState beginBlend(Ray ray, float t0) {
  beginSegments(ray, t0);
  return BlendState(vec3(0.0), 1.0);
}

bool blendSegment(inout BlendState s, Ray ray, float ta, float tb, bool fullLength) {
  vec4 ca = classifyPoint(ray, ta, tb);
  if (ca.a > 0.0) {
    // kappa l = -ln(1 - a) l / u, as log2 for the table's opacity.
    float perUnit = ca.a >= 1.0 ? 13.8155106 : min(-0.693147181 * log2(1.0 - ca.a), 13.8155106);
    float opticalDepth = perUnit * (tb - ta) / gTransfer.unitDistance;
    s.radiance += ca.rgb * opticalDepth;
    s.transmittance *= exp(-opticalDepth);
  }
  return false;
}

vec4 endBlend(BlendState s, Ray ray) {
  return vec4(s.radiance + gCamera.background, 1.0 - s.transmittance);
}
