#include "core/frame.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace volray {

bool Frame::usesGradient() const {
  return settings_.shading.model != ShadingModel::none || settings_.gradientOpacity.has_value();
}

void Frame::setLayers(std::vector<FrameLayer> layers) {
  if (!layers.empty() &&
      (settings_.blend != Blend::composite || settings_.model != OpticalModel::emissionAbsorption))
    throw Error("volumes",
                std::string("several volumes render with blend composite and model "
                            "emission-absorption (CONTRACT §12); this scene has blend ") +
                    toString(settings_.blend) + " and model " + toString(settings_.model));
  layers_ = std::move(layers);
}

Json Frame::toJson() const {
  Json camera = cameraSpecJson(specOf(camera_));
  Json j = {{"step_mm", step_},
            {"render", renderSettingsJson(settings_)},
            {"camera", camera},
            {"transfer_function", tf_.toJson()}};
  // Each layer as it is drawn: its TF, or its labels' mode, reconstruction and entries.
  for (const FrameLayer& l : layers_) {
    Json layer = {{"volume", l.source}};
    if (l.isLabels) {
      layer["labels"] = {{"mode", toString(l.mode)},
                         {"interpolation", toString(l.interpolation)},
                         {"unit_distance", l.unitDistance}};
      for (const LabelEntry& e : l.labels.entries)
        layer["labels"]["entries"].push_back({{"value", e.value},
                                              {"color", vec3Json(e.color)},
                                              {"opacity", e.opacity},
                                              {"visible", e.visible}});
    } else {
      layer["transfer_function"] = l.tf.toJson();
    }
    j["layers"].push_back(layer);
  }
  return j;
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

Frame resolve(const Scene& scene, const Volume& volume,
              const std::vector<std::shared_ptr<const Volume>>& layerVolumes) {
  std::optional<Shading> technique;
  TransferFunction tf = scene.resolveTransferFunction(volume.minValue, volume.maxValue, &technique);
  // The first volume's opacity factor scales its extinction: its unit distance divided by
  // it; not visible (or a factor of 0): no opacity anywhere.
  if (!scene.volumeVisible || scene.volumeOpacity == 0)
    for (OpacityPoint& p : tf.opacity) p.a = 0;
  else
    tf.unitDistance /= scene.volumeOpacity;
  Frame f =
      resolveFrame(scene.renderWith(technique), tf, scene.camera.resolve(volume.bounds()), volume);
  f.setLayers(resolveLayers(scene, layerVolumes));
  return f;
}

Frame withSettings(const Frame& frame, RenderSettings settings, const Volume& volume) {
  Frame f = resolveFrame(std::move(settings), frame.tf(), frame.camera(), volume);
  f.setLayers(frame.layers());
  return f;
}

Frame interactionFrame(const Frame& full, double scale, const Volume& volume) {
  RenderSettings s = full.settings();
  s.width = std::max(int(std::lround(s.width * scale)), 1);
  s.height = std::max(int(std::lround(s.height * scale)), 1);
  s.step = StepLength(full.step() * s.interaction.stepFactor);
  return withSettings(full, s, volume);
}

std::vector<std::string> frameWarnings(const Frame& frame, const Volume& volume) {
  std::vector<std::string> warnings;
  const RenderSettings& s = frame.settings();
  Box box = volume.bounds();
  if (s.crop) {
    box.lo = glm::max(box.lo, s.crop->lo);
    box.hi = glm::min(box.hi, s.crop->hi);
    if (glm::any(glm::greaterThan(box.lo, box.hi)))
      warnings.push_back("the crop box lies outside the volume's box: nothing is visible");
  }
  if (s.clipPlane && glm::all(glm::lessThanEqual(box.lo, box.hi))) {
    // The kept side is where the normal points (CONTRACT §1): nothing is kept when every
    // corner of the (cropped) box is behind the plane.
    bool anyKept = false;
    for (const glm::dvec3& corner : boxCorners(box.lo, box.hi))
      anyKept = anyKept || glm::dot(corner - s.clipPlane->origin, s.clipPlane->normal) > 0;
    if (!anyKept) warnings.push_back("the clip plane keeps none of the volume: nothing is visible");
  }
  if (s.blend == Blend::isosurface && s.iso &&
      (*s.iso < volume.minValue || *s.iso > volume.maxValue)) {
    warnings.push_back("iso " + readable(*s.iso, 7) + " is outside the data's range [" +
                       readable(volume.minValue, 7) + ", " + readable(volume.maxValue, 7) +
                       "]: no surface");
  }
  return warnings;
}

}  // namespace volray
