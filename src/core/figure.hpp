// The layout of an annotated figure (CONTRACT §14), plain geometry: where the render sits
// on the canvas, and the filled convex polygons and texts that draw each annotation
// (io/annotate.cpp draws them). The orientation marker projects the LPS axes through the
// camera's rotation; the colour bar samples the TF over its control points' range; the
// scale bar's pixels per mm are those of the view at its focal point.
#pragma once

#include <glm/glm.hpp>
#include <map>
#include <string>
#include <vector>

#include "core/annotations.hpp"
#include "core/camera.hpp"
#include "core/transfer_function.hpp"

namespace volray {

struct FigureRect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // pixels [x0, x1) x [y0, y1), y down
  bool contains(int x, int y) const { return x >= x0 && x < x1 && y >= y0 && y < y1; }
};

// A filled convex polygon in canvas pixels (x right, y down; a pixel's centre at +0.5).
struct FigurePolygon {
  std::vector<glm::dvec2> points;
  glm::dvec4 color;  // linear RGB and coverage
};

enum class TextAlign { left, center, right };
struct FigureText {
  glm::dvec2 at;  // the anchor: the text's vertical centre, at its left, centre or right
  std::string text;
  int size = 14;  // pixels
  TextAlign align = TextAlign::left;
  glm::dvec3 color{1.0};
};

struct Figure {
  int width = 0, height = 0;   // the canvas
  int imageX = 0, imageY = 0;  // the render's top-left on it
  glm::dvec3 background{0.0};  // the margin bands' colour
  std::vector<FigurePolygon> polygons;
  std::vector<FigureText> texts;  // drawn after the polygons
  // Each annotation's rectangle ("orientation_marker", "color_bar", "scale_bar", "label"):
  // nothing it draws falls outside it.
  std::map<std::string, FigureRect> regions;
};

struct FigureInputs {
  int width = 0, height = 0;  // the render
  Camera camera;
  const TransferFunction* tf = nullptr;  // the colour bar's (the first volume's)
  std::string units;                     // the volume's, "" when unknown
  std::string label;                     // the label with its fields filled in
  glm::dvec3 background{0.0};
};

// The canvas size: the render's, and with margin placement its bands. From the settings
// alone, so that batch's --resume can tell a whole image.
glm::ivec2 figureSize(const Annotations& a, int width, int height);

// Throws Error naming the field when the image is too small for what is asked, or the
// scale bar's length does not fit its place.
Figure layoutFigure(const Annotations& a, const FigureInputs& in);

// The largest 1, 2 or 5 times a power of ten not above `x` (x > 0): a scale bar's length.
double roundLength(double x);

struct Scene;
class Frame;
// The figure of `scene`'s annotations over a frame of it: `units` the volume's, `name` and
// `index` fill the label's {name} and {frame}. What render, batch, the viewer and the
// Python module draw.
Figure sceneFigure(const Scene& scene, const Frame& frame, const std::string& units,
                   const std::string& name, int index);

// The six letters of the LPS axes' ends, as the marker draws them: the screen position of
// each direction's tip (unit length, x right and y down) and its depth toward the viewer.
struct MarkerLetter {
  char letter;          // L R P A S I
  glm::dvec3 world;     // the direction: +x L, -x R, +y P, -y A, +z S, -z I
  glm::dvec2 screen;    // its projection
  double towardViewer;  // 1: points at the viewer, -1: away
};
std::vector<MarkerLetter> markerLetters(const Camera& camera);

}  // namespace volray
