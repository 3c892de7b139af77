#include "core/reference.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <mutex>
#include <thread>
#include <vector>

#include "core/cropping.hpp"
#include "core/error.hpp"

namespace volray {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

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
  glm::dvec3 gradient(const glm::dvec3& x) const {
    glm::dvec3 d;
    for (int a = 0; a < 3; ++a) {
      glm::dvec3 e(0.0);
      e[a] = 1;
      d[a] = 0.5 * (value(x + e) - value(x - e)) / v_.spacing[a];
    }
    return v_.direction * d;
  }

 private:
  const Volume& v_;
  Interpolation interpolation_;
};

struct Shader {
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

// Colour and extinction of the medium at a point.
struct Medium {
  glm::dvec3 color;
  double extinction;
};

struct PixelResult {
  glm::dvec4 pixel;
  double error;
};

class RayIntegrator {
 public:
  RayIntegrator(const Volume& v, const Frame& frame, const ReferenceOptions& o)
      : RayIntegrator(v, frame, frame.tf(), frame.camera(), frame.settings(), o) {}

 private:
  RayIntegrator(const Volume& v, const Frame& frame, const TransferFunction& tf, const Camera& cam,
                const RenderSettings& s, const ReferenceOptions& o)
      : v_(v),
        frame_(frame),
        tf_(tf),
        cam_(cam),
        s_(s),
        o_(o),
        field_(v, s.interpolation),
        shader_{s, glm::normalize(s.shading.lightDirection.value_or(-cam.forward())),
                1e-6 * (double(v.maxValue) - v.minValue) /
                    std::min({v.spacing.x, v.spacing.y, v.spacing.z})} {
    for (const auto& c : tf.color) controlValues_.push_back(c.x);
    for (const auto& point : tf.opacity) controlValues_.push_back(point.x);
    std::sort(controlValues_.begin(), controlValues_.end());
    controlValues_.erase(std::unique(controlValues_.begin(), controlValues_.end()),
                         controlValues_.end());
  }

 public:
  PixelResult pixel(int i, int j) const {
    Ray ray = cam_.rayThroughPixel(i, j, s_.width, s_.height);
    glm::dvec3 o = v_.indexFromWorld(ray.origin);
    glm::dvec3 d = (glm::transpose(v_.direction) * ray.direction) / v_.spacing;
    double t0 = 0, t1 = kInf;
    for (int a = 0; a < 3; ++a) {
      double hi = v_.dims[a] - 1;
      if (d[a] == 0) {
        if (o[a] < 0 || o[a] > hi) return miss();
        continue;
      }
      double ta = -o[a] / d[a], tb = (hi - o[a]) / d[a];
      t0 = std::max(t0, std::min(ta, tb));
      t1 = std::min(t1, std::max(ta, tb));
    }
    cropSpan(ray, s_.crop, s_.clipPlane, t0, t1);
    if (!(t0 < t1)) return miss();
    // Cuts at the cell faces (integer index planes; half-integer for nearest).
    std::vector<double> cuts = {t0, t1};
    double offset = s_.interpolation == Interpolation::nearest ? 0.5 : 0.0;
    for (int a = 0; a < 3; ++a) {
      if (d[a] == 0) continue;
      double xa = o[a] + t0 * d[a], xb = o[a] + t1 * d[a];
      for (double p = std::ceil(std::min(xa, xb) - offset) + offset; p < std::max(xa, xb); p += 1)
        cuts.push_back((p - o[a]) / d[a]);
    }
    std::sort(cuts.begin(), cuts.end());
    Path path{ray, o, d, t1 - t0};
    switch (s_.blend) {
      case Blend::composite:
        return composite(path, cuts);
      case Blend::mip:
      case Blend::minip:
        return extremum(path, cuts, s_.blend == Blend::mip);
      case Blend::average:
        return average(path, cuts);
      case Blend::isosurface:
        return isosurface(path, cuts);
    }
    return miss();
  }

