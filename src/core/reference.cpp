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
#include "core/field.hpp"
#include "core/reference_layers.hpp"

namespace volray {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A slab's effect on what lies behind it, for every optical model (CONTRACT §2, §10): the
// radiance it adds, the transmittance of colour (per channel: absorption-only may tint)
// and the transmittance alpha is made of. Front to back: L = C_f + Tc_f L_b.
struct Slab {
  glm::dvec3 C{0.0}, Tc{1.0};
  double T = 1;
  Slab then(const Slab& back) const { return {C + Tc * back.C, Tc * back.Tc, T * back.T}; }
};

// Emission-only caps kappa u at -ln(1e-6) (an opacity of 1 - 1e-6), as
// shaders/lib/emission_only.glsl does.
constexpr double kEmissionOnlyMaxDepthPerUnit = 13.815510557964274;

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
        shader_{s, surfaceLight(v, frame),
                1e-6 * (double(v.maxValue) - v.minValue) / v.smallestSpacing()},
        lights_(frame.lights()),
        tinted_(s.model == OpticalModel::absorptionOnly && !tf.isGrey()),
        controlValues_(tf.controlValues()),
        layers_(frame, s, shader_.light) {
    double smallest = v.smallestSpacing();
    minDistance2_ = smallest * smallest;
  }

