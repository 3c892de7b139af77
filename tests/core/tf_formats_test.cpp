#include "core/tf_formats.hpp"

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/scene.hpp"
#include "support/temp_dir.hpp"

namespace volray {
namespace {

TransferFunction sample() {
  TransferFunction tf;
  tf.color = {{-1000, {0, 0, 0}}, {200, {0.8, 0.5, 0.4}}, {1500, {1, 1, 0.9}}};
  tf.opacity = {{-1000, 0}, {150, 0}, {400, 0.4}, {2000, 0.9}};
  return tf;
}

void expectSame(const TransferFunction& a, const TransferFunction& b) {
  ASSERT_EQ(a.color.size(), b.color.size());
  ASSERT_EQ(a.opacity.size(), b.opacity.size());
  for (std::size_t k = 0; k < a.color.size(); ++k) {
    EXPECT_DOUBLE_EQ(a.color[k].x, b.color[k].x);
    for (int c = 0; c < 3; ++c) EXPECT_DOUBLE_EQ(a.color[k].rgb[c], b.color[k].rgb[c]);
  }
  for (std::size_t k = 0; k < a.opacity.size(); ++k) {
    EXPECT_DOUBLE_EQ(a.opacity[k].x, b.opacity[k].x);
    EXPECT_DOUBLE_EQ(a.opacity[k].a, b.opacity[k].a);
  }
}

TEST(TfFormats, EveryFormatRoundTrips) {
  test::TempDir dir;
  const std::pair<TfFormat, const char*> formats[] = {
      {TfFormat::volray, "a.json"}, {TfFormat::paraview, "b.json"}, {TfFormat::slicer, "c.vp"}};
  for (auto [format, name] : formats) {
    writeTransferFunctionFile(dir.file(name), sample(), format);
    expectSame(sample(), readTransferFunctionFile(dir.file(name)));
  }
}

// As ParaView's "Save preset" writes it (an array of presets, four numbers per opacity point).
TEST(TfFormats, ReadsAHandWrittenParaViewPreset) {
  Json j = Json::parse(R"([{
    "ColorSpace": "RGB", "Name": "bone-ish", "NanColor": [1, 1, 0],
    "Points": [-1000, 0, 0.5, 0, 300, 0.1, 0.5, 0, 1500, 0.8, 0.5, 0],
    "RGBPoints": [-1000, 0, 0, 0, 300, 0.9, 0.7, 0.5, 1500, 1, 1, 1]
  }])");
  TransferFunction tf = readParaViewPreset(j, "bone.json");
  EXPECT_DOUBLE_EQ(tf.opacityAt(900), 0.45);
  EXPECT_DOUBLE_EQ(tf.colorAt(300).g, 0.7);
  // A colour map alone gets ParaView's default opacity ramp over its range.
  Json cmap = Json::parse(R"({"Name": "gray", "RGBPoints": [0, 0, 0, 0, 10, 1, 1, 1]})");
  EXPECT_DOUBLE_EQ(readParaViewPreset(cmap, "gray.json").opacityAt(2.5), 0.25);
}

TEST(TfFormats, RefusesCurvedParaViewSegments) {
  Json j = Json::parse(
      R"({"RGBPoints": [0, 0, 0, 0, 1, 1, 1, 1], "Points": [0, 0, 0.5, 0, 1, 1, 0.3, 0.2]})");
  try {
    readParaViewPreset(j, "curved.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("curved.json: /Points/4: midpoint 0.300000"),
              std::string::npos)
        << e.what();
  }
}

