// The reconstructed field of CONTRACT §1 and the surface shading of §3, in double
// precision, for the CPU reference integrator (core/reference.cpp).
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "core/settings.hpp"
#include "core/volume.hpp"

namespace volray {

// The reconstructed field of CONTRACT §1 in voxel-index coordinates, clamped to the edge.
class Field {
 public:
  Field(const Volume& v, Interpolation interpolation) : v_(v), interpolation_(interpolation) {}

  // Reconstruction of any per-voxel quantity get(i, j, k) (the value, or its classification).
  template <class Get>
  auto reconstruct(const glm::dvec3& x, Get get) const {
    using T = decltype(get(0, 0, 0));
    auto at = [&](int i, int j, int k) {
      return get(std::clamp(i, 0, v_.dims.x - 1), std::clamp(j, 0, v_.dims.y - 1),
                 std::clamp(k, 0, v_.dims.z - 1));
    };
    if (interpolation_ == Interpolation::nearest)
      return at(int(std::floor(x.x + 0.5)), int(std::floor(x.y + 0.5)), int(std::floor(x.z + 0.5)));
    glm::dvec3 b = glm::floor(x), f = x - b;
    int i = int(b.x), j = int(b.y), k = int(b.z);
    T sum{};
    if (interpolation_ == Interpolation::linear) {
      for (int c = 0; c < 8; ++c) {
        int di = c & 1, dj = (c >> 1) & 1, dk = (c >> 2) & 1;
        double w = (di ? f.x : 1 - f.x) * (dj ? f.y : 1 - f.y) * (dk ? f.z : 1 - f.z);
        sum += w * at(i + di, j + dj, k + dk);
      }
      return sum;
    }
    // Uniform cubic B-spline weights of the four voxels i-1 .. i+2 per axis.
    auto weights = [](double t) {
      double t2 = t * t, t3 = t2 * t;
      return glm::dvec4((1 - 3 * t + 3 * t2 - t3) / 6, (4 - 6 * t2 + 3 * t3) / 6,
                        (1 + 3 * t + 3 * t2 - 3 * t3) / 6, t3 / 6);
    };
    glm::dvec4 wx = weights(f.x), wy = weights(f.y), wz = weights(f.z);
    for (int c = 0; c < 4; ++c)
      for (int b2 = 0; b2 < 4; ++b2)
        for (int a = 0; a < 4; ++a)
          sum += wx[a] * wy[b2] * wz[c] * at(i - 1 + a, j - 1 + b2, k - 1 + c);
    return sum;
  }

  double value(const glm::dvec3& x) const {
    return reconstruct(x, [&](int i, int j, int k) { return double(v_.at(i, j, k)); });
  }

  // CONTRACT §3: central differences of the reconstruction, one voxel per axis, world units.
  // With a masked volume (CONTRACT §11), no normal (a zero gradient) where an offset
  // sample is not valid.
  glm::dvec3 gradient(const glm::dvec3& x) const {
    glm::dvec3 d;
    for (int a = 0; a < 3; ++a) {
      glm::dvec3 e(0.0);
      e[a] = 1;
      if (!valid(x + e) || !valid(x - e)) return glm::dvec3(0.0);
      d[a] = 0.5 * (value(x + e) - value(x - e)) / v_.spacing[a];
    }
    return v_.direction * d;
  }

  // CONTRACT §11: a sample is valid unless its reconstruction weighs the non-finite voxels
  // by 1/512 or more in all (half a step of a GPU's 8-bit filtering weights); nearest: its
  // voxel is finite.
  bool valid(const glm::dvec3& x) const { return !v_.masked() || invalidWeight(x) < 1.0 / 512; }

  // Where f crosses a TF control value inside the cell piece [a, b], so that between cuts
  // the TF is linear in f and adaptive refinement cannot step over a narrow opacity peak
  // (three samples that all miss a peak would agree that nothing is there). Trilinear f is
  // a cubic in t within a cell: fitted exactly through four samples, split at its extrema
  // into monotone parts, and each crossing found by bisection. The B-spline is of higher
  // degree along a line: it is cut into 8 parts first, and each part fitted the same way.
  // Along the line o + t d (index space), the t in (a, b) where f crosses one of `values`.
  // With a masked volume the validity boundary (the non-finite voxels' weight crossing
  // 1/512, a polynomial of the same degree) is a crossing too.
  void crossings(const glm::dvec3& o, const glm::dvec3& d, double a, double b,
                 const std::vector<double>& values, std::vector<double>& out) const {
    if (interpolation_ == Interpolation::nearest) return;  // constant within the piece
    crossingsOf([&](const glm::dvec3& x) { return value(x); }, o, d, a, b, values, out);
    if (v_.masked())
      crossingsOf([&](const glm::dvec3& x) { return invalidWeight(x); }, o, d, a, b, {1.0 / 512},
                  out);
  }

  // The reconstruction's weight on non-finite voxels at x.
  double invalidWeight(const glm::dvec3& x) const {
    return reconstruct(x, [&](int i, int j, int k) { return v_.finiteAt(i, j, k) ? 0.0 : 1.0; });
  }

