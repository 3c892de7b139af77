#include "core/batch.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <set>

#include "core/error.hpp"
#include "core/paths.hpp"
#include "core/placeholders.hpp"
#include "core/scene.hpp"

namespace fs = std::filesystem;

namespace volray {

namespace {

constexpr int kMaxFrames = 100000;

struct Views {
  Orbit orbit;                       // frames 0: no orbit
  std::string orbitWhere;            // who gave it, for errors
  std::vector<Json> cameras;         // "views"
  std::optional<BatchSlice> slices;  // "slices": count views, index unset
};

// A movie job's fps and quality: the command line's over the manifest's over the defaults.
Movie movieOf(const std::string& path, const MovieSettings& own, const MovieSettings& flags) {
  Movie m;
  m.path = path;
  m.framesDir = path + ".frames";
  m.fps = flags.fps.value_or(own.fps.value_or(30));
  m.quality = flags.quality.value_or(own.quality.value_or(MovieQuality::high));
  return m;
}

std::string absolute(const std::string& path, const std::string& base) {
  fs::path p(path);
  if (p.is_relative() && !base.empty()) p = fs::path(base) / p;
  return fs::absolute(p).lexically_normal().string();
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
             const std::string& outputBase, const ScenePatch& flags,
             const MovieSettings& movieSettings, const MovieSettings& movieFlags) {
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
  Json base =
      scene.contains("camera") && scene["camera"].is_object() ? scene["camera"] : Json::object();
  if (views.slices) {
    cameras.assign(std::size_t(views.slices->count), base);
  } else if (views.orbit.frames > 0) {
    for (int k = 0; k < views.orbit.frames; ++k)
      cameras.push_back(views.orbit.camera(base, k, views.orbitWhere));
  } else if (!views.cameras.empty()) {
    cameras = views.cameras;
  } else {
    cameras.push_back(base);
  }
  // A movie's frames: numbered PNGs in its frames folder, in view order.
  std::optional<Movie> movie;
  if (isMovieOutput(pattern)) {
    if (pattern.find("{frame") != std::string::npos)
      throw Error(job.source + ": /output",
                  "a movie holds every frame of its job: no {frame} in \"" + pattern + "\"");
    movie = movieOf(
        absolute(expandOutputPattern(pattern, job.name, 0, job.source + ": /output"), outputBase),
        movieSettings, movieFlags);
  }
  plan.jobs[index].movie = movie;
  for (std::size_t k = 0; k < cameras.size(); ++k) {
    BatchView v;
    v.job = index;
    v.frame = int(k);
    v.scene = scene;
    v.scene["camera"] = cameras[k];
    if (views.slices) v.slice = *views.slices, v.slice->index = int(k);
    if (movie) {
      char name[32];
      std::snprintf(name, sizeof name, "/%06zu.png", k);
      v.output = movie->framesDir + name;
    } else {
      v.output = absolute(expandOutputPattern(pattern, job.name, int(k), job.source + ": /output"),
                          outputBase);
    }
    plan.jobs[index].views.push_back(plan.views.size());
    plan.views.push_back(std::move(v));
  }
}

void checkOrbitAngle(double angle, const std::string& where) {
  if (!std::isfinite(angle) || angle <= 0 || angle > 180)
    throw Error(where, "must be in (0, 180] degrees");
}

BatchSlice readSlices(JsonFields f) {
  BatchSlice s;
  s.plane = f.enumeration<SlicePlane>("plane").value_or(SlicePlane::axial);
  s.count = f.integer("count").value_or(1);
  if (s.count < 1 || s.count > kMaxFrames)
    f.fail("count", "must be in [1, " + std::to_string(kMaxFrames) + "]");
  if (auto size = f.numbers("size", 2)) {
    for (double n : *size)
      if (!(n >= 2 && n <= 8192 && n == std::floor(n)))
        f.fail("size", "expected [W, H], whole numbers of pixels in [2, 8192]");
    s.size = {int((*size)[0]), int((*size)[1])};
  }
  s.annotate = f.boolean("annotate").value_or(true);
  f.finish();
  return s;
}

Orbit readOrbit(JsonFields& f) {
  Orbit orbit;
  orbit.frames = f.integer("frames").value_or(Orbit::kDefaultFrames);
  if (orbit.frames < 1 || orbit.frames > kMaxFrames)
    f.fail("frames", "must be in [1, " + std::to_string(kMaxFrames) + "]");
  orbit.kind = f.enumeration<OrbitKind>("kind").value_or(OrbitKind::turn);
  if (auto angle = f.number("angle")) {
    if (orbit.kind == OrbitKind::turn) f.fail("angle", "is for the rock and elevation orbits");
    checkOrbitAngle(*angle, f.source() + ": " + f.pathOf("angle"));
    orbit.angle = *angle;
  }
  orbit.elevation = f.number("elevation");
  f.finish();
  return orbit;
}

// Two views writing one file would overwrite each other: refuse the plan.
void checkDistinctOutputs(const BatchPlan& plan) {
  std::set<std::string> seen, movies;
  for (const BatchJob& job : plan.jobs)
    if (job.movie && !movies.insert(job.movie->path).second)
      throw Error(job.source + ": /output",
                  "two jobs write the movie " + job.movie->path + " (put {name} in the pattern)");
  for (const BatchView& v : plan.views)
    if (!seen.insert(v.output).second)
      throw Error(plan.jobs[v.job].source + ": /output",
                  "two views write " + v.output + " (put {frame} and {name} in the pattern)");
}

}  // namespace

std::string expandOutputPattern(const std::string& pattern, const std::string& name, int frame,
                                const std::string& where) {
  return expandPlaceholders(pattern, where, "one of {name}, {frame}, {frame:0N} (N in 1..9)",
                            [&](const std::string& field) -> std::optional<std::string> {
                              if (field == "name") return name;
                              if (field == "frame") return std::to_string(frame);
                              if (field.size() == 8 && field.rfind("frame:0", 0) == 0 &&
                                  std::isdigit(field[7]) && field[7] != '0') {
                                std::string digits = std::to_string(frame);
                                int width = field[7] - '0';
                                if (int(digits.size()) < width)
                                  digits.insert(0, std::size_t(width) - digits.size(), '0');
                                return digits;
                              }
                              return std::nullopt;
                            });
}

BatchPlan readBatchManifest(const std::string& path, const ScenePatch& flags,
                            const MovieSettings& movieFlags) {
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
    if (auto orbit = f.object("orbit")) views.orbit = readOrbit(*orbit);
    views.orbitWhere = path + ": " + pointer + "/orbit";
    MovieSettings movie;
    movie.fps = f.integer("fps");
    if (movie.fps) checkFps(*movie.fps, f.source() + ": " + f.pathOf("fps"));
    movie.quality = f.enumeration<MovieQuality>("quality");
    if (auto slices = f.object("slices")) {
      if (views.orbit.frames) f.fail("slices", "give one of orbit, views and slices");
      views.slices = readSlices(*slices);
    }
    if (const Json* cameras = f.take("views")) {
      if (views.orbit.frames || views.slices)
        f.fail("views", "give one of orbit, views and slices");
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
    if ((movie.fps || movie.quality) && !isMovieOutput(*output))
      f.fail(movie.fps ? "fps" : "quality", "is for movies (an output ending .mp4, .webm or .gif)");
    f.finish();
    planJob(plan, job, absolute(*scene, dir),
            volume ? std::optional(absolute(*volume, dir)) : std::nullopt, overrides,
            path + ": " + pointer + "/overrides", views, *output, dir, flags, movie, movieFlags);
  }
  checkDistinctOutputs(plan);
  return plan;
}

BatchPlan planOrbitBatch(const std::string& scenePath, const std::vector<std::string>& volumes,
                         const Orbit& orbit, const std::string& pattern, const ScenePatch& flags,
                         const MovieSettings& movieFlags) {
  if (orbit.frames < 0 || orbit.frames > kMaxFrames)
    throw Error("--orbit", "must be in [0, " + std::to_string(kMaxFrames) + "]");
  checkOrbitAngle(orbit.angle, "--orbit-angle");
  if (volumes.empty()) throw Error("batch", "give a manifest, or --scene with volumes");
  if ((movieFlags.fps || movieFlags.quality) && !isMovieOutput(pattern))
    throw Error(movieFlags.fps ? "--fps" : "--quality",
                "is for movies (an output ending .mp4, .webm or .gif)");
  BatchPlan plan;
  Views views;
  views.orbit = orbit;
  views.orbitWhere = "--orbit-kind elevation";
  for (const std::string& volume : volumes) {
    BatchJob job;
    job.source = volume;
    planJob(plan, job, scenePath, absolute(volume, ""), nullptr, "", views, pattern, "", flags, {},
            movieFlags);
  }
  checkDistinctOutputs(plan);
  return plan;
}

bool isMovieOutput(const std::string& path) {
  std::string ext = lowerExtension(path);
  return ext == ".mp4" || ext == ".webm" || ext == ".gif";
}

void checkFps(int fps, const std::string& where) {
  if (fps < 1 || fps > 120) throw Error(where, "must be in [1, 120] frames per second");
}

Json Orbit::camera(const Json& base, int k, const std::string& where) const {
  Json camera = base.is_object() ? base : Json::object();
  auto number = [&](const char* key) {
    return camera.contains(key) && camera[key].is_number() ? camera[key].get<double>() : 0.0;
  };
  if (elevation) camera["elevation"] = *elevation;
  double t = double(k) / frames, wave = std::sin(2 * std::numbers::pi * t);
  switch (kind) {
    case OrbitKind::turn:
      camera["azimuth"] = number("azimuth") + 360.0 * t;
      break;
    case OrbitKind::rock:
      camera["azimuth"] = number("azimuth") + angle * wave;
      break;
    case OrbitKind::elevation: {
      double start = number("elevation");
      if (std::abs(start) + angle >= 90)
        throw Error(where, "a sweep of +-" + readable(angle) + " degrees from an elevation of " +
                               readable(start) + " degrees passes a pole (keep |elevation| < 90)");
      camera["elevation"] = start + angle * wave;
      break;
    }
  }
  return camera;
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
