// What each feature costs: frame time of the real CT at 512 x 512 (default scene: ct-bone,
// seen from the front, step half a voxel) with one feature changed from the baseline,
// all in one run.  ./build/tests/volray_bench --benchmark_filter=Feature
#include <benchmark/benchmark.h>

#include <filesystem>
#include <functional>

#include "core/frame.hpp"
#include "io/volume_reader.hpp"
#include "support/gl_fixture.hpp"

namespace volray {
namespace {

struct Feature {
  const char* name;
  std::function<void(RenderSettings&)> apply;
};

const Feature kFeatures[] = {
    {"baseline", [](RenderSettings&) {}},
    {"early_termination_off", [](RenderSettings& s) { s.termination = 0; }},
    {"jitter", [](RenderSettings& s) { s.jitter = true; }},
    {"texture_r32f", [](RenderSettings& s) { s.textureFormat = TextureFormat::r32f; }},
    {"interpolation_nearest", [](RenderSettings& s) { s.interpolation = Interpolation::nearest; }},
    {"interpolation_cubic", [](RenderSettings& s) { s.interpolation = Interpolation::cubic; }},
    {"classification_pre", [](RenderSettings& s) { s.classification = Classification::pre; }},
    {"classification_preintegrated",
     [](RenderSettings& s) { s.classification = Classification::preintegrated; }},
    {"blinn_phong_central", [](RenderSettings& s) { s.shading.model = ShadingModel::blinnPhong; }},
    {"blinn_phong_precomputed",
     [](RenderSettings& s) {
       s.shading.model = ShadingModel::blinnPhong;
       s.gradient = GradientSource::precomputed;
     }},
    {"blinn_phong_sobel",
     [](RenderSettings& s) {
       s.shading.model = ShadingModel::blinnPhong;
       s.gradient = GradientSource::sobel;
     }},
    {"cook_torrance_central",
     [](RenderSettings& s) { s.shading.model = ShadingModel::cookTorrance; }},
    {"gradient_opacity", [](RenderSettings& s) { s.gradientOpacity = glm::dvec2(50, 500); }},
    {"blend_mip", [](RenderSettings& s) { s.blend = Blend::mip; }},
    {"blend_minip", [](RenderSettings& s) { s.blend = Blend::minip; }},
    {"blend_average", [](RenderSettings& s) { s.blend = Blend::average; }},
    {"blend_isosurface",
     [](RenderSettings& s) {
       s.blend = Blend::isosurface;
       s.iso = 400;
     }},
    {"blend_isosurface_shaded",
     [](RenderSettings& s) {
       s.blend = Blend::isosurface;
       s.iso = 400;
       s.shading.model = ShadingModel::blinnPhong;
     }},
};

void FeatureCost(benchmark::State& state) {
  std::filesystem::path ct = std::filesystem::path(VOLRAY_SOURCE_DIR) / "data/cranium_ct.vti";
  if (!std::filesystem::exists(ct)) {
    state.SkipWithError("data/cranium_ct.vti is absent: run tools/fetch_data.sh");
    return;
  }
  static Volume v = readVolume(ct.string());
  const auto& feature = kFeatures[state.range(0)];
  state.SetLabel(feature.name);
  Scene scene;
  scene.camera.azimuth = 180;
  RenderSettings s;
  feature.apply(s);
  Raycaster r(test::sharedContext());
  r.upload(v, s.textureFormat == TextureFormat::automatic ? TextureFormat::r32f : s.textureFormat);
  scene.render = s;
  Frame frame = resolve(scene, v);
  r.render(frame);  // warm-up: shader JIT, tables
  for (auto _ : state) {
    r.render(frame);
    state.SetIterationTime(r.lastFrameMs() / 1000.0);  // the frame alone
  }
}
BENCHMARK(FeatureCost)
    ->DenseRange(0, int(std::size(kFeatures)) - 1)
    ->Iterations(3)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace volray
