// Flags, sweep values and overrides are patches of the scene's JSON, checked by the scene's
// own rules: one rule and one message per setting, naming who set it.
#include "core/scene_patch.hpp"

#include <gtest/gtest.h>

#include "core/scene.hpp"

namespace volray {
namespace {

Scene patched(const ScenePatch& patch, Json scene = {{"volume", "a.vti"}}) {
  patch.applyTo(scene);
  return Scene::parse(scene, "scene.json", "", &patch.origins());
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

ScenePatch patchOf(std::initializer_list<std::pair<const char*, const char*>> flags) {
  ScenePatch p;
  for (auto [name, value] : flags) {
    const SettingKey* key = findSettingKey(name);
    EXPECT_NE(key, nullptr) << name;
    if (key) p.set(*key, value, std::string("--") + name);
  }
  return p;
}

TEST(ScenePatch, FlagsSetTheScenesFields) {
  Scene s = patched(patchOf({{"size", "640x480"},
                             {"step", "0.25"},
                             {"blend", "isosurface"},
                             {"iso", "400"},
                             {"shading", "blinn-phong"},
                             {"classify", "preintegrated"},
                             {"preint-size", "512"},
                             {"background", "0.1,0.2,0.3"},
                             {"azimuth", "90"},
                             {"jitter", "true"},
                             {"tf", "ct-bone"}}));
  EXPECT_EQ(s.render.width, 640);
  EXPECT_EQ(s.render.height, 480);
  EXPECT_DOUBLE_EQ(s.render.step->value, 0.25);
  EXPECT_EQ(s.render.blend, Blend::isosurface);
  EXPECT_DOUBLE_EQ(*s.render.iso, 400);
  EXPECT_EQ(s.render.shading.model, ShadingModel::blinnPhong);
  EXPECT_EQ(s.render.classification, Classification::preintegrated);
  EXPECT_EQ(s.render.preintegrationTableSize, 512);
  EXPECT_EQ(s.render.background, glm::dvec3(0.1, 0.2, 0.3));
  EXPECT_DOUBLE_EQ(s.camera.azimuth, 90);
  EXPECT_TRUE(s.render.jitter);
  EXPECT_EQ(*s.transferFunctionName, "ct-bone");
}

TEST(ScenePatch, OverridesTheFileAndKeepsItsOtherFields) {
  Json file = {{"volume", "a.vti"},
               {"render", {{"step", 1.0}, {"shading", {{"model", "cook-torrance"}}}}}};
  Scene s = patched(patchOf({{"step", "0.5v"}}), file);
  EXPECT_DOUBLE_EQ(s.render.step->value, 0.5);
  EXPECT_TRUE(s.render.step->voxels);
  EXPECT_EQ(s.render.shading.model, ShadingModel::cookTorrance);
  // A later patch wins.
  ScenePatch p = patchOf({{"blend", "mip"}});
  p.append(patchOf({{"blend", "minip"}}));
  EXPECT_EQ(patched(p).render.blend, Blend::minip);
  EXPECT_EQ(patched(patchOf({{"size", "256"}})).render.height, 256);  // N means N x N
}

TEST(ScenePatch, SyntaxErrorsNameTheFlag) {
  EXPECT_EQ(errorOf([] { patchOf({{"step", "abc"}}); }), "--step: \"abc\" is not a number");
  EXPECT_EQ(errorOf([] { patchOf({{"step", "0.5vv"}}); }), "--step: \"0.5vv\" is not a number");
  EXPECT_EQ(errorOf([] {
              patchOf({{"size", "12xy"}});
            }),
            "--size: \"12xy\" is not WxH (or N for N x N)");
  EXPECT_EQ(errorOf([] {
              patchOf({{"background", "1,2"}});
            }),
            "--background: \"1,2\" is not three comma-separated numbers");
  EXPECT_EQ(errorOf([] {
              patchOf({{"preint-size", "2.5"}});
            }),
            "--preint-size: \"2.5\" is not an integer");
  EXPECT_EQ(errorOf([] {
              patchOf({{"termination", "nan"}});
            }),
            "--termination: \"nan\" is not a number");
  ScenePatch p;
  EXPECT_EQ(errorOf([&] {
              p.set("stepp=1", "--sweep");
            }).rfind("--sweep: \"stepp=1\" is not KEY=VALUE", 0),
            0u);
}

TEST(ScenePatch, ValueErrorsComeFromTheScenesRuleAndNameTheFlag) {
  auto fails = [](const char* name, const char* value) {
    return errorOf([&] { patched(patchOf({{name, value}})); });
  };
  EXPECT_EQ(fails("step", "-1"), "--step (/render/step): must be positive");
  EXPECT_EQ(fails("step", "0v"), "--step (/render/step): must be positive");
  EXPECT_EQ(fails("termination", "1"), "--termination (/render/termination): must be in [0, 1)");
  EXPECT_EQ(fails("size", "0x5"), "--size (/render/width): must be positive");
  EXPECT_EQ(fails("blend", "maxip"),
            "--blend (/render/blend): \"maxip\" is not one of "
            "composite|mip|minip|average|isosurface");
  EXPECT_EQ(fails("preint-size", "1"),
            "--preint-size (/render/preintegration/table_size): must be in [2, 4096]");
  EXPECT_EQ(fails("blend", "isosurface"),
            "scene.json: /render/iso: is required with blend isosurface");
}

TEST(ScenePatch, NamesAndAliasesFindOneKey) {
  EXPECT_EQ(findSettingKey("classify"), findSettingKey("classification"));
  EXPECT_EQ(findSettingKey("preint_size"), findSettingKey("preintegration-table-size"));
  EXPECT_EQ(findSettingKey("texture_format"), findSettingKey("texture-format"));
  EXPECT_EQ(findSettingKey("nonsense"), nullptr);
  // Every row's field exists in the scene: a valid value through each key parses.
  const std::map<std::string, std::string> samples = {
      {"size", "64x32"},
      {"step", "0.5"},
      {"tf", "ramp"},
      {"azimuth", "10"},
      {"elevation", "-5"},
      {"background", "1,1,1"},
      {"max-error", "0.004"},
      {"crop", "0,1,0,1,0,1"},
      {"clip-plane", "0,0,0,1,0,0"},
      {"termination", "0"},
      {"jitter", "true"},
      {"skip-empty", "false"},
      {"idle-delay", "0.5"},
      {"interaction-scale", "0.25"},
      {"interaction-step-factor", "4"},
      {"interpolation", "cubic"},
      {"blend", "average"},
      {"iso", "3"},
      {"shading", "cook-torrance"},
      {"gradient", "sobel"},
      {"classification", "pre"},
      {"preintegration-table-size", "64"},
      {"preintegration-method", "no-self-attenuation"},
      {"texture-format", "r16"},
      {"tf-table-size", "256"},
      {"model", "absorption-only"},
      {"albedo", "0.5"},
      {"phase", "rayleigh"},
      {"phase-g", "0.3"},
      {"light-direction", "1,0,0"},
      {"light-position", "0,0,100"},
      {"light-intensity", "20"},
      {"shadows", "light-volume"},
      {"shadow-step", "1"},
      {"light-volume-scale", "0.25"},
      {"labels", "seg.nii"},
      {"label-table", "seg.txt"},
      {"label-visible", "1,2"},
      {"label-mode", "tint"},
      {"overlay", "pet.nii"},
      {"overlay-tf", "ramp"},
      {"orientation-marker", "axes"},
      {"color-bar", "true"},
      {"units", "HU"},
      {"scale-bar", "true"},
      {"scale-bar-length", "20"},
      {"label", "{name} {frame}"},
      {"annotation-placement", "overlay"},
      {"font-size", "12"},
      {"layout", "four-up"},
      {"convention", "neurological"},
      {"slice-align", "volume"},
      {"crosshair", "1,2,3"},
      {"slice-window", "400"},
      {"slice-level", "40"},
      {"slice-tf-colors", "true"}};
  // Keys that come in pairs: the other one's value too.
  const std::map<std::string, std::string> companions = {{"slice-window", "slice-level=40"},
                                                         {"slice-level", "slice-window=400"}};
  EXPECT_EQ(samples.size(), settingKeys().size()) << "a key was added: give it a sample here";
  for (const SettingKey& key : settingKeys()) {
    ScenePatch p;
    // A key of an added volume needs that volume (--labels, --overlay), which is entry 1.
    std::string pointer = key.pointer;
    for (const char* role : {"@labels", "@overlay"})
      if (pointer.rfind(std::string("/volumes/") + role, 0) == 0) {
        p.set(*findSettingKey(role + 1), role == std::string("@labels") ? "seg.nii" : "pet.nii",
              role);
        pointer = "/volumes/1" + pointer.substr(9 + std::string(role).size());
      }
    p.set(key, samples.at(key.name), key.name);
    if (auto c = companions.find(key.name); c != companions.end()) p.set(c->second, "test");
    Scene s = patched(p);
    Json written = s.toJson();
    if (pointer != key.pointer) {
      EXPECT_TRUE(written.contains(Json::json_pointer(pointer))) << key.name;
    } else if (std::string(key.name) != "size" && std::string(key.name) != "tf") {
      EXPECT_TRUE(written.contains(Json::json_pointer(key.pointer))) << key.name;
    }
  }
}

}  // namespace
}  // namespace volray

namespace volray {
namespace {

TEST(ScenePatch, CropAndClipPlaneFlagsSetTheRenderFields) {
  Scene s = patched(patchOf({{"crop", "-50,50,0,100,10,20"}, {"clip-plane", "1,2,3,0,0,2"}}));
  ASSERT_TRUE(s.render.crop);
  EXPECT_EQ(s.render.crop->lo, glm::dvec3(-50, 0, 10));
  EXPECT_EQ(s.render.crop->hi, glm::dvec3(50, 100, 20));
  ASSERT_TRUE(s.render.clipPlane);
  EXPECT_EQ(s.render.clipPlane->origin, glm::dvec3(1, 2, 3));
  EXPECT_EQ(s.render.clipPlane->normal, glm::dvec3(0, 0, 1));  // normalised
  // Written and read back, the same settings.
  Scene again = Scene::parse(s.toJson(), "again.json", "");
  EXPECT_EQ(again.render.crop, s.render.crop);
  EXPECT_EQ(again.render.clipPlane, s.render.clipPlane);
}

TEST(ScenePatch, CropAndClipPlaneErrorsNameTheFlag) {
  EXPECT_EQ(errorOf([] {
              patched(patchOf({{"crop", "0,1,0,1,5,4"}}));
            }),
            "--crop (/render/crop): must be [xmin, xmax, ymin, ymax, zmin, zmax] (world mm) "
            "with each min < max");
  EXPECT_EQ(errorOf([] {
              patched(patchOf({{"crop", "0,1,0,1"}}));
            }),
            "--crop (/render/crop): expected an array of 6 numbers");
  EXPECT_EQ(errorOf([] {
              patched(patchOf({{"clip-plane", "0,0,0,0,0,0"}}));
            }),
            "--clip-plane (/render/clip_plane/normal): must not be zero");
  EXPECT_EQ(errorOf([] {
              patched(patchOf({{"clip-plane", "0,0,0,1"}}));
            }),
            "--clip-plane: \"0,0,0,1\" is not six numbers ox,oy,oz,nx,ny,nz");
  EXPECT_EQ(errorOf([] {
              Scene::parse(
                  {{"volume", "a.vti"}, {"render", {{"clip_plane", {{"origin", {0, 0, 0}}}}}}},
                  "s.json", "");
            }),
            "s.json: /render/clip_plane/normal: is required (it points to the side that is kept)");
}

}  // namespace
}  // namespace volray
