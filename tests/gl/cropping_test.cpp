// The crop box and the clip plane (CONTRACT §1): checked against the optical depth left
// inside them (computed here) and against the CPU reference; the variants without them
// hold none of their code.
#include "core/cropping.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "gl/shader_source.hpp"
#include "render/embedded_shaders.hpp"
#include "render/shader_variant.hpp"
#include "support/gl_fixture.hpp"
#include "support/image_checks.hpp"
#include "support/phantoms.hpp"
#include "support/variants.hpp"

namespace volray {
namespace {

// An 11^3 cube of unit spacing: box [0, 10]^3, seen along +y (image right is +x).
const Volume& cube() {
  static Volume v = test::constantCube(11, 1.0, 1.0);
  return v;
}

Camera orthographic() {
  CameraSpec spec;
  spec.parallelScale = 2.0;  // the view spans x, z in [3, 7]: every ray crosses the cube
  return spec.resolve(cube().bounds());
}

RenderSettings small() {
  RenderSettings s;
  s.width = s.height = 33;
  s.termination = 0;
  return s;
}

double alphaOfDepth(double kappa, double depth) {
  return 1 - std::exp(-kappa * depth);
}

TEST(Cropping, TheCropBoxAndTheClipPlaneShortenTheOpticalDepth) {
  const double kappa = 0.1, a = 1 - std::exp(-kappa);  // per mm; opacity per 1 mm
  const TransferFunction tf = test::constantTf({1, 1, 1}, a);
  struct Case {
    std::optional<CropBox> crop;
    std::optional<ClipPlane> clip;
    double depth;  // mm of the cube left along the central ray
  };
  const Case cases[] = {
      {std::nullopt, std::nullopt, 10.0},
      {CropBox{{-100, 2, -100}, {100, 7.5, 100}}, std::nullopt, 5.5},
      {std::nullopt, ClipPlane{{0, 4, 0}, {0, 1, 0}}, 6.0},   // keeps y >= 4
      {std::nullopt, ClipPlane{{0, 4, 0}, {0, -1, 0}}, 4.0},  // keeps y <= 4
      {CropBox{{-100, 2, -100}, {100, 7.5, 100}}, ClipPlane{{0, 4, 0}, {0, 1, 0}}, 3.5},
  };
  for (const Case& c : cases) {
    RenderSettings s = small();
    s.crop = c.crop;
    s.clipPlane = c.clip;
    for (double step : {0.3, 1.0}) {
      Image im = test::renderVolume(cube(), tf, orthographic(), s, step);
      EXPECT_NEAR(im.at(16, 16).a, alphaOfDepth(kappa, c.depth), 1e-3)
          << "depth " << c.depth << " step " << step;
      EXPECT_NEAR(im.at(0, 32).a, alphaOfDepth(kappa, c.depth), 1e-3);  // every ray alike
    }
  }
}

TEST(Cropping, WhatLiesOutsideTheCropBoxOrBehindTheClipPlaneIsBackground) {
  const TransferFunction tf = test::constantTf({1, 1, 1}, 0.5);
  RenderSettings s = small();
  s.background = {0.2, 0.3, 0.4};
  s.crop = CropBox{{5.05, -100, -100}, {100, 100, 100}};  // the right half of the view
  Image im = test::renderVolume(cube(), tf, orthographic(), s, 0.5);
  EXPECT_FLOAT_EQ(im.at(8, 16).a, 0.0f);
  EXPECT_FLOAT_EQ(im.at(8, 16).b, 0.4f);
  EXPECT_GT(im.at(24, 16).a, 0.99f);
  // An oblique plane through the centre, normal (-1, 0, 1): kept where z >= x.
  s.crop.reset();
  s.clipPlane = ClipPlane{{5, 5, 5}, glm::normalize(glm::dvec3(-1, 0, 1))};
  im = test::renderVolume(cube(), tf, orthographic(), s, 0.5);
  EXPECT_GT(im.at(4, 4).a, 0.99f);         // top left: x < z
  EXPECT_FLOAT_EQ(im.at(28, 28).a, 0.0f);  // bottom right: x > z
}

TEST(Cropping, TheRayCasterAgreesWithTheReferenceOnACutPhantom) {
  Volume blob = test::blobPhantom();
  Box box = blob.bounds();
  glm::dvec3 c = box.centre(), size = box.size();
  TransferFunction tf = test::blueToOrange(blob, 0.6);
  Camera camera = test::obliqueView(blob);
  RenderSettings s;
  s.width = s.height = 48;
  s.termination = 0;
  s.shading.model = ShadingModel::blinnPhong;
  s.crop = CropBox{box.lo + 0.1 * size, box.hi - glm::dvec3(0.3, 0.0, 0.2) * size};
  s.clipPlane = ClipPlane{c, glm::normalize(glm::dvec3(1, -1, 0.5))};
  Frame frame = test::frameOf(blob, tf, camera, s, 0.1 * blob.spacing.x);
  Image gpu = test::renderFrame(blob, frame);
  ReferenceResult ref = renderReference(blob, frame, {});
  EXPECT_LT(test::maxDifference(gpu, ref.image, 4), 4e-3);
  // The cut removed something: the uncut frame differs.
  RenderSettings uncut = s;
  uncut.crop.reset();
  uncut.clipPlane.reset();
  Image whole = test::renderVolume(blob, tf, camera, uncut, 0.1 * blob.spacing.x);
  EXPECT_GT(test::maxDifference(gpu, whole, 4), 0.1);
}

TEST(Cropping, VariantsWithoutCroppingHoldNoneOfItsUniforms) {
  test::sharedContext();
  auto uniformsOf = [](const RenderSettings& s) {
    ShaderVariant v = test::variantOf(Volume{}, test::constantTf({1, 1, 1}, 1), Camera{}, s, 1);
    gl::Program p = compileProgram(assembleShader("raycast.vert", {}, embeddedShaderFile),
                                   assembleShader("raycast.frag", v.defines, embeddedShaderFile));
    std::set<std::string> names;
    for (const auto& [name, type] : test::activeUniforms(p.id())) names.insert(name);
    for (const std::string& block : test::activeUniformBlocks(p.id())) names.insert(block);
    return names;
  };
  RenderSettings plain, cut;
  cut.crop = CropBox{{0, 0, 0}, {1, 1, 1}};
  cut.clipPlane = ClipPlane{};
  auto plainUniforms = uniformsOf(plain), cutUniforms = uniformsOf(cut);
  for (const char* u :
       {"CropBlock", "uCrop.cropLo", "uCrop.cropHi", "uCrop.clipOrigin", "uCrop.clipNormal"}) {
    EXPECT_FALSE(plainUniforms.count(u)) << u;
    EXPECT_TRUE(cutUniforms.count(u)) << u;
  }
}

TEST(Cropping, TheSpanArithmeticOfCoreMatchesTheGeometry) {
  Ray ray{{0, -10, 0}, {0, 1, 0}};
  double t0 = 0, t1 = 100;
  cropSpan(ray, CropBox{{-1, 2, -1}, {1, 5, 1}}, std::nullopt, t0, t1);
  EXPECT_DOUBLE_EQ(t0, 12);
  EXPECT_DOUBLE_EQ(t1, 15);
  t0 = 0, t1 = 100;
  cropSpan(ray, CropBox{{2, -100, -1}, {3, 100, 1}}, std::nullopt, t0, t1);  // misses in x
  EXPECT_GE(t0, t1);
  t0 = 0, t1 = 100;
  cropSpan(ray, std::nullopt, ClipPlane{{0, 0, 0}, {0, -1, 0}}, t0, t1);  // keeps y <= 0
  EXPECT_DOUBLE_EQ(t0, 0);
  EXPECT_DOUBLE_EQ(t1, 10);
  t0 = 0, t1 = 100;
  cropSpan(ray, std::nullopt, ClipPlane{{5, 0, 0}, {1, 0, 0}}, t0, t1);  // parallel, behind
  EXPECT_GE(t0, t1);
}

}  // namespace
}  // namespace volray