 public:
  PixelResult pixel(int i, int j) const {
    Ray ray = cam_.rayThroughPixel(i, j, s_.width, s_.height);
    glm::dvec3 o, d;
    double t0, t1;
    if (!visibleSpan(ray, o, d, t0, t1)) return miss();
    std::vector<double> cuts = cellCuts(o, d, t0, t1);
    layers_.addCuts(ray, t0, t1, cuts);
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
  // The surface shading's light: the scene's (or the headlight), or for single scattering
  // its first light (a point light's direction taken from the box's centre).
  static glm::dvec3 surfaceLight(const Volume& v, const Frame& frame) {
    const RenderSettings& s = frame.settings();
    if (s.model != OpticalModel::singleScattering)
      return glm::normalize(s.shading.lightDirection.value_or(-frame.camera().forward()));
    Light first = frame.lights().front();
    glm::dvec3 toward = first.direction ? *first.direction : *first.position - v.bounds().centre();
    return glm::length(toward) > 0 ? glm::normalize(toward) : toward;
  }

  // The ray's span inside the box of voxel centres, the crop box and the clip plane's kept
  // side, t >= 0; o, d: its origin and direction (per mm of t) in index space.
  bool visibleSpan(const Ray& ray, glm::dvec3& o, glm::dvec3& d, double& t0, double& t1) const {
    o = v_.indexFromWorld(ray.origin);
    d = (glm::transpose(v_.direction) * ray.direction) / v_.spacing;
    t0 = 0, t1 = kInf;
    for (int a = 0; a < 3; ++a) {
      double hi = v_.dims[a] - 1;
      if (d[a] == 0) {
        if (o[a] < 0 || o[a] > hi) return false;
        continue;
      }
      double ta = -o[a] / d[a], tb = (hi - o[a]) / d[a];
      t0 = std::max(t0, std::min(ta, tb));
      t1 = std::min(t1, std::max(ta, tb));
    }
    cropSpan(ray, s_.crop, s_.clipPlane, t0, t1);
    return t0 < t1;
  }

  // Cuts at the cell faces (integer index planes; half-integer for nearest), sorted.
  std::vector<double> cellCuts(const glm::dvec3& o, const glm::dvec3& d, double t0,
                               double t1) const {
    std::vector<double> cuts = {t0, t1};
    double offset = s_.interpolation == Interpolation::nearest ? 0.5 : 0.0;
    for (int a = 0; a < 3; ++a) {
      if (d[a] == 0) continue;
      double xa = o[a] + t0 * d[a], xb = o[a] + t1 * d[a];
      for (double p = std::ceil(std::min(xa, xb) - offset) + offset; p < std::max(xa, xb); p += 1)
        cuts.push_back((p - o[a]) / d[a]);
    }
    std::sort(cuts.begin(), cuts.end());
    return cuts;
  }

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

  // The TF's colour and extinction at index-space point x (CONTRACT §2).
  Medium classified(const glm::dvec3& x) const {
    if (!field_.valid(x)) return {glm::dvec3(0.0), 0.0};  // CONTRACT §11: empty
    if (s_.classification == Classification::pre) {
      glm::dvec4 ca = field_.reconstruct(x, [&](int i, int j, int k) {
        double v = v_.at(i, j, k);
        return glm::dvec4(tf_.colorAt(v), tf_.opacityAt(v));
      });
      return {glm::dvec3(ca), ca.w >= 1 ? kInf : -std::log1p(-ca.w) / tf_.unitDistance};
    }
    double v = field_.value(x);
    return {tf_.colorAt(v), tf_.extinctionAt(v)};
  }

  Medium medium(const Path& p, double t) const {
    glm::dvec3 x = p.at(t);
    Medium m = classified(x);
    if (!layers_.empty()) {
      glm::dvec3 world = p.ray.origin + t * p.ray.direction;
      layers_.tint(m.color, world);
      m = shadedFirst(p, t, m);
      return layers_.mixed(m, world, -p.ray.direction);
    }
    return shadedFirst(p, t, m);
  }

  // The first volume's medium at t with gradient opacity and shading (or scattering).
  Medium shadedFirst(const Path& p, double t, Medium m) const {
    glm::dvec3 x = p.at(t);
    glm::dvec3 g(0.0);
    if (frame_.usesGradient() && m.extinction > 0) {
      g = field_.gradient(x);
      if (s_.gradientOpacity) {
        double lo = s_.gradientOpacity->x, hi = s_.gradientOpacity->y;
        m.extinction *= std::clamp((glm::length(g) - lo) / (hi - lo), 0.0, 1.0);
      }
    }
    if (s_.model == OpticalModel::singleScattering) {
      if (m.extinction > 0)
        m.color = scatteredColor(m.color, p.ray.origin + t * p.ray.direction, p.ray.direction, g);
    } else if (frame_.usesGradient() && m.extinction > 0 &&
               s_.shading.model != ShadingModel::none) {
      m.color = shader_.shade(m.color, g, -p.ray.direction);
    }
    return m;
  }

  // CONTRACT §10: c ((1 - albedo) + albedo sum_l T_l E_l p(cos theta_l)), blended with the
  // shadowed surface shading when a shading model is on (shaders/lib/scattering.glsl).
  glm::dvec3 scatteredColor(const glm::dvec3& c, const glm::dvec3& x, const glm::dvec3& rayDir,
                            const glm::dvec3& gradient) const {
    const Scattering& sc = s_.scattering;
    glm::dvec3 inscattered(0.0);
    double firstTransmittance = 1;
    for (std::size_t l = 0; l < lights_.size(); ++l) {
      const Light& light = lights_[l];
      glm::dvec3 toward = light.direction.value_or(glm::dvec3(0.0));
      double distance = kInf, falloff = 1;
      if (light.position) {
        glm::dvec3 dx = *light.position - x;
        double r2 = glm::dot(dx, dx);
        toward = r2 > 0 ? dx / std::sqrt(r2) : glm::dvec3(0, 0, 1);
        distance = std::sqrt(r2);
        falloff = 1 / std::max(r2, minDistance2_);
      }
      double T = lightTransmittance(x, toward, distance);
      if (l == 0) firstTransmittance = T;
      inscattered += T * falloff * light.intensity * light.color *
                     phaseValue(sc.phase, glm::dot(toward, rayDir));
    }
    glm::dvec3 scattered = c * ((1 - sc.albedo) + sc.albedo * inscattered);
    if (s_.shading.model == ShadingModel::none) return scattered;
    glm::dvec3 ambient = c * s_.shading.ambient;
    glm::dvec3 surface =
        ambient + firstTransmittance * (shader_.shade(c, gradient, -rayDir) - ambient);
    return (1 - sc.surfaceWeight) * scattered + sc.surfaceWeight * surface;
  }

  // T_l(x) = exp(-optical depth) from world point x toward a light, inside the visible span
  // and at most `distance` (CONTRACT §10). The TF's extinction only (as the shader's shadow
  // rays: gradient opacity shapes what is seen, not what shadows). The depth is integrated
  // by adaptive Simpson between cell faces and TF control-value crossings, where the
  // integrand is smooth.
  double lightTransmittance(const glm::dvec3& x, const glm::dvec3& toward, double distance) const {
    glm::dvec3 o, d;
    double t0, t1;
    if (!visibleSpan(Ray{x, toward}, o, d, t0, t1)) return 1;
    t1 = std::min(t1, distance);
    if (!(t0 < t1)) return 1;
    std::vector<double> cuts = cellCuts(o, d, t0, t1);
    auto kappa = [&](double t) { return classified(o + t * d).extinction; };
    double depth = 0;
    for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
      std::vector<double> pieces = {cuts[k], cuts[k + 1]};
      field_.crossings(o, d, cuts[k], cuts[k + 1], controlValues_, pieces);
      std::sort(pieces.begin(), pieces.end());
      for (std::size_t q = 0; q + 1 < pieces.size(); ++q) {
        double a = pieces[q], b = pieces[q + 1];
        if (!(b > a)) continue;
        double fa = kappa(a), fm = kappa(0.5 * (a + b)), fb = kappa(b);
        depth +=
            adaptiveSimpson(kappa, a, b, fa, fm, fb, (b - a) * (fa + 4 * fm + fb) / 6, 1e-9, 0);
        if (!(depth < 60)) return 0;  // exp(-60) ~ 1e-26; also an opaque (infinite) sample
      }
    }
    return std::exp(-depth);
  }

