#include "core/scene.hpp"

#include <gtest/gtest.h>

#include "core/frame.hpp"

namespace volray {
namespace {

Scene parse(const std::string& text) {
  return Scene::parse(Json::parse(text), "scene.json", "/data");
}

std::string errorOf(const std::string& text) {
  try {
    parse(text);
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Scene, DefaultsAreTheSpecs) {
  Scene s = parse(R"({"volume": "ct.vti"})");
  EXPECT_EQ(s.volume, "/data/ct.vti");  // relative to the scene file's folder
  EXPECT_EQ(s.render.width, 512);
  EXPECT_EQ(s.render.height, 512);
  EXPECT_FALSE(s.render.step.has_value());
  EXPECT_EQ(s.render.classification, Classification::post);
  EXPECT_EQ(s.render.interpolation, Interpolation::linear);
  EXPECT_EQ(s.render.blend, Blend::composite);
  EXPECT_DOUBLE_EQ(s.render.termination, 1e-3);
  EXPECT_EQ(s.render.background, glm::dvec3(0));
  EXPECT_EQ(s.render.shading.model, ShadingModel::none);
  EXPECT_DOUBLE_EQ(s.render.shading.ambient, 0.1);
  EXPECT_DOUBLE_EQ(s.render.shading.diffuse, 0.7);
  EXPECT_DOUBLE_EQ(s.render.shading.specular, 0.2);
  EXPECT_DOUBLE_EQ(s.render.shading.shininess, 10);
  EXPECT_FALSE(s.render.jitter);
}

TEST(Scene, ReadsTheSpecExample) {
  Scene s = parse(R"({
    "volume": "/abs/cranium_ct.vti",
    "transfer_function": {
      "color":   [[-1000, 0, 0, 0], [200, 0.8, 0.5, 0.4], [1500, 1, 1, 0.9]],
      "opacity": [[-1000, 0], [150, 0], [400, 0.4], [2000, 0.9]],
      "unit_distance": 1.0 },
    "camera": { "position": [128, -600, 80], "focal_point": [122, 122, 80],
                "view_up": [0, 0, 1], "view_angle": 30 },
    "render": { "width": 640, "height": 480, "step": 0.5, "classification": "preintegrated",
                "interpolation": "linear", "blend": "composite", "termination": 0.001,
                "background": [0, 0, 0],
                "shading": { "model": "blinn-phong", "ambient": 0.2, "diffuse": 0.7,
                             "specular": 0.3, "shininess": 32 } } })");
  EXPECT_EQ(s.volume, "/abs/cranium_ct.vti");
  ASSERT_TRUE(s.transferFunction.has_value());
  EXPECT_DOUBLE_EQ(s.transferFunction->opacityAt(275), 0.2);
  EXPECT_EQ(*s.camera.position, glm::dvec3(128, -600, 80));
  EXPECT_EQ(s.render.width, 640);
  EXPECT_DOUBLE_EQ(s.render.step->value, 0.5);
  EXPECT_FALSE(s.render.step->voxels);
  EXPECT_EQ(s.render.classification, Classification::preintegrated);
  EXPECT_EQ(s.render.shading.model, ShadingModel::blinnPhong);
  EXPECT_DOUBLE_EQ(s.render.shading.shininess, 32);
  // What it writes, it reads back the same.
  Scene again = Scene::parse(s.toJson(), "again.json", "");
  EXPECT_EQ(again.toJson(), s.toJson());
}

TEST(Scene, ErrorsNameTheFieldByItsJsonPath) {
  EXPECT_EQ(errorOf(R"({"volume": "a.vti", "render": {"widht": 5}})"),
            "scene.json: /render/widht: unknown field");
  EXPECT_EQ(errorOf(R"({"volume": "a.vti", "render": {"width": "big"}})"),
            "scene.json: /render/width: expected an integer, found a string");
  EXPECT_EQ(
      errorOf(R"({"volume": "a.vti", "render": {"blend": "maxip"}})"),
      "scene.json: /render/blend: \"maxip\" is not one of composite|mip|minip|average|isosurface");
  EXPECT_EQ(errorOf(R"({"volume": 3})"), "scene.json: /volume: expected a string, found a number");
  EXPECT_EQ(errorOf(R"({})"), "scene.json: /volume: is required");
  EXPECT_EQ(errorOf(R"({"volume": "a.vti", "camera": {"position": [1, 2]}})"),
            "scene.json: /camera/position: expected an array of 3 numbers");
  EXPECT_EQ(errorOf(R"({"volume": "a.vti", "render": {"shading": {"model": "phong"}}})"),
            "scene.json: /render/shading/model: \"phong\" is not one of "
            "none|blinn-phong|cook-torrance");
  EXPECT_EQ(errorOf(R"({"volume": "a.vti", "render": {"step": -1}})"),
            "scene.json: /render/step: must be positive");
  EXPECT_EQ(errorOf(R"({"volume": "a.vti", "render": {"blend": "isosurface"}})"),
            "scene.json: /render/iso: is required with blend isosurface");
  EXPECT_EQ(errorOf(R"({"volume": "a.vti", "transfer_function": 7})"),
            "scene.json: /transfer_function: expected a preset name or an object, found a number");
}

TEST(Scene, TransferFunctionMayBeAPresetName) {
  Scene s = parse(R"({"volume": "a.vti", "transfer_function": "ct-bone"})");
  EXPECT_EQ(*s.transferFunctionName, "ct-bone");
  TransferFunction tf = s.resolveTransferFunction(-1024, 3071);
  EXPECT_GT(tf.opacityAt(1500), 0.5);
  // No TF at all: the documented default for the value range.
  Scene none = parse(R"({"volume": "a.vti"})");
  EXPECT_DOUBLE_EQ(none.resolveTransferFunction(0, 255).highest(), 255);
}

TEST(Scene, DefaultStepIsHalfTheSmallestSpacing) {
  Volume v;
  v.spacing = {0.9, 0.7, 1.5};
  EXPECT_DOUBLE_EQ(resolveStep(std::nullopt, v), 0.35);
  EXPECT_DOUBLE_EQ(resolveStep(StepLength(0.1), v), 0.1);
  EXPECT_DOUBLE_EQ(resolveStep(StepLength(2, true), v), 1.4);  // voxels of 0.7 mm
}

}  // namespace
}  // namespace volray
