#include "render/shader_variant.hpp"

#include "core/error.hpp"
#include "render/bindings.hpp"
#include "render/volume_gpu.hpp"

namespace volray {

ShaderVariant shaderVariant(const Frame& frame, const GpuPlan& plan) {
  const RenderSettings& s = frame.settings();
  ShaderVariant v;
  // The values are the enums' (shaders/lib/constants.glsl holds the same numbers).
  v.defines = {
      {"CLASSIFY", std::to_string(int(s.classification))},
      {"INTERP", std::to_string(int(s.interpolation))},
      {"BLEND", std::to_string(int(s.blend))},
      {"SHADING", std::to_string(int(s.shading.model))},
      {"MODEL", std::to_string(int(s.model))},
      {"GRADIENT_OPACITY", s.gradientOpacity ? "1" : "0"},
      {"NEEDS_GRADIENT", frame.usesGradient() ? "1" : "0"},
      {"GRADIENT_VOLUME", plan.gradientVolume ? "1" : "0"},
      {"FIELD_WITH_GRADIENT", plan.samplesFieldWithGradient ? "1" : "0"},
      {"EARLY_TERMINATION", plan.earlyTermination ? "1" : "0"},
      {"JITTER", s.jitter ? "1" : "0"},
      {"SKIP_EMPTY", plan.emptySpaceSkipping ? "1" : "0"},
      {"SKIP_BY_LEAP_DISTANCE", plan.skipsByLeapDistance ? "1" : "0"},
      {"PARALLEL_PROJECTION", frame.camera().parallel ? "1" : "0"},
      {"CROP", s.crop ? "1" : "0"},
      {"CLIP_PLANE", s.clipPlane ? "1" : "0"},
      {"MASKED", plan.validityMask ? "1" : "0"},
      {"DEFERRED_BLEND", plan.defersBlend ? "1" : "0"},
  };
  // The volumes after the first (CONTRACT §12, lib/layers.glsl): each one's kind.
  const auto& layers = frame.layers();
  bool media = false, tints = false;
  v.defines.push_back({"LAYERS", std::to_string(layers.size())});
  for (std::size_t k = 0; k < layers.size(); ++k) {
    const FrameLayer& l = layers[k];
    bool tint = l.isLabels && l.mode == LabelMode::tint;
    (tint ? tints : media) = true;
    std::string n = "LAYER" + std::to_string(k);
    v.defines.push_back({n + "_KIND", !l.isLabels ? "1" : tint ? "3" : "2"});
    v.defines.push_back(
        {n + "_NEAREST", l.isLabels && l.interpolation == LabelInterpolation::nearest ? "1" : "0"});
    v.defines.push_back({n + "_MASKED", !l.isLabels && l.volume->masked() ? "1" : "0"});
    v.defines.push_back({n + "_BYTE_LABELS", l.isLabels && byteLabelStencil(l) ? "1" : "0"});
    v.defines.push_back({n + "_ON_FIRST_GRID", plan.layerOnFirstGrid[k] ? "1" : "0"});
  }
  v.defines.push_back({"LAYER_MEDIA", media ? "1" : "0"});
  v.defines.push_back({"LAYER_TINTS", tints ? "1" : "0"});
  if (s.model == OpticalModel::singleScattering) {
    v.defines.push_back({"PHASE", std::to_string(int(s.scattering.phase.function))});
    v.defines.push_back({"LIGHTS", std::to_string(frame.lights().size())});
    v.defines.push_back({"LIGHT_VOLUME", plan.lightVolume ? "1" : "0"});
  }
  for (const auto& [name, value] : v.defines) v.key += name + "=" + value + ";";
  for (const auto& d : bindingDefines()) v.defines.push_back(d);  // the same for all
  return v;
}

}  // namespace volray
