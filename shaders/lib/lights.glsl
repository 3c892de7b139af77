// The lights of single scattering (CONTRACT §10): LIGHTS of them (render/lighting.cpp sets
// them from Frame::lights(); the headlight is one of them when the scene names none).
#include "lib/latch.glsl"
#include "lib/constants.glsl"

#if MODEL == MODEL_SINGLE_SCATTERING
// xyz: the unit direction toward a directional light (w = 0), or a point light's world
// position (w = 1).
uniform vec4 uLightPlacement[LIGHTS];
vec4 gLightPlacement[LIGHTS];
uniform vec3 uLightRadiance[LIGHTS];  // colour x intensity
vec3 gLightRadiance[LIGHTS];
uniform float uLightMinDistance2;     // a point light's r^2 is taken as at least this
float gLightMinDistance2;

struct LightPath {
  vec3 toward;      // unit, from the sample toward the light
  float distance;   // to a point light; 3e38 for a directional one
  vec3 irradiance;  // E at the sample before attenuation: radiance, / r^2 for a point light
};

LightPath lightPath(int l, vec3 x) {
  vec4 p = gLightPlacement[l];
  if (p.w == 0.0) return LightPath(p.xyz, 3.0e38, gLightRadiance[l]);
  vec3 d = p.xyz - x;
  float r2 = dot(d, d);
  // A light inside the volume: 1 / r^2 bounded by the smallest voxel spacing, never inf.
  vec3 toward = r2 > 0.0 ? d * inversesqrt(r2) : vec3(0.0, 0.0, 1.0);
  return LightPath(toward, sqrt(r2), gLightRadiance[l] / max(r2, gLightMinDistance2));
}
#endif

// The uniforms above, latched into their copies (lib/latch.glsl).
void latchLights() {
#if MODEL == MODEL_SINGLE_SCATTERING
  for (int i = 0; i < LIGHTS; ++i) {
    gLightPlacement[i] = latched(uLightPlacement[i]);
    gLightRadiance[i] = latched(uLightRadiance[i]);
  }
  gLightMinDistance2 = latched(uLightMinDistance2);
#endif
}
