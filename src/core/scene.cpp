#include "core/scene.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/file_write.hpp"
#include "core/scene_volumes.hpp"

namespace volray {

namespace {

// A number (mm) or a string "0.5v" (voxels of the smallest spacing), positive.
std::optional<StepLength> stepField(JsonFields& f, const char* key) {
  const Json* j = f.take(key);
  if (!j) return std::nullopt;
  std::optional<StepLength> step;
  if (j->is_number() && std::isfinite(j->get<double>())) {
    step = StepLength(j->get<double>());
  } else if (j->is_string()) {
    const std::string& s = j->get_ref<const std::string&>();
    double v = 0;
    auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec == std::errc() && end + 1 == s.data() + s.size() && *end == 'v' && std::isfinite(v))
      step = StepLength(v, true);
  }
  if (!step) f.fail(key, "expected a length in mm (0.25) or in voxels (\"0.5v\")");
  if (!(step->value > 0)) f.fail(key, "must be positive");
  return step;
}

// A number field in [lo, hi] (`range` as the error states it) into `out`, when present.
void numberWithin(JsonFields& f, const char* key, double lo, double hi, const char* range,
                  double& out) {
  if (auto x = f.number(key)) {
    if (!(*x >= lo && *x <= hi)) f.fail(key, std::string("must be in ") + range);
    out = *x;
  }
}

void parseCamera(JsonFields f, CameraSpec& c) {
  c.position = f.vec3("position");
  c.focalPoint = f.vec3("focal_point");
  c.viewUp = f.vec3("view_up");
  c.viewAngle = f.number("view_angle");
  c.parallelScale = f.number("parallel_scale");
  c.azimuth = f.number("azimuth").value_or(0);
  c.elevation = f.number("elevation").value_or(0);
  if (c.viewAngle && c.parallelScale)
    f.fail("parallel_scale",
           "give either view_angle (perspective) or parallel_scale (orthographic)");
  if (c.viewAngle && !(*c.viewAngle > 0 && *c.viewAngle < 180))
    f.fail("view_angle", "must be in (0, 180) degrees");
  if (c.parallelScale && !(*c.parallelScale > 0)) f.fail("parallel_scale", "must be positive");
  if (c.viewUp && glm::length(*c.viewUp) == 0) f.fail("view_up", "must not be zero");
  f.finish();
}

void parseShading(JsonFields f, Shading& s) {
  if (auto m = f.enumeration<ShadingModel>("model")) s.model = *m;
  // The coefficients of CONTRACT §3 in VTK's ranges (vtkVolumeProperty clamps ka, kd, ks
  // to [0, 1] and the specular power to [0, 128]): a negative one would make negative
  // light, a negative power radiance without bound.
  numberWithin(f, "ambient", 0, 1, "[0, 1]", s.ambient);
  numberWithin(f, "diffuse", 0, 1, "[0, 1]", s.diffuse);
  numberWithin(f, "specular", 0, 1, "[0, 1]", s.specular);
  numberWithin(f, "shininess", 0, 128, "[0, 128] (VTK's specular power)", s.shininess);
  if (auto v = f.number("roughness")) {
    if (!(*v > 0 && *v <= 1)) f.fail("roughness", "must be in (0, 1]");
    s.roughness = *v;
  }
  if (auto v = f.number("fresnel_f0")) {
    if (*v < 0 || *v > 1) f.fail("fresnel_f0", "must be in [0, 1]");
    s.fresnelF0 = *v;
  }
  if (auto d = f.vec3("light_direction")) {
    if (glm::length(*d) == 0) f.fail("light_direction", "must not be zero");
    s.lightDirection = glm::normalize(*d);
  }
  if (auto c = f.vec3("light_color")) {
    if (glm::any(glm::lessThan(*c, glm::dvec3(0))) || glm::any(glm::greaterThan(*c, glm::dvec3(1))))
      f.fail("light_color", "each component must be in [0, 1]");
    s.lightColor = *c;
  }
  f.finish();
}

// render.crop and render.clip_plane (CONTRACT §1).
void parseCropping(JsonFields& f, RenderSettings& r) {
  if (auto c = f.numbers("crop", 6)) {
    const auto& n = *c;
    if (!(n[0] < n[1] && n[2] < n[3] && n[4] < n[5]))
      f.fail("crop", "must be [xmin, xmax, ymin, ymax, zmin, zmax] (world mm) with each min < max");
    r.crop = CropBox{{n[0], n[2], n[4]}, {n[1], n[3], n[5]}};
  }
  if (auto p = f.object("clip_plane")) {
    auto origin = p->vec3("origin");
    auto normal = p->vec3("normal");
    if (!origin) p->fail("origin", "is required (a point on the plane, world mm)");
    if (!normal) p->fail("normal", "is required (it points to the side that is kept)");
    if (!(glm::length(*normal) > 0)) p->fail("normal", "must not be zero");
    r.clipPlane = ClipPlane{*origin, glm::normalize(*normal)};
    p->finish();
  }
}

void parsePreintegration(JsonFields f, RenderSettings& r) {
  if (auto n = f.integer("table_size")) {
    if (*n < 2 || *n > 4096) f.fail("table_size", "must be in [2, 4096]");
    r.preintegrationTableSize = *n;
  }
  if (auto m = f.enumeration<PreintegrationMethod>("method")) r.preintegrationMethod = *m;
  f.finish();
}

void parseInteraction(JsonFields f, InteractionSettings& i) {
  numberWithin(f, "scale", 0.125, 1, "[0.125, 1]", i.scale);
  numberWithin(f, "step_factor", 1, 16, "[1, 16]", i.stepFactor);
  numberWithin(f, "target_ms", 0, 10000, "[0, 10000] (0: the scale stays)", i.targetMs);
  numberWithin(f, "idle_seconds", 0, 60, "[0, 60]", i.idleSeconds);
  f.finish();
}

void parseRender(JsonFields f, RenderSettings& r) {
  auto positive = [&](const char* key, auto value) {
    if (value && !(*value > 0)) f.fail(key, "must be positive");
    return value;
  };
  if (auto w = positive("width", f.integer("width"))) r.width = *w;
  if (auto h = positive("height", f.integer("height"))) r.height = *h;
  r.step = stepField(f, "step");
  if (auto c = f.enumeration<Classification>("classification")) r.classification = *c;
  if (auto i = f.enumeration<Interpolation>("interpolation")) r.interpolation = *i;
  if (auto b = f.enumeration<Blend>("blend")) r.blend = *b;
  if (auto m = f.enumeration<OpticalModel>("model")) r.model = *m;
  if (auto s = f.object("scattering")) parseScattering(*s, r.scattering);
  r.iso = f.number("iso");
  if (r.blend == Blend::isosurface && !r.iso) f.fail("iso", "is required with blend isosurface");
  if (auto t = f.number("termination")) {
    if (*t < 0 || *t >= 1) f.fail("termination", "must be in [0, 1)");
    r.termination = *t;
  }
  if (auto bg = f.vec3("background")) {
    if (glm::any(glm::lessThan(*bg, glm::dvec3(0))) ||
        glm::any(glm::greaterThan(*bg, glm::dvec3(1))))
      f.fail("background", "each component must be in [0, 1]");
    r.background = *bg;
  }
  if (auto s = f.object("shading")) parseShading(*s, r.shading);
  if (auto g = f.enumeration<GradientSource>("gradient")) r.gradient = *g;
  if (auto g = f.numbers("gradient_opacity", 2)) {
    if (!((*g)[1] > (*g)[0]) || (*g)[0] < 0)
      f.fail("gradient_opacity", "must be [low, high] with 0 <= low < high");
    r.gradientOpacity = glm::dvec2((*g)[0], (*g)[1]);
  }
  if (auto e = f.number("max_error")) {
    if (!(*e > 0 && *e < 1)) f.fail("max_error", "must be in (0, 1) (RGB RMSE; 1/255 = 0.0039)");
    r.maxError = *e;
  }
  parseCropping(f, r);
  if (auto j = f.boolean("jitter")) r.jitter = *j;
  if (auto j = f.boolean("skip_empty")) r.skipEmpty = *j;
  if (auto t = f.enumeration<TextureFormat>("texture_format")) r.textureFormat = *t;
  if (auto n = f.integer("tf_table_size")) {
    if (*n < 2 || *n > 65536) f.fail("tf_table_size", "must be in [2, 65536]");
    r.tfTableSize = *n;
  }
  if (auto p = f.object("preintegration")) parsePreintegration(*p, r);
  if (auto p = f.object("interaction")) parseInteraction(*p, r.interaction);
  f.finish();
}

}  // namespace

