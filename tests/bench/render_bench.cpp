// Google Benchmark figures (not tests): frame time of the ray caster on llvmpipe.
//   ./build/tests/volray_bench [--benchmark_filter=Render]
// Frame = draw + glFinish + readback, after one warm-up frame (llvmpipe compiles the
// shader variant on first use).
#include <benchmark/benchmark.h>

#include <filesystem>

#include "core/scene.hpp"
#include "io/volume_reader.hpp"
#include "support/gl_fixture.hpp"
#include "support/phantoms.hpp"

namespace volray {
namespace {

void renderFrames(benchmark::State& state, const Volume& v, const TransferFunction& tf,
                  const Camera& cam, TextureFormat format) {
  RenderSettings s;
  s.width = s.height = int(state.range(0));
  Raycaster r(test::sharedContext());
  r.upload(v, format);
  Frame frame = resolveFrame(s, tf, cam, v);
  r.render(frame);  // warm-up
  for (auto _ : state) benchmark::DoNotOptimize(r.render(frame));
  state.counters["frame_ms"] = r.lastFrameMs();
}

void RenderPhantom(benchmark::State& state) {
  Volume v = test::blobPhantom();
  TransferFunction tf = test::constantTf({1, 1, 1}, 0.05);
  tf.opacity = {{0, 0}, {300, 0.6}};
  renderFrames(state, v, tf, CameraSpec{}.resolve(v.bounds()), TextureFormat::r32f);
}
BENCHMARK(RenderPhantom)->Arg(256)->Arg(512)->Unit(benchmark::kMillisecond)->UseRealTime();

void RenderCranialCt(benchmark::State& state) {
  std::filesystem::path ct = std::filesystem::path(VOLRAY_SOURCE_DIR) / "data/cranium_ct.vti";
  if (!std::filesystem::exists(ct)) {
    state.SkipWithError("data/cranium_ct.vti is absent: run tools/fetch_data.sh");
    return;
  }
  static Volume v = readVolume(ct.string());
  Scene scene;
  scene.camera.azimuth = 180;
  renderFrames(state, v, scene.resolveTransferFunction(v.minValue, v.maxValue),
               scene.camera.resolve(v.bounds()), TextureFormat(state.range(1)));
}
BENCHMARK(RenderCranialCt)
    ->ArgsProduct({{512}, {int(TextureFormat::r32f), int(TextureFormat::r16)}})
    ->ArgNames({"size", "format"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace volray

BENCHMARK_MAIN();
