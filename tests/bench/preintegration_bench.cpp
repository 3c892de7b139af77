// Pre-integration table build times (CPU, one thread): the full table with self-attenuation
// and the integral-function approximation, for the ct-bone preset over the CT's range.
#include <benchmark/benchmark.h>

#include "core/preintegration.hpp"

namespace volray {
namespace {

void BuildPreintegrationTable(benchmark::State& state) {
  TransferFunction tf = preset("ct-bone", -1024, 3071);
  int n = int(state.range(0));
  auto method = PreintegrationMethod(state.range(1));
  for (auto _ : state)
    benchmark::DoNotOptimize(buildPreintegrationTable(tf, -1024, 2986, n, 0.4785, method));
}
BENCHMARK(BuildPreintegrationTable)
    ->ArgsProduct({{256, 512, 1024},
                   {int(PreintegrationMethod::full), int(PreintegrationMethod::noSelfAttenuation)}})
    ->ArgNames({"n", "method"})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace volray
