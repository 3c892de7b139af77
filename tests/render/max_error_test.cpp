// --max-error against the truth: the chosen setting's image, rendered by the ray caster at
// full size, compared with the CPU reference's exact integral (CONTRACT §9): the true RMSE
// is at most E, and the estimate is at least the true RMSE and at most three times it.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <optional>

#include "core/accuracy.hpp"
#include "core/reference.hpp"
#include "core/scene.hpp"
#include "io/volume_reader.hpp"
#include "render/accuracy_search.hpp"
#include "support/gl_fixture.hpp"
#include "support/layers.hpp"
#include "support/phantoms.hpp"

namespace volray {
namespace {

namespace fs = std::filesystem;

struct Outcome {
  AccuracyChoice choice;
  double truth = 0;
};

Outcome run(const Volume& v, const TransferFunction& tf, const Camera& camera, RenderSettings s,
            double target, double truthTolerance = 1e-5, std::vector<FrameLayer> layers = {}) {
  s.maxError = target;
  Frame frame = resolveFrame(s, tf, camera, v);
  frame.setLayers(std::move(layers));
  Raycaster raycaster(test::sharedContext());
  raycaster.upload(v, TextureFormat::r32f);
  Outcome out;
  Frame chosen = frameForMaxError(raycaster, frame, v, &out.choice);
  Image image = raycaster.render(chosen);
  ReferenceOptions options;
  options.tolerance = truthTolerance;
  out.truth = rmseRgb(image, renderReference(v, chosen, options).image);
  return out;
}

void expectBound(const Outcome& o, double target, const std::string& what) {
  EXPECT_TRUE(o.choice.met) << what;
  EXPECT_LE(o.truth, target) << what;
  EXPECT_GE(o.choice.estimate, o.truth) << what << ": the estimate is below the truth";
  EXPECT_LE(o.choice.estimate, 3 * o.truth + 1e-5) << what << ": the estimate is too loose";
}

TEST(MaxError, TheEstimateBoundsTheTrueErrorOnThePhantom) {
  Volume v = test::blobPhantom();
  TransferFunction tf;
  tf.color = {{0, {0.2, 0.4, 0.8}}, {300, {1, 0.8, 0.6}}};
  tf.opacity = {{0, 0}, {60, 0}, {120, 0.3}, {300, 0.9}};
  CameraSpec spec;
  spec.azimuth = 20;
  Camera camera = spec.resolve(v.bounds());
  for (ShadingModel shading : {ShadingModel::none, ShadingModel::blinnPhong}) {
    RenderSettings s;
    s.width = s.height = 96;
    s.shading.model = shading;
    for (double target : {1.0 / 255, 4.0 / 255, 16.0 / 255}) {
      Outcome o = run(v, tf, camera, s, target);
      expectBound(o, target,
                  std::string(toString(shading)) + " E=" + std::to_string(target * 255) + "/255");
    }
  }
}

// A scene of several volumes (CONTRACT §12): the phantom with a second intensity volume
// on a coarser, shifted grid and a label map, shaded; the truth is the reference of the
// mixture, so the search's probes and its check see every volume. Measured: E = 2/255
// met at a 2 mm step, estimate 7.8e-3, truth 7.6e-3; E = 8/255 at 4 mm, 1.9e-2 and 1.0e-2.
TEST(MaxError, TheEstimateBoundsTheTrueErrorOfSeveralVolumes) {
  Volume v = test::blobPhantom();
  TransferFunction tf;
  tf.color = {{0, {0.2, 0.4, 0.8}}, {300, {1, 0.8, 0.6}}};
  tf.opacity = {{0, 0}, {60, 0}, {120, 0.3}, {300, 0.9}};
  auto second = test::shared(
      test::makeVolume({12, 14, 10}, {2.0, 1.5, 2.0}, {-10, -9, -8}, [](const glm::dvec3& p) {
        double d = glm::length(p - glm::dvec3(-3, 3, 2)) / 8;
        return d < 1 ? 50 * (1 - d * d) : 0.0;
      }));
  TransferFunction green;
  green.color = {{0, {0.1, 0.9, 0.2}}, {50, {0.6, 1.0, 0.3}}};
  green.opacity = {{0, 0.0}, {10, 0.0}, {50, 0.4}};
  auto half = test::shared(test::makeVolume(v.dims, v.spacing, v.origin, [](const glm::dvec3& p) {
    return p.x > 0 && p.y > 0 ? 2.0 : 0.0;
  }));
  CameraSpec spec;
  spec.azimuth = 20;
  Camera camera = spec.resolve(v.bounds());
  RenderSettings s;
  s.width = s.height = 96;
  s.shading.model = ShadingModel::blinnPhong;
  for (double target : {2.0 / 255, 8.0 / 255}) {
    Outcome o =
        run(v, tf, camera, s, target, 1e-5,
            {test::intensityLayer(second, green), test::labelLayer(half, {{2, {1, 0, 1}}}, 0.1)});
    expectBound(o, target, "E=" + std::to_string(target * 255) + "/255");
  }
}

TEST(MaxError, TheEstimateBoundsTheTrueErrorOnTheRealCt) {
  fs::path path = fs::path(VOLRAY_SOURCE_DIR) / "data/cranium_ct.vti";
  if (!fs::exists(path)) GTEST_SKIP() << "the real CT is absent: run tools/fetch_data.sh";
  static Volume ct = readVolume(path.string());
  TransferFunction tf = preset("ct-bone", ct.minValue, ct.maxValue);
  Camera camera = CameraSpec{}.resolve(ct.bounds());
  for (ShadingModel shading : {ShadingModel::none, ShadingModel::blinnPhong}) {
    RenderSettings s;
    s.width = s.height = 128;
    s.shading.model = shading;
    for (double target : {4.0 / 255, 16.0 / 255}) {
      Outcome o = run(ct, tf, camera, s, target);
      expectBound(o, target,
                  std::string(toString(shading)) + " E=" + std::to_string(target * 255) + "/255");
    }
  }
}

// A narrow TF peak on the real MRI puts the error on thin shells, a few per cent of the
// pixels: the 32 x 32 probe of a 256 x 256 frame saw 0.0119 where the image had 0.0170
// (E = 4/255 missed) until sparse probes were refined (core/accuracy.cpp).
TEST(MaxError, TheEstimateBoundsTheTrueErrorOnANarrowPeakOfTheRealMri) {
  fs::path path = fs::path(VOLRAY_SOURCE_DIR) / "data/scenes/mri_ch2better_narrow.json";
  Scene scene = Scene::load(path.string());
  if (!fs::exists(scene.volume)) GTEST_SKIP() << "the real MRI is absent: run tools/fetch_data.sh";
  Volume mri = readVolume(scene.volume);
  Frame frame = resolve(scene, mri);
  RenderSettings s = frame.settings();
  s.width = s.height = 256;
  double target = 4.0 / 255;
  Outcome o = run(mri, frame.tf(), frame.camera(), s, target);
  expectBound(o, target, "MRI, 8-unit peak, E=4/255");
  EXPECT_GT(o.choice.probeRounds, 1);
}

// Every blend mode and optical model on the real CT and MRI, at two sizes: a setting said
// to meet E does (the truth: the chosen frame at full size against the reference), and
// "not met" is said only where the truth misses E. Before the search checked its probes against the
// reference, the CT's isosurface at 400 HU read two equal coarse probes as converged (estimate 0,
// true RMSE 0.009 at 128 x 128: three rays that missed a thin edge).
struct Mode {
  const char* name;
  Blend blend;
  OpticalModel model;
};

void expectEveryModeMeetsItsTarget(const std::string& scenePath, double iso) {
  Scene scene = Scene::load(scenePath);
  if (!fs::exists(scene.volume))
    GTEST_SKIP() << scene.volume << " is absent: run tools/fetch_data.sh";
  Volume v = readVolume(scene.volume);
  Frame frame = resolve(scene, v);
  const Mode modes[] = {{"composite", Blend::composite, OpticalModel::emissionAbsorption},
                        {"emission-only", Blend::composite, OpticalModel::emissionOnly},
                        {"absorption-only", Blend::composite, OpticalModel::absorptionOnly},
                        {"single-scattering", Blend::composite, OpticalModel::singleScattering},
                        {"mip", Blend::mip, OpticalModel::emissionAbsorption},
                        {"minip", Blend::minip, OpticalModel::emissionAbsorption},
                        {"average", Blend::average, OpticalModel::emissionAbsorption},
                        {"isosurface", Blend::isosurface, OpticalModel::emissionAbsorption}};
  const double target = 4.0 / 255;
  int met = 0;
  for (int larger : {0, 1})
    for (const Mode& m : modes) {
      // Single scattering's reference costs 50 times more a ray: smaller frames, and a
      // truth to 1e-3 (a sixteenth of E).
      const bool scattering = m.model == OpticalModel::singleScattering;
      const int size = scattering ? (larger ? 48 : 32) : (larger ? 96 : 48);
      RenderSettings s = frame.settings();
      s.width = s.height = size;
      s.blend = m.blend;
      s.model = m.model;
      s.iso = m.blend == Blend::isosurface ? std::optional<double>(iso) : std::nullopt;
      Outcome o = run(v, frame.tf(), frame.camera(), s, target, scattering ? 1e-3 : 1e-4);
      std::string what = scene.volume + " " + m.name + " " + std::to_string(size) + "^2";
      std::printf("%-60s met %d step %.4g estimate %.5f truth %.5f\n", what.c_str(), o.choice.met,
                  o.choice.settings.step ? o.choice.settings.step->value : 0.0, o.choice.estimate,
                  o.truth);
      std::fflush(stdout);
      // Met exactly when the truth meets E: never a claim the image does not bear out, nor a
      // refusal where the chosen image in fact meets E (the MRI's isosurface at 96 x 96
      // keeps one wrong pixel at every step: a ray that grazes the surface over less than
      // 1/64 voxel, an RMSE of 0.0102 by itself; the whole-frame probe sees it exactly).
      EXPECT_EQ(o.choice.met, o.truth <= target) << what << ": truth " << o.truth;
      met += o.choice.met;
    }
  EXPECT_GE(met, 15) << "of 16";
}

TEST(MaxError, EveryBlendAndModelMeetsItsTargetOnTheRealCt) {
  expectEveryModeMeetsItsTarget(
      (fs::path(VOLRAY_SOURCE_DIR) / "data/scenes/cranium_ct.json").string(), 400);
}

TEST(MaxError, EveryBlendAndModelMeetsItsTargetOnTheRealMri) {
  expectEveryModeMeetsItsTarget(
      (fs::path(VOLRAY_SOURCE_DIR) / "data/scenes/mri_ch2better.json").string(), 100);
}

}  // namespace
}  // namespace volray