Scene Scene::parse(const Json& json, const std::string& source, const std::string& baseDir,
                   const FieldOrigins* origins) {
  Scene scene;
  JsonFields f(json, source, "", origins);
  if (json.is_object() && json.contains("volumes")) {
    for (const char* key : {"volume", "transfer_function"})
      if (json.contains(key))
        f.fail(key,
               "give either \"volume\" (one volume) or \"volumes\" (several), not both: "
               "the first entry of \"volumes\" holds its volume and transfer function");
    parseVolumes(f, scene, baseDir);
  } else {
    scene.volume = volumePath(f, baseDir);
    parseTransferFunction(f, scene.transferFunctionName, scene.transferFunction,
                          scene.transferFunctionNormalized);
  }
  if (auto c = f.object("camera")) parseCamera(*c, scene.camera);
  // What a --max-error render achieved (batch writes it beside the image): not a setting.
  if (const Json* a = f.take("accuracy"); a && !a->is_object())
    f.fail("accuracy", "expected an object (what a --max-error render achieved)");
  if (auto r = f.object("render")) {
    scene.shadingGiven = json["render"].contains("shading");
    parseRender(*r, scene.render);
  }
  if (auto s = f.object("slices")) scene.slices = parseSliceViews(*s);
  // Last: a label's fields are checked against the scene read so far.
  if (auto a = f.object("annotations"))
    scene.annotations = parseAnnotations(*a, scene.labelFields());
  f.finish();
  return scene;
}

