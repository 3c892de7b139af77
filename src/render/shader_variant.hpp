// RenderSettings -> the shader's feature defines and a cache key. The ONLY place where an
// enum becomes a #define: a scene compiles only the features it uses (no run-time
// branches on uniforms in the inner loop). Continuous values stay uniforms.
#pragma once

#include <string>

#include "core/scene.hpp"
#include "gl/shader_source.hpp"

namespace volray {

struct ShaderVariant {
  Defines defines;
  std::string key;  // equal keys <=> equal defines
};

ShaderVariant shaderVariant(const RenderSettings& settings, bool parallelProjection);

}  // namespace volray
