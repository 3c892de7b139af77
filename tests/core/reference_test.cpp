#include "core/reference.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "support/frames.hpp"
#include "support/phantoms.hpp"
#include "support/segment_integral.hpp"

namespace volray {
namespace {

TransferFunction constantTf(glm::dvec3 c, double a) {
  TransferFunction tf;
  tf.color = {{0, c}};
  tf.opacity = {{0, a}};
  return tf;
}

RenderSettings small(int n = 5) {
  RenderSettings s;
  s.width = s.height = n;
  return s;
}

TEST(Reference, IsosurfaceWithoutAnIsoValueIsAnError) {
  Volume cube = test::constantCube(3, 1.0, 1.0);
  RenderSettings s = small();
  s.blend = Blend::isosurface;
  EXPECT_THROW(
      test::reference(cube, constantTf({1, 1, 1}, 0.5), CameraSpec{}.resolve(cube.bounds()), s),
      Error);
}

TEST(Reference, ConstantCubeIsExact) {
  Volume cube = test::constantCube(11, 1.0, 1.0);
  CameraSpec spec;
  spec.parallelScale = 2;
  RenderSettings s = small();
  s.background = {0.2, 0.3, 0.4};
  ReferenceResult r =
      test::reference(cube, constantTf({1, 0.5, 0.25}, 0.3), spec.resolve(cube.bounds()), s);
  double alpha = 1 - std::pow(0.7, 10.0);
  EXPECT_NEAR(r.image.at(2, 2).a, alpha, 1e-6);
  EXPECT_NEAR(r.image.at(2, 2).g, 0.5 * alpha + (1 - alpha) * 0.3, 1e-6);
  EXPECT_LE(r.maxErrorEstimate, 1e-4);
}

// f = x seen along +x: the reference equals an independent integration of the same path.
TEST(Reference, RampMatchesAnIndependentPathIntegral) {
  Volume ramp = test::makeVolume({33, 3, 3}, glm::dvec3(1.0), glm::dvec3(0),
                                 [](const glm::dvec3& p) { return p.x; });
  TransferFunction tf;
  tf.color = {{0, {0.1, 0.3, 0.9}}, {12, {0.9, 0.8, 0.2}}, {32, {1.0, 0.2, 0.1}}};
  tf.opacity = {{0, 0.0}, {10, 0.05}, {15, 0.6}, {16, 0.0}, {20, 0.15}, {32, 0.02}};
  CameraSpec spec;
  spec.position = glm::dvec3(-100, 1, 1);
  spec.focalPoint = glm::dvec3(16, 1, 1);
  spec.parallelScale = 0.5;
  RenderSettings s = small(3);
  ReferenceOptions o;
  o.tolerance = 1e-6;
  ReferenceResult r = test::reference(ramp, tf, spec.resolve(ramp.bounds()), s, o);
  auto truth = test::integratePath(
      tf, [](double t) { return t; }, 32.0, 1e-10);
  EXPECT_NEAR(r.image.at(1, 1).a, truth.alpha, 1e-5);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(r.image.at(1, 1)[c], truth.radiance[c], 1e-5);
  EXPECT_LE(r.maxErrorEstimate, o.tolerance);
}

// A steep ramp (100 units per mm) through an opacity peak 4 units wide: the ray crosses the
// peak in 0.04 mm, between any samples an adaptive rule would start from.
TEST(Reference, DoesNotStepOverANarrowPeak) {
  Volume steep = test::makeVolume({4, 3, 3}, glm::dvec3(1.0), glm::dvec3(0),
                                  [](const glm::dvec3& p) { return 100 * p.x; });
  TransferFunction tf;
  tf.color = {{0, {1, 0.9, 0.8}}};
  tf.opacity = {{0, 0.0}, {158, 0.0}, {160, 0.9}, {162, 0.0}};  // between samples at 150 and 175
  CameraSpec spec;
  spec.position = glm::dvec3(-100, 1, 1);
  spec.focalPoint = glm::dvec3(1.5, 1, 1);
  spec.parallelScale = 0.5;
  ReferenceResult r = test::reference(steep, tf, spec.resolve(steep.bounds()), small(3));
  auto truth = test::integratePath(
      tf, [](double t) { return 100 * t; }, 3.0, 1e-10);
  EXPECT_GT(truth.alpha, 0.02);
  EXPECT_NEAR(r.image.at(1, 1).a, truth.alpha, 1e-5);
}

// Halving the tolerance changes no pixel by more than the bound, for every mode.
TEST(Reference, AgreesWithItsOwnRefinement) {
  Volume v = test::blobPhantom();
  TransferFunction tf;
  tf.color = {
      {0, {0.1, 0.2, 0.6}}, {60, {0.2, 0.8, 0.4}}, {150, {1.0, 0.7, 0.2}}, {300, {1, 0.2, 0.1}}};
  tf.opacity = {{0, 0}, {20, 0}, {60, 0.05}, {150, 0.3}, {300, 0.9}};
  Camera cam = CameraSpec{}.resolve(v.bounds());
  struct Mode {
    Classification classification;
    ShadingModel shading;
  };
  for (Mode m : {Mode{Classification::post, ShadingModel::none},
                 Mode{Classification::pre, ShadingModel::none},
                 Mode{Classification::post, ShadingModel::blinnPhong}}) {
    RenderSettings s = small(24);
    s.classification = m.classification;
    s.shading.model = m.shading;
    ReferenceOptions coarse, fine;
    coarse.tolerance = 1e-4;
    fine.tolerance = 5e-5;
    ReferenceResult a = test::reference(v, tf, cam, s, coarse),
                    b = test::reference(v, tf, cam, s, fine);
    double worst = 0;
    for (std::size_t p = 0; p < a.image.pixels.size(); ++p)
      for (int c = 0; c < 4; ++c)
        worst = std::max(worst, double(std::abs(a.image.pixels[p][c] - b.image.pixels[p][c])));
    EXPECT_LE(worst, coarse.tolerance) << toString(m.classification) << " " << toString(m.shading);
    EXPECT_LE(a.maxErrorEstimate, coarse.tolerance);
    EXPECT_GT(a.image.at(12, 12).a, 0.1f);
  }
}

TEST(Reference, BlendModesAndShadingMatchAnalyticValues) {
  Volume sphere = test::makeVolume({41, 41, 41}, glm::dvec3(1.0), glm::dvec3(-20),
                                   [](const glm::dvec3& p) { return 20 - glm::length(p); });
  TransferFunction tf = constantTf({1, 0.8, 0.6}, 1.0);
  RenderSettings s = small(33);
  s.blend = Blend::isosurface;
  s.iso = 10;
  s.shading.model = ShadingModel::blinnPhong;
  s.shading.ambient = 0.2;
  s.shading.diffuse = 0.5;
  s.shading.specular = 0.25;
  ReferenceResult iso = test::reference(sphere, tf, CameraSpec{}.resolve(sphere.bounds()), s);
  EXPECT_NEAR(iso.image.at(16, 16).g, 0.8 * 0.7 + 0.25, 1e-6);
  // MIP along +y of f = 100 - 8|y| + x: 100 + x.
  Volume tent = test::makeVolume({21, 21, 21}, glm::dvec3(1.0), glm::dvec3(-10),
                                 [](const glm::dvec3& p) { return 100 - 8 * std::abs(p.y) + p.x; });
  TransferFunction ramp;
  ramp.color = {{0, {0, 0, 0}}, {200, {1, 1, 1}}};
  ramp.opacity = {{0, 0.0}, {200, 1.0}};
  RenderSettings m = small(21);
  CameraSpec spec;
  spec.parallelScale = 10.5;
  Camera cam = spec.resolve(tent.bounds());
  for (auto [blend, value] :
       {std::pair{Blend::mip, 100.0}, {Blend::minip, 20.0}, {Blend::average, 60.0}}) {
    m.blend = blend;
    ReferenceResult r = test::reference(tent, ramp, cam, m);
    for (int i : {3, 10, 17})
      EXPECT_NEAR(r.image.at(i, 10).a, (value + i - 10) / 200, 1e-6) << toString(blend);
  }
}

}  // namespace
}  // namespace volray
