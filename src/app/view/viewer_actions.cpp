// What the viewer's panels ask of it: opening files, presets, saving, screenshots, and
// rendering the view (with --max-error's search on full-quality frames).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "app/scene_flags.hpp"
#include "app/view/image_texture.hpp"
#include "app/view/viewer_app.hpp"
#include "core/error.hpp"
#include "core/file_write.hpp"
#include "core/paths.hpp"
#include "core/tf_formats.hpp"
#include "io/image_io.hpp"
#include "render/accuracy_search.hpp"

namespace volray::view {

ViewerActions Viewer::actions() {
  ViewerActions a;
  // Opened at the start of the next loop turn, as a dropped file is: opening replaces the
  // model the panel that asked is still drawing from.
  a.open = [this](const std::string& p) { pendingOpens_.push_back(p); };
  a.saveScene = [this](const std::string& p) { guarded([&] { saveScene(p); }); };
  a.screenshot = [this](const std::string& p, int w, int h) {
    guarded([&] { screenshot(p, w, h); });
  };
  a.applyPreset = [this](const std::string& key) {
    guarded([&] {
      std::optional<Shading> technique;  // a Slicer preset's shading comes with it
      model_->state.tf =
          loadTransferFunction(key, model_->valueMin(), model_->valueMax(), &technique);
      if (technique) model_->state.render.shading = *technique;
    });
  };
  a.savePreset = [this](const std::string& name) {
    guarded([&] {
      std::string path = saveUserPreset(userPresetFolder(), name, model_->state.tf);
      listPresets();
      report("saved the preset " + path, false);
    });
  };
  a.presets = &presets_;
  a.presetThumbnail = [this](const std::string& name) { return thumbnail(name); };
  a.recent = &recent_.paths();
  a.loadTf = [this](const std::string& p) { guarded([&] { loadTf(p); }); };
  a.saveTf = [this](const std::string& p, TfFormat format) {
    guarded([&] {
      // A .vp or .vp.json is a Slicer file whatever the menu says; it carries the shading,
      // as Slicer's presets do.
      format = tfFormatOfPath(p).value_or(format);
      writeTransferFunctionFile(p, model_->state.tf, format, &model_->state.render.shading);
      report("saved the TF to " + p, false);
    });
  };
  return a;
}

void Viewer::report(const std::string& text, bool error) {
  settings_.setStatus(text, error);
  std::fprintf(error ? stderr : stdout, "volray view: %s\n", text.c_str());
  std::fflush(error ? stderr : stdout);
}

void Viewer::open(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".vp") return loadTf(path);
  if (ext == ".json") {
    Json json = Scene::readJson(path);
    if (!json.is_object() || (!json.contains("volume") && !json.contains("volumes")))
      return loadTf(path);
    // Parsed from the JSON already read (Scene::load would read the file again).
    Scene scene = Scene::parse(json, path, std::filesystem::path(path).parent_path().string());
    setVolume(std::make_unique<Volume>(loadVolume(scene.volume, {})), scene);
  } else {
    Scene scene;
    scene.volume = path;
    scene.render = model_->state.render;
    setVolume(std::make_unique<Volume>(loadVolume(path, {})), scene);
  }
  remember(path);
  report("opened " + path, false);
}

std::string Viewer::userPresetFolder() {
  std::string folder = configFolder();
  return folder.empty() ? "" : (std::filesystem::path(folder) / "presets").string();
}

void Viewer::listPresets() {
  presets_ = presetNames();
  for (const std::string& path : listUserPresets(userPresetFolder())) presets_.push_back(path);
}

void Viewer::remember(const std::string& path) {
  recent_.add(path);
  try {
    recent_.save(recentFile_);
  } catch (const std::exception& e) {
    report(std::string("the recent-files list was not saved: ") + e.what(), true);
  }
}

void Viewer::loadTf(const std::string& path) {
  bool normalized = false;
  std::optional<Shading> technique;  // a Slicer preset's shading comes with it
  TransferFunction tf = readTransferFunctionFile(path, &normalized, &technique);
  if (normalized) tf = tf.rescaled(model_->valueMin(), model_->valueMax());
  model_->history.begin(model_->state);
  model_->state.tf = tf;
  if (technique) model_->state.render.shading = *technique;
  model_->history.end(model_->state);
  report("loaded the TF " + path, false);
}

