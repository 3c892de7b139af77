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
  v.values.assign(64, 0.0f);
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
  EXPECT_FALSE(mip.usesGradient() || mip.usesGradientVolume() || mip.usesClassifiedVolume() ||
               mip.usesPreintegrationTable() || mip.usesEarlyTermination());
  EXPECT_TRUE(mip.usesEmptySpaceSkipping());  // runs that cannot beat the running max
  s.blend = Blend::average;                   // needs every sample
  EXPECT_FALSE(frameWith(s).usesEmptySpaceSkipping());

  Volume masked;  // a NaN voxel: a MIP must ask each sample whether it is valid
  masked.dims = {4, 4, 4};
  masked.values.assign(64, 0.5f);
  masked.values[5] = std::nanf("");
  masked.finalize("masked grid");
  ASSERT_TRUE(masked.masked());
  s.blend = Blend::mip;
  EXPECT_FALSE(resolveFrame(s, frameWith(s).tf(), Camera{}, masked).usesEmptySpaceSkipping());
  s.blend = Blend::composite;
  EXPECT_TRUE(resolveFrame(s, frameWith(s).tf(), Camera{}, masked).usesEmptySpaceSkipping());

  s.blend = Blend::isosurface;  // shaded, with the iso; no classification, no opacity ramp
  Frame iso = frameWith(s);
  EXPECT_EQ(iso.settings().shading.model, ShadingModel::blinnPhong);
  EXPECT_DOUBLE_EQ(*iso.settings().iso, 5);
  EXPECT_TRUE(iso.usesGradientVolume());
  EXPECT_FALSE(iso.usesPreintegrationTable());
  EXPECT_FALSE(iso.settings().gradientOpacity);

  s.blend = Blend::composite;
  Frame composite = frameWith(s);
  EXPECT_TRUE(composite.usesPreintegrationTable());
  EXPECT_TRUE(composite.usesGradientVolume());
  EXPECT_TRUE(composite.usesEarlyTermination());
  EXPECT_TRUE(composite.usesEmptySpaceSkipping());
  EXPECT_TRUE(iso.usesEmptySpaceSkipping());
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
  EXPECT_TRUE(frameWith(s).usesGradientVolume());
}

// Which shaded frames take their gradient (and f) from the texture of (grad f, f): the
// trilinear ones, central or precomputed, not masked, up to kFieldWithGradientVoxels.
TEST(Frame, ShadedTrilinearFramesTakeTheGradientFromOneTexture) {
  RenderSettings s;
  s.shading.model = ShadingModel::blinnPhong;
  Frame post = frameWith(s);
  EXPECT_TRUE(post.usesFieldWithGradient() && post.samplesFieldWithGradient());
  EXPECT_TRUE(post.usesGradientVolume());
  EXPECT_FALSE(post.defersBlend());  // the normal comes with f
  EXPECT_EQ(post.gradientVolumeSource(), GradientSource::precomputed);
  s.classification = Classification::preintegrated;
  Frame pre = frameWith(s);
  EXPECT_TRUE(pre.usesFieldWithGradient());
  EXPECT_FALSE(pre.samplesFieldWithGradient());  // it classifies at the cuts, not the midpoint
  EXPECT_TRUE(pre.defersBlend());
  s.classification = Classification::post;
  s.gradient = GradientSource::sobel;
  EXPECT_FALSE(frameWith(s).usesFieldWithGradient());
  EXPECT_EQ(frameWith(s).gradientVolumeSource(), GradientSource::sobel);
  s.gradient = GradientSource::central;
  s.interpolation = Interpolation::cubic;  // six B-spline samples: another gradient
  EXPECT_FALSE(frameWith(s).usesFieldWithGradient() || frameWith(s).usesGradientVolume());
  s.interpolation = Interpolation::linear;
  Volume masked = grid();
  masked.editValues()[5] = std::nanf("");
  masked.finalize("masked grid");
  EXPECT_FALSE(resolveFrame(s, post.tf(), Camera{}, masked).usesFieldWithGradient());
  // Past the size, six samples: the volume's memory matters more there. (Dims alone: the
  // decision reads the voxel count, not the voxels.)
  Volume large = grid(), larger = grid();
  large.dims = {256, 256, 128};  // 2^23 voxels
  larger.dims = {256, 256, 129};
  EXPECT_TRUE(resolveFrame(s, post.tf(), Camera{}, large).usesFieldWithGradient());
  EXPECT_FALSE(resolveFrame(s, post.tf(), Camera{}, larger).usesFieldWithGradient());
  EXPECT_TRUE(resolveFrame(s, post.tf(), Camera{}, larger).defersBlend());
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
