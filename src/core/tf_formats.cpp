#include "core/tf_formats.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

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
  Json rgb = Json::array(), pts = Json::array();
  for (const auto& p : tf.color)
    for (double v : {p.x, p.rgb.r, p.rgb.g, p.rgb.b}) rgb.push_back(v);
  for (const auto& p : tf.opacity)
    for (double v : {p.x, p.a, 0.5, 0.0}) pts.push_back(v);
  return Json::array(
      {{{"Name", name}, {"ColorSpace", "RGB"}, {"RGBPoints", rgb}, {"Points", pts}}});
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

TransferFunction readTransferFunctionFile(const std::string& path, bool* normalized,
                                          std::optional<Shading>* technique) {
  if (normalized) *normalized = false;
  if (technique) technique->reset();
  std::string text = readWhole(path);
  if (std::filesystem::path(path).extension() == ".vp")
    return readSlicerVolumeProperty(text, path, technique);
  Json j = parseJson(text, path);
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
  }
  writeTextFile(path, text);
}

}  // namespace volray
