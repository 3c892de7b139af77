// The three classification modes against independent integrals (CONTRACT §2).
#include <gtest/gtest.h>

#include <cmath>

#include "support/gl_fixture.hpp"
#include "support/phantoms.hpp"
#include "support/segment_integral.hpp"

namespace volray {
namespace {

// f = x on a 33 x 3 x 3 grid of unit spacing, seen along +x by an orthographic camera:
// every ray sees the value run linearly from 0 to 32 over 32 mm.
const Volume& ramp() {
  static Volume v = test::makeVolume({33, 3, 3}, glm::dvec3(1.0), glm::dvec3(0),
                                     [](const glm::dvec3& p) { return p.x; });
  return v;
}

Camera alongGradient() {
  CameraSpec spec;
  spec.position = glm::dvec3(-100, 1, 1);
  spec.focalPoint = glm::dvec3(16, 1, 1);
  spec.viewUp = glm::dvec3(0, 0, 1);
  spec.parallelScale = 0.5;
  return spec.resolve(ramp().bounds());
}

TransferFunction smoothTf() {
  TransferFunction tf;
  tf.color = {{0, {0.1, 0.3, 0.9}}, {12, {0.9, 0.8, 0.2}}, {32, {1.0, 0.2, 0.1}}};
  tf.opacity = {{0, 0.0}, {10, 0.05}, {20, 0.15}, {32, 0.02}};
  return tf;
}

RenderSettings tiny(Classification c) {
  RenderSettings s;
  s.width = s.height = 3;
  s.termination = 0;
  s.classification = c;
  s.preintegrationTableSize = 1024;
  return s;
}

double errorAgainstTruth(const Image& im, const test::PathIntegral& truth) {
  const glm::vec4 p = im.at(1, 1);
  double e = std::abs(p.a - truth.alpha);
  for (int c = 0; c < 3; ++c) e = std::max(e, std::abs(p[c] - truth.radiance[c]));
  return e;
}

// A peak 2 units wide whose points end at 17, well inside the field's range [0, 32].
TransferFunction narrowTf() {
  TransferFunction tf;
  tf.color = {{0, {1, 0.9, 0.8}}, {16, {0.9, 0.5, 0.2}}};
  tf.opacity = {{0, 0.0}, {15, 0.0}, {16, 0.8}, {17, 0.0}};
  return tf;
}

TEST(Classification, PreintegratedIsExactOnALinearFieldAtAnyStep) {
  // The narrow peak's kinks and the cut values sit on table nodes with 1025 nodes over
  // [0, 32] (node spacing 1/32); with 1024 the bilinear lookup between nodes costs 2e-4.
  for (auto [tf, nodes] : {std::pair{smoothTf(), 1024}, std::pair{narrowTf(), 1025}}) {
    auto truth = test::integratePath(
        tf, [](double t) { return t; }, 32.0, 1e-9);
    RenderSettings s = tiny(Classification::preintegrated);
    s.preintegrationTableSize = nodes;
    for (double step : {0.25, 0.5, 1.0, 2.0, 4.0, 8.0, 16.0, 32.0}) {
      Image im = test::renderVolume(ramp(), tf, alongGradient(), s, step);
      EXPECT_LT(errorAgainstTruth(im, truth), 1e-4) << "step " << step << " nodes " << nodes;
    }
  }
}

TEST(Classification, PostInterpolativeConvergesAsTheStepSquared) {
  TransferFunction tf = smoothTf();
  auto truth = test::integratePath(
      tf, [](double t) { return t; }, 32.0, 1e-9);
  std::vector<double> errors;
  for (double step : {4.0, 2.0, 1.0}) {
    Image im = test::renderVolume(ramp(), tf, alongGradient(), tiny(Classification::post), step);
    errors.push_back(errorAgainstTruth(im, truth));
  }
  // Midpoint sampling: the error falls by ~4 per halving of the step (order 2).
  for (std::size_t k = 0; k + 1 < errors.size(); ++k) {
    double order = std::log2(errors[k] / errors[k + 1]);
    EXPECT_GT(order, 1.5) << errors[k] << " -> " << errors[k + 1];
    EXPECT_LT(order, 2.5) << errors[k] << " -> " << errors[k + 1];
  }
  EXPECT_GT(errors.front(), 1e-3);  // at step 4 the error is real, unlike pre-integration's
}

// A homogeneous slab looks the same at every step in every mode (opacity correction).
TEST(Classification, HomogeneousSlabIsTheSameAtEveryStep) {
  Volume slab = test::constantCube(11, 1.0, 5.0);
  TransferFunction tf = test::constantTf({0.8, 0.4, 0.2}, 0.15);
  CameraSpec spec;
  spec.parallelScale = 2;
  Camera cam = spec.resolve(slab.bounds());
  const double alpha = 1 - std::pow(0.85, 10.0);
  for (Classification c :
       {Classification::post, Classification::pre, Classification::preintegrated}) {
    RenderSettings s = tiny(c);
    s.width = s.height = 5;
    for (double step : {0.1, 0.5, 2.0}) {
      Image im = test::renderVolume(slab, tf, cam, s, step);
      EXPECT_NEAR(im.at(2, 2).a, alpha, 1e-3) << toString(c) << " step " << step;
      EXPECT_NEAR(im.at(2, 2).r, 0.8 * alpha, 1e-3) << toString(c) << " step " << step;
    }
  }
}

// Pre-interpolative classification interpolates (c, a) of the voxels; on a ramp with a
// TF that is non-linear between voxel values it differs from post-interpolative.
TEST(Classification, PreInterpolativeInterpolatesClassifiedVoxels) {
  TransferFunction tf;
  tf.color = {{0, {1, 1, 1}}};
  tf.opacity = {
      {0, 0.0}, {15.5, 0.0}, {15.5, 0.5}, {16.5, 0.5}, {16.5, 0.0}};  // a box in (15.5, 16.5)
  RenderSettings s = tiny(Classification::pre);
  Image pre = test::renderVolume(ramp(), tf, alongGradient(), s, 0.05);
  // Voxel 16 alone is classified opaque-ish (a = 0.5); interpolated, a falls linearly to 0
  // at voxels 15 and 17: optical depth = integral of -ln(1 - 0.5 (1 - |x - 16|)) over |x-16|<1.
  double depth = 0;
  const int n = 100000;
  for (int k = 0; k < n; ++k) {
    double x = -1 + 2.0 * (k + 0.5) / n;
    depth += -std::log(1 - 0.5 * (1 - std::abs(x))) * 2.0 / n;
  }
  EXPECT_NEAR(pre.at(1, 1).a, 1 - std::exp(-depth), 2e-3);
  s.classification = Classification::post;
  Image post = test::renderVolume(ramp(), tf, alongGradient(), s, 0.05);
  EXPECT_NEAR(post.at(1, 1).a, 1 - 0.5, 2e-3);  // one unit of value at a = 0.5: 1 mm
}

}  // namespace
}  // namespace volray