// The example of 3D Slicer's volume rendering documentation (CT-AAA-like).
TEST(TfFormats, ReadsSlicersDocumentedExample) {
  std::string vp =
      "1\n1\n0.9\n0.1\n0.2\n10\n"
      "14 -3024 0 -86.9767 0 45.3791 0.169643 139.919 0.589286 347.907 0.607143 1224.16 0.607143 "
      "3071 0.616071\n"
      "4 0 1 255 1\n"
      "28 -3024 0 0 0 -86.9767 0 0.25098 1 45.3791 1 0 0 139.919 1 0.894893 0.894893 347.907 1 1 "
      "0.25098 1224.16 1 1 1 3071 0.827451 0.658824 1\n";
  TransferFunction tf = readSlicerVolumeProperty(vp, "aaa.vp");
  EXPECT_EQ(tf.opacity.size(), 7u);
  EXPECT_EQ(tf.color.size(), 7u);
  EXPECT_DOUBLE_EQ(tf.opacityAt(3071), 0.616071);
  EXPECT_DOUBLE_EQ(tf.colorAt(45.3791).r, 1.0);
  EXPECT_DOUBLE_EQ(tf.unitDistance, 1.0);
  // The technique: shade flag 1, diffuse 0.9, ambient 0.1, specular 0.2, power 10.
  std::optional<Shading> technique;
  readSlicerVolumeProperty(vp, "aaa.vp", &technique);
  ASSERT_TRUE(technique);
  EXPECT_EQ(technique->model, ShadingModel::blinnPhong);
  EXPECT_DOUBLE_EQ(technique->diffuse, 0.9);
  EXPECT_DOUBLE_EQ(technique->ambient, 0.1);
  EXPECT_DOUBLE_EQ(technique->specular, 0.2);
  EXPECT_DOUBLE_EQ(technique->shininess, 10);
  // Unshaded: the flag 0.
  readSlicerVolumeProperty("1\n0" + vp.substr(3), "flat.vp", &technique);
  ASSERT_TRUE(technique);
  EXPECT_EQ(technique->model, ShadingModel::none);
}

TEST(TfFormats, ASlicerPresetsTechniqueAppliesUnlessTheSceneSetsShading) {
  test::TempDir dir;
  TransferFunction tf;
  tf.opacity = {{0, 0}, {100, 0.5}};
  tf.color = {{0, {1, 1, 1}}};
  Shading shiny;
  shiny.model = ShadingModel::blinnPhong;
  shiny.diffuse = 0.6, shiny.ambient = 0.3, shiny.specular = 0.5, shiny.shininess = 40;
  writeTransferFunctionFile(dir.file("shiny.vp"), tf, TfFormat::slicer, &shiny);
  std::optional<Shading> technique;
  readTransferFunctionFile(dir.file("shiny.vp"), nullptr, &technique);
  ASSERT_TRUE(technique);
  EXPECT_EQ(*technique, shiny);  // written and read back

  Json json = {{"volume", "a.vti"}, {"transfer_function", dir.file("shiny.vp")}};
  Scene plain = Scene::parse(json, "s.json", "");
  std::optional<Shading> t;
  plain.resolveTransferFunction(0, 100, &t);
  EXPECT_EQ(plain.renderWith(t).shading, shiny);
  json["render"] = {{"shading", {{"model", "none"}}}};
  Scene overridden = Scene::parse(json, "s.json", "");
  overridden.resolveTransferFunction(0, 100, &t);
  EXPECT_EQ(overridden.renderWith(t).shading.model, ShadingModel::none);
  // A preset or inline TF carries no technique.
  Scene preset = Scene::parse({{"volume", "a.vti"}, {"transfer_function", "ramp"}}, "p.json", "");
  preset.resolveTransferFunction(0, 100, &t);
  EXPECT_FALSE(t);
}

TEST(TfFormats, BadFilesNameWhatIsWrong) {
  auto error = [](const std::function<void()>& f) {
    try {
      f();
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_EQ(error([] { readSlicerVolumeProperty("1 1 0.9", "x.vp"); }),
            "x.vp: not a Slicer .vp file: no ambient");
  EXPECT_NE(error([] {
              readSlicerVolumeProperty("1 1 0.9 0.1 0.2 10 3 0 0 1", "x.vp");
            }).find("multiple of 2"),
            std::string::npos);
  EXPECT_NE(error([] {
              readSlicerVolumeProperty("1 1 0.9 0.1 0.2 10 4 0 0 1 1.5 2 0 1 4 0 0 0 0", "x.vp");
            }).find("x.vp: /opacity/1: opacity 1.500000 is outside [0, 1]"),
            std::string::npos);
  EXPECT_NE(error([] {
              readParaViewPreset(Json::parse(R"({"RGBPoints": [0, 1, 1]})"), "p.json");
            }).find("p.json: /RGBPoints: expected a non-empty multiple of 4 numbers"),
            std::string::npos);
  EXPECT_NE(error([] {
              readParaViewPreset(Json::parse("[]"), "e.json");
            }).find("e.json: the preset array is empty"),
            std::string::npos);
}

}  // namespace
}  // namespace volray

