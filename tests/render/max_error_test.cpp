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
#include "support/phantoms.hpp"

namespace volray {
namespace {

namespace fs = std::filesystem;

struct Outcome {
  AccuracyChoice choice;
  double truth = 0;
};

Outcome run(const Volume& v, const TransferFunction& tf, const Camera& camera, RenderSettings s,
            double target) {
  s.maxError = target;
  Frame frame = resolveFrame(s, tf, camera, v);
  Raycaster raycaster(test::sharedContext());
  raycaster.upload(v, TextureFormat::r32f);
  Outcome out;
  Frame chosen = frameForMaxError(raycaster, frame, v, &out.choice);
  Image image = raycaster.render(chosen);
  ReferenceOptions options;
  options.tolerance = 1e-5;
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

}  // namespace
}  // namespace volray