  struct Accumulator {
    Slab slab;  // of everything in front
    double error = 0;
    double visible() const { return std::max({slab.Tc.r, slab.Tc.g, slab.Tc.b}); }
  };

  // A slab of constant medium of length l in the frame's optical model.
  Slab slab(const Medium& m, double l) const {
    bool opaque = std::isinf(m.extinction);
    switch (s_.model) {
      case OpticalModel::emissionOnly: {
        double kappa = std::min(m.extinction, kEmissionOnlyMaxDepthPerUnit / tf_.unitDistance);
        return {m.color * kappa * l, glm::dvec3(1.0), std::exp(-kappa * l)};
      }
      case OpticalModel::absorptionOnly: {
        glm::dvec3 share = tinted_ ? 1.0 - glm::clamp(m.color, 0.0, 1.0) : glm::dvec3(1.0);
        glm::dvec3 Tc;
        for (int c = 0; c < 3; ++c)
          Tc[c] = opaque ? (share[c] > 0 ? 0.0 : 1.0) : std::exp(-m.extinction * share[c] * l);
        return {glm::dvec3(0.0), Tc, opaque ? 0.0 : std::exp(-m.extinction * l)};
      }
      default: {  // emission-absorption, single scattering
        double alpha = opaque ? 1.0 : -std::expm1(-m.extinction * l);
        return {m.color * alpha, glm::dvec3(1 - alpha), 1 - alpha};
      }
    }
  }

  void refine(const Path& p, double a, double b, const Medium& mid, double tolPerMm, int depth,
              Accumulator& acc) const {
    double l = b - a, m = 0.5 * (a + b);
    Slab coarse = slab(mid, l);
    Medium q1 = medium(p, 0.5 * (a + m)), q2 = medium(p, 0.5 * (m + b));
    Slab fine = slab(q1, 0.5 * l).then(slab(q2, 0.5 * l));
    double diff = std::abs(fine.T - coarse.T);
    for (int c = 0; c < 3; ++c)
      diff =
          std::max({diff, std::abs(fine.C[c] - coarse.C[c]), std::abs(fine.Tc[c] - coarse.Tc[c])});
    double e = acc.visible() * diff;
    if (e <= tolPerMm * l || depth >= 48) {
      acc.slab = acc.slab.then(fine);
      acc.error += e;
      return;
    }
    refine(p, a, m, q1, tolPerMm, depth + 1, acc);
    if (acc.visible() < o_.tolerance * 0.01) return;
    refine(p, m, b, q2, tolPerMm, depth + 1, acc);
  }

  // The brightest colour a sample can have: the TF's (at most 1), shaded or scattered.
  double brightestSource() const {
    double brightest = 1 + (s_.shading.model != ShadingModel::none ? s_.shading.specular * 10 : 0);
    if (s_.model != OpticalModel::singleScattering) return brightest;
    double scattered = 0;
    for (const Light& l : lights_)
      scattered +=
          l.intensity * std::max({l.color.r, l.color.g, l.color.b}) *
          std::max({phaseValue(s_.scattering.phase, 1), phaseValue(s_.scattering.phase, -1),
                    phaseValue(s_.scattering.phase, 0)}) /
          (l.position ? minDistance2_ : 1.0);
    return brightest + scattered;
  }

  PixelResult composite(const Path& p, const std::vector<double>& cuts) const {
    Accumulator acc;
    double tolPerMm = o_.tolerance / p.length, stop = o_.tolerance * 0.01;
    for (std::size_t k = 0; k + 1 < cuts.size() && acc.visible() >= stop; ++k) {
      double a = cuts[k], b = cuts[k + 1];
      if (b <= a) continue;
      std::vector<double> pieces = {a, b};
      field_.crossings(p.o, p.d, a, b, controlValues_, pieces);
      std::sort(pieces.begin(), pieces.end());
      for (std::size_t q = 0; q + 1 < pieces.size() && acc.visible() >= stop; ++q) {
        double pa = pieces[q], pb = pieces[q + 1];
        if (pb > pa) refine(p, pa, pb, medium(p, 0.5 * (pa + pb)), tolPerMm, 0, acc);
      }
    }
    // What early exit leaves out is at most T times the brightest source.
    if (acc.visible() < stop) acc.error += acc.visible() * brightestSource();
    const Slab& r = acc.slab;
    return {glm::dvec4(r.C + r.Tc * s_.background, 1 - r.T), acc.error};
  }

