#include "app/scene_flags.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "core/error.hpp"

namespace volray {

namespace {

// The enum value whose toString is `name` (CLI11 has already checked the name).
template <class E>
E enumNamed(const std::string& name, std::initializer_list<E> values) {
  for (E v : values)
    if (name == toString(v)) return v;
  return *values.begin();
}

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

// Scene file (or defaults), then the flags: the only place flags touch the scene.
Scene sceneFromFlags(const SceneFlags& f) {
  Scene scene;
  if (!f.sceneFile.empty()) {
    scene = Scene::load(f.sceneFile);
    if (!f.input.empty()) scene.volume = f.input;
  } else if (isSceneFile(f.input)) {
    scene = Scene::load(f.input);
  } else if (!f.input.empty()) {
    scene.volume = f.input;
  } else {
    throw Error("volray", "give a volume or a scene file");
  }
  RenderSettings& r = scene.render;
  if (f.size) {
    int w = 0, h = 0;
    char x = 0;
    std::istringstream s(*f.size);
    if (!(s >> w >> x >> h) || (x != 'x' && x != 'X') || !s.eof() || w <= 0 || h <= 0)
      throw Error("--size", "\"" + *f.size + "\" is not WxH with positive W and H");
    r.width = w;
    r.height = h;
  }
  if (f.step) {
    if (!(*f.step > 0)) throw Error("--step", "must be positive");
    r.step = *f.step;
  }
  if (f.tf) {
    scene.transferFunction.reset();
    scene.transferFunctionName = *f.tf;
  }
  if (f.azimuth) scene.camera.azimuth = *f.azimuth;
  if (f.elevation) scene.camera.elevation = *f.elevation;
  if (f.background) r.background = parseTriple("--background", *f.background);
  if (f.termination) {
    if (*f.termination < 0 || *f.termination >= 1)
      throw Error("--termination", "must be in [0, 1)");
    r.termination = *f.termination;
  }
  if (f.jitter) r.jitter = true;
  if (f.textureFormat)
    r.textureFormat = enumNamed(
        *f.textureFormat, {TextureFormat::automatic, TextureFormat::r16, TextureFormat::r32f});
  if (f.classification)
    r.classification = enumNamed(*f.classification, {Classification::post, Classification::pre,
                                                     Classification::preintegrated});
  if (f.preintegrationSize) r.preintegrationTableSize = *f.preintegrationSize;
  if (f.preintegrationMethod)
    r.preintegrationMethod =
        enumNamed(*f.preintegrationMethod,
                  {PreintegrationMethod::full, PreintegrationMethod::noSelfAttenuation});
  if (f.interpolation)
    r.interpolation = enumNamed(
        *f.interpolation, {Interpolation::nearest, Interpolation::linear, Interpolation::cubic});
  if (f.blend)
    r.blend = enumNamed(
        *f.blend, {Blend::composite, Blend::mip, Blend::minip, Blend::average, Blend::isosurface});
  if (f.iso) r.iso = *f.iso;
  if (f.shading)
    r.shading.model = enumNamed(
        *f.shading, {ShadingModel::none, ShadingModel::blinnPhong, ShadingModel::cookTorrance});
  if (f.gradient)
    r.gradient = enumNamed(
        *f.gradient, {GradientSource::central, GradientSource::precomputed, GradientSource::sobel});
  return scene;
}

void checkOutputPath(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  if (e != ".png" && e != ".tif" && e != ".tiff" && e != ".exr")
    throw Error(path, "unsupported image extension (use .png, .tif or .exr)");
  auto dir = std::filesystem::path(path).parent_path();
  if (!dir.empty() && !std::filesystem::is_directory(dir))
    throw Error(path, "the folder " + dir.string() + " does not exist");
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

void addVolumeFlags(CLI::App* sub, VolumeFlags& f) {
  sub->add_option("--component", f.component, "Component of a multi-component file (0)")
      ->check(CLI::NonNegativeNumber);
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

VolumeLoadOptions loadOptionsFromFlags(const VolumeFlags& f) {
  VolumeLoadOptions o;
  o.component = f.component;
  o.series = f.series;
  if (!f.rawDims && !f.rawType && !f.rawSpacing) return o;
  if (!f.rawDims || !f.rawType)
    throw Error("--raw-dims", "a raw file needs --raw-dims and --raw-type");
  RawLayout raw;
  char c1 = 0, c2 = 0;
  std::istringstream d(*f.rawDims);
  if (!(d >> raw.dims.x >> c1 >> raw.dims.y >> c2 >> raw.dims.z) || c1 != ',' || c2 != ',')
    throw Error("--raw-dims", "\"" + *f.rawDims + "\" is not NX,NY,NZ");
  if (f.rawSpacing) raw.spacing = parseTriple("--raw-spacing", *f.rawSpacing);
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
  sub->add_option("input", f.input, "Volume file (.vti, .nii, .nii.gz, .mha, .mhd) or scene .json");
  sub->add_option("--scene", f.sceneFile, "Scene file (SPEC §6); flags override its fields");
  sub->add_option("--size", f.size, "Image size WxH (default 512x512)");
  sub->add_option("--step", f.step, "Step length in mm (default: half the smallest spacing)");
  sub->add_option("--tf", f.tf, "Transfer function: a preset name or a JSON file");
  sub->add_option("--azimuth", f.azimuth, "Turn the camera about the view-up, degrees");
  sub->add_option("--elevation", f.elevation, "Turn the camera up about its right axis, degrees");
  sub->add_option("--background", f.background, "Background colour R,G,B in [0, 1]");
  sub->add_option("--termination", f.termination, "Early-termination transmittance (0 = off)");
  sub->add_flag("--jitter", f.jitter, "Jitter the sampling cuts per pixel");
  sub->add_option("--interpolation", f.interpolation, "nearest|linear|cubic (B-spline)")
      ->check(CLI::IsMember({"nearest", "linear", "cubic"}));
  sub->add_option("--blend", f.blend, "composite (default), mip, minip, average, isosurface")
      ->check(CLI::IsMember({"composite", "mip", "minip", "average", "isosurface"}));
  sub->add_option("--iso", f.iso, "Iso value (data units) for --blend isosurface");
  sub->add_option("--shading", f.shading, "none (default), blinn-phong, cook-torrance")
      ->check(CLI::IsMember({"none", "blinn-phong", "cook-torrance"}));
  sub->add_option("--gradient", f.gradient,
                  "Shading gradient: central (default), precomputed, sobel (smoothed)")
      ->check(CLI::IsMember({"central", "precomputed", "sobel"}));
  sub->add_option("--classify", f.classification,
                  "Classification: post (default), pre, preintegrated")
      ->check(CLI::IsMember({"post", "pre", "preintegrated"}));
  sub->add_option("--preint-size", f.preintegrationSize,
                  "Pre-integration table nodes per axis (256)")
      ->check(CLI::Range(2, 4096));
  sub->add_option("--preint-method", f.preintegrationMethod,
                  "Pre-integration: full (self-attenuation) or no-self-attenuation")
      ->check(CLI::IsMember({"full", "no-self-attenuation"}));
  sub->add_option("--texture-format", f.textureFormat,
                  "Volume texture: auto (R32F on software GL, R16 on a GPU), r16, r32f")
      ->check(CLI::IsMember({"auto", "r16", "r32f"}));
}

}  // namespace volray
