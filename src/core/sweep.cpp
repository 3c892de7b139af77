#include "core/sweep.hpp"

#include <cstdint>
#include <sstream>

#include "core/error.hpp"

namespace volray {

std::vector<SweepAxis> parseSweeps(const std::vector<std::string>& sweeps) {
  std::vector<SweepAxis> axes;
  for (const auto& s : sweeps) {
    auto eq = s.find('=');
    const SettingKey* key = eq == std::string::npos ? nullptr : findSettingKey(s.substr(0, eq));
    if (!key)
      throw Error("--sweep",
                  "\"" + s + "\" is not KEY=V1,V2,... with KEY one of " + settingKeyNames());
    SweepAxis a{s.substr(0, eq), key, {}};
    std::istringstream values(s.substr(eq + 1));
    for (std::string v; std::getline(values, v, ',');)
      if (!v.empty()) a.values.push_back(v);
    if (a.values.empty()) throw Error("--sweep", "\"" + s + "\" has no values");
    axes.push_back(a);
  }
  return axes;
}

std::vector<std::vector<std::string>> sweepPoints(const std::vector<SweepAxis>& axes,
                                                  double maxPoints) {
  double count = 1;
  for (const SweepAxis& a : axes) count *= double(a.values.size());
  if (count > maxPoints)
    throw Error("--sweep", "asks for " + std::to_string(std::int64_t(count)) +
                               " points; a bench runs at most " +
                               std::to_string(std::int64_t(maxPoints)) + " (split the sweep)");
  std::vector<std::vector<std::string>> points(1);
  for (const SweepAxis& a : axes) {
    std::vector<std::vector<std::string>> next;
    for (const auto& p : points)
      for (const auto& v : a.values) {
        next.push_back(p);
        next.back().push_back(v);
      }
    points = std::move(next);
  }
  return points;
}

ScenePatch sweepPatch(const std::vector<SweepAxis>& axes, const std::vector<std::string>& point) {
  ScenePatch patch;
  for (std::size_t k = 0; k < axes.size(); ++k)
    patch.set(*axes[k].key, point[k], "--sweep " + axes[k].name);
  return patch;
}

}  // namespace volray
