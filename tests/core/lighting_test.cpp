// The phase functions of CONTRACT §10 against numerical integrals over the sphere, and the
// scene's render.model / render.scattering fields: what they accept, refuse and what a
// frame keeps of them.
#include "core/lighting.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/field.hpp"
#include "core/frame.hpp"
#include "core/scene.hpp"
#include "support/phantoms.hpp"

namespace volray {
namespace {

// The integral over the sphere of p(cos theta) w(cos theta): azimuth gives 2 pi, adaptive
// Simpson in cos theta (HG at g = 0.999 peaks 1e-6 wide at cos theta = 1). The interval is
// cut into 64 parts first so that no peak falls between the first samples.
template <class W>
double overSphere(const Phase& p, W weight) {
  auto f = [&](double c) { return phaseValue(p, c) * weight(c); };
  double sum = 0;
  for (int k = 0; k < 64; ++k) {
    double a = -1 + k / 32.0, b = a + 1 / 32.0, fa = f(a), fm = f(0.5 * (a + b)), fb = f(b);
    sum += adaptiveSimpson(f, a, b, fa, fm, fb, (b - a) * (fa + 4 * fm + fb) / 6, 1e-10, 0);
  }
  return sum * 2 * M_PI;
}

Phase phaseOf(PhaseFunction f, double g = 0, double g2 = 0, double w = 0.5) {
  Phase p;
  p.function = f;
  p.g = g;
  p.g2 = g2;
  p.weight = w;
  return p;
}

TEST(PhaseFunction, EachIntegratesToOneOverTheSphere) {
  for (double g : {-0.9, -0.5, 0.0, 0.3, 0.9}) {
    for (PhaseFunction f : {PhaseFunction::isotropic, PhaseFunction::henyeyGreenstein,
                            PhaseFunction::schlick, PhaseFunction::rayleigh}) {
      EXPECT_NEAR(overSphere(phaseOf(f, g), [](double) { return 1.0; }), 1.0, 1e-4)
          << toString(f) << " g " << g;
    }
    EXPECT_NEAR(
        overSphere(phaseOf(PhaseFunction::mixture, g, -0.4, 0.7), [](double) { return 1.0; }), 1.0,
        1e-4);
  }
  // At the extremes the peak is ~1e5 per steradian and 1e-3 rad wide.
  for (double g : {-0.999, 0.999})
    for (PhaseFunction f : {PhaseFunction::henyeyGreenstein, PhaseFunction::schlick})
      EXPECT_NEAR(overSphere(phaseOf(f, g), [](double) { return 1.0; }), 1.0, 1e-4)
          << toString(f) << " g " << g;
}

TEST(PhaseFunction, HenyeyGreensteinsMeanCosineIsG) {
  for (double g : {-0.8, -0.2, 0.0, 0.5, 0.9})
    EXPECT_NEAR(overSphere(phaseOf(PhaseFunction::henyeyGreenstein, g), [](double c) { return c; }),
                g, 1e-4);
  // The mixture's is the weighted mean of its lobes'; Rayleigh's and isotropic's are 0.
  EXPECT_NEAR(
      overSphere(phaseOf(PhaseFunction::mixture, 0.6, -0.3, 0.25), [](double c) { return c; }),
      0.25 * 0.6 + 0.75 * -0.3, 1e-4);
  EXPECT_NEAR(overSphere(phaseOf(PhaseFunction::rayleigh), [](double c) { return c; }), 0, 1e-6);
}

// Schlick's k = 1.55 g - 0.55 g^3 exceeds 1 for |g| > 0.938 (the phase function would turn
// negative and infinite); k is bounded to |k| <= 0.9999.
TEST(PhaseFunction, SchlicksKStaysBelowOne) {
  EXPECT_GT(1.55 * 0.95 - 0.55 * std::pow(0.95, 3), 1.0);  // the formula alone
  for (double g : {-0.999, -0.95, 0.95, 0.999}) EXPECT_LE(std::abs(schlickK(g)), 0.9999);
  EXPECT_DOUBLE_EQ(schlickK(0.5), 1.55 * 0.5 - 0.55 * 0.125);
}

// Schlick's approximation keeps HG's mean cosine to within 0.08 and its shape to an L1
// distance of at most 0.43 over g in [-0.9, 0.9] (measured here: 0.075 and 0.42, both worst
// at |g| = 0.9; for |g| <= 0.5 it is far closer).
TEST(PhaseFunction, SchlickStaysNearHenyeyGreenstein) {
  double worstMean = 0, worstL1 = 0, worstL1Half = 0;
  for (int k = -90; k <= 90; k += 5) {
    double g = k / 100.0;
    Phase s = phaseOf(PhaseFunction::schlick, g), hg = phaseOf(PhaseFunction::henyeyGreenstein, g);
    worstMean = std::max(worstMean, std::abs(overSphere(s, [](double c) { return c; }) - g));
    double l1 = 0;
    for (int i = 0; i < 20000; ++i) {
      double c = -1 + (i + 0.5) / 10000.0;
      l1 += std::abs(phaseValue(s, c) - phaseValue(hg, c)) * 2 * M_PI / 10000.0;
    }
    worstL1 = std::max(worstL1, l1);
    if (std::abs(g) <= 0.5) worstL1Half = std::max(worstL1Half, l1);
  }
  EXPECT_LT(worstMean, 0.08);
  EXPECT_LT(worstL1, 0.43);
  EXPECT_LT(worstL1Half, 0.15);
}

TEST(PhaseFunction, StaysFiniteAtTheExtremes) {
  for (double g : {-0.999, 0.999})
    for (double c : {-1.0, 0.0, 1.0})
      for (PhaseFunction f : {PhaseFunction::henyeyGreenstein, PhaseFunction::schlick}) {
        double v = phaseValue(phaseOf(f, g), c);
        EXPECT_TRUE(std::isfinite(v) && v >= 0) << toString(f) << " g " << g << " cos " << c;
      }
}

Scene parse(const std::string& render) {
  return Scene::parse(Json::parse(R"({"volume": "v.vti", "render": )" + render + "}"), "scene.json",
                      "");
}

std::string errorOf(const std::string& render) {
  try {
    parse(render);
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(ScatteringScene, ReadsAndWritesEveryField) {
  Scene s = parse(R"({"model": "single-scattering", "scattering": {"albedo": 0.8,
      "phase": {"function": "mixture", "g": 0.7, "g2": -0.2, "weight": 0.9},
      "lights": [{"direction": [0, 0, 2], "color": [1, 0.9, 0.8], "intensity": 20},
                 {"position": [10, 20, 30]}, {}],
      "shadows": "light-volume", "shadow_step": 1.5, "light_volume_scale": 0.25,
      "surface_weight": 0.3}})");
  const Scattering& sc = s.render.scattering;
  EXPECT_EQ(s.render.model, OpticalModel::singleScattering);
  EXPECT_EQ(sc.albedo, 0.8);
  EXPECT_EQ(sc.phase, phaseOf(PhaseFunction::mixture, 0.7, -0.2, 0.9));
  ASSERT_EQ(sc.lights.size(), 3u);
  EXPECT_EQ(*sc.lights[0].direction, glm::dvec3(0, 0, 1));  // normalised
  EXPECT_EQ(sc.lights[0].intensity, 20);
  EXPECT_EQ(*sc.lights[1].position, glm::dvec3(10, 20, 30));
  EXPECT_EQ(sc.lights[1].intensity, kDefaultLightIntensity);
  EXPECT_FALSE(sc.lights[2].direction || sc.lights[2].position);  // a headlight
  EXPECT_EQ(sc.shadows, ShadowMethod::lightVolume);
  EXPECT_EQ(sc.shadowStep, 1.5);
  EXPECT_EQ(sc.lightVolumeScale, 0.25);
  EXPECT_EQ(sc.surfaceWeight, 0.3);
  Scene again = Scene::parse(s.toJson(), "again.json", "");
  EXPECT_EQ(again.render.model, s.render.model);
  EXPECT_EQ(again.render.scattering, sc);
  // The headlight resolves to the direction toward the camera.
  std::vector<Light> lights = resolvedLights(sc, glm::dvec3(0, 1, 0));
  EXPECT_EQ(*lights[2].direction, glm::dvec3(0, -1, 0));
  EXPECT_EQ(resolvedLights(Scattering{}, glm::dvec3(0, 0, -2)).size(), 1u);
}

TEST(ScatteringScene, RefusesWhatIsOutOfRangeWithItsPath) {
  EXPECT_EQ(errorOf(R"({"model": "scattering"})"),
            "scene.json: /render/model: \"scattering\" is not one of "
            "emission-absorption|emission-only|absorption-only|single-scattering");
  EXPECT_EQ(errorOf(R"({"scattering": {"albedo": 1.5}})"),
            "scene.json: /render/scattering/albedo: must be in [0, 1]");
  EXPECT_EQ(errorOf(R"({"scattering": {"phase": {"g": 1}}})"),
            "scene.json: /render/scattering/phase/g: must be in (-1, 1)");
  EXPECT_EQ(errorOf(R"({"scattering": {"lights": [{}, {}, {}, {}, {}]}})"),
            "scene.json: /render/scattering/lights: at most 4 lights");
  EXPECT_EQ(errorOf(R"({"scattering": {"lights": [{"direction": [0, 0, 0]}]}})"),
            "scene.json: /render/scattering/lights/0/direction: must not be zero");
  EXPECT_EQ(
      errorOf(R"({"scattering": {"lights": [{"direction": [1, 0, 0], "position": [0, 0, 0]}]}})"),
      "scene.json: /render/scattering/lights/0/position: give either direction (toward a "
      "directional light) or position (a point light, world mm), not both");
  EXPECT_EQ(errorOf(R"({"scattering": {"lights": [{"intensity": -1}]}})"),
            "scene.json: /render/scattering/lights/0/intensity: must be in [0, 1e12]");
  EXPECT_EQ(errorOf(R"({"scattering": {"shadow_step": 0}})"),
            "scene.json: /render/scattering/shadow_step: must be in [0.01, 100] primary steps");
  EXPECT_EQ(errorOf(R"({"scattering": {"light_volume_scale": 2}})"),
            "scene.json: /render/scattering/light_volume_scale: must be in (0, 1]");
  EXPECT_EQ(errorOf(R"({"scattering": {"glow": 1}})"),
            "scene.json: /render/scattering/glow: unknown field");
}

Volume grid() {
  return test::constantCube(4, 1.0, 0.0);
}

RenderSettings settingsOf(const std::string& render) {
  return parse(render).render;
}

Frame frameOf(const RenderSettings& s) {
  TransferFunction tf;
  tf.color = {{0, {1, 1, 1}}};
  tf.opacity = {{0, 0.5}};
  return resolveFrame(s, tf, Camera{}, grid());
}

TEST(ScatteringFrame, KeepsOnlyWhatTheModelUses) {
  // Other models: no scattering settings; pre-integration (an emission-absorption table)
  // becomes post-interpolative; emission-only and absorption-only have no shading, and
  // emission-only no early termination.
  Frame ea = frameOf(settingsOf(R"({"scattering": {"albedo": 0.2}})"));
  EXPECT_EQ(ea.settings().scattering, Scattering{});
  Frame eo = frameOf(settingsOf(R"({"model": "emission-only", "classification": "preintegrated",
                                    "shading": {"model": "blinn-phong"}})"));
  EXPECT_EQ(eo.settings().classification, Classification::post);
  EXPECT_EQ(eo.settings().shading.model, ShadingModel::none);
  EXPECT_EQ(eo.settings().termination, 0);
  Frame ao = frameOf(settingsOf(R"({"model": "absorption-only", "classification": "pre"})"));
  EXPECT_EQ(ao.settings().classification, Classification::pre);  // pre-interpolative stays
  EXPECT_GT(ao.settings().termination, 0);
  // Single scattering keeps its own; the phase keeps only what its function reads.
  Frame ss = frameOf(settingsOf(R"({"model": "single-scattering",
      "scattering": {"phase": {"function": "schlick", "g": 0.4, "g2": 0.3, "weight": 0.2},
                     "light_volume_scale": 0.25, "surface_weight": 0.9}})"));
  EXPECT_EQ(ss.settings().scattering.phase, phaseOf(PhaseFunction::schlick, 0.4));
  EXPECT_EQ(ss.settings().scattering.lightVolumeScale, 0.5);  // shadow rays: no light volume
  EXPECT_EQ(ss.settings().scattering.surfaceWeight, 0.5);     // unshaded: no surface term
  EXPECT_EQ(ss.settings().scattering.shadows, ShadowMethod::ray);
  EXPECT_EQ(frameOf(settingsOf(R"({"model": "single-scattering",
      "scattering": {"shadows": "light-volume"}})"))
                .settings()
                .scattering.shadows,
            ShadowMethod::lightVolume);
  // Only compositing has an optical model.
  Frame mip = frameOf(settingsOf(R"({"model": "single-scattering", "blend": "mip"})"));
  EXPECT_EQ(mip.settings().model, OpticalModel::emissionAbsorption);
  EXPECT_EQ(mip.settings().scattering, Scattering{});
}

}  // namespace
}  // namespace volray
