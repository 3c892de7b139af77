// ParaView's colour spaces (core/color_spaces.hpp) against values computed by hand: the D65
// white in Lab, Moreland's cool-to-warm map through L* = 88 grey at its middle, HSV's
// shorter way round, Step's held colour; a preset read in its space and written back.
#include "core/color_spaces.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "core/tf_formats.hpp"

namespace volray {
namespace {

void expectNear(const glm::dvec3& a, const glm::dvec3& b, double tolerance) {
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(a[k], b[k], tolerance) << "channel " << k;
}

TEST(ColorSpaces, LabOfWhiteAndRoundTrips) {
  expectNear(rgbToLab({1, 1, 1}), {100, 0, 0}, 1e-9);
  expectNear(rgbToLab({0, 0, 0}), {0, 0, 0}, 1e-9);
  for (glm::dvec3 c : {glm::dvec3(0.2, 0.5, 0.9), {0.9, 0.1, 0.3}, {0.5, 0.5, 0.5}}) {
    expectNear(labToRgb(rgbToLab(c)), c, 1e-3);  // VTK's 4-digit matrices: 1e-3
    expectNear(hsvToRgb(rgbToHsv(c)), c, 1e-12);
  }
}

TEST(ColorSpaces, CoolToWarmPassesThroughGreyAtItsMiddle) {
  // Moreland's cool and warm ends (ParaView's "Cool to Warm"); two saturated colours of
  // distant hues meet at M = 88, s = 0: L* = 88, a* = b* = 0, sRGB 1.055 Y^(1/2.4) - 0.055
  // with Y = ((88 + 16) / 116)^3.
  glm::dvec3 cool(0.23137254902, 0.298039215686, 0.752941176471);
  glm::dvec3 warm(0.705882352941, 0.0156862745098, 0.149019607843);
  double y = std::pow(104.0 / 116.0, 3), grey = 1.055 * std::pow(y, 1 / 2.4) - 0.055;
  expectNear(interpolateColor(ColorSpace::diverging, cool, warm, 0.5), glm::dvec3(grey), 2e-3);
  // RGB would pass a dull purple there: the reason the space matters.
  EXPECT_LT(interpolateColor(ColorSpace::rgb, cool, warm, 0.5).g, 0.2);
  expectNear(interpolateColor(ColorSpace::diverging, cool, warm, 0), cool, 1e-3);
  expectNear(interpolateColor(ColorSpace::diverging, cool, warm, 1), warm, 1e-3);
}

TEST(ColorSpaces, HsvTakesTheShorterWayAndStepHolds) {
  // Red (hue 0) to blue (hue 2/3): the shorter way runs through magenta (hue 5/6).
  expectNear(interpolateColor(ColorSpace::hsv, {1, 0, 0}, {0, 0, 1}, 0.5), {1, 0, 1}, 1e-12);
  std::vector<ColorPoint> nodes = {{0, {1, 0, 0}}, {1, {0, 1, 0}}, {2, {0, 0, 1}}};
  TransferFunction tf;
  tf.color = bakeColorSpace(ColorSpace::step, nodes);
  tf.opacity = {{0, 1}};
  expectNear(tf.colorAt(0.99), {1, 0, 0}, 1e-12);
  expectNear(tf.colorAt(1.5), {0, 1, 0}, 1e-12);
  expectNear(tf.colorAt(2.5), {0, 0, 1}, 1e-12);
  EXPECT_EQ(bakeColorSpace(ColorSpace::rgb, nodes), nodes);
  EXPECT_EQ(bakeColorSpace(ColorSpace::lab, nodes).size(), std::size_t(2 * kBakedPerSpan + 1));
}

TEST(ColorSpaces, AParaViewPresetIsReadInItsSpaceAndWrittenBack) {
  Json preset = Json::array({{{"Name", "Cool to Warm"},
                              {"ColorSpace", "Diverging"},
                              {"NanColor", {1, 1, 0}},
                              {"RGBPoints",
                               {-100, 0.23137254902, 0.298039215686, 0.752941176471, 100,
                                0.705882352941, 0.0156862745098, 0.149019607843}}}});
  TransferFunction tf = readParaViewPreset(preset, "ctw.json");
  EXPECT_GT(tf.colorAt(0).g, 0.8);  // grey, not RGB's purple
  EXPECT_NEAR(tf.colorAt(0).r, tf.colorAt(0).b, 0.01);
  Json back = writeParaViewPreset(tf, "ctw")[0];
  EXPECT_EQ(back["ColorSpace"], "Diverging");
  EXPECT_EQ(tf.nanColor, glm::dvec3(1, 1, 0));  // kept: the slices' masked voxels
  EXPECT_EQ(back["NanColor"], Json::array({1, 1, 0}));
  EXPECT_EQ(back["RGBPoints"].size(), 8u);  // the two nodes, not the baking
  EXPECT_EQ(readParaViewPreset(Json::array({back}), "back.json"), tf);
  TransferFunction edited = tf;
  edited.color[3].rgb = {1, 1, 1};
  EXPECT_EQ(writeParaViewPreset(edited, "e")[0]["ColorSpace"], "RGB");  // the edit's colours
  preset[0]["ColorSpace"] = "Munsell";
  try {
    readParaViewPreset(preset, "ctw.json");
    ADD_FAILURE() << "an unknown colour space was read";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("ctw.json: /0/ColorSpace"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace volray
