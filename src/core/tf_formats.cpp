#include "core/tf_formats.hpp"

#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/color_spaces.hpp"
#include "core/error.hpp"
#include "core/file_write.hpp"

namespace volray {

namespace {

std::vector<double> numberArray(const Json& o, const char* key, const std::string& where,
                                std::size_t group) {
  const Json& a = o.at(key);
  if (!a.is_array()) throw Error(where + "/" + key, "expected an array of numbers");
  std::vector<double> v;
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (!a[k].is_number())
      throw Error(where + "/" + key + "/" + std::to_string(k), "expected a number");
    v.push_back(a[k].get<double>());
  }
  if (v.empty() || v.size() % group != 0)
    throw Error(where + "/" + key,
                "expected a non-empty multiple of " + std::to_string(group) + " numbers");
  return v;
}

std::string readWhole(const std::string& path) {
  requireRegularFile(path, "a transfer function");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path, "cannot open the transfer function file");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TransferFunction readParaViewPreset(const Json& json, const std::string& source) {
  const Json* preset = &json;
  std::string where = source + ": ";
  if (json.is_array()) {
    if (json.empty()) throw Error(source, "the preset array is empty");
    preset = &json[0];
    where += "/0";
  }
  if (!preset->is_object() || !preset->contains("RGBPoints"))
    throw Error(json.is_array() ? source + ": /0" : source, "not a ParaView preset (no RGBPoints)");
  TransferFunction tf;
  auto rgb = numberArray(*preset, "RGBPoints", where, 4);
  for (std::size_t k = 0; k < rgb.size(); k += 4)
    tf.color.push_back({rgb[k], {rgb[k + 1], rgb[k + 2], rgb[k + 3]}});
  // The space the colour is interpolated in (vtkColorTransferFunction's rules): baked into
  // RGB points, the nodes kept for export. Without the key: RGB (vtkColorTransferFunction's
  // default).
  ColorSpace space = ColorSpace::rgb;
  if (preset->contains("ColorSpace")) {
    const Json& name = (*preset)["ColorSpace"];
    auto parsed = name.is_string() ? colorSpaceFromName(name.get<std::string>()) : std::nullopt;
    if (!parsed)
      throw Error(where + "/ColorSpace",
                  name.dump() +
                      " is not a colour space volray reads (RGB, HSV, Lab, CIELAB, "
                      "Diverging, Step)");
    space = *parsed;
  }
  if (preset->contains("NanColor")) {
    const Json& nan = (*preset)["NanColor"];
    bool ok = nan.is_array() && nan.size() == 3;
    for (std::size_t k = 0; ok && k < 3; ++k)
      ok = nan[k].is_number() && nan[k].get<double>() >= 0 && nan[k].get<double>() <= 1;
    if (!ok) throw Error(where + "/NanColor", "expected [r, g, b], each in [0, 1]");
    tf.nanColor = glm::dvec3(nan[0].get<double>(), nan[1].get<double>(), nan[2].get<double>());
  }
  if (space != ColorSpace::rgb) {
    TransferFunction nodes;  // checked as given, before the baking
    nodes.color = tf.color;
    nodes.opacity = {{0, 0}};
    nodes.validate(source, json.is_array() ? "/0" : "");
    tf.colorSpace = colorSpaceName(space);
    tf.colorNodes = tf.color;
    tf.color = bakeColorSpace(space, tf.colorNodes);
  }
  if (preset->contains("Points")) {
    auto pts = numberArray(*preset, "Points", where, 4);
    for (std::size_t k = 0; k < pts.size(); k += 4) {
      if (std::abs(pts[k + 2] - 0.5) > 1e-9 || std::abs(pts[k + 3]) > 1e-9)
        throw Error(where + "/Points/" + std::to_string(k),
                    "midpoint " + std::to_string(pts[k + 2]) + " and sharpness " +
                        std::to_string(pts[k + 3]) +
                        " make a curved segment; volray's opacity is piecewise linear (0.5, 0)");
      tf.opacity.push_back({pts[k], pts[k + 1]});
    }
  } else {
    tf.opacity = {{tf.color.front().x, 0.0}, {tf.color.back().x, 1.0}};
  }
  tf.validate(source, json.is_array() ? "/0" : "");
  return tf;
}

Json writeParaViewPreset(const TransferFunction& tf, const std::string& name) {
  // The space the preset came in, while the colour is still its baking (not edited since).
  auto space = colorSpaceFromName(tf.colorSpace);
  bool asRead =
      space && !tf.colorNodes.empty() && bakeColorSpace(*space, tf.colorNodes) == tf.color;
  Json rgb = Json::array(), pts = Json::array();
  for (const auto& p : asRead ? tf.colorNodes : tf.color)
    for (double v : {p.x, p.rgb.r, p.rgb.g, p.rgb.b}) rgb.push_back(v);
  for (const auto& p : tf.opacity)
    for (double v : {p.x, p.a, 0.5, 0.0}) pts.push_back(v);
  Json preset = {{"Name", name},
                 {"ColorSpace", asRead ? colorSpaceName(*space) : "RGB"},
                 {"RGBPoints", rgb},
                 {"Points", pts}};
  if (tf.nanColor) preset["NanColor"] = vec3Json(*tf.nanColor);
  return Json::array({preset});
}

TransferFunction readSlicerVolumeProperty(const std::string& text, const std::string& source,
                                          std::optional<Shading>* technique) {
  std::istringstream in(text);
  std::vector<double> head(6);
  const char* names[] = {"interpolation type", "shading flag",  "diffuse", "ambient",
                         "specular",           "specular power"};
  for (int k = 0; k < 6; ++k)
    if (!(in >> head[k])) throw Error(source, std::string("not a Slicer .vp file: no ") + names[k]);
  auto function = [&](const char* what, int group) {
    double count = 0;
    if (!(in >> count) || count < group || std::fmod(count, group) != 0)
      throw Error(source, std::string("the ") + what +
                              " function's value count must be a positive multiple of " +
                              std::to_string(group));
    std::vector<double> v(static_cast<std::size_t>(count));
    for (auto& x : v)
      if (!(in >> x))
        throw Error(source,
                    std::string("the ") + what + " function has fewer values than its count");
    return v;
  };
  auto opacity = function("scalar opacity", 2);
  function("gradient opacity", 2);
  auto color = function("colour", 4);
  TransferFunction tf;
  for (std::size_t k = 0; k < opacity.size(); k += 2)
    tf.opacity.push_back({opacity[k], opacity[k + 1]});
  for (std::size_t k = 0; k < color.size(); k += 4)
    tf.color.push_back({color[k], {color[k + 1], color[k + 2], color[k + 3]}});
  tf.validate(source);
  if (technique) {
    if (head[1] != 0 && head[1] != 1) throw Error(source, "the shading flag must be 0 or 1");
    for (int k = 2; k < 6; ++k)
      if (head[k] < 0 || (k < 5 && head[k] > 1))
        throw Error(source, std::string("the ") + names[k] +
                                (k < 5 ? " must be in [0, 1]" : " must not be negative"));
    Shading s;  // light direction and colour, roughness: the scene's defaults
    s.model = head[1] == 1 ? ShadingModel::blinnPhong : ShadingModel::none;
    if (head[1] == 1) {
      s.diffuse = head[2], s.ambient = head[3], s.specular = head[4], s.shininess = head[5];
    }
    *technique = s;
  }
  return tf;
}

std::string writeSlicerVolumeProperty(const TransferFunction& tf, const Shading* technique) {
  std::ostringstream out;
  out.precision(17);
  // Linear interpolation; the shade flag and coefficients (vtkVolumeProperty's defaults
  // when unshaded).
  if (technique && technique->model != ShadingModel::none)
    out << "1\n1\n"
        << technique->diffuse << "\n"
        << technique->ambient << "\n"
        << technique->specular << "\n"
        << technique->shininess << "\n";
  else
    out << "1\n0\n0.7\n0.1\n0.2\n10\n";
  out << tf.opacity.size() * 2;
  for (const auto& p : tf.opacity) out << " " << p.x << " " << p.a;
  out << "\n4 0 1 255 1\n" << tf.color.size() * 4;
  for (const auto& p : tf.color)
    out << " " << p.x << " " << p.rgb.r << " " << p.rgb.g << " " << p.rgb.b;
  out << "\n";
  return out.str();
}

namespace {

// A Slicer JSON function's points: [{x, FIELD...}], each linear (midpoint 0.5, sharpness 0).
const Json& slicerPoints(const Json& function, const std::string& where) {
  if (!function.is_object() || !function.contains("points") || !function["points"].is_array() ||
      function["points"].empty())
    throw Error(where, "expected an object with a non-empty \"points\" array");
  const Json& points = function["points"];
  for (std::size_t k = 0; k < points.size(); ++k) {
    const Json& p = points[k];
    std::string at = where + "/points/" + std::to_string(k);
    if (!p.is_object() || !p.contains("x") || !p["x"].is_number())
      throw Error(at, "expected a point object with a number \"x\"");
    double mid = p.value("midpoint", 0.5), sharp = p.value("sharpness", 0.0);
    if (std::abs(mid - 0.5) > 1e-9 || std::abs(sharp) > 1e-9)
      throw Error(at, "midpoint " + readable(mid) + " and sharpness " + readable(sharp) +
                          " make a curved segment; volray's functions are piecewise linear "
                          "(0.5, 0)");
  }
  return points;
}

double slicerNumber(const Json& o, const char* key, double fallback, const std::string& where) {
  if (!o.contains(key)) return fallback;
  if (!o[key].is_number()) throw Error(where + "/" + key, "expected a number");
  return o[key].get<double>();
}

}  // namespace

TransferFunction readSlicerVolumePropertyJson(const Json& json, const std::string& source,
                                              std::optional<Shading>* technique) {
  const Json* vps =
      json.is_object() && json.contains("volumeProperties") ? &json["volumeProperties"] : nullptr;
  if (!vps || !vps->is_array() || vps->empty() || !(*vps)[0].is_object())
    throw Error(source, "not a Slicer .vp.json file: no volumeProperties array of objects");
  const Json& vp = (*vps)[0];
  std::string where = source + ": /volumeProperties/0/components/0";
  if (!vp.contains("components") || !vp["components"].is_array() || vp["components"].empty() ||
      !vp["components"][0].is_object())
    throw Error(source + ": /volumeProperties/0/components", "expected an array of components");
  const Json& c = vp["components"][0];
  TransferFunction tf;
  // Held here: slicerPoints returns a reference into them.
  const Json rgbFunction = c.value("rgbTransferFunction", Json()),
             opacityFunction = c.value("scalarOpacity", Json());
  for (const Json& p : slicerPoints(rgbFunction, where + "/rgbTransferFunction")) {
    const Json& rgb = p.value("color", Json());
    if (!rgb.is_array() || rgb.size() != 3 || !rgb[0].is_number() || !rgb[1].is_number() ||
        !rgb[2].is_number())
      throw Error(where + "/rgbTransferFunction", "each point needs \"color\": [r, g, b]");
    tf.color.push_back(
        {p["x"].get<double>(), {rgb[0].get<double>(), rgb[1].get<double>(), rgb[2].get<double>()}});
  }
  for (const Json& p : slicerPoints(opacityFunction, where + "/scalarOpacity")) {
    if (!p.contains("y") || !p["y"].is_number())
      throw Error(where + "/scalarOpacity", "each point needs a number \"y\"");
    tf.opacity.push_back({p["x"].get<double>(), p["y"].get<double>()});
  }
  tf.unitDistance = slicerNumber(c, "scalarOpacityUnitDistance", 1.0, where);
  if (!(tf.unitDistance > 0) || !std::isfinite(tf.unitDistance))
    throw Error(where + "/scalarOpacityUnitDistance", "must be a positive length in mm");
  tf.validate(source);
  if (technique) {
    bool shade = c.contains("shade") ? c["shade"].is_boolean() && c["shade"].get<bool>() : true;
    if (c.contains("shade") && !c["shade"].is_boolean())
      throw Error(where + "/shade", "expected true or false");
    Json light = c.value("lighting", Json::object());
    Shading s;
    s.model = shade ? ShadingModel::blinnPhong : ShadingModel::none;
    if (shade) {
      std::string at = where + "/lighting";
      s.ambient = slicerNumber(light, "ambient", 0.1, at);
      s.diffuse = slicerNumber(light, "diffuse", 0.7, at);
      s.specular = slicerNumber(light, "specular", 0.2, at);
      s.shininess = slicerNumber(light, "specularPower", 10, at);
      for (double v : {s.ambient, s.diffuse, s.specular})
        if (!(v >= 0 && v <= 1)) throw Error(at, "ambient, diffuse and specular must be in [0, 1]");
      if (!(s.shininess >= 0 && s.shininess <= 128))
        throw Error(at + "/specularPower", "must be in [0, 128]");
    }
    *technique = s;
  }
  return tf;
}

Json writeSlicerVolumePropertyJson(const TransferFunction& tf, const Shading* technique) {
  Json color = Json::array(), opacity = Json::array();
  for (const auto& p : tf.color)
    color.push_back({{"x", p.x}, {"color", {p.rgb.r, p.rgb.g, p.rgb.b}}});
  for (const auto& p : tf.opacity) opacity.push_back({{"x", p.x}, {"y", p.a}});
  bool shade = technique && technique->model != ShadingModel::none;
  Shading defaults;  // vtkVolumeProperty's when unshaded
  defaults.ambient = 0.1, defaults.diffuse = 0.7, defaults.specular = 0.2, defaults.shininess = 10;
  const Shading& s = shade ? *technique : defaults;
  Json component = {{"shade", shade},
                    {"lighting",
                     {{"ambient", s.ambient},
                      {"diffuse", s.diffuse},
                      {"specular", s.specular},
                      {"specularPower", s.shininess}}},
                    {"disableGradientOpacity", false},
                    {"scalarOpacityUnitDistance", tf.unitDistance},
                    {"rgbTransferFunction", {{"type", "colorTransferFunction"}, {"points", color}}},
                    {"scalarOpacity", {{"type", "piecewiseLinearFunction"}, {"points", opacity}}},
                    {"gradientOpacity",
                     {{"type", "piecewiseLinearFunction"},
                      {"points", {{{"x", 0}, {"y", 1}}, {{"x", 255}, {"y", 1}}}}}}};
  return {{"@schema",
           "https://raw.githubusercontent.com/slicer/slicer/main/Modules/Loadable/"
           "VolumeRendering/Resources/Schema/volume-property-schema-v1.0.0.json#"},
          {"volumeProperties",
           {{{"effectiveRange", {tf.lowest(), tf.highest()}},
             {"interpolationType", "linear"},
             {"independentComponents", true},
             {"components", {component}}}}}};
}

std::optional<TfFormat> tfFormatOfPath(const std::string& path) {
  auto endsWith = [&](const std::string& tail) {
    if (path.size() < tail.size()) return false;
    std::string end = path.substr(path.size() - tail.size());
    for (char& ch : end) ch = char(std::tolower(static_cast<unsigned char>(ch)));
    return end == tail;
  };
  if (endsWith(".vp.json")) return TfFormat::slicerJson;
  if (endsWith(".vp")) return TfFormat::slicer;
  return std::nullopt;
}

TransferFunction readTransferFunctionFile(const std::string& path, bool* normalized,
                                          std::optional<Shading>* technique) {
  if (normalized) *normalized = false;
  if (technique) technique->reset();
  std::string text = readWhole(path);
  if (std::filesystem::path(path).extension() == ".vp")
    return readSlicerVolumeProperty(text, path, technique);
  Json j = parseJson(text, path);
  if (j.is_object() && j.contains("volumeProperties"))
    return readSlicerVolumePropertyJson(j, path, technique);
  if (j.is_array() || (j.is_object() && j.contains("RGBPoints")))
    return readParaViewPreset(j, path);
  return TransferFunction::fromJson(JsonFields(j, path, ""), normalized);
}

void writeTransferFunctionFile(const std::string& path, const TransferFunction& tf, TfFormat format,
                               const Shading* technique) {
  std::string text;
  switch (format) {
    case TfFormat::volray:
      text = tf.toJson().dump(2) + "\n";
      break;
    case TfFormat::paraview:
      text = writeParaViewPreset(tf, std::filesystem::path(path).stem().string()).dump(2) + "\n";
      break;
    case TfFormat::slicer:
      text = writeSlicerVolumeProperty(tf, technique);
      break;
    case TfFormat::slicerJson:
      text = writeSlicerVolumePropertyJson(tf, technique).dump(4) + "\n";
      break;
  }
  writeTextFile(path, text);
}

}  // namespace volray
