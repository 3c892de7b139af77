#include "app/view/camera_control.hpp"

#include <gtest/gtest.h>

namespace volray::view {
namespace {

Box unitBox() {
  return {{-10, -20, -30}, {10, 20, 30}};
}

void expectNear(const glm::dvec3& a, const glm::dvec3& b, double tol = 1e-9) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

TEST(CameraControl, RotationKeepsTheDistanceAndAnOrthonormalFrame) {
  Camera c = Camera::lookingAt(unitBox(), 30);
  double distance = glm::length(c.position - c.focalPoint);
  rotate(c, 37, -81, 500);
  EXPECT_NEAR(glm::length(c.position - c.focalPoint), distance, 1e-9);
  EXPECT_NEAR(glm::dot(c.viewUp, c.forward()), 0, 1e-12);
  EXPECT_NEAR(glm::length(c.viewUp), 1, 1e-12);
}

TEST(CameraControl, ADragAcrossTheViewHeightTurnsHalfWay) {
  Camera c = Camera::lookingAt(unitBox(), 30);
  glm::dvec3 before = c.position - c.focalPoint;
  rotate(c, 400, 0, 400);
  expectNear(c.position - c.focalPoint, -before, 1e-9);
}

TEST(CameraControl, PanKeepsThePointUnderThePointer) {
  Camera c = Camera::lookingAt(unitBox(), 30);
  const int w = 640, h = 480;
  glm::dvec3 focal = c.focalPoint;
  pan(c, 50, -30, h);
  // The old focal point now lies on the ray through the pixel the pointer moved to.
  Ray ray = c.rayThroughPixel(w / 2 + 50 - 0.5, h / 2 - 30 - 0.5, w, h);
  glm::dvec3 toFocal = focal - ray.origin;
  double along = glm::dot(toFocal, ray.direction);
  EXPECT_LT(glm::length(toFocal - along * ray.direction), 1e-6 * along);
  expectNear(c.position - c.focalPoint, Camera::lookingAt(unitBox(), 30).position - focal);
}

TEST(CameraControl, DollyDividesTheDistanceOrTheParallelScale) {
  Camera c = Camera::lookingAt(unitBox(), 30);
  double distance = glm::length(c.position - c.focalPoint);
  dolly(c, 2);
  EXPECT_NEAR(glm::length(c.position - c.focalPoint), distance / 2, 1e-9);
  dolly(c, 0);  // refused: nothing changes
  EXPECT_NEAR(glm::length(c.position - c.focalPoint), distance / 2, 1e-9);
  c.parallel = true;
  c.parallelScale = 10;
  dolly(c, 4);
  EXPECT_DOUBLE_EQ(c.parallelScale, 2.5);
  EXPECT_NEAR(dollyFactorForWheel(1) * dollyFactorForWheel(-1), 1, 1e-12);
  EXPECT_GT(dollyFactorForWheel(1), 1);
}

TEST(CameraControl, TheAnteriorViewIsTheDefaultView) {
  Camera current = Camera::lookingAt(unitBox(), 30);
  rotate(current, 100, 50, 300);
  Camera a = axisCamera(unitBox(), AxisView::anterior, current);
  Camera d = Camera::lookingAt(unitBox(), 30);
  expectNear(a.position, d.position);
  expectNear(a.viewUp, d.viewUp);
}

TEST(CameraControl, AxisViewsLookFromTheirSideOfTheLpsFrame) {
  Camera current = Camera::lookingAt(unitBox(), 30);
  // LPS: left is +x, posterior +y, superior +z; the camera looks from that side inward.
  expectNear(axisCamera(unitBox(), AxisView::left, current).forward(), {-1, 0, 0});
  expectNear(axisCamera(unitBox(), AxisView::right, current).forward(), {1, 0, 0});
  expectNear(axisCamera(unitBox(), AxisView::posterior, current).forward(), {0, -1, 0});
  Camera s = axisCamera(unitBox(), AxisView::superior, current);
  expectNear(s.forward(), {0, 0, -1});
  expectNear(s.up(), {0, -1, 0});  // anterior up
  expectNear(axisCamera(unitBox(), AxisView::inferior, current).forward(), {0, 0, 1});
  EXPECT_EQ(axisViewFromName("superior"), AxisView::superior);
  EXPECT_FALSE(axisViewFromName("up"));
}

}  // namespace
}  // namespace volray::view
