// The viewer's slice views drawn (slice_views.hpp holds their model): each an ImGui window
// over its rectangle showing the resliced image (core/slice.hpp, CONTRACT §15) as a
// texture, the crosshair, the edges' letters, the position, a scale bar and the value under
// the pointer; the wheel, keys and drags edit the model.
#pragma once

#include <array>
#include <optional>
#include <utility>
#include <vector>

#include "app/view/slice_views.hpp"
#include "app/view/viewer_model.hpp"
#include "gl/objects.hpp"

namespace volray::view {

class SlicePanel {
 public:
  // The slice views among `views` at `origin` (window pixels): drawn, their input handled.
  // `logFrames`: each reslice's time on stdout (tools/bench/measure_viewer.py).
  void draw(ViewerModel& model, const std::vector<ViewRect>& views, bool logFrames);
  // Over the 3D view at `rect` seen by `camera`: each slice plane's outline through the
  // volume's extent (Slicer's colours: axial red, coronal green, sagittal yellow) and the
  // crosshair point, drawn over the image (not depth-tested).
  void drawPlanesIn3d(const ViewerModel& model, const ViewRect& rect);
  // Whether a slice view holds a drag or had the wheel this frame (the viewer's input time).
  bool active() const { return active_; }
  void reset() {
    views_ = {};
    defaultWindow_.reset();
  }

 private:
  struct Drawn {
    gl::Texture texture;
    SliceGrid grid;
    WindowLevel windowLevel;
    bool tfColors = false;
    TransferFunction tf;
    std::vector<LayerState> layers;
    bool valid = false;
  };
  void update(Drawn& d, const ViewerModel& model, const SliceGrid& grid, const WindowLevel& wl,
              bool logFrames);
  void input(ViewerModel& model, const ViewRect& rect, const SliceGrid& grid, bool hovered);
  void overlay(const ViewerModel& model, const ViewRect& rect, const SliceGrid& grid, bool hovered);
  WindowLevel windowLevel(const ViewerModel& model);

  std::array<Drawn, 3> views_;  // by plane
  std::optional<WindowLevel> defaultWindow_;
  std::optional<ViewKind> dragging_;
  int dragButton_ = -1;
  std::optional<CropEdge> cropEdge_;  // the crop box's face a left-drag moves
  WindowLevel dragFrom_;
  double dragX_ = 0, dragY_ = 0;
  bool active_ = false;
};

}  // namespace volray::view
