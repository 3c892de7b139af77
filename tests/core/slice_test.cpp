// Slices (core/slice.hpp, CONTRACT §15): the grid's geometry, the reslice against values
// computed by hand, the letters against the patient frame, the display mapping, the
// scene's "slices" object.
#include "core/slice.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "core/scene.hpp"

namespace volray {
namespace {

// A 4 x 5 x 6 grid with value = i + 10 j + 100 k (linear: trilinear reproduces it exactly).
Volume linearVolume(glm::dvec3 spacing = {1, 1, 1}, glm::dmat3 direction = glm::dmat3(1.0)) {
  Volume v;
  v.dims = {4, 5, 6};
  v.spacing = spacing;
  v.origin = {-3, 7, 2};
  v.direction = direction;
  for (int k = 0; k < 6; ++k)
    for (int j = 0; j < 5; ++j)
      for (int i = 0; i < 4; ++i) v.values.held().push_back(float(i + 10 * j + 100 * k));
  v.finalize("test");
  return v;
}

double truth(const Volume& v, const glm::dvec3& world) {
  glm::dvec3 x = v.indexFromWorld(world);
  return x.x + 10 * x.y + 100 * x.z;
}

TEST(Slice, AxisAlignedPixelCentresAreVoxelCentres) {
  Volume v = linearVolume({0.5, 0.5, 2});
  SliceFrame f = sliceFrame(SlicePlane::axial, SliceConvention::radiological, SliceAlign::world, v);
  SliceGrid g = sliceGrid(v, SlicePlane::axial, f, v.origin.z + 2 * 3, {});
  ASSERT_EQ(g.width, 4);
  ASSERT_EQ(g.height, 5);
  EXPECT_DOUBLE_EQ(g.pixelMm, 0.5);
  std::vector<float> values = reslice(v, g);
  // Radiological axial: columns go to +x (left), rows to +y (posterior): voxel (c, r, 3).
  for (int r = 0; r < g.height; ++r)
    for (int c = 0; c < g.width; ++c) EXPECT_FLOAT_EQ(values[r * g.width + c], c + 10 * r + 300);
  EXPECT_DOUBLE_EQ(g.position(), v.origin.z + 6);
}

TEST(Slice, NeurologicalMirrorsAxialAndCoronalOnly) {
  Volume v = linearVolume();
  for (SlicePlane p : {SlicePlane::axial, SlicePlane::coronal, SlicePlane::sagittal}) {
    SliceFrame radio = sliceFrame(p, SliceConvention::radiological, SliceAlign::world, v);
    SliceFrame neuro = sliceFrame(p, SliceConvention::neurological, SliceAlign::world, v);
    bool mirrored = p != SlicePlane::sagittal;
    EXPECT_EQ(neuro.right, mirrored ? -radio.right : radio.right) << toString(p);
    EXPECT_EQ(neuro.down, radio.down);
  }
}

TEST(Slice, LettersFollowThePatientFrame) {
  Volume v = linearVolume();
  auto letters = [&](SlicePlane p, SliceConvention c) {
    SliceLetters l = sliceLetters(sliceFrame(p, c, SliceAlign::world, v));
    return std::string{l.left, l.right, l.top, l.bottom};
  };
  using C = SliceConvention;
  // Radiological: the patient's left on the image's right; anterior, superior up.
  EXPECT_EQ(letters(SlicePlane::axial, C::radiological), "RLAP");
  EXPECT_EQ(letters(SlicePlane::coronal, C::radiological), "RLSI");
  EXPECT_EQ(letters(SlicePlane::sagittal, C::radiological), "APSI");
  EXPECT_EQ(letters(SlicePlane::axial, C::neurological), "LRAP");
  EXPECT_EQ(letters(SlicePlane::coronal, C::neurological), "LRSI");
}

TEST(Slice, ObliqueVolumeIsReslicedInWorldSpace) {
  double a = glm::radians(30.0);
  glm::dmat3 rot(std::cos(a), std::sin(a), 0, -std::sin(a), std::cos(a), 0, 0, 0, 1);
  Volume v = linearVolume({1, 1, 1}, rot);
  for (SlicePlane p : {SlicePlane::axial, SlicePlane::coronal, SlicePlane::sagittal}) {
    SliceFrame f = sliceFrame(p, SliceConvention::radiological, SliceAlign::world, v);
    SliceGrid g = sliceGrid(v, p, f, centrePosition(v, f), {{40, 30}});
    std::vector<float> values = reslice(v, g);
    int inside = 0;
    for (int r = 0; r < g.height; ++r)
      for (int c = 0; c < g.width; ++c) {
        glm::dvec3 x = v.indexFromWorld(g.worldAt(c, r));
        bool in = glm::all(glm::greaterThanEqual(x, glm::dvec3(-1e-9))) &&
                  glm::all(glm::lessThanEqual(x, glm::dvec3(v.dims - 1) + 1e-9));
        float got = values[r * g.width + c];
        if (!in) {
          EXPECT_TRUE(std::isnan(got)) << c << "," << r;
          continue;
        }
        ++inside;
        EXPECT_NEAR(got, truth(v, g.worldAt(c, r)), 1e-3) << toString(p) << " " << c << "," << r;
      }
    EXPECT_GT(inside, 100) << toString(p);
  }
}

TEST(Slice, VolumeAlignmentUsesTheVolumesOwnAxes) {
  double a = glm::radians(20.0);
  glm::dmat3 rot(std::cos(a), std::sin(a), 0, -std::sin(a), std::cos(a), 0, 0, 0, 1);
  Volume v = linearVolume({1, 1, 1}, rot);
  SliceFrame f =
      sliceFrame(SlicePlane::axial, SliceConvention::radiological, SliceAlign::volume, v);
  EXPECT_NEAR(glm::length(f.right - rot[0]), 0, 1e-12);
  EXPECT_NEAR(glm::length(f.down - rot[1]), 0, 1e-12);
  SliceGrid g = sliceGrid(v, SlicePlane::axial, f, centrePosition(v, f), {});
  EXPECT_EQ(g.width, 4);
  EXPECT_EQ(g.height, 5);
  for (float value : reslice(v, g)) EXPECT_FALSE(std::isnan(value));  // the box exactly
}

TEST(Slice, MaskedVoxelsAreNaNOnlyWhereWeighed) {
  Volume v = linearVolume();
  v.editValues()[1] = std::nanf("");  // voxel (1, 0, 0)
  v.finalize("test");
  EXPECT_TRUE(std::isinf(sampleTrilinear(v, v.worldFromIndex({0.5, 0, 0}))));  // masked
  EXPECT_FLOAT_EQ(sampleTrilinear(v, v.worldFromIndex({0, 0, 0})), 0);         // weight 0 on it
  EXPECT_FLOAT_EQ(sampleTrilinear(v, v.worldFromIndex({2.5, 1, 0})), 12.5f);
  EXPECT_TRUE(std::isnan(sampleTrilinear(v, v.worldFromIndex({-0.1, 0, 0}))));  // outside
}

TEST(Slice, FittedGridIsCentredWithSquarePixels) {
  Volume v = linearVolume({1, 2, 1});  // 3 x 8 mm in the axial plane
  SliceFrame f = sliceFrame(SlicePlane::axial, SliceConvention::radiological, SliceAlign::world, v);
  SliceGrid g = sliceGrid(v, SlicePlane::axial, f, 0, {{100, 100}});
  EXPECT_DOUBLE_EQ(g.pixelMm, 8.0 / 99);  // the longer side spans the pixel centres
  glm::dvec3 centre = g.worldAt(49.5, 49.5);
  EXPECT_NEAR(centre.x, v.bounds().centre().x, 1e-12);
  EXPECT_NEAR(centre.y, v.bounds().centre().y, 1e-12);
  SliceGrid zoomed = sliceGrid(v, SlicePlane::axial, f, 0, {{100, 100}, 2, {1, 0}});
  EXPECT_DOUBLE_EQ(zoomed.pixelMm, g.pixelMm / 2);
  EXPECT_NEAR(zoomed.worldAt(49.5, 49.5).x, centre.x + 1, 1e-12);
}

TEST(Slice, AnExtremeSpacingGivesABoundedGrid) {
  Volume v = linearVolume({1e-9, 1, 1});
  SliceFrame f =
      sliceFrame(SlicePlane::coronal, SliceConvention::radiological, SliceAlign::world, v);
  SliceGrid g = sliceGrid(v, SlicePlane::coronal, f, 0, {});
  EXPECT_EQ(g.width, 4);  // x spans 3e-9 mm: 4 pixels of 1e-9
  f = sliceFrame(SlicePlane::axial, SliceConvention::radiological, SliceAlign::world, v);
  g = sliceGrid(v, SlicePlane::axial, f, 0, {});
  EXPECT_EQ(g.height, (1 << 24) + 1);  // y spans 4 mm of 1e-9 mm pixels: capped, not overflowed
}

TEST(Slice, WindowAndTfColours) {
  Volume v = linearVolume();
  SliceFrame f = sliceFrame(SlicePlane::axial, SliceConvention::radiological, SliceAlign::world, v);
  SliceGrid g = sliceGrid(v, SlicePlane::axial, f, v.origin.z, {});
  std::vector<float> values = {0, 5, 10, std::nanf("")};
  g.width = 4, g.height = 1;
  Image grey = sliceImage(values, g, {10, 5});
  EXPECT_FLOAT_EQ(grey.pixels[0].r, 0);
  EXPECT_FLOAT_EQ(grey.pixels[1].g, 0.5f);
  EXPECT_FLOAT_EQ(grey.pixels[2].b, 1);
  EXPECT_FLOAT_EQ(grey.pixels[3].r, 0);
  EXPECT_FLOAT_EQ(grey.pixels[3].a, 1);
  TransferFunction tf;
  tf.color = {{0, {1, 0, 0}}, {10, {1, 0, 0}}};
  tf.opacity = {{0, 0}, {10, 1}};
  Image tinted = sliceImage(values, g, {10, 5}, &tf);
  tf.nanColor = glm::dvec3(1, 1, 0);
  std::vector<float> masked = {std::numeric_limits<float>::infinity(), std::nanf("")};
  g.width = 2;
  Image shown = sliceImage(masked, g, {10, 5}, &tf);
  EXPECT_EQ(shown.pixels[0], glm::vec4(1, 1, 0, 1));  // masked: the NaN colour
  EXPECT_EQ(shown.pixels[1], glm::vec4(0, 0, 0, 1));  // outside: black
  g.width = 4;
  EXPECT_FLOAT_EQ(tinted.pixels[1].r, 0.75f);  // (1 - 0.5) 0.5 + 0.5 * 1
  EXPECT_FLOAT_EQ(tinted.pixels[1].g, 0.25f);
  EXPECT_FLOAT_EQ(tinted.pixels[2].r, 1);
  EXPECT_FLOAT_EQ(tinted.pixels[2].g, 0);
}

TEST(Slice, DefaultWindowSpansThePercentiles) {
  Volume v = linearVolume();
  WindowLevel wl = defaultWindowLevel(v);
  EXPECT_GT(wl.window, 0.9 * (v.maxValue - v.minValue));
  EXPECT_NEAR(wl.level, 0.5 * (v.minValue + v.maxValue), 0.05 * (v.maxValue - v.minValue));
  EXPECT_EQ(windowPreset("lung")->level, -500);
  EXPECT_FALSE(windowPreset("liver"));
}

TEST(Slice, SceneSlicesAreReadCheckedAndWritten) {
  Json j = {{"volume", "ct.vti"},
            {"slices",
             {{"layout", "four-up"},
              {"convention", "neurological"},
              {"crosshair", {1, 2, 3}},
              {"window", 400},
              {"level", 40}}}};
  Scene s = Scene::parse(j, "s.json", "");
  EXPECT_EQ(s.slices.layout, ViewLayout::fourUp);
  EXPECT_EQ(s.slices.convention, SliceConvention::neurological);
  EXPECT_EQ(*s.slices.crosshair, glm::dvec3(1, 2, 3));
  EXPECT_EQ(s.slices.windowLevel->window, 400);
  Scene back = Scene::parse(s.toJson(), "back", "");
  EXPECT_EQ(back.slices, s.slices);
  auto fails = [&](Json slices, const std::string& what) {
    Json k = {{"volume", "ct.vti"}, {"slices", slices}};
    try {
      Scene::parse(k, "s.json", "");
      ADD_FAILURE() << "accepted " << slices.dump();
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  fails({{"layout", "five-up"}}, "s.json: /slices/layout");
  fails({{"window", 0}, {"level", 1}}, "/slices/window: must be a positive");
  fails({{"window", 10}}, "/slices/window: needs \"level\" too");
  fails({{"crosshair", {1, 2}}}, "/slices/crosshair");
  fails({{"zoom", 2}}, "/slices/zoom");
  EXPECT_FALSE(Scene::parse(Json{{"volume", "v.vti"}}, "s", "").toJson().contains("slices"));
}

}  // namespace
}  // namespace volray
