// Edits of a transfer function as the viewer's editor makes them (plain C++, tested in
// tests/app/view). Every edit keeps the TF valid (CONTRACT §2): points stay sorted by x,
// opacity and colour in [0, 1], at least one point in each function.
#pragma once

#include "core/transfer_function.hpp"

namespace volray::view {

// Adds a point and returns its index; x is clamped to [lo, hi] (the editor's axis).
int addOpacityPoint(TransferFunction& tf, double x, double a);
int addColorPoint(TransferFunction& tf, double x, const glm::dvec3& rgb);
// Moves point i to (x, a): x stays between its neighbours (a drag cannot reorder points),
// a is clamped to [0, 1]. Returns i.
int moveOpacityPoint(TransferFunction& tf, int i, double x, double a);
int moveColorPoint(TransferFunction& tf, int i, double x);
// Removes point i unless it is the last one left; returns whether it did.
bool removeOpacityPoint(TransferFunction& tf, int i);
bool removeColorPoint(TransferFunction& tf, int i);

// The window of a TF: the span of its control points, as centre (level) and width.
struct Window {
  double level = 0, width = 1;
};
Window windowOf(const TransferFunction& tf);
// Every point's x mapped from window `from` to window `to` (x' = to.level + (x -
// from.level) * to.width / from.width), so the TF's shape moves and widens as a whole
// (Slicer's and ParaView's window/level). A width below `minWidth` is raised to it.
TransferFunction windowLevel(const TransferFunction& tf, Window from, Window to,
                             double minWidth = 1e-6);
// The window a window/level drag gives, the one convention of the 3D view, the TF editor
// and the slice views (VTK's image style and 3D Slicer's slice views): horizontal changes
// the window (right widens it, by e^(dx / 100)), vertical the level (up raises it, by
// `unitsPerPixel` a pixel). `drag`: pixels from where the drag began, x right, y down (the
// screen's).
inline constexpr double kWindowDragPixelsPerE = 100.0;
Window windowDragged(Window start, double dragRight, double dragDown, double unitsPerPixel);
// Every opacity multiplied by `factor` (>= 0), clamped to 1: the global opacity factor.
TransferFunction scaledOpacity(const TransferFunction& tf, double factor);

// The index of the opacity point nearest to (x, a) within the pick radius, measured in
// editor pixels: dx, dy are the data units and opacity a pixel spans. -1 when none.
int pickOpacityPoint(const TransferFunction& tf, double x, double a, double unitsPerPixelX,
                     double opacityPerPixel, double radiusPixels);
int pickColorPoint(const TransferFunction& tf, double x, double unitsPerPixelX,
                   double radiusPixels);

}  // namespace volray::view
