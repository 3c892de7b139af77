#include "core/transfer_function.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include "core/embedded_presets.hpp"
#include "core/tf_formats.hpp"

namespace volray {

namespace {

// Index of the last point with x <= v (the later of two equal x), or -1 before the first.
template <class P>
long lastAtOrBelow(const std::vector<P>& points, double v) {
  auto it = std::upper_bound(points.begin(), points.end(), v,
                             [](double value, const P& p) { return value < p.x; });
  return long(it - points.begin()) - 1;
}

template <class P, class Get>
auto piecewiseLinear(const std::vector<P>& points, double v, Get get) {
  long k = lastAtOrBelow(points, v);
  if (k < 0) return get(points.front());
  if (k + 1 >= long(points.size())) return get(points.back());
  const P& p0 = points[k];
  const P& p1 = points[k + 1];  // p1.x > v >= p0.x, so the width is positive
  double w = (v - p0.x) / (p1.x - p0.x);
  return get(p0) * (1.0 - w) + get(p1) * w;
}

}  // namespace

glm::dvec3 TransferFunction::colorAt(double v) const {
  return piecewiseLinear(color, v, [](const ColorPoint& p) { return p.rgb; });
}

double TransferFunction::opacityAt(double v) const {
  return piecewiseLinear(opacity, v, [](const OpacityPoint& p) { return p.a; });
}

double TransferFunction::extinctionAt(double v) const {
  double a = opacityAt(v);
  if (a >= 1.0) return std::numeric_limits<double>::infinity();
  return -std::log1p(-a) / unitDistance;
}

namespace {

// Integrals over one linear piece of the opacity, [0, L] in u = v - start, where
// y = 1 - a runs linearly from y0 to y1: zeroth and first moments of -ln y.
struct PieceMoments {
  double m0, m1;
};

PieceMoments pieceMoments(double L, double y0, double y1) {
  const double inf = std::numeric_limits<double>::infinity();
  if (y0 <= 0 && y1 <= 0) return {inf, inf};
  y0 = std::max(y0, 0.0);
  y1 = std::max(y1, 0.0);
  double dy = y1 - y0, mean = 0.5 * (y0 + y1);
  if (std::abs(dy) <= 1e-4 * mean) {  // nearly constant: series in dy / mean
    return {-L * std::log(mean), -std::log(mean) * L * L / 2 - dy / mean * L * L / 12};
  }
  auto xlogx = [](double y) { return y > 0 ? y * std::log(y) : 0.0; };
  // With v = y: integral of ln v = v ln v - v; of v ln v = v^2 ln v / 2 - v^2 / 4.
  auto F = [&](double y) { return xlogx(y) - y; };
  auto G = [&](double y) { return 0.5 * y * xlogx(y) - 0.25 * y * y - y0 * (xlogx(y) - y); };
  double beta = dy / L;
  return {-(F(y1) - F(y0)) / beta, -(G(y1) - G(y0)) / (beta * beta)};
}

}  // namespace

// Cuts [v0, v1] at the opacity control points; on each piece a is linear. y = 1 - a at a
// piece's left end (opacityAt is right-continuous, so a step at a cut belongs to the
// piece on its right) and at its right end by linearity through the midpoint.
template <class Accumulate>
static void forEachOpacityPiece(const TransferFunction& tf, double v0, double v1, Accumulate acc) {
  std::vector<double> cuts = {v0};
  for (const auto& p : tf.opacity)
    if (p.x > v0 && p.x < v1) cuts.push_back(p.x);
  cuts.push_back(v1);
  for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
    double a = cuts[k], width = cuts[k + 1] - a;
    if (width <= 0) continue;
    double y0 = 1 - tf.opacityAt(a), ym = 1 - tf.opacityAt(a + 0.5 * width);
    acc(a, width, pieceMoments(width, y0, 2 * ym - y0));
  }
}

double TransferFunction::extinctionIntegral(double v0, double v1) const {
  double total = 0;
  forEachOpacityPiece(*this, v0, v1, [&](double, double, PieceMoments m) { total += m.m0; });
  return total / unitDistance;
}

