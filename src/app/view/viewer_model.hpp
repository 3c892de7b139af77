// What the viewer edits, apart from its drawing (plain C++, tested in tests/app/view):
// the scene's TF and render settings with an undo history, the camera, the quality of
// the next frame, and the scene file that reproduces the view. The viewer edits the same
// Scene a scene file holds, and every frame goes through the same resolveFrame as
// `volray render` (core/frame.hpp), so saving the scene and rendering it gives the
// viewer's full-quality image.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "app/view/slice_views.hpp"
#include "core/camera.hpp"
#include "core/frame.hpp"
#include "core/scene.hpp"
#include "core/volume.hpp"

namespace volray::view {

// A volume after the first as the viewer edits it (CONTRACT §12): shown or not, its
// opacity factor, and for a label map each label's colour, opacity and visibility.
struct LayerState {
  FrameLayer layer;  // resolved at full visibility and opacity 1; labels: the edited entries
  bool visible = true;
  double opacity = 1;
  bool operator==(const LayerState& o) const {
    return layer == o.layer && visible == o.visible && opacity == o.opacity;
  }
};

// The undoable part of the view: a TF, the render settings and the volumes after the first.
struct EditState {
  TransferFunction tf;
  RenderSettings render;
  std::vector<LayerState> layers;
  bool operator==(const EditState& o) const;
};

// Snapshots before each edit. An edit that spans many frames (a drag, a slider) is one
// entry: begin() at its start, end() when it is let go; an edit that changed nothing
// leaves no entry. Bounded: the oldest entries go first.
class EditHistory {
 public:
  explicit EditHistory(std::size_t limit = 256) : limit_(limit) {}
  // `before`: the state the edit starts from (ignored while an edit is under way).
  void begin(const EditState& before);
  void end(const EditState& current);
  bool editing() const { return editing_; }
  // The state to return to, or false when there is none; `current` goes to the other stack.
  bool undo(EditState& current);
  bool redo(EditState& current);
  std::size_t undoCount() const { return undo_.size(); }
  std::size_t redoCount() const { return redo_.size(); }

 private:
  std::size_t limit_;
  bool editing_ = false;
  EditState before_;
  std::vector<EditState> undo_, redo_;
};

// Interaction frames while the user drags, full quality after an idle delay (the scene's
// render.interaction, CONTRACT §6, sets all four at the start). The interaction frame
// (core interactionFrame) has the step times its factor and its pixel count scaled so
// that the frame is on screen about `targetMs` after the input (the scale adapts to the
// last interaction frames' times: the ray casting goes with the pixel count, the rest,
// drawing the panels and presenting, does not; targetMs 0 keeps the scale).
struct QualityPolicy {
  double idleSeconds = 0.2;
  bool alwaysFull = false;
  double targetMs = 45;
  double scale = 0.5;  // of the view's width and height, in [1/8, 1]

  bool full(double secondsSinceInput) const {
    return alwaysFull || secondsSinceInput >= idleSeconds;
  }
  // drawMs: the ray casting; otherMs: the rest of the turn from the input to the screen.
  void adapt(double drawMs, double otherMs = 0);
};

class ViewerModel {
 public:
  // The scene's TF is resolved against the volume and kept inline from here on; the
  // camera is resolved against the volume's box.
  ViewerModel(Scene scene, const Volume& volume);

  EditState state;
  Camera camera;
  EditHistory history;
  QualityPolicy quality;
  // The layout and slice views (the scene's "slices", saved with it) and the crosshair.
  SliceViews slices;
  SliceViewsModel sliceState;

  const Scene& scene() const { return scene_; }
  const Volume& volume() const { return *volume_; }
  // The scene's volumes after the first (CONTRACT §12), `layers[k]` resolved from
  // scene().layers[k] at full visibility and opacity 1 (core resolveLayers): they become
  // state.layers with the scene's visibility and opacity.
  void setLayers(std::vector<FrameLayer> layers);
  // The label under a view pixel (the first visible label of a label map along its ray,
  // CONTRACT §12): "NAME (VALUE)", or empty where the ray meets none.
  std::string labelAt(int width, int height, double x, double y) const;
  double valueMin() const { return volume_->minValue; }
  double valueMax() const { return volume_->maxValue; }
  // The camera of the scene as loaded (the `r` key).
  Camera resetCamera() const;

  // The frame for a view of this size: full quality is the scene's own settings.
  Frame frame(int width, int height, bool fullQuality) const;
  // The scene file that reproduces the view at this size: the inline TF, the camera,
  // the settings and the volume path as seen from `sceneFolder` (relative when possible).
  Scene sceneForView(int width, int height, const std::string& sceneFolder) const;

  bool undo() { return history.undo(state); }
  bool redo() { return history.redo(state); }

 private:
  Scene scene_;
  const Volume* volume_;
};

}  // namespace volray::view
