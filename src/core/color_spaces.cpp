#include "core/color_spaces.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <numbers>

namespace volray {

namespace {
constexpr double kPi = std::numbers::pi;
// CIE XYZ of the D65 white, the reference of vtkMath's Lab.
constexpr glm::dvec3 kWhite(0.9505, 1.000, 1.089);
}  // namespace

std::optional<ColorSpace> colorSpaceFromName(const std::string& name) {
  std::string n;
  for (char c : name) n += char(std::tolower(static_cast<unsigned char>(c)));
  if (n == "rgb") return ColorSpace::rgb;
  if (n == "hsv") return ColorSpace::hsv;
  if (n == "lab" || n == "cielab") return ColorSpace::lab;
  if (n == "diverging") return ColorSpace::diverging;
  if (n == "step") return ColorSpace::step;
  return std::nullopt;
}

const char* colorSpaceName(ColorSpace space) {
  switch (space) {
    case ColorSpace::rgb:
      return "RGB";
    case ColorSpace::hsv:
      return "HSV";
    case ColorSpace::lab:
      return "Lab";
    case ColorSpace::diverging:
      return "Diverging";
    case ColorSpace::step:
      break;
  }
  return "Step";
}

// vtkMath::RGBToXYZ / XYZToLab: the sRGB curve undone, the D65 matrix, the CIE cube root.
glm::dvec3 rgbToLab(const glm::dvec3& rgb) {
  glm::dvec3 c;
  for (int k = 0; k < 3; ++k)
    c[k] = rgb[k] > 0.04045 ? std::pow((rgb[k] + 0.055) / 1.055, 2.4) : rgb[k] / 12.92;
  glm::dvec3 xyz(c.r * 0.4124 + c.g * 0.3576 + c.b * 0.1805,
                 c.r * 0.2126 + c.g * 0.7152 + c.b * 0.0722,
                 c.r * 0.0193 + c.g * 0.1192 + c.b * 0.9505);
  glm::dvec3 f;
  for (int k = 0; k < 3; ++k) {
    double v = xyz[k] / kWhite[k];
    f[k] = v > 0.008856 ? std::cbrt(v) : 7.787 * v + 16.0 / 116.0;
  }
  return {116 * f.y - 16, 500 * (f.x - f.y), 200 * (f.y - f.z)};
}

// vtkMath::LabToXYZ / XYZToRGB, clipped as VTK clips: scaled down by the largest channel
// over 1, negatives to 0.
glm::dvec3 labToRgb(const glm::dvec3& lab) {
  double fy = (lab.x + 16) / 116;
  glm::dvec3 f(lab.y / 500 + fy, fy, fy - lab.z / 200), xyz;
  for (int k = 0; k < 3; ++k) {
    double cube = f[k] * f[k] * f[k];
    xyz[k] = kWhite[k] * (cube > 0.008856 ? cube : (f[k] - 16.0 / 116.0) / 7.787);
  }
  glm::dvec3 c(xyz.x * 3.2406 + xyz.y * -1.5372 + xyz.z * -0.4986,
               xyz.x * -0.9689 + xyz.y * 1.8758 + xyz.z * 0.0415,
               xyz.x * 0.0557 + xyz.y * -0.2040 + xyz.z * 1.0570);
  for (int k = 0; k < 3; ++k)
    c[k] = c[k] > 0.0031308 ? 1.055 * std::pow(c[k], 1 / 2.4) - 0.055 : 12.92 * c[k];
  double top = std::max({c.r, c.g, c.b});
  if (top > 1) c /= top;
  return glm::max(c, glm::dvec3(0.0));
}

// Hue, saturation, value in [0, 1] (vtkMath::RGBToHSV).
glm::dvec3 rgbToHsv(const glm::dvec3& rgb) {
  double hi = std::max({rgb.r, rgb.g, rgb.b}), lo = std::min({rgb.r, rgb.g, rgb.b});
  double range = hi - lo, h = 0;
  if (range > 0) {
    if (hi == rgb.r)
      h = (rgb.g - rgb.b) / range;
    else if (hi == rgb.g)
      h = 2 + (rgb.b - rgb.r) / range;
    else
      h = 4 + (rgb.r - rgb.g) / range;
    h /= 6;
    if (h < 0) h += 1;
  }
  return {h, hi > 0 ? range / hi : 0, hi};
}

glm::dvec3 hsvToRgb(const glm::dvec3& hsv) {
  double h = 6 * (hsv.x - std::floor(hsv.x)), s = hsv.y, v = hsv.z;
  int sector = std::min(int(h), 5);
  double f = h - sector, p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  const glm::dvec3 sectors[6] = {{v, t, p}, {q, v, p}, {p, v, t}, {p, q, v}, {t, p, v}, {v, p, q}};
  return sectors[sector];
}

namespace {

// Moreland's Msh: the polar form of Lab (magnitude, the angle from the L axis, hue).
glm::dvec3 labToMsh(const glm::dvec3& lab) {
  double m = glm::length(lab), s = m > 0.001 ? std::acos(lab.x / m) : 0.0;
  return {m, s, s > 0.001 ? std::atan2(lab.z, lab.y) : 0.0};
}
glm::dvec3 mshToLab(const glm::dvec3& msh) {
  return {msh.x * std::cos(msh.y), msh.x * std::sin(msh.y) * std::cos(msh.z),
          msh.x * std::sin(msh.y) * std::sin(msh.z)};
}
double angleDiff(double a, double b) {
  double d = std::fmod(std::abs(a - b), 2 * kPi);
  return d > kPi ? 2 * kPi - d : d;
}
// A hue for an unsaturated end that keeps the perceived change even (Moreland §4).
double adjustHue(const glm::dvec3& msh, double unsaturatedM) {
  if (msh.x >= unsaturatedM - 0.1) return msh.z;
  double spin =
      msh.y * std::sqrt(unsaturatedM * unsaturatedM - msh.x * msh.x) / (msh.x * std::sin(msh.y));
  return msh.z > -0.3 * kPi ? msh.z + spin : msh.z - spin;  // away from 0, except purples
}

glm::dvec3 diverging(const glm::dvec3& a, const glm::dvec3& b, double t) {
  glm::dvec3 m1 = labToMsh(rgbToLab(a)), m2 = labToMsh(rgbToLab(b));
  // Two saturated colours of distant hues: through white (M at least 88) at the middle.
  if (m1.y > 0.05 && m2.y > 0.05 && angleDiff(m1.z, m2.z) > 0.33 * kPi) {
    double mid = std::max({m1.x, m2.x, 88.0});
    if (t < 0.5)
      m2 = {mid, 0, 0}, t = 2 * t;
    else
      m1 = {mid, 0, 0}, t = 2 * t - 1;
  }
  if (m1.y < 0.05 && m2.y > 0.05)
    m1.z = adjustHue(m2, m1.x);
  else if (m2.y < 0.05 && m1.y > 0.05)
    m2.z = adjustHue(m1, m2.x);
  return labToRgb(mshToLab((1 - t) * m1 + t * m2));
}

}  // namespace

glm::dvec3 interpolateColor(ColorSpace space, const glm::dvec3& a, const glm::dvec3& b, double t) {
  switch (space) {
    case ColorSpace::rgb:
      return glm::mix(a, b, t);
    case ColorSpace::step:
      return a;
    case ColorSpace::lab:
      return labToRgb(glm::mix(rgbToLab(a), rgbToLab(b), t));
    case ColorSpace::hsv: {
      glm::dvec3 h1 = rgbToHsv(a), h2 = rgbToHsv(b);
      // The shorter way round the hue circle (HSVWrap).
      if (h2.x - h1.x > 0.5) h1.x += 1;
      if (h1.x - h2.x > 0.5) h2.x += 1;
      return hsvToRgb(glm::mix(h1, h2, t));
    }
    case ColorSpace::diverging:
      break;
  }
  return diverging(a, b, t);
}

std::vector<ColorPoint> bakeColorSpace(ColorSpace space, const std::vector<ColorPoint>& nodes) {
  if (space == ColorSpace::rgb || nodes.size() < 2) return nodes;
  std::vector<ColorPoint> out;
  for (std::size_t k = 0; k + 1 < nodes.size(); ++k) {
    const ColorPoint &a = nodes[k], &b = nodes[k + 1];
    if (space == ColorSpace::step) {  // a's colour up to b, then b's: a step at b.x
      if (k == 0) out.push_back(a);
      if (b.x > a.x) out.push_back({b.x, a.rgb});
      out.push_back(b);
      continue;
    }
    int n = b.x > a.x ? kBakedPerSpan : 1;  // a step between two nodes at one x stays one
    for (int i = k == 0 ? 0 : 1; i <= n; ++i) {
      double t = double(i) / n;
      glm::dvec3 c = i == 0 ? a.rgb : i == n ? b.rgb : interpolateColor(space, a.rgb, b.rgb, t);
      out.push_back({a.x + t * (b.x - a.x), c});
    }
  }
  return out;
}

}  // namespace volray