 private:
  struct Path {
    Ray ray;
    glm::dvec3 o, d;  // index-space origin and direction per mm of t
    double length;
    glm::dvec3 at(double t) const { return o + t * d; }
  };

  PixelResult miss() const { return {glm::dvec4(s_.background, 0.0), 0.0}; }

  glm::dvec4 mapThroughTf(double m) const {
    glm::dvec3 c = tf_.colorAt(m);
    double a = tf_.opacityAt(m);
    return glm::dvec4(c * a + (1 - a) * s_.background, a);
  }

  Medium medium(const Path& p, double t) const {
    glm::dvec3 x = p.at(t);
    Medium m;
    if (s_.classification == Classification::pre) {
      glm::dvec4 ca = field_.reconstruct(x, [&](int i, int j, int k) {
        double v = v_.at(i, j, k);
        return glm::dvec4(tf_.colorAt(v), tf_.opacityAt(v));
      });
      m.color = glm::dvec3(ca);
      m.extinction = ca.w >= 1 ? kInf : -std::log1p(-ca.w) / tf_.unitDistance;
    } else {
      double v = field_.value(x);
      m.color = tf_.colorAt(v);
      m.extinction = tf_.extinctionAt(v);
    }
    if (frame_.usesGradient() && m.extinction > 0) {
      glm::dvec3 g = field_.gradient(x);
      if (s_.gradientOpacity) {
        double lo = s_.gradientOpacity->x, hi = s_.gradientOpacity->y;
        m.extinction *= std::clamp((glm::length(g) - lo) / (hi - lo), 0.0, 1.0);
      }
      if (s_.shading.model != ShadingModel::none)
        m.color = shader_.shade(m.color, g, -p.ray.direction);
    }
    return m;
  }

  struct Accumulator {
    glm::dvec3 C{0.0};
    double T = 1, error = 0;
  };

  static void slab(const Medium& m, double length, glm::dvec3& C, double& alpha) {
    alpha = std::isinf(m.extinction) ? 1.0 : -std::expm1(-m.extinction * length);
    C = m.color * alpha;
  }

  void refine(const Path& p, double a, double b, const Medium& mid, double tolPerMm, int depth,
              Accumulator& acc) const {
    double l = b - a, m = 0.5 * (a + b);
    glm::dvec3 Cc, C1, C2;
    double ac, a1, a2;
    slab(mid, l, Cc, ac);
    Medium q1 = medium(p, 0.5 * (a + m)), q2 = medium(p, 0.5 * (m + b));
    slab(q1, 0.5 * l, C1, a1);
    slab(q2, 0.5 * l, C2, a2);
    glm::dvec3 Cf = C1 + (1 - a1) * C2;
    double af = 1 - (1 - a1) * (1 - a2);
    double diff = std::abs(af - ac);
    for (int c = 0; c < 3; ++c) diff = std::max(diff, std::abs(Cf[c] - Cc[c]));
    double e = acc.T * diff;
    if (e <= tolPerMm * l || depth >= 48) {
      acc.C += acc.T * Cf;
      acc.T *= 1 - af;
      acc.error += e;
      return;
    }
    refine(p, a, m, q1, tolPerMm, depth + 1, acc);
    if (acc.T < o_.tolerance * 0.01) return;
    refine(p, m, b, q2, tolPerMm, depth + 1, acc);
  }

