// The shader variant of a frame built from parts, planned over the same volume.
#pragma once

#include "render/gpu_plan.hpp"
#include "render/shader_variant.hpp"
#include "support/frames.hpp"

namespace volray::test {

inline ShaderVariant variantOf(const Volume& volume, const TransferFunction& tf,
                               const Camera& camera, const RenderSettings& settings, double step) {
  Frame frame = frameOf(volume, tf, camera, settings, step);
  return shaderVariant(frame, plan(frame, volume));
}

}  // namespace volray::test