double TransferFunction::extinctionMoment(double v0, double v1) const {
  double total = 0;
  forEachOpacityPiece(*this, v0, v1, [&](double start, double, PieceMoments m) {
    if (std::isinf(m.m0))
      total = m.m0;
    else
      total += m.m1 + (start - v0) * m.m0;
  });
  return total / unitDistance;
}

double TransferFunction::lowest() const {
  return std::min(color.front().x, opacity.front().x);
}
double TransferFunction::highest() const {
  return std::max(color.back().x, opacity.back().x);
}

std::vector<glm::vec4> TransferFunction::table(int n, double lo, double hi) const {
  std::vector<glm::vec4> out(n);
  for (int k = 0; k < n; ++k) {
    double x = n > 1 ? lo + (hi - lo) * k / (n - 1) : lo;
    out[k] = glm::vec4(glm::vec3(colorAt(x)), float(opacityAt(x)));
  }
  return out;
}

void TransferFunction::validate(const std::string& source, const std::string& pointer) const {
  auto fail = [&](const std::string& at, const std::string& what) {
    throw Error(source + ": " + pointer + at, what);
  };
  if (color.empty()) fail("/color", "needs at least one point");
  if (opacity.empty()) fail("/opacity", "needs at least one point");
  if (!(unitDistance > 0) || !std::isfinite(unitDistance))
    fail("/unit_distance", "must be positive and finite");
  auto checkX = [&](const std::string& at, double x, const double* previous) {
    if (!std::isfinite(x)) fail(at, "x is not finite");
    if (previous && x < *previous)
      fail(at, "x = " + std::to_string(x) +
                   " is below the previous point's x; points must be sorted by x");
  };
  for (std::size_t k = 0; k < color.size(); ++k) {
    const auto& p = color[k];
    std::string at = "/color/" + std::to_string(k);
    checkX(at, p.x, k > 0 ? &color[k - 1].x : nullptr);
    for (int c = 0; c < 3; ++c)
      if (!(p.rgb[c] >= 0 && p.rgb[c] <= 1)) fail(at, "colour components must be in [0, 1]");
  }
  for (std::size_t k = 0; k < opacity.size(); ++k) {
    const auto& p = opacity[k];
    std::string at = "/opacity/" + std::to_string(k);
    checkX(at, p.x, k > 0 ? &opacity[k - 1].x : nullptr);
    if (!(p.a >= 0 && p.a <= 1)) fail(at, "opacity " + std::to_string(p.a) + " is outside [0, 1]");
  }
}

TransferFunction TransferFunction::fromJson(JsonFields f, bool* normalized) {
  TransferFunction tf;
  auto points = [&](const char* key, std::size_t width) {
    const Json* j = f.take(key);
    if (!j) f.fail(key, "is required");
    if (!j->is_array()) f.fail(key, "expected an array of points");
    std::vector<std::vector<double>> out;
    for (std::size_t k = 0; k < j->size(); ++k) {
      const Json& p = (*j)[k];
      bool ok = p.is_array() && p.size() == width;
      if (ok)
        for (const auto& e : p) ok = ok && e.is_number();
      if (!ok)
        throw Error(f.source() + ": " + f.pathOf(key) + "/" + std::to_string(k),
                    "expected [x" + std::string(width == 4 ? ", r, g, b]" : ", a]"));
      out.push_back(p.get<std::vector<double>>());
    }
    return out;
  };
  for (auto& p : points("color", 4)) tf.color.push_back({p[0], {p[1], p[2], p[3]}});
  for (auto& p : points("opacity", 2)) tf.opacity.push_back({p[0], p[1]});
  if (auto u = f.number("unit_distance")) tf.unitDistance = *u;
  if (auto nan = f.vec3("nan_color")) {
    for (int k = 0; k < 3; ++k)
      if (!((*nan)[k] >= 0 && (*nan)[k] <= 1))
        f.fail("nan_color", "each channel must be in [0, 1]");
    tf.nanColor = *nan;
  }
  f.string("name");
  f.string("description");
  bool norm = f.boolean("normalized").value_or(false);
  if (normalized) *normalized = norm;
  f.finish();
  tf.validate(f.source(), f.pointer());
  return tf;
}

