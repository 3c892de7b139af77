// --max-error with this ray caster: core's search (core/accuracy.hpp), its probes rendered
// here. Used by render and batch alike.
#pragma once

#include "core/accuracy.hpp"
#include "render/raycaster.hpp"

namespace volray {

// The frame with the step and classification chosen for frame.settings().maxError (the
// frame itself when it has none), and what was chosen.
inline Frame frameForMaxError(Raycaster& raycaster, const Frame& frame, const Volume& volume,
                              AccuracyChoice* choice) {
  if (!frame.settings().maxError) return frame;
  AccuracyChoice c = chooseForMaxError(
      frame, volume, *frame.settings().maxError,
      [&](const Frame& probe) {
        Image image = raycaster.render(probe);
        return ProbeImage{std::move(image), raycaster.lastFrameMs()};
      },
      raycaster.minimumStep(frame));
  Frame chosen = withSettings(frame, c.settings, volume);
  if (choice) *choice = std::move(c);
  return chosen;
}

}  // namespace volray
