#include "app/view/camera_control.hpp"

#include <algorithm>
#include <cmath>

namespace volray::view {

void rotate(Camera& camera, double dx, double dy, int viewHeight) {
  double degreesPerPixel = 180.0 / std::max(viewHeight, 1);
  camera.azimuth(-dx * degreesPerPixel);
  camera.elevation(dy * degreesPerPixel);
  camera.orthogonalizeViewUp();
}

void pan(Camera& camera, double dx, double dy, int viewHeight) {
  double distance = glm::length(camera.focalPoint - camera.position);
  double halfHeight = camera.parallel ? camera.parallelScale
                                      : distance * std::tan(glm::radians(camera.viewAngle) * 0.5);
  double mmPerPixel = 2.0 * halfHeight / std::max(viewHeight, 1);
  // The scene follows the pointer: the camera moves the other way.
  glm::dvec3 move = (-dx * camera.right() + dy * camera.up()) * mmPerPixel;
  camera.position += move;
  camera.focalPoint += move;
}

void dolly(Camera& camera, double factor) {
  if (!(factor > 0)) return;
  if (camera.parallel) {
    camera.parallelScale = std::max(camera.parallelScale / factor, 1e-9);
    return;
  }
  glm::dvec3 toCamera = camera.position - camera.focalPoint;
  double distance = glm::length(toCamera);
  double next = std::max(distance / factor, 1e-6);
  camera.position = camera.focalPoint + toCamera * (next / distance);
}

double dollyFactorForWheel(double clicks) {
  return std::pow(1.1, clicks * 2.0);
}

namespace {

struct AxisViewName {
  AxisView view;
  const char* name;
  glm::dvec3 from;  // unit vector from the focal point to the camera
  glm::dvec3 up;
};
// LPS: the anterior side is -y, the left side +x, the superior +z.
constexpr AxisViewName kAxisViews[] = {
    {AxisView::anterior, "anterior", {0, -1, 0}, {0, 0, 1}},
    {AxisView::posterior, "posterior", {0, 1, 0}, {0, 0, 1}},
    {AxisView::left, "left", {1, 0, 0}, {0, 0, 1}},
    {AxisView::right, "right", {-1, 0, 0}, {0, 0, 1}},
    {AxisView::superior, "superior", {0, 0, 1}, {0, -1, 0}},
    {AxisView::inferior, "inferior", {0, 0, -1}, {0, -1, 0}},
};

}  // namespace

Camera axisCamera(const Box& box, AxisView view, const Camera& current) {
  Camera reset = Camera::lookingAt(box, current.viewAngle);
  double distance = glm::length(reset.position - reset.focalPoint);
  const AxisViewName& v = kAxisViews[int(view)];
  Camera c = current;
  c.focalPoint = box.centre();
  c.position = c.focalPoint + v.from * distance;
  c.viewUp = v.up;
  c.parallelScale = reset.parallelScale;
  return c;
}

std::optional<AxisView> axisViewFromName(const std::string& name) {
  for (const auto& v : kAxisViews)
    if (name == v.name) return v.view;
  return std::nullopt;
}

const char* toString(AxisView view) {
  return kAxisViews[int(view)].name;
}

}  // namespace volray::view
