#include "core/scene_patch.hpp"

#include <charconv>
#include <cmath>

#include "core/error.hpp"
#include "core/scene.hpp"
#include "core/settings.hpp"

namespace volray {

namespace {

using Kind = SettingKey::Kind;

std::string canonical(std::string_view name) {
  std::string s(name);
  for (char& c : s)
    if (c == '_' || c == '.') c = '-';
  return s;
}

// The whole text must be a finite number.
double toNumber(std::string_view text, const std::string& origin) {
  double v = 0;
  auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size() || text.empty() || !std::isfinite(v))
    throw Error(origin, "\"" + std::string(text) + "\" is not a number");
  return v;
}

long long toInteger(std::string_view text, const std::string& origin) {
  long long v = 0;
  auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size() || text.empty())
    throw Error(origin, "\"" + std::string(text) + "\" is not an integer");
  return v;
}

std::vector<std::string_view> split(std::string_view text, char separator) {
  std::vector<std::string_view> parts;
  for (std::size_t start = 0;;) {
    std::size_t end = text.find(separator, start);
    parts.push_back(text.substr(start, end == std::string_view::npos ? end : end - start));
    if (end == std::string_view::npos) return parts;
    start = end + 1;
  }
}

}  // namespace

// The flags that add a volume to the scene (CONTRACT §12): ScenePatch::applyTo resolves
// "@labels" and "@overlay" to the scene's entries.
static std::vector<SettingKey> volumeKeys() {
  return {
      {"labels", nullptr, "/volumes/@labels/volume", Kind::text,
       "A label map over the volume (segmentation, atlas): any volume format, integer labels"},
      {"label-table", nullptr, "/volumes/@labels/labels/table", Kind::text,
       "The label map's table: FreeSurfer/Slicer .txt, Slicer .ctbl, ITK-SNAP .txt, MRIcron "
       ".lut (default: a palette)"},
      {"label-visible", nullptr, "/volumes/@labels/labels/visible", Kind::numbers,
       "The labels drawn, V,V,... (default: every label but 0)"},
      {"label-mode", nullptr, "/volumes/@labels/labels/mode", Kind::text,
       enumChoices<LabelMode>() + " (medium: the labels are a medium of their own; tint: they "
                                  "colour the volume's samples)"},
      {"overlay", nullptr, "/volumes/@overlay/volume", Kind::text,
       "A second intensity volume (PET, dose, an fMRI map) in the same world space"},
      {"overlay-tf", nullptr, "/volumes/@overlay/transfer_function", Kind::text,
       "The overlay's transfer function: a preset name or a file"},
  };
}

// A figure's annotations (core/annotations.hpp, CONTRACT §14).
static std::vector<SettingKey> annotationKeys() {
  return {
      {"orientation-marker", nullptr, "/annotations/orientation_marker", Kind::text,
       "An orientation marker turning with the camera: " + enumChoices<MarkerStyle>() +
           " (alone: cube; --orientation-marker=axes)",
       "cube"},
      {"color-bar", nullptr, "/annotations/color_bar", Kind::boolean,
       "The transfer function's colour and opacity over its values, with units"},
      {"units", nullptr, "/annotations/units", Kind::text,
       "The colour bar's units (default: the volume's, HU for a DICOM CT)"},
      {"scale-bar", nullptr, "/annotations/scale_bar", Kind::boolean,
       "A length in mm (perspective: at the focal point, and it says so)"},
      {"scale-bar-length", nullptr, "/annotations/scale_bar_length", Kind::number,
       "The scale bar's length, mm (default: a round length near a quarter of the view)"},
      {"label", nullptr, "/annotations/label", Kind::text,
       "A text label: {name}, {frame} and scene fields such as {camera.azimuth}"},
      {"annotation-placement", nullptr, "/annotations/placement", Kind::text,
       enumChoices<AnnotationPlacement>() +
           " (margin: bands beside the render, never over it; overlay: over its edges)"},
      {"font-size", nullptr, "/annotations/font_size", Kind::integer,
       "Annotation text, pixels (default: the image height / 32)"},
  };
}

