#include "core/frame.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace volray {

bool Frame::usesGradient() const {
  return settings_.shading.model != ShadingModel::none || settings_.gradientOpacity.has_value();
}

Json Frame::toJson() const {
  Json camera = cameraSpecJson(specOf(camera_));
  return {{"step_mm", step_},
          {"render", renderSettingsJson(settings_)},
          {"camera", camera},
          {"transfer_function", tf_.toJson()}};
}

RenderSettings normalised(RenderSettings s) {
  const RenderSettings defaults;
  bool composite = s.blend == Blend::composite, iso = s.blend == Blend::isosurface;
  // Only compositing classifies segments and terminates early; only the isosurface has an
  // iso value; MIP, MinIP and average are unshaded (docs/CONTRACT.md §4).
  if (!composite) {
    s.classification = Classification::post;
    s.gradientOpacity.reset();
    s.termination = 0;
  }
  if (!iso) s.iso.reset();
  // The optical models other than emission-absorption (CONTRACT §10) are post- or
  // pre-interpolative (the pre-integration table holds emission-absorption's segments);
  // emission-only and absorption-only have no surfaces to shade, and emission-only no
  // transmittance that could end a ray early.
  if (!composite) s.model = OpticalModel::emissionAbsorption;
  if (s.model != OpticalModel::emissionAbsorption &&
      s.classification == Classification::preintegrated)
    s.classification = Classification::post;
  if (s.model == OpticalModel::emissionOnly || s.model == OpticalModel::absorptionOnly)
    s.shading.model = ShadingModel::none;
  if (s.model == OpticalModel::emissionOnly) s.termination = 0;
  if (s.model != OpticalModel::singleScattering) {
    s.scattering = defaults.scattering;
  } else {
    if (s.scattering.shadows == ShadowMethod::ray)
      s.scattering.lightVolumeScale = defaults.scattering.lightVolumeScale;
    if (s.shading.model == ShadingModel::none)
      s.scattering.surfaceWeight = defaults.scattering.surfaceWeight;
    const Phase& p = s.scattering.phase;
    Phase kept;  // only what the phase function reads
    kept.function = p.function;
    if (p.function == PhaseFunction::henyeyGreenstein || p.function == PhaseFunction::schlick ||
        p.function == PhaseFunction::mixture)
      kept.g = p.g;
    if (p.function == PhaseFunction::mixture) {
      kept.g2 = p.g2;
      kept.weight = p.weight;
    }
    s.scattering.phase = kept;
  }
  // Skipping serves compositing, the isosurface, and MIP / MinIP (runs of segments whose
  // bricks cannot beat the running extremum); the average needs every sample.
  if (s.blend == Blend::average) s.skipEmpty = false;
  if (!composite && !iso) s.shading.model = ShadingModel::none;
  if (s.shading.model == ShadingModel::none) s.shading = defaults.shading;
  if (s.shading.model == ShadingModel::none && !s.gradientOpacity)
    s.gradient = GradientSource::central;
  if (s.classification != Classification::preintegrated) {
    s.preintegrationTableSize = defaults.preintegrationTableSize;
    s.preintegrationMethod = defaults.preintegrationMethod;
  }
  return s;
}

double resolveStep(const std::optional<StepLength>& step, const Volume& volume) {
  double smallest = volume.smallestSpacing();
  if (!step) return 0.5 * smallest;
  return step->voxels ? step->value * smallest : step->value;
}

Frame resolveFrame(RenderSettings settings, TransferFunction tf, Camera camera,
                   const Volume& volume) {
  Frame f;
  f.step_ = resolveStep(settings.step, volume);
  // Scene::parse refuses these with the field's path; here they are invariants of code
  // that builds settings itself.
  if (!(f.step_ > 0) || !std::isfinite(f.step_)) throw Error("render", "the step must be positive");
  if (settings.blend == Blend::isosurface && !settings.iso)
    throw Error("render", "blend isosurface needs an iso value (--iso, or render.iso)");
  settings.step = StepLength(f.step_);
  f.settings_ = normalised(settings);
  // A masked volume's gradient is central differences, which see which offset samples are
  // valid (CONTRACT §11); a per-voxel gradient texture would difference the masked voxels'
  // stand-in values.
  f.masked_ = volume.masked();
  if (f.masked_) f.settings_.gradient = GradientSource::central;
  // A masked MIP / MinIP needs each sample's validity (one that sees none shows the
  // background), which a skipped run of segments does not ask.
  if (f.masked_ && isExtremum(f.settings_.blend)) f.settings_.skipEmpty = false;
  f.tf_ = std::move(tf);
  f.camera_ = camera;
  return f;
}

Frame resolve(const Scene& scene, const Volume& volume) {
  std::optional<Shading> technique;
  TransferFunction tf = scene.resolveTransferFunction(volume.minValue, volume.maxValue, &technique);
  return resolveFrame(scene.renderWith(technique), tf, scene.camera.resolve(volume.bounds()),
                      volume);
}

Frame interactionFrame(const Frame& full, double scale, const Volume& volume) {
  RenderSettings s = full.settings();
  s.width = std::max(int(std::lround(s.width * scale)), 1);
  s.height = std::max(int(std::lround(s.height * scale)), 1);
  s.step = StepLength(full.step() * s.interaction.stepFactor);
  return resolveFrame(s, full.tf(), full.camera(), volume);
}

}  // namespace volray
