// One frame, resolved: the transfer function, camera, step and settings a renderer reads,
// with every decision already taken. `resolve` is the one place that decides what a scene
// uses: features its blend mode does not use are turned off here (MIP has no shading and
// no pre-classification, an unshaded frame no gradient source, ...). It holds what an
// image means; how the GPU computes it (which derived textures, which walk) is the
// renderer's plan (render/gpu_plan.hpp). The GPU ray caster, the CPU reference, bench, the
// tests (and the viewer and batch) consume Frames only.
#pragma once

#include <memory>

#include "core/camera.hpp"
#include "core/layers.hpp"
#include "core/scene.hpp"
#include "core/settings.hpp"
#include "core/transfer_function.hpp"
#include "core/volume.hpp"

namespace volray {

class Frame {
 public:
  const RenderSettings& settings() const { return settings_; }  // normalised; step in mm
  const TransferFunction& tf() const { return tf_; }
  const Camera& camera() const { return camera_; }
  double step() const { return step_; }  // mm
  int width() const { return settings_.width; }
  int height() const { return settings_.height; }

  // The gradient of the field at a sample: shading, or gradient-modulated opacity.
  bool usesGradient() const;
  // The volume has NaN or inf voxels (CONTRACT §11): samples ask which voxels are valid.
  bool masked() const { return masked_; }
  // The lights of single scattering, the headlight resolved for this camera.
  std::vector<Light> lights() const {
    return resolvedLights(settings_.scattering, camera_.forward());
  }

  // The volumes after the first that are seen (CONTRACT §12), empty for one volume.
  const std::vector<FrameLayer>& layers() const { return layers_; }
  // Sets them; throws unless the frame's blend and model render several volumes
  // (compositing, emission-absorption).
  void setLayers(std::vector<FrameLayer> layers);

  // What was rendered, for summaries and image metadata: the step in mm, the normalised
  // settings (as a scene's "render" object), the resolved camera and the TF.
  Json toJson() const;

 private:
  friend Frame resolveFrame(RenderSettings settings, TransferFunction tf, Camera camera,
                            const Volume& volume);
  RenderSettings settings_;
  TransferFunction tf_;
  Camera camera_;
  double step_ = 0;
  bool masked_ = false;
  std::vector<FrameLayer> layers_;
};

// The scene's TF, camera and step against this volume; `layerVolumes[k]` is the volume of
// scene.layers[k] (the first volume's visibility and opacity factor go into its TF).
Frame resolve(const Scene& scene, const Volume& volume,
              const std::vector<std::shared_ptr<const Volume>>& layerVolumes = {});
// The same from parts (tests, and code that builds settings directly): the step comes
// from settings.step against the volume's spacing; unused features are turned off.
Frame resolveFrame(RenderSettings settings, TransferFunction tf, Camera camera,
                   const Volume& volume);
// `frame` with other settings: its TF, camera and layers, resolved again (what --max-error's
// probes and bench's truth frames are).
Frame withSettings(const Frame& frame, RenderSettings settings, const Volume& volume);
// The frame a viewer draws while the camera or the TF moves (CONTRACT §6, interaction):
// `scale` of the full frame's width and height, its step times the interaction step
// factor, everything else as the full frame.
Frame interactionFrame(const Frame& full, double scale, const Volume& volume);
// The settings with what `blend` does not use turned off (their defaults).
RenderSettings normalised(RenderSettings settings);
// What the frame will show that its settings cannot have meant, one line each: a crop box
// beside the volume, a clip plane that keeps none of it, an iso value outside the data.
std::vector<std::string> frameWarnings(const Frame& frame, const Volume& volume);
// mm: the given length, voxels times the smallest spacing, or half the smallest spacing.
double resolveStep(const std::optional<StepLength>& step, const Volume& volume);

}  // namespace volray
