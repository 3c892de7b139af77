// resolve() is the one place a scene's unused features are turned off and the derived
// tables it needs are named.
#include "core/frame.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace volray {
namespace {

Volume grid() {
  Volume v;
  v.dims = {4, 4, 4};
  v.spacing = {0.8, 0.5, 2.0};
  v.values.held().assign(64, 0.0f);
  v.finalize("grid");
  return v;
}

Frame frameWith(RenderSettings s) {
  TransferFunction tf;
  tf.color = {{0, {1, 1, 1}}};
  tf.opacity = {{0, 0.5}};
  return resolveFrame(s, tf, Camera{}, grid());
}

TEST(Frame, StepIsResolvedToMillimetres) {
  RenderSettings s;
  EXPECT_DOUBLE_EQ(frameWith(s).step(), 0.25);  // half the smallest spacing
  s.step = StepLength(3, true);
  EXPECT_DOUBLE_EQ(frameWith(s).step(), 1.5);  // 3 voxels of 0.5 mm
  EXPECT_DOUBLE_EQ(frameWith(s).settings().step->value, 1.5);
  EXPECT_FALSE(frameWith(s).settings().step->voxels);  // one step, in mm, downstream
}

TEST(Frame, BlendModesTurnOffWhatTheyDoNotUse) {
  RenderSettings s;
  s.blend = Blend::mip;
  s.classification = Classification::preintegrated;
  s.shading.model = ShadingModel::blinnPhong;
  s.gradient = GradientSource::sobel;
  s.gradientOpacity = glm::dvec2(1, 2);
  s.iso = 5;
  Frame mip = frameWith(s);
  EXPECT_EQ(mip.settings().classification, Classification::post);
  EXPECT_EQ(mip.settings().shading.model, ShadingModel::none);
  EXPECT_EQ(mip.settings().gradient, GradientSource::central);
  EXPECT_FALSE(mip.settings().gradientOpacity);
  EXPECT_FALSE(mip.settings().iso);
  EXPECT_FALSE(mip.usesGradient());
  EXPECT_EQ(mip.settings().termination, 0);
  EXPECT_TRUE(mip.settings().skipEmpty);  // runs that cannot beat the running max
  s.blend = Blend::average;               // needs every sample
  EXPECT_FALSE(frameWith(s).settings().skipEmpty);

  Volume masked;  // a NaN voxel: a MIP must ask each sample whether it is valid
  masked.dims = {4, 4, 4};
  masked.values.held().assign(64, 0.5f);
  masked.values.held()[5] = std::nanf("");
  masked.finalize("masked grid");
  ASSERT_TRUE(masked.masked());
  s.blend = Blend::mip;
  EXPECT_FALSE(resolveFrame(s, frameWith(s).tf(), Camera{}, masked).settings().skipEmpty);
  EXPECT_TRUE(resolveFrame(s, frameWith(s).tf(), Camera{}, masked).masked());
  s.blend = Blend::composite;
  EXPECT_TRUE(resolveFrame(s, frameWith(s).tf(), Camera{}, masked).settings().skipEmpty);

  s.blend = Blend::isosurface;  // shaded, with the iso; no classification, no opacity ramp
  Frame iso = frameWith(s);
  EXPECT_EQ(iso.settings().shading.model, ShadingModel::blinnPhong);
  EXPECT_DOUBLE_EQ(*iso.settings().iso, 5);
  EXPECT_TRUE(iso.usesGradient());
  EXPECT_EQ(iso.settings().classification, Classification::post);
  EXPECT_FALSE(iso.settings().gradientOpacity);

  s.blend = Blend::composite;
  Frame composite = frameWith(s);
  EXPECT_EQ(composite.settings().classification, Classification::preintegrated);
  EXPECT_EQ(composite.settings().gradient, GradientSource::sobel);
  EXPECT_GT(composite.settings().termination, 0);
  EXPECT_TRUE(composite.settings().skipEmpty);
  EXPECT_TRUE(iso.settings().skipEmpty);
  EXPECT_FALSE(composite.settings().iso);
}

TEST(Frame, UnshadedFramesTakeNoGradient) {
  RenderSettings s;
  s.gradient = GradientSource::precomputed;
  s.shading.shininess = 99;
  Frame f = frameWith(s);
  EXPECT_FALSE(f.usesGradient());
  EXPECT_EQ(f.settings().gradient, GradientSource::central);
  EXPECT_DOUBLE_EQ(f.settings().shading.shininess, Shading{}.shininess);
  s.gradientOpacity = glm::dvec2(10, 20);  // the opacity ramp alone needs the gradient
  EXPECT_TRUE(frameWith(s).usesGradient());
  EXPECT_EQ(frameWith(s).settings().gradient, GradientSource::precomputed);
}

// A masked volume's gradient is central differences (CONTRACT §11).
TEST(Frame, MaskedVolumesTakeCentralDifferences) {
  RenderSettings s;
  s.shading.model = ShadingModel::blinnPhong;
  s.gradient = GradientSource::sobel;
  Volume masked = grid();
  masked.editValues()[5] = std::nanf("");
  masked.finalize("masked grid");
  Frame f = resolveFrame(s, frameWith(s).tf(), Camera{}, masked);
  EXPECT_EQ(f.settings().gradient, GradientSource::central);
  EXPECT_EQ(frameWith(s).settings().gradient, GradientSource::sobel);
}

TEST(Frame, PreintegrationSettingsLiveOnlyWithPreintegration) {
  RenderSettings s;
  s.preintegrationTableSize = 1024;
  EXPECT_EQ(frameWith(s).settings().preintegrationTableSize, 256);
  s.classification = Classification::preintegrated;
  EXPECT_EQ(frameWith(s).settings().preintegrationTableSize, 1024);
}

TEST(Frame, ResolvesTheScenesTransferFunctionAndCamera) {
  Scene scene = Scene::parse(
      Json::parse(R"({"volume": "a.vti", "transfer_function": "ramp", "camera": {"azimuth": 90},
                      "render": {"step": "2v"}})"),
      "scene.json", "");
  Volume v = grid();
  v.editValues()[5] = 100;
  v.finalize("grid");
  Frame f = resolve(scene, v);
  EXPECT_DOUBLE_EQ(f.step(), 1.0);
  EXPECT_DOUBLE_EQ(f.tf().highest(), 100);  // the ramp preset over the value range
  Camera expected = CameraSpec{}.resolve(v.bounds());
  expected.azimuth(90);
  EXPECT_NEAR(glm::length(f.camera().position - expected.position), 0, 1e-9);
}

TEST(Frame, AnIsosurfaceWithoutAnIsoValueIsRefused) {
  RenderSettings s;
  s.blend = Blend::isosurface;
  EXPECT_THROW(frameWith(s), Error);
}

}  // namespace
}  // namespace volray
