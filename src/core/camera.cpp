#include "core/camera.hpp"

#include <algorithm>
#include <cmath>
#include <glm/gtc/constants.hpp>
#include <glm/gtx/rotate_vector.hpp>
#include <limits>

namespace volray {

void Camera::azimuth(double degrees) {
  position = focalPoint + glm::rotate(position - focalPoint, glm::radians(degrees), viewUp);
}

void Camera::elevation(double degrees) {
  // vtkCamera::Elevation rotates about minus the first row of the view transform,
  // which is cross(view-up, position - focal point): the camera's right axis.
  // VTK then orthogonalises the view-up; turning the orthogonalised view-up with the
  // position gives the same up for |angle| < 90 and stays defined at exactly 90.
  glm::dvec3 axis = -right();
  viewUp = glm::rotate(up(), glm::radians(degrees), axis);
  position = focalPoint + glm::rotate(position - focalPoint, glm::radians(degrees), axis);
}

void Camera::orthogonalizeViewUp() {
  viewUp = up();
}

Camera Camera::lookingAt(const Box& box, double viewAngle) {
  Camera c;
  double radius = 0.5 * glm::length(box.size());
  if (radius <= 0) radius = 0.5;  // a single voxel: any finite distance will do
  c.focalPoint = box.centre();
  double distance = radius / std::sin(glm::radians(viewAngle) * 0.5);
  c.position = c.focalPoint - glm::dvec3(0, distance, 0);
  c.viewUp = {0, 0, 1};
  c.viewAngle = viewAngle;
  c.parallelScale = radius;
  return c;
}

Ray Camera::rayThroughPixel(double i, double j, int width, int height) const {
  // Normalised device coordinates of the pixel centre, y up.
  double x = 2.0 * (i + 0.5) / width - 1.0;
  double y = 1.0 - 2.0 * (j + 0.5) / height;
  double aspect = double(width) / height;
  glm::dvec3 f = forward(), r = right(), u = up();
  if (parallel) {
    return {position + r * (x * parallelScale * aspect) + u * (y * parallelScale), f};
  }
  double t = std::tan(glm::radians(viewAngle) * 0.5);
  return {position, glm::normalize(f + r * (x * t * aspect) + u * (y * t))};
}

PixelRect Camera::pixelsMeeting(std::span<const glm::dvec3> points, int width, int height) const {
  const PixelRect whole{0, 0, width, height};
  if (points.empty()) return {};
  double aspect = double(width) / height;
  glm::dvec3 f = forward(), r = right(), u = up();
  double t = std::tan(glm::radians(viewAngle) * 0.5);
  // The points' normalised device coordinates (rayThroughPixel's x and y, inverted).
  glm::dvec2 lo(std::numeric_limits<double>::infinity()), hi(-lo);
  // Perspective rays run forward from the eye: a hull wholly behind its plane meets none.
  if (!parallel && std::all_of(points.begin(), points.end(), [&](const glm::dvec3& p) {
        return glm::dot(p - position, f) < 0.0;
      }))
    return {};
  for (const glm::dvec3& p : points) {
    glm::dvec3 rel = p - position;
    glm::dvec2 ndc;
    if (parallel) {
      ndc = {glm::dot(rel, r) / (parallelScale * aspect), glm::dot(rel, u) / parallelScale};
    } else {
      double depth = glm::dot(rel, f);
      if (!(depth > 1e-9 * glm::length(rel))) return whole;  // at or behind the eye plane
      ndc = {glm::dot(rel, r) / (depth * t * aspect), glm::dot(rel, u) / (depth * t)};
    }
    if (!std::isfinite(ndc.x) || !std::isfinite(ndc.y)) return whole;
    lo = glm::min(lo, ndc);
    hi = glm::max(hi, ndc);
  }
  // Pixel centre i has x = 2 (i + 0.5) / width - 1; row j has y = 1 - 2 (j + 0.5) / height.
  // Clamped in double before the conversion, so that a far-off point cannot overflow an int.
  auto column = [&](double x) {
    return std::clamp((x + 1) * 0.5 * width - 0.5, -2.0, width + 2.0);
  };
  auto row = [&](double y) { return std::clamp((1 - y) * 0.5 * height - 0.5, -2.0, height + 2.0); };
  PixelRect rect{int(std::floor(column(lo.x))) - 1, int(std::floor(row(hi.y))) - 1,
                 int(std::ceil(column(hi.x))) + 2, int(std::ceil(row(lo.y))) + 2};
  rect.i0 = std::clamp(rect.i0, 0, width);
  rect.i1 = std::clamp(rect.i1, 0, width);
  rect.j0 = std::clamp(rect.j0, 0, height);
  rect.j1 = std::clamp(rect.j1, 0, height);
  if (rect.empty()) return {};
  return rect;
}

std::optional<glm::dvec2> Camera::project(const glm::dvec3& p, int width, int height) const {
  glm::dvec3 rel = p - position, f = forward(), r = right(), u = up();
  double aspect = double(width) / height, t = std::tan(glm::radians(viewAngle) * 0.5);
  glm::dvec2 ndc;
  if (parallel) {
    ndc = {glm::dot(rel, r) / (parallelScale * aspect), glm::dot(rel, u) / parallelScale};
  } else {
    double depth = glm::dot(rel, f);
    if (!(depth > 1e-9 * glm::length(rel))) return std::nullopt;
    ndc = {glm::dot(rel, r) / (depth * t * aspect), glm::dot(rel, u) / (depth * t)};
  }
  // Pixel centre i + 0.5 has x = 2 (i + 0.5) / width - 1; y = 1 - 2 (j + 0.5) / height.
  return glm::dvec2((ndc.x + 1) * 0.5 * width, (1 - ndc.y) * 0.5 * height);
}

}  // namespace volray