// The slice views (core/slice.hpp, CONTRACT §15): the viewer's layout, `volray slice`.
static std::vector<SettingKey> sliceKeys() {
  return {
      {"layout", nullptr, "/slices/layout", Kind::text,
       "The viewer's views: " + enumChoices<ViewLayout>() +
           " (four-up: axial, 3D / coronal, sagittal; conventional: 3D over three slices)"},
      {"convention", nullptr, "/slices/convention", Kind::text,
       enumChoices<SliceConvention>() +
           " (radiological: the patient's left on the image's right, the default)"},
      {"slice-align", nullptr, "/slices/align", Kind::text,
       enumChoices<SliceAlign>() + " (world: the patient frame's planes; volume: the "
                                   "volume's own planes nearest to them)"},
      {"crosshair", nullptr, "/slices/crosshair", Kind::triple,
       "The point the slices pass through, LPS mm (default: the volume's centre)"},
      {"slice-window", nullptr, "/slices/window", Kind::number,
       "The slices' window width, data units (default: 0.5th to 99.5th percentile)"},
      {"slice-level", nullptr, "/slices/level", Kind::number,
       "The slices' window centre, data units"},
      {"slice-tf-colors", nullptr, "/slices/tf_colors", Kind::boolean,
       "The TF's colours over the slices' grey, by its opacity"},
  };
}

// The render, camera and TF settings.
static std::vector<SettingKey> renderKeys() {
  return {
      {"size", nullptr, "/render", Kind::size, "Image size WxH (512x512)"},
      {"step", nullptr, "/render/step", Kind::step,
       "Step length: mm, or voxels with a trailing v (0.5v: half the smallest spacing, the "
       "default)"},
      {"tf", nullptr, "/transfer_function", Kind::text,
       "Transfer function: a preset name or a file (volray/ParaView JSON, Slicer .vp)"},
      {"azimuth", nullptr, "/camera/azimuth", Kind::number,
       "Turn the camera about the view-up, degrees"},
      {"elevation", nullptr, "/camera/elevation", Kind::number,
       "Turn the camera up about its right axis, degrees"},
      {"background", nullptr, "/render/background", Kind::triple,
       "Background colour R,G,B in [0, 1]"},
      {"max-error", nullptr, "/render/max_error", Kind::number,
       "Choose the step and classification for this RMSE against the exact image (RGB in "
       "[0, 1]; 1/255 = 0.0039)"},
      {"crop", nullptr, "/render/crop", Kind::box,
       "Crop box xmin,xmax,ymin,ymax,zmin,zmax (world mm): only the inside is rendered (write "
       "--crop=-50,... when the first is negative)"},
      {"clip-plane", nullptr, "/render/clip_plane", Kind::plane,
       "Clip plane ox,oy,oz,nx,ny,nz (world mm): the side the normal points to is kept"},
      {"termination", nullptr, "/render/termination", Kind::number,
       "Early-termination transmittance in [0, 1) (1e-3; 0 = off)"},
      {"jitter", nullptr, "/render/jitter", Kind::boolean, "Jitter the sampling cuts per pixel"},
      {"idle-delay", nullptr, "/render/interaction/idle_seconds", Kind::number,
       "Viewer: seconds without input before the full-quality frame, in [0, 60] (0.2)"},
      {"interaction-scale", nullptr, "/render/interaction/scale", Kind::number,
       "Interaction frames: share of the width and height, in [0.125, 1] (0.5; the viewer "
       "adapts it to the target time)"},
      {"interaction-step-factor", nullptr, "/render/interaction/step_factor", Kind::number,
       "Interaction frames: the step times this, in [1, 16] (2)"},
      {"skip-empty", nullptr, "/render/skip_empty", Kind::boolean,
       "Skip bricks that cannot change the pixel (true; exact: the image does not change)"},
      {"interpolation", nullptr, "/render/interpolation", Kind::text,
       enumChoices<Interpolation>() + " (linear; cubic = B-spline)"},
      {"blend", nullptr, "/render/blend", Kind::text, enumChoices<Blend>() + " (composite)"},
      {"iso", nullptr, "/render/iso", Kind::number, "Iso value (data units) for blend isosurface"},
      {"model", nullptr, "/render/model", Kind::text,
       "Optical model: " + enumChoices<OpticalModel>() + " (emission-absorption)"},
      {"albedo", nullptr, "/render/scattering/albedo", Kind::number,
       "Single scattering: scattering albedo in [0, 1] (1)"},
      {"phase", nullptr, "/render/scattering/phase/function", Kind::text,
       "Single scattering: phase function " + enumChoices<PhaseFunction>() + " (isotropic)"},
      {"phase-g", nullptr, "/render/scattering/phase/g", Kind::number,
       "Single scattering: the phase function's mean cosine g in (-1, 1) (0)"},
      {"light-direction", nullptr, "/render/scattering/lights/0/direction", Kind::triple,
       "Single scattering: direction X,Y,Z toward a directional light (world; default: the "
       "headlight)"},
      {"light-position", nullptr, "/render/scattering/lights/0/position", Kind::triple,
       "Single scattering: a point light at X,Y,Z (world mm) instead"},
      {"light-intensity", nullptr, "/render/scattering/lights/0/intensity", Kind::number,
       "Single scattering: the light's intensity (4 pi)"},
      {"shadows", nullptr, "/render/scattering/shadows", Kind::text,
       "Single scattering: shadows by " + enumChoices<ShadowMethod>() + " (ray)"},
      {"shadow-step", nullptr, "/render/scattering/shadow_step", Kind::number,
       "Single scattering: shadow-ray step in primary steps (2)"},
      {"light-volume-scale", nullptr, "/render/scattering/light_volume_scale", Kind::number,
       "Single scattering: light-volume texels per voxel per axis in (0, 1] (0.5)"},
      {"shading", nullptr, "/render/shading/model", Kind::text,
       enumChoices<ShadingModel>() + " (none)"},
      {"gradient", nullptr, "/render/gradient", Kind::text,
       "Shading gradient: " + enumChoices<GradientSource>() + " (central)"},
      {"classification", "classify", "/render/classification", Kind::text,
       enumChoices<Classification>() + " (post)"},
      {"preintegration-table-size", "preint-size", "/render/preintegration/table_size",
       Kind::integer, "Pre-integration table nodes per axis (256)"},
      {"preintegration-method", "preint-method", "/render/preintegration/method", Kind::text,
       enumChoices<PreintegrationMethod>() + " (full)"},
      {"texture-format", nullptr, "/render/texture_format", Kind::text,
       enumChoices<TextureFormat>() + " (auto: R16 on a GPU; on software GL R16 for integer data "
                                      "within 65536 steps, else R32F)"},
      {"tf-table-size", nullptr, "/render/tf_table_size", Kind::integer,
       "Texels of the transfer-function table, in [2, 65536] and at most the GL context's "
       "GL_MAX_TEXTURE_SIZE (16384 on llvmpipe) (4096)"},
  };
}

