#include "app/scene_flags.hpp"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "core/error.hpp"
#include "core/figure.hpp"
#include "core/file_write.hpp"
#include "core/paths.hpp"
#include "io/annotate.hpp"

namespace volray {

namespace {

bool isSceneFile(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  return e == ".json" || e == ".JSON";
}

glm::dvec3 parseTriple(const std::string& flag, const std::string& text) {
  glm::dvec3 v;
  char c1 = 0, c2 = 0;
  std::istringstream s(text);
  if (!(s >> v.x >> c1 >> v.y >> c2 >> v.z) || c1 != ',' || c2 != ',' || !s.eof())
    throw Error(flag, "\"" + text + "\" is not three comma-separated numbers");
  return v;
}

}  // namespace

std::optional<glm::ivec2> parseWidthHeight(const std::string& text) {
  glm::ivec2 size{0};
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &size.x, &x, &size.y, &extra) != 3 || x != 'x')
    return std::nullopt;
  return size;
}

ScenePatch settingPatch(const SettingValues& values) {
  ScenePatch p;
  for (const SettingKey& key : settingKeys()) {
    std::string flag = std::string("--") + key.name;
    if (auto it = values.find(key.name); it != values.end() && it->second)
      p.set(key, *it->second, flag);
  }
  return p;
}

ScenePatch SceneFlags::patch() const {
  return settingPatch(values);
}

void addSettingFlags(CLI::App* sub, SettingValues& values) {
  for (const SettingKey& key : settingKeys()) {
    std::string names = std::string("--") + key.name;
    if (key.alias) names += std::string(",--") + key.alias;
    using Kind = SettingKey::Kind;
    if (key.kind == Kind::boolean) {  // --jitter alone is true; --jitter=false turns it off
      sub->add_flag(names + "{true}", values[key.name], key.help);
      continue;
    }
    if (key.alone) {  // --orientation-marker alone is cube; --orientation-marker=axes
      sub->add_flag(names + "{" + key.alone + "}", values[key.name], key.help);
      continue;
    }
    const char* type = key.kind == Kind::number    ? "NUMBER"
                       : key.kind == Kind::integer ? "INT"
                       : key.kind == Kind::triple  ? "R,G,B"
                       : key.kind == Kind::size    ? "WxH"
                       : key.kind == Kind::step    ? "MM|Nv"
                       : key.kind == Kind::numbers ? "V,V,..."
                       : key.kind == Kind::box     ? "X0,X1,Y0,Y1,Z0,Z1"
                       : key.kind == Kind::plane   ? "OX,OY,OZ,NX,NY,NZ"
                                                   : "NAME";
    sub->add_option(names, values[key.name], key.help)->type_name(type);
  }
}

// Scene file (or defaults), then the flags: the only place flags touch the scene.
Scene sceneFromFlags(const SceneFlags& f, const ScenePatch& extra) {
  ScenePatch patch = f.patch();
  patch.append(extra);
  std::string file = !f.sceneFile.empty() ? f.sceneFile : isSceneFile(f.input) ? f.input : "";
  if (!file.empty()) {
    Scene scene = Scene::load(file, patch);
    if (!f.sceneFile.empty() && !f.input.empty()) scene.volume = f.input;
    return scene;
  }
  if (f.input.empty()) throw Error("", "give a volume or a scene file (INPUT, or --scene)");
  Json j = {{"volume", f.input}};
  patch.applyTo(j);
  return Scene::parse(j, "command line", "", &patch.origins());
}

void refuseOutputOverInputs(const std::string& output, const SceneFlags& f, const Scene& scene) {
  refuseOutputOverInput(output, scene.volume);
  refuseOutputOverInput(output, f.sceneFile.empty() ? f.input : f.sceneFile);
  // A TF named by a file (--tf FILE, or the scene's "transfer_function"); a preset's name
  // names no file and passes.
  if (scene.transferFunctionName) refuseOutputOverInput(output, *scene.transferFunctionName);
  for (const SceneLayer& l : scene.layers) {
    refuseOutputOverInput(output, l.volume);
    if (l.transferFunctionName) refuseOutputOverInput(output, *l.transferFunctionName);
    if (l.labels && !l.labels->table.empty()) refuseOutputOverInput(output, l.labels->table);
  }
}

