#include "core/figure.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "core/error.hpp"
#include "core/frame.hpp"
#include "core/scene.hpp"

namespace volray {

double roundLength(double x) {
  double decade = std::pow(10.0, std::floor(std::log10(x)));
  for (double m : {5.0, 2.0, 1.0})
    if (m * decade <= x) return m * decade;
  return decade;
}

namespace {

// The sizes every part is laid out by, from the font size: a band of 5.5 text heights
// (or 18 % of the image height) holds the marker, the colour bar and the scale bar.
struct Metrics {
  int font, pad, band, labelBand;
};

Metrics metricsOf(const Annotations& a, int height) {
  Metrics m;
  m.font = a.fontSize.value_or(std::clamp(int(std::lround(height / 32.0)), 10, 32));
  m.pad = std::max(2, m.font / 2);
  bool bottom = a.orientationMarker != MarkerStyle::none || a.colorBar || a.scaleBar;
  m.band = bottom ? std::max(int(std::lround(5.5 * m.font)), int(std::lround(0.18 * height))) : 0;
  m.labelBand = a.label.empty() ? 0 : 2 * m.font;
  return m;
}

std::string format(const char* spec, double v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, spec, v);
  return buf;
}

// A rectangle as a polygon.
FigurePolygon box(double x0, double y0, double x1, double y1, glm::dvec4 color) {
  return {{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}, color};
}

// A line of width w as a quad.
FigurePolygon line(glm::dvec2 a, glm::dvec2 b, double w, glm::dvec4 color) {
  glm::dvec2 d = b - a;
  double len = glm::length(d);
  glm::dvec2 n = len > 0 ? glm::dvec2(-d.y, d.x) / len * (0.5 * w) : glm::dvec2(0.5 * w, 0);
  if (len == 0) d = glm::dvec2(0, 0.5 * w);
  return {{a + n, b + n, b - n, a - n}, color};
}

void drawCube(Figure& fig, const Camera& cam, glm::dvec2 c, double half, int font, glm::dvec3 ink) {
  glm::dvec3 r = cam.right(), u = cam.up();
  auto project = [&](const glm::dvec3& p) { return c + half * glm::dvec2(dot(p, r), -dot(p, u)); };
  for (const MarkerLetter& face : markerLetters(cam)) {
    if (face.towardViewer <= 1e-6) continue;  // faces away: hidden by the cube
    // The face's corners: its normal plus the four sign pairs of the other two axes.
    glm::dvec3 n = face.world, e1 = n.x != 0 ? glm::dvec3(0, 1, 0) : glm::dvec3(1, 0, 0);
    glm::dvec3 e2 = glm::cross(n, e1);
    std::vector<glm::dvec2> corners;
    for (auto [s, t] : std::array<std::pair<int, int>, 4>{{{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}})
      corners.push_back(project(n + double(s) * e1 + double(t) * e2));
    double shade = 0.35 + 0.55 * face.towardViewer;
    fig.polygons.push_back({corners, glm::dvec4(0.28 * shade, 0.40 * shade, 0.62 * shade, 1)});
    for (int k = 0; k < 4; ++k)
      fig.polygons.push_back(line(corners[k], corners[(k + 1) % 4], 1.2, glm::dvec4(ink * 0.8, 1)));
    if (face.towardViewer > 0.3)
      fig.texts.push_back({project(n), std::string(1, face.letter),
                           int(std::lround(font * (0.8 + 0.5 * face.towardViewer))),
                           TextAlign::center, ink});
  }
}

void drawAxes(Figure& fig, const Camera& cam, glm::dvec2 c, double radius, int font,
              glm::dvec3 ink) {
  std::vector<MarkerLetter> letters = markerLetters(cam);
  std::sort(letters.begin(), letters.end(), [](const MarkerLetter& a, const MarkerLetter& b) {
    return a.towardViewer < b.towardViewer;
  });
  for (const MarkerLetter& m : letters) {
    // VTK's axis colours (x red, y green, z blue); the negative half darker.
    glm::dvec3 axis = glm::abs(m.world) * glm::dvec3(0.9, 0.75, 0.95) + 0.15;
    bool positive = m.world.x + m.world.y + m.world.z > 0;
    glm::dvec3 color = positive ? axis : axis * 0.55;
    double width = std::max(2.0, font / 6.0);
    fig.polygons.push_back(line(c, c + 0.75 * radius * m.screen, width, glm::dvec4(color, 1)));
    double near = 0.5 + 0.5 * m.towardViewer;  // letters behind are dimmer
    fig.texts.push_back({c + radius * m.screen, std::string(1, m.letter), font, TextAlign::center,
                         ink * (0.45 + 0.55 * near)});
  }
}

void layoutMarker(Figure& fig, const Annotations& a, const FigureInputs& in, FigureRect r,
                  const Metrics& m, glm::dvec3 ink) {
  glm::dvec2 c(0.5 * (r.x0 + r.x1), 0.5 * (r.y0 + r.y1));
  double size = std::min(r.x1 - r.x0, r.y1 - r.y0);
  if (a.orientationMarker == MarkerStyle::cube)
    drawCube(fig, in.camera, c, 0.22 * size, m.font, ink);
  else
    drawAxes(fig, in.camera, c, 0.5 * size - 0.6 * m.font, m.font, ink);
  fig.regions["orientation_marker"] = r;
}

void layoutColorBar(Figure& fig, const FigureInputs& in, const std::string& units, FigureRect r,
                    const Metrics& m, glm::dvec3 ink) {
  if (!in.tf) throw Error("/annotations/color_bar", "no transfer function to show");
  int unitsWidth = units.empty() ? 0 : int(0.62 * m.font * double(units.size())) + m.pad;
  int x0 = r.x0 + m.pad + m.font, x1 = r.x1 - m.pad - unitsWidth - m.font;
  if (x1 - x0 < 4 * m.font)
    throw Error("/annotations/color_bar",
                "the image is too narrow for the colour bar (" + std::to_string(r.x1 - r.x0) +
                    " px left for it; make the image wider or the font smaller)");
  int rows = 2 * m.font, strip = std::max(4, (r.y1 - r.y0) / 7);
  int top = r.y0 + m.pad, plot = r.y1 - m.pad - rows - strip - top;
  double lo = in.tf->lowest(), hi = std::max(in.tf->highest(), lo + 1e-9);
  auto valueAt = [&](double x) { return lo + (x - x0) / double(x1 - x0) * (hi - lo); };
  // Colour and opacity over the range: each column's opacity as a filled height in its
  // colour over a dark box, and below it the colour alone.
  fig.polygons.push_back(
      box(x0, top, x1, top + plot, glm::dvec4(glm::mix(in.background, ink, 0.12), 1)));
  for (int x = x0; x < x1; ++x) {
    double v = valueAt(x + 0.5);
    glm::dvec3 color = in.tf->colorAt(v);
    double opacity = std::clamp(in.tf->opacityAt(v), 0.0, 1.0);
    if (opacity > 0)
      fig.polygons.push_back(
          box(x, top + plot * (1 - opacity), x + 1, top + plot, glm::dvec4(color, 1)));
    fig.polygons.push_back(box(x, top + plot, x + 1, top + plot + strip, glm::dvec4(color, 1)));
  }
  // Ticks at round values, as many as fit four characters apart.
  double step = roundLength((hi - lo) / std::max(1.0, (x1 - x0) / (4.5 * m.font)));
  for (double t = std::ceil(lo / step) * step; t <= hi + 1e-9 * step; t += step) {
    double x = x0 + (t - lo) / (hi - lo) * (x1 - x0);
    fig.polygons.push_back(box(x - 0.5, top + plot + strip, x + 0.5,
                               top + plot + strip + 0.3 * m.font, glm::dvec4(ink, 1)));
    fig.texts.push_back({{x, top + plot + strip + 0.35 * m.font + 0.6 * m.font},
                         format("%g", std::abs(t) < 1e-9 * step ? 0.0 : t),
                         m.font,
                         TextAlign::center,
                         ink});
  }
  // The opacity scale: 1 at the box's top (0 is its floor, where the colour strip starts).
  fig.texts.push_back({{x0 - 0.3 * m.font, top + 0.4 * m.font},
                       "1",
                       int(0.8 * m.font),
                       TextAlign::right,
                       ink * 0.8});
  if (!units.empty())
    fig.texts.push_back(
        {{x1 + m.font, top + plot + 0.5 * strip}, units, m.font, TextAlign::left, ink});
  fig.regions["color_bar"] = r;
}

void layoutScaleBar(Figure& fig, const Annotations& a, const FigureInputs& in, FigureRect r,
                    const Metrics& m, glm::dvec3 ink) {
  const Camera& cam = in.camera;
  double viewHeight = cam.parallel ? 2 * cam.parallelScale
                                   : 2 * glm::length(cam.focalPoint - cam.position) *
                                         std::tan(glm::radians(cam.viewAngle) / 2);
  double pxPerMm = in.height / viewHeight, room = r.x1 - r.x0 - 2 * m.pad;
  double mm = a.scaleBarLength.value_or(roundLength(0.8 * room / pxPerMm)), px = mm * pxPerMm;
  if (px > room)
    throw Error("/annotations/scale_bar_length",
                format("%g mm", mm) + " is " + format("%.0f", px) + " px here, wider than the " +
                    format("%.0f", room) + " px of its place: at most " +
                    format("%g mm", roundLength(room / pxPerMm)));
  if (px < 2)
    throw Error("/annotations/scale_bar_length",
                format("%g mm", mm) + " is under 2 px here: choose a longer length");
  double xr = r.x1 - m.pad, xl = xr - px, yc = 0.5 * (r.y0 + r.y1);
  double t = std::max(2.0, m.font / 5.0);
  fig.polygons.push_back(box(xl, yc - 0.5 * t, xr, yc + 0.5 * t, glm::dvec4(ink, 1)));
  for (double x : {xl, xr})
    fig.polygons.push_back(
        box(x - 0.5 * t, yc - 0.35 * m.font, x + 0.5 * t, yc + 0.35 * m.font, glm::dvec4(ink, 1)));
  // The length over the bar's middle, kept within the region (about 0.6 em a character).
  std::string text = format("%g mm", mm);
  double half = 0.35 * m.font * double(text.size());
  double x = std::clamp(0.5 * (xl + xr), r.x0 + m.pad + half, r.x1 - m.pad - half);
  fig.texts.push_back({{x, yc - 1.0 * m.font}, text, m.font, TextAlign::center, ink});
  // In perspective the length holds only at the focal point's depth: said so under the bar.
  if (!cam.parallel)
    fig.texts.push_back({{double(xr), yc + 1.0 * m.font},
                         "at the focal point",
                         int(0.8 * m.font),
                         TextAlign::right,
                         ink * 0.85});
  fig.regions["scale_bar"] = r;
}

}  // namespace

std::vector<MarkerLetter> markerLetters(const Camera& camera) {
  glm::dvec3 r = camera.right(), u = camera.up(), v = -camera.forward();
  const std::pair<char, glm::dvec3> ends[] = {{'L', {1, 0, 0}}, {'R', {-1, 0, 0}},
                                              {'P', {0, 1, 0}}, {'A', {0, -1, 0}},
                                              {'S', {0, 0, 1}}, {'I', {0, 0, -1}}};
  std::vector<MarkerLetter> out;
  for (const auto& [letter, d] : ends)
    out.push_back({letter, d, {dot(d, r), -dot(d, u)}, dot(d, v)});
  return out;
}

glm::ivec2 figureSize(const Annotations& a, int width, int height) {
  if (a.placement == AnnotationPlacement::overlay || !a.any()) return {width, height};
  Metrics m = metricsOf(a, height);
  return {width, height + m.band + m.labelBand};
}

Figure layoutFigure(const Annotations& a, const FigureInputs& in) {
  Metrics m = metricsOf(a, in.height);
  Figure fig;
  glm::ivec2 size = figureSize(a, in.width, in.height);
  fig.width = size.x;
  fig.height = size.y;
  fig.background = in.background;
  bool margin = a.placement == AnnotationPlacement::margin;
  fig.imageY = margin ? m.labelBand : 0;
  double luminance = glm::dot(in.background, glm::dvec3(0.2126, 0.7152, 0.0722));
  glm::dvec3 ink = a.color.value_or(glm::dvec3(luminance > 0.5 ? 0.0 : 1.0));
  int W = in.width, bandTop = margin ? m.labelBand + in.height : in.height - m.band;
  if (m.band > in.height || W < m.band || m.labelBand > in.height)
    throw Error("/annotations", "the image (" + std::to_string(W) + " x " +
                                    std::to_string(in.height) +
                                    ") is too small for its annotations");
  int left = 0, right = W;
  if (a.orientationMarker != MarkerStyle::none) {
    layoutMarker(fig, a, in, {0, bandTop, m.band, bandTop + m.band}, m, ink);
    left = m.band;
  }
  if (a.scaleBar) {
    // Room for "at the focal point" at 0.8 em under the bar (18 characters).
    right = W - std::max(W / 4, 10 * m.font);
    layoutScaleBar(fig, a, in, {right, bandTop, W, bandTop + m.band}, m, ink);
  }
  if (a.colorBar)
    layoutColorBar(fig, in, a.units.value_or(in.units), {left, bandTop, right, bandTop + m.band}, m,
                   ink);
  if (!a.label.empty()) {
    fig.texts.push_back(
        {{double(m.pad), 0.5 * m.labelBand}, in.label, m.font, TextAlign::left, ink});
    fig.regions["label"] = {0, 0, W, m.labelBand};
  }
  return fig;
}

Figure sceneFigure(const Scene& scene, const Frame& frame, const std::string& units,
                   const std::string& name, int index) {
  FigureInputs in;
  in.width = frame.width();
  in.height = frame.height();
  in.camera = frame.camera();
  in.tf = &frame.tf();
  in.units = units;
  in.background = frame.settings().background;
  in.label =
      expandLabel(scene.annotations.label, name, index, scene.labelFields(), "/annotations/label");
  return layoutFigure(scene.annotations, in);
}

}  // namespace volray
