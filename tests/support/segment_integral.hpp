// An independent evaluation of CONTRACT §2's emission-absorption integral along a path on
// which the value is a known function of distance: compositing of N slabs, each with the
// exact exponential of its midpoint extinction, refined (N doubled) until two
// refinements agree to `tolerance`. Shares nothing with the renderer's code but the TF.
#pragma once

#include <cmath>
#include <functional>

#include "core/transfer_function.hpp"

namespace volray::test {

struct PathIntegral {
  glm::dvec3 radiance{0.0};  // premultiplied C (no background)
  double alpha = 0;
};

inline PathIntegral integrateOnce(const TransferFunction& tf,
                                  const std::function<double(double)>& value, double length,
                                  int n) {
  PathIntegral r;
  double T = 1, dt = length / n;
  for (int k = 0; k < n; ++k) {
    double v = value((k + 0.5) * dt);
    double kappa = tf.extinctionAt(v);
    double a = std::isinf(kappa) ? 1.0 : -std::expm1(-kappa * dt);
    r.radiance += T * a * tf.colorAt(v);
    T *= 1 - a;
  }
  r.alpha = 1 - T;
  return r;
}

inline PathIntegral integratePath(const TransferFunction& tf,
                                  const std::function<double(double)>& value, double length,
                                  double tolerance = 1e-8) {
  int n = 1024;
  PathIntegral previous = integrateOnce(tf, value, length, n);
  for (int round = 0; round < 12; ++round) {
    n *= 2;
    PathIntegral next = integrateOnce(tf, value, length, n);
    double change = std::abs(next.alpha - previous.alpha);
    for (int c = 0; c < 3; ++c)
      change = std::max(change, std::abs(next.radiance[c] - previous.radiance[c]));
    previous = next;
    // The midpoint rule converges as 1/N^2: the remaining error is about change / 3.
    if (change < tolerance) break;
  }
  return previous;
}

}  // namespace volray::test
