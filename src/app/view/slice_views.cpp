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

WindowLevel windowLevelDragged(const WindowLevel& from, double dx, double dy,
                               double unitsPerPixel) {
  return {std::max(from.window + dx * unitsPerPixel, 1e-6 * std::max(from.window, 1.0)),
          from.level - dy * unitsPerPixel};
}

}  // namespace volray::view