Json TransferFunction::toJson() const {
  Json c = Json::array(), o = Json::array();
  for (const auto& p : color) c.push_back({p.x, p.rgb.r, p.rgb.g, p.rgb.b});
  for (const auto& p : opacity) o.push_back({p.x, p.a});
  Json j = {{"color", c}, {"opacity", o}, {"unit_distance", unitDistance}};
  if (nanColor) j["nan_color"] = vec3Json(*nanColor);
  return j;
}

TransferFunction TransferFunction::rescaled(double lo, double hi) const {
  TransferFunction tf = *this;
  for (auto& p : tf.color) p.x = lo + p.x * (hi - lo);
  for (auto& p : tf.colorNodes) p.x = lo + p.x * (hi - lo);
  for (auto& p : tf.opacity) p.x = lo + p.x * (hi - lo);
  return tf;
}

std::vector<glm::vec4> TransferFunction::segmentTable(int n, double lo, double hi,
                                                      double length) const {
  std::vector<glm::vec4> texels = table(n, lo, hi);
  for (glm::vec4& t : texels) t.a = float(correctedOpacity(t.a, length, unitDistance));
  return texels;
}

TableFlatEnds flatEnds(const std::vector<glm::vec4>& table, double lo, double hi) {
  const int n = int(table.size());
  if (n < 2) return {std::numeric_limits<float>::max(), std::numeric_limits<float>::lowest()};
  int first = 0, last = n - 1;  // the last texel equal to texel 0, the first equal to the last
  while (first + 1 < n && table[first + 1] == table[0]) ++first;
  while (last > 0 && table[last - 1] == table[n - 1]) --last;
  const double h = (hi - lo) / (n - 1);
  return {lo + h * (first - 0.5), lo + h * (last + 0.5)};
}

double correctedOpacity(double a, double length, double unitDistance) {
  if (a >= 1.0) return 1.0;
  // 1 - (1 - a)^(l/u), written with expm1/log1p so tiny a keeps its precision.
  return -std::expm1(length / unitDistance * std::log1p(-a));
}

namespace {

TransferFunction parseTf(const std::string& text, const std::string& source, double lo, double hi) {
  Json j = parseJson(text, source);
  bool normalized = false;
  TransferFunction tf = TransferFunction::fromJson(JsonFields(j, source, ""), &normalized);
  return normalized ? tf.rescaled(lo, hi) : tf;
}

}  // namespace

std::vector<std::string> presetNames() {
  std::vector<std::string> names;
  for (const auto& [path, text] : embeddedPresets()) {
    std::string name = path.substr(path.rfind('/') + 1);
    names.push_back(name.substr(0, name.size() - 5));  // drop ".json"
  }
  return names;
}

bool isPreset(const std::string& name) {
  return embeddedPresets().count("presets/" + name + ".json") > 0;
}

TransferFunction preset(const std::string& name, double lo, double hi) {
  auto it = embeddedPresets().find("presets/" + name + ".json");
  if (it == embeddedPresets().end()) {
    std::string list;
    for (const auto& n : presetNames()) list += (list.empty() ? "" : ", ") + n;
    throw Error("transfer function",
                "\"" + name + "\" is neither a preset (" + list + ") nor a file");
  }
  return parseTf(std::string(it->second), "preset " + name, lo, hi);
}

TransferFunction loadTransferFunction(const std::string& nameOrPath, double lo, double hi,
                                      std::optional<Shading>* technique) {
  if (technique) technique->reset();
  if (isPreset(nameOrPath)) return preset(nameOrPath, lo, hi);
  std::error_code ec;  // not a file: the preset lookup says "neither a preset nor a file"
  if (!std::filesystem::exists(nameOrPath, ec)) return preset(nameOrPath, lo, hi);
  bool normalized = false;
  TransferFunction tf = readTransferFunctionFile(nameOrPath, &normalized, technique);
  return normalized ? tf.rescaled(lo, hi) : tf;
}

std::string defaultPresetFor(double minValue, double maxValue) {
  return (minValue <= -900 && maxValue >= 1000) ? "ct-bone" : "ramp";
}

std::vector<double> TransferFunction::controlValues() const {
  std::vector<double> x;
  for (const auto& c : color) x.push_back(c.x);
  for (const auto& point : opacity) x.push_back(point.x);
  std::sort(x.begin(), x.end());
  x.erase(std::unique(x.begin(), x.end()), x.end());
  return x;
}

}  // namespace volray
