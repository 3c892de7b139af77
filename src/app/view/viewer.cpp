// The viewer's main loop, in the manner of Dear ImGui's example apps: poll events, draw
// the panels, render the volume when what it shows changed, blit it, swap.
#include "app/view/viewer.hpp"

// glad before GLFW, and GLFW without its own GL header.
#include "gl/objects.hpp"
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include <chrono>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <map>
#include <memory>

#include "app/view/camera_control.hpp"
#include "app/view/panels.hpp"
#include "app/view/recent_files.hpp"
#include "app/view/tf_edit.hpp"
#include "core/error.hpp"
#include "core/file_write.hpp"
#include "core/tf_formats.hpp"
#include "gl/objects.hpp"
#include "gl/window.hpp"
#include "io/image_io.hpp"
#include "render/accuracy_search.hpp"
#include "render/raycaster.hpp"

namespace volray::view {

namespace {

constexpr float kPanelWidth = 390;  // the settings panel, right
constexpr float kTfHeight = 240;    // the TF editor, under the view
constexpr int kThumbnailSize = 56;

enum class Drag { none, rotate, pan, zoom, windowLevel };

class Viewer {
 public:
  Viewer(const ViewOptions& options, std::unique_ptr<Volume> volume,
         std::chrono::steady_clock::time_point start)
      : options_(options),
        start_(start),
        window_(options.width, options.height, windowTitle(options.scene.volume)),
        raycaster_(window_),
        settings_(options.scenePath, options.screenshotPath) {
    // Ours first: ImGui's GLFW backend chains to the callbacks installed before it.
    glfwSetWindowUserPointer(window_.handle(), this);
    glfwSetKeyCallback(window_.handle(), [](GLFWwindow* w, int key, int, int action, int mods) {
      self(w)->onKey(key, action, mods);
    });
    glfwSetCharCallback(window_.handle(), [](GLFWwindow* w, unsigned c) { self(w)->onChar(c); });
    glfwSetDropCallback(window_.handle(), [](GLFWwindow* w, int n, const char** paths) {
      for (int i = 0; i < n; ++i) self(w)->drops_.emplace_back(paths[i]);
    });
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;  // the layout is fixed; nothing to remember
    ImGui::StyleColorsDark();
    ImGui_ImplGlfw_InitForOpenGL(window_.handle(), true);
    ImGui_ImplOpenGL3_Init("#version 450");
    setVolume(std::move(volume), options.scene);
    listPresets();
    std::string problem;
    recent_ = RecentFiles::load(recentFile_, &problem);
    if (!problem.empty()) report(problem, true);
    remember(options.inputPath.empty() ? options.scene.volume : options.inputPath);
  }

  ~Viewer() {
    thumbnails_.clear();
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
  }

  void run() {
    bool first = true;
    while (!glfwWindowShouldClose(window_.handle())) {
      glfwWaitEventsTimeout(waitSeconds());
      auto turnStart = std::chrono::steady_clock::now();
      bool rendered = false;
      openDropped();
      ImGui_ImplOpenGL3_NewFrame();
      ImGui_ImplGlfw_NewFrame();
      ImGui::NewFrame();
      int fbWidth = 0, fbHeight = 0;
      glfwGetFramebufferSize(window_.handle(), &fbWidth, &fbHeight);
      viewWidth_ = std::max(fbWidth - int(kPanelWidth), 16);
      viewHeight_ = std::max(fbHeight - int(kTfHeight), 16);
      handleViewMouse();
      drawPanels(fbWidth, fbHeight);
      ImGui::Render();
      rendered = renderVolume();
      renderThumbnail();
      glBindFramebuffer(GL_FRAMEBUFFER, 0);
      glViewport(0, 0, fbWidth, fbHeight);
      glClearColor(0.1f, 0.1f, 0.12f, 1.0f);
      glClear(GL_COLOR_BUFFER_BIT);
      glm::ivec2 size = displaySize_;
      // The view's top-left corner is the window's; GL counts rows from the bottom.
      if (display_)
        glBlitNamedFramebuffer(display_.id(), 0, 0, 0, size.x, size.y, 0, fbHeight - viewHeight_,
                               viewWidth_, fbHeight, GL_COLOR_BUFFER_BIT,
                               info_.fullQuality ? GL_NEAREST : GL_LINEAR);
      ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
      glfwSwapBuffers(window_.handle());
      // From the events to the frame on screen: tables, draw, panels and swap.
      double turnMs =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - turnStart)
              .count();
      if (rendered && !info_.fullQuality)
        model_->quality.adapt(info_.frameMs, turnMs - info_.frameMs);
      if (rendered && options_.logFrames) {
        std::printf(
            "volray view: frame %s %d x %d: draw %.1f ms, tables %.1f ms, on screen "
            "after %.1f ms\n",
            info_.fullQuality ? "full" : "interaction", info_.width, info_.height, info_.frameMs,
            tablesMs_, turnMs);
        std::fflush(stdout);
      }
      if (first) {
        first = false;
        std::printf(
            "volray view: view %d x %d at (0, 0) of a %d x %d window; first frame after "
            "%.0f ms\n",
            viewWidth_, viewHeight_, fbWidth, fbHeight, secondsSinceStart() * 1000);
        std::fflush(stdout);
      }
    }
  }