Json Scene::readJson(const std::string& path) {
  requireRegularFile(path, "a scene");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path, "cannot open the scene file");
  std::stringstream text;
  text << in.rdbuf();
  if (in.bad()) throw Error(path, "could not read the scene file");
  return parseJson(text.str(), path);
}

Scene Scene::load(const std::string& path, const ScenePatch& patch) {
  Json j = readJson(path);
  patch.applyTo(j);
  return parse(j, path, std::filesystem::path(path).parent_path().string(), &patch.origins());
}

Json renderSettingsJson(const RenderSettings& r) {
  Json rj = {
      {"width", r.width},
      {"height", r.height},
      {"classification", toString(r.classification)},
      {"interpolation", toString(r.interpolation)},
      {"blend", toString(r.blend)},
      {"model", toString(r.model)},
      {"termination", r.termination},
      {"background", vec3Json(r.background)},
      {"jitter", r.jitter},
      {"skip_empty", r.skipEmpty},
      {"texture_format", toString(r.textureFormat)},
      {"tf_table_size", r.tfTableSize},
      {"preintegration",
       {{"table_size", r.preintegrationTableSize}, {"method", toString(r.preintegrationMethod)}}},
      {"shading",
       {{"model", toString(r.shading.model)},
        {"ambient", r.shading.ambient},
        {"diffuse", r.shading.diffuse},
        {"specular", r.shading.specular},
        {"shininess", r.shading.shininess},
        {"roughness", r.shading.roughness},
        {"fresnel_f0", r.shading.fresnelF0},
        {"light_color", vec3Json(r.shading.lightColor)}}},
      {"gradient", toString(r.gradient)}};
  if (r.shading.lightDirection)
    rj["shading"]["light_direction"] = vec3Json(*r.shading.lightDirection);
  if (r.model == OpticalModel::singleScattering || !(r.scattering == Scattering{}))
    rj["scattering"] = scatteringJson(r.scattering);
  if (r.gradientOpacity) rj["gradient_opacity"] = {r.gradientOpacity->x, r.gradientOpacity->y};
  if (!(r.interaction == InteractionSettings{}))
    rj["interaction"] = {{"scale", r.interaction.scale},
                         {"step_factor", r.interaction.stepFactor},
                         {"target_ms", r.interaction.targetMs},
                         {"idle_seconds", r.interaction.idleSeconds}};
  if (r.maxError) rj["max_error"] = *r.maxError;
  if (r.crop)
    rj["crop"] = {r.crop->lo.x, r.crop->hi.x, r.crop->lo.y,
                  r.crop->hi.y, r.crop->lo.z, r.crop->hi.z};
  if (r.clipPlane)
    rj["clip_plane"] = {{"origin", vec3Json(r.clipPlane->origin)},
                        {"normal", vec3Json(r.clipPlane->normal)}};
  if (r.step) {
    if (r.step->voxels) {
      std::ostringstream v;
      v.precision(17);
      v << r.step->value << "v";
      rj["step"] = v.str();
    } else {
      rj["step"] = r.step->value;
    }
  }
  if (r.iso) rj["iso"] = *r.iso;
  return rj;
}

