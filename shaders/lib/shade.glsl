// Shading of a classified colour (CONTRACT §3); opacity is unchanged. Two-sided, as VTK:
//   Blinn-Phong:   c' = c (ka + kd |N.L|) + ks |N.H|^p  light
//   Cook-Torrance: c' = c (ka + kd |N.L|) + ks D F G / (4 |N.V|)  light
//                  (GGX D, Schlick F, Smith-Schlick G; Cook & Torrance 1982, Walter 2007)
// N = -grad f / |grad f|; where |grad f| <= gVolume.gradientThreshold there is no normal and
// c' = c (ka + kd). L is the unit vector toward the light (the headlight: toward the camera).
#include "lib/latch.glsl"
#include "lib/constants.glsl"
#include "lib/volume.glsl"

#if SHADING != SHADING_NONE
struct ShadingUniforms {  // render/uniforms.hpp
  float ambient, diffuse, specular, shininess;
  float roughness, fresnelF0;
  vec3 lightDirection;   // unit, toward the light
  vec3 lightColor;
};
layout(std140, binding = UNIFORM_BLOCK_SHADING) uniform ShadingBlock { ShadingUniforms uShading; };
ShadingUniforms latched(ShadingUniforms u) {
  return LATCH_KEEPS ? u : ShadingUniforms(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, vec3(0.0), vec3(0.0));
}
ShadingUniforms gShading = latched(uShading);

// `threshold`: the |grad| at or below which there is no normal (each volume has its own).
vec3 shadeWithThreshold(vec3 color, vec3 gradient, vec3 towardEye, float threshold) {
  float magnitude = length(gradient);
  if (!(magnitude > threshold)) return color * (gShading.ambient + gShading.diffuse);
  vec3 N = -gradient / magnitude, L = gShading.lightDirection, V = towardEye, H = normalize(L + V);
  float NL = abs(dot(N, L)), NH = abs(dot(N, H));
#if SHADING == SHADING_BLINN_PHONG
  float specular = pow(NH, gShading.shininess);
#else
  float NV = max(abs(dot(N, V)), 1e-4), VH = abs(dot(V, H));
  float alpha2 = pow(gShading.roughness, 4.0);  // alpha = roughness^2
  float d = NH * NH * (alpha2 - 1.0) + 1.0;
  float D = alpha2 / (3.14159265 * d * d);
  float F = gShading.fresnelF0 + (1.0 - gShading.fresnelF0) * pow(1.0 - VH, 5.0);
  float k = gShading.roughness * gShading.roughness / 2.0;
  float G = (NL / (NL * (1.0 - k) + k)) * (NV / (NV * (1.0 - k) + k));
  float specular = D * F * G / (4.0 * NV);
#endif
  return color * (gShading.ambient + gShading.diffuse * NL) + gShading.specular * specular * gShading.lightColor;
}

vec3 shade(vec3 color, vec3 gradient, vec3 towardEye) {
  return shadeWithThreshold(color, gradient, towardEye, gVolume.gradientThreshold);
}
#endif
