// A camera as VTK's vtkCamera (CONTRACT §5): position, focal point, view-up, and either a
// vertical view angle (perspective) or a parallel scale (half the view height, mm).
#pragma once

#include <glm/glm.hpp>
#include <optional>
#include <span>

#include "core/volume.hpp"

namespace volray {

struct Ray {
  glm::dvec3 origin;
  glm::dvec3 direction;  // unit length
};

// Pixels [i0, i1) x [j0, j1) of an image, i to the right, j down from the top row.
struct PixelRect {
  int i0 = 0, j0 = 0, i1 = 0, j1 = 0;
  bool empty() const { return i1 <= i0 || j1 <= j0; }
  bool operator==(const PixelRect&) const = default;
};

struct Camera {
  glm::dvec3 position{0, -1, 0};
  glm::dvec3 focalPoint{0, 0, 0};
  glm::dvec3 viewUp{0, 0, 1};
  bool parallel = false;
  double viewAngle = 30;     // degrees, vertical
  double parallelScale = 1;  // mm, half the view height

  glm::dvec3 forward() const { return glm::normalize(focalPoint - position); }
  glm::dvec3 right() const { return glm::normalize(glm::cross(forward(), viewUp)); }
  glm::dvec3 up() const { return glm::cross(right(), forward()); }

  // Rotations about the focal point, as vtkCamera::Azimuth (about the view-up) and
  // vtkCamera::Elevation (about the camera's right axis, negated); degrees.
  void azimuth(double degrees);
  void elevation(double degrees);
  // Makes view-up perpendicular to the direction of projection (vtkCamera::OrthogonalizeViewUp).
  void orthogonalizeViewUp();

  // The default view of CONTRACT §6: look at the box's centre along +y from the -y side,
  // view-up +z, at VTK's ResetCamera distance r / sin(angle / 2), r the bounding-sphere
  // radius; parallel scale r for an orthographic camera.
  static Camera lookingAt(const Box& box, double viewAngle);

  // The ray through the centre of pixel (i, j), i to the right, j down from the top
  // row (CONTRACT §5). Perspective rays start at the eye; orthographic ones on the plane
  // through the position.
  Ray rayThroughPixel(double i, double j, int width, int height) const;

  // A rectangle holding every pixel whose ray (rayThroughPixel) meets the convex hull of
  // `points`, with a pixel's margin for rounding: the projection of a point of the hull
  // lies in the hull of the points' projections, when they all lie in front of the eye.
  // The whole image when one does not (perspective), or when one is not finite; none when
  // all lie behind the eye plane.
  PixelRect pixelsMeeting(std::span<const glm::dvec3> points, int width, int height) const;
  // Where a world point lies on the image, in pixel coordinates with pixel (i, j)'s centre
  // at (i + 0.5, j + 0.5) (rayThroughPixel inverted); none when it lies at or behind the
  // eye plane (perspective).
  std::optional<glm::dvec2> project(const glm::dvec3& p, int width, int height) const;
};

}  // namespace volray
