// What empty-space skipping costs outside the frame: building the brick grid at upload, and
// the occupancy rebuilt on every TF edit, on the real CT and on a 512^3 synthetic volume.
//   ./build/tests/volray_bench --benchmark_filter=Brick
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>

#include "core/bricks.hpp"
#include "io/volume_reader.hpp"
#include "support/bench_volumes.hpp"

namespace volray {
namespace {

const Volume* volumeFor(int which) {
  return test::benchVolume(which);
}

// What an upload builds (render/volume_upload.cpp): the 8-voxel grid from the voxels
// (arg 1 = 0); arg 1 = 1: the 4-voxel grid MIP / MinIP build on their first frame (there
// from texels read back, here from the voxels).
void BrickGridBuild(benchmark::State& state) {
  const Volume* v = volumeFor(int(state.range(0)));
  if (!v) return state.SkipWithError("data/cranium_ct.vti is absent: run tools/fetch_data.sh");
  int edge = state.range(1) != 0 ? kExtremumBrickVoxels : kBrickVoxels;
  state.SetLabel(std::string(state.range(0) == 0 ? "CT" : "512^3") + ", " + std::to_string(edge) +
                 "-voxel grid");
  for (auto _ : state) benchmark::DoNotOptimize(buildBrickGrid(*v, edge));
}
BENCHMARK(BrickGridBuild)
    ->ArgsProduct({{0, 1}, {0, 1}})
    ->Iterations(3)
    ->Unit(benchmark::kMillisecond);

void BrickOccupancyOnTfEdit(benchmark::State& state) {
  const Volume* v = volumeFor(int(state.range(0)));
  if (!v) return state.SkipWithError("data/cranium_ct.vti is absent: run tools/fetch_data.sh");
  state.SetLabel(state.range(0) == 0 ? "CT, ct-bone" : "512^3, ct-bone");
  BrickGrid g = buildBrickGrid(*v);
  TransferFunction tf = preset("ct-bone", v->minValue, v->maxValue);
  // What a TF edit recomputes: which bricks are empty, and their leap distances.
  for (auto _ : state) {
    std::vector<std::uint8_t> empty = emptyBricks(g, tf, 1.0);
    for (int o = 0; o < 8; ++o) benchmark::DoNotOptimize(octantLeapDistances(empty, g.count, o));
  }
  state.counters["bricks"] = double(g.range.size());
}
BENCHMARK(BrickOccupancyOnTfEdit)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace volray
