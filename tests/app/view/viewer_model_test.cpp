#include "app/view/viewer_model.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "support/phantoms.hpp"

namespace volray::view {
namespace {

EditState stateWithStep(double mm) {
  EditState s;
  s.tf.opacity = {{0, 0}, {1, 1}};
  s.tf.color = {{0, {1, 1, 1}}};
  s.render.step = StepLength(mm);
  return s;
}

TEST(EditHistory, AnEditThatChangedNothingLeavesNoEntry) {
  EditHistory h;
  EditState s = stateWithStep(1);
  h.begin(s);
  h.end(s);
  EXPECT_EQ(h.undoCount(), 0u);
  EXPECT_FALSE(h.undo(s));
}

TEST(EditHistory, UndoAndRedoWalkTheEdits) {
  EditHistory h;
  EditState s = stateWithStep(1);
  for (double step : {2.0, 3.0}) {
    h.begin(s);
    s.render.step = StepLength(step);
    h.end(s);
  }
  ASSERT_TRUE(h.undo(s));
  EXPECT_EQ(s.render.step->value, 2.0);
  ASSERT_TRUE(h.undo(s));
  EXPECT_EQ(s.render.step->value, 1.0);
  EXPECT_FALSE(h.undo(s));
  ASSERT_TRUE(h.redo(s));
  EXPECT_EQ(s.render.step->value, 2.0);
  // A new edit drops what could have been redone.
  h.begin(s);
  s.tf.opacity[1].a = 0.5;
  h.end(s);
  EXPECT_EQ(h.redoCount(), 0u);
  EXPECT_FALSE(h.redo(s));
}

TEST(EditHistory, ADragIsOneEntryAndTheHistoryIsBounded) {
  EditHistory h(3);
  EditState s = stateWithStep(1);
  h.begin(s);
  for (int frame = 0; frame < 30; ++frame) {
    s.tf.opacity[1].x = 1 + frame;
    h.begin(s);  // ignored while the drag is under way
  }
  h.end(s);
  EXPECT_EQ(h.undoCount(), 1u);
  ASSERT_TRUE(h.undo(s));
  EXPECT_EQ(s.tf.opacity[1].x, 1);
  for (int i = 0; i < 10; ++i) {
    h.begin(s);
    s.render.step = StepLength(10.0 + i);
    h.end(s);
  }
  EXPECT_EQ(h.undoCount(), 3u);
}

TEST(QualityPolicy, TheScaleSettlesWhereInteractionFramesTakeTheTarget) {
  QualityPolicy q;
  q.targetMs = 40;
  // A renderer whose frame time goes with the pixel count: 400 ms at full size.
  for (int i = 0; i < 30; ++i) q.adapt(400 * q.scale * q.scale);
  EXPECT_NEAR(400 * q.scale * q.scale, 40, 1);
  // With 15 ms of panels and presenting, the ray casting gets the other 25.
  for (int i = 0; i < 30; ++i) q.adapt(400 * q.scale * q.scale, 15);
  EXPECT_NEAR(400 * q.scale * q.scale + 15, 40, 1);
  // A fast renderer gets full-size interaction frames, never more.
  for (int i = 0; i < 30; ++i) q.adapt(5 * q.scale * q.scale);
  EXPECT_EQ(q.scale, 1.0);
  EXPECT_FALSE(q.full(0.1));
  EXPECT_TRUE(q.full(0.2));
  q.alwaysFull = true;
  EXPECT_TRUE(q.full(0));
}

TEST(ViewerModel, TheSavedSceneRendersTheViewersFullQualityFrame) {
  Volume volume = test::blobPhantom();
  Scene scene;
  scene.volume = "/data/blob.vti";
  scene.transferFunctionName = "ramp";
  ViewerModel model(scene, volume);
  model.state.render.shading.model = ShadingModel::blinnPhong;
  model.state.tf.opacity.push_back({volume.maxValue * 2, 0.3});
  model.camera.azimuth(33);
  model.camera.elevation(-12);
  Frame viewed = model.frame(320, 200, true);
  Scene saved = model.sceneForView(320, 200, "/data/scenes");
  EXPECT_EQ(saved.volume, "../blob.vti");
  // Through the file's JSON, as `volray render saved.json` reads it.
  Scene reread = Scene::parse(saved.toJson(), "saved.json", "/data/scenes");
  Frame rendered = resolve(reread, volume);
  // The same settings, TF and step; the camera to rounding (resolve re-normalises view-up).
  Json a = rendered.toJson(), b = viewed.toJson();
  a.erase("camera"), b.erase("camera");
  EXPECT_EQ(a, b);
  const Camera &ca = rendered.camera(), &cb = viewed.camera();
  EXPECT_LT(glm::length(ca.position - cb.position), 1e-9);
  EXPECT_LT(glm::length(ca.focalPoint - cb.focalPoint), 1e-9);
  EXPECT_LT(glm::length(ca.up() - cb.up()), 1e-12);
  EXPECT_EQ(ca.viewAngle, cb.viewAngle);
}

TEST(ViewerModel, InteractionFramesHaveFewerPixelsAndALongerStep) {
  Volume volume = test::blobPhantom();
  Scene scene;
  ViewerModel model(scene, volume);
  model.quality.scale = 0.5;
  Frame full = model.frame(400, 300, true);
  Frame quick = model.frame(400, 300, false);
  EXPECT_EQ(quick.width(), 200);
  EXPECT_EQ(quick.height(), 150);
  EXPECT_DOUBLE_EQ(quick.step(), 2 * full.step());
  EXPECT_EQ(quick.tf(), full.tf());
}

// The scene's render.interaction sets the policy and the interaction frame; its JSON
// goes through a saved scene, and out-of-range values are refused naming the field.
TEST(ViewerModel, TheScenesInteractionSettingsDriveTheInteractionFrames) {
  Volume volume = test::blobPhantom();
  Json j = {{"volume", "blob.vti"},
            {"render",
             {{"interaction",
               {{"scale", 0.25}, {"step_factor", 3}, {"target_ms", 0}, {"idle_seconds", 1.5}}}}}};
  Scene scene = Scene::parse(j, "s.json", "");
  ViewerModel model(scene, volume);
  EXPECT_EQ(model.quality.scale, 0.25);
  EXPECT_EQ(model.quality.targetMs, 0);
  EXPECT_EQ(model.quality.idleSeconds, 1.5);
  EXPECT_FALSE(model.quality.full(1.4));
  model.quality.adapt(1000);  // target 0: the scale stays
  EXPECT_EQ(model.quality.scale, 0.25);
  Frame full = model.frame(400, 300, true);
  Frame quick = model.frame(400, 300, false);
  EXPECT_EQ(quick.width(), 100);
  EXPECT_EQ(quick.height(), 75);
  EXPECT_DOUBLE_EQ(quick.step(), 3 * full.step());
  Scene saved = Scene::parse(model.sceneForView(400, 300, "").toJson(), "saved.json", "");
  EXPECT_EQ(saved.render.interaction, scene.render.interaction);
  model.quality.idleSeconds = 0.7;  // as the settings panel's slider sets it
  saved = Scene::parse(model.sceneForView(400, 300, "").toJson(), "saved.json", "");
  EXPECT_EQ(saved.render.interaction.idleSeconds, 0.7);
  EXPECT_FALSE(Scene{}.toJson()["render"].contains("interaction"));  // the defaults: not written
  for (auto [key, bad] : {std::pair<const char*, double>{"scale", 0.1},
                          {"step_factor", 0.5},
                          {"target_ms", -1},
                          {"idle_seconds", 61}}) {
    Json b = {{"volume", "v.vti"}, {"render", {{"interaction", {{key, bad}}}}}};
    try {
      Scene::parse(b, "b.json", "");
      ADD_FAILURE() << key << " = " << bad << " was accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("/render/interaction/") + key),
                std::string::npos)
          << e.what();
    }
  }
}

}  // namespace
}  // namespace volray::view

