#include "app/view/slice_views.hpp"

#include <algorithm>
#include <cmath>

namespace volray::view {

SlicePlane planeOf(ViewKind kind) {
  return kind == ViewKind::coronal    ? SlicePlane::coronal
         : kind == ViewKind::sagittal ? SlicePlane::sagittal
                                      : SlicePlane::axial;
}

std::vector<ViewRect> layoutViews(ViewLayout layout, std::optional<ViewKind> maximised, int width,
                                  int height) {
  constexpr int gap = 2;
  if (maximised) return {{*maximised, 0, 0, width, height}};
  int halfW = (width - gap) / 2, halfH = (height - gap) / 2;
  switch (layout) {
    case ViewLayout::threeD:
      break;
    case ViewLayout::fourUp:  // 3D Slicer's Four-Up: axial | 3D over coronal | sagittal
      return {{ViewKind::axial, 0, 0, halfW, halfH},
              {ViewKind::threeD, halfW + gap, 0, width - halfW - gap, halfH},
              {ViewKind::coronal, 0, halfH + gap, halfW, height - halfH - gap},
              {ViewKind::sagittal, halfW + gap, halfH + gap, width - halfW - gap,
               height - halfH - gap}};
    case ViewLayout::conventional: {  // Slicer's Conventional: 3D over the three in a row
      int top = (height - gap) * 3 / 5, third = (width - 2 * gap) / 3, y = top + gap;
      return {{ViewKind::threeD, 0, 0, width, top},
              {ViewKind::axial, 0, y, third, height - y},
              {ViewKind::sagittal, third + gap, y, third, height - y},
              {ViewKind::coronal, 2 * (third + gap), y, width - 2 * (third + gap), height - y}};
    }
    case ViewLayout::axial:
      return {{ViewKind::axial, 0, 0, width, height}};
    case ViewLayout::coronal:
      return {{ViewKind::coronal, 0, 0, width, height}};
    case ViewLayout::sagittal:
      return {{ViewKind::sagittal, 0, 0, width, height}};
  }
  return {{ViewKind::threeD, 0, 0, width, height}};
}

ViewLayout nextLayout(ViewLayout layout) {
  auto names = enumNames(ViewLayout{});
  for (std::size_t k = 0; k < names.size(); ++k)
    if (names[k].value == layout) return names[(k + 1) % names.size()].value;
  return ViewLayout::threeD;
}

SliceViewsModel::SliceViewsModel(const Volume& volume, const SliceViews& settings)
    : crosshair(settings.crosshair.value_or(volume.bounds().centre())) {}

SliceGrid SliceViewsModel::grid(const Volume& volume, const SliceViews& settings,
                                const ViewRect& rect) const {
  SlicePlane plane = planeOf(rect.kind);
  SliceFrame frame = sliceFrame(plane, settings.convention, settings.align, volume);
  const Fit& fit = fits[int(plane)];
  return sliceGrid(volume, plane, frame, glm::dot(crosshair, frame.normal),
                   {{std::max(rect.width, 2), std::max(rect.height, 2)}, fit.zoom, fit.pan});
}

void SliceViewsModel::scroll(const Volume& volume, const SliceViews& settings, ViewKind kind,
                             double steps) {
  SliceFrame frame = sliceFrame(planeOf(kind), settings.convention, settings.align, volume);
  // Along index axis a the normal moves |d_a . n| / s_a voxels a mm: the step is the least
  // distance that moves a whole voxel on one of them.
  double step = 0;
  for (int a = 0; a < 3; ++a) {
    double perMm = std::abs(glm::dot(volume.direction[a], frame.normal)) / volume.spacing[a];
    if (perMm > 1e-9) step = step == 0 ? 1 / perMm : std::min(step, 1 / perMm);
  }
  glm::dvec2 extent = sliceExtent(volume, frame).normal;
  double at = glm::dot(crosshair, frame.normal);
  double to = std::clamp(at + steps * step, extent.x, extent.y);
  crosshair += (to - at) * frame.normal;
}

glm::dvec3 worldUnder(const SliceGrid& grid, const ViewRect& rect, double px, double py) {
  // Pixel centres at +0.5 on screen, at integers on the grid.
  return grid.worldAt(px - rect.x - 0.5, py - rect.y - 0.5);
}

void SliceViewsModel::moveCrosshair(const SliceGrid& grid, const ViewRect& rect, double px,
                                    double py) {
  glm::dvec3 p = worldUnder(grid, rect, px, py);
  // In the plane only: the crosshair keeps its position along the normal.
  crosshair = p + glm::dot(crosshair - p, grid.frame.normal) * grid.frame.normal;
}

void SliceViewsModel::zoom(ViewKind kind, double factor) {
  Fit& fit = fits[int(planeOf(kind))];
  fit.zoom = std::clamp(fit.zoom * factor, 0.25, 64.0);
}

void SliceViewsModel::pan(const SliceGrid& grid, ViewKind kind, double dx, double dy) {
  // The picture follows the pointer: the centre moves against the drag.
  fits[int(planeOf(kind))].pan -= glm::dvec2(dx, dy) * grid.pixelMm;
}

namespace {
// The world axis a unit direction lies on (its largest component), or -1 when oblique.
int worldAxis(const glm::dvec3& d) {
  for (int a = 0; a < 3; ++a)
    if (std::abs(std::abs(d[a]) - 1) < 1e-9) return a;
  return -1;
}
}  // namespace

std::optional<std::array<glm::dvec2, 2>> cropSection(const SliceGrid& grid, const CropBox& crop) {
  int u = worldAxis(grid.frame.right), v = worldAxis(grid.frame.down);
  int n = worldAxis(grid.frame.normal);
  if (u < 0 || v < 0 || n < 0) return std::nullopt;
  double position = grid.first[n];
  if (position < crop.lo[n] || position > crop.hi[n]) return std::nullopt;
  glm::dvec2 a = grid.pixelOf(crop.lo), b = grid.pixelOf(crop.hi);
  return std::array<glm::dvec2, 2>{glm::min(a, b), glm::max(a, b)};
}

std::optional<CropEdge> cropEdgeNear(const SliceGrid& grid, const CropBox& crop, glm::dvec2 at,
                                     double tolerance) {
  auto section = cropSection(grid, crop);
  if (!section) return std::nullopt;
  auto [lo, hi] = *section;
  const glm::dvec3* dirs[2] = {&grid.frame.right, &grid.frame.down};
  for (int k = 0; k < 2; ++k) {
    int other = 1 - k;
    if (at[other] < lo[other] - tolerance || at[other] > hi[other] + tolerance) continue;
    for (bool high : {false, true}) {
      double edge = high ? hi[k] : lo[k];
      if (std::abs(at[k] - edge) > tolerance) continue;
      // The pixel axis's direction decides which world end that edge is.
      int axis = worldAxis(*dirs[k]);
      bool positive = (*dirs[k])[axis] > 0;
      return CropEdge{axis, high == positive};
    }
  }
  return std::nullopt;
}

void dragCropEdge(CropBox& crop, CropEdge edge, const SliceGrid& grid, glm::dvec2 at,
                  const Volume& volume) {
  Box box = volume.bounds();
  double to = grid.worldAt(at.x, at.y)[edge.axis];
  double gap = volume.spacing[edge.axis];
  if (edge.high)
    crop.hi[edge.axis] =
        std::clamp(to, std::min(crop.lo[edge.axis] + gap, box.hi[edge.axis]), box.hi[edge.axis]);
  else
    crop.lo[edge.axis] =
        std::clamp(to, box.lo[edge.axis], std::max(crop.hi[edge.axis] - gap, box.lo[edge.axis]));
}

std::optional<std::array<glm::dvec2, 2>> clipLine(const SliceGrid& grid, const ClipPlane& plane) {
  // dot(p(c, r) - origin, n) = 0 with p(c, r) = first + s (c right + r down): a line
  // k + c a + r b = 0 in pixels.
  double a = grid.pixelMm * glm::dot(grid.frame.right, plane.normal);
  double b = grid.pixelMm * glm::dot(grid.frame.down, plane.normal);
  double k = glm::dot(grid.first - plane.origin, plane.normal);
  double norm2 = a * a + b * b;
  if (norm2 < 1e-12 * grid.pixelMm * grid.pixelMm) return std::nullopt;
  glm::dvec2 foot = -k / norm2 * glm::dvec2(a, b), along = glm::dvec2(-b, a) / std::sqrt(norm2);
  double reach = 2.0 * (grid.width + grid.height) + glm::length(foot);
  return std::array<glm::dvec2, 2>{foot - reach * along, foot + reach * along};
}

WindowLevel windowLevelDragged(const WindowLevel& from, double dx, double dy,
                               double unitsPerPixel) {
  return {std::max(from.window + dx * unitsPerPixel, 1e-6 * std::max(from.window, 1.0)),
          from.level - dy * unitsPerPixel};
}

}  // namespace volray::view
