// Label maps and scenes of several volumes (CONTRACT §12): the label tables users bring,
// the label reconstruction, the scene's "volumes" form and its flags, and the CPU
// reference's mixture of media against answers derived here.
#include "core/labels.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/frame.hpp"
#include "core/layers.hpp"
#include "core/reference.hpp"
#include "core/scene.hpp"
#include "core/scene_patch.hpp"
#include "support/layers.hpp"
#include "support/phantoms.hpp"
#include "support/temp_dir.hpp"

namespace volray {
namespace {

using test::intensityLayer;
using test::shared;

std::string write(const test::TempDir& dir, const std::string& name, const std::string& text) {
  std::string path = dir.file(name);
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

TEST(LabelTables, FreeSurferLutReadsTheFourthNumberAsTransparency) {
  test::TempDir dir;
  std::string path = write(dir, "FreeSurferColorLUT.txt",
                           "#$Id: FreeSurferColorLUT.txt\n"
                           "0   Unknown                 0   0   0   0\n"
                           "2   Left-Cerebral-White-Matter 245 245 245 0\n"
                           "17  Left-Hippocampus        220 216  20 0\n"
                           "18  Left-Amygdala           103 255 255 128\n");
  LabelTable t = readLabelTable(path);
  ASSERT_EQ(t.entries.size(), 4u);
  EXPECT_EQ(t.find(17)->name, "Left-Hippocampus");
  EXPECT_DOUBLE_EQ(t.find(17)->opacity, 1.0);  // transparency 0: opaque
  EXPECT_NEAR(t.find(18)->opacity, 1 - 128 / 255.0, 1e-12);
  EXPECT_NEAR(t.find(17)->color.g, 216 / 255.0, 1e-12);
  EXPECT_NE(t.reading.find("FreeSurfer"), std::string::npos) << t.reading;
}

TEST(LabelTables, SlicerTextTablesAreToldFromFreeSurferByTheirAlphas) {
  test::TempDir dir;
  // No header: Slicer's alphas are 255 where FreeSurfer's transparencies are 0.
  std::string path = write(dir, "colors.txt",
                           "0 Background 0 0 0 0\n1 bone 241 214 145 255\n2 skin 177 122 101 255\n"
                           "3 faint 10 20 30 51\n");
  LabelTable t = readLabelTable(path);
  EXPECT_NE(t.reading.find("Slicer"), std::string::npos) << t.reading;
  EXPECT_DOUBLE_EQ(t.find(1)->opacity, 1.0);
  EXPECT_NEAR(t.find(3)->opacity, 51 / 255.0, 1e-12);
  std::string ctbl = write(dir, "colors.ctbl", "# Color table file\n5 liver 221 130 101 255\n");
  EXPECT_EQ(readLabelTable(ctbl).find(5)->name, "liver");
}

TEST(LabelTables, ItkSnapOpacityAndVisibilityAndQuotedNames) {
  test::TempDir dir;
  std::string path = write(dir, "labels.txt",
                           "# ITK-SnAP Label Description File\n"
                           "    0     0    0    0        0  0  0    \"Clear Label\"\n"
                           "    1   255    0    0     0.25  1  1    \"Left ventricle\"\n"
                           "    4     0  255    0        1  0  1    \"hidden one\"\n");
  LabelTable t = readLabelTable(path);
  EXPECT_EQ(t.find(1)->name, "Left ventricle");
  EXPECT_DOUBLE_EQ(t.find(1)->opacity, 0.25);
  EXPECT_TRUE(t.find(1)->visible);
  EXPECT_FALSE(t.find(4)->visible);
}

TEST(LabelTables, MricronLutTakesItsNamesFromTheTextBesideIt) {
  test::TempDir dir;
  std::string lut(1000, '\0');  // a header, then the last 768 bytes
  for (int v = 0; v < 256; ++v) {
    lut[1000 - 768 + v] = char(v);
    lut[1000 - 512 + v] = char(255 - v);
    lut[1000 - 256 + v] = char(7);
  }
  std::string lutPath = write(dir, "atlas.nii.lut", lut);
  write(dir, "atlas.nii.txt", "1 Precentral_L 2001\n2 Precentral_R 2002\n");
  LabelTable t = readLabelTable(lutPath);
  ASSERT_EQ(t.entries.size(), 2u);  // only the named labels
  EXPECT_EQ(t.find(2)->name, "Precentral_R");
  EXPECT_NEAR(t.find(2)->color.r, 2 / 255.0, 1e-12);
  EXPECT_NEAR(t.find(2)->color.g, 253 / 255.0, 1e-12);
  // The names given alone find the colours beside them too.
  EXPECT_EQ(readLabelTable(dir.file("atlas.nii.txt")).find(1)->color, t.find(1)->color);
}

TEST(LabelTables, SlicerSegmentationsCarryTheirTable) {
  test::TempDir dir;
  std::string header =
      "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 1 1\nencoding: raw\n"
      "Segment0_Color:=0.9 0.1 0.2\nSegment0_ID:=Segment_1\nSegment0_LabelValue:=3\n"
      "Segment0_Layer:=0\nSegment0_Name:=liver\n"
      "Segment1_Color:=0.1 0.2 0.9\nSegment1_LabelValue:=1\nSegment1_Layer:=1\n"
      "Segment1_Name:=vessels\n\n";
  std::string path = write(dir, "case.seg.nrrd", header + std::string("\x03\x00", 2));
  ASSERT_TRUE(isSegmentation(path));
  LabelTable t = readLabelTable(path);
  ASSERT_EQ(t.entries.size(), 1u);  // layer 0's
  EXPECT_EQ(t.find(3)->name, "liver");
  EXPECT_NEAR(t.find(3)->color.r, 0.9, 1e-12);
  EXPECT_NE(t.reading.find("layer 0's segments (its layers: 2"), std::string::npos) << t.reading;
  LabelTable second = readLabelTable(path, 1);
  ASSERT_EQ(second.entries.size(), 1u);
  EXPECT_EQ(second.find(1)->name, "vessels");
  EXPECT_EQ(segmentationLayers(path), (std::vector<std::vector<int>>{{3}, {1}}));
  std::string bad = write(dir, "bad.seg.nrrd", "NRRD0004\nSegment0_Color:=2 0 0\n\n");
  try {
    readLabelTable(bad);
    FAIL() << "a colour of 2 was read";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(bad + ":2"), std::string::npos) << e.what();
  }
}

TEST(LabelTables, BadLinesNameTheFileAndLine) {
  test::TempDir dir;
  std::string path = write(dir, "bad.txt", "0 a 0 0 0 0\n1 b 300 0 0 255\n");
  try {
    readLabelTable(path);
    FAIL() << "a colour of 300 was read";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(readLabelTable(write(dir, "twice.ctbl", "1 a 0 0 0 255\n1 b 0 0 0 255\n")), Error);
  EXPECT_THROW(readLabelTable(write(dir, "short.lut", "abc")), Error);
  EXPECT_THROW(readLabelTable(dir.file("missing.txt")), Error);
}

TEST(LabelTables, PaletteColoursOfNeighbouringLabelsDiffer) {
  for (int v = 1; v < 300; ++v)
    EXPECT_GT(glm::length(paletteColor(v) - paletteColor(v + 1)), 0.1) << v;
}

// A 1 | 3 boundary: the vote never shows label 2, which a numeric interpolation of the
// labels would at its midpoint.
TEST(LabelReconstruction, ABoundaryBetweenOneAndThreeNeverShowsTwo) {
  Volume v = test::makeVolume({4, 4, 4}, glm::dvec3(1), glm::dvec3(0),
                              [](const glm::dvec3& p) { return p.x < 1.5 ? 1.0 : 3.0; });
  for (double x = 0; x <= 3; x += 0.01) {
    LabelSample s = labelAt(v, {x, 1.3, 2.1}, LabelInterpolation::vote);
    EXPECT_EQ(s.label, x < 1.5 ? 1 : 3) << x;
    // Its indicator is the trilinear one, 1 - (x - 1) on the left of the cell (1, 2).
    if (x > 1 && x < 1.5) {
      EXPECT_NEAR(s.indicator, 2 - x, 1e-12) << x;
    }
    if (x > 1 && x < 2) {
      EXPECT_NE(s.gradient.x, 0.0) << x;
    }
  }
  EXPECT_EQ(labelAt(v, {5, 1, 1}, LabelInterpolation::vote).label, 0);  // outside: none
}

TEST(LabelReconstruction, TheVoteOfTwoLabelsIsTheIndicatorThroughAStepAtOneHalf) {
  Volume v = test::makeVolume({6, 6, 6}, glm::dvec3(1), glm::dvec3(0), [](const glm::dvec3& p) {
    return glm::length(p - glm::dvec3(2.5)) < 1.8 ? 1.0 : 0.0;
  });
  for (double x = 0.05; x < 5; x += 0.37)
    for (double y = 0.1; y < 5; y += 0.41) {
      glm::dvec3 p(x, y, 2.3);
      double indicator = 0;
      glm::dvec3 b = glm::floor(p), f = p - b;
      for (int c = 0; c < 8; ++c) {
        glm::ivec3 o(c & 1, (c >> 1) & 1, (c >> 2) & 1);
        double w = (o.x ? f.x : 1 - f.x) * (o.y ? f.y : 1 - f.y) * (o.z ? f.z : 1 - f.z);
        indicator += w * v.at(int(b.x) + o.x, int(b.y) + o.y, int(b.z) + o.z);
      }
      if (std::abs(indicator - 0.5) < 1e-9) continue;
      EXPECT_EQ(labelAt(v, p, LabelInterpolation::vote).label, indicator > 0.5 ? 1 : 0)
          << x << "," << y;
    }
}

TEST(LabelCounts, CountsEachValueAndRefusesFractions) {
  Volume v = test::makeVolume({3, 1, 1}, glm::dvec3(1), glm::dvec3(0),
                              [](const glm::dvec3& p) { return p.x < 0.5 ? 0.0 : 7.0; });
  auto counts = labelCounts(v, "labels.nii");
  ASSERT_EQ(counts.size(), 2u);
  EXPECT_EQ(counts[1], (std::pair<int, std::size_t>(7, 2)));
  Volume f = test::makeVolume({2, 1, 1}, glm::dvec3(1), glm::dvec3(0),
                              [](const glm::dvec3& p) { return p.x + 0.5; });
  EXPECT_THROW(labelCounts(f, "labels.nii"), Error);
}

// --- the scene's "volumes" form ----------------------------------------------------------

TEST(SceneVolumes, ParsesEntriesAndNamesUnknownKeysByPath) {
  Json j = Json::parse(R"({"volumes": [
      {"volume": "ct.vti", "transfer_function": "ct-bone", "opacity": 0.5},
      {"volume": "seg.nii.gz", "labels": {"table": "seg.txt", "visible": [3, 1], "mode": "tint"}},
      {"volume": "pet.nii", "transfer_function": "ramp", "visible": false, "component": 1,
       "frame": 2}]})");
  Scene s = Scene::parse(j, "scene.json", "/data");
  EXPECT_EQ(s.volume, "/data/ct.vti");
  EXPECT_EQ(s.volumeOpacity, 0.5);
  ASSERT_EQ(s.layers.size(), 2u);
  ASSERT_TRUE(s.layers[0].labels);
  EXPECT_EQ(s.layers[0].labels->table, "/data/seg.txt");
  EXPECT_EQ(*s.layers[0].labels->visible, (std::vector<int>{1, 3}));
  EXPECT_EQ(s.layers[0].labels->mode, LabelMode::tint);
  EXPECT_FALSE(s.layers[1].visible);
  EXPECT_EQ(s.layers[1].component, "1");
  EXPECT_EQ(s.layers[1].frame, 2);
  // What toJson writes parses back to the same.
  Scene again = Scene::parse(s.toJson(), "again", "");
  EXPECT_EQ(again.layers.size(), 2u);
  EXPECT_EQ(again.layers[1].component, "1");
  EXPECT_EQ(again.layers[0].labels, s.layers[0].labels);

