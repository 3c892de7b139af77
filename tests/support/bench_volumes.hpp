// The benchmarks' volumes, each made once: 0 the real CT (null when it has not been fetched:
// tools/fetch_data.sh), 1 a 512^3 synthetic one of smooth waves, as floats or, `integer`,
// rounded to whole values (held as 16-bit codes, as a CT in HU is).
#pragma once

#include <cmath>
#include <filesystem>
#include <map>
#include <optional>

#include "io/volume_reader.hpp"
#include "support/phantoms.hpp"

namespace volray::test {

inline const Volume* benchVolume(int which, bool integer = false) {
  static std::map<std::pair<int, bool>, std::optional<Volume>> made;
  std::optional<Volume>& v = made[{which, which == 0 ? false : integer}];
  if (v) return &*v;
  if (which == 0) {
    std::filesystem::path p = std::filesystem::path(VOLRAY_SOURCE_DIR) / "data/cranium_ct.vti";
    if (!std::filesystem::exists(p)) return nullptr;
    v = readVolume(p.string());
    return &*v;
  }
  v = makeVolume({512, 512, 512}, glm::dvec3(0.5), glm::dvec3(0), [=](const glm::dvec3& x) {
    double value = 1000 * std::sin(x.x * 0.05) * std::cos(x.y * 0.04) + 200 * std::sin(x.z * 0.03);
    return integer ? std::round(value) : value;
  });
  return &*v;
}

}  // namespace volray::test
