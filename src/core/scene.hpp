// Everything a render needs (docs/CONTRACT.md §6). A setting flows one way: struct
// defaults, then the scene JSON, then a patch (command-line flags, sweep values, batch
// overrides) written into that JSON, then Scene::parse, the only place a field is read
// and validated, then `resolve` (core/frame.hpp) and the renderer.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/annotations.hpp"
#include "core/camera.hpp"
#include "core/scene_patch.hpp"
#include "core/settings.hpp"
#include "core/slice.hpp"
#include "core/transfer_function.hpp"

namespace volray {

// The camera as the scene gives it; resolved against the volume's box by `resolve`.
struct CameraSpec {
  std::optional<glm::dvec3> position, focalPoint, viewUp;
  std::optional<double> viewAngle, parallelScale;
  double azimuth = 0, elevation = 0;  // degrees, applied in that order

  Camera resolve(const Box& box) const;
};

// A label map's reconstruction between voxel centres (CONTRACT §12): the label whose
// trilinear weights over the voxel's 8-neighbour stencil sum highest, or the nearest voxel's.
enum class LabelInterpolation { vote, nearest };
inline constexpr EnumName<LabelInterpolation> kLabelInterpolationNames[] = {
    {LabelInterpolation::vote, "vote"}, {LabelInterpolation::nearest, "nearest"}};
constexpr std::span<const EnumName<LabelInterpolation>> enumNames(LabelInterpolation) {
  return kLabelInterpolationNames;
}
// What a label map is over the first volume: a medium of its own (its labels' colours and
// opacities), or a tint of the first volume's samples (their colour becomes the label's).
enum class LabelMode { medium, tint };
inline constexpr EnumName<LabelMode> kLabelModeNames[] = {{LabelMode::medium, "medium"},
                                                          {LabelMode::tint, "tint"}};
constexpr std::span<const EnumName<LabelMode>> enumNames(LabelMode) {
  return kLabelModeNames;
}

// A volume entry's "labels" object: the volume is a label map.
struct LabelSpec {
  std::string table;                        // path; empty: volray's palette
  std::optional<std::vector<int>> visible;  // the labels drawn; none: every label but 0
  LabelMode mode = LabelMode::medium;
  LabelInterpolation interpolation = LabelInterpolation::vote;
  double unitDistance = 1;        // mm: a label's opacity is that of a slab this thick
  std::optional<double> opacity;  // every label's opacity, instead of the table's
  // Labels whose colour or opacity the scene sets over the table's (the viewer's edits).
  struct Entry {
    int value = 0;
    std::optional<glm::dvec3> color;
    std::optional<double> opacity;
    bool operator==(const Entry&) const = default;
  };
  std::vector<Entry> entries;
  bool operator==(const LabelSpec&) const = default;
};

// The volumes a scene may hold after the first (the GPU binds each one's texture and table).
inline constexpr int kMaxLayers = 3;

// A volume of the scene beyond the first (CONTRACT §12): another intensity volume with its
// own TF, or a label map. Each is sampled in its own index coordinates.
struct SceneLayer {
  std::string volume;  // path, resolved as Scene::volume
  std::optional<std::string> transferFunctionName;
  std::optional<TransferFunction> transferFunction;
  bool transferFunctionNormalized = false;
  std::optional<LabelSpec> labels;  // set: the volume is a label map
  // Which component of a multi-component file ("0", "1", ... or "magnitude") and which time
  // point of a 4D file: its own, as the first volume's flags are the first volume's.
  std::optional<std::string> component;
  std::optional<int> frame;
  bool visible = true;
  double opacity = 1;  // scales its extinction, in [0, 1]
};

struct Scene {
  std::string volume;  // path, relative paths resolved against the scene file's folder
  // The first volume's "visible" and "opacity" (a factor on its extinction, in [0, 1]).
  bool volumeVisible = true;
  double volumeOpacity = 1;
  // The volumes after the first ("volumes": [first, layers...]); empty for one volume.
  std::vector<SceneLayer> layers;
  // Either a preset name / TF file path, or an inline TF; neither: the default preset.
  std::optional<std::string> transferFunctionName;
  std::optional<TransferFunction> transferFunction;
  bool transferFunctionNormalized = false;
  CameraSpec camera;
  RenderSettings render;
  Annotations annotations;  // drawn on the image by the commands that write one
  SliceViews slices;        // the viewer's layout and slice views, `volray slice`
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
  // What an annotation label's {field.path} reads: toJson(), with the camera's azimuth and
  // elevation always present (toJson leaves out zeros).
  Json labelFields() const;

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
