// The viewer's camera interaction, VTK's trackball-camera style (vtkInteractorStyle-
// TrackballCamera): left-drag rotates about the focal point, pan moves position and focal
// point together in the view plane, dolly moves toward the focal point. Plain C++ on
// core's Camera (tested in tests/app/view).
#pragma once

#include <optional>
#include <string>

#include "core/camera.hpp"

namespace volray::view {

// A drag of (dx, dy) pixels in a view `viewHeight` pixels high: dx right, dy down.
// Rotation: a drag across the view's height turns the camera 180 degrees (azimuth about
// the view-up for dx, elevation about the right axis for dy; VTK's trackball, with its
// MotionFactor 10, turns 200: a half turn per view height is easier to aim).
void rotate(Camera& camera, double dx, double dy, int viewHeight);
// The focal plane follows the pointer: a drag across the view moves the scene by the
// view's extent at the focal distance.
void pan(Camera& camera, double dx, double dy, int viewHeight);
// factor > 1 moves closer (perspective: the distance to the focal point divides by it;
// orthographic: the parallel scale does). The distance stays above 1e-6 of its start.
void dolly(Camera& camera, double factor);
// Wheel clicks (positive: toward the scene) as VTK's 1.1^(clicks · 2) dolly factor.
double dollyFactorForWheel(double clicks);

// The six views of the LPS patient frame (CONTRACT §1: +x left, +y posterior, +z
// superior), named for where the camera looks from: `anterior` looks at the face.
enum class AxisView { anterior, posterior, left, right, superior, inferior };
// The camera from that side at the distance of Camera::lookingAt (view angle kept).
// Superior and inferior views have anterior up, as Slicer's do.
Camera axisCamera(const Box& box, AxisView view, const Camera& current);
std::optional<AxisView> axisViewFromName(const std::string& name);
const char* toString(AxisView view);

}  // namespace volray::view