namespace volray::view {
namespace {

// The volumes panel's edits (CONTRACT §12): a hidden layer leaves the frame, an opacity
// factor divides its unit distance, label edits undo, and the saved scene holds them.
TEST(ViewerModelLayers, EditsReachTheFrameUndoAndTheSavedScene) {
  Volume blob = test::blobPhantom();
  auto labels = std::make_shared<const Volume>(
      test::makeVolume(blob.dims, blob.spacing, blob.origin,
                       [](const glm::dvec3& p) { return p.x > 0 ? 4.0 : 0.0; }));
  Scene scene;
  scene.volume = "blob.vti";
  SceneLayer layer;
  layer.volume = "labels.nii";
  layer.labels = LabelSpec{};
  scene.layers = {layer};
  ViewerModel model(scene, blob);
  Scene full = scene;
  model.setLayers(resolveLayers(full, {labels}));
  ASSERT_EQ(model.state.layers.size(), 1u);
  EXPECT_EQ(model.frame(16, 16, true).layers().size(), 1u);

  EditState before = model.state;
  model.history.begin(before);
  model.state.layers[0].opacity = 0.5;
  model.state.layers[0].layer.labels.entries[1].visible = false;  // entries: 0, 4
  model.state.layers[0].layer.labels.entries[1].color = {0.1, 0.2, 0.3};
  model.history.end(model.state);
  Frame f = model.frame(16, 16, true);
  ASSERT_EQ(f.layers().size(), 1u);
  EXPECT_DOUBLE_EQ(f.layers()[0].unitDistance, 2.0);  // 1 mm / 0.5
  EXPECT_FALSE(f.layers()[0].labels.entries[1].visible);

  Scene saved = model.sceneForView(16, 16, "");
  ASSERT_TRUE(saved.layers[0].labels);
  EXPECT_EQ(saved.layers[0].opacity, 0.5);
  EXPECT_TRUE(saved.layers[0].labels->visible->empty());
  ASSERT_EQ(saved.layers[0].labels->entries.size(), 2u);
  EXPECT_EQ(saved.layers[0].labels->entries[1].color, glm::dvec3(0.1, 0.2, 0.3));

  ASSERT_TRUE(model.undo());
  EXPECT_TRUE(model.state.layers[0].layer.labels.entries[1].visible);
  model.state.layers[0].visible = false;
  EXPECT_TRUE(model.frame(16, 16, true).layers().empty());
}

}  // namespace
}  // namespace volray::view