const std::vector<SettingKey>& settingKeys() {
  static const std::vector<SettingKey> keys = [] {
    std::vector<SettingKey> k = renderKeys();
    for (SettingKey& v : volumeKeys()) k.push_back(std::move(v));
    for (SettingKey& v : annotationKeys()) k.push_back(std::move(v));
    for (SettingKey& v : sliceKeys()) k.push_back(std::move(v));
    return k;
  }();
  return keys;
}

const SettingKey* findSettingKey(std::string_view name) {
  std::string n = canonical(name);
  for (const SettingKey& k : settingKeys())
    if (n == k.name || (k.alias && n == k.alias)) return &k;
  return nullptr;
}

std::string settingKeyNames() {
  std::string s;
  for (const SettingKey& k : settingKeys()) s += (s.empty() ? "" : ", ") + std::string(k.name);
  return s;
}

void ScenePatch::set(const SettingKey& key, std::string_view text, const std::string& origin) {
  auto put = [&](const std::string& pointer, Json value) {
    values_.emplace_back(Json::json_pointer(pointer), std::move(value));
    origins_[pointer] = origin;
  };
  switch (key.kind) {
    case Kind::number:
      return put(key.pointer, toNumber(text, origin));
    case Kind::integer:
      return put(key.pointer, toInteger(text, origin));
    case Kind::boolean:
      if (text != "true" && text != "false")
        throw Error(origin, "\"" + std::string(text) + "\" is not true or false");
      return put(key.pointer, text == "true");
    case Kind::text:
      return put(key.pointer, std::string(text));
    case Kind::triple: {
      auto parts = split(text, ',');
      if (parts.size() != 3)
        throw Error(origin, "\"" + std::string(text) + "\" is not three comma-separated numbers");
      Json a = Json::array();
      for (auto p : parts) a.push_back(toNumber(p, origin));
      return put(key.pointer, a);
    }
    case Kind::numbers:
    case Kind::box:
    case Kind::plane: {
      Json a = Json::array();
      for (auto p : split(text, ',')) a.push_back(toNumber(p, origin));
      if (key.kind != Kind::plane) return put(key.pointer, a);
      if (a.size() != 6)
        throw Error(origin, "\"" + std::string(text) + "\" is not six numbers ox,oy,oz,nx,ny,nz");
      return put(key.pointer, Json{{"origin", {a[0], a[1], a[2]}}, {"normal", {a[3], a[4], a[5]}}});
    }
    case Kind::size: {
      std::size_t x = text.find_first_of("xX");
      std::string_view w = text.substr(0, x),
                       h = x == std::string_view::npos ? w : text.substr(x + 1);
      try {
        put(std::string(key.pointer) + "/width", toInteger(w, origin));
        put(std::string(key.pointer) + "/height", toInteger(h, origin));
      } catch (const Error&) {
        throw Error(origin, "\"" + std::string(text) + "\" is not WxH (or N for N x N)");
      }
      return;
    }
    case Kind::step:
      if (!text.empty() && text.back() == 'v') {
        try {
          toNumber(text.substr(0, text.size() - 1), origin);  // syntax only; the scene checks > 0
        } catch (const Error&) {
          throw Error(origin, "\"" + std::string(text) + "\" is not a number");
        }
        return put(key.pointer, std::string(text));
      }
      return put(key.pointer, toNumber(text, origin));
  }
}