namespace volray {
namespace {

// The example of Slicer's documentation (a .vp.json of volume-property-schema v1.0.0).
const char* kSlicerVpJson = R"({
  "@schema": "https://raw.githubusercontent.com/slicer/slicer/main/Modules/Loadable/VolumeRendering/Resources/Schema/volume-property-schema-v1.0.0.json#",
  "volumeProperties": [{
    "effectiveRange": [0.0, 220.0],
    "components": [{
      "shade": true,
      "lighting": {"diffuse": 1.0, "ambient": 0.2, "specular": 0.0, "specularPower": 1.0},
      "rgbTransferFunction": {"type": "colorTransferFunction", "points": [
        {"x": 0.0, "color": [0.0, 0.0, 0.0]}, {"x": 20.0, "color": [0.168627, 0.0, 0.0]},
        {"x": 40.0, "color": [0.403922, 0.145098, 0.0784314]},
        {"x": 40.0, "color": [0.403922, 0.145098, 0.0784314]},
        {"x": 120.0, "color": [0.780392, 0.607843, 0.380392]},
        {"x": 220.0, "color": [0.847059, 0.835294, 0.788235]},
        {"x": 1024.0, "color": [1.0, 1.0, 1.0]}]},
      "scalarOpacityUnitDistance": 2.5,
      "scalarOpacity": {"type": "piecewiseLinearFunction", "points": [
        {"x": 0.0, "y": 0.0}, {"x": 120.0, "y": 0.3}, {"x": 220.0, "y": 0.375},
        {"x": 1024.0, "y": 0.5}]},
      "gradientOpacity": {"type": "piecewiseLinearFunction", "points": [
        {"x": 0.0, "y": 1.0}, {"x": 255.0, "y": 1.0}]}
    }]
  }]
})";

TEST(SlicerJson, ReadsTheDocumentedExampleWithItsTechnique) {
  std::optional<Shading> technique;
  TransferFunction tf = readSlicerVolumePropertyJson(parseJson(kSlicerVpJson, "ex.vp.json"),
                                                     "ex.vp.json", &technique);
  ASSERT_EQ(tf.color.size(), 7u);
  ASSERT_EQ(tf.opacity.size(), 4u);
  EXPECT_DOUBLE_EQ(tf.opacityAt(170), 0.3375);
  EXPECT_DOUBLE_EQ(tf.unitDistance, 2.5);
  EXPECT_EQ(tf.colorAt(120), glm::dvec3(0.780392, 0.607843, 0.380392));
  ASSERT_TRUE(technique);
  EXPECT_EQ(technique->model, ShadingModel::blinnPhong);
  EXPECT_DOUBLE_EQ(technique->diffuse, 1.0);
  EXPECT_DOUBLE_EQ(technique->ambient, 0.2);
  EXPECT_DOUBLE_EQ(technique->shininess, 1.0);
  // Written and read back: the same function and technique.
  Json back = writeSlicerVolumePropertyJson(tf, &*technique);
  std::optional<Shading> again;
  EXPECT_EQ(readSlicerVolumePropertyJson(back, "back", &again), tf);
  EXPECT_EQ(again->diffuse, technique->diffuse);
  EXPECT_NE(back["@schema"].get<std::string>().find("volume-property-schema-v1.0.0.json#"),
            std::string::npos);
}

TEST(SlicerJson, RefusesWhatItCannotHoldNamingWhere) {
  Json j = parseJson(kSlicerVpJson, "ex.vp.json");
  Json curved = j;
  curved["volumeProperties"][0]["components"][0]["scalarOpacity"]["points"][1]["sharpness"] = 0.5;
  Json empty = j;
  empty["volumeProperties"] = Json::array();
  Json noColor = j;
  noColor["volumeProperties"][0]["components"][0]["rgbTransferFunction"]["points"][2].erase(
      "color");
  struct Case {
    Json json;
    std::string message;
  } cases[] = {
      {curved, "/components/0/scalarOpacity/points/1: midpoint 0.5 and sharpness 0.5"},
      {empty, "no volumeProperties array"},
      {noColor, "/rgbTransferFunction: each point needs \"color\""},
  };
  for (const Case& c : cases) {
    try {
      readSlicerVolumePropertyJson(c.json, "ex.vp.json");
      ADD_FAILURE() << c.message;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(tfFormatOfPath("a/CT.VP.json"), TfFormat::slicerJson);
  EXPECT_EQ(tfFormatOfPath("bone.vp"), TfFormat::slicer);
  EXPECT_FALSE(tfFormatOfPath("bone.json"));
}

}  // namespace
}  // namespace volray
