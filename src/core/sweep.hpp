// A sweep of scene settings (volray bench --sweep KEY=V1,V2,...): its axes, and the points
// of their cartesian product, each a patch of the scene checked by the scene's own rules.
#pragma once

#include <string>
#include <vector>

#include "core/scene_patch.hpp"

namespace volray {

struct SweepAxis {
  std::string name;  // as the user wrote it
  const SettingKey* key;
  std::vector<std::string> values;
};

// KEY=V1,V2,... with KEY any scene setting (core/scene_patch.hpp); errors name --sweep.
std::vector<SweepAxis> parseSweeps(const std::vector<std::string>& sweeps);
// Every combination of one value per axis, the last axis fastest; refused (naming --sweep)
// past `maxPoints`, before any is made.
std::vector<std::vector<std::string>> sweepPoints(const std::vector<SweepAxis>& axes,
                                                  double maxPoints);
// The patch that sets each axis to its value of `point`.
ScenePatch sweepPatch(const std::vector<SweepAxis>& axes, const std::vector<std::string>& point);

}  // namespace volray