  auto message = [](const char* text) {
    try {
      Scene::parse(Json::parse(text), "scene.json", "");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(R"({"volumes": [{"volume": "a"}, {"volume": "b", "labels": {"colour": 1}}]})")
                .find("/volumes/1/labels/colour"),
            std::string::npos);
  EXPECT_NE(message(R"({"volume": "a", "volumes": [{"volume": "a"}]})").find("not both"),
            std::string::npos);
  EXPECT_NE(message(R"({"volumes": [{"volume": "a"}, {"volume": "b", "component": "x"}]})")
                .find("/volumes/1/component"),
            std::string::npos);
  EXPECT_NE(message(R"({"volumes": [{"volume": "a", "opacity": 2}]})").find("/volumes/0/opacity"),
            std::string::npos);
  EXPECT_NE(message(R"({"volumes": [{"volume": "a"}, {"volume": "b", "transfer_function": "ramp",
                                       "labels": {}}]})")
                .find("label map"),
            std::string::npos);
}

// A segmentation of several layers named without a component stands for one label map per
// layer; its visible labels go to the layers that hold them, and the scene says so written out.
TEST(SceneVolumes, ASegmentationOfSeveralLayersIsALabelMapPerLayer) {
  test::TempDir dir;
  write(dir, "case.seg.nrrd",
        "NRRD0004\nSegment0_LabelValue:=3\nSegment0_Layer:=0\nSegment0_Name:=liver\n"
        "Segment1_LabelValue:=1\nSegment1_Layer:=1\nSegment1_Name:=vessels\n"
        "Segment2_LabelValue:=1\nSegment2_Layer:=0\nSegment2_Name:=kidney\n\n");
  Json j = Json::parse(R"({"volumes": [{"volume": "ct.vti"},
      {"volume": "case.seg.nrrd", "labels": {"visible": [1, 3], "mode": "tint",
       "entries": [{"value": 3, "opacity": 0.5}]}}]})");
  Scene s = Scene::parse(j, "scene.json", dir.file(""));
  ASSERT_EQ(s.layers.size(), 2u);
  EXPECT_EQ(s.layers[0].component, "0");
  EXPECT_EQ(s.layers[1].component, "1");
  EXPECT_EQ(*s.layers[0].labels->visible, (std::vector<int>{1, 3}));
  EXPECT_EQ(*s.layers[1].labels->visible, (std::vector<int>{1}));
  EXPECT_EQ(s.layers[0].labels->entries.size(), 1u);
  EXPECT_TRUE(s.layers[1].labels->entries.empty());
  EXPECT_EQ(s.layers[1].labels->mode, LabelMode::tint);
  Scene again = Scene::parse(s.toJson(), "again", "");
  ASSERT_EQ(again.layers.size(), 2u);
  EXPECT_EQ(again.layers[1].labels, s.layers[1].labels);
  // A visible label no layer holds is named.
  Json stray = Json::parse(R"({"volumes": [{"volume": "ct.vti"},
      {"volume": "case.seg.nrrd", "labels": {"visible": [9]}}]})");
  try {
    Scene::parse(stray, "scene.json", dir.file(""));
    FAIL() << "label 9 was taken";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/volumes/1/labels/visible"), std::string::npos)
        << e.what();
  }
  // Layers count against the scene's limit, and the error says where they came from.
  Json many = Json::parse(R"({"volumes": [{"volume": "ct.vti"}, {"volume": "a.nii"},
      {"volume": "b.nii"}, {"volume": "case.seg.nrrd", "labels": {}}]})");
  try {
    Scene::parse(many, "scene.json", dir.file(""));
    FAIL() << "five volumes were taken";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("holds 2 layers"), std::string::npos) << e.what();
  }
}

