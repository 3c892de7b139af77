// Shading and blend modes (CONTRACT §3, §4) against analytic values.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "core/reference.hpp"
#include "support/gl_fixture.hpp"
#include "support/image_checks.hpp"
#include "support/phantoms.hpp"
#include "support/variants.hpp"

namespace volray {
namespace {

// f = 20 - |x - centre|: a sphere field whose value falls by 1 per mm from its centre.
Volume sphereField() {
  static Volume v = test::makeVolume({41, 41, 41}, glm::dvec3(1.0), glm::dvec3(-20),
                                     [](const glm::dvec3& p) { return 20 - glm::length(p); });
  return v;
}

TransferFunction white(glm::dvec3 c = {1, 0.8, 0.6}) {
  TransferFunction tf;
  tf.color = {{0, c}};
  tf.opacity = {{0, 0.0}, {9.99, 0.0}, {10, 1.0}};  // opaque from the radius-10 shell inward
  return tf;
}

RenderSettings shaded(ShadingModel model) {
  RenderSettings s;
  s.width = s.height = 33;
  s.shading.model = model;
  s.shading.ambient = 0.2;
  s.shading.diffuse = 0.5;
  s.shading.specular = 0.25;
  s.shading.shininess = 20;
  return s;
}

// At the centre pixel the headlight, the view and the normal coincide: N.L = N.H = 1,
// so c' = c (ka + kd) + ks.
TEST(Shading, HeadlightOnASphereGivesAmbientPlusDiffusePlusSpecular) {
  Camera cam = CameraSpec{}.resolve(sphereField().bounds());
  for (Blend blend : {Blend::composite, Blend::isosurface}) {
    for (GradientSource g :
         {GradientSource::central, GradientSource::precomputed, GradientSource::sobel}) {
      RenderSettings s = shaded(ShadingModel::blinnPhong);
      s.blend = blend;
      s.iso = 10;
      s.gradient = g;
      Image im = test::renderVolume(sphereField(), white(), cam, s, 0.05);
      glm::vec4 p = im.at(16, 16);
      EXPECT_NEAR(p.r, 1.0 * 0.7 + 0.25, 1e-3) << toString(blend) << " " << toString(g);
      EXPECT_NEAR(p.g, 0.8 * 0.7 + 0.25, 1e-3) << toString(blend) << " " << toString(g);
      EXPECT_NEAR(p.b, 0.6 * 0.7 + 0.25, 1e-3) << toString(blend) << " " << toString(g);
    }
  }
}

// A shaded trilinear frame takes its gradient from one texture of the voxels' values and
// central differences (GpuPlan::fieldWithGradient; a post-interpolative composite f too):
// the same gradient as central differences of the field at the sample (CONTRACT §3), which
// the CPU reference takes, on a rotated, anisotropic grid, from float and 16-bit textures,
// with surface enhancement, pre-integration and the isosurface too. (Cubic takes six
// samples and is compared the same way.)
TEST(Shading, FieldWithGradientShadesAsCentralDifferencesOfTheField) {
  Volume blob = test::blobPhantom();
  double c = std::cos(0.5), sn = std::sin(0.5);
  blob.direction = glm::dmat3(glm::dvec3(c, sn, 0), glm::dvec3(-sn, c, 0), glm::dvec3(0, 0, 1));
  TransferFunction tf = test::blueToOrange(blob, 0.6);
  Camera camera = test::obliqueView(blob);
  for (int variant = 0; variant < 6; ++variant) {
    RenderSettings s;
    s.width = s.height = 32;
    s.shading.model = ShadingModel::blinnPhong;
    s.termination = 0;
    if (variant == 1) s.gradient = GradientSource::precomputed;
    if (variant == 2) s.gradientOpacity = glm::dvec2(0, 20);
    if (variant == 3) s.interpolation = Interpolation::cubic;
    if (variant == 4) s.classification = Classification::preintegrated;  // the gradient alone
    if (variant == 5) {
      s.blend = Blend::isosurface;
      s.iso = 120;
    }
    Frame frame = test::frameOf(blob, tf, camera, s, 0.25);
    ASSERT_EQ(plan(frame, blob).fieldWithGradient, variant != 3) << variant;
    ASSERT_EQ(plan(frame, blob).samplesFieldWithGradient, variant <= 2) << variant;
    ReferenceResult ref = renderReference(blob, frame, {});
    for (TextureFormat format : {TextureFormat::r32f, TextureFormat::r16}) {
      Image gpu = test::renderFrame(blob, frame, format);
      // Measured: 4.8e-4, surface enhancement 2.3e-3 (its ramp of |grad f| cuts the opacity
      // where float rounding of |grad f| decides), cubic 8.6e-5, pre-integrated 4.2e-4, the
      // isosurface 1.3e-5; six samples a gradient gave the same figures to 1e-7.
      double tolerance = variant == 2 ? 3e-3 : 1e-3;
      EXPECT_LT(test::maxDifference(gpu, ref.image), tolerance) << variant << " " << int(format);
    }
    EXPECT_GT(test::maxDifference(ref.image, Image(32, 32)), 0.1) << variant << ": not empty";
  }
}

// The gradient textures hold g divided by a power of two fitted to the volume's range:
// half floats would overflow on data of large values (65504) and lose digits on small ones.
// The same field at 10^-6, 1 and 10^6 times its values (its TF with it) shades the same:
// N = -grad f / |grad f| does not see the scale.
TEST(Shading, GradientTexturesKeepTheirDigitsAtAnyScale) {
  Volume blob = test::blobPhantom();
  Camera camera = test::obliqueView(blob);
  struct Case {
    GradientSource gradient;
    Interpolation interpolation;
    const char* texture;
  };
  for (Case k : {Case{GradientSource::central, Interpolation::linear, "RGBA32F with f"},
                 Case{GradientSource::sobel, Interpolation::linear, "RGBA16F"},
                 Case{GradientSource::precomputed, Interpolation::cubic, "RGBA16F"}}) {
    RenderSettings s;
    s.width = s.height = 24;
    s.shading.model = ShadingModel::blinnPhong;
    s.gradient = k.gradient;
    s.interpolation = k.interpolation;
    Image first;
    for (double scale : {1.0, 1e-6, 1e6}) {
      Volume v = blob;
      for (float& x : v.editValues()) x = float(x * scale);
      v.finalize("scaled");
      TransferFunction tf = test::blueToOrange(v, 0.6);
      Image im = test::renderVolume(v, tf, camera, s, 0.5);
      for (const auto& p : im.pixels)
        for (int c = 0; c < 4; ++c) ASSERT_TRUE(std::isfinite(p[c])) << k.texture << " " << scale;
      if (scale == 1.0)
        first = im;
      else
        EXPECT_LT(test::maxDifference(im, first), 2e-3) << k.texture << " at " << scale;
    }
  }
}

TEST(Shading, CookTorranceAtNormalIncidenceMatchesItsFormula) {
  // N = L = V = H: D = 1 / (pi alpha^2), F = F0, G = 1, specular = D F / 4.
  RenderSettings s = shaded(ShadingModel::cookTorrance);
  s.blend = Blend::isosurface;
  s.iso = 10;
  s.shading.roughness = 0.5;
  s.shading.fresnelF0 = 0.2;
  Camera cam = CameraSpec{}.resolve(sphereField().bounds());
  Image im = test::renderVolume(sphereField(), white(), cam, s, 0.05);
  double alpha = 0.25, D = 1 / (M_PI * alpha * alpha), spec = D * 0.2 / 4;
  EXPECT_NEAR(im.at(16, 16).g, 0.8 * 0.7 + 0.25 * spec, 2e-3);
}

// A slab seen from the front and from the back gives the same image (two-sided lighting;
// the slab is symmetric about its mid-plane).
TEST(Shading, TwoSidedSlabLooksTheSameFromBothSides) {
  Volume slab =
      test::makeVolume({21, 21, 21}, glm::dvec3(1.0), glm::dvec3(-10), [](const glm::dvec3& p) {
        return std::max(0.0, 5 - std::abs(p.y));  // a tent profile across y
      });
  TransferFunction tf;
  tf.color = {{0, {0.9, 0.7, 0.5}}};
  tf.opacity = {{0, 0.0}, {5, 0.3}};
  RenderSettings s = shaded(ShadingModel::blinnPhong);
  CameraSpec front, back;
  back.azimuth = 180;
  Image a = test::renderVolume(slab, tf, front.resolve(slab.bounds()), s, 0.25);
  Image b = test::renderVolume(slab, tf, back.resolve(slab.bounds()), s, 0.25);
  double worst = 0;
  for (int j = 0; j < 33; ++j)
    for (int i = 0; i < 33; ++i)  // mirrored left-right
      for (int c = 0; c < 4; ++c)
        worst = std::max(worst, double(std::abs(a.at(i, j)[c] - b.at(32 - i, j)[c])));
  EXPECT_LT(worst, 2e-3);
  EXPECT_GT(a.at(16, 16).a, 0.3f);
}

TEST(Shading, ConstantVolumeHasNoNormalAndNoNan) {
  Volume flat = test::constantCube(9, 1.0, 3.0);
  RenderSettings s = shaded(ShadingModel::blinnPhong);
  for (GradientSource g : {GradientSource::central, GradientSource::sobel}) {
    s.gradient = g;
    Image im = test::renderVolume(flat, test::constantTf({1, 0.5, 0.25}, 0.2),
                                  CameraSpec{}.resolve(flat.bounds()), s, 0.5);
    for (const auto& p : im.pixels)
      for (int c = 0; c < 4; ++c) ASSERT_TRUE(std::isfinite(p[c]));
    // no normal: c' = c (ka + kd), so the image is the unshaded one scaled by 0.7
    RenderSettings plain = s;
    plain.shading.model = ShadingModel::none;
    Image ref = test::renderVolume(flat, test::constantTf({1, 0.5, 0.25}, 0.2),
                                   CameraSpec{}.resolve(flat.bounds()), plain, 0.5);
    EXPECT_NEAR(im.at(16, 16).g, 0.7 * ref.at(16, 16).g, 1e-4);
    EXPECT_NEAR(im.at(16, 16).a, ref.at(16, 16).a, 1e-6);
  }
}

// A volume whose maximum along the central ray is known: f peaks at 100 on the plane y = 0.
TEST(Blend, MipAndMinipFindTheExtremeAndAverageTheMean) {
  Volume v =
      test::makeVolume({21, 21, 21}, glm::dvec3(1.0), glm::dvec3(-10), [](const glm::dvec3& p) {
        return 100 - 8 * std::abs(p.y) +
               p.x;  // along a +y ray: max 100 + x at y = 0, min at the faces
      });
  TransferFunction tf;
  tf.color = {{0, {0, 0, 0}}, {200, {1, 1, 1}}};
  tf.opacity = {{0, 0.0}, {200, 1.0}};
  RenderSettings s;
  s.width = s.height = 21;
  s.background = {0.1, 0.1, 0.1};
  CameraSpec spec;
  spec.parallelScale = 10.5;  // pixel i looks along the line x = i - 10
  Camera cam = spec.resolve(v.bounds());
  auto expected = [&](double m) {
    double a = m / 200;
    return a * a + (1 - a) * 0.1;  // c(m) a(m) + (1 - a(m)) background
  };
  s.blend = Blend::mip;
  Image mip = test::renderVolume(v, tf, cam, s, 0.02);
  s.blend = Blend::minip;
  Image minip = test::renderVolume(v, tf, cam, s, 0.02);
  s.blend = Blend::average;
  Image average = test::renderVolume(v, tf, cam, s, 0.02);
  for (int i : {3, 10, 17}) {
    double x = i - 10;
    EXPECT_NEAR(mip.at(i, 10).r, expected(100 + x), 2e-3) << i;
    EXPECT_NEAR(mip.at(i, 10).a, (100 + x) / 200, 1e-3) << i;
    EXPECT_NEAR(minip.at(i, 10).r, expected(100 - 80 + x), 2e-3) << i;
    EXPECT_NEAR(average.at(i, 10).r, expected(100 - 40 + x), 2e-3) << i;  // mean of the tent
  }
}

// The isosurface of the sphere field at value 10 is the sphere of radius 10: its
// orthographic silhouette covers pi r^2.
TEST(Blend, IsosurfaceOfASphereHitsTheAnalyticRadius) {
  RenderSettings s;
  s.width = s.height = 256;
  s.blend = Blend::isosurface;
  s.iso = 10;
  CameraSpec spec;
  spec.parallelScale = 12.8;  // 0.1 mm pixels
  Image im =
      test::renderVolume(sphereField(), white(), spec.resolve(sphereField().bounds()), s, 0.5);
  std::size_t hits = 0;
  for (const auto& p : im.pixels) hits += p.a == 1.0f;
  double radius = std::sqrt(hits * 0.01 / M_PI);
  EXPECT_NEAR(radius, 10.0, 0.05);
  EXPECT_FLOAT_EQ(im.at(0, 0).a, 0.0f);  // a miss shows the background
}

}  // namespace
}  // namespace volray

