#include "core/lighting.hpp"

#include <cmath>

namespace volray {

namespace {

constexpr double kFourPi = 4 * std::numbers::pi;

// Henyey & Greenstein 1941: (1 - g^2) / (4 pi (1 + g^2 - 2 g cos)^(3/2)).
double henyeyGreenstein(double g, double cosTheta) {
  double d = 1 + g * g - 2 * g * cosTheta;
  return (1 - g * g) / (kFourPi * d * std::sqrt(d));
}

// The mean cosine of an anisotropic lobe: open (-1, 1); +-0.999 renders (tests/extremes).
double meanCosine(JsonFields& f, const char* key, double fallback) {
  auto g = f.number(key);
  if (g && !(*g > -1 && *g < 1)) f.fail(key, "must be in (-1, 1)");
  return g.value_or(fallback);
}

void parsePhase(JsonFields f, Phase& p) {
  if (auto fn = f.enumeration<PhaseFunction>("function")) p.function = *fn;
  p.g = meanCosine(f, "g", p.g);
  p.g2 = meanCosine(f, "g2", p.g2);
  if (auto w = f.number("weight")) {
    if (*w < 0 || *w > 1) f.fail("weight", "must be in [0, 1]");
    p.weight = *w;
  }
  f.finish();
}

Light parseLight(JsonFields f) {
  Light l;
  l.direction = f.vec3("direction");
  l.position = f.vec3("position");
  if (l.direction && l.position)
    f.fail("position",
           "give either direction (toward a directional light) or position "
           "(a point light, world mm), not both");
  if (l.direction) {
    if (!(glm::length(*l.direction) > 0)) f.fail("direction", "must not be zero");
    l.direction = glm::normalize(*l.direction);
  }
  if (auto c = f.vec3("color")) {
    if (glm::any(glm::lessThan(*c, glm::dvec3(0)))) f.fail("color", "must not be negative");
    l.color = *c;
  }
  if (auto i = f.number("intensity")) {
    if (*i < 0 || *i > 1e12) f.fail("intensity", "must be in [0, 1e12]");
    l.intensity = *i;
  }
  f.finish();
  return l;
}

}  // namespace

double phaseValue(const Phase& p, double cosTheta) {
  switch (p.function) {
    case PhaseFunction::isotropic:
      return 1 / kFourPi;
    case PhaseFunction::henyeyGreenstein:
      return henyeyGreenstein(p.g, cosTheta);
    case PhaseFunction::schlick: {
      double k = schlickK(p.g), d = 1 - k * cosTheta;
      return (1 - k * k) / (kFourPi * d * d);
    }
    case PhaseFunction::rayleigh:
      return 3 * (1 + cosTheta * cosTheta) / (16 * std::numbers::pi);
    case PhaseFunction::mixture:
      return p.weight * henyeyGreenstein(p.g, cosTheta) +
             (1 - p.weight) * henyeyGreenstein(p.g2, cosTheta);
  }
  return 0;
}

void parseScattering(JsonFields f, Scattering& s) {
  if (auto a = f.number("albedo")) {
    if (*a < 0 || *a > 1) f.fail("albedo", "must be in [0, 1]");
    s.albedo = *a;
  }
  if (auto p = f.object("phase")) parsePhase(*p, s.phase);
  if (const Json* lights = f.take("lights")) {
    if (!lights->is_array()) f.fail("lights", "expected an array of lights");
    if (lights->size() > std::size_t(kMaxLights))
      f.fail("lights", "at most " + std::to_string(kMaxLights) + " lights");
    s.lights.clear();
    for (std::size_t k = 0; k < lights->size(); ++k)
      s.lights.push_back(parseLight(JsonFields(
          (*lights)[k], f.source(), f.pathOf("lights") + "/" + std::to_string(k), f.origins())));
  }
  if (auto m = f.enumeration<ShadowMethod>("shadows")) s.shadows = *m;
  if (auto d = f.number("shadow_step")) {
    if (!(*d >= 0.01 && *d <= 100)) f.fail("shadow_step", "must be in [0.01, 100] primary steps");
    s.shadowStep = *d;
  }
  if (auto v = f.number("light_volume_scale")) {
    if (!(*v > 0 && *v <= 1)) f.fail("light_volume_scale", "must be in (0, 1]");
    s.lightVolumeScale = *v;
  }
  if (auto w = f.number("surface_weight")) {
    if (*w < 0 || *w > 1) f.fail("surface_weight", "must be in [0, 1]");
    s.surfaceWeight = *w;
  }
  f.finish();
}

Json scatteringJson(const Scattering& s) {
  Json lights = Json::array();
  for (const Light& l : s.lights) {
    Json j = {{"color", vec3Json(l.color)}, {"intensity", l.intensity}};
    if (l.direction) j["direction"] = vec3Json(*l.direction);
    if (l.position) j["position"] = vec3Json(*l.position);
    lights.push_back(j);
  }
  return {{"albedo", s.albedo},
          {"phase",
           {{"function", toString(s.phase.function)},
            {"g", s.phase.g},
            {"g2", s.phase.g2},
            {"weight", s.phase.weight}}},
          {"lights", lights},
          {"shadows", toString(s.shadows)},
          {"shadow_step", s.shadowStep},
          {"light_volume_scale", s.lightVolumeScale},
          {"surface_weight", s.surfaceWeight}};
}

std::vector<Light> resolvedLights(const Scattering& s, const glm::dvec3& cameraForward) {
  std::vector<Light> lights = s.lights.empty() ? std::vector<Light>(1) : s.lights;
  for (Light& l : lights)
    if (!l.direction && !l.position) l.direction = -glm::normalize(cameraForward);
  return lights;
}

}  // namespace volray