namespace {
// Whether the image written at `output` carries the annotations: EXR holds the render
// alone unless asked.
bool annotates(const Annotations& a, const std::string& output) {
  return a.any() && (lowerExtension(output) != ".exr" || a.exr);
}
}  // namespace

glm::ivec2 writtenSize(const Scene& scene, const std::string& output) {
  if (!annotates(scene.annotations, output)) return {scene.render.width, scene.render.height};
  return figureSize(scene.annotations, scene.render.width, scene.render.height);
}

std::optional<Figure> figureOf(const Scene& scene, const Frame& frame, const std::string& units,
                               const std::string& name, int index, const std::string& output) {
  if (!annotates(scene.annotations, output)) return std::nullopt;
  return sceneFigure(scene, frame, units, name, index);
}

Image annotated(Image image, const Scene& scene, const Frame& frame, const std::string& units,
                const std::string& name, int index, const std::string& output) {
  auto figure = figureOf(scene, frame, units, name, index, output);
  return figure ? drawFigure(image, *figure) : image;
}

void checkImageExtension(const std::string& path) {
  std::string e = lowerExtension(path);
  if (e != ".png" && e != ".tif" && e != ".tiff" && e != ".exr")
    throw Error(path, "unsupported image extension (use .png, .tif or .exr)");
}

