// Shading of a classified colour (CONTRACT §3); opacity is unchanged. Two-sided, as VTK:
//   Blinn-Phong:   c' = c (ka + kd |N.L|) + ks |N.H|^p  light
//   Cook-Torrance: c' = c (ka + kd |N.L|) + ks D F G / (4 |N.V|)  light
//                  (GGX D, Schlick F, Smith-Schlick G; Cook & Torrance 1982, Walter 2007)
// N = -grad f / |grad f|; where |grad f| <= uGradientThreshold there is no normal and
// c' = c (ka + kd). L is the unit vector toward the light (the headlight: toward the camera).
#include "lib/latch.glsl"
#include "lib/constants.glsl"

#if SHADING != SHADING_NONE
uniform float uAmbient, uDiffuse, uSpecular, uShininess;
float gAmbient, gDiffuse, gSpecular, gShininess;
uniform float uRoughness, uFresnelF0;
float gRoughness, gFresnelF0;
uniform vec3 uLightDirection;  // unit, toward the light
vec3 gLightDirection;
uniform vec3 uLightColor;
vec3 gLightColor;
uniform float uGradientThreshold;
float gGradientThreshold;

vec3 shade(vec3 color, vec3 gradient, vec3 towardEye) {
  float magnitude = length(gradient);
  if (!(magnitude > gGradientThreshold)) return color * (gAmbient + gDiffuse);
  vec3 N = -gradient / magnitude, L = gLightDirection, V = towardEye, H = normalize(L + V);
  float NL = abs(dot(N, L)), NH = abs(dot(N, H));
#if SHADING == SHADING_BLINN_PHONG
  float specular = pow(NH, gShininess);
#else
  float NV = max(abs(dot(N, V)), 1e-4), VH = abs(dot(V, H));
  float alpha2 = pow(gRoughness, 4.0);  // alpha = roughness^2
  float d = NH * NH * (alpha2 - 1.0) + 1.0;
  float D = alpha2 / (3.14159265 * d * d);
  float F = gFresnelF0 + (1.0 - gFresnelF0) * pow(1.0 - VH, 5.0);
  float k = gRoughness * gRoughness / 2.0;
  float G = (NL / (NL * (1.0 - k) + k)) * (NV / (NV * (1.0 - k) + k));
  float specular = D * F * G / (4.0 * NV);
#endif
  return color * (gAmbient + gDiffuse * NL) + gSpecular * specular * gLightColor;
}
#endif

// The uniforms above, latched into their copies (lib/latch.glsl).
void latchShade() {
#if SHADING != SHADING_NONE
  gAmbient = latched(uAmbient);
  gDiffuse = latched(uDiffuse);
  gSpecular = latched(uSpecular);
  gShininess = latched(uShininess);
  gRoughness = latched(uRoughness);
  gFresnelF0 = latched(uFresnelF0);
  gLightDirection = latched(uLightDirection);
  gLightColor = latched(uLightColor);
  gGradientThreshold = latched(uGradientThreshold);
#endif
}
