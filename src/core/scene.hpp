// Everything a render needs (docs/CONTRACT.md §6). A setting flows one way: struct
// defaults, then the scene JSON, then a patch (command-line flags, sweep values, batch
// overrides) written into that JSON, then Scene::parse, the only place a field is read
// and validated, then `resolve` (core/frame.hpp) and the renderer.
#pragma once

#include <optional>
#include <string>

#include "core/camera.hpp"
#include "core/scene_patch.hpp"
#include "core/settings.hpp"
#include "core/transfer_function.hpp"

namespace volray {

// The camera as the scene gives it; resolved against the volume's box by `resolve`.
struct CameraSpec {
  std::optional<glm::dvec3> position, focalPoint, viewUp;
  std::optional<double> viewAngle, parallelScale;
  double azimuth = 0, elevation = 0;  // degrees, applied in that order

  Camera resolve(const Box& box) const;
};

struct Scene {
  std::string volume;  // path, relative paths resolved against the scene file's folder
  // Either a preset name / TF file path, or an inline TF; neither: the default preset.
  std::optional<std::string> transferFunctionName;
  std::optional<TransferFunction> transferFunction;
  bool transferFunctionNormalized = false;
  CameraSpec camera;
  RenderSettings render;
  // Whether the scene (or a flag) set render.shading: a TF file's technique (a Slicer .vp's
  // shade flag and coefficients) applies only when it did not.
  bool shadingGiven = false;

  // `source` names the file in errors; `baseDir` resolves a relative volume path;
  // `origins` names who set the fields that did not come from the file (a patch's).
  static Scene parse(const Json& json, const std::string& source, const std::string& baseDir,
                     const FieldOrigins* origins = nullptr);
  // The file's JSON (syntax checked, fields not yet), for a patch to be applied to.
  static Json readJson(const std::string& path);
  // The file with the patch applied, parsed once.
  static Scene load(const std::string& path, const ScenePatch& patch = {});
  Json toJson() const;

  // The transfer function for a volume with this value range; `technique`: the shading
  // its file carries, if any.
  TransferFunction resolveTransferFunction(double minValue, double maxValue,
                                           std::optional<Shading>* technique = nullptr) const;
  // The render settings with the TF's technique applied (unless shadingGiven).
  RenderSettings renderWith(const std::optional<Shading>& technique) const;
};

// The scene file's "render" object for these settings (what Scene::parse reads back).
Json renderSettingsJson(const RenderSettings& settings);
// The spec that resolves to exactly `camera` (position, focal point, view-up and its angle
// or parallel scale; no azimuth or elevation left to apply): how a resolved camera is
// written, by the image metadata, the viewer's saved scene and bench's reference keys.
CameraSpec specOf(const Camera& camera);
// A camera spec as the scene's "camera" object (only the fields it sets).
Json cameraSpecJson(const CameraSpec& spec);

}  // namespace volray