void checkOutputPath(const std::string& path) {
  if (path == "-") return;  // standard output (PNG)
  checkImageExtension(path);
  auto dir = std::filesystem::path(path).parent_path();
  std::error_code ec;
  if (!dir.empty() && !std::filesystem::is_directory(dir, ec))
    throw Error(path, "the folder " + dir.string() + " does not exist");
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

void addVolumeFlags(CLI::App* sub, VolumeFlags& f) {
  sub->add_option("--component", f.component,
                  "Component of a multi-component file: an index (0) or magnitude (their length)")
      ->type_name("N|magnitude");
  sub->add_option("--frame", f.frame, "Time point of a 4D NIfTI file (0)")
      ->check(CLI::Range(0, 1000000));
  sub->add_option("--raw-dims", f.rawDims, "Read a raw file: NX,NY,NZ voxels (x fastest)");
  sub->add_option("--raw-type", f.rawType, "Raw voxel type: u8 i8 u16 i16 u32 i32 f32 f64")
      ->check(CLI::IsMember({"u8", "i8", "u16", "i16", "u32", "i32", "f32", "f64"}));
  sub->add_option("--raw-spacing", f.rawSpacing, "Raw voxel spacing SX,SY,SZ in mm (1,1,1)");
  sub->add_option("--raw-endian", f.rawEndian, "Raw byte order: little (default) or big")
      ->check(CLI::IsMember({"little", "big"}));
  sub->add_option("--series", f.series,
                  "DICOM: the SeriesInstanceUID to read (volray info lists them)");
}

Volume loadVolume(const std::string& path, const VolumeFlags& f) {
  Volume v = readVolume(path, loadOptionsFromFlags(f));
  for (const auto& w : v.warnings) std::fprintf(stderr, "volray: warning: %s\n", w.c_str());
  return v;
}

std::vector<std::shared_ptr<const Volume>> loadLayers(const Scene& scene, LayerVolumes* cache) {
  return readLayers(scene, cache, [](const std::string&, const Volume& v) {
    for (const auto& w : v.warnings) std::fprintf(stderr, "volray: warning: %s\n", w.c_str());
  });
}

void printWarnings(const std::string& volume, const std::vector<std::string>& warnings) {
  for (const std::string& w : warnings)
    std::fprintf(stderr, "volray: warning: %s: %s\n", volume.c_str(), w.c_str());
}

void warnUnusedFlags(const SceneFlags& f, const Scene& scene) {
  Scene used = scene;
  used.render = normalised(scene.render);
  const Json given = scene.toJson(), kept = used.toJson();
  std::string unused;
  int count = 0;
  bool shadingUnused = false;  // then the shading is not a reason
  const ScenePatch patch = f.patch();
  for (const auto& [pointer, origin] : patch.origins()) {
    if (pointer.rfind("/render/", 0) != 0) continue;
    const Json::json_pointer p(pointer);
    bool inGiven = given.contains(p), inKept = kept.contains(p);
    if (inGiven == inKept && (!inGiven || given.at(p) == kept.at(p))) continue;
    unused += (count++ ? ", " : "") + origin;
    shadingUnused = shadingUnused || pointer == "/render/shading/model";
  }
  if (!count) return;
  // What makes them dead, as the frame will have it.
  const RenderSettings& r = used.render;
  std::string why = std::string("blend ") + toString(r.blend);
  if (r.blend == Blend::composite) why += std::string(", model ") + toString(r.model);
  if (!shadingUnused) why += std::string(", shading ") + toString(r.shading.model);
  if (r.model == OpticalModel::singleScattering)
    why += std::string(", phase ") + toString(r.scattering.phase.function);
  std::fprintf(stderr, "volray: warning: %s %s no effect with %s\n", unused.c_str(),
               count > 1 ? "have" : "has", why.c_str());
}

void warnFrame(const Scene& scene, const Frame& frame, const Volume& volume) {
  printWarnings(scene.volume, frameWarnings(frame, volume));
}

VolumeLoadOptions loadOptionsFromFlags(const VolumeFlags& f) {
  VolumeLoadOptions o;
  if (f.component) o.component = parseComponentChoice(*f.component, "--component");
  o.frame = f.frame;
  o.series = f.series;
  if (!f.rawDims && !f.rawType && !f.rawSpacing) return o;
  if (!f.rawDims || !f.rawType)
    throw Error("--raw-dims", "a raw file needs --raw-dims and --raw-type");
  RawLayout raw;
  char c1 = 0, c2 = 0;
  std::istringstream d(*f.rawDims);
  if (!(d >> raw.dims.x >> c1 >> raw.dims.y >> c2 >> raw.dims.z) || c1 != ',' || c2 != ',' ||
      !(d >> std::ws).eof())
    throw Error("--raw-dims", "\"" + *f.rawDims + "\" is not NX,NY,NZ");
  if (!(raw.dims.x > 0 && raw.dims.y > 0 && raw.dims.z > 0))
    throw Error("--raw-dims", "\"" + *f.rawDims + "\": the voxel counts must be positive");
  if (f.rawSpacing) raw.spacing = parseTriple("--raw-spacing", *f.rawSpacing);
  if (!(raw.spacing.x > 0 && raw.spacing.y > 0 && raw.spacing.z > 0))
    throw Error("--raw-spacing", "\"" + *f.rawSpacing + "\": the spacings must be positive");
  const std::pair<const char*, ScalarType> types[] = {
      {"u8", ScalarType::u8},   {"i8", ScalarType::i8},   {"u16", ScalarType::u16},
      {"i16", ScalarType::i16}, {"u32", ScalarType::u32}, {"i32", ScalarType::i32},
      {"f32", ScalarType::f32}, {"f64", ScalarType::f64}};
  for (auto [name, type] : types)
    if (*f.rawType == name) raw.type = type;
  raw.bigEndian = f.rawEndian == "big";
  o.raw = raw;
  return o;
}

void addSceneFlags(CLI::App* sub, SceneFlags& f) {
  addVolumeFlags(sub, f.volume);
  std::string formats;
  for (const auto& e : supportedVolumeExtensions()) formats += (formats.empty() ? "" : ", ") + e;
  sub->add_option("input", f.input,
                  "Volume (" + formats + ", a DICOM folder) or a scene .json file");
  sub->add_option("--scene", f.sceneFile,
                  "Scene file (docs/CONTRACT.md §6); flags override its fields");
  addSettingFlags(sub, f.values);
}

}  // namespace volray
