// A slice view's reslice (core/slice.hpp) at 512 x 512, per plane, on the real CT and on a
// 512^3 synthetic volume (int16 codes, as a CT): the viewer's slice target is 5 ms.
//   ./build/tests/volray_bench --benchmark_filter=Reslice
#include <benchmark/benchmark.h>

#include <filesystem>
#include <optional>
#include <string>

#include "core/slice.hpp"
#include "support/bench_volumes.hpp"

namespace volray {
namespace {

// arg 0: the volume (0 CT, 1 512^3); arg 1: the plane.
void Reslice512(benchmark::State& state) {
  const Volume* v = test::benchVolume(int(state.range(0)), true);
  if (!v) return state.SkipWithError("data/cranium_ct.vti is absent: run tools/fetch_data.sh");
  auto plane = SlicePlane(state.range(1));
  state.SetLabel(std::string(state.range(0) == 0 ? "CT " : "512^3 ") + toString(plane) +
                 (v->compact() ? ", 16-bit codes" : ", floats"));
  SliceFrame f = sliceFrame(plane, SliceConvention::radiological, SliceAlign::world, *v);
  SliceGrid g = sliceGrid(*v, plane, f, centrePosition(*v, f), {{512, 512}});
  for (auto _ : state) benchmark::DoNotOptimize(reslice(*v, g));
}
BENCHMARK(Reslice512)
    ->ArgsProduct({{0, 1}, {0, 1, 2}})
    ->Repetitions(5)
    ->ReportAggregatesOnly(true)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace volray
