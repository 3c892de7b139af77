#include "core/reference_layers.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace volray {

namespace {

// The ray o + t d in a volume's index space (t in world mm).
void indexLine(const Volume& v, const Ray& ray, glm::dvec3& o, glm::dvec3& d) {
  o = v.indexFromWorld(ray.origin);
  d = (glm::transpose(v.direction) * ray.direction) / v.spacing;
}

}  // namespace

ReferenceLayers::ReferenceLayers(const Frame& frame, const RenderSettings& s,
                                 const glm::dvec3& light)
    : shaded_(s.shading.model != ShadingModel::none) {
  for (const FrameLayer& l : frame.layers()) {
    const Volume& v = *l.volume;
    double range = l.isLabels ? 1.0 : double(v.maxValue) - v.minValue;
    layers_.push_back({&l, Field(v, Interpolation::linear),
                       SurfaceShader{s, light, 1e-6 * range / v.smallestSpacing()},
                       l.tf.controlValues()});
  }
}

void ReferenceLayers::tint(glm::dvec3& color, const glm::dvec3& world) const {
  for (const Sampler& l : layers_) {
    if (!l.layer->isLabels || l.layer->mode != LabelMode::tint) continue;
    const Volume& v = *l.layer->volume;
    LabelSample s = labelAt(v, v.indexFromWorld(world), l.layer->interpolation);
    const LabelEntry* e = l.layer->labels.find(s.label);
    if (e && e->visible && s.label != 0) color = e->color;
  }
}

Medium ReferenceLayers::mixed(const Medium& first, const glm::dvec3& world,
                              const glm::dvec3& towardEye) const {
  glm::dvec3 weighted(0.0), opaqueColor(0.0);
  int opaque = 0;
  double extinction = 0;
  auto add = [&](const Medium& m) {
    if (std::isinf(m.extinction)) {
      opaqueColor += m.color;
      ++opaque;
    } else {
      weighted += m.color * m.extinction;
      extinction += m.extinction;
    }
  };
  add(first);
  for (const Sampler& l : layers_) {
    const FrameLayer& layer = *l.layer;
    if (layer.isLabels && layer.mode == LabelMode::tint) continue;
    const Volume& v = *layer.volume;
    glm::dvec3 x = v.indexFromWorld(world);
    if (!insideVoxelBox(v, x)) continue;
    Medium m{glm::dvec3(0.0), 0.0};
    glm::dvec3 g(0.0);
    if (layer.isLabels) {
      LabelSample s = labelAt(v, x, layer.interpolation);
      const LabelEntry* e = layer.labels.find(s.label);
      if (!e) continue;
      m = {e->color, layer.extinction(*e)};
      g = v.direction * (s.gradient / v.spacing);
    } else {
      if (!l.field.valid(x)) continue;  // CONTRACT §11: an invalid sample is no medium
      double value = l.field.value(x);
      m = {layer.tf.colorAt(value), layer.tf.extinctionAt(value)};
      if (shaded_ && m.extinction > 0) g = l.field.gradient(x);
    }
    if (!(m.extinction > 0)) continue;
    if (shaded_) m.color = l.shader.shade(m.color, g, towardEye);
    add(m);
  }
  if (opaque) return {opaqueColor / double(opaque), std::numeric_limits<double>::infinity()};
  if (!(extinction > 0)) return {first.color, 0.0};
  return {weighted / extinction, extinction};
}

void ReferenceLayers::addCellFaces(const Ray& ray, double t0, double t1,
                                   std::vector<double>& cuts) const {
  for (const Sampler& l : layers_) {
    glm::dvec3 o, d;
    indexLine(*l.layer->volume, ray, o, d);
    bool nearest = l.layer->isLabels && l.layer->interpolation == LabelInterpolation::nearest;
    double half = nearest ? 0.5 : 0.0;
    for (int a = 0; a < 3; ++a) {
      if (d[a] == 0) continue;
      double xa = o[a] + t0 * d[a], xb = o[a] + t1 * d[a];
      for (double q = std::ceil(std::min(xa, xb) - half) + half; q < std::max(xa, xb); q += 1)
        cuts.push_back((q - o[a]) / d[a]);
    }
  }
  std::sort(cuts.begin(), cuts.end());
}

void ReferenceLayers::addLabelChanges(const Sampler& l, const glm::dvec3& o, const glm::dvec3& d,
                                      double a, double b, std::vector<double>& out) const {
  const FrameLayer& layer = *l.layer;
  auto labelOf = [&](double t) {
    return labelAt(*layer.volume, o + t * d, layer.interpolation).label;
  };
  int previous = labelOf(a);
  for (int q = 1; q <= 8; ++q) {
    double lo = a + (b - a) * (q - 1) / 8, hi = a + (b - a) * q / 8;
    int label = labelOf(hi);
    if (label == previous) continue;
    for (int it = 0; it < 60 && hi - lo > 1e-12 * (1 + std::abs(hi)); ++it) {
      double mid = 0.5 * (lo + hi);
      (labelOf(mid) == previous ? lo : hi) = mid;
    }
    out.push_back(0.5 * (lo + hi));
    previous = label;
  }
}

void ReferenceLayers::addCuts(const Ray& ray, double t0, double t1,
                              std::vector<double>& cuts) const {
  if (layers_.empty()) return;
  addCellFaces(ray, t0, t1, cuts);
  std::vector<double> inner;
  for (const Sampler& l : layers_) {
    glm::dvec3 o, d;
    indexLine(*l.layer->volume, ray, o, d);
    for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
      double a = cuts[k], b = cuts[k + 1];
      if (!(b > a)) continue;
      if (l.layer->isLabels)
        addLabelChanges(l, o, d, a, b, inner);
      else
        l.field.crossings(o, d, a, b, l.controlValues, inner);
    }
  }
  cuts.insert(cuts.end(), inner.begin(), inner.end());
  std::sort(cuts.begin(), cuts.end());
}

}  // namespace volray
