// The viewer's main loop, in the manner of Dear ImGui's example apps: poll events, draw
// the panels, render the volume when what it shows changed, blit it, swap.
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "app/view/camera_control.hpp"
#include "app/view/tf_edit.hpp"
#include "app/view/viewer_app.hpp"
#include "core/error.hpp"

namespace volray::view {

Viewer::Viewer(const ViewOptions& options, std::unique_ptr<Volume> volume,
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
  // The pointer's transitions go through input_ (input_replay.hpp: ImGui 1.86 samples them
  // once per frame); ImGui's backend chains its button callback to this one.
  glfwSetCursorPosCallback(window_.handle(), [](GLFWwindow* w, double x, double y) {
    self(w)->input_.moved(float(x), float(y));
  });
  glfwSetMouseButtonCallback(window_.handle(), [](GLFWwindow* w, int button, int action, int) {
    self(w)->noteEvent();
    if (button == GLFW_MOUSE_BUTTON_LEFT && action == GLFW_PRESS) self(w)->notePress();
    self(w)->input_.changed(InputReplay::Kind::button, button, action == GLFW_PRESS);
  });
  double x = 0, y = 0;
  glfwGetCursorPos(window_.handle(), &x, &y);
  input_.moved(float(x), float(y));
  glfwSetDropCallback(window_.handle(), [](GLFWwindow* w, int n, const char** paths) {
    for (int i = 0; i < n; ++i) self(w)->pendingOpens_.emplace_back(paths[i]);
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

Viewer::~Viewer() {
  thumbnails_.clear();
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
}

void Viewer::run() {
  bool first = true;
  while (!glfwWindowShouldClose(window_.handle())) {
    glfwWaitEventsTimeout(waitSeconds());
    auto turnStart = std::chrono::steady_clock::now();
    bool rendered = false;
    openPending();
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    replayInput();
    ImGui::NewFrame();
    int fbWidth = 0, fbHeight = 0;
    glfwGetFramebufferSize(window_.handle(), &fbWidth, &fbHeight);
    placeViews(std::max(fbWidth - int(kPanelWidth), 16), std::max(fbHeight - int(kTfHeight), 16));
    if (has3d_) handleViewMouse();
    drawPanels(fbWidth, fbHeight);
    ImGui::Render();
    rendered = has3d_ && renderVolume();
    renderThumbnail();
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glViewport(0, 0, fbWidth, fbHeight);
    glClearColor(0.1f, 0.1f, 0.12f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    glm::ivec2 size = displaySize_;
    // The view's top-left corner is the window's; GL counts rows from the bottom.
    if (display_ && has3d_)
      glBlitNamedFramebuffer(display_.id(), 0, 0, 0, size.x, size.y, viewX_,
                             fbHeight - viewY_ - viewHeight_, viewX_ + viewWidth_,
                             fbHeight - viewY_, GL_COLOR_BUFFER_BIT,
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
          "volray view: view %d x %d at (%d, %d) of a %d x %d window; first frame after "
          "%.0f ms\n",
          viewWidth_, viewHeight_, viewX_, viewY_, fbWidth, fbHeight, secondsSinceStart() * 1000);
      std::fflush(stdout);
    }
  }
}

std::string Viewer::windowTitle(const std::string& path) {
  return "volray: " + std::filesystem::path(path).filename().string();
}

double Viewer::secondsSinceStart() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void Viewer::setVolume(std::unique_ptr<Volume> volume, const Scene& scene) {
  auto model = std::make_unique<ViewerModel>(scene, *volume);
  // Every layer resolved shown and at opacity 1: the model holds both as edits.
  model->setLayers(resolveLayersAtFullOpacity(scene, loadLayers(scene)));
  model->quality.alwaysFull = options_.alwaysFull;
  if (model_) model->quality = model_->quality;
  raycaster_.upload(*volume, scene.render.textureFormat);
  printWarnings(scene.volume, raycaster_.uploadWarnings());  // as loadVolume's warnings
  volume_ = std::move(volume);
  model_ = std::move(model);
  // CT in Hounsfield units by the same test that picks the CT preset (core/transfer_function).
  bool ct = defaultPresetFor(volume_->minValue, volume_->maxValue) == "ct-bone";
  tf_.setVolume(volume_->histogram(256), ct ? "HU" : "");
  slices_.reset();
  thumbnails_.clear();
  lastKey_.clear();
  glfwSetWindowTitle(window_.handle(), windowTitle(scene.volume).c_str());
}

void Viewer::placeViews(int width, int height) {
  areaWidth_ = width, areaHeight_ = height;
  if (doubleClick_) {  // over a view: maximise it, or restore the layout
    for (const ViewRect& r : views_)
      if (r.contains(doubleClick_->x, doubleClick_->y) &&
          (maximised_ || layoutViews(model_->slices.layout, {}, width, height).size() > 1))
        toggleMaximised(r.kind);
    doubleClick_.reset();
  }
  std::vector<ViewRect> views = layoutViews(model_->slices.layout, maximised_, width, height);
  if (views != views_) {  // where each view is, for a person and for tests/view
    std::string text;
    for (const ViewRect& r : views)
      text += (text.empty() ? "" : ", ") +
              std::string(r.kind == ViewKind::threeD ? "3d" : toString(planeOf(r.kind))) + " " +
              std::to_string(r.width) + " x " + std::to_string(r.height) + " at (" +
              std::to_string(r.x) + ", " + std::to_string(r.y) + ")";
    std::printf("volray view: views %s\n", text.c_str());
    std::fflush(stdout);
  }
  views_ = std::move(views);
  has3d_ = false;
  for (const ViewRect& r : views_)
    if (r.kind == ViewKind::threeD)
      has3d_ = true, viewX_ = r.x, viewY_ = r.y, viewWidth_ = r.width, viewHeight_ = r.height;
  // Without a 3D view, screenshots and saved scenes keep the whole area's size.
  if (!has3d_) viewX_ = viewY_ = 0, viewWidth_ = width, viewHeight_ = height;
}

void Viewer::notePress() {
  // Timed by the events, not by frames: ImGui's double-click (frame times) misses one that
  // arrives behind a slow frame.
  double x = 0, y = 0, t = glfwGetTime();
  glfwGetCursorPos(window_.handle(), &x, &y);
  if (t - lastPress_ < 0.4 && std::abs(x - lastPressAt_.x) + std::abs(y - lastPressAt_.y) < 5) {
    doubleClick_ = ImVec2(float(x), float(y));
    lastPress_ = -1;
    return;
  }
  lastPress_ = t, lastPressAt_ = ImVec2(float(x), float(y));
}

void Viewer::toggleMaximised(ViewKind kind) {
  maximised_ = maximised_ ? std::nullopt : std::optional<ViewKind>(kind);
  std::printf("volray view: %s the %s view\n", maximised_ ? "maximised" : "restored",
              kind == ViewKind::threeD ? "3D" : toString(planeOf(kind)));
  std::fflush(stdout);
}

void Viewer::setLayout(ViewLayout layout) {
  model_->slices.layout = layout;
  maximised_.reset();
  std::printf("volray view: layout %s\n", toString(layout));
  std::fflush(stdout);
}

double Viewer::waitSeconds() const {
  if (!pendingOpens_.empty() || !thumbnailQueue_.empty() || input_.pending() ||
      ImGui::GetCurrentContext() == nullptr)
    return 0;
  double sinceInput = glfwGetTime() - lastInput_;
  if (!info_.fullQuality) return std::max(model_->quality.idleSeconds - sinceInput, 0.0) + 1e-3;
  // Right after an event ImGui needs a few frames to settle (hover, popups); then sleep,
  // with a bound.
  return glfwGetTime() - lastEvent_ < 0.5 ? 1.0 / 60 : 0.5;
}

void Viewer::replayInput() {
  auto frame = input_.nextFrame();
  if (!frame) return;
  ImGuiIO& io = ImGui::GetIO();
  io.MousePos = ImVec2(frame->x, frame->y);
  for (auto [button, down] : frame->buttons)
    if (button >= 0 && button < IM_ARRAYSIZE(io.MouseDown)) io.MouseDown[button] = down;
  for (auto [key, down] : frame->keys)
    if (key >= 0 && key < IM_ARRAYSIZE(io.KeysDown)) io.KeysDown[key] = down;
  if (frame->keys.empty()) return;
  // The modifiers as ImGui's GLFW backend derives them, from the replayed keys.
  auto either = [&](int a, int b) { return io.KeysDown[a] || io.KeysDown[b]; };
  io.KeyCtrl = either(GLFW_KEY_LEFT_CONTROL, GLFW_KEY_RIGHT_CONTROL);
  io.KeyShift = either(GLFW_KEY_LEFT_SHIFT, GLFW_KEY_RIGHT_SHIFT);
  io.KeyAlt = either(GLFW_KEY_LEFT_ALT, GLFW_KEY_RIGHT_ALT);
  io.KeySuper = either(GLFW_KEY_LEFT_SUPER, GLFW_KEY_RIGHT_SUPER);
}

void Viewer::onKey(int key, int action, int mods) {
  noteEvent();
  if (action != GLFW_REPEAT) input_.changed(InputReplay::Kind::key, key, action == GLFW_PRESS);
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
    } else if (!ctrl && key == GLFW_KEY_L) {
      setLayout(nextLayout(model_->slices.layout));
    } else if (!ctrl && key == GLFW_KEY_R) {
      model_->camera = model_->resetCamera();
    } else if (!ctrl && key >= GLFW_KEY_1 && key <= GLFW_KEY_6) {
      model_->camera = axisCamera(volume_->bounds(), AxisView(key - GLFW_KEY_1), model_->camera);
    }
  } catch (const std::exception& e) {
    report(e.what(), true);
  }
}

void Viewer::onChar(unsigned c) {
  noteEvent();
  if (ImGui::GetCurrentContext() && ImGui::GetIO().WantTextInput) return;
  if (c == 'h' || c == '?') showHelp_ = !showHelp_;
}

void Viewer::handleViewMouse() {
  ImGuiIO& io = ImGui::GetIO();
  if (io.MousePos.x != lastMouse_.x || io.MousePos.y != lastMouse_.y || io.MouseWheel != 0)
    noteEvent();
  ImVec2 delta(io.MousePos.x - lastMouse_.x, io.MousePos.y - lastMouse_.y);
  lastMouse_ = io.MousePos;
  bool inView = io.MousePos.x >= viewX_ && io.MousePos.y >= viewY_ &&
                io.MousePos.x < viewX_ + viewWidth_ && io.MousePos.y < viewY_ + viewHeight_ &&
                !io.WantCaptureMouse;

  Camera& camera = model_->camera;
  if (drag_ == Drag::none && inView) {
    if (ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
      drag_ = io.KeyCtrl ? Drag::windowLevel : io.KeyShift ? Drag::pan : Drag::rotate;
      pressedAt_ = io.MousePos;
    } else if (ImGui::IsMouseClicked(ImGuiMouseButton_Middle))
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
    // A click that did not move picks the label under the pointer (CONTRACT §12).
    if (drag_ == Drag::rotate && !model_->state.layers.empty() &&
        std::abs(io.MousePos.x - pressedAt_.x) + std::abs(io.MousePos.y - pressedAt_.y) < 3) {
      picked_ =
          model_->labelAt(viewWidth_, viewHeight_, pressedAt_.x - viewX_, pressedAt_.y - viewY_);
      if (!picked_.empty()) std::printf("volray view: picked %s\n", picked_.c_str());
      std::fflush(stdout);
    }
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
      // tf_edit.hpp, windowDragged: right widens the window, up raises the level.
      dragTotal_.x += delta.x, dragTotal_.y += delta.y;
      Window from = windowOf(windowBase_);
      double unitsPerPixel = (model_->valueMax() - model_->valueMin()) / viewHeight_;
      Window to = windowDragged(from, dragTotal_.x, dragTotal_.y, unitsPerPixel);
      model_->state.tf = windowLevel(windowBase_, from, to);
      break;
    }
    case Drag::none:
      break;
  }
}

void Viewer::drawPanels(int fbWidth, int fbHeight) {
  constexpr ImGuiWindowFlags fixed = ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize |
                                     ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoSavedSettings;
  slices_.draw(*model_, views_, options_.logFrames);
  if (has3d_ && views_.size() > 1 && model_->slices.planesIn3d)
    slices_.drawPlanesIn3d(*model_, {ViewKind::threeD, viewX_, viewY_, viewWidth_, viewHeight_});
  // Slice input keeps the loop turning, but is not the 3D view's input: that view keeps
  // its full-quality frame (an interaction frame would follow every wheel notch).
  if (slices_.active()) noteEvent();
  ImGui::SetNextWindowPos(ImVec2(0, float(areaHeight_)));
  ImGui::SetNextWindowSize(ImVec2(float(areaWidth_), float(fbHeight - areaHeight_)));
  ImGui::Begin("Transfer function", nullptr, fixed);
  tf_.draw(*model_);
  ImGui::End();
  // With several volumes the right column's lower part is the volumes panel.
  float volumesHeight =
      model_->state.layers.empty() ? 0.0f : std::min(kVolumesHeight, 0.5f * fbHeight);
  ImGui::SetNextWindowPos(ImVec2(float(areaWidth_), 0));
  ImGui::SetNextWindowSize(ImVec2(float(fbWidth - areaWidth_), float(fbHeight) - volumesHeight));
  ImGui::Begin("volray   (h: help)", nullptr, fixed);
  settings_.draw(*model_, info_, actions());
  ImGui::End();
  if (volumesHeight > 0) {
    ImGui::SetNextWindowPos(ImVec2(float(areaWidth_), float(fbHeight) - volumesHeight));
    ImGui::SetNextWindowSize(ImVec2(float(fbWidth - areaWidth_), volumesHeight));
    ImGui::Begin("volumes", nullptr, fixed);
    volumes_.draw(*model_, picked_);
    ImGui::End();
  }
  if (ImGui::IsAnyItemActive() || tf_.dragging()) lastInput_ = glfwGetTime();
  if (showHelp_) {
    ImGui::SetNextWindowPos(ImVec2(areaWidth_ * 0.5f, areaHeight_ * 0.5f), ImGuiCond_Always,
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

void runViewer(const ViewOptions& options) {
  auto start = std::chrono::steady_clock::now();
  // The volume first: a file that cannot be read fails before a window opens.
  auto volume = std::make_unique<Volume>(loadVolume(options.scene.volume, options.volumeFlags));
  Viewer viewer(options, std::move(volume), start);
  viewer.run();
}

}  // namespace volray::view