  // The continuous max (min) of f over the valid samples (CONTRACT §11): 16 samples per
  // cell piece, then golden-section search around the best one.
  PixelResult extremum(const Path& p, const std::vector<double>& cuts, bool max) const {
    double sign = max ? 1 : -1, best = -kInf, bestT = cuts.front();
    auto signedValue = [&](double t) {
      glm::dvec3 x = p.at(t);
      return field_.valid(x) ? sign * field_.value(x) : -kInf;
    };
    for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
      double a = cuts[k], b = cuts[k + 1];
      for (int q = 0; q <= 16; ++q) {
        double t = a + (b - a) * q / 16, v = signedValue(t);
        if (v > best) best = v, bestT = t;
      }
    }
    if (best == -kInf) return miss();  // no valid sample on the ray
    double coarse = best, h = (cuts.back() - cuts.front()) / 16;
    for (std::size_t k = 0; k + 1 < cuts.size(); ++k)
      h = std::min(h, std::max(cuts[k + 1] - cuts[k], 1e-12));
    double lo = std::max(cuts.front(), bestT - h), hi = std::min(cuts.back(), bestT + h);
    const double g = (std::sqrt(5.0) - 1) / 2;
    for (int it = 0; it < 80; ++it) {
      double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
      if (signedValue(x1) > signedValue(x2))
        hi = x2;
      else
        lo = x1;
    }
    best = std::max(best, signedValue(0.5 * (lo + hi)));
    glm::dvec4 pixel = mapThroughTf(sign * best);
    glm::dvec4 rough = mapThroughTf(sign * coarse);
    double error = 0;
    for (int c = 0; c < 4; ++c) error = std::max(error, std::abs(pixel[c] - rough[c]));
    return {pixel, error};
  }

  // The length-weighted mean of f over the valid length (CONTRACT §11: a cell piece is
  // valid as its midpoint is): Simpson's rule per cell piece, refined until two
  // refinements agree.
  PixelResult average(const Path& p, const std::vector<double>& cuts) const {
    double integral = 0, coarseIntegral = 0, length = 0;
    for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
      double a = cuts[k], b = cuts[k + 1];
      if (b <= a || !field_.valid(p.at(0.5 * (a + b)))) continue;
      length += b - a;
      auto simpson = [&](int n) {
        double h = (b - a) / n, sum = field_.value(p.at(a)) + field_.value(p.at(b));
        for (int q = 1; q < n; ++q) sum += field_.value(p.at(a + q * h)) * (q % 2 ? 4 : 2);
        return sum * h / 3;
      };
      coarseIntegral += simpson(2);
      integral += simpson(8);  // a cubic per cell: Simpson is exact for it
    }
    if (!(length > 0)) return miss();
    glm::dvec4 pixel = mapThroughTf(integral / length),
               rough = mapThroughTf(coarseIntegral / length);
    double error = 0;
    for (int c = 0; c < 4; ++c) error = std::max(error, std::abs(pixel[c] - rough[c]));
    return {pixel, error};
  }

  // The first crossing of f = iso between two valid samples (CONTRACT §11): 16 samples per
  // cell piece for a sign change, then bisection to machine precision.
  PixelResult isosurface(const Path& p, const std::vector<double>& cuts) const {
    double iso = *s_.iso;
    double tPrev = cuts.front(), dPrev = field_.value(p.at(tPrev)) - iso;
    bool validPrev = field_.valid(p.at(tPrev));
    for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
      double a = cuts[k], b = cuts[k + 1];
      for (int q = 1; q <= 16; ++q) {
        double t = a + (b - a) * q / 16, d = field_.value(p.at(t)) - iso;
        bool valid = field_.valid(p.at(t));
        if (valid && validPrev && (dPrev == 0 || (dPrev < 0) != (d < 0) || d == 0)) {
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
        validPrev = valid;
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
  std::vector<Light> lights_;  // single scattering's, the headlight resolved
  bool tinted_;                // absorption-only with a TF that is not grey
  double minDistance2_;        // a point light's r^2 is at least the smallest spacing squared
  std::vector<double> controlValues_;  // where the TF has kinks or steps
  ReferenceLayers layers_;             // the volumes after the first (core/reference_layers.hpp)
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
