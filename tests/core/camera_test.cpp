#include "core/camera.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/scene.hpp"

namespace volray {
namespace {

constexpr double kPi = 3.14159265358979323846;

void expectNear(const glm::dvec3& a, const glm::dvec3& b, double tol = 1e-9) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

const Box kBox{{0, 0, 0}, {20, 40, 10}};

TEST(Camera, DefaultViewIsVtkResetCameraFromMinusY) {
  Camera c = CameraSpec{}.resolve(kBox);
  double radius = 0.5 * std::sqrt(20 * 20 + 40 * 40 + 10 * 10);
  double distance = radius / std::sin(15.0 * kPi / 180);
  expectNear(c.focalPoint, {10, 20, 5});
  expectNear(c.position, {10, 20 - distance, 5});
  expectNear(c.viewUp, {0, 0, 1});
  EXPECT_DOUBLE_EQ(c.viewAngle, 30);
  EXPECT_FALSE(c.parallel);
}

TEST(Camera, AzimuthTurnsAboutViewUpAsVtkDoes) {
  Camera c = Camera::lookingAt(kBox, 30);
  double d = glm::length(c.position - c.focalPoint);
  c.azimuth(90);  // from -y to +x: a right-handed turn about +z
  expectNear(c.position, c.focalPoint + glm::dvec3(d, 0, 0));
}

TEST(Camera, ElevationTurnsUpAboutTheRightAxis) {
  CameraSpec spec;
  spec.elevation = 90;
  Camera c = spec.resolve(kBox);
  double d = glm::length(c.position - c.focalPoint);
  expectNear(c.position, c.focalPoint + glm::dvec3(0, 0, d));
  // view-up orthogonalised: it was +z, now +y (the old forward).
  expectNear(c.viewUp, {0, 1, 0});
}

TEST(Camera, CentrePixelRayGoesThroughTheFocalPoint) {
  Camera c = Camera::lookingAt(kBox, 30);
  c.azimuth(37);
  c.elevation(-20);
  c.orthogonalizeViewUp();
  Ray r = c.rayThroughPixel(50, 50, 101, 101);  // odd size: pixel 50 is the centre
  expectNear(r.origin, c.position);
  expectNear(r.direction, glm::normalize(c.focalPoint - c.position));
}

TEST(Camera, PixelsRunRightAndDown) {
  Camera c = Camera::lookingAt(kBox, 30);
  Ray topLeft = c.rayThroughPixel(0, 0, 64, 48);
  EXPECT_LT(topLeft.direction.x, 0);  // image right is +x when looking along +y, up +z
  EXPECT_GT(topLeft.direction.z, 0);  // the top row looks up
  // The vertical view angle spans the image height: the edge of the top row's pixel is
  // at the half angle (pixel centres sit half a pixel inside).
  double t = std::tan(15.0 * kPi / 180);
  Ray top = c.rayThroughPixel(31.5, -0.5, 64, 48);
  EXPECT_NEAR(top.direction.z / top.direction.y, t, 1e-12);
}

TEST(Camera, ParallelRaysAreParallelAndSpanTheScale) {
  CameraSpec spec;
  spec.parallelScale = 5;
  Camera c = spec.resolve(kBox);
  EXPECT_TRUE(c.parallel);
  Ray a = c.rayThroughPixel(-0.5, -0.5, 10, 10), b = c.rayThroughPixel(9.5, 9.5, 10, 10);
  expectNear(a.direction, b.direction);
  expectNear(a.origin - b.origin, {-10, 0, 10});
}

}  // namespace
}  // namespace volray
