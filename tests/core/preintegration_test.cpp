#include "core/preintegration.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "support/segment_integral.hpp"

namespace volray {
namespace {

constexpr int kNodes = 256;
constexpr double kLo = 0, kHi = 255;  // node k sits at value k

// A random piecewise-linear TF whose control points sit on table nodes (the table is
// exact "up to its resolution": features between nodes are below it).
TransferFunction randomTf(std::mt19937& rng, bool withOpaque) {
  std::uniform_real_distribution<double> u(0, 1);
  std::uniform_int_distribution<int> node(1, kNodes - 2);
  std::vector<int> xs = {0, kNodes - 1};
  for (int k = 0; k < 6; ++k) xs.push_back(node(rng));
  std::sort(xs.begin(), xs.end());
  xs.erase(std::unique(xs.begin(), xs.end()), xs.end());
  TransferFunction tf;
  for (int x : xs) {
    tf.color.push_back({double(x), {u(rng), u(rng), u(rng)}});
    tf.opacity.push_back({double(x), 0.6 * u(rng) * u(rng)});
  }
  if (withOpaque) {  // a range of exactly opaque values, reached by ramps
    tf.opacity[tf.opacity.size() / 2].a = 1.0;
    tf.opacity[tf.opacity.size() / 2 + 1].a = 1.0;
  }
  tf.validate("random tf");
  return tf;
}

void expectEntryMatchesIntegral(const PreintegrationTable& t, const TransferFunction& tf, int f,
                                int b, double tol) {
  double sf = kLo + f * (kHi - kLo) / (kNodes - 1), sb = kLo + b * (kHi - kLo) / (kNodes - 1);
  double d = t.segmentLength;
  auto truth = test::integratePath(
      tf, [&](double s) { return sf + (sb - sf) * s / d; }, d, 1e-7);
  const glm::vec4& e = t.at(f, b);
  EXPECT_NEAR(e.a, truth.alpha, tol) << "alpha (" << f << ", " << b << ") d=" << d;
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(e[c], truth.radiance[c], tol) << "C (" << f << ", " << b << ") d=" << d;
}

TEST(Preintegration, EntriesMatchNumericalIntegrationOfTheSegment) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 4; ++trial) {
    TransferFunction tf = randomTf(rng, trial % 2 == 1);
    SCOPED_TRACE("trial " + std::to_string(trial) + " tf " + tf.toJson().dump());
    for (double d : {0.25, 1.0, 4.0}) {
      PreintegrationTable t = buildPreintegrationTable(tf, kLo, kHi, kNodes, d);
      std::uniform_int_distribution<int> node(0, kNodes - 1);
      for (int k = 0; k < 8; ++k) expectEntryMatchesIntegral(t, tf, node(rng), node(rng), 1e-5);
      // near-equal and equal values, and both directions
      for (int f : {0, 37, 128, 254}) {
        expectEntryMatchesIntegral(t, tf, f, f, 1e-5);
        expectEntryMatchesIntegral(t, tf, f, f + 1, 1e-5);
        expectEntryMatchesIntegral(t, tf, f + 1, f, 1e-5);
      }
      expectEntryMatchesIntegral(t, tf, 0, kNodes - 1, 1e-5);
      expectEntryMatchesIntegral(t, tf, kNodes - 1, 0, 1e-5);
    }
  }
}