 private:
  template <class Quantity>
  void crossingsOf(const Quantity& value, const glm::dvec3& o, const glm::dvec3& d, double a,
                   double b, const std::vector<double>& values, std::vector<double>& out) const {
    int parts = interpolation_ == Interpolation::cubic ? 8 : 1;
    for (int part = 0; part < parts; ++part) {
      double pa = a + (b - a) * part / parts, pb = a + (b - a) * (part + 1) / parts;
      double f[4];
      for (int q = 0; q < 4; ++q) f[q] = value(o + (pa + (pb - pa) * q / 3) * d);
      // Newton form in u = 3 (t - pa) / (pb - pa), u in [0, 3].
      double d1 = f[1] - f[0], d2 = f[2] - 2 * f[1] + f[0], d3 = f[3] - 3 * f[2] + 3 * f[1] - f[0];
      auto F = [&](double u) {
        return f[0] + d1 * u + d2 * u * (u - 1) / 2 + d3 * u * (u - 1) * (u - 2) / 6;
      };
      // F'(u) = A u^2 + B u + C
      double A = d3 / 2, B = d2 - d3, C = d1 - d2 / 2 + d3 / 3;
      std::vector<double> knots = {0, 3};
      if (std::abs(A) > 1e-14 * (std::abs(B) + std::abs(C))) {
        double disc = B * B - 4 * A * C;
        if (disc > 0) {
          double r = std::sqrt(disc);
          for (double u : {(-B - r) / (2 * A), (-B + r) / (2 * A)})
            if (u > 0 && u < 3) knots.push_back(u);
        }
      } else if (std::abs(B) > 0) {
        double u = -C / B;
        if (u > 0 && u < 3) knots.push_back(u);
      }
      std::sort(knots.begin(), knots.end());
      for (std::size_t k = 0; k + 1 < knots.size(); ++k) {
        double u0 = knots[k], u1 = knots[k + 1], f0 = F(u0), f1 = F(u1);
        for (double x : values) {
          if (!((x - f0) * (x - f1) < 0)) continue;
          double lo = u0, hi = u1;
          for (int it = 0; it < 50; ++it) {
            double mid = 0.5 * (lo + hi);
            if ((F(mid) - x) * (f0 - x) > 0)
              lo = mid;
            else
              hi = mid;
          }
          out.push_back(pa + (pb - pa) * (0.5 * (lo + hi)) / 3);
        }
      }
    }
  }

 private:
  const Volume& v_;
  Interpolation interpolation_;
};

// The surface shading of CONTRACT §3 (shaders/lib/shade.glsl in double precision).
struct SurfaceShader {
  const RenderSettings& s;
  glm::dvec3 light;
  double threshold;

  glm::dvec3 shade(const glm::dvec3& c, const glm::dvec3& gradient, const glm::dvec3& V) const {
    const Shading& sh = s.shading;
    double magnitude = glm::length(gradient);
    if (!(magnitude > threshold)) return c * (sh.ambient + sh.diffuse);
    glm::dvec3 N = -gradient / magnitude, H = glm::normalize(light + V);
    double NL = std::abs(glm::dot(N, light)), NH = std::abs(glm::dot(N, H)), specular;
    if (sh.model == ShadingModel::blinnPhong) {
      specular = std::pow(NH, sh.shininess);
    } else {
      double NV = std::max(std::abs(glm::dot(N, V)), 1e-4), VH = std::abs(glm::dot(V, H));
      double a2 = std::pow(sh.roughness, 4.0), d = NH * NH * (a2 - 1) + 1;
      double D = a2 / (M_PI * d * d);
      double F = sh.fresnelF0 + (1 - sh.fresnelF0) * std::pow(1 - VH, 5.0);
      double k = sh.roughness * sh.roughness / 2;
      double G = (NL / (NL * (1 - k) + k)) * (NV / (NV * (1 - k) + k));
      specular = D * F * G / (4 * NV);
    }
    return c * (sh.ambient + sh.diffuse * NL) + sh.specular * specular * sh.lightColor;
  }
};

// The integral of f over [a, b] by adaptive Simpson (with Richardson's correction) to an
// absolute tolerance eps, given f at a, the midpoint and b and the whole interval's
// Simpson estimate; an infinite estimate returns infinity.
template <class F>
double adaptiveSimpson(const F& f, double a, double b, double fa, double fm, double fb,
                       double whole, double eps, int depth) {
  if (!std::isfinite(whole)) return std::numeric_limits<double>::infinity();
  double m = 0.5 * (a + b), lm = f(0.5 * (a + m)), rm = f(0.5 * (m + b));
  double left = (m - a) * (fa + 4 * lm + fm) / 6, right = (b - m) * (fm + 4 * rm + fb) / 6;
  if (depth >= 24 || std::abs(left + right - whole) <= 15 * eps)
    return left + right + (left + right - whole) / 15;
  return adaptiveSimpson(f, a, m, fa, lm, fm, left, eps / 2, depth + 1) +
         adaptiveSimpson(f, m, b, fm, rm, fb, right, eps / 2, depth + 1);
}

}  // namespace volray
