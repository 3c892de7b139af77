// What a figure carries besides the volume (CONTRACT §14): an orientation marker, the
// transfer function's colour bar, a scale bar and a text label, in a margin band of their
// own (the default: the render's pixels are never covered) or over the image's edges.
// The scene's "annotations" object holds them; the flags write the same fields.
#pragma once

#include <glm/glm.hpp>
#include <optional>
#include <span>
#include <string>

#include "core/enum_names.hpp"
#include "core/json_fields.hpp"

namespace volray {

// An anatomical cube (one letter a face, as 3D Slicer's and vtkAnnotatedCubeActor) or six
// half-axes with their letters; LPS: +x L, +y P, +z S.
enum class MarkerStyle { none, cube, axes };
inline constexpr EnumName<MarkerStyle> kMarkerStyleNames[] = {
    {MarkerStyle::none, "none"}, {MarkerStyle::cube, "cube"}, {MarkerStyle::axes, "axes"}};
constexpr std::span<const EnumName<MarkerStyle>> enumNames(MarkerStyle) {
  return kMarkerStyleNames;
}

// margin: bands added below (marker, colour bar, scale bar) and above (label) the render;
// overlay: the same bands drawn over the image's bottom and top edges.
enum class AnnotationPlacement { margin, overlay };
inline constexpr EnumName<AnnotationPlacement> kAnnotationPlacementNames[] = {
    {AnnotationPlacement::margin, "margin"}, {AnnotationPlacement::overlay, "overlay"}};
constexpr std::span<const EnumName<AnnotationPlacement>> enumNames(AnnotationPlacement) {
  return kAnnotationPlacementNames;
}

struct Annotations {
  MarkerStyle orientationMarker = MarkerStyle::none;
  bool colorBar = false;
  std::optional<std::string> units;  // the colour bar's; none: the volume's (HU for a CT)
  bool scaleBar = false;
  std::optional<double> scaleBarLength;  // mm; none: a round length near a quarter of the view
  // Text with {name} (the job's or volume's name), {frame} (the view's index) and scene
  // fields by dotted path ({camera.azimuth}, {render.step}); "" for none.
  std::string label;
  AnnotationPlacement placement = AnnotationPlacement::margin;
  std::optional<int> fontSize;      // pixels, [6, 200]; none: the image height / 32, in [10, 32]
  std::optional<glm::dvec3> color;  // text and lines; none: white, or black on a light background
  bool exr = false;                 // EXR outputs hold the render alone unless this is set

  bool any() const {
    return orientationMarker != MarkerStyle::none || colorBar || scaleBar || !label.empty();
  }
  bool operator==(const Annotations&) const = default;
};

// The "annotations" object, every field checked (ranges, and the label's fields against
// `scene`, the scene's JSON, so that a misspelt {camera.azimut} is refused at parse).
Annotations parseAnnotations(JsonFields f, const Json& scene);
Json annotationsJson(const Annotations& a);

// The label with its fields filled in; a field not in `scene` throws naming `where`.
std::string expandLabel(const std::string& label, const std::string& name, int frame,
                        const Json& scene, const std::string& where);

}  // namespace volray
