// What the ray caster builds is exactly what the compiled variant samples: for every
// blend x classification x shading x gradient source x gradient opacity, the derived
// textures (classified volume, pre-integration table, gradient volume) that exist after a
// render equal the derived samplers the program really reads (the GLSL compiler drops
// unused uniforms), and every sampler it reads was bound.
#include <gtest/gtest.h>

#include <iterator>
#include <set>

#include "support/gl_fixture.hpp"
#include "support/phantoms.hpp"

namespace volray {
namespace {

std::set<std::string> activeSamplers(GLuint program) {
  std::set<std::string> names;
  for (const auto& [name, type] : test::activeUniforms(program))
    if (type == GL_SAMPLER_1D || type == GL_SAMPLER_2D || type == GL_SAMPLER_3D) names.insert(name);
  return names;
}

// The derived textures the last render built are exactly those its program samples, and
// every sampler it reads was bound.
void expectBuiltEqualsSampled(const Raycaster& r, const std::string& name) {
  const std::set<std::string> derived = {"uBricks",         "uClassifiedVolume",
                                         "uGradientVolume", "uPreintegrationTable",
                                         "uLightVolume",    "uSegmentTable"};
  std::set<std::string> sampled = activeSamplers(r.lastProgram()), sampledDerived;
  for (const auto& n : sampled)
    if (derived.count(n)) sampledDerived.insert(n);
  std::vector<std::string> built = r.derivedTextures();
  EXPECT_EQ(std::set<std::string>(built.begin(), built.end()), sampledDerived) << name;
  for (const auto& n : sampled)
    EXPECT_TRUE(std::count(r.boundSamplers().begin(), r.boundSamplers().end(), n))
        << name << ": " << n << " is sampled but was not bound";
}

TEST(RaycasterResources, BuiltEqualsSampledForEveryCombination) {
  Volume v = test::blobPhantom();
  TransferFunction tf = test::constantTf({1, 0.5, 0.2}, 0.3);
  Camera cam = CameraSpec{}.resolve(v.bounds());
  Raycaster r(test::sharedContext());
  int combinations = 0;
  for (const auto& blend : kBlendNames)
    for (const auto& classification : kClassificationNames)
      for (const auto& shading : kShadingModelNames)
        for (const auto& gradient : kGradientSourceNames)
          for (bool gradientOpacity : {false, true}) {
            RenderSettings s;
            s.width = s.height = 8;
            s.blend = blend.value;
            s.iso = blend.value == Blend::isosurface ? std::optional(0.5) : std::nullopt;
            s.classification = classification.value;
            s.shading.model = shading.value;
            s.gradient = gradient.value;
            if (gradientOpacity) s.gradientOpacity = glm::dvec2(0, 1);
            std::string name = std::string(blend.name) + " " + classification.name + " " +
                               shading.name + " " + gradient.name +
                               (gradientOpacity ? " gradient-opacity" : "");
            r.upload(v, TextureFormat::r32f);  // drops the derived textures
            r.render(test::frameOf(v, tf, cam, s, 0.5));
            expectBuiltEqualsSampled(r, name);
            ++combinations;
          }
  EXPECT_EQ(combinations, int(std::size(kBlendNames) * std::size(kClassificationNames) *
                              std::size(kShadingModelNames) * std::size(kGradientSourceNames) * 2));
  EXPECT_GE(combinations, 270);  // every table was walked
}

// The optical models (CONTRACT §10) with every classification and shading model: the light
// volume exists exactly when single scattering's shadows come from it.
TEST(RaycasterResources, BuiltEqualsSampledForEveryOpticalModel) {
  Volume v = test::blobPhantom();
  TransferFunction tf = test::constantTf({1, 0.5, 0.2}, 0.3);
  Camera cam = CameraSpec{}.resolve(v.bounds());
  Raycaster r(test::sharedContext());
  int combinations = 0;
  for (const auto& model : kOpticalModelNames)
    for (const auto& shadows : kShadowMethodNames)
      for (const auto& classification : kClassificationNames)
        for (const auto& shading : kShadingModelNames) {
          RenderSettings s;
          s.width = s.height = 8;
          s.model = model.value;
          s.scattering.shadows = shadows.value;
          s.classification = classification.value;
          s.shading.model = shading.value;
          std::string name = std::string(model.name) + " " + shadows.name + " " +
                             classification.name + " " + shading.name;
          r.upload(v, TextureFormat::r32f);
          r.render(test::frameOf(v, tf, cam, s, 0.5));
          expectBuiltEqualsSampled(r, name);
          ++combinations;
        }
  EXPECT_EQ(combinations, int(std::size(kOpticalModelNames) * std::size(kShadowMethodNames) *
                              std::size(kClassificationNames) * std::size(kShadingModelNames)));
}

}  // namespace
}  // namespace volray