 private:
  static Viewer* self(GLFWwindow* w) { return static_cast<Viewer*>(glfwGetWindowUserPointer(w)); }
  static std::string windowTitle(const std::string& path) {
    return "volray: " + std::filesystem::path(path).filename().string();
  }
  double secondsSinceStart() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

  void setVolume(std::unique_ptr<Volume> volume, const Scene& scene) {
    auto model = std::make_unique<ViewerModel>(scene, *volume);
    model->quality.idleSeconds = options_.idleSeconds;
    model->quality.alwaysFull = options_.alwaysFull;
    if (model_) model->quality = model_->quality;
    raycaster_.upload(*volume, scene.render.textureFormat);
    volume_ = std::move(volume);
    model_ = std::move(model);
    // CT in Hounsfield units by the same test that picks the CT preset (core/transfer_function).
    bool ct = defaultPresetFor(volume_->minValue, volume_->maxValue) == "ct-bone";
    tf_.setVolume(volume_->histogram(256), ct ? "HU" : "");
    thumbnails_.clear();
    lastKey_.clear();
    glfwSetWindowTitle(window_.handle(), windowTitle(scene.volume).c_str());
  }

  double waitSeconds() const {
    if (!drops_.empty() || !thumbnailQueue_.empty() || ImGui::GetCurrentContext() == nullptr)
      return 0;
    double sinceInput = glfwGetTime() - lastInput_;
    if (!info_.fullQuality) return std::max(model_->quality.idleSeconds - sinceInput, 0.0) + 1e-3;
    // Right after an event ImGui needs a few frames to settle (hover, popups); then sleep,
    // with a bound.
    return glfwGetTime() - lastEvent_ < 0.5 ? 1.0 / 60 : 0.5;
  }

  void noteEvent() { lastEvent_ = glfwGetTime(); }

  // --- input -------------------------------------------------------------------------
  void onKey(int key, int action, int mods) {
    noteEvent();
    if (action != GLFW_PRESS && action != GLFW_REPEAT) return;
    if (ImGui::GetCurrentContext() && ImGui::GetIO().WantTextInput) return;
    bool ctrl = mods & GLFW_MOD_CONTROL, shift = mods & GLFW_MOD_SHIFT;
    try {
      if (ctrl && key == GLFW_KEY_Z) {
        shift ? model_->redo() : model_->undo();
      } else if (ctrl && key == GLFW_KEY_Y) {
        model_->redo();
      } else if (ctrl && key == GLFW_KEY_S) {
        saveScene(settings_.scenePath());
      } else if (ctrl && key == GLFW_KEY_Q) {
        glfwSetWindowShouldClose(window_.handle(), GLFW_TRUE);
      } else if (key == GLFW_KEY_ESCAPE) {
        if (showHelp_)
          showHelp_ = false;
        else
          glfwSetWindowShouldClose(window_.handle(), GLFW_TRUE);
      } else if (key == GLFW_KEY_F12) {
        screenshot(settings_.screenshotPath(), 0, 0);
      } else if (key == GLFW_KEY_DELETE) {
        tf_.removeSelected(*model_);
      } else if (!ctrl && key == GLFW_KEY_R) {
        model_->camera = model_->resetCamera();
      } else if (!ctrl && key >= GLFW_KEY_1 && key <= GLFW_KEY_6) {
        model_->camera = axisCamera(volume_->bounds(), AxisView(key - GLFW_KEY_1), model_->camera);
      }
    } catch (const std::exception& e) {
      report(e.what(), true);
    }
  }

