// Phase functions p(cos theta) per steradian (CONTRACT §10), theta between the light's
// direction of travel and the direction of scattering; each integrates to 1 over the
// sphere. The same formulas as core/lighting.cpp (phaseValue).
#include "lib/latch.glsl"
#include "lib/constants.glsl"
#include "lib/lights.glsl"

#if MODEL == MODEL_SINGLE_SCATTERING

const float kInverseFourPi = 0.0795774715;

// Henyey & Greenstein 1941, its denominator 1 + g^2 - 2 g cos written as
// (1 - g)^2 + 2 g (1 - cos): in floats the first form cancels to ~10% at g = 0.999.
float henyeyGreenstein(float g, float oneMinusCos) {
  float d = (1.0 - g) * (1.0 - g) + 2.0 * g * oneMinusCos;
  return kInverseFourPi * (1.0 - g) * (1.0 + g) / (d * sqrt(d));
}

// theta between the light's direction of travel, -toward, and the scattered light's,
// -rayDirection; 1 - cos theta = |toward - rayDirection|^2 / 2 keeps its digits near 0.
float phase(vec3 toward, vec3 rayDirection) {
  float cosTheta = dot(toward, rayDirection);
  vec3 gap = toward - rayDirection;
  float oneMinusCos = 0.5 * dot(gap, gap);
#if PHASE == PHASE_ISOTROPIC
  return kInverseFourPi;
#elif PHASE == PHASE_HENYEY_GREENSTEIN
  return henyeyGreenstein(gScattering.phaseG, oneMinusCos);
#elif PHASE == PHASE_SCHLICK
  // Blasi, Le Saec & Schlick 1993: HG's shape without the power 3/2; |k| <= 0.9999 (the
  // cubic exceeds 1 for |g| > 0.938).
  float k = clamp(1.55 * gScattering.phaseG - 0.55 * gScattering.phaseG * gScattering.phaseG * gScattering.phaseG, -0.9999, 0.9999);
  float d = (1.0 - k) + k * oneMinusCos;
  return kInverseFourPi * (1.0 - k * k) / (d * d);
#elif PHASE == PHASE_RAYLEIGH
  return 0.0596831037 * (1.0 + cosTheta * cosTheta);  // 3 / (16 pi)
#else
  return gScattering.phaseWeight * henyeyGreenstein(gScattering.phaseG, oneMinusCos) +
         (1.0 - gScattering.phaseWeight) * henyeyGreenstein(gScattering.phaseG2, oneMinusCos);
#endif
}
#endif
