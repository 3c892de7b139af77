// libFuzzer target for the volume readers' guards: the first byte picks the file's
// extension, the rest is its content. A volray::Error is the expected answer to bad input;
// anything else (a crash, another exception, a leak, an allocation past the limit) is a
// finding. Build and run: tools/dev/fuzz.sh [seconds].
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "io/volume_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // The dispatcher's own list (its order is the seeds' first byte: tests/fuzz/make_seeds.py).
  static const std::vector<std::string> extensions = volray::supportedVolumeExtensions();
  if (size < 1) return 0;
  static const std::string base = "/tmp/volray-fuzz-" + std::to_string(getpid());
  std::string path = base + extensions[data[0] % extensions.size()];
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data + 1), std::streamsize(size - 1));
  }
  try {
    volray::readVolume(path);
  } catch (const volray::Error&) {
  }
  std::remove(path.c_str());
  return 0;
}
