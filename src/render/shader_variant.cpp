#include "render/shader_variant.hpp"

#include "core/error.hpp"

namespace volray {

ShaderVariant shaderVariant(const RenderSettings& settings, bool parallelProjection) {
  // Features a blend mode does not use are set to their plain value, so that scenes that
  // differ only in them share one compiled variant.
  RenderSettings s = settings;
  bool composite = s.blend == Blend::composite, iso = s.blend == Blend::isosurface;
  if (!composite) {
    s.classification = Classification::post;
    s.gradientOpacity.reset();
  }
  if (!composite && !iso) s.shading.model = ShadingModel::none;
  if (s.shading.model == ShadingModel::none && !s.gradientOpacity)
    s.gradient = GradientSource::central;
  ShaderVariant v;
  // The values are the enums' (shaders/lib/constants.glsl holds the same numbers).
  v.defines = {
      {"CLASSIFY", std::to_string(int(s.classification))},
      {"INTERP", std::to_string(int(s.interpolation))},
      {"BLEND", std::to_string(int(s.blend))},
      {"SHADING", std::to_string(int(s.shading.model))},
      {"GRADIENT", std::to_string(int(s.gradient))},
      {"GRADIENT_OPACITY", s.gradientOpacity ? "1" : "0"},
      {"EARLY_TERMINATION", s.termination > 0 && s.blend == Blend::composite ? "1" : "0"},
      {"JITTER", s.jitter ? "1" : "0"},
      {"PARALLEL_PROJECTION", parallelProjection ? "1" : "0"},
  };
  for (const auto& [name, value] : v.defines) v.key += name + "=" + value + ";";
  return v;
}

}  // namespace volray
