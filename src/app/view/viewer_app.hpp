// The viewer's window and main loop (viewer.cpp: the loop, input and panels) and what
// the panels ask of it (viewer_actions.cpp: files, presets, rendering the view). Internal
// to app/view: runViewer (viewer.hpp) is the way in.
#pragma once

// glad before GLFW, and GLFW without its own GL header.
#include "gl/objects.hpp"
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>

#include <chrono>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/view/input_replay.hpp"
#include "app/view/panels.hpp"
#include "app/view/recent_files.hpp"
#include "app/view/slice_panel.hpp"
#include "app/view/viewer.hpp"
#include "app/view/viewer_model.hpp"
#include "gl/window.hpp"
#include "render/raycaster.hpp"

namespace volray::view {

constexpr float kPanelWidth = 390;     // the settings panel, right
constexpr float kTfHeight = 240;       // the TF editor, under the view
constexpr float kVolumesHeight = 330;  // the volumes panel, under the settings (several volumes)
constexpr int kThumbnailSize = 56;

enum class Drag { none, rotate, pan, zoom, windowLevel };

class Viewer {
 public:
  Viewer(const ViewOptions& options, std::unique_ptr<Volume> volume,
         std::chrono::steady_clock::time_point start);
  ~Viewer();
  void run();

 private:
  static Viewer* self(GLFWwindow* w) { return static_cast<Viewer*>(glfwGetWindowUserPointer(w)); }
  static std::string windowTitle(const std::string& path);
  double secondsSinceStart() const;
  void setVolume(std::unique_ptr<Volume> volume, const Scene& scene);
  double waitSeconds() const;
  // The layout's views in the area left of the panels and above the TF editor; the 3D
  // view's rectangle becomes viewX_, viewY_, viewWidth_, viewHeight_.
  void placeViews(int width, int height);
  void toggleMaximised(ViewKind kind);
  // A left press (GLFW's callback): two within 0.4 s at one place are a double-click.
  void notePress();
  void setLayout(ViewLayout layout);
  void noteEvent() { lastEvent_ = glfwGetTime(); }

  // --- input -------------------------------------------------------------------------
  void onKey(int key, int action, int mods);
  void onChar(unsigned c);
  void handleViewMouse();
  // This frame's pointer and keys from input_, over what ImGui's backend sampled.
  void replayInput();

  // --- panels ------------------------------------------------------------------------
  void drawPanels(int fbWidth, int fbHeight);
  ViewerActions actions();

  template <class F>
  void guarded(F&& f) {
    try {
      f();
    } catch (const std::exception& e) {
      report(e.what(), true);
    }
  }

  void report(const std::string& text, bool error);

  // --- actions -----------------------------------------------------------------------
  void open(const std::string& path);
  static std::string userPresetFolder();
  void listPresets();
  void remember(const std::string& path);
  void loadTf(const std::string& path);
  void saveScene(const std::string& path);
  void screenshot(const std::string& path, int width, int height);
  // Opens what was dropped on the window or asked for by the panels, between frames.
  void openPending();

  // --- rendering ---------------------------------------------------------------------
  // Draws the frame the model asks for when it differs from the last; true when it did.
  bool renderVolume();

  // The view's frame, copied out of the ray caster's framebuffer: thumbnails and
  // screenshots render there too, and must not show in the view.
  void keepForDisplay(glm::ivec2 size);
  std::uintptr_t thumbnail(const std::string& name);

  // One preset thumbnail a loop turn, so the first frames do not wait for all of them.
  void renderThumbnail();
  ViewOptions options_;
  std::chrono::steady_clock::time_point start_;
  GlfwWindow window_;
  Raycaster raycaster_;
  std::unique_ptr<Volume> volume_;
  std::unique_ptr<ViewerModel> model_;
  TfEditorPanel tf_;
  SettingsPanel settings_;
  VolumesPanel volumes_;
  std::string picked_;  // the label last clicked in the view (CONTRACT §12)
  ImVec2 pressedAt_{0, 0};
  FrameInfo info_;
  gl::Framebuffer display_;  // the view's last frame (keepForDisplay)
  gl::Texture displayColor_;
  glm::ivec2 displaySize_{0};
  double tablesMs_ = 0;
  std::string lastKey_;
  std::map<std::string, gl::Texture> thumbnails_;
  std::deque<std::string> thumbnailQueue_;
  std::deque<std::string> pendingOpens_;  // files to open before the next frame
  std::string recentFile_ = RecentFiles::defaultFile();
  RecentFiles recent_;
  std::vector<std::string> presets_;  // built-in names, then user preset paths
  int viewX_ = 0, viewY_ = 0, viewWidth_ = 0, viewHeight_ = 0;  // the 3D view
  int areaWidth_ = 0, areaHeight_ = 0;                          // all the views
  std::vector<ViewRect> views_;
  std::optional<ViewKind> maximised_;
  bool has3d_ = true;
  double lastPress_ = -1;
  ImVec2 lastPressAt_{0, 0};
  std::optional<ImVec2> doubleClick_;
  SlicePanel slices_;
  Drag drag_ = Drag::none;
  TransferFunction windowBase_;
  ImVec2 dragTotal_{0, 0};
  InputReplay input_;
  ImVec2 lastMouse_{-1, -1};
  double lastInput_ = -1e9, lastEvent_ = 0;
  bool showHelp_ = false;
};

}  // namespace volray::view
