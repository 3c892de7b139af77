#include "core/reference.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <mutex>
#include <thread>
#include <vector>

#include "core/cropping.hpp"
#include "core/field.hpp"
#include "core/error.hpp"

namespace volray {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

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

  PixelResult composite(const Path& p, const std::vector<double>& cuts) const {
    Accumulator acc;
    double tolPerMm = o_.tolerance / p.length;
    for (std::size_t k = 0; k + 1 < cuts.size() && acc.T >= o_.tolerance * 0.01; ++k) {
      double a = cuts[k], b = cuts[k + 1];
      if (b <= a) continue;
      std::vector<double> pieces = {a, b};
      field_.crossings(p.o, p.d, a, b, controlValues_, pieces);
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
  SurfaceShader shader_;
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
