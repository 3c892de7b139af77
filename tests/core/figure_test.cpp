// The figure's layout (core/figure.hpp) against numbers worked by hand: the marker's
// letters for the anatomical views, the scale bar's pixels per mm in both projections, the
// colour bar's ticks, the bands' sizes, and the annotations' fields as the scene checks them.
#include "core/figure.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "core/scene.hpp"

namespace volray {
namespace {

const Box kBox{{-50, -50, -50}, {50, 50, 50}};

Camera view(double azimuth, double elevation = 0, bool parallel = false) {
  CameraSpec spec;
  spec.azimuth = azimuth;
  spec.elevation = elevation;
  if (parallel) spec.parallelScale = 100;
  return spec.resolve(kBox);
}

const MarkerLetter& letter(const std::vector<MarkerLetter>& letters, char c) {
  return *std::find_if(letters.begin(), letters.end(),
                       [&](const MarkerLetter& m) { return m.letter == c; });
}

TEST(Figure, MarkerLettersFollowTheCamera) {
  // The default view looks along +y from -y (anterior, LPS): A faces the viewer, the
  // patient's left is on the image's right, superior up.
  auto front = markerLetters(view(0));
  EXPECT_NEAR(letter(front, 'A').towardViewer, 1, 1e-9);
  EXPECT_NEAR(letter(front, 'L').screen.x, 1, 1e-9);
  EXPECT_NEAR(letter(front, 'R').screen.x, -1, 1e-9);
  EXPECT_NEAR(letter(front, 'S').screen.y, -1, 1e-9);  // y down: up is negative
  // From behind (azimuth 180): P faces the viewer, the left is on the image's left.
  auto back = markerLetters(view(180));
  EXPECT_NEAR(letter(back, 'P').towardViewer, 1, 1e-9);
  EXPECT_NEAR(letter(back, 'L').screen.x, -1, 1e-9);
  // From the patient's left (azimuth 90 turns the camera about +z to +x, looking along
  // -x; its right is forward x up = +y): L faces the viewer, the face looks to the image's
  // left.
  auto left = markerLetters(view(90));
  EXPECT_NEAR(letter(left, 'L').towardViewer, 1, 1e-9);
  EXPECT_NEAR(letter(left, 'A').screen.x, -1, 1e-9);
  // Looking down from above (elevation 90 about the right axis): S faces the viewer.
  EXPECT_NEAR(letter(markerLetters(view(0, 89.9)), 'S').towardViewer, 1, 1e-5);
}

TEST(Figure, TheCubeShowsTheFacesTowardTheViewer) {
  Annotations a;
  a.orientationMarker = MarkerStyle::cube;
  FigureInputs in;
  in.width = in.height = 400;
  in.camera = view(0);
  Figure front = layoutFigure(a, in);
  ASSERT_EQ(front.texts.size(), 1u);  // one face, A, seen square on
  EXPECT_EQ(front.texts[0].text, "A");
  FigureRect r = front.regions.at("orientation_marker");
  EXPECT_NEAR(front.texts[0].at.x, 0.5 * (r.x0 + r.x1), 1e-9);
  in.camera = view(30, 20);
  Figure turned = layoutFigure(a, in);
  std::vector<std::string> letters;
  for (const FigureText& t : turned.texts) letters.push_back(t.text);
  std::sort(letters.begin(), letters.end());
  EXPECT_EQ(letters, (std::vector<std::string>{"A", "L", "S"}));
  for (const FigureText& t : turned.texts)
    if (t.text == "L") {
      EXPECT_GT(t.at.x, 0.5 * (r.x0 + r.x1));  // the left on the right
    }
}

TEST(Figure, ScaleBarPixelsPerMillimetre) {
  Annotations a;
  a.scaleBar = true;
  a.scaleBarLength = 25;
  FigureInputs in;
  in.width = 800;
  in.height = 400;
  in.camera = view(0, 0, true);  // parallel scale 100 mm: 400 px over 200 mm, 2 px a mm
  Figure f = layoutFigure(a, in);
  double widest = 0;
  for (const FigurePolygon& p : f.polygons) {
    auto [lo, hi] = std::minmax_element(p.points.begin(), p.points.end(),
                                        [](auto& u, auto& v) { return u.x < v.x; });
    widest = std::max(widest, hi->x - lo->x);
  }
  EXPECT_NEAR(widest, 50, 1e-9);
  EXPECT_EQ(f.texts.size(), 1u);  // "25 mm"; no "at the focal point" in parallel projection
  EXPECT_EQ(f.texts[0].text, "25 mm");
  // Perspective: 400 px over 2 d tan(15 degrees) at the focal point's distance d.
  in.camera = view(0);
  double d = glm::length(in.camera.focalPoint - in.camera.position);
  double pxPerMm = 400 / (2 * d * std::tan(glm::radians(15.0)));
  f = layoutFigure(a, in);
  widest = 0;
  for (const FigurePolygon& p : f.polygons)
    widest = std::max(widest, p.points[1].x - p.points[0].x);
  EXPECT_NEAR(widest, 25 * pxPerMm, 1e-9);
  EXPECT_EQ(f.texts.back().text, "at the focal point");
  // A length that does not fit its place is refused with the longest that does.
  a.scaleBarLength = 1000;
  try {
    layoutFigure(a, in);
    ADD_FAILURE() << "a 1000 mm bar was laid out";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/annotations/scale_bar_length: 1000 mm is"),
              std::string::npos)
        << e.what();
  }
  // Without a length: a round one (1, 2 or 5 times a power of ten).
  a.scaleBarLength.reset();
  f = layoutFigure(a, in);
  EXPECT_TRUE(f.texts[0].text == "50 mm" || f.texts[0].text == "100 mm" ||
              f.texts[0].text == "20 mm")
      << f.texts[0].text;
}

TEST(Figure, ColorBarTicksAndBands) {
  TransferFunction tf;
  tf.color = {{-1000, {0, 0, 0}}, {3000, {1, 1, 1}}};
  tf.opacity = {{-1000, 0}, {3000, 1}};
  Annotations a;
  a.colorBar = true;
  a.label = "x";
  FigureInputs in;
  in.width = 640;
  in.height = 320;
  in.camera = view(0);
  in.tf = &tf;
  in.units = "HU";
  in.label = "x";
  Figure f = layoutFigure(a, in);
  std::vector<std::string> texts;
  for (const FigureText& t : f.texts) texts.push_back(t.text);
  for (const char* want : {"-1000", "0", "1000", "2000", "3000", "HU", "x"})
    EXPECT_NE(std::find(texts.begin(), texts.end(), want), texts.end()) << want;
  // Margin placement: a band below and the label's above, the render between them.
  glm::ivec2 size = figureSize(a, 640, 320);
  EXPECT_EQ(size.x, 640);
  EXPECT_EQ(f.imageY, f.regions.at("label").y1);
  EXPECT_EQ(f.regions.at("color_bar").y0, f.imageY + 320);
  EXPECT_EQ(f.regions.at("color_bar").y1, size.y);
  // Every polygon inside its region.
  for (const FigurePolygon& p : f.polygons)
    for (const glm::dvec2& q : p.points) {
      EXPECT_GE(q.y, f.regions.at("color_bar").y0);
      EXPECT_LE(q.y, f.regions.at("color_bar").y1);
    }
  a.placement = AnnotationPlacement::overlay;
  EXPECT_EQ(figureSize(a, 640, 320), glm::ivec2(640, 320));
  // A label whose band would be taller than the image is refused, as a band would be.
  Annotations big;
  big.label = "x";
  big.fontSize = 200;
  in.height = in.width = 32;
  in.label = "x";
  EXPECT_THROW(layoutFigure(big, in), Error);
}

TEST(Figure, AnnotationFieldsAreCheckedAtTheSceneParse) {
  auto parse = [](const std::string& annotations) {
    return Scene::parse(
        parseJson(R"({"volume": "v.vti", "annotations": )" + annotations + "}", "s.json"), "s.json",
        "");
  };
  EXPECT_EQ(parse(R"({"label": "{name} at {camera.azimuth}"})").annotations.label,
            "{name} at {camera.azimuth}");
  struct Case {
    const char* json;
    const char* message;
  } cases[] = {
      {R"({"font_size": 3})", "s.json: /annotations/font_size: must be in [6, 200]"},
      {R"({"scale_bar_length": -5})", "/annotations/scale_bar_length: must be a positive"},
      {R"({"label": "{camera.azimut}"})", "s.json: /annotations/label: {camera.azimut} is not"},
      {R"({"label": "{name"})", "/annotations/label: an unclosed {"},
      {R"({"placement": "inside"})", "/annotations/placement"},
      {R"({"orientation_marker": "sphere"})", "/annotations/orientation_marker"},
      {R"({"color": [1, 2, 0]})", "/annotations/color: each channel must be in [0, 1]"},
      {R"({"colour_bar": true})", "/annotations/colour_bar: unknown field"},
  };
  for (const Case& c : cases) {
    try {
      parse(c.json);
      ADD_FAILURE() << c.json << " was accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos) << e.what();
    }
  }
  Json scene = parse(R"({"label": "{render.width}"})").labelFields();
  EXPECT_EQ(expandLabel("{name} #{frame}: {render.width} px, {camera.azimuth}", "ct", 7, scene, ""),
            "ct #7: 512 px, 0");
}

}  // namespace
}  // namespace volray
