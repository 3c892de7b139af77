// Layers (CONTRACT §12) built in the tests from a volume and a TF.
#pragma once

#include <map>
#include <memory>
#include <vector>

#include "core/labels.hpp"
#include "core/layers.hpp"

namespace volray::test {

inline std::shared_ptr<const Volume> shared(Volume v) {
  return std::make_shared<const Volume>(std::move(v));
}

inline FrameLayer intensityLayer(std::shared_ptr<const Volume> v, TransferFunction tf) {
  FrameLayer l;
  l.volume = std::move(v);
  l.tf = std::move(tf);
  l.source = "intensity layer";
  return l;
}

// Every label the volume holds, coloured from `colors` (value -> colour), opacity a.
inline FrameLayer labelLayer(std::shared_ptr<const Volume> v,
                             const std::map<int, glm::dvec3>& colors, double opacity,
                             LabelMode mode = LabelMode::medium) {
  FrameLayer l;
  l.isLabels = true;
  l.mode = mode;
  std::vector<int> present;
  for (const auto& [value, count] : labelCounts(*v, "labels")) present.push_back(value);
  l.labels = LabelTable{}.covering(present);
  for (LabelEntry& e : l.labels.entries) {
    if (auto it = colors.find(e.value); it != colors.end()) e.color = it->second;
    e.opacity = opacity;
  }
  l.volume = std::move(v);
  l.source = "label layer";
  return l;
}

}  // namespace volray::test
