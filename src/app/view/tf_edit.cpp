#include "app/view/tf_edit.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace volray::view {

namespace {

// Index at which a point at x goes: after every point with x' <= x, so a new point at an
// existing x lands after it (the later of two points at one x holds from x on, §2).
template <class Points>
int insertionIndex(const Points& points, double x) {
  auto it = std::upper_bound(points.begin(), points.end(), x,
                             [](double v, const auto& p) { return v < p.x; });
  return int(it - points.begin());
}

template <class Points>
double clampBetweenNeighbours(const Points& points, int i, double x) {
  double lo = i > 0 ? points[i - 1].x : -std::numeric_limits<double>::infinity();
  double hi =
      i + 1 < int(points.size()) ? points[i + 1].x : std::numeric_limits<double>::infinity();
  return std::clamp(x, lo, hi);
}

glm::dvec3 clampColor(const glm::dvec3& c) {
  return glm::clamp(c, glm::dvec3(0), glm::dvec3(1));
}

}  // namespace

int addOpacityPoint(TransferFunction& tf, double x, double a) {
  int i = insertionIndex(tf.opacity, x);
  tf.opacity.insert(tf.opacity.begin() + i, {x, std::clamp(a, 0.0, 1.0)});
  return i;
}

int addColorPoint(TransferFunction& tf, double x, const glm::dvec3& rgb) {
  int i = insertionIndex(tf.color, x);
  tf.color.insert(tf.color.begin() + i, {x, clampColor(rgb)});
  return i;
}

int moveOpacityPoint(TransferFunction& tf, int i, double x, double a) {
  tf.opacity[i].x = clampBetweenNeighbours(tf.opacity, i, x);
  tf.opacity[i].a = std::clamp(a, 0.0, 1.0);
  return i;
}

int moveColorPoint(TransferFunction& tf, int i, double x) {
  tf.color[i].x = clampBetweenNeighbours(tf.color, i, x);
  return i;
}

bool removeOpacityPoint(TransferFunction& tf, int i) {
  if (tf.opacity.size() <= 1 || i < 0 || i >= int(tf.opacity.size())) return false;
  tf.opacity.erase(tf.opacity.begin() + i);
  return true;
}

bool removeColorPoint(TransferFunction& tf, int i) {
  if (tf.color.size() <= 1 || i < 0 || i >= int(tf.color.size())) return false;
  tf.color.erase(tf.color.begin() + i);
  return true;
}

Window windowOf(const TransferFunction& tf) {
  double lo = tf.lowest(), hi = tf.highest();
  return {0.5 * (lo + hi), hi - lo};
}

Window windowDragged(Window start, double dragRight, double dragDown, double unitsPerPixel) {
  return {start.level - dragDown * unitsPerPixel,
          start.width * std::exp(dragRight / kWindowDragPixelsPerE)};
}

TransferFunction windowLevel(const TransferFunction& tf, Window from, Window to, double minWidth) {
  to.width = std::max(to.width, minWidth);
  // A TF of one x (zero width) moves without widening.
  double scale = from.width > 0 ? to.width / from.width : 1.0;
  auto map = [&](double x) { return to.level + (x - from.level) * scale; };
  TransferFunction out = tf;
  for (auto& p : out.opacity) p.x = map(p.x);
  for (auto& p : out.color) p.x = map(p.x);
  return out;
}

TransferFunction scaledOpacity(const TransferFunction& tf, double factor) {
  TransferFunction out = tf;
  for (auto& p : out.opacity) p.a = std::clamp(p.a * std::max(factor, 0.0), 0.0, 1.0);
  return out;
}

int pickOpacityPoint(const TransferFunction& tf, double x, double a, double unitsPerPixelX,
                     double opacityPerPixel, double radiusPixels) {
  int best = -1;
  double bestDistance = radiusPixels;
  for (int i = 0; i < int(tf.opacity.size()); ++i) {
    double dx = (tf.opacity[i].x - x) / unitsPerPixelX;
    double dy = (tf.opacity[i].a - a) / opacityPerPixel;
    double d = std::hypot(dx, dy);
    if (d <= bestDistance) bestDistance = d, best = i;
  }
  return best;
}

int pickColorPoint(const TransferFunction& tf, double x, double unitsPerPixelX,
                   double radiusPixels) {
  int best = -1;
  double bestDistance = radiusPixels;
  for (int i = 0; i < int(tf.color.size()); ++i) {
    double d = std::abs(tf.color[i].x - x) / unitsPerPixelX;
    if (d <= bestDistance) bestDistance = d, best = i;
  }
  return best;
}

}  // namespace volray::view