  void onChar(unsigned c) {
    noteEvent();
    if (ImGui::GetCurrentContext() && ImGui::GetIO().WantTextInput) return;
    if (c == 'h' || c == '?') showHelp_ = !showHelp_;
  }

  void handleViewMouse() {
    ImGuiIO& io = ImGui::GetIO();
    if (io.MousePos.x != lastMouse_.x || io.MousePos.y != lastMouse_.y || io.MouseWheel != 0)
      noteEvent();
    ImVec2 delta(io.MousePos.x - lastMouse_.x, io.MousePos.y - lastMouse_.y);
    lastMouse_ = io.MousePos;
    bool inView = io.MousePos.x >= 0 && io.MousePos.y >= 0 && io.MousePos.x < viewWidth_ &&
                  io.MousePos.y < viewHeight_ && !io.WantCaptureMouse;
    Camera& camera = model_->camera;
    if (drag_ == Drag::none && inView) {
      if (ImGui::IsMouseClicked(ImGuiMouseButton_Left))
        drag_ = io.KeyCtrl ? Drag::windowLevel : io.KeyShift ? Drag::pan : Drag::rotate;
      else if (ImGui::IsMouseClicked(ImGuiMouseButton_Middle))
        drag_ = Drag::pan;
      else if (ImGui::IsMouseClicked(ImGuiMouseButton_Right))
        drag_ = Drag::zoom;
      if (drag_ == Drag::windowLevel) {
        model_->history.begin(model_->state);
        windowBase_ = model_->state.tf;
        dragTotal_ = ImVec2(0, 0);
      }
      if (io.MouseWheel != 0) {
        dolly(camera, dollyFactorForWheel(io.MouseWheel));
        lastInput_ = glfwGetTime();
      }
      if (drag_ != Drag::none) return;  // the press itself moves nothing
    }
    bool down = ImGui::IsMouseDown(ImGuiMouseButton_Left) ||
                ImGui::IsMouseDown(ImGuiMouseButton_Middle) ||
                ImGui::IsMouseDown(ImGuiMouseButton_Right);
    if (drag_ == Drag::none) return;
    if (!down) {
      if (drag_ == Drag::windowLevel) model_->history.end(model_->state);
      drag_ = Drag::none;
      return;
    }
    lastInput_ = glfwGetTime();
    switch (drag_) {
      case Drag::rotate:
        rotate(camera, delta.x, delta.y, viewHeight_);
        break;
      case Drag::pan:
        pan(camera, delta.x, delta.y, viewHeight_);
        break;
      case Drag::zoom:
        dolly(camera, std::pow(1.1, -delta.y / 10.0));
        break;
      case Drag::windowLevel: {
        // Slicer's: left-right moves the level, up-down the width (up narrows).
        dragTotal_.x += delta.x, dragTotal_.y += delta.y;
        Window from = windowOf(windowBase_);
        double unitsPerPixel = (model_->valueMax() - model_->valueMin()) / viewWidth_;
        Window to{from.level + dragTotal_.x * unitsPerPixel,
                  from.width * std::exp(dragTotal_.y * 0.01)};
        model_->state.tf = windowLevel(windowBase_, from, to);
        break;
      }
      case Drag::none:
        break;
    }
  }

