// The viewer's layouts and slice views, apart from their drawing (plain C++, tested in
// tests/app/view): where each view sits in the window, each slice's grid through the shared
// crosshair (core/slice.hpp, CONTRACT §15), and what the wheel, a click and a drag do.
#pragma once

#include <array>
#include <optional>
#include <vector>

#include "core/settings.hpp"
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

// The crop box (world mm, axis-aligned) where a slice cuts it: its rectangle in the grid's
// pixel coordinates (centres at integers), [lo, hi] per axis; none when the slice misses
// it or its plane is not a world plane (`volume` alignment of an oblique volume).
std::optional<std::array<glm::dvec2, 2>> cropSection(const SliceGrid& grid, const CropBox& crop);
// The crop box's face under a pointer at grid pixel `at`, within `tolerance` pixels of the
// section's edge: the world axis and which end.
struct CropEdge {
  int axis = 0;
  bool high = false;
};
std::optional<CropEdge> cropEdgeNear(const SliceGrid& grid, const CropBox& crop, glm::dvec2 at,
                                     double tolerance);
// That face moved to the pointer, kept within the volume's box and a voxel from the other.
void dragCropEdge(CropBox& crop, CropEdge edge, const SliceGrid& grid, glm::dvec2 at,
                  const Volume& volume);
// Two grid points on the line where the clip plane cuts the slice, none when it is
// parallel to it.
std::optional<std::array<glm::dvec2, 2>> clipLine(const SliceGrid& grid, const ClipPlane& plane);

// A window/level dragged by (dx, dy) pixels from `from` (right: wider; up: higher level),
// `unitsPerPixel` of data a pixel.
WindowLevel windowLevelDragged(const WindowLevel& from, double dx, double dy, double unitsPerPixel);

}  // namespace volray::view