Json Scene::toJson() const {
  Json j = sceneVolumesJson(*this);
  j["camera"] = cameraSpecJson(camera);
  j["render"] = renderSettingsJson(render);
  if (annotations != Annotations{}) j["annotations"] = annotationsJson(annotations);
  if (slices != SliceViews{}) j["slices"] = sliceViewsJson(slices);
  return j;
}

Json Scene::labelFields() const {
  Json j = toJson();
  j["camera"]["azimuth"] = camera.azimuth;
  j["camera"]["elevation"] = camera.elevation;
  return j;
}

Json cameraSpecJson(const CameraSpec& spec) {
  Json cam = Json::object();
  if (spec.position) cam["position"] = vec3Json(*spec.position);
  if (spec.focalPoint) cam["focal_point"] = vec3Json(*spec.focalPoint);
  if (spec.viewUp) cam["view_up"] = vec3Json(*spec.viewUp);
  if (spec.viewAngle) cam["view_angle"] = *spec.viewAngle;
  if (spec.parallelScale) cam["parallel_scale"] = *spec.parallelScale;
  if (spec.azimuth != 0) cam["azimuth"] = spec.azimuth;
  if (spec.elevation != 0) cam["elevation"] = spec.elevation;
  return cam;
}

CameraSpec specOf(const Camera& camera) {
  CameraSpec s;
  s.position = camera.position;
  s.focalPoint = camera.focalPoint;
  s.viewUp = camera.viewUp;
  if (camera.parallel)
    s.parallelScale = camera.parallelScale;
  else
    s.viewAngle = camera.viewAngle;
  return s;
}

TransferFunction Scene::resolveTransferFunction(double minValue, double maxValue,
                                                std::optional<Shading>* technique) const {
  if (technique) technique->reset();
  if (transferFunction)
    return transferFunctionNormalized ? transferFunction->rescaled(minValue, maxValue)
                                      : *transferFunction;
  return loadTransferFunction(transferFunctionName.value_or(defaultPresetFor(minValue, maxValue)),
                              minValue, maxValue, technique);
}

RenderSettings Scene::renderWith(const std::optional<Shading>& technique) const {
  RenderSettings r = render;
  if (technique && !shadingGiven) r.shading = *technique;
  return r;
}

Camera CameraSpec::resolve(const Box& box) const {
  Camera c = Camera::lookingAt(box, viewAngle.value_or(30.0));
  if (parallelScale) {
    c.parallel = true;
    c.parallelScale = *parallelScale;
  }
  if (focalPoint) c.focalPoint = *focalPoint;
  if (position) {
    c.position = *position;
  } else if (focalPoint) {  // keep the default distance and direction about the new focus
    c.position = *focalPoint + (c.position - box.centre());
  }
  if (viewUp) c.viewUp = glm::normalize(*viewUp);
  if (glm::length(glm::cross(c.focalPoint - c.position, c.viewUp)) <=
      1e-12 * glm::length(c.focalPoint - c.position))
    throw Error("camera",
                "position equals the focal point, or view_up is parallel to the view direction");
  c.azimuth(azimuth);
  c.elevation(elevation);
  c.orthogonalizeViewUp();
  return c;
}

}  // namespace volray