TEST(SceneVolumes, FlagsAddALabelMapToAOneVolumeScene) {
  ScenePatch patch;
  patch.set(*findSettingKey("label-table"), "seg.ctbl", "--label-table");
  patch.set(*findSettingKey("labels"), "seg.nii", "--labels");
  patch.set(*findSettingKey("tf"), "ct-bone", "--tf");
  patch.set(*findSettingKey("label-visible"), "2,5", "--label-visible");
  Json j = {{"volume", "ct.vti"}};
  patch.applyTo(j);
  Scene s = Scene::parse(j, "command line", "", &patch.origins());
  EXPECT_EQ(s.volume, "ct.vti");
  EXPECT_EQ(s.transferFunctionName, "ct-bone");
  ASSERT_EQ(s.layers.size(), 1u);
  EXPECT_EQ(s.layers[0].volume, "seg.nii");
  EXPECT_EQ(s.layers[0].labels->table, "seg.ctbl");
  // A table without a label map names the flag.
  ScenePatch alone;
  alone.set(*findSettingKey("label-table"), "seg.ctbl", "--label-table");
  Json k = {{"volume", "ct.vti"}};
  try {
    alone.applyTo(k);
    FAIL() << "--label-table without --labels was taken";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("--label-table"), std::string::npos) << e.what();
  }
  // A bad value in an added entry names its flag.
  ScenePatch bad;
  bad.set(*findSettingKey("labels"), "seg.nii", "--labels");
  bad.set(*findSettingKey("label-mode"), "paint", "--label-mode");
  Json m = {{"volume", "ct.vti"}};
  bad.applyTo(m);
  try {
    Scene::parse(m, "command line", "", &bad.origins());
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("--label-mode"), std::string::npos) << e.what();
  }
}

