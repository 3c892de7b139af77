#include "render/shader_variant.hpp"

#include "core/error.hpp"

namespace volray {

namespace {

void requireImplemented(const RenderSettings& s) {
  auto fail = [](const std::string& what) {
    throw Error("render", what + " is not implemented in this version of volray");
  };
  if (s.interpolation == Interpolation::cubic) fail("interpolation \"cubic\"");
  if (s.blend != Blend::composite) fail(std::string("blend \"") + toString(s.blend) + "\"");
  if (s.shading.model != ShadingModel::none)
    fail(std::string("shading model \"") + toString(s.shading.model) + "\"");
}

}  // namespace

ShaderVariant shaderVariant(const RenderSettings& s, bool parallelProjection) {
  requireImplemented(s);
  ShaderVariant v;
  // The values are the enums' (shaders/lib/constants.glsl holds the same numbers).
  v.defines = {
      {"CLASSIFY", std::to_string(int(s.classification))},
      {"INTERP", std::to_string(int(s.interpolation))},
      {"BLEND", std::to_string(int(s.blend))},
      {"SHADING", std::to_string(int(s.shading.model))},
      {"EARLY_TERMINATION", s.termination > 0 ? "1" : "0"},
      {"JITTER", s.jitter ? "1" : "0"},
      {"PARALLEL_PROJECTION", parallelProjection ? "1" : "0"},
  };
  for (const auto& [name, value] : v.defines) v.key += name + "=" + value + ";";
  return v;
}

}  // namespace volray
