#include "io/annotate.hpp"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace volray {

namespace {

// The share of 16 sample points of pixel (x, y) inside the convex polygon.
double coverage(const std::vector<glm::dvec2>& p, double area, int x, int y) {
  int inside = 0;
  for (int sy = 0; sy < 4; ++sy)
    for (int sx = 0; sx < 4; ++sx) {
      glm::dvec2 q(x + (sx + 0.5) / 4, y + (sy + 0.5) / 4);
      bool in = true;
      for (std::size_t k = 0; k < p.size() && in; ++k) {
        glm::dvec2 a = p[k], b = p[(k + 1) % p.size()];
        double cross = (b.x - a.x) * (q.y - a.y) - (b.y - a.y) * (q.x - a.x);
        in = area > 0 ? cross >= 0 : cross <= 0;
      }
      inside += in;
    }
  return inside / 16.0;
}

void fillPolygon(Image& canvas, const FigurePolygon& poly) {
  const auto& p = poly.points;
  if (p.size() < 3) return;
  double area = 0;
  glm::dvec2 lo(1e300), hi(-1e300);
  for (std::size_t k = 0; k < p.size(); ++k) {
    glm::dvec2 a = p[k], b = p[(k + 1) % p.size()];
    area += a.x * b.y - b.x * a.y;
    lo = glm::min(lo, a);
    hi = glm::max(hi, a);
  }
  if (area == 0) return;
  int x0 = std::max(0, int(std::floor(lo.x))), x1 = std::min(canvas.width, int(std::ceil(hi.x)));
  int y0 = std::max(0, int(std::floor(lo.y))), y1 = std::min(canvas.height, int(std::ceil(hi.y)));
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      double a = coverage(p, area, x, y) * poly.color.a;
      if (a <= 0) continue;
      glm::vec4& px = canvas.at(x, y);
      glm::vec3 rgb = glm::mix(glm::vec3(px), glm::vec3(poly.color), float(a));
      px = glm::vec4(rgb, px.a + float(a) * (1 - px.a));
    }
}

}  // namespace

Image drawFigure(const Image& render, const Figure& fig) {
  Image canvas(fig.width, fig.height);
  for (glm::vec4& px : canvas.pixels) px = glm::vec4(glm::vec3(fig.background), 1);
  for (int j = 0; j < render.height; ++j)
    for (int i = 0; i < render.width; ++i) {
      int x = fig.imageX + i, y = fig.imageY + j;
      if (x >= 0 && x < fig.width && y >= 0 && y < fig.height) canvas.at(x, y) = render.at(i, j);
    }
  for (const FigurePolygon& poly : fig.polygons) fillPolygon(canvas, poly);
  namespace A = OIIO::ImageBufAlgo;
  OIIO::ImageBuf buf(OIIO::ImageSpec(fig.width, fig.height, 4, OIIO::TypeDesc::FLOAT),
                     canvas.pixels.data());
  for (const FigureText& t : fig.texts) {
    if (t.text.empty()) continue;
    const float color[4] = {float(t.color.r), float(t.color.g), float(t.color.b), 1};
    auto align = t.align == TextAlign::left     ? A::TextAlignX::Left
                 : t.align == TextAlign::center ? A::TextAlignX::Center
                                                : A::TextAlignX::Right;
    if (!A::render_text(buf, int(std::lround(t.at.x)), int(std::lround(t.at.y)), t.text, t.size,
                        "DejaVuSans", color, align, A::TextAlignY::Center))
      throw Error("annotations",
                  "cannot draw text with the DejaVuSans font (Debian's "
                  "fonts-dejavu-core: tools/setup.sh installs it): " +
                      buf.geterror());
  }
  return canvas;
}

}  // namespace volray