// --- the reference's mixture (CONTRACT §12) ---------------------------------------------

// An 11^3 cube seen straight on: every central ray crosses 10 mm of it.
Camera straightOn(const Volume& v) {
  CameraSpec spec;
  spec.parallelScale = 2.0;
  return spec.resolve(v.bounds());
}

RenderSettings slab() {
  RenderSettings s;
  s.width = s.height = 9;
  s.termination = 0;
  s.background = {0.2, 0.3, 0.4};
  return s;
}

TransferFunction constant(glm::dvec3 c, double a) {
  TransferFunction tf;
  tf.color = {{0, c}};
  tf.opacity = {{0, a}};
  return tf;
}

glm::dvec4 centre(const Image& im) {
  return glm::dvec4(im.at(4, 4));
}

// Two constant media over 10 mm: kappa = k1 + k2, colour (k1 c1 + k2 c2) / kappa; the pixel
// is C (1 - e^-kappa D) + bg e^-kappa D.
TEST(ReferenceMixture, TwoConstantMediaAreOneWithSummedExtinction) {
  auto cube = shared(test::constantCube(11, 1.0, 1.0));
  const glm::dvec3 c1(0.9, 0.2, 0.1), c2(0.1, 0.3, 0.8);
  const double k1 = 0.15, k2 = 0.05, D = 10;
  Frame f = resolveFrame(slab(), constant(c1, 1 - std::exp(-k1)), straightOn(*cube), *cube);
  f.setLayers({intensityLayer(cube, constant(c2, 1 - std::exp(-k2)))});
  ReferenceOptions o;
  o.tolerance = 1e-6;
  glm::dvec4 got = centre(renderReference(*cube, f, o).image);
  double T = std::exp(-(k1 + k2) * D);
  glm::dvec3 want = (k1 * c1 + k2 * c2) / (k1 + k2) * (1 - T) + slab().background * T;
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], want[c], 1e-5) << c;
  EXPECT_NEAR(got.a, 1 - T, 1e-5);
}

