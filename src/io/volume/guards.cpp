#include "io/volume/guards.hpp"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.hpp"

namespace volray {

namespace {

// The largest volume we agree to allocate: float values must fit in memory twice over.
constexpr std::uint64_t kMaxVoxels = std::uint64_t(1) << 32;

// What loading may take: half the machine's memory, or VOLRAY_MAX_VOLUME_MB.
double memoryLimitBytes() {
  if (const char* env = std::getenv("VOLRAY_MAX_VOLUME_MB")) {
    char* end = nullptr;
    double mb = std::strtod(env, &end);
    if (end == env || *end != '\0' || !(mb > 0) || !std::isfinite(mb))
      throw Error("VOLRAY_MAX_VOLUME_MB", "\"" + printable(env) + "\" is not a positive number");
    return mb * 1048576.0;
  }
  return 0.5 * double(sysconf(_SC_PHYS_PAGES)) * double(sysconf(_SC_PAGE_SIZE));
}

}  // namespace

bool endsWith(const std::string& s, const std::string& suffix) {
  if (s.size() < suffix.size()) return false;
  return std::equal(suffix.rbegin(), suffix.rend(), s.rbegin(),
                    [](char a, char b) { return std::tolower(a) == std::tolower(b); });
}

std::string printable(std::string s) {
  for (char& c : s)
    if (!std::isprint(static_cast<unsigned char>(c))) c = '?';
  return s;
}

void warnOfFirstTimePoint(Volume& v, std::int64_t frames, const VolumeLoadOptions& options) {
  if (frames > 1 && !options.frame)
    v.warnings.push_back(std::to_string(frames) +
                         " time points: rendering the first (--frame T picks another)");
}

std::vector<double> headerNumbers(const std::string& path, const std::string& field,
                                  const std::string& text, std::size_t count, bool whole) {
  std::istringstream in(text);
  std::vector<double> out(count);
  std::string what =
      std::to_string(count) + (whole ? " whole" : "") + " number" + (count == 1 ? "" : "s");
  for (double& x : out) {
    std::string word;
    char* end = nullptr;
    if (!(in >> word) || (x = std::strtod(word.c_str(), &end), *end != '\0') || !std::isfinite(x) ||
        (whole && (x != std::floor(x) || std::fabs(x) > 9.2e18)))
      throw Error(path, "\"" + field + "\" needs " + what + ", not \"" +
                            printable(text.substr(0, 60)) + "\"");
  }
  if (std::string more; in >> more)
    throw Error(path, "\"" + field + "\" holds more than " + what + ": \"" +
                          printable(text.substr(0, 60)) + "\"");
  return out;
}

std::string readPrefix(const std::string& path, std::size_t n) {
  std::ifstream in(path, std::ios::binary);
  std::string s(n, '\0');
  in.read(s.data(), std::streamsize(n));
  s.resize(std::size_t(in.gcount()));
  return s;
}

void checkVoxelCount(const std::string& path, std::int64_t nx, std::int64_t ny, std::int64_t nz,
                     double bytesPerVoxel) {
  if (nx <= 0 || ny <= 0 || nz <= 0) {
    std::ostringstream s;
    s << "dimensions " << nx << " x " << ny << " x " << nz << " are not positive";
    throw Error(path, s.str());
  }
  if (double(nx) * double(ny) * double(nz) > double(kMaxVoxels)) {
    std::ostringstream s;
    s << "dimensions " << nx << " x " << ny << " x " << nz << " exceed the supported " << kMaxVoxels
      << " voxels";
    throw Error(path, s.str());
  }
  double need = double(nx) * double(ny) * double(nz) * bytesPerVoxel, limit = memoryLimitBytes();
  if (need > limit) {
    std::ostringstream s;
    s.precision(4);
    s << "dimensions " << nx << " x " << ny << " x " << nz << " need about " << need / 1048576.0
      << " MiB to load; the limit is " << limit / 1048576.0
      << " MiB (half the machine's memory, or VOLRAY_MAX_VOLUME_MB)";
    throw Error(path, s.str());
  }
}

std::uint64_t dataBytes(const std::string& path, std::size_t headerBytes,
                        const std::string& dataFile) {
  namespace fs = std::filesystem;
  if (dataFile.empty()) {
    std::uint64_t size = fs::file_size(path);
    return size > headerBytes ? size - headerBytes : 0;
  }
  fs::path data = fs::path(path).parent_path() / dataFile;
  if (!fs::is_regular_file(data))
    throw Error(path, "its data file " + data.string() + " does not exist");
  return fs::file_size(data);
}

void throwTruncated(const std::string& path, std::uint64_t need, std::uint64_t have) {
  std::ostringstream s;
  s << "truncated: the header promises " << need << " bytes of voxels, the data has " << have;
  throw Error(path, s.str());
}

void chooseComponent(const std::string& path, int perVoxel, const ComponentChoice& choice,
                     Volume& v) {
  v.components = perVoxel;
  v.componentShown = choice.magnitude ? -1 : choice.index;
  if (!choice.magnitude && choice.index >= perVoxel)
    throw Error(path, "has " + std::to_string(perVoxel) + " component(s); component " +
                          std::to_string(choice.index) + " does not exist");
  if (perVoxel > 1 && !choice.given)
    v.warnings.push_back(std::to_string(perVoxel) +
                         " components per voxel: rendering component 0 (--component N picks "
                         "another, --component magnitude their length)");
}

}  // namespace volray
