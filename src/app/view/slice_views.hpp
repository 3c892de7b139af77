// The viewer's layouts and slice views, apart from their drawing (plain C++, tested in
// tests/app/view): where each view sits in the window, each slice's grid through the shared
// crosshair (core/slice.hpp, CONTRACT §15), and what the wheel, a click and a drag do.
#pragma once

#include <array>
#include <optional>
#include <vector>

#include "core/slice.hpp"
#include "core/volume.hpp"

namespace volray::view {

enum class ViewKind { threeD, axial, coronal, sagittal };
SlicePlane planeOf(ViewKind kind);  // kind is not threeD

struct ViewRect {
  ViewKind kind = ViewKind::threeD;
  int x = 0, y = 0, width = 0, height = 0;  // window pixels, y down
  bool operator==(const ViewRect&) const = default;
  bool contains(double px, double py) const {
    return px >= x && py >= y && px < x + width && py < y + height;
  }
};

// The views of a layout in an area of this size (one pixel between views); `maximised`
// gives one view the whole area (a double-click).
std::vector<ViewRect> layoutViews(ViewLayout layout, std::optional<ViewKind> maximised, int width,
                                  int height);
// The layout after this one (the `l` key).
ViewLayout nextLayout(ViewLayout layout);

// The slices' state beside the scene's SliceViews: the crosshair, and per view its zoom
// and pan (not saved).
class SliceViewsModel {
 public:
  SliceViewsModel() = default;
  explicit SliceViewsModel(const Volume& volume, const SliceViews& settings);

  glm::dvec3 crosshair{0.0};
  struct Fit {
    double zoom = 1;
    glm::dvec2 pan{0.0};
  };
  std::array<Fit, 3> fits;  // by plane

  // The grid a slice view of this rectangle shows.
  SliceGrid grid(const Volume& volume, const SliceViews& settings, const ViewRect& rect) const;
  // The wheel or a key: the crosshair `steps` voxel steps along the plane's normal (a
  // step: the least distance that moves one voxel along an index axis), kept within the
  // volume's extent.
  void scroll(const Volume& volume, const SliceViews& settings, ViewKind kind, double steps);
  // A click or drag at window pixel (px, py) in `rect`: the crosshair moves in that plane
  // to the point under the pointer (the other slices follow).
  void moveCrosshair(const SliceGrid& grid, const ViewRect& rect, double px, double py);
  // Zoom about the view's centre; pan by a drag of (dx, dy) pixels.
  void zoom(ViewKind kind, double factor);
  void pan(const SliceGrid& grid, ViewKind kind, double dx, double dy);
};

// The world point under window pixel (px, py) of a slice view.
glm::dvec3 worldUnder(const SliceGrid& grid, const ViewRect& rect, double px, double py);

// A window/level dragged by (dx, dy) pixels from `from` (right: wider; up: higher level),
// `unitsPerPixel` of data a pixel.
WindowLevel windowLevelDragged(const WindowLevel& from, double dx, double dy, double unitsPerPixel);

}  // namespace volray::view
