#include "core/slice.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <thread>

#include "core/layers.hpp"
#include "core/transfer_function.hpp"

namespace volray {

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
// A sample whose stencil weighs a non-finite voxel: no finite value is infinite (finalize
// replaced them), so +inf tells masked from outside (NaN).
constexpr float kMasked = std::numeric_limits<float>::infinity();

// The world directions a plane's grid wants (CONTRACT §15's table).
SliceFrame worldFrame(SlicePlane plane, SliceConvention convention) {
  double lr = convention == SliceConvention::radiological ? 1 : -1;
  switch (plane) {
    case SlicePlane::axial:
      return {{lr, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    case SlicePlane::coronal:
      return {{lr, 0, 0}, {0, 0, -1}, {0, 1, 0}};
    case SlicePlane::sagittal:
      break;
  }
  return {{0, 1, 0}, {0, 0, -1}, {1, 0, 0}};
}

// The volume's index axis nearest to `want` among those not yet taken, signed toward it.
glm::dvec3 nearestAxis(const Volume& v, const glm::dvec3& want, bool taken[3]) {
  int best = -1;
  for (int a = 0; a < 3; ++a)
    if (!taken[a] && (best < 0 || std::abs(glm::dot(v.direction[a], want)) >
                                      std::abs(glm::dot(v.direction[best], want))))
      best = a;
  taken[best] = true;
  glm::dvec3 d = v.direction[best];
  return glm::dot(d, want) < 0 ? -d : d;
}

}  // namespace

SliceViews parseSliceViews(JsonFields f) {
  SliceViews s;
  s.layout = f.enumeration<ViewLayout>("layout").value_or(s.layout);
  s.convention = f.enumeration<SliceConvention>("convention").value_or(s.convention);
  s.align = f.enumeration<SliceAlign>("align").value_or(s.align);
  if (auto c = f.vec3("crosshair")) {
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite((*c)[k])) f.fail("crosshair", "must be three finite numbers (mm)");
    s.crosshair = *c;
  }
  auto window = f.number("window"), level = f.number("level");
  if (window.has_value() != level.has_value())
    f.fail(window ? "window" : "level", std::string("needs \"") + (window ? "level" : "window") +
                                            "\" too: a window is its width and its centre");
  if (window) {
    if (!(*window > 0 && std::isfinite(*window)))
      f.fail("window", "must be a positive width in data units");
    if (!std::isfinite(*level)) f.fail("level", "must be a finite value");
    s.windowLevel = WindowLevel{*window, *level};
  }
  s.tfColors = f.boolean("tf_colors").value_or(false);
  s.planesIn3d = f.boolean("planes_in_3d").value_or(true);
  f.finish();
  return s;
}

Json sliceViewsJson(const SliceViews& s) {
  Json j = {{"layout", toString(s.layout)},
            {"convention", toString(s.convention)},
            {"align", toString(s.align)},
            {"tf_colors", s.tfColors},
            {"planes_in_3d", s.planesIn3d}};
  if (s.crosshair) j["crosshair"] = vec3Json(*s.crosshair);
  if (s.windowLevel) j["window"] = s.windowLevel->window, j["level"] = s.windowLevel->level;
  return j;
}

SliceFrame sliceFrame(SlicePlane plane, SliceConvention convention, SliceAlign align,
                      const Volume& volume) {
  SliceFrame want = worldFrame(plane, convention);
  if (align == SliceAlign::world) return want;
  // The normal first (the plane the user asked for), then the in-plane axes.
  bool taken[3] = {false, false, false};
  SliceFrame f;
  f.normal = nearestAxis(volume, want.normal, taken);
  f.right = nearestAxis(volume, want.right, taken);
  f.down = nearestAxis(volume, want.down, taken);
  return f;
}

SliceExtent sliceExtent(const Volume& volume, const SliceFrame& frame) {
  glm::dvec3 last = glm::dvec3(volume.dims - 1);
  SliceExtent e;
  bool first = true;
  for (const glm::dvec3& corner : boxCorners(glm::dvec3(0.0), last)) {
    glm::dvec3 p = volume.worldFromIndex(corner);
    glm::dvec3 along(glm::dot(p, frame.right), glm::dot(p, frame.down), glm::dot(p, frame.normal));
    glm::dvec2* axes[3] = {&e.right, &e.down, &e.normal};
    for (int a = 0; a < 3; ++a) {
      if (first) *axes[a] = glm::dvec2(along[a]);
      axes[a]->x = std::min(axes[a]->x, along[a]);
      axes[a]->y = std::max(axes[a]->y, along[a]);
    }
    first = false;
  }
  return e;
}

double centrePosition(const Volume& volume, const SliceFrame& frame) {
  glm::dvec2 n = sliceExtent(volume, frame).normal;
  return 0.5 * (n.x + n.y);
}

std::vector<double> evenlySpacedPositions(const Volume& volume, const SliceFrame& frame,
                                          int count) {
  glm::dvec2 n = sliceExtent(volume, frame).normal;
  std::vector<double> at;
  for (int k = 0; k < count; ++k) at.push_back(n.x + (k + 0.5) / count * (n.y - n.x));
  return at;
}

SliceGrid sliceGrid(const Volume& volume, SlicePlane plane, const SliceFrame& frame,
                    double position, const SliceFit& fit) {
  SliceExtent e = sliceExtent(volume, frame);
  double spanU = e.right.y - e.right.x, spanV = e.down.y - e.down.x;
  SliceGrid g;
  g.plane = plane;
  g.frame = frame;
  g.pixelMm = volume.smallestSpacing();
  if (fit.size.x > 0 && fit.size.y > 0) {
    g.width = fit.size.x, g.height = fit.size.y;
    // Pixel centres span the extent on the tighter axis; the other is centred in its margin.
    double p = std::max(spanU / std::max(g.width - 1, 1), spanV / std::max(g.height - 1, 1));
    if (p > 0) g.pixelMm = p;
  } else {
    // Centres on the extent's ends when it is a whole number of pixels (an axis-aligned
    // volume's voxel centres), 1e-6 of a pixel forgiven.
    // Capped before the conversion (a 1e-9 mm spacing beside a 500 mm extent): the callers
    // refuse an image past their pixel limit.
    auto pixels = [&](double span) {
      return int(std::min(std::floor(span / g.pixelMm + 1e-6), double(1 << 24))) + 1;
    };
    g.width = pixels(spanU), g.height = pixels(spanV);
  }
  g.pixelMm /= fit.zoom;
  double cu = 0.5 * (e.right.x + e.right.y) + fit.pan.x;
  double cv = 0.5 * (e.down.x + e.down.y) + fit.pan.y;
  double u0 = cu - 0.5 * (g.width - 1) * g.pixelMm, v0 = cv - 0.5 * (g.height - 1) * g.pixelMm;
  g.first = u0 * frame.right + v0 * frame.down + position * frame.normal;
  return g;
}

namespace {

// Trilinear in index coordinates (CONTRACT §1: voxel centres at integers), NaN outside
// [0, dims - 1] (1e-6 of a voxel forgiven) or where a voxel of non-zero weight is not
// finite. `valueAt(n)` reads voxel n; an axis of one voxel takes no neighbour.
template <class ValueAt>
float trilinear(const Volume& v, const glm::dvec3& x, const ValueAt& valueAt) {
  constexpr double eps = 1e-6;
  const glm::ivec3& d = v.dims;
  if (!(x.x >= -eps && x.x <= d.x - 1 + eps && x.y >= -eps && x.y <= d.y - 1 + eps && x.z >= -eps &&
        x.z <= d.z - 1 + eps))
    return kNaN;
  // Truncation is the floor here: x > -1.
  int i = std::clamp(int(x.x), 0, std::max(d.x - 2, 0));
  int j = std::clamp(int(x.y), 0, std::max(d.y - 2, 0));
  int k = std::clamp(int(x.z), 0, std::max(d.z - 2, 0));
  float fx = d.x > 1 ? float(std::clamp(x.x - i, 0.0, 1.0)) : 0.0f;
  float fy = d.y > 1 ? float(std::clamp(x.y - j, 0.0, 1.0)) : 0.0f;
  float fz = d.z > 1 ? float(std::clamp(x.z - k, 0.0, 1.0)) : 0.0f;
  std::size_t sy = std::size_t(d.x), sz = std::size_t(d.x) * d.y;
  std::size_t n = (std::size_t(k) * d.y + j) * d.x + i;
  std::size_t ox = d.x > 1, oy = d.y > 1 ? sy : 0, oz = d.z > 1 ? sz : 0;
  if (!v.finite.empty()) {
    const std::uint8_t* ok = v.finite.data();
    for (int c = 0; c < 8; ++c) {
      float w = ((c & 1) ? fx : 1 - fx) * ((c & 2) ? fy : 1 - fy) * ((c & 4) ? fz : 1 - fz);
      if (w != 0 && !ok[n + ((c & 1) ? ox : 0) + ((c & 2) ? oy : 0) + ((c & 4) ? oz : 0)])
        return kMasked;
    }
  }
  auto lerp = [](float a, float b, float t) { return a + t * (b - a); };
  float c00 = lerp(valueAt(n), valueAt(n + ox), fx);
  float c10 = lerp(valueAt(n + oy), valueAt(n + oy + ox), fx);
  float c01 = lerp(valueAt(n + oz), valueAt(n + oz + ox), fx);
  float c11 = lerp(valueAt(n + oz + oy), valueAt(n + oz + oy + ox), fx);
  return lerp(lerp(c00, c10, fy), lerp(c01, c11, fy), fz);
}

template <class ValueAt>
void resliceRows(const Volume& v, const SliceGrid& g, int rowBegin, int rowEnd,
                 const ValueAt& valueAt, float offset, float* out) {
  // The index point is affine in (c, r): one start and two steps.
  glm::dvec3 start = v.indexFromWorld(g.first);
  glm::dvec3 perCol = (glm::transpose(v.direction) * (g.pixelMm * g.frame.right)) / v.spacing;
  glm::dvec3 perRow = (glm::transpose(v.direction) * (g.pixelMm * g.frame.down)) / v.spacing;
  for (int r = rowBegin; r < rowEnd; ++r) {
    glm::dvec3 x = start + double(r) * perRow;
    float* row = out + std::size_t(r) * g.width;
    for (int c = 0; c < g.width; ++c, x += perCol) row[c] = trilinear(v, x, valueAt) + offset;
  }
}

}  // namespace

std::vector<float> reslice(const Volume& volume, const SliceGrid& grid) {
  std::vector<float> out(std::size_t(grid.width) * grid.height);
  auto rows = [&](int begin, int end) {
    if (volume.compact()) {  // codes interpolated as they are, their origin added after
      const std::uint16_t* codes = volume.codes.data();
      resliceRows(
          volume, grid, begin, end, [=](std::size_t n) { return float(codes[n]); },
          float(volume.codeOrigin), out.data());
    } else {
      const float* values = volume.values.data();
      resliceRows(
          volume, grid, begin, end, [=](std::size_t n) { return values[n]; }, 0.0f, out.data());
    }
  };
  // Two halves on two threads when there is enough work.
  if (std::size_t(grid.width) * grid.height < 32768 || std::thread::hardware_concurrency() < 2) {
    rows(0, grid.height);
  } else {
    int half = grid.height / 2;
    std::thread other(rows, half, grid.height);
    rows(0, half);
    other.join();
  }
  return out;
}

float sampleTrilinear(const Volume& volume, const glm::dvec3& world) {
  return trilinear(volume, volume.indexFromWorld(world),
                   [&](std::size_t n) { return volume.value(n); });
}

WindowLevel defaultWindowLevel(const Volume& volume) {
  Histogram h = volume.histogram(1024);
  double lo = h.percentile(0.005), hi = h.percentile(0.995);
  if (!(hi > lo)) lo = volume.minValue, hi = volume.maxValue;
  if (!(hi > lo)) hi = lo + 1;  // a constant volume: its value mid-grey
  return {hi - lo, 0.5 * (lo + hi)};
}

namespace {
struct NamedWindow {
  const char* name;
  WindowLevel wl;
};
// 3D Slicer's CT presets (Volumes module) for brain, bone and lung; soft tissue the
// radiology standard W 400 / L 40.
constexpr NamedWindow kWindowPresets[] = {{"brain", {100, 50}},
                                          {"bone", {1000, 400}},
                                          {"lung", {1400, -500}},
                                          {"soft-tissue", {400, 40}}};
}  // namespace

std::optional<WindowLevel> windowPreset(const std::string& name) {
  for (const auto& p : kWindowPresets)
    if (name == p.name) return p.wl;
  return std::nullopt;
}

std::vector<std::string> windowPresetNames() {
  std::vector<std::string> names;
  for (const auto& p : kWindowPresets) names.emplace_back(p.name);
  return names;
}

Image sliceImage(const std::vector<float>& values, const SliceGrid& grid, const WindowLevel& wl,
                 const TransferFunction* tf) {
  Image image(grid.width, grid.height);
  double lo = wl.level - 0.5 * wl.window;
  for (std::size_t n = 0; n < values.size() && n < image.pixels.size(); ++n) {
    float v = values[n];
    if (!std::isfinite(v)) {  // outside black; masked in the TF's NaN colour, else black
      glm::dvec3 c = std::isinf(v) && tf && tf->nanColor ? *tf->nanColor : glm::dvec3(0.0);
      image.pixels[n] = glm::vec4(glm::vec3(c), 1);
      continue;
    }
    glm::dvec3 rgb(std::clamp((v - lo) / wl.window, 0.0, 1.0));
    if (tf) {
      double a = std::clamp(tf->opacityAt(v), 0.0, 1.0);
      rgb = (1 - a) * rgb + a * tf->colorAt(v);
    }
    image.pixels[n] = glm::vec4(glm::vec3(rgb), 1);
  }
  return image;
}

void overlaySlice(Image& image, const SliceGrid& grid, const std::vector<SliceOverlay>& overlays) {
  for (const SliceOverlay& o : overlays) {
    const FrameLayer& layer = *o.layer;
    const Volume& v = *layer.volume;
    for (int r = 0; r < grid.height && r < image.height; ++r)
      for (int c = 0; c < grid.width && c < image.width; ++c) {
        glm::dvec3 world = grid.worldAt(c, r);
        glm::dvec3 color(0.0);
        double a = 0;
        if (layer.isLabels) {
          glm::dvec3 x = v.indexFromWorld(world);
          if (!insideVoxelBox(v, x)) continue;
          const LabelEntry* e = layer.labels.find(labelAt(v, x, layer.interpolation).label);
          if (e && e->visible) color = e->color, a = e->opacity;
        } else if (float value = sampleTrilinear(v, world); std::isfinite(value)) {
          color = layer.tf.colorAt(value), a = std::clamp(layer.tf.opacityAt(value), 0.0, 1.0);
        }
        a *= std::clamp(o.opacity, 0.0, 1.0);
        if (a <= 0) continue;
        glm::vec4& p = image.at(c, r);
        p = glm::vec4(glm::mix(glm::dvec3(p), color, a), p.a);
      }
  }
}

namespace {
char letterOf(const glm::dvec3& d) {
  int a = 0;
  for (int k = 1; k < 3; ++k)
    if (std::abs(d[k]) > std::abs(d[a])) a = k;
  const char positive[3] = {'L', 'P', 'S'}, negative[3] = {'R', 'A', 'I'};
  return d[a] >= 0 ? positive[a] : negative[a];
}
}  // namespace

SliceLetters sliceLetters(const SliceFrame& f) {
  return {letterOf(-f.right), letterOf(f.right), letterOf(-f.down), letterOf(f.down)};
}

std::string slicePositionText(const SliceGrid& grid, SliceAlign align) {
  char text[96];
  if (align == SliceAlign::world) {
    const char* axis[3] = {"x", "y", "z"};
    int a = 0;
    for (int k = 1; k < 3; ++k)
      if (std::abs(grid.frame.normal[k]) > std::abs(grid.frame.normal[a])) a = k;
    std::snprintf(text, sizeof text, "%s %s = %.1f mm", toString(grid.plane), axis[a],
                  grid.position());
  } else {
    std::snprintf(text, sizeof text, "%s %.1f mm", toString(grid.plane), grid.position());
  }
  return text;
}

void addSliceAnnotations(Figure& figure, const SliceGrid& g, SliceAlign align, int x0, int y0,
                         bool letters) {
  int font = std::clamp(std::min(g.width, g.height) / 20, 10, 24), pad = font / 2 + 2;
  const glm::dvec3 ink(1.0, 0.85, 0.3);  // amber: legible on grey and on TF colours
  double w = g.width, h = g.height;
  if (w < 12 * font || h < 6 * font) return;  // a tile too small to hold them legibly
  if (letters) {
    SliceLetters l = sliceLetters(g.frame);
    figure.texts.push_back({{x0 + pad, y0 + 0.5 * h}, {l.left}, font, TextAlign::left, ink});
    figure.texts.push_back({{x0 + w - pad, y0 + 0.5 * h}, {l.right}, font, TextAlign::right, ink});
    figure.texts.push_back(
        {{x0 + 0.5 * w, y0 + pad + 0.5 * font}, {l.top}, font, TextAlign::center, ink});
    figure.texts.push_back(
        {{x0 + 0.5 * w, y0 + h - pad - 0.5 * font}, {l.bottom}, font, TextAlign::center, ink});
  }
  // The position at the top left, a line lower where it would reach the top letter (about
  // 0.6 em a character).
  std::string position = slicePositionText(g, align);
  double below = letters && pad + 0.6 * font * position.size() > 0.5 * w - font ? 1.3 * font : 0;
  figure.texts.push_back({{x0 + pad, y0 + pad + 0.5 * font + below},
                          position,
                          std::max(font - 2, 10),
                          TextAlign::left,
                          ink});
  // A round length near a fifth of the width, at the bottom right.
  double mm = roundLength(0.2 * w * g.pixelMm), px = mm / g.pixelMm;
  if (px < 4) return;
  double xr = x0 + w - pad, xl = xr - px, yb = y0 + h - pad, t = std::max(2, font / 6);
  figure.polygons.push_back({{{xl, yb - t}, {xr, yb - t}, {xr, yb}, {xl, yb}}, glm::dvec4(ink, 1)});
  char text[32];
  std::snprintf(text, sizeof text, "%g mm", mm);
  figure.texts.push_back({{0.5 * (xl + xr), yb - t - 0.6 * font},
                          text,
                          std::max(font - 4, 10),
                          TextAlign::center,
                          ink});
}

}  // namespace volray