  // --- panels ------------------------------------------------------------------------
  void drawPanels(int fbWidth, int fbHeight) {
    constexpr ImGuiWindowFlags fixed = ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize |
                                       ImGuiWindowFlags_NoCollapse |
                                       ImGuiWindowFlags_NoSavedSettings;
    ImGui::SetNextWindowPos(ImVec2(0, float(viewHeight_)));
    ImGui::SetNextWindowSize(ImVec2(float(viewWidth_), float(fbHeight - viewHeight_)));
    ImGui::Begin("Transfer function", nullptr, fixed);
    tf_.draw(*model_);
    ImGui::End();
    ImGui::SetNextWindowPos(ImVec2(float(viewWidth_), 0));
    ImGui::SetNextWindowSize(ImVec2(float(fbWidth - viewWidth_), float(fbHeight)));
    ImGui::Begin("volray   (h: help)", nullptr, fixed);
    settings_.draw(*model_, info_, actions());
    ImGui::End();
    if (ImGui::IsAnyItemActive() || tf_.dragging()) lastInput_ = glfwGetTime();
    if (showHelp_) {
      ImGui::SetNextWindowPos(ImVec2(viewWidth_ * 0.5f, viewHeight_ * 0.5f), ImGuiCond_Always,
                              ImVec2(0.5f, 0.5f));
      ImGui::Begin("Help (h, ?, Esc to close)", &showHelp_,
                   ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoMove);
      if (ImGui::BeginTable("keys", 2)) {
        for (const auto& [keys, what] : keyBindings()) {
          ImGui::TableNextColumn();
          ImGui::TextUnformatted(keys);
          ImGui::TableNextColumn();
          ImGui::TextUnformatted(what);
        }
        ImGui::EndTable();
      }
      ImGui::End();
    }
  }

  ViewerActions actions() {
    ViewerActions a;
    a.open = [this](const std::string& p) { guarded([&] { open(p); }); };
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
    a.saveTf = [this](const std::string& p) {
      guarded([&] {
        bool slicer = std::filesystem::path(p).extension() == ".vp";
        // A Slicer file carries the shading, as Slicer's presets do.
        writeTransferFunctionFile(p, model_->state.tf, slicer ? TfFormat::slicer : TfFormat::volray,
                                  &model_->state.render.shading);
        report("saved the TF to " + p, false);
      });
    };
    return a;
  }

  template <class F>
  void guarded(F&& f) {
    try {
      f();
    } catch (const std::exception& e) {
      report(e.what(), true);
    }
  }

  void report(const std::string& text, bool error) {
    settings_.setStatus(text, error);
    std::fprintf(error ? stderr : stdout, "volray view: %s\n", text.c_str());
    std::fflush(error ? stderr : stdout);
  }

