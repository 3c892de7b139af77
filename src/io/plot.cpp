#include "io/plot.hpp"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "core/error.hpp"
#include "core/file_write.hpp"
#include "io/image_io.hpp"

namespace volray {

namespace {

using Color = std::array<float, 3>;
const Color kPalette[] = {{0.12f, 0.47f, 0.71f}, {1.0f, 0.5f, 0.05f},  {0.17f, 0.63f, 0.17f},
                          {0.84f, 0.15f, 0.16f}, {0.58f, 0.4f, 0.74f}, {0.55f, 0.34f, 0.29f},
                          {0.89f, 0.47f, 0.76f}, {0.5f, 0.5f, 0.5f}};

struct LogAxis {
  double lo, hi;  // decades
  int from, to;   // pixels
  double map(double v) const { return from + (std::log10(v) - lo) / (hi - lo) * (to - from); }
};

LogAxis axisFor(const std::vector<double>& values, int from, int to) {
  double mn = *std::min_element(values.begin(), values.end());
  double mx = *std::max_element(values.begin(), values.end());
  double lo = std::floor(std::log10(mn)), hi = std::ceil(std::log10(mx));
  if (hi <= lo) hi = lo + 1;
  return {lo, hi, from, to};
}

std::string decadeLabel(int e) {
  if (e >= 0 && e <= 4) return std::to_string(int(std::pow(10, e) + 0.5));
  if (e < 0 && e >= -3) {
    char buf[16];
    std::snprintf(buf, sizeof buf, "%.*f", -e, std::pow(10.0, e));
    return buf;
  }
  return "1e" + std::to_string(e);
}

}  // namespace

void writeScatterPlot(const std::string& path, const PlotSpec& spec,
                      const std::vector<PlotPoint>& points, const Alongside& alongside) {
  if (points.empty()) throw Error(path, "nothing to plot");
  for (const auto& p : points)
    if (!(p.x > 0) || !(p.y > 0)) throw Error(path, "log axes need positive values");
  namespace A = OIIO::ImageBufAlgo;
  const int W = spec.width, H = spec.height, left = 95, right = 30, top = 75, bottom = 75;
  OIIO::ImageBuf img(OIIO::ImageSpec(W, H, 3, OIIO::TypeDesc::FLOAT));
  const float white[3] = {1, 1, 1}, black[3] = {0, 0, 0}, grid[3] = {0.88f, 0.88f, 0.88f};
  A::fill(img, white);
  std::vector<double> xs, ys;
  for (const auto& p : points) xs.push_back(p.x), ys.push_back(p.y);
  LogAxis ax = axisFor(xs, left, W - right), ay = axisFor(ys, H - bottom, top);
  // Grid: decades, and 2 and 5 within them.
  for (int e = int(ax.lo); e <= int(ax.hi); ++e)
    for (double m : {1.0, 2.0, 5.0}) {
      double v = m * std::pow(10.0, e);
      if (std::log10(v) > ax.hi + 1e-9) break;
      int x = int(ax.map(v));
      A::render_line(img, x, top, x, H - bottom, grid);
      if (m == 1)
        A::render_text(img, x, H - bottom + 22, decadeLabel(e), 15, "DejaVuSans", black,
                       A::TextAlignX::Center);
    }
  for (int e = int(ay.lo); e <= int(ay.hi); ++e)
    for (double m : {1.0, 2.0, 5.0}) {
      double v = m * std::pow(10.0, e);
      if (std::log10(v) > ay.hi + 1e-9) break;
      int y = int(ay.map(v));
      A::render_line(img, left, y, W - right, y, grid);
      if (m == 1)
        A::render_text(img, left - 8, y + 5, decadeLabel(e), 15, "DejaVuSans", black,
                       A::TextAlignX::Right);
    }
  A::render_box(img, left, top, W - right, H - bottom, black);
  A::render_text(img, W / 2, H - 22, spec.xLabel, 17, "DejaVuSans", black, A::TextAlignX::Center);
  A::render_text(img, 12, top - 14, spec.yLabel, 17, "DejaVuSans", black);
  A::render_text(img, W / 2, 28, spec.title, 19, "DejaVuSans-Bold", black, A::TextAlignX::Center);
  // Pareto front, joined in order of x.
  std::vector<PlotPoint> front;
  for (const auto& p : points)
    if (p.front) front.push_back(p);
  std::sort(front.begin(), front.end(), [](auto& a, auto& b) { return a.x < b.x; });
  for (std::size_t k = 0; k + 1 < front.size(); ++k)
    A::render_line(img, int(ax.map(front[k].x)), int(ay.map(front[k].y)),
                   int(ax.map(front[k + 1].x)), int(ay.map(front[k + 1].y)), black);
  for (const auto& p : points) {
    int x = int(ax.map(p.x)), y = int(ay.map(p.y));
    const Color& c = kPalette[p.series % 8];
    A::render_box(img, x - 4, y - 4, x + 4, y + 4, OIIO::cspan<float>(c.data(), 3), true);
    if (p.front) A::render_box(img, x - 7, y - 7, x + 7, y + 7, black);
    A::render_text(img, x + 9, y - 6, p.label, 12, "DejaVuSans", black);
  }
  // Legend.
  int ly = top + 18;
  for (std::size_t s = 0; s < spec.series.size(); ++s, ly += 20) {
    const Color& c = kPalette[s % 8];
    A::render_box(img, W - right - 190, ly - 9, W - right - 180, ly + 1,
                  OIIO::cspan<float>(c.data(), 3), true);
    A::render_text(img, W - right - 172, ly, spec.series[s], 14, "DejaVuSans", black);
  }
  A::render_box(img, W - right - 197, ly - 9, W - right - 183, ly + 5, black);
  A::render_text(img, W - right - 172, ly + 2, "Pareto front", 14, "DejaVuSans", black);

  Image image(W, H);
  std::vector<float> rgb(std::size_t(W) * H * 3);
  if (!img.get_pixels(img.roi(), OIIO::TypeDesc::FLOAT, rgb.data()))
    throw Error(path, "could not draw the plot: " + img.geterror());
  for (std::size_t p = 0; p < image.pixels.size(); ++p)
    image.pixels[p] = glm::vec4(rgb[3 * p], rgb[3 * p + 1], rgb[3 * p + 2], 1.0f);
  writeImage(path, image, "", alongside);
}

}  // namespace volray