// The same volume twice, each with its extinction halved, is the volume once.
TEST(ReferenceMixture, TheSameVolumeTwiceAtHalfExtinctionIsItOnce) {
  auto blob = shared(test::blobPhantom());
  TransferFunction tf = test::blueToOrange(*blob, 0.3);
  RenderSettings s = slab();
  s.width = s.height = 24;
  s.shading.model = ShadingModel::blinnPhong;
  Camera cam = test::obliqueView(*blob);
  ReferenceOptions o;
  o.tolerance = 1e-5;
  Frame once = resolveFrame(s, tf, cam, *blob);
  TransferFunction half = tf;
  half.unitDistance *= 2;  // kappa / 2
  Frame twice = resolveFrame(s, half, cam, *blob);
  twice.setLayers({intensityLayer(blob, half)});
  Image a = renderReference(*blob, once, o).image, b = renderReference(*blob, twice, o).image;
  double worst = 0;
  for (std::size_t n = 0; n < a.pixels.size(); ++n)
    for (int c = 0; c < 4; ++c)
      worst = std::max(worst, double(std::abs(a.pixels[n][c] - b.pixels[n][c])));
  EXPECT_LT(worst, 1e-4);
}

TEST(ReferenceMixture, SeveralVolumesNeedCompositing) {
  auto cube = shared(test::constantCube(5, 1.0, 1.0));
  RenderSettings s = slab();
  s.blend = Blend::mip;
  Frame f = resolveFrame(s, constant({1, 1, 1}, 0.5), straightOn(*cube), *cube);
  EXPECT_THROW(f.setLayers({intensityLayer(cube, constant({1, 1, 1}, 0.5))}), Error);
}

}  // namespace
}  // namespace volray