TEST(TransferFunction, ExtinctionIntegralIsExactForPiecewiseLinearOpacity) {
  TransferFunction tf;
  tf.color = {{0, {1, 1, 1}}};
  tf.opacity = {{0, 0.0}, {10, 0.5}, {10, 0.2}, {20, 1.0}, {30, 1.0}};
  tf.unitDistance = 2;
  auto numeric = [&](double a, double b) {  // midpoint rule, fine enough away from a = 1
    int n = 200000;
    double sum = 0, h = (b - a) / n;
    for (int k = 0; k < n; ++k) sum += tf.extinctionAt(a + (k + 0.5) * h) * h;
    return sum;
  };
  EXPECT_NEAR(tf.extinctionIntegral(0, 10), numeric(0, 10), 1e-7);
  EXPECT_NEAR(tf.extinctionIntegral(2, 15), numeric(2, 10) + numeric(10, 15), 1e-7);  // a step
  // Up to a = 1 at 20: -integral of ln(1 - a) over the ramp 0.2 -> 1 is finite:
  // with y = 1 - a from 0.8 to 0 over 10: (10 / 0.8) [y ln y - y] from 0 to 0.8, / u.
  double y = 0.8;
  EXPECT_NEAR(tf.extinctionIntegral(10, 20), 10 / 0.8 * (-(y * std::log(y) - y)) / 2, 1e-9);
  EXPECT_TRUE(std::isinf(tf.extinctionIntegral(21, 25)));
  // The first moment, against the midpoint rule on (v - v0) kappa.
  int n = 200000;
  double moment = 0, h = 10.0 / n;
  for (int k = 0; k < n; ++k) moment += (k + 0.5) * h * tf.extinctionAt((k + 0.5) * h) * h;
  EXPECT_NEAR(tf.extinctionMoment(0, 10), moment, 1e-7);
}

TEST(Preintegration, ExtremeOpacitiesStayFinite) {
  TransferFunction tf;
  tf.color = {{0, {1, 0.5, 0}}, {255, {0, 0.5, 1}}};
  tf.opacity = {{0, 0}, {100, 1e-7}, {150, 1 - 1e-7}, {200, 1}, {255, 1}};
  for (double d : {1e-3, 1.0, 10.0}) {
    PreintegrationTable t = buildPreintegrationTable(tf, kLo, kHi, kNodes, d);
    for (const auto& e : t.entries)
      for (int c = 0; c < 4; ++c) ASSERT_TRUE(std::isfinite(e[c]) && e[c] >= 0 && e[c] <= 1);
    EXPECT_EQ(t.at(0, 0).a, 0.0f);                    // transparent stays transparent
    EXPECT_EQ(t.at(220, 230).a, 1.0f);                // opaque stays opaque
    EXPECT_NEAR(t.at(220, 220).r, 0.137255f, 1e-5f);  // colour of the opaque front value
    expectEntryMatchesIntegral(t, tf, 90, 160, 1e-5);
    expectEntryMatchesIntegral(t, tf, 160, 90, 1e-5);
  }
}

TEST(Preintegration, WithoutSelfAttenuationIsTheCheaperApproximation) {
  std::mt19937 rng(3);
  TransferFunction tf = randomTf(rng, false);
  PreintegrationTable full = buildPreintegrationTable(tf, kLo, kHi, kNodes, 2.0);
  PreintegrationTable cheap =
      buildPreintegrationTable(tf, kLo, kHi, kNodes, 2.0, PreintegrationMethod::noSelfAttenuation);
  double worst = 0;
  std::size_t outside = 0;
  for (std::size_t k = 0; k < full.entries.size(); ++k) {
    EXPECT_FLOAT_EQ(full.entries[k].a, cheap.entries[k].a);  // opacity is exact in both
    for (int c = 0; c < 3; ++c) {
      float difference = std::abs(full.entries[k][c] - cheap.entries[k][c]);
      worst = std::max(worst, double(difference));
      // ... but it is an approximation of the same integral: both premultiplied colours
      // are a mean colour in [0, 1] times the segment's alpha, so they differ by at most
      // alpha (a thin, faint segment barely at all).
      if (difference > full.entries[k].a + 1e-6f) ++outside;
    }
  }
  EXPECT_GT(worst, 1e-3);  // dropping self-attenuation is visible ...
  EXPECT_EQ(outside, 0u);
}

TEST(Preintegration, RangeIsTheVolumes) {
  TransferFunction tf;
  tf.color = {{-1024, {0, 0, 0}}, {3071, {1, 1, 1}}};
  tf.opacity = {{100, 0}, {400, 1}};
  double lo, hi;
  preintegrationRange(tf, -1024, 2986, lo, hi);
  EXPECT_EQ(lo, -1024);
  EXPECT_EQ(hi, 2986);
  preintegrationRange(tf, 7, 7, lo, hi);  // a constant volume still gets a valid range
  EXPECT_EQ(lo, 7);
  EXPECT_EQ(hi, 8);
}

}  // namespace
}  // namespace volray