  // Where f crosses a TF control value inside the cell piece [a, b], so that between cuts
  // the TF is linear in f and adaptive refinement cannot step over a narrow opacity peak
  // (three samples that all miss a peak would agree that nothing is there). Trilinear f is
  // a cubic in t within a cell: fitted exactly through four samples, split at its extrema
  // into monotone parts, and each crossing found by bisection. The B-spline is of higher
  // degree along a line: it is cut into 8 parts first, and each part fitted the same way.
  void crossings(const Path& p, double a, double b, std::vector<double>& out) const {
    if (s_.interpolation == Interpolation::nearest) return;  // constant within the piece
    int parts = s_.interpolation == Interpolation::cubic ? 8 : 1;
    for (int part = 0; part < parts; ++part) {
      double pa = a + (b - a) * part / parts, pb = a + (b - a) * (part + 1) / parts;
      double f[4];
      for (int q = 0; q < 4; ++q) f[q] = field_.value(p.at(pa + (pb - pa) * q / 3));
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
        for (double x : controlValues_) {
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

  PixelResult composite(const Path& p, const std::vector<double>& cuts) const {
    Accumulator acc;
    double tolPerMm = o_.tolerance / p.length;
    for (std::size_t k = 0; k + 1 < cuts.size() && acc.T >= o_.tolerance * 0.01; ++k) {
      double a = cuts[k], b = cuts[k + 1];
      if (b <= a) continue;
      std::vector<double> pieces = {a, b};
      crossings(p, a, b, pieces);
      std::sort(pieces.begin(), pieces.end());
      for (std::size_t q = 0; q + 1 < pieces.size() && acc.T >= o_.tolerance * 0.01; ++q) {
        double pa = pieces[q], pb = pieces[q + 1];
        if (pb > pa) refine(p, pa, pb, medium(p, 0.5 * (pa + pb)), tolPerMm, 0, acc);
      }
    }
    // What early exit leaves out is at most T times the brightest shaded colour.
    double brightest = 1 + (s_.shading.model != ShadingModel::none ? s_.shading.specular * 10 : 0);
    if (acc.T < o_.tolerance * 0.01) acc.error += acc.T * brightest;
    return {glm::dvec4(acc.C + acc.T * s_.background, 1 - acc.T), acc.error};
  }

  // The continuous max (min) of f: 16 samples per cell piece, then golden-section search
  // around the best one.
  PixelResult extremum(const Path& p, const std::vector<double>& cuts, bool max) const {
    double sign = max ? 1 : -1, best = -kInf, bestT = cuts.front();
    for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
      double a = cuts[k], b = cuts[k + 1];
      for (int q = 0; q <= 16; ++q) {
        double t = a + (b - a) * q / 16, v = sign * field_.value(p.at(t));
        if (v > best) best = v, bestT = t;
      }
    }
    double coarse = best, h = (cuts.back() - cuts.front()) / 16;
    for (std::size_t k = 0; k + 1 < cuts.size(); ++k)
      h = std::min(h, std::max(cuts[k + 1] - cuts[k], 1e-12));
    double lo = std::max(cuts.front(), bestT - h), hi = std::min(cuts.back(), bestT + h);
    const double g = (std::sqrt(5.0) - 1) / 2;
    for (int it = 0; it < 80; ++it) {
      double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
      if (sign * field_.value(p.at(x1)) > sign * field_.value(p.at(x2)))
        hi = x2;
      else
        lo = x1;
    }
    best = std::max(best, sign * field_.value(p.at(0.5 * (lo + hi))));
    glm::dvec4 pixel = mapThroughTf(sign * best);
    glm::dvec4 rough = mapThroughTf(sign * coarse);
    double error = 0;
    for (int c = 0; c < 4; ++c) error = std::max(error, std::abs(pixel[c] - rough[c]));
    return {pixel, error};
  }

  // The length-weighted mean of f: Simpson's rule per cell piece, refined until two
  // refinements agree.
  PixelResult average(const Path& p, const std::vector<double>& cuts) const {
    double integral = 0, coarseIntegral = 0;
    for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
      double a = cuts[k], b = cuts[k + 1];
      if (b <= a) continue;
      auto simpson = [&](int n) {
        double h = (b - a) / n, sum = field_.value(p.at(a)) + field_.value(p.at(b));
        for (int q = 1; q < n; ++q) sum += field_.value(p.at(a + q * h)) * (q % 2 ? 4 : 2);
        return sum * h / 3;
      };
      coarseIntegral += simpson(2);
      integral += simpson(8);  // a cubic per cell: Simpson is exact for it
    }
    glm::dvec4 pixel = mapThroughTf(integral / p.length),
               rough = mapThroughTf(coarseIntegral / p.length);
    double error = 0;
    for (int c = 0; c < 4; ++c) error = std::max(error, std::abs(pixel[c] - rough[c]));
    return {pixel, error};
  }

  // The first crossing of f = iso: 16 samples per cell piece for a sign change, then
  // bisection to machine precision.
  PixelResult isosurface(const Path& p, const std::vector<double>& cuts) const {
    double iso = *s_.iso;
    double tPrev = cuts.front(), dPrev = field_.value(p.at(tPrev)) - iso;
    for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
      double a = cuts[k], b = cuts[k + 1];
      for (int q = 1; q <= 16; ++q) {
        double t = a + (b - a) * q / 16, d = field_.value(p.at(t)) - iso;
        if (dPrev == 0 || (dPrev < 0) != (d < 0) || d == 0) {
          double lo = tPrev, hi = t, dLo = dPrev;
          if (dPrev == 0) hi = lo;
          for (int it = 0; it < 60 && hi > lo; ++it) {
            double mid = 0.5 * (lo + hi), dm = field_.value(p.at(mid)) - iso;
            if ((dLo < 0) == (dm < 0))
              lo = mid, dLo = dm;
            else
              hi = mid;
          }
          double tHit = 0.5 * (lo + hi);
          glm::dvec3 c = tf_.colorAt(iso);
          if (s_.shading.model != ShadingModel::none)
            c = shader_.shade(c, field_.gradient(p.at(tHit)), -p.ray.direction);
          return {glm::dvec4(c, 1.0), 0.0};
        }
        tPrev = t;
        dPrev = d;
      }
    }
    return miss();
  }

