// A resolved Frame and its GPU plan -> the shader's feature defines and a cache key. The
// ONLY place where an enum becomes a #define: a scene compiles only the features it uses
// (no run-time branches on uniforms in the inner loop). Continuous values stay uniforms.
// What is used was decided by `resolve` (core/frame.hpp) and `plan`
// (render/gpu_plan.hpp); this only spells it.
#pragma once

#include <string>

#include "core/frame.hpp"
#include "gl/shader_source.hpp"
#include "render/gpu_plan.hpp"

namespace volray {

struct ShaderVariant {
  Defines defines;
  std::string key;  // equal keys <=> equal defines
};

ShaderVariant shaderVariant(const Frame& frame, const GpuPlan& plan);

}  // namespace volray
