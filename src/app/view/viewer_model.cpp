#include "app/view/viewer_model.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace volray::view {

bool EditState::operator==(const EditState& o) const {
  // RenderSettings has optionals of glm vectors; its scene JSON is its identity.
  return tf == o.tf && renderSettingsJson(render) == renderSettingsJson(o.render) &&
         layers == o.layers;
}

void EditHistory::begin(const EditState& current) {
  if (editing_) return;
  editing_ = true;
  before_ = current;
}

void EditHistory::end(const EditState& current) {
  if (!editing_) return;
  editing_ = false;
  if (before_ == current) return;
  undo_.push_back(std::move(before_));
  if (undo_.size() > limit_) undo_.erase(undo_.begin());
  redo_.clear();
}

namespace {

// Undo and redo are one move: the newest state of `from` becomes current, and current goes
// onto `to`.
bool step(std::vector<EditState>& from, std::vector<EditState>& to, EditState& current) {
  if (from.empty()) return false;
  to.push_back(std::move(current));
  current = std::move(from.back());
  from.pop_back();
  return true;
}

}  // namespace

bool EditHistory::undo(EditState& current) {
  end(current);
  return step(undo_, redo_, current);
}

bool EditHistory::redo(EditState& current) {
  end(current);
  return step(redo_, undo_, current);
}

void QualityPolicy::adapt(double drawMs, double otherMs) {
  if (!(drawMs > 0) || !(targetMs > 0)) return;  // target 0: the scale stays
  // Ray casting time goes with the pixel count, the square of the scale; what the rest
  // takes is left to it, but at least a quarter of the target. Damped by halves.
  double budget = std::max(targetMs - std::max(otherMs, 0.0), 0.25 * targetMs);
  double ideal = scale * std::sqrt(budget / drawMs);
  scale = std::clamp(0.5 * (scale + ideal), 0.125, 1.0);
}

ViewerModel::ViewerModel(Scene scene, const Volume& volume)
    : scene_(std::move(scene)), volume_(&volume) {
  std::optional<Shading> technique;
  state.tf = scene_.resolveTransferFunction(volume.minValue, volume.maxValue, &technique);
  state.render = scene_.renderWith(technique);
  quality.scale = state.render.interaction.scale;
  quality.targetMs = state.render.interaction.targetMs;
  quality.idleSeconds = state.render.interaction.idleSeconds;
  camera = resetCamera();
  slices = scene_.slices;
  sliceState = SliceViewsModel(volume, slices);
}

void ViewerModel::setLayers(std::vector<FrameLayer> layers) {
  state.layers.clear();
  for (std::size_t k = 0; k < layers.size(); ++k) {
    LayerState l{std::move(layers[k])};
    if (k < scene_.layers.size()) {
      l.visible = scene_.layers[k].visible;
      l.opacity = scene_.layers[k].opacity;
    }
    state.layers.push_back(std::move(l));
  }
}

std::string ViewerModel::labelAt(int width, int height, double x, double y) const {
  Ray ray = camera.rayThroughPixel(int(x), int(y), std::max(width, 1), std::max(height, 1));
  for (const LayerState& l : state.layers) {
    if (!l.visible || !l.layer.isLabels) continue;
    const Volume& v = *l.layer.volume;
    // March at half the label map's smallest spacing through its box's reach.
    double step = 0.5 * v.smallestSpacing();
    Box box = v.bounds();
    double far = glm::length(ray.origin - box.centre()) + glm::length(box.size());
    for (double t = 0; t <= far; t += step) {
      LabelSample s = volray::labelAt(v, v.indexFromWorld(ray.origin + t * ray.direction),
                                      l.layer.interpolation);
      const LabelEntry* e = s.label != 0 ? l.layer.labels.find(s.label) : nullptr;
      if (e && e->visible) return e->name + " (" + std::to_string(e->value) + ")";
    }
  }
  return "";
}

Camera ViewerModel::resetCamera() const {
  return scene_.camera.resolve(volume_->bounds());
}

Frame ViewerModel::frame(int width, int height, bool fullQuality) const {
  RenderSettings settings = state.render;
  settings.width = std::max(width, 1);
  settings.height = std::max(height, 1);
  Frame full = resolveFrame(settings, state.tf, camera, *volume_);
  std::vector<FrameLayer> shown;
  for (const LayerState& l : state.layers) {
    if (!l.visible || l.opacity <= 0) continue;
    FrameLayer f = l.layer;
    // The opacity factor scales the extinction (CONTRACT §12), as core resolveLayers does.
    (f.isLabels ? f.unitDistance : f.tf.unitDistance) /= l.opacity;
    shown.push_back(std::move(f));
  }
  full.setLayers(std::move(shown));
  return fullQuality ? full : interactionFrame(full, quality.scale, *volume_);
}

Scene ViewerModel::sceneForView(int width, int height, const std::string& sceneFolder) const {
  namespace fs = std::filesystem;
  Scene s = scene_;
  s.transferFunctionName.reset();
  s.transferFunction = state.tf;
  s.transferFunctionNormalized = false;
  s.render = state.render;
  // The panel's idle delay and target are the policy's; its adapted scale is not a setting.
  s.render.interaction.idleSeconds = quality.idleSeconds;
  s.render.interaction.targetMs = quality.targetMs;
  s.render.width = width;
  s.render.height = height;
  s.camera = specOf(camera);
  s.slices = slices;
  if (slices.layout != ViewLayout::threeD || slices.crosshair)
    s.slices.crosshair = sliceState.crosshair;
  std::error_code ec;
  fs::path folder = fs::absolute(sceneFolder.empty() ? "." : sceneFolder, ec);
  auto relativeTo = [&](const std::string& path) {
    std::error_code e;
    fs::path absolute = fs::absolute(path, e);
    fs::path relative = fs::relative(absolute, folder, e);
    return (e || relative.empty()) ? absolute.string() : relative.string();
  };
  s.volume = relativeTo(scene_.volume);
  for (std::size_t k = 0; k < s.layers.size(); ++k) {
    SceneLayer& l = s.layers[k];
    l.volume = relativeTo(l.volume);
    if (l.labels && !l.labels->table.empty()) l.labels->table = relativeTo(l.labels->table);
    if (k >= state.layers.size()) continue;
    const LayerState& edited = state.layers[k];
    l.visible = edited.visible;
    l.opacity = edited.opacity;
    if (!l.labels) continue;
    // The labels as edited: which are drawn, and each one's colour and opacity.
    l.labels->visible = std::vector<int>();
    l.labels->opacity.reset();
    l.labels->entries.clear();
    for (const LabelEntry& e : edited.layer.labels.entries) {
      if (e.visible) l.labels->visible->push_back(e.value);
      l.labels->entries.push_back({e.value, e.color, e.opacity});
    }
  }
  return s;
}

}  // namespace volray::view