  const Volume& v_;
  const Frame& frame_;
  const TransferFunction& tf_;
  const Camera& cam_;
  const RenderSettings& s_;
  const ReferenceOptions& o_;
  Field field_;
  Shader shader_;
  std::vector<double> controlValues_;  // where the TF has kinks or steps
};

}  // namespace

void checkReferenceOptions(const ReferenceOptions& o) {
  if (!(o.tolerance >= 1e-7) || !std::isfinite(o.tolerance))
    throw Error("--tolerance", "must be at least 1e-7 (and finite)");
  if (o.threads < 0 || o.threads > 256) throw Error("--threads", "must be in [0, 256]");
}

ReferenceResult renderReference(const Volume& volume, const Frame& frame,
                                const ReferenceOptions& options) {
  checkReferenceOptions(options);
  const RenderSettings& settings = frame.settings();
  ReferenceResult r;
  r.image = Image(settings.width, settings.height);
  r.errorEstimate = Image(settings.width, settings.height);
  RayIntegrator integrator(volume, frame, options);
  int threads = options.threads > 0 ? options.threads
                                    : int(std::max(1u, std::thread::hardware_concurrency()));
  std::atomic<int> nextRow{0}, rowsDone{0};
  std::mutex progressMutex;
  auto work = [&] {
    for (int j = nextRow++; j < settings.height; j = nextRow++) {
      for (int i = 0; i < settings.width; ++i) {
        PixelResult p = integrator.pixel(i, j);
        r.image.at(i, j) = glm::vec4(p.pixel);
        r.errorEstimate.at(i, j) = glm::vec4(float(p.error), 0, 0, 1);
      }
      int done = ++rowsDone;
      if (options.progress) {
        std::lock_guard<std::mutex> lock(progressMutex);
        options.progress(double(done) / settings.height);
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  double sum = 0;
  for (const auto& e : r.errorEstimate.pixels) {
    r.maxErrorEstimate = std::max(r.maxErrorEstimate, double(e.r));
    sum += e.r;
  }
  r.meanErrorEstimate = sum / r.errorEstimate.pixels.size();
  return r;
}

}  // namespace volray
