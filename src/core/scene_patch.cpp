#include "core/scene_patch.hpp"

#include <charconv>
#include <cmath>

#include "core/error.hpp"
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

const std::vector<SettingKey>& settingKeys() {
  static const std::vector<SettingKey> keys = {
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
      {"crop", nullptr, "/render/crop", Kind::numbers,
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
    case Kind::plane: {
      Json a = Json::array();
      for (auto p : split(text, ',')) a.push_back(toNumber(p, origin));
      if (key.kind == Kind::numbers) return put(key.pointer, a);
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

void ScenePatch::applyTo(Json& scene) const {
  for (const auto& [pointer, value] : values_) {
    try {
      scene[pointer] = value;
    } catch (const Json::exception&) {
      // A parent the file holds as something other than an object: left as it is, for
      // Scene::parse to report with its path.
    }
  }
}

}  // namespace volray
