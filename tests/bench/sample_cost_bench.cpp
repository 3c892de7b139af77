// Where a frame's time goes: for the CT and the MRI at 512^2 and 1024^2, unshaded,
// Blinn-Phong and MIP (the scene's TF), empty-space skipping off and on, over a 12-view orbit
// (azimuth +30 degrees per view from the scene's camera): the median frame, the samples taken per
// frame (blended segments, counted by the shader), ns per sample, and the ceiling -- the ns per
// sample of a shader that only takes as many trilinear samples of the volume texture along the same
// rays (shaders/sample_ceiling.frag). The ray caster's own per-sample work is the excess.
//   ./build/tests/volray_bench --benchmark_filter=SampleCost
#include <benchmark/benchmark.h>

#include <algorithm>
#include <filesystem>
#include <numeric>

#include "core/frame.hpp"
#include "core/scene.hpp"
#include "io/volume_reader.hpp"
#include "support/gl_fixture.hpp"

namespace volray {
namespace {

const char* const kScenes[] = {"data/scenes/cranium_ct.json", "data/scenes/mri_ch2better.json"};
constexpr int kViews = 12;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

void SampleCost(benchmark::State& state) {
  std::filesystem::path path = std::filesystem::path(VOLRAY_SOURCE_DIR) / kScenes[state.range(0)];
  Scene scene = Scene::load(path.string());
  if (!std::filesystem::exists(scene.volume)) {
    state.SkipWithError("the scene's volume is absent: run tools/fetch_data.sh");
    return;
  }
  static std::map<std::string, Volume> volumes;
  if (!volumes.count(scene.volume)) volumes.emplace(scene.volume, readVolume(scene.volume));
  const Volume& volume = volumes.at(scene.volume);
  const int size = int(state.range(1));
  const int mode = int(state.range(2));  // 0 unshaded, 1 Blinn-Phong, 2 MIP
  const bool skip = state.range(3) != 0;
  scene.render.width = scene.render.height = size;
  if (mode == 1) scene.render.shading.model = ShadingModel::blinnPhong;
  if (mode == 2) scene.render.blend = Blend::mip;
  scene.render.skipEmpty = skip;
  const char* modeName[] = {" unshaded", " blinn-phong", " mip"};
  state.SetLabel(std::string(state.range(0) == 0 ? "CT" : "MRI") + modeName[mode] +
                 (skip ? " skip" : " no-skip"));

  Raycaster raycaster(test::sharedContext());
  raycaster.upload(volume, TextureFormat::r32f);
  std::vector<double> frameMs, samples, nsPerSample, ceilingNs;
  for (auto _ : state) {
    for (int view = 0; view < kViews; ++view) {
      Scene turned = scene;
      turned.camera.azimuth += 360.0 * view / kViews;
      Frame frame = resolve(turned, volume);
      if (view == 0) raycaster.render(frame);  // warm-up: shader compile, tables
      raycaster.render(frame);
      double ms = raycaster.lastFrameMs();
      std::vector<float> counts = raycaster.countSamples(frame);
      double n = std::accumulate(counts.begin(), counts.end(), 0.0);
      double ceiling = raycaster.drawSampleCeiling(frame, counts);
      frameMs.push_back(ms);
      samples.push_back(n);
      nsPerSample.push_back(n > 0 ? ms * 1e6 / n : 0.0);
      ceilingNs.push_back(n > 0 ? ceiling * 1e6 / n : 0.0);
    }
    state.SetIterationTime(median(frameMs) / 1000.0);
  }
  state.counters["frame_ms"] = median(frameMs);
  state.counters["Msamples"] = median(samples) / 1e6;
  state.counters["ns_per_sample"] = median(nsPerSample);
  state.counters["ceiling_ns"] = median(ceilingNs);
  state.counters["over_ceiling"] =
      median(ceilingNs) > 0 ? median(nsPerSample) / median(ceilingNs) : 0;
}
BENCHMARK(SampleCost)
    ->ArgsProduct({{0, 1}, {512, 1024}, {0, 1, 2}, {0, 1}})
    ->ArgNames({"data", "size", "mode", "skip"})
    ->Iterations(1)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace volray
