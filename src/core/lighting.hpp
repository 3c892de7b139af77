// Optical models beyond emission-absorption (CONTRACT §10): what matter along a composite
// ray does to light, the lights of single scattering, the phase functions and how the
// light's transmittance to a sample (its shadow) is computed. Plain data and the phase
// functions' formulas, shared by the scene parser, the GPU ray caster (shaders/lib/phase.glsl
// holds the same formulas) and the CPU reference.
#pragma once

#include <glm/glm.hpp>
#include <numbers>
#include <optional>
#include <vector>

#include "core/enum_names.hpp"
#include "core/json_fields.hpp"

namespace volray {

// The lecture's integrators (Volume rendering I): emission-absorption (CONTRACT §2),
// emission only (nothing attenuates), absorption only (an attenuation image lit by the
// background), single scattering (lights attenuated on their way to each sample).
enum class OpticalModel { emissionAbsorption, emissionOnly, absorptionOnly, singleScattering };
inline constexpr EnumName<OpticalModel> kOpticalModelNames[] = {
    {OpticalModel::emissionAbsorption, "emission-absorption"},
    {OpticalModel::emissionOnly, "emission-only"},
    {OpticalModel::absorptionOnly, "absorption-only"},
    {OpticalModel::singleScattering, "single-scattering"}};
constexpr std::span<const EnumName<OpticalModel>> enumNames(OpticalModel) {
  return kOpticalModelNames;
}

enum class PhaseFunction { isotropic, henyeyGreenstein, schlick, rayleigh, mixture };
inline constexpr EnumName<PhaseFunction> kPhaseFunctionNames[] = {
    {PhaseFunction::isotropic, "isotropic"},
    {PhaseFunction::henyeyGreenstein, "henyey-greenstein"},
    {PhaseFunction::schlick, "schlick"},
    {PhaseFunction::rayleigh, "rayleigh"},
    {PhaseFunction::mixture, "mixture"}};
constexpr std::span<const EnumName<PhaseFunction>> enumNames(PhaseFunction) {
  return kPhaseFunctionNames;
}

// How a light's transmittance T_l(x) to a sample is found: a shadow ray marched from the
// sample to the light, or a light volume (T_l on a coarser grid, computed once per light
// and TF) sampled trilinearly.
enum class ShadowMethod { ray, lightVolume };
inline constexpr EnumName<ShadowMethod> kShadowMethodNames[] = {
    {ShadowMethod::ray, "ray"}, {ShadowMethod::lightVolume, "light-volume"}};
constexpr std::span<const EnumName<ShadowMethod>> enumNames(ShadowMethod) {
  return kShadowMethodNames;
}

struct Phase {
  PhaseFunction function = PhaseFunction::isotropic;
  double g = 0;         // mean cosine, (-1, 1): Henyey-Greenstein, Schlick, the first lobe
  double g2 = 0;        // mixture: the second Henyey-Greenstein lobe
  double weight = 0.5;  // mixture: w of w p_HG(g) + (1 - w) p_HG(g2)
  bool operator==(const Phase&) const = default;
};

// p(cos theta) per steradian, theta between the light's direction of travel and the
// direction of scattering; each integrates to 1 over the sphere.
double phaseValue(const Phase& phase, double cosTheta);
// Schlick's k for a mean cosine g (Blasi, Le Saec & Schlick 1993): k = 1.55 g - 0.55 g^3,
// bounded to |k| <= 0.9999: the cubic exceeds 1 for |g| > 0.938, where the phase function
// would turn negative and pass through infinity.
inline double schlickK(double g) {
  double k = 1.55 * g - 0.55 * g * g * g;
  return k > 0.9999 ? 0.9999 : (k < -0.9999 ? -0.9999 : k);
}

// 4 pi: a light of this intensity and colour c makes an unshadowed isotropic scatterer of
// albedo 1 as bright as its TF colour, as emission-absorption would show it.
inline constexpr double kDefaultLightIntensity = 4 * std::numbers::pi;
inline constexpr int kMaxLights = 4;

struct Light {
  // At most one of the two: the unit direction toward a directional light (world), or the
  // world position (mm) of a point light, whose irradiance falls off as 1 / r^2. Neither:
  // the headlight, a directional light toward the camera.
  std::optional<glm::dvec3> direction, position;
  glm::dvec3 color{1.0};
  double intensity = kDefaultLightIntensity;
  bool operator==(const Light&) const = default;
};

struct Scattering {
  double albedo = 1;  // sigma_s / sigma_t, [0, 1]
  Phase phase;
  std::vector<Light> lights;  // at most kMaxLights; none: the headlight (toward the camera)
  ShadowMethod shadows = ShadowMethod::ray;
  double shadowStep = 2;          // a shadow ray's step, in primary steps (> 0)
  double lightVolumeScale = 0.5;  // light-volume texels per voxel per axis, (0, 1]
  // With a shading model (CONTRACT §3): the weight w of the shadowed surface shading in
  // (1 - w) scattering + w surface, [0, 1].
  double surfaceWeight = 0.5;
  bool operator==(const Scattering&) const = default;
};

// render.scattering of a scene (errors name the field's path) and back.
void parseScattering(JsonFields fields, Scattering& scattering);
Json scatteringJson(const Scattering& scattering);

// The lights a frame uses: the scene's (one headlight when it names none), each headlight
// resolved to the direction toward the camera.
std::vector<Light> resolvedLights(const Scattering& scattering, const glm::dvec3& cameraForward);

}  // namespace volray
