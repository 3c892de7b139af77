// Single scattering (CONTRACT §10): the source term of a sample of TF colour c per unit
// extinction, emission of the absorbed share plus light scattered toward the eye,
//   S / kappa = c ((1 - albedo) + albedo sum_l T_l(x) E_l p(cos theta_l)),
// with the shadowed surface shading of §3 blended in with weight w when a shading model is
// on: w (c ka + T_1 (shade(c) - c ka)) + (1 - w) S / kappa.
#include "lib/latch.glsl"
#include "lib/lights.glsl"
#include "lib/phase.glsl"
#include "lib/shade.glsl"
#include "lib/shadow.glsl"

#if MODEL == MODEL_SINGLE_SCATTERING

vec3 scatteredColor(vec3 c, vec3 x, vec3 rayDirection, vec3 gradient) {
  vec3 inscattered = vec3(0.0);
  float firstTransmittance = 1.0;
  for (int l = 0; l < LIGHTS; ++l) {
    LightPath light = lightPath(l, x);
    float T = lightTransmittance(l, x, light);
    if (l == 0) firstTransmittance = T;
    // The light travels along -toward and is scattered toward the eye, along -rayDirection.
    inscattered += T * light.irradiance * phase(light.toward, rayDirection);
  }
  vec3 scattered = c * ((1.0 - gScattering.albedo) + gScattering.albedo * inscattered);
#if SHADING != SHADING_NONE
  vec3 ambient = c * gShading.ambient;
  vec3 surface = ambient + firstTransmittance * (shade(c, gradient, -rayDirection) - ambient);
  return mix(scattered, surface, gScattering.surfaceWeight);
#else
  return scattered;
#endif
}
#endif