  // --- actions -----------------------------------------------------------------------
  void open(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    if (ext == ".vp") return loadTf(path);
    if (ext == ".json") {
      Json json = Scene::readJson(path);
      if (!json.is_object() || !json.contains("volume")) return loadTf(path);
      Scene scene = Scene::load(path);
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

  static std::string userPresetFolder() {
    std::string folder = configFolder();
    return folder.empty() ? "" : (std::filesystem::path(folder) / "presets").string();
  }

  void listPresets() {
    presets_ = presetNames();
    for (const std::string& path : listUserPresets(userPresetFolder())) presets_.push_back(path);
  }

  void remember(const std::string& path) {
    recent_.add(path);
    try {
      recent_.save(recentFile_);
    } catch (const std::exception& e) {
      report(std::string("the recent-files list was not saved: ") + e.what(), true);
    }
  }

  void loadTf(const std::string& path) {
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

  void saveScene(const std::string& path) {
    std::string folder = std::filesystem::path(path).parent_path().string();
    Scene scene = model_->sceneForView(viewWidth_, viewHeight_, folder);
    writeTextFile(path, scene.toJson().dump(2) + "\n");
    report("saved the scene to " + path + " (" + std::to_string(viewWidth_) + " x " +
               std::to_string(viewHeight_) + ")",
           false);
  }

  void screenshot(const std::string& path, int width, int height) {
    if (width <= 0 || height <= 0) width = viewWidth_, height = viewHeight_;
    writeImage(path, raycaster_.render(model_->frame(width, height, true)));
    report("wrote " + path + " (" + std::to_string(width) + " x " + std::to_string(height) + ")",
           false);
  }

  void openDropped() {
    while (!drops_.empty()) {
      std::string path = drops_.front();
      drops_.pop_front();
      guarded([&] { open(path); });
    }
  }

  // --- rendering ---------------------------------------------------------------------
  // Draws the frame the model asks for when it differs from the last; true when it did.
  bool renderVolume() {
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
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
              .count();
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

  // The view's frame, copied out of the ray caster's framebuffer: thumbnails and
  // screenshots render there too, and must not show in the view.
  void keepForDisplay(glm::ivec2 size) {
    if (!display_ || displaySize_ != size) {
      display_ = {};
      displayColor_ = gl::createTexture(GL_TEXTURE_2D);
      glTextureStorage2D(displayColor_.id(), 1, GL_RGBA32F, size.x, size.y);
      display_ = gl::createFramebuffer();
      glNamedFramebufferTexture(display_.id(), GL_COLOR_ATTACHMENT0, displayColor_.id(), 0);
      displaySize_ = size;
    }
    glBlitNamedFramebuffer(raycaster_.targetFramebuffer(), display_.id(), 0, 0, size.x, size.y, 0,
                           0, size.x, size.y, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  }

  std::uintptr_t thumbnail(const std::string& name) {
    auto it = thumbnails_.find(name);
    if (it != thumbnails_.end()) return it->second.id();
    if (std::find(thumbnailQueue_.begin(), thumbnailQueue_.end(), name) == thumbnailQueue_.end())
      thumbnailQueue_.push_back(name);
    return 0;
  }

  // One preset thumbnail a loop turn, so the first frames do not wait for all of them.
  void renderThumbnail() {
    if (thumbnailQueue_.empty()) return;
    std::string name = thumbnailQueue_.front();
    thumbnailQueue_.pop_front();
    guarded([&] {
      RenderSettings settings = model_->state.render;
      settings.width = settings.height = kThumbnailSize;
      Frame frame =
          resolveFrame(settings, loadTransferFunction(name, model_->valueMin(), model_->valueMax()),
                       model_->resetCamera(), *volume_);
      Image image = raycaster_.render(frame);
      std::vector<unsigned char> rgba(image.pixels.size() * 4);
      for (std::size_t i = 0; i < image.pixels.size(); ++i)
        for (int c = 0; c < 4; ++c)
          rgba[4 * i + c] = static_cast<unsigned char>(
              std::lround(255 * std::clamp(c == 3 ? 1.0f : image.pixels[i][c], 0.0f, 1.0f)));
      gl::Texture texture = gl::createTexture(GL_TEXTURE_2D);
      glTextureStorage2D(texture.id(), 1, GL_RGBA8, image.width, image.height);
      glTextureSubImage2D(texture.id(), 0, 0, 0, image.width, image.height, GL_RGBA,
                          GL_UNSIGNED_BYTE, rgba.data());
      thumbnails_[name] = std::move(texture);
    });
  }

  ViewOptions options_;
  std::chrono::steady_clock::time_point start_;
  GlfwWindow window_;
  Raycaster raycaster_;
  std::unique_ptr<Volume> volume_;
  std::unique_ptr<ViewerModel> model_;
  TfEditorPanel tf_;
  SettingsPanel settings_;
  FrameInfo info_;
  gl::Framebuffer display_;  // the view's last frame (keepForDisplay)
  gl::Texture displayColor_;
  glm::ivec2 displaySize_{0};
  double tablesMs_ = 0;
  std::string lastKey_;
  std::map<std::string, gl::Texture> thumbnails_;
  std::deque<std::string> thumbnailQueue_;
  std::deque<std::string> drops_;
  std::string recentFile_ = RecentFiles::defaultFile();
  RecentFiles recent_;
  std::vector<std::string> presets_;  // built-in names, then user preset paths
  int viewWidth_ = 0, viewHeight_ = 0;
  Drag drag_ = Drag::none;
  TransferFunction windowBase_;
  ImVec2 dragTotal_{0, 0};
  ImVec2 lastMouse_{-1, -1};
  double lastInput_ = -1e9, lastEvent_ = 0;
  bool showHelp_ = false;
};

}  // namespace

void runViewer(const ViewOptions& options) {
  auto start = std::chrono::steady_clock::now();
  // The volume first: a file that cannot be read fails before a window opens.
  auto volume = std::make_unique<Volume>(loadVolume(options.scene.volume, options.volumeFlags));
  Viewer viewer(options, std::move(volume), start);
  viewer.run();
}

}  // namespace volray::view
