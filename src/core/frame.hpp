// One frame, resolved: the transfer function, camera, step and settings a renderer reads,
// with every decision already taken. `resolve` is the one place that decides what a scene
// uses: features its blend mode does not use are turned off here (MIP has no shading and
// no pre-classification, an unshaded frame no gradient source, ...), and the uses*()
// questions below are the only answers to "is this table / texture needed". The GPU ray
// caster, the CPU reference, bench, the tests (and the viewer and batch) consume Frames
// only, so what is built equals what the shader samples.
#pragma once

#include "core/camera.hpp"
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
  // A texture of per-voxel gradients (precomputed or Sobel) instead of central differences,
  // or the same texture holding f too (usesFieldWithGradient).
  bool usesGradientVolume() const;
  // The per-voxel gradient that texture holds: precomputed (central differences) or Sobel.
  GradientSource gradientVolumeSource() const;
  // The gradient texture holds f too, RGBA32F (world grad f, f): a frame that takes the
  // gradient (central or precomputed) of a trilinear field that is not masked, up to
  // kFieldWithGradientVoxels. Central differences of a trilinear field, one voxel apart, are
  // the trilinear interpolation of the voxels' central differences (CONTRACT §3), so one
  // fetch gives the gradient that six samples would.
  bool usesFieldWithGradient() const { return fieldWithGradient_; }
  // And the walk takes f from that fetch too, shading each segment as it goes instead of
  // deferring: post-interpolative emission-absorption compositing, which classifies at the
  // midpoint it shades at.
  bool samplesFieldWithGradient() const { return samplesFieldWithGradient_; }
  // The volume classified per voxel (pre-interpolative classification).
  bool usesClassifiedVolume() const;
  bool usesPreintegrationTable() const;
  // The TF corrected for a segment of the step's length: post-interpolative compositing.
  bool usesSegmentTable() const;
  bool usesEarlyTermination() const;
  // Compositing whose segments have a costly part after classification (a normal, shading,
  // the scattered source): the walk classifies first and blends only the segments that are
  // not zero, in a second loop (shaders/raycast.frag, DEFERRED_BLEND).
  bool defersBlend() const;
  // The brick grid of empty-space skipping (compositing, the isosurface, MIP and MinIP).
  bool usesEmptySpaceSkipping() const { return settings_.skipEmpty; }
  // MIP / MinIP's skipping, which asks the ranges of blocks of the fine brick grid.
  bool skipsByExtremum() const { return settings_.skipEmpty && isExtremum(settings_.blend); }
  // Skipping by leap distances per octant (core/bricks.hpp): compositing and its shadow
  // rays; the isosurface skips by value ranges, MIP / MinIP by their blocks' ranges.
  bool skipsByLeapDistance() const {
    return settings_.skipEmpty && !isExtremum(settings_.blend) &&
           settings_.blend != Blend::isosurface;
  }
  // The texture of which voxels are finite (CONTRACT §11): the volume has NaN or inf voxels.
  bool usesValidityMask() const { return masked_; }
  // The light volume of single scattering's shadows (CONTRACT §10).
  bool usesLightVolume() const {
    return settings_.model == OpticalModel::singleScattering &&
           settings_.scattering.shadows == ShadowMethod::lightVolume;
  }
  // The lights of single scattering, the headlight resolved for this camera.
  std::vector<Light> lights() const {
    return resolvedLights(settings_.scattering, camera_.forward());
  }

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
  bool fieldWithGradient_ = false;
  bool samplesFieldWithGradient_ = false;
};

// The most voxels for which a shaded frame holds f with its gradient (16 bytes a voxel: at
// most 128 MiB more, the CT's 113 MB); a larger volume takes six samples per gradient, as
// memory matters more there (README, Formats at scale: a 512^3 render holds 2x its voxel
// bytes).
inline constexpr std::size_t kFieldWithGradientVoxels = std::size_t(1) << 23;

// The scene's TF, camera and step against this volume.
Frame resolve(const Scene& scene, const Volume& volume);
// The same from parts (tests, and code that builds settings directly): the step comes
// from settings.step against the volume's spacing; unused features are turned off.
Frame resolveFrame(RenderSettings settings, TransferFunction tf, Camera camera,
                   const Volume& volume);
// The frame a viewer draws while the camera or the TF moves (CONTRACT §6, interaction):
// `scale` of the full frame's width and height, its step times the interaction step
// factor, everything else as the full frame.
Frame interactionFrame(const Frame& full, double scale, const Volume& volume);
// The settings with what `blend` does not use turned off (their defaults).
RenderSettings normalised(RenderSettings settings);
// mm: the given length, voxels times the smallest spacing, or half the smallest spacing.
double resolveStep(const std::optional<StepLength>& step, const Volume& volume);

}  // namespace volray
