#include "core/batch.hpp"

#include <cctype>
#include <filesystem>
#include <set>

#include "core/error.hpp"
#include "core/scene.hpp"

namespace fs = std::filesystem;

namespace volray {

namespace {

constexpr int kMaxFrames = 100000;

struct Views {
  int orbitFrames = 0;  // 0: no orbit
  std::optional<double> orbitElevation;
  std::vector<Json> cameras;  // "views"
};

std::string absolute(const std::string& path, const std::string& base) {
  fs::path p(path);
  if (p.is_relative() && !base.empty()) p = fs::path(base) / p;
  return fs::absolute(p).lexically_normal().string();
}

// "ct.nii.gz" -> "ct", "brain.vti" -> "brain": the extension, and one more under ".gz"
// (core cannot see io's format table; this rule needs none).
std::string volumeStem(const std::string& path) {
  fs::path name = fs::path(path).filename();
  if (name.extension() == ".gz") name = name.stem();
  return name.stem().string();
}

// Volume paths absolute, so that each view's scene (also written beside its image) reads
// the same files from anywhere; in the volumes form (CONTRACT §12) each entry's volume and
// label table likewise. A job's volume replaces the (first) volume.
void setVolumePaths(Json& scene, const std::string& baseDir,
                    const std::optional<std::string>& volume) {
  if (scene.contains("volume") && scene["volume"].is_string())
    scene["volume"] = absolute(scene["volume"], baseDir);
  bool volumesForm = scene.contains("volumes") && scene["volumes"].is_array() &&
                     !scene["volumes"].empty() && scene["volumes"][0].is_object();
  if (volumesForm) {
    for (Json& entry : scene["volumes"]) {
      if (!entry.is_object()) continue;
      if (entry.contains("volume") && entry["volume"].is_string())
        entry["volume"] = absolute(entry["volume"], baseDir);
      if (entry.contains("labels") && entry["labels"].is_object() &&
          entry["labels"].contains("table") && entry["labels"]["table"].is_string())
        entry["labels"]["table"] = absolute(entry["labels"]["table"], baseDir);
    }
    if (volume) scene["volumes"][0]["volume"] = *volume;
  } else if (volume) {
    scene["volume"] = *volume;
  }
}

void planJob(BatchPlan& plan, BatchJob job, const std::string& scenePath,
             const std::optional<std::string>& volume, const Json* overrides,
             const std::string& overridesWhere, const Views& views, const std::string& pattern,
             const std::string& outputBase, const ScenePatch& flags) {
  job.sceneFile = scenePath;
  Json scene;
  try {
    scene = Scene::readJson(scenePath);
    if (!scene.is_object()) throw Error(scenePath, "a scene file holds a JSON object");
  } catch (const Error& e) {
    job.error = e.what();
    plan.jobs.push_back(job);
    return;
  }
  job.baseDir = fs::path(scenePath).parent_path().string();
  setVolumePaths(scene, job.baseDir, volume);
  if (overrides) {
    Json leaves = overrides->flatten();  // {"/render/step": -2, ...}
    for (const auto& [pointer, value] : leaves.items())
      job.origins[pointer] = overridesWhere + pointer;
    scene.merge_patch(*overrides);
  }
  flags.applyTo(scene);
  for (const auto& [pointer, who] : flags.origins()) job.origins[pointer] = who;
  if (job.name.empty()) {
    const Json* v = scene.contains("volume") ? &scene["volume"]
                    : scene.contains("volumes") && scene["volumes"].is_array() &&
                            !scene["volumes"].empty() && scene["volumes"][0].is_object() &&
                            scene["volumes"][0].contains("volume")
                        ? &scene["volumes"][0]["volume"]
                        : nullptr;
    job.name = v && v->is_string() ? volumeStem(v->get<std::string>()) : "scene";
  }
  std::size_t index = plan.jobs.size();
  plan.jobs.push_back(job);

  std::vector<Json> cameras;
  Json base = scene.contains("camera") ? scene["camera"] : Json::object();
  if (views.orbitFrames > 0) {
    double azimuth = base.is_object() && base.contains("azimuth") && base["azimuth"].is_number()
                         ? base["azimuth"].get<double>()
                         : 0.0;
    for (int k = 0; k < views.orbitFrames; ++k) {
      Json camera = base.is_object() ? base : Json::object();
      camera["azimuth"] = azimuth + 360.0 * k / views.orbitFrames;
      if (views.orbitElevation) camera["elevation"] = *views.orbitElevation;
      cameras.push_back(camera);
    }
  } else if (!views.cameras.empty()) {
    cameras = views.cameras;
  } else {
    cameras.push_back(base);
  }
  for (std::size_t k = 0; k < cameras.size(); ++k) {
    BatchView v;
    v.job = index;
    v.frame = int(k);
    v.scene = scene;
    v.scene["camera"] = cameras[k];
    v.output = absolute(expandOutputPattern(pattern, job.name, int(k), job.source + ": /output"),
                        outputBase);
    plan.views.push_back(std::move(v));
  }
}

// Two views writing one file would overwrite each other: refuse the plan.
void checkDistinctOutputs(const BatchPlan& plan) {
  std::set<std::string> seen;
  for (const BatchView& v : plan.views)
    if (!seen.insert(v.output).second)
      throw Error(plan.jobs[v.job].source + ": /output",
                  "two views write " + v.output + " (put {frame} and {name} in the pattern)");
}

}  // namespace

std::string expandOutputPattern(const std::string& pattern, const std::string& name, int frame,
                                const std::string& where) {
  std::string out;
  for (std::size_t i = 0; i < pattern.size(); ++i) {
    if (pattern[i] != '{') {
      out += pattern[i];
      continue;
    }
    std::size_t close = pattern.find('}', i);
    if (close == std::string::npos) throw Error(where, "an unclosed { in \"" + pattern + "\"");
    std::string field = pattern.substr(i + 1, close - i - 1);
    if (field == "name") {
      out += name;
    } else if (field == "frame") {
      out += std::to_string(frame);
    } else if (field.size() == 8 && field.rfind("frame:0", 0) == 0 && std::isdigit(field[7]) &&
               field[7] != '0') {
      std::string digits = std::to_string(frame);
      int width = field[7] - '0';
      if (int(digits.size()) < width) digits.insert(0, std::size_t(width) - digits.size(), '0');
      out += digits;
    } else {
      throw Error(where, "{" + field + "} is not one of {name}, {frame}, {frame:0N} (N in 1..9)");
    }
    i = close;
  }
  return out;
}

BatchPlan readBatchManifest(const std::string& path, const ScenePatch& flags) {
  Json manifest = Scene::readJson(path);
  std::string dir = fs::path(path).parent_path().string();
  JsonFields root(manifest, path, "");
  const Json* jobs = root.take("jobs");
  if (!jobs) root.fail("jobs", "is required");
  if (!jobs->is_array() || jobs->empty()) root.fail("jobs", "expected a non-empty array of jobs");
  root.finish();
  BatchPlan plan;
  for (std::size_t n = 0; n < jobs->size(); ++n) {
    std::string pointer = "/jobs/" + std::to_string(n);
    JsonFields f((*jobs)[n], path, pointer);
    BatchJob job;
    job.source = path + ": " + pointer;
    job.name = f.string("name").value_or("");
    auto scene = f.string("scene");
    if (!scene) f.fail("scene", "is required");
    auto volume = f.string("volume");
    const Json* overrides = f.take("overrides");
    if (overrides && !overrides->is_object())
      f.fail("overrides", "expected an object of scene fields, found " + typeName(*overrides));
    Views views;
    if (auto orbit = f.object("orbit")) {
      auto frames = orbit->integer("frames");
      if (!frames) orbit->fail("frames", "is required");
      if (*frames < 1 || *frames > kMaxFrames)
        orbit->fail("frames", "must be in [1, " + std::to_string(kMaxFrames) + "]");
      views.orbitFrames = *frames;
      views.orbitElevation = orbit->number("elevation");
      orbit->finish();
    }
    if (const Json* cameras = f.take("views")) {
      if (views.orbitFrames) f.fail("views", "give either orbit or views, not both");
      if (!cameras->is_array() || cameras->empty() || cameras->size() > kMaxFrames)
        f.fail("views", "expected a non-empty array of camera objects");
      for (std::size_t k = 0; k < cameras->size(); ++k) {
        if (!(*cameras)[k].is_object())
          throw Error(path + ": " + pointer + "/views/" + std::to_string(k),
                      "expected a camera object, found " + typeName((*cameras)[k]));
        views.cameras.push_back((*cameras)[k]);
      }
    }
    auto output = f.string("output");
    if (!output) f.fail("output", "is required");
    f.finish();
    planJob(plan, job, absolute(*scene, dir),
            volume ? std::optional(absolute(*volume, dir)) : std::nullopt, overrides,
            path + ": " + pointer + "/overrides", views, *output, dir, flags);
  }
  checkDistinctOutputs(plan);
  return plan;
}

BatchPlan planOrbitBatch(const std::string& scenePath, const std::vector<std::string>& volumes,
                         int frames, const std::string& pattern, const ScenePatch& flags) {
  if (frames < 0 || frames > kMaxFrames)
    throw Error("--orbit", "must be in [0, " + std::to_string(kMaxFrames) + "]");
  if (volumes.empty()) throw Error("batch", "give a manifest, or --scene with volumes");
  BatchPlan plan;
  Views views;
  views.orbitFrames = frames;
  for (const std::string& volume : volumes) {
    BatchJob job;
    job.source = volume;
    planJob(plan, job, scenePath, absolute(volume, ""), nullptr, "", views, pattern, "", flags);
  }
  checkDistinctOutputs(plan);
  return plan;
}

std::vector<std::size_t> shardOf(std::size_t views, int index, int count) {
  if (count < 1 || index < 1 || index > count)
    throw Error("--shard", std::to_string(index) + "/" + std::to_string(count) +
                               " is not I/N with 1 <= I <= N");
  std::vector<std::size_t> out;
  for (std::size_t k = std::size_t(index - 1); k < views; k += std::size_t(count)) out.push_back(k);
  return out;
}

}  // namespace volray
