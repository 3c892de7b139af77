// A variant holds only the features a frame uses: settings a blend mode ignores, and
// uniforms, make no new variant; every feature that changes the code does.
#include "render/shader_variant.hpp"

#include <gtest/gtest.h>

#include "support/frames.hpp"
#include "support/variants.hpp"

namespace volray {
namespace {

std::string keyOf(const RenderSettings& s, bool parallel = false) {
  Camera camera;
  camera.parallel = parallel;
  TransferFunction tf;
  tf.color = {{0, {1, 1, 1}}};
  tf.opacity = {{0, 0.5}};
  return test::variantOf(Volume{}, tf, camera, s, 1.0).key;
}

TEST(ShaderVariant, KeyFollowsTheFeaturesInUseOnly) {
  RenderSettings a, b;
  b.termination = 0;
  EXPECT_NE(keyOf(a), keyOf(b));
  EXPECT_NE(keyOf(a), keyOf(a, true));
  RenderSettings c = a;
  c.background = {1, 1, 1};  // a uniform: same shader
  EXPECT_EQ(keyOf(a), keyOf(c));
  // Features a blend mode does not use do not make another variant.
  RenderSettings mip, mipShaded;
  mip.blend = mipShaded.blend = Blend::mip;
  mipShaded.shading.model = ShadingModel::blinnPhong;
  mipShaded.classification = Classification::preintegrated;
  mipShaded.gradientOpacity = glm::dvec2(1, 2);
  EXPECT_EQ(keyOf(mip), keyOf(mipShaded));
  RenderSettings unshadedSobel = a;
  unshadedSobel.gradient = GradientSource::sobel;  // no shading: no gradient is taken
  EXPECT_EQ(keyOf(a), keyOf(unshadedSobel));
  RenderSettings shaded = a, shadedSobel = a, shadedPrecomputed = a;
  shaded.shading.model = shadedSobel.shading.model = shadedPrecomputed.shading.model =
      ShadingModel::blinnPhong;
  shadedSobel.gradient = GradientSource::sobel;
  shadedPrecomputed.gradient = GradientSource::precomputed;
  EXPECT_NE(keyOf(shaded), keyOf(shadedSobel));
  EXPECT_NE(keyOf(a), keyOf(shaded));
  // A trilinear field's precomputed gradient is its central differences: one variant, the
  // field and gradient in one texture (GpuPlan::fieldWithGradient).
  EXPECT_EQ(keyOf(shaded), keyOf(shadedPrecomputed));
  // Where the texture holds the gradient alone, Sobel and precomputed differ in the
  // texture, not in the fragment code.
  shadedSobel.classification = shadedPrecomputed.classification = Classification::pre;
  EXPECT_EQ(keyOf(shadedSobel), keyOf(shadedPrecomputed));
}

TEST(ShaderVariant, EveryDefineIsZeroOrAnEnumValue) {
  RenderSettings s;
  s.blend = Blend::isosurface;
  s.iso = 1;
  s.shading.model = ShadingModel::cookTorrance;
  Camera camera;
  ShaderVariant v = test::variantOf(Volume{}, TransferFunction{}, camera, s, 1.0);
  std::map<std::string, std::string> d(v.defines.begin(), v.defines.end());
  EXPECT_EQ(d.at("BLEND"), std::to_string(int(Blend::isosurface)));
  EXPECT_EQ(d.at("SHADING"), std::to_string(int(ShadingModel::cookTorrance)));
  EXPECT_EQ(d.at("NEEDS_GRADIENT"), "1");
  EXPECT_EQ(d.at("GRADIENT_VOLUME"), "1");      // central differences, from the texture (linear)
  EXPECT_EQ(d.at("FIELD_WITH_GRADIENT"), "0");  // the isosurface samples f itself
  EXPECT_EQ(d.at("EARLY_TERMINATION"), "0");    // only compositing terminates early
  EXPECT_EQ(d.at("CLASSIFY"), std::to_string(int(Classification::post)));
}

}  // namespace
}  // namespace volray
