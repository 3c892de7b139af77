#include "app/view/viewer_model.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace volray::view {

bool EditState::operator==(const EditState& o) const {
  // RenderSettings has optionals of glm vectors; its scene JSON is its identity.
  return tf == o.tf && renderSettingsJson(render) == renderSettingsJson(o.render);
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
}

Camera ViewerModel::resetCamera() const {
  return scene_.camera.resolve(volume_->bounds());
}

Frame ViewerModel::frame(int width, int height, bool fullQuality) const {
  RenderSettings settings = state.render;
  settings.width = std::max(width, 1);
  settings.height = std::max(height, 1);
  Frame full = resolveFrame(settings, state.tf, camera, *volume_);
  full.setLayers(layers_);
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
  std::error_code ec;
  fs::path folder = fs::absolute(sceneFolder.empty() ? "." : sceneFolder, ec);
  auto relativeTo = [&](const std::string& path) {
    std::error_code e;
    fs::path absolute = fs::absolute(path, e);
    fs::path relative = fs::relative(absolute, folder, e);
    return (e || relative.empty()) ? absolute.string() : relative.string();
  };
  s.volume = relativeTo(scene_.volume);
  for (SceneLayer& l : s.layers) {
    l.volume = relativeTo(l.volume);
    if (l.labels && !l.labels->table.empty()) l.labels->table = relativeTo(l.labels->table);
  }
  return s;
}

}  // namespace volray::view
