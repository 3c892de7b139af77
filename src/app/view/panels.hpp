// The viewer's Dear ImGui panels: the transfer-function editor and the settings panel.
// They draw and edit a ViewerModel; what needs the window or the GPU (opening a file,
// saving, a screenshot, preset thumbnails) they ask of the viewer through ViewerActions.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "app/view/viewer_model.hpp"
#include "core/tf_formats.hpp"
#include "core/volume.hpp"

namespace volray::view {

struct ViewerActions {
  std::function<void(const std::string&)> open;                  // a volume, scene or TF file
  std::function<void(const std::string&)> saveScene;             // the scene file of the view
  std::function<void(const std::string&, int, int)> screenshot;  // PNG at W x H (0: view)
  // A preset: a built-in's name or a user preset's path (core's loadTransferFunction).
  std::function<void(const std::string&)> applyPreset;
  std::function<void(const std::string&)> savePreset;  // the TF as a user preset NAME
  const std::vector<std::string>* presets = nullptr;   // built-ins, then the user's
  std::function<std::uintptr_t(const std::string&)> presetThumbnail;  // GL texture, 0: none
  std::function<void(const std::string&)> loadTf;                     // TF files
  std::function<void(const std::string&, TfFormat)> saveTf;
  const std::vector<std::string>* recent = nullptr;  // recent volumes and scenes, newest first
};

// What the panels show of the last frame.
struct FrameInfo {
  double frameMs = 0;
  bool fullQuality = true;
  int width = 0, height = 0;
  // With --max-error: the target, what was chosen and its estimated RMSE (target 0: none).
  double maxError = 0, estimate = 0, step = 0;
  bool met = false;
  std::string classification;
};

class TfEditorPanel {
 public:
  // The volume's histogram (counts per bin over its value range) and its value unit
  // ("HU" for CT, else empty).
  void setVolume(Histogram histogram, std::string unit) {
    histogram_ = std::move(histogram);
    unit_ = std::move(unit);
  }
  // Draws the editor filling the current window; edits go through model.history.
  void draw(ViewerModel& model);
  // Whether a drag on the curve is under way (interaction quality while it lasts).
  bool dragging() const { return dragOpacity_ >= 0 || dragColor_ >= 0 || windowDrag_; }
  // Removes the selected point (the Delete key).
  void removeSelected(ViewerModel& model);

 private:
  void drawCurve(ViewerModel& model);
  void editCurve(ViewerModel& model, bool hovered, int hover, double mouseX, double mouseA,
                 double unitsPerPixel);
  void drawColorBar(ViewerModel& model);

  Histogram histogram_;
  std::string unit_;
  bool logScale_ = true;
  int selectedOpacity_ = -1, selectedColor_ = -1;
  int dragOpacity_ = -1, dragColor_ = -1;
  bool windowDrag_ = false;
  TransferFunction windowBase_;
  float opacityFactor_ = 1.0f;
  TransferFunction factorBase_;
  double axisLo_ = 0, axisHi_ = 1;  // the editor's data range
};

class SettingsPanel {
 public:
  SettingsPanel(std::string scenePath, std::string screenshotPath)
      : scenePath_(std::move(scenePath)), screenshotPath_(std::move(screenshotPath)) {}
  void draw(ViewerModel& model, const FrameInfo& info, const ViewerActions& actions);
  void setStatus(std::string text, bool error) { status_ = std::move(text), error_ = error; }
  const std::string& scenePath() const { return scenePath_; }
  const std::string& screenshotPath() const { return screenshotPath_; }

 private:
  void drawStatus(const FrameInfo& info);
  void drawFiles(const ViewerModel& model, const ViewerActions& actions);
  void drawPresets(ViewerModel& model, const ViewerActions& actions);

  std::string openPath_, scenePath_, screenshotPath_, tfPath_ = "tf.json", presetName_;
  int shotSize_[2] = {3840, 2160};
  TfFormat tfFormat_ = TfFormat::volray;
  std::string status_;
  bool error_ = false;
};

// The volumes panel's layout: row r's top at kVolumesTop + r kVolumesRow (window
// coordinates, the title bar included); tests/view/viewer_x11_test.py clicks by them.
constexpr float kVolumesTop = 30;
constexpr float kVolumesRow = 24;

class VolumesPanel {
 public:
  // The scene's volumes after the first and the selected label map's labels; `picked`:
  // the label last clicked in the view.
  void draw(ViewerModel& model, const std::string& picked);

 private:
  // Row r on of the volumes' rows; returns the next row.
  int drawVolumes(ViewerModel& model, int r);
  // The selected label map's filter, show/hide all and table, from row r on.
  void drawLabels(ViewerModel& model, std::vector<LabelEntry>& entries, int r);
  int selected_ = -1;  // the label map whose table is shown
  std::string filter_;
};

// Records the edit a widget just made in model.history: call right after the widget with
// the state from before it and whether it changed anything. A drag or slider is one entry
// (from its activation to its release); a one-shot widget (combo, checkbox) one each.
void trackEdit(ViewerModel& model, const EditState& before, bool changed);

// Runs a widget (a callable returning whether it changed something) and records its edit.
template <class Widget>
void edited(ViewerModel& model, Widget&& widget) {
  EditState before = model.state;
  bool changed = widget();
  trackEdit(model, before, changed);
}

// The bindings, one line each, for the help overlay (and the README).
const std::vector<std::pair<const char*, const char*>>& keyBindings();

}  // namespace volray::view