void ScenePatch::set(std::string_view assignment, const std::string& origin) {
  std::size_t eq = assignment.find('=');
  const SettingKey* key =
      eq == std::string_view::npos ? nullptr : findSettingKey(assignment.substr(0, eq));
  if (!key)
    throw Error(origin, "\"" + std::string(assignment) + "\" is not KEY=VALUE with KEY one of " +
                            settingKeyNames());
  set(*key, assignment.substr(eq + 1), origin);
}

void ScenePatch::append(const ScenePatch& other) {
  values_.insert(values_.end(), other.values_.begin(), other.values_.end());
  for (const auto& [pointer, origin] : other.origins_) origins_[pointer] = origin;
}

namespace {

// The one-volume form's volume and TF moved into "volumes": [{...}] (the form in which a
// patch may add volumes).
void toVolumesForm(Json& scene) {
  if (!scene.is_object() || scene.contains("volumes")) return;
  Json first = Json::object();
  for (const char* key : {"volume", "transfer_function"})
    if (scene.contains(key)) {
      first[key] = scene[key];
      scene.erase(key);
    }
  scene["volumes"] = Json::array({first});
}

// The entry "@labels" (the first label map after the first volume) or "@overlay" (the first
// intensity volume after it) stands for, appended when the scene has none.
std::size_t entryFor(Json& volumes, std::string_view role) {
  bool labels = role == "@labels";
  for (std::size_t k = 1; k < volumes.size(); ++k)
    if (volumes[k].is_object() && volumes[k].contains("labels") == labels) return k;
  volumes.push_back(labels ? Json{{"labels", Json::object()}} : Json::object());
  return volumes.size() - 1;
}

}  // namespace

void ScenePatch::applyTo(Json& scene) const {
  // Flags that add a volume write "/volumes/@labels/..." and "/volumes/@overlay/...": the
  // scene takes the volumes form and the role becomes its entry's index; a TF flag then
  // sets the first volume's.
  bool addsVolumes = false;
  for (const auto& [pointer, value] : values_)
    addsVolumes |= pointer.to_string().rfind("/volumes/@", 0) == 0;
  if (addsVolumes) toVolumesForm(scene);
  bool volumesForm = scene.is_object() && scene.contains("volumes") && scene["volumes"].is_array();
  applied_ = origins_;
  std::vector<std::pair<std::size_t, std::string>> added;  // entry, the role's first flag
  for (const auto& [given, value] : values_) {
    std::string pointer = given.to_string();
    const std::string& origin = origins_.at(pointer);
    if (volumesForm && pointer == "/transfer_function") pointer = "/volumes/0/transfer_function";
    if (volumesForm && pointer.rfind("/volumes/@", 0) == 0) {
      std::size_t slash = pointer.find('/', 9);
      std::size_t entry = entryFor(scene["volumes"], pointer.substr(9, slash - 9));
      pointer = "/volumes/" + std::to_string(entry) + pointer.substr(slash);
      added.emplace_back(entry, origin);
    }
    applied_[pointer] = origin;
    try {
      scene[Json::json_pointer(pointer)] = value;
    } catch (const Json::exception&) {
      // A parent the file holds as something other than an object: left as it is, for
      // Scene::parse to report with its path.
    }
  }
  for (const auto& [entry, origin] : added) {
    const Json& v = scene["volumes"][entry];
    if (v.is_object() && !v.contains("volume"))
      throw Error(origin, v.contains("labels") ? "needs --labels FILE (the label map)"
                                               : "needs --overlay FILE (the second volume)");
  }
}

}  // namespace volray
