#include "core/annotations.hpp"

#include <cmath>
#include <cstdio>

#include "core/error.hpp"
#include "core/placeholders.hpp"

namespace volray {

namespace {

// A scene field's value as a label shows it: numbers as %g, strings as they are.
std::optional<std::string> fieldText(const Json& scene, const std::string& dotted) {
  const Json* at = &scene;
  for (std::size_t start = 0; start <= dotted.size();) {
    std::size_t dot = dotted.find('.', start);
    std::string key = dotted.substr(start, dot == std::string::npos ? dot : dot - start);
    if (!at->is_object() || !at->contains(key)) return std::nullopt;
    at = &(*at)[key];
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  if (at->is_number()) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", at->get<double>());
    return std::string(buf);
  }
  if (at->is_string()) return at->get<std::string>();
  if (at->is_boolean()) return at->get<bool>() ? "true" : "false";
  return std::nullopt;  // objects and arrays are not text
}

}  // namespace

std::string expandLabel(const std::string& label, const std::string& name, int frame,
                        const Json& scene, const std::string& where) {
  return expandPlaceholders(label, where,
                            "{name}, {frame} or a scene field of a number or text (such as "
                            "{camera.azimuth}, {render.step})",
                            [&](const std::string& field) -> std::optional<std::string> {
                              if (field == "name") return name;
                              if (field == "frame") return std::to_string(frame);
                              return fieldText(scene, field);
                            });
}

Annotations parseAnnotations(JsonFields f, const Json& scene) {
  Annotations a;
  a.orientationMarker =
      f.enumeration<MarkerStyle>("orientation_marker").value_or(MarkerStyle::none);
  a.colorBar = f.boolean("color_bar").value_or(false);
  a.units = f.string("units");
  a.scaleBar = f.boolean("scale_bar").value_or(false);
  a.scaleBarLength = f.number("scale_bar_length");
  if (a.scaleBarLength && !(*a.scaleBarLength > 0))
    f.fail("scale_bar_length", "must be a positive length in mm");
  a.label = f.string("label").value_or("");
  if (a.label.size() > 1000) f.fail("label", "is longer than 1000 characters");
  // Checked now against the scene's fields; {name} and {frame} are known only when drawn.
  try {
    expandLabel(a.label, "", 0, scene, "");
  } catch (const Error& e) {
    f.fail("label", e.what());  // names the flag when --label set it
  }
  a.placement = f.enumeration<AnnotationPlacement>("placement").value_or(a.placement);
  a.fontSize = f.integer("font_size");
  if (a.fontSize && (*a.fontSize < 6 || *a.fontSize > 200))
    f.fail("font_size", "must be in [6, 200] pixels");
  if (auto c = f.vec3("color")) {
    for (int k = 0; k < 3; ++k)
      if (!((*c)[k] >= 0 && (*c)[k] <= 1)) f.fail("color", "each channel must be in [0, 1]");
    a.color = *c;
  }
  a.exr = f.boolean("exr").value_or(false);
  f.finish();
  return a;
}

Json annotationsJson(const Annotations& a) {
  Json j = {{"orientation_marker", toString(a.orientationMarker)},
            {"color_bar", a.colorBar},
            {"scale_bar", a.scaleBar},
            {"placement", toString(a.placement)},
            {"exr", a.exr}};
  if (a.color) j["color"] = vec3Json(*a.color);
  if (a.units) j["units"] = *a.units;
  if (a.scaleBarLength) j["scale_bar_length"] = *a.scaleBarLength;
  if (!a.label.empty()) j["label"] = a.label;
  if (a.fontSize) j["font_size"] = *a.fontSize;
  return j;
}

}  // namespace volray
