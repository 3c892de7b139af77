// The lights of single scattering (CONTRACT §10): LIGHTS of them (render/uniforms.cpp sets
// them from Frame::lights(); the headlight is one of them when the scene names none), and
// the model's other settings (albedo, phase function, shadows), one block.
#include "lib/latch.glsl"
#include "lib/constants.glsl"

#if MODEL == MODEL_SINGLE_SCATTERING
struct ScatteringUniforms {           // render/uniforms.hpp
  // xyz: the unit direction toward a directional light (w = 0), or a point light's world
  // position (w = 1); the first LIGHTS are set.
  vec4 lightPlacement[MAX_LIGHTS];
  vec4 lightRadiance[MAX_LIGHTS];      // rgb: colour x intensity
  vec3 lightVolumeSize;                // texels per axis (lib/shadow.glsl, LIGHT_VOLUME)
  float lightMinDistance2;             // a point light's r^2 is taken as at least this
  float albedo;                        // lib/scattering.glsl
  float surfaceWeight;
  float phaseG;                        // lib/phase.glsl: mean cosine (HG, Schlick, the mixture's first lobe)
  float phaseG2;                       // the mixture's second lobe
  float phaseWeight;                   // the mixture's weight of the first lobe
  float shadowStep;                    // lib/shadow.glsl: mm
  int maxShadowSegments;               // the box diagonal / shadowStep, and 2 more
  float shadowTermination;             // a shadow ray stops once T_l is below this (0: never)
};
layout(std140, binding = UNIFORM_BLOCK_SCATTERING) uniform ScatteringBlock { ScatteringUniforms uScattering; };
ScatteringUniforms latched(ScatteringUniforms u) {
  vec4 none[MAX_LIGHTS];
  for (int i = 0; i < MAX_LIGHTS; ++i) none[i] = vec4(0.0);
  return LATCH_KEEPS ? u : ScatteringUniforms(none, none, vec3(0.0), 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0, 0.0);
}
ScatteringUniforms gScattering = latched(uScattering);

struct LightPath {
  vec3 toward;      // unit, from the sample toward the light
  float distance;   // to a point light; 3e38 for a directional one
  vec3 irradiance;  // E at the sample before attenuation: radiance, / r^2 for a point light
};

LightPath lightPath(int l, vec3 x) {
  vec4 p = gScattering.lightPlacement[l];
  if (p.w == 0.0) return LightPath(p.xyz, 3.0e38, gScattering.lightRadiance[l].rgb);
  vec3 d = p.xyz - x;
  float r2 = dot(d, d);
  // A light inside the volume: 1 / r^2 bounded by the smallest voxel spacing, never inf.
  vec3 toward = r2 > 0.0 ? d * inversesqrt(r2) : vec3(0.0, 0.0, 1.0);
  return LightPath(toward, sqrt(r2), gScattering.lightRadiance[l].rgb / max(r2, gScattering.lightMinDistance2));
}
#endif
