// The scene's volumes (CONTRACT §12): the "volumes" form's entries, their label maps, and
// the fields the one-volume form shares with it (core/scene.cpp reads the rest).
#include "core/scene_volumes.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>

#include "core/error.hpp"
#include "core/labels.hpp"

namespace volray {

namespace {

std::string resolvedPath(const std::string& path, const std::string& baseDir) {
  std::filesystem::path p(path);
  return (p.is_relative() && !baseDir.empty()) ? (std::filesystem::path(baseDir) / p).string()
                                               : p.string();
}

void parseVisibility(JsonFields& f, bool& visible, double& opacity) {
  if (auto v = f.boolean("visible")) visible = *v;
  if (auto o = f.number("opacity")) {
    if (!(*o >= 0 && *o <= 1))
      f.fail("opacity", "must be in [0, 1] (a factor on the volume's extinction)");
    opacity = *o;
  }
}

LabelSpec parseLabels(JsonFields f, const std::string& baseDir) {
  LabelSpec l;
  if (auto t = f.string("table")) {
    if (t->empty()) f.fail("table", "is empty: name the label table, or leave it out (a palette)");
    l.table = resolvedPath(*t, baseDir);
  }
  if (const Json* v = f.take("visible")) {
    if (!v->is_array()) f.fail("visible", "expected an array of label values");
    std::vector<int> values;
    for (const Json& x : *v) {
      if (!x.is_number() || x.get<double>() != std::floor(x.get<double>()) || x.get<double>() < 0 ||
          x.get<double>() > kMaxLabelValue)
        f.fail("visible", "each label value must be an integer in [0, " +
                              std::to_string(kMaxLabelValue) + "]");
      values.push_back(x.get<int>());
    }
    std::sort(values.begin(), values.end());
    values.erase(std::unique(values.begin(), values.end()), values.end());
    l.visible = values;
  }
  if (auto m = f.enumeration<LabelMode>("mode")) l.mode = *m;
  if (auto i = f.enumeration<LabelInterpolation>("interpolation")) l.interpolation = *i;
  if (auto u = f.number("unit_distance")) {
    if (!(*u > 0)) f.fail("unit_distance", "must be positive (mm)");
    l.unitDistance = *u;
  }
  if (auto o = f.number("opacity")) {
    if (!(*o >= 0 && *o <= 1)) f.fail("opacity", "must be in [0, 1] (every label's opacity)");
    l.opacity = *o;
  }
  if (const Json* entries = f.take("entries")) {
    if (!entries->is_array()) f.fail("entries", "expected an array of {value, color, opacity}");
    for (std::size_t k = 0; k < entries->size(); ++k) {
      const Json& entry = (*entries)[k];
      std::string at = f.pathOf("entries") + "/" + std::to_string(k);
      if (!entry.is_object()) throw Error(f.source() + ": " + at, "expected an object");
      JsonFields e(entry, f.source(), at, f.origins());
      LabelSpec::Entry x;
      auto value = e.integer("value");
      if (!value || *value < 0 || *value > kMaxLabelValue)
        e.fail("value",
               "is required: a label value in [0, " + std::to_string(kMaxLabelValue) + "]");
      x.value = *value;
      if (auto c = e.vec3("color")) {
        if (glm::any(glm::lessThan(*c, glm::dvec3(0))) ||
            glm::any(glm::greaterThan(*c, glm::dvec3(1))))
          e.fail("color", "each component must be in [0, 1]");
        x.color = *c;
      }
      if (auto o = e.number("opacity")) {
        if (!(*o >= 0 && *o <= 1)) e.fail("opacity", "must be in [0, 1]");
        x.opacity = *o;
      }
      e.finish();
      l.entries.push_back(x);
    }
  }
  f.finish();
  return l;
}

Json labelsJson(const LabelSpec& l) {
  Json j = {{"mode", toString(l.mode)},
            {"interpolation", toString(l.interpolation)},
            {"unit_distance", l.unitDistance}};
  if (!l.table.empty()) j["table"] = l.table;
  if (l.visible) j["visible"] = *l.visible;
  if (l.opacity) j["opacity"] = *l.opacity;
  for (const LabelSpec::Entry& e : l.entries) {
    Json x = {{"value", e.value}};
    if (e.color) x["color"] = vec3Json(*e.color);
    if (e.opacity) x["opacity"] = *e.opacity;
    j["entries"].push_back(x);
  }
  return j;
}

}  // namespace

std::string volumePath(JsonFields& f, const std::string& baseDir) {
  auto volume = f.string("volume");
  if (!volume) f.fail("volume", "is required");
  if (volume->empty()) f.fail("volume", "is empty: name the volume file");
  return resolvedPath(*volume, baseDir);
}

// "transfer_function": a preset name or file, or an inline TF.
void parseTransferFunction(JsonFields& f, std::optional<std::string>& name,
                           std::optional<TransferFunction>& inlineTf, bool& normalized) {
  const Json* tf = f.take("transfer_function");
  if (!tf) return;
  if (tf->is_string()) {
    name = tf->get<std::string>();
  } else if (tf->is_object()) {
    inlineTf = TransferFunction::fromJson(
        JsonFields(*tf, f.source(), f.pathOf("transfer_function"), f.origins()), &normalized);
  } else {
    f.fail("transfer_function", "expected a preset name or an object, found " + typeName(*tf));
  }
}

void putTransferFunction(Json& j, const std::optional<std::string>& name,
                         const std::optional<TransferFunction>& tf, bool normalized) {
  if (tf) {
    j["transfer_function"] = tf->toJson();
    if (normalized) j["transfer_function"]["normalized"] = true;
  } else if (name) {
    j["transfer_function"] = *name;
  }
}

namespace {

// A label map that is a 3D Slicer segmentation of several layers (its 4D NRRD's first axis),
// named without a component, stands for one label map per layer (component k, the
// segments of layer k: they may overlap those of another layer, and overlapping media mix,
// CONTRACT §12); its visible labels and entries go to the layers that hold them. The scene
// then holds the entries as written out (a saved scene names each layer).
void addLayer(Scene& scene, SceneLayer layer, const std::string& where) {
  std::vector<std::vector<int>> layers;
  if (layer.labels && !layer.component && isSegmentation(layer.volume) &&
      std::filesystem::is_regular_file(layer.volume))
    layers = segmentationLayers(layer.volume);
  if (layers.size() <= 1) {
    scene.layers.push_back(std::move(layer));
  } else {
    if (const auto& visible = layer.labels->visible)
      for (int v : *visible)
        if (std::none_of(layers.begin(), layers.end(), [&](const std::vector<int>& values) {
              return std::binary_search(values.begin(), values.end(), v);
            }))
          throw Error(where + "/labels/visible", "label " + std::to_string(v) +
                                                     " is in no layer of " + layer.volume +
                                                     " (volray info --labels lists them)");
    for (std::size_t k = 0; k < layers.size(); ++k) {
      SceneLayer one = layer;
      one.component = std::to_string(k);
      auto holds = [&](int value) {
        return std::binary_search(layers[k].begin(), layers[k].end(), value);
      };
      if (auto& visible = one.labels->visible) std::erase_if(*visible, std::not_fn(holds));
      std::erase_if(one.labels->entries,
                    [&](const LabelSpec::Entry& x) { return !holds(x.value); });
      scene.layers.push_back(std::move(one));
    }
  }
  if (int(scene.layers.size()) > kMaxLayers)
    throw Error(where, std::to_string(1 + scene.layers.size()) + " volumes" +
                           (layers.size() > 1 ? " (" + layer.volume + " holds " +
                                                    std::to_string(layers.size()) + " layers)"
                                              : "") +
                           "; at most " + std::to_string(1 + kMaxLayers) + " render together");
}

}  // namespace

// "volumes": the first entry is the volume the others lie over (its box is the scene's).
void parseVolumes(JsonFields& f, Scene& scene, const std::string& baseDir) {
  const Json* volumes = f.take("volumes");
  if (!volumes->is_array() || volumes->empty())
    f.fail("volumes", "expected a non-empty array of volume entries");
  if (volumes->size() > 1 + kMaxLayers)
    f.fail("volumes", "holds " + std::to_string(volumes->size()) + " volumes; at most " +
                          std::to_string(1 + kMaxLayers) + " render together");
  for (std::size_t k = 0; k < volumes->size(); ++k) {
    const Json& entry = (*volumes)[k];
    std::string at = f.pathOf("volumes") + "/" + std::to_string(k);
    if (!entry.is_object())
      throw Error(f.source() + ": " + at, "expected an object {\"volume\": PATH, ...}");
    JsonFields e(entry, f.source(), at, f.origins());
    if (k == 0) {
      scene.volume = volumePath(e, baseDir);
      parseTransferFunction(e, scene.transferFunctionName, scene.transferFunction,
                            scene.transferFunctionNormalized);
      parseVisibility(e, scene.volumeVisible, scene.volumeOpacity);
      if (e.take("labels"))
        e.fail("labels",
               "the first volume is the one the others lie over, an intensity volume; "
               "to show a label map alone, give it first with \"visible\": false "
               "and again as a label map");
      e.finish();
      continue;
    }
    SceneLayer layer;
    layer.volume = volumePath(e, baseDir);
    if (const Json* c = e.take("component")) {
      bool index =
          c->is_number_integer() && c->get<long long>() >= 0 && c->get<long long>() < 1 << 20;
      if (!index && !(c->is_string() && c->get<std::string>() == "magnitude"))
        e.fail("component", "expected a component index (0, 1, ...) or \"magnitude\"");
      layer.component = index ? std::to_string(c->get<long long>()) : std::string("magnitude");
    }
    if (auto fr = e.integer("frame")) {
      if (*fr < 0) e.fail("frame", "must be a time point index (0 or more)");
      layer.frame = *fr;
    }
    parseTransferFunction(e, layer.transferFunctionName, layer.transferFunction,
                          layer.transferFunctionNormalized);
    parseVisibility(e, layer.visible, layer.opacity);
    if (auto l = e.object("labels")) {
      if (layer.transferFunctionName || layer.transferFunction)
        e.fail("transfer_function",
               "a label map takes its colours from its labels' table, not a TF");
      layer.labels = parseLabels(*l, baseDir);
    }
    e.finish();
    addLayer(scene, std::move(layer), f.source() + ": " + at);
  }
}

Json sceneVolumesJson(const Scene& scene) {
  Json first = {{"volume", scene.volume}};
  putTransferFunction(first, scene.transferFunctionName, scene.transferFunction,
                      scene.transferFunctionNormalized);
  if (scene.layers.empty() && scene.volumeVisible && scene.volumeOpacity == 1) return first;
  first["visible"] = scene.volumeVisible;
  first["opacity"] = scene.volumeOpacity;
  Json j;
  j["volumes"] = Json::array({first});
  for (const SceneLayer& l : scene.layers) {
    Json e = {{"volume", l.volume}, {"visible", l.visible}, {"opacity", l.opacity}};
    if (l.component)
      e["component"] =
          *l.component == "magnitude" ? Json("magnitude") : Json(std::stoi(*l.component));
    if (l.frame) e["frame"] = *l.frame;
    putTransferFunction(e, l.transferFunctionName, l.transferFunction,
                        l.transferFunctionNormalized);
    if (l.labels) e["labels"] = labelsJson(*l.labels);
    j["volumes"].push_back(e);
  }
  return j;
}

}  // namespace volray