void Viewer::saveScene(const std::string& path) {
  std::string folder = std::filesystem::path(path).parent_path().string();
  Scene scene = model_->sceneForView(viewWidth_, viewHeight_, folder);
  writeTextFile(path, scene.toJson().dump(2) + "\n");
  report("saved the scene to " + path + " (" + std::to_string(viewWidth_) + " x " +
             std::to_string(viewHeight_) + ")",
         false);
}

void Viewer::screenshot(const std::string& path, int width, int height) {
  if (width <= 0 || height <= 0) width = viewWidth_, height = viewHeight_;
  // With the scene's annotations, as `volray render` of the saved scene draws them.
  Frame frame = model_->frame(width, height, true);
  writeImage(path, annotated(raycaster_.render(frame), model_->scene(), frame, volume_->units,
                             volumeStem(model_->scene().volume), 0, path));
  report("wrote " + path + " (" + std::to_string(width) + " x " + std::to_string(height) + ")",
         false);
}

void Viewer::openPending() {
  while (!pendingOpens_.empty()) {
    std::string path = pendingOpens_.front();
    pendingOpens_.pop_front();
    guarded([&] { open(path); });
  }
}

bool Viewer::renderVolume() {
  bool full = model_->quality.full(glfwGetTime() - lastInput_);
  try {
    Frame frame = model_->frame(viewWidth_, viewHeight_, full);
    std::string key = frame.toJson().dump();
    if (key == lastKey_) return false;
    auto start = std::chrono::steady_clock::now();
    // --max-error: full-quality frames search the step and classification (the probes
    // render first; the view keeps its last frame until the chosen one is drawn).
    AccuracyChoice accuracy;
    if (full) frame = frameForMaxError(raycaster_, frame, *volume_, &accuracy);
    raycaster_.draw(frame);
    keepForDisplay(raycaster_.targetSize());
    double drawMs =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    lastKey_ = key;
    info_ = {raycaster_.lastFrameMs(), full, frame.width(), frame.height()};
    if (full && frame.settings().maxError) {
      info_.maxError = *frame.settings().maxError;
      info_.estimate = accuracy.estimate;
      info_.step = frame.step();
      info_.met = accuracy.met;
      info_.classification = toString(frame.settings().classification);
    }
    tablesMs_ = std::max(drawMs - info_.frameMs, 0.0);  // uniforms and tables rebuilt
    return true;
  } catch (const std::exception& e) {
    // A setting the renderer refuses (a step too small for software GL): say so, and
    // return to the last state that rendered.
    report(e.what(), true);
    if (!model_->undo()) model_->state = EditState{model_->state.tf, Scene{}.render};
    return false;
  }
}

void Viewer::keepForDisplay(glm::ivec2 size) {
  if (!display_ || displaySize_ != size) {
    display_ = {};
    displayColor_ = gl::createTexture(GL_TEXTURE_2D);
    glTextureStorage2D(displayColor_.id(), 1, GL_RGBA32F, size.x, size.y);
    display_ = gl::createFramebuffer();
    glNamedFramebufferTexture(display_.id(), GL_COLOR_ATTACHMENT0, displayColor_.id(), 0);
    displaySize_ = size;
  }
  glBlitNamedFramebuffer(raycaster_.targetFramebuffer(), display_.id(), 0, 0, size.x, size.y, 0, 0,
                         size.x, size.y, GL_COLOR_BUFFER_BIT, GL_NEAREST);
}

void Viewer::renderThumbnail() {
  if (thumbnailQueue_.empty()) return;
  std::string name = thumbnailQueue_.front();
  thumbnailQueue_.pop_front();
  guarded([&] {
    RenderSettings settings = model_->state.render;
    settings.width = settings.height = kThumbnailSize;
    Frame frame =
        resolveFrame(settings, loadTransferFunction(name, model_->valueMin(), model_->valueMax()),
                     model_->resetCamera(), *volume_);
    thumbnails_[name] = rgba8Texture(raycaster_.render(frame), true, false);
  });
}

std::uintptr_t Viewer::thumbnail(const std::string& name) {
  auto it = thumbnails_.find(name);
  if (it != thumbnails_.end()) return it->second.id();
  if (std::find(thumbnailQueue_.begin(), thumbnailQueue_.end(), name) == thumbnailQueue_.end())
    thumbnailQueue_.push_back(name);
  return 0;
}

}  // namespace volray::view
