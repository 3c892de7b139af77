// Load time per format of one 512^3 int16 CT-like volume (256 MiB of voxels): the same
// voxels written once as .vti (VTK's default: zlib, base64 appended), .nii, .nii.gz, .mha and
// a DICOM series of 512 files, then read back through readVolume (header checks, VTK reader,
// conversion to codes, finalize), as `volray render` loads them.
//   ./build/tests/volray_bench --benchmark_filter=LoadVolume
// Writes ~1.6 GB under the system's temporary folder and removes it at exit; with
// VOLRAY_LOAD_FILES=DIR it writes them there once and keeps them (tools/bench/measure_load.sh
// reads them with whole processes).
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "io/volume_reader.hpp"
#include "support/phantoms.hpp"

namespace volray {
namespace {

namespace fs = std::filesystem;

struct BigFiles {
  const char* kept = std::getenv("VOLRAY_LOAD_FILES");
  fs::path folder =
      kept ? fs::path(kept)
           : fs::temp_directory_path() / ("volray-load-bench-" + std::to_string(::getpid()));
  std::vector<std::pair<std::string, std::string>> files;  // label, path
  BigFiles() {
    const char* exts[] = {".vti", ".nii", ".nii.gz", ".mha"};
    if (kept && fs::exists(folder / "complete")) {  // written before
      files.emplace_back(".vti (raw)", (folder / "ct_raw.vti").string());
      for (const char* ext : exts)
        files.emplace_back(ext, (folder / (std::string("ct") + ext)).string());
      files.emplace_back("DICOM (512 files)", (folder / "dicom").string());
      return;
    }
    fs::create_directories(folder / "dicom");
    // Air, a soft-tissue cylinder and a bone shell (as tools/data/make_big_volume.py).
    Volume v = test::makeVolume(
        {512, 512, 512}, glm::dvec3(0.5), glm::dvec3(0),
        [](const glm::dvec3& x) {
          double r = std::hypot(x.x - 127.75, x.y - 127.75);
          return r < 95 ? 40.0 : (r < 103 ? 1200.0 : -1000.0);
        },
        ScalarType::i16);
    writeVtiWithLayout((folder / "ct_raw.vti").string(), v, {false, false});
    files.emplace_back(".vti (raw)", (folder / "ct_raw.vti").string());
    for (const char* ext : exts) {
      std::string path = (folder / (std::string("ct") + ext)).string();
      writeVolume(path, v);
      files.emplace_back(ext, path);
    }
    writeDicomSeries((folder / "dicom").string(), "IM", v);
    files.emplace_back("DICOM (512 files)", (folder / "dicom").string());
    if (kept) std::ofstream(folder / "complete") << "written by volray_bench\n";
  }
  ~BigFiles() {
    std::error_code e;
    if (!kept) fs::remove_all(folder, e);
  }
};

const BigFiles& bigFiles() {
  static BigFiles files;
  return files;
}

void LoadVolume(benchmark::State& state) {
  const auto& [label, path] = bigFiles().files.at(std::size_t(state.range(0)));
  state.SetLabel(label);
  for (auto _ : state) {
    Volume v = readVolume(path);
    benchmark::DoNotOptimize(v.minValue);
  }
}
BENCHMARK(LoadVolume)->DenseRange(0, 5)->Iterations(3)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace volray
