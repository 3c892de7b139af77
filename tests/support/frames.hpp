// Frames built from parts, for tests that set RenderSettings directly: through
// resolveFrame, the same normalisation every command's frame goes through.
#pragma once

#include "core/frame.hpp"
#include "core/reference.hpp"

namespace volray::test {

// The frame of these parts with the step in mm.
inline Frame frameOf(const Volume& volume, const TransferFunction& tf, const Camera& camera,
                     RenderSettings settings, double step) {
  settings.step = StepLength(step);
  return resolveFrame(settings, tf, camera, volume);
}

// The CPU reference of these parts (the reference does not read the step).
inline ReferenceResult reference(const Volume& volume, const TransferFunction& tf,
                                 const Camera& camera, const RenderSettings& settings,
                                 const ReferenceOptions& options = {}) {
  return renderReference(volume, resolveFrame(settings, tf, camera, volume), options);
}

}  // namespace volray::test
