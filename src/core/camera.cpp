#include "core/camera.hpp"

#include <cmath>
#include <glm/gtc/constants.hpp>
#include <glm/gtx/rotate_vector.hpp>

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

}  // namespace volray
