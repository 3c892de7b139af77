#include "core/camera.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>
#include <vector>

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

// The pixels whose rays meet kBox, by casting every pixel's ray (slab test in double).
struct HitPixels {
  PixelRect bounds{1 << 30, 1 << 30, -1, -1};  // of the pixels that hit; empty if none
  std::vector<std::pair<int, int>> hits;
};
HitPixels castEveryPixel(const Camera& c, int width, int height) {
  HitPixels h;
  for (int j = 0; j < height; ++j)
    for (int i = 0; i < width; ++i) {
      Ray r = c.rayThroughPixel(i, j, width, height);
      double t0 = 0, t1 = 1e300;
      for (int a = 0; a < 3; ++a) {
        double ta = (kBox.lo[a] - r.origin[a]) / r.direction[a];
        double tb = (kBox.hi[a] - r.origin[a]) / r.direction[a];
        t0 = std::max(t0, std::min(ta, tb));
        t1 = std::min(t1, std::max(ta, tb));
      }
      if (t0 >= t1) continue;
      h.hits.push_back({i, j});
      h.bounds = {std::min(h.bounds.i0, i), std::min(h.bounds.j0, j), std::max(h.bounds.i1, i + 1),
                  std::max(h.bounds.j1, j + 1)};
    }
  return h;
}
std::array<glm::dvec3, 8> corners(const Box& b) {
  return boxCorners(b.lo, b.hi);
}

// Every pixel whose ray meets the box lies in the rectangle, and the rectangle is the
// hits' bounds within its margin (a pixel and the rounding up: at most 3 more a side).
void expectCoversTightly(const Camera& c, int width, int height) {
  PixelRect rect = c.pixelsMeeting(corners(kBox), width, height);
  HitPixels h = castEveryPixel(c, width, height);
  ASSERT_FALSE(h.hits.empty());
  for (auto [i, j] : h.hits) {
    EXPECT_TRUE(i >= rect.i0 && i < rect.i1 && j >= rect.j0 && j < rect.j1) << i << ", " << j;
  }
  EXPECT_LE(h.bounds.i0 - rect.i0, 3);
  EXPECT_LE(h.bounds.j0 - rect.j0, 3);
  EXPECT_LE(rect.i1 - h.bounds.i1, 3);
  EXPECT_LE(rect.j1 - h.bounds.j1, 3);
}

TEST(Camera, PixelsMeetingABoxHoldEveryPixelWhoseRayHitsIt) {
  Camera c = Camera::lookingAt(kBox, 30);
  c.position += glm::dvec3(40, -60, 30);  // off-centre and oblique
  expectCoversTightly(c, 96, 64);
  c.azimuth(37);
  c.elevation(-20);
  expectCoversTightly(c, 64, 96);
  Camera parallel = Camera::lookingAt(kBox, 30);
  parallel.parallel = true;
  parallel.parallelScale = 18;
  parallel.azimuth(25);
  expectCoversTightly(parallel, 80, 60);
}

TEST(Camera, PixelsMeetingABoxAroundOrBehindTheEye) {
  Camera inside = Camera::lookingAt(kBox, 30);
  inside.position = kBox.centre() - glm::dvec3(0, 5, 0);
  EXPECT_EQ(inside.pixelsMeeting(corners(kBox), 40, 30), (PixelRect{0, 0, 40, 30}));
  Camera away = Camera::lookingAt(kBox, 30);
  away.focalPoint = away.position - (away.focalPoint - away.position);  // looks away
  EXPECT_TRUE(away.pixelsMeeting(corners(kBox), 40, 30).empty());
  EXPECT_TRUE(castEveryPixel(away, 40, 30).hits.empty());
  Camera beside = Camera::lookingAt(kBox, 30);
  beside.position = {10, -50, 5};
  beside.focalPoint = {10, -50, 100};  // up along the box's side: part of it behind
  beside.viewUp = {0, 1, 0};
  EXPECT_EQ(beside.pixelsMeeting(corners(kBox), 40, 30), (PixelRect{0, 0, 40, 30}));
  EXPECT_TRUE(inside.pixelsMeeting({}, 40, 30).empty());
}

}  // namespace
}  // namespace volray

namespace volray {
namespace {

TEST(Camera, ProjectInvertsRayThroughPixel) {
  for (bool parallel : {false, true}) {
    Camera c = Camera::lookingAt(Box{{-10, -20, -5}, {30, 10, 25}}, 30);
    c.parallel = parallel;
    c.azimuth(35), c.elevation(20);
    for (auto [i, j] : {std::pair{0.0, 0.0}, {63.0, 12.0}, {17.5, 47.0}}) {
      Ray ray = c.rayThroughPixel(i, j, 64, 48);
      auto p = c.project(ray.origin + 40.0 * ray.direction, 64, 48);
      ASSERT_TRUE(p);
      EXPECT_NEAR(p->x, i + 0.5, 1e-9) << parallel;
      EXPECT_NEAR(p->y, j + 0.5, 1e-9) << parallel;
    }
  }
  Camera c = Camera::lookingAt(Box{{-1, -1, -1}, {1, 1, 1}}, 30);
  EXPECT_FALSE(c.project(c.position - c.forward(), 64, 48));  // behind the eye
}

}  // namespace
}  // namespace volray
