// plan() is the one place the GPU's decisions are taken: which derived textures a frame
// builds, which walk its shader takes, how it skips empty space.
#include "render/gpu_plan.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "support/phantoms.hpp"

namespace volray {
namespace {

// 4^3 voxels of an anisotropic spacing; the plan reads its size and mask, not its values.
Volume grid() {
  return test::makeVolume({4, 4, 4}, {0.8, 0.5, 2.0}, {0, 0, 0},
                          [](const glm::dvec3&) { return 0.0; });
}

TransferFunction whiteTf() {
  TransferFunction tf;
  tf.color = {{0, {1, 1, 1}}};
  tf.opacity = {{0, 0.5}};
  return tf;
}

GpuPlan planWith(const RenderSettings& s, const Volume& volume = grid()) {
  return plan(resolveFrame(s, whiteTf(), Camera{}, volume), volume);
}

TEST(GpuPlan, BlendModesBuildOnlyWhatTheyUse) {
  RenderSettings s;
  s.blend = Blend::mip;
  s.classification = Classification::preintegrated;
  s.shading.model = ShadingModel::blinnPhong;
  s.gradient = GradientSource::sobel;
  s.gradientOpacity = glm::dvec2(1, 2);
  s.iso = 5;
  GpuPlan mip = planWith(s);
  EXPECT_FALSE(mip.gradientVolume || mip.classifiedVolume || mip.preintegrationTable ||
               mip.earlyTermination || mip.segmentTable || mip.defersBlend);
  EXPECT_TRUE(mip.emptySpaceSkipping);  // runs that cannot beat the running max
  EXPECT_TRUE(mip.skipsByExtremum);
  EXPECT_FALSE(mip.skipsByLeapDistance);
  s.blend = Blend::average;  // needs every sample
  EXPECT_FALSE(planWith(s).emptySpaceSkipping);

  Volume masked;  // a NaN voxel: a MIP must ask each sample whether it is valid
  masked.dims = {4, 4, 4};
  masked.values.held().assign(64, 0.5f);
  masked.values.held()[5] = std::nanf("");
  masked.finalize("masked grid");
  ASSERT_TRUE(masked.masked());
  s.blend = Blend::mip;
  EXPECT_FALSE(planWith(s, masked).emptySpaceSkipping);
  EXPECT_TRUE(planWith(s, masked).validityMask);
  EXPECT_FALSE(planWith(s).validityMask);
  s.blend = Blend::composite;
  EXPECT_TRUE(planWith(s, masked).emptySpaceSkipping);
  EXPECT_TRUE(planWith(s, masked).skipsByLeapDistance);

  s.blend = Blend::isosurface;  // shaded, with the iso; no classification, no opacity ramp
  GpuPlan iso = planWith(s);
  EXPECT_TRUE(iso.gradientVolume);
  EXPECT_FALSE(iso.preintegrationTable);
  EXPECT_TRUE(iso.emptySpaceSkipping);
  EXPECT_FALSE(iso.skipsByLeapDistance || iso.skipsByExtremum);  // by value ranges

  s.blend = Blend::composite;
  GpuPlan composite = planWith(s);
  EXPECT_TRUE(composite.preintegrationTable);
  EXPECT_FALSE(composite.segmentTable);  // pre-integrated: the table holds the segments
  EXPECT_TRUE(composite.gradientVolume);
  EXPECT_TRUE(composite.earlyTermination);
  EXPECT_TRUE(composite.emptySpaceSkipping && composite.skipsByLeapDistance);
  s.classification = Classification::post;
  EXPECT_TRUE(planWith(s).segmentTable);
  s.classification = Classification::pre;
  EXPECT_TRUE(planWith(s).classifiedVolume);
}

TEST(GpuPlan, TheOpacityRampAloneNeedsTheGradient) {
  RenderSettings s;
  s.gradient = GradientSource::precomputed;
  EXPECT_FALSE(planWith(s).gradientVolume);  // unshaded: the source is turned off
  s.gradientOpacity = glm::dvec2(10, 20);
  EXPECT_TRUE(planWith(s).gradientVolume);
}

// Which shaded frames take their gradient (and f) from the texture of (grad f, f): the
// trilinear ones, central or precomputed, not masked, up to kFieldWithGradientVoxels.
TEST(GpuPlan, ShadedTrilinearFramesTakeTheGradientFromOneTexture) {
  RenderSettings s;
  s.shading.model = ShadingModel::blinnPhong;
  GpuPlan post = planWith(s);
  EXPECT_TRUE(post.fieldWithGradient && post.samplesFieldWithGradient);
  EXPECT_TRUE(post.gradientVolume);
  EXPECT_FALSE(post.defersBlend);  // the normal comes with f
  EXPECT_EQ(post.gradientVolumeSource, GradientSource::precomputed);
  s.classification = Classification::preintegrated;
  GpuPlan pre = planWith(s);
  EXPECT_TRUE(pre.fieldWithGradient);
  EXPECT_FALSE(pre.samplesFieldWithGradient);  // it classifies at the cuts, not the midpoint
  EXPECT_TRUE(pre.defersBlend);
  s.classification = Classification::post;
  s.gradient = GradientSource::sobel;
  EXPECT_FALSE(planWith(s).fieldWithGradient);
  EXPECT_EQ(planWith(s).gradientVolumeSource, GradientSource::sobel);
  s.gradient = GradientSource::central;
  s.interpolation = Interpolation::cubic;  // six B-spline samples: another gradient
  EXPECT_FALSE(planWith(s).fieldWithGradient || planWith(s).gradientVolume);
  s.interpolation = Interpolation::linear;
  Volume masked = grid();
  masked.editValues()[5] = std::nanf("");
  masked.finalize("masked grid");
  EXPECT_FALSE(planWith(s, masked).fieldWithGradient);
  // Past the size, six samples: the volume's memory matters more there. (The voxel count
  // alone decides, so no voxels are needed.)
  Frame frame = resolveFrame(s, whiteTf(), Camera{}, grid());
  EXPECT_TRUE(plan(frame, kFieldWithGradientVoxels).fieldWithGradient);
  EXPECT_FALSE(plan(frame, kFieldWithGradientVoxels + 1).fieldWithGradient);
  EXPECT_TRUE(plan(frame, kFieldWithGradientVoxels + 1).defersBlend);
}

TEST(GpuPlan, OpticalModelsBuildWhatTheyUse) {
  RenderSettings s;
  s.model = OpticalModel::emissionOnly;
  EXPECT_FALSE(planWith(s).earlyTermination);  // no transmittance to end a ray
  EXPECT_FALSE(planWith(s).segmentTable);      // a blend file of its own
  s.model = OpticalModel::absorptionOnly;
  EXPECT_TRUE(planWith(s).earlyTermination);
  s.model = OpticalModel::singleScattering;
  EXPECT_FALSE(planWith(s).lightVolume);  // shadow rays
  EXPECT_TRUE(planWith(s).defersBlend);   // the scattered source is costly
  s.scattering.shadows = ShadowMethod::lightVolume;
  EXPECT_TRUE(planWith(s).lightVolume);
  s.blend = Blend::mip;  // only compositing has an optical model
  EXPECT_FALSE(planWith(s).lightVolume);
}

}  // namespace
}  // namespace volray
