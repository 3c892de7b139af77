#include "core/layers.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/bricks.hpp"
#include "core/error.hpp"

namespace volray {

double FrameLayer::extinction(const LabelEntry& e) const {
  if (!e.visible || e.opacity <= 0) return 0;
  if (e.opacity >= 1) return std::numeric_limits<double>::infinity();
  return -std::log1p(-e.opacity) / unitDistance;
}

bool insideVoxelBox(const Volume& v, const glm::dvec3& x) {
  for (int a = 0; a < 3; ++a)
    if (!(x[a] >= 0 && x[a] <= v.dims[a] - 1)) return false;
  return true;
}

// A non-finite voxel holds no label: a category of its own after every label, never drawn.
int voxelLabel(const Volume& v, int i, int j, int k) {
  i = std::clamp(i, 0, v.dims.x - 1), j = std::clamp(j, 0, v.dims.y - 1),
  k = std::clamp(k, 0, v.dims.z - 1);
  return v.finiteAt(i, j, k) ? int(v.at(i, j, k)) : kNoLabel;
}

LabelSample labelAt(const Volume& v, const glm::dvec3& x, LabelInterpolation interpolation) {
  LabelSample s;
  if (!insideVoxelBox(v, x)) return s;
  auto at = [&](int i, int j, int k) { return voxelLabel(v, i, j, k); };
  glm::dvec3 b = glm::floor(x), f = x - b;
  int i = int(b.x), j = int(b.y), k = int(b.z);
  int labels[8];
  double weights[8];
  glm::dvec3 dWeights[8];  // d weight / d x, per axis
  for (int c = 0; c < 8; ++c) {
    int di = c & 1, dj = (c >> 1) & 1, dk = (c >> 2) & 1;
    glm::dvec3 w1(di ? f.x : 1 - f.x, dj ? f.y : 1 - f.y, dk ? f.z : 1 - f.z);
    glm::dvec3 dw(di ? 1 : -1, dj ? 1 : -1, dk ? 1 : -1);
    labels[c] = at(i + di, j + dj, k + dk);
    weights[c] = w1.x * w1.y * w1.z;
    dWeights[c] = {dw.x * w1.y * w1.z, w1.x * dw.y * w1.z, w1.x * w1.y * dw.z};
  }
  if (interpolation == LabelInterpolation::nearest) {
    s.label =
        at(int(std::floor(x.x + 0.5)), int(std::floor(x.y + 0.5)), int(std::floor(x.z + 0.5)));
  } else {
    double best = -1;
    for (int c = 0; c < 8; ++c) {
      double sum = 0;
      for (int d = 0; d < 8; ++d)
        if (labels[d] == labels[c]) sum += weights[d];
      if (sum > best || (sum == best && labels[c] < s.label)) best = sum, s.label = labels[c];
    }
  }
  for (int c = 0; c < 8; ++c)
    if (labels[c] == s.label) {
      s.indicator += weights[c];
      s.gradient += dWeights[c];
    }
  return s;
}

std::vector<std::uint8_t> layerOccupancy(const FrameLayer& layer, const glm::dmat4& indexFromWorld,
                                         int edge, glm::ivec3 count, double margin) {
  std::size_t bricks = std::size_t(count.x) * count.y * count.z;
  std::vector<std::uint8_t> occupied(bricks, 0);
  if (layer.isLabels && layer.mode == LabelMode::tint) return occupied;
  const Volume& v = *layer.volume;
  // The first volume's index of the layer's voxel (i, j, k): corner + i ci + j cj + k ck.
  glm::dmat3 linear = glm::dmat3(indexFromWorld) * v.direction *
                      glm::dmat3(glm::dvec3(v.spacing.x, 0, 0), glm::dvec3(0, v.spacing.y, 0),
                                 glm::dvec3(0, 0, v.spacing.z));
  glm::dvec3 corner = glm::dvec3(indexFromWorld * glm::dvec4(v.origin, 1.0));
  // The box of layer index points within one voxel, in the first volume's index space.
  glm::dvec3 reach = glm::abs(linear[0]) + glm::abs(linear[1]) + glm::abs(linear[2]);
  std::vector<glm::vec2> range(layer.isLabels ? 0 : bricks, glm::vec2(INFINITY, -INFINITY));
  std::vector<double> extinction;  // label maps: per entry, found by value
  for (int k = 0; k < v.dims.z; ++k)
    for (int j = 0; j < v.dims.y; ++j)
      for (int i = 0; i < v.dims.x; ++i) {
        float value = v.at(i, j, k);
        if (layer.isLabels) {
          const LabelEntry* e = layer.labels.find(int(value));
          if (!e || !(layer.extinction(*e) > 0)) continue;
        }
        glm::dvec3 centre = corner + linear * glm::dvec3(i, j, k);
        glm::ivec3 lo = glm::clamp(glm::ivec3(glm::floor((centre - reach) / double(edge))),
                                   glm::ivec3(0), count - 1);
        glm::ivec3 hi = glm::clamp(glm::ivec3(glm::floor((centre + reach) / double(edge))),
                                   glm::ivec3(0), count - 1);
        if (glm::any(glm::lessThan(centre + reach, glm::dvec3(0.0))) ||
            glm::any(glm::greaterThan(centre - reach, glm::dvec3(count * edge))))
          continue;  // beyond the first volume's grid: never sampled
        for (int z = lo.z; z <= hi.z; ++z)
          for (int y = lo.y; y <= hi.y; ++y)
            for (int x = lo.x; x <= hi.x; ++x) {
              std::size_t b = (std::size_t(z) * count.y + y) * count.x + x;
              if (layer.isLabels) {
                occupied[b] = 1;
              } else {
                range[b].x = std::min(range[b].x, value);
                range[b].y = std::max(range[b].y, value);
              }
            }
      }
  if (!layer.isLabels)
    for (std::size_t b = 0; b < bricks; ++b)
      occupied[b] = range[b].x <= range[b].y &&
                    maxOpacity(layer.tf, range[b].x - margin, range[b].y + margin) > 0;
  return occupied;
}

namespace {

FrameLayer labelLayer(const SceneLayer& l, const std::shared_ptr<const Volume>& volume,
                      const std::string& where) {
  FrameLayer f;
  f.isLabels = true;
  f.mode = l.labels->mode;
  f.interpolation = l.labels->interpolation;
  // The opacity factor scales the extinction: the same as dividing the unit distance.
  f.unitDistance = l.labels->unitDistance / l.opacity;
  std::vector<int> present;
  for (const auto& [value, count] : labelCounts(*volume, l.volume)) present.push_back(value);
  // Without a table, the one the file carries (a .seg.nrrd's, a NIfTI's Caret extension).
  LabelTable table = l.labels->table.empty()
                         ? labelTableOf(l.volume, *volume)
                         : readLabelTable(l.labels->table, std::max(0, volume->componentShown));
  f.labels = table.covering(present);
  if (const auto& visible = l.labels->visible) {
    for (LabelEntry& e : f.labels.entries)
      e.visible = std::binary_search(visible->begin(), visible->end(), e.value);
    for (int v : *visible)
      if (!std::binary_search(present.begin(), present.end(), v))
        throw Error(where + "/labels/visible",
                    "label " + std::to_string(v) + " is not in " + l.volume +
                        " (its labels: " + std::to_string(present.size()) + " values from " +
                        std::to_string(present.front()) + " to " + std::to_string(present.back()) +
                        "; volray info --labels lists them)");
  }
  if (l.labels->opacity)
    for (LabelEntry& e : f.labels.entries) e.opacity = *l.labels->opacity;
  for (const LabelSpec::Entry& x : l.labels->entries) {
    auto it = std::find_if(f.labels.entries.begin(), f.labels.entries.end(),
                           [&](const LabelEntry& e) { return e.value == x.value; });
    if (it == f.labels.entries.end())
      continue;  // a label the volume does not hold: no voxel shows it
    if (x.color) it->color = *x.color;
    if (x.opacity) it->opacity = *x.opacity;
  }
  return f;
}

}  // namespace

std::vector<FrameLayer> resolveLayersAtFullOpacity(
    const Scene& scene, const std::vector<std::shared_ptr<const Volume>>& volumes) {
  Scene full = scene;
  for (SceneLayer& l : full.layers) l.visible = true, l.opacity = 1;
  return resolveLayers(full, volumes);
}

std::vector<FrameLayer> resolveLayers(const Scene& scene,
                                      const std::vector<std::shared_ptr<const Volume>>& volumes) {
  if (volumes.size() != scene.layers.size())
    throw Error("volumes", "the scene has " + std::to_string(scene.layers.size()) +
                               " volumes after the first; " + std::to_string(volumes.size()) +
                               " were loaded");
  std::vector<FrameLayer> layers;
  for (std::size_t k = 0; k < volumes.size(); ++k) {
    const SceneLayer& l = scene.layers[k];
    if (!l.visible || l.opacity == 0) continue;  // computes only what is seen
    const Volume& v = *volumes[k];
    std::string where = "/volumes/" + std::to_string(k + 1);
    FrameLayer f;
    if (l.labels) {
      f = labelLayer(l, volumes[k], where);
    } else {
      if (l.transferFunction)
        f.tf = l.transferFunctionNormalized ? l.transferFunction->rescaled(v.minValue, v.maxValue)
                                            : *l.transferFunction;
      else
        f.tf = loadTransferFunction(
            l.transferFunctionName.value_or(defaultPresetFor(v.minValue, v.maxValue)), v.minValue,
            v.maxValue);
      f.tf.unitDistance /= l.opacity;
    }
    f.volume = volumes[k];
    f.source = l.volume;
    layers.push_back(std::move(f));
  }
  return layers;
}

}  // namespace volray
