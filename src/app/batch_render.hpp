// A batch worker's share of the views (app/batch_command.cpp plans them and runs the pool):
// each view rendered, or for a slice view resliced (CONTRACT §15), and written with its
// scene beside it, one write in flight while the next view renders.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "app/batch_workers.hpp"
#include "core/batch.hpp"
#include "core/scene.hpp"

namespace volray {

// Renders the views `items` (indices into plan.views) in order, reporting each; `scenes`
// holds each view's parsed scene, or none with its error in `sceneErrors`.
void runWorker(const BatchPlan& plan, const std::vector<std::optional<Scene>>& scenes,
               const std::vector<std::string>& sceneErrors, const std::vector<std::size_t>& items,
               const std::string& backend, Report& report);

}  // namespace volray