#include "gl/shader_source.hpp"
#include "render/embedded_shaders.hpp"
#include "render/shader_variant.hpp"

namespace volray {
namespace {

// A scene compiles only what it uses: the shading-off variant's source says SHADING 0 and
// its program reads neither the shading block nor a gradient texture; the shaded one does.
TEST(ShaderVariants, ShadingOffVariantHoldsNoShadingCode) {
  test::sharedContext();
  const auto& files = embeddedShaderFile;
  auto variantOf = [](const RenderSettings& s) {
    return test::variantOf(Volume{}, test::constantTf({1, 1, 1}, 1), Camera{}, s, 1);
  };
  auto activeUniforms = [&](const RenderSettings& s) {
    ShaderVariant v = variantOf(s);
    gl::Program p = compileProgram(assembleShader("raycast.vert", {}, files),
                                   assembleShader("raycast.frag", v.defines, files));
    std::set<std::string> names;
    for (const auto& [name, type] : test::activeUniforms(p.id())) names.insert(name);
    for (const std::string& block : test::activeUniformBlocks(p.id())) names.insert(block);
    ShaderSource src = assembleShader("raycast.frag", v.defines, files);
    return std::pair{names, src.text};
  };
  RenderSettings off, on, onCubic;
  on.shading.model = onCubic.shading.model = ShadingModel::blinnPhong;
  onCubic.interpolation = Interpolation::cubic;  // six samples a gradient, not the texture
  auto [offUniforms, offText] = activeUniforms(off);
  auto [onUniforms, onText] = activeUniforms(on);
  auto [cubicUniforms, cubicText] = activeUniforms(onCubic);
  for (const char* u : {"ShadingBlock", "uShading.shininess", "uGradientVolume"})
    EXPECT_FALSE(offUniforms.count(u)) << u;
  for (const char* u :
       {"ShadingBlock", "uShading.shininess", "uShading.lightDirection", "uGradientVolume"})
    EXPECT_TRUE(onUniforms.count(u)) << u;
  EXPECT_FALSE(onUniforms.count("uVolume"));  // f comes with the gradient
  for (const char* u : {"ShadingBlock", "uVolume"}) EXPECT_TRUE(cubicUniforms.count(u)) << u;
  EXPECT_FALSE(cubicUniforms.count("uGradientVolume"));  // six samples of the field
  EXPECT_TRUE(offUniforms.count("uTransferTable"));
  EXPECT_NE(offText.find("#define SHADING 0\n"), std::string::npos);
  EXPECT_NE(onText.find("#define SHADING 1\n"), std::string::npos);
  EXPECT_NE(onText.find("#define NEEDS_GRADIENT 1\n"), std::string::npos);
  EXPECT_NE(offText.find("#define NEEDS_GRADIENT 0\n"), std::string::npos);
  // MIP compiles neither classification nor compositing.
  RenderSettings mip;
  mip.blend = Blend::mip;
  mip.shading.model = ShadingModel::blinnPhong;  // ignored by MIP: same variant as unshaded
  RenderSettings plainMip;
  plainMip.blend = Blend::mip;
  EXPECT_EQ(variantOf(mip).key, variantOf(plainMip).key);
  auto [mipUniforms, mipText] = activeUniforms(mip);
  EXPECT_FALSE(mipUniforms.count("uTermination"));
  EXPECT_FALSE(mipUniforms.count("uShininess"));
  EXPECT_NE(mipText.find("#define SHADING 0\n"), std::string::npos);  // normalised away
  EXPECT_NE(mipText.find("#define EARLY_TERMINATION 0\n"), std::string::npos);
}

}  // namespace
}  // namespace volray
