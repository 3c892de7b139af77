// volray batch MANIFEST.json | --scene S.json --orbit N -o PATTERN VOLUME...: many images in
// one process per worker. The plan (core/batch) and every view's scene are checked before
// any volume is read; each volume is loaded once for its views, the GL context, shader
// variants and tables are reused; one bad job is reported and the others go on. Workers
// (--jobs N) are forked processes, each with its own context, reporting one line per view
// through a pipe; --shard I/N takes a stable 1/N of the views for a scheduler's array job.
#include <unistd.h>

#include <cctype>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <future>
#include <map>
#include <set>
#include <sstream>

#include "app/batch_movies.hpp"
#include "app/batch_render.hpp"
#include "app/batch_workers.hpp"
#include "app/commands.hpp"
#include "app/scene_flags.hpp"
#include "core/batch.hpp"
#include "core/error.hpp"
#include "core/file_write.hpp"
#include "core/frame.hpp"
#include "gl/context.hpp"
#include "io/image_io.hpp"
#include "io/movie.hpp"
#include "render/accuracy_search.hpp"
#include "render/raycaster.hpp"

namespace fs = std::filesystem;

namespace volray {

namespace {

enum class Progress { automatic, bar, lines, none };
inline constexpr EnumName<Progress> kProgressNames[] = {{Progress::automatic, "auto"},
                                                        {Progress::bar, "bar"},
                                                        {Progress::lines, "lines"},
                                                        {Progress::none, "none"}};
constexpr std::span<const EnumName<Progress>> enumNames(Progress) {
  return kProgressNames;
}

struct BatchFlags {
  std::vector<std::string> inputs;  // the manifest, or with --scene the volumes
  std::string scene, output;
  int orbit = 0, jobs = 1;
  std::string orbitKind = "turn";
  std::optional<double> orbitAngle;
  std::optional<int> fps;
  std::optional<std::string> quality;
  std::string shard = "1/1", backend = "osmesa", progress = "auto";
  bool resume = false;
  SettingValues settings;  // scene settings as flags: applied to every view
};

// ".NAME.part-XXXXXX.EXT" beside these outputs and their scenes: what
// writeThroughTemporary leaves when the process is killed. One pass per folder.
// Movies likewise (their own and their sidecars' temporaries).
void removeStaleTemporaries(const std::vector<std::string>& outputs) {
  std::map<fs::path, std::set<std::string>> byFolder;
  for (const std::string& output : outputs) {
    fs::path out(output);
    auto& names = byFolder[out.has_parent_path() ? out.parent_path() : fs::path(".")];
    names.insert(out.filename().string());
    names.insert(out.filename().string() + ".json");
  }
  std::error_code ec;
  for (const auto& [dir, names] : byFolder) {
    if (!fs::is_directory(dir, ec)) continue;
    for (const auto& e : fs::directory_iterator(dir, ec)) {
      std::string f = e.path().filename().string();
      std::size_t part = f.rfind(".part-");
      if (f.size() > 1 && f[0] == '.' && part != std::string::npos &&
          names.count(f.substr(1, part - 1)))
        fs::remove(e.path(), ec);
    }
  }
}

std::pair<int, int> parseShard(const std::string& s) {
  int i = 0, n = 0;
  char slash = 0;
  std::istringstream in(s);
  if (!(in >> i >> slash >> n) || slash != '/' || !in.eof() || n < 1 || i < 1 || i > n)
    throw Error("--shard", "\"" + s + "\" is not I/N with 1 <= I <= N");
  return {i, n};
}

std::string clock(double seconds) {
  int s = int(seconds + 0.5);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%d:%02d:%02d", s / 3600, s / 60 % 60, s % 60);
  return buf;
}

class ProgressDisplay {
 public:
  ProgressDisplay(Progress mode, std::size_t total) : total_(total) {
    mode_ = mode == Progress::automatic ? (isatty(STDERR_FILENO) ? Progress::bar : Progress::lines)
                                        : mode;
    start_ = std::chrono::steady_clock::now();
  }
  void update(std::size_t done, std::size_t failed, const std::string& line) {
    double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    double rate = t > 0 ? done / t : 0;
    if (mode_ == Progress::lines && !line.empty()) {
      std::fprintf(stderr, "[%zu/%zu] %s\n", done, total_, line.c_str());
    } else if (mode_ == Progress::bar) {
      int filled = total_ ? int(30.0 * done / total_) : 30;
      std::string eta = rate > 0 ? clock((total_ - done) / rate) : "?";
      std::fprintf(stderr, "\rbatch [%-30s] %zu/%zu  %.2f img/s  ETA %s%s",
                   std::string(std::size_t(filled), '#').c_str(), done, total_, rate, eta.c_str(),
                   failed ? ("  (" + std::to_string(failed) + " failed)").c_str() : "");
      if (done == total_) std::fprintf(stderr, "\n");
    }
    std::fflush(stderr);
  }
  void failure(const std::string& message) {
    if (mode_ == Progress::bar) std::fprintf(stderr, "\n");
    std::fprintf(stderr, "volray batch: %s\n", message.c_str());
  }

 private:
  Progress mode_;
  std::size_t total_;
  std::chrono::steady_clock::time_point start_;
};

// The plan of the manifest, or of the short form (--scene S.json --orbit N -o PATTERN).
BatchPlan planOf(const BatchFlags& f) {
  MovieSettings movie;
  if (f.fps) checkFps(*f.fps, "--fps");
  movie.fps = f.fps;
  if (f.quality) {
    movie.quality = enumFromName<MovieQuality>(*f.quality);
    if (!movie.quality) throw Error("--quality", "is not one of " + enumChoices<MovieQuality>());
  }
  if (!f.scene.empty()) {
    if (f.output.empty()) throw Error("-o", "the short form needs an output pattern");
    Orbit orbit;
    orbit.frames = f.orbit;
    auto kind = enumFromName<OrbitKind>(f.orbitKind);
    if (!kind) throw Error("--orbit-kind", "is not one of " + enumChoices<OrbitKind>());
    orbit.kind = *kind;
    if (f.orbitAngle && orbit.kind == OrbitKind::turn)
      throw Error("--orbit-angle", "is for --orbit-kind rock and elevation");
    orbit.angle = f.orbitAngle.value_or(orbit.angle);
    if (f.orbit == 0 && (f.orbitKind != "turn" || f.orbitAngle))
      throw Error("--orbit-kind", "needs --orbit N (the number of views)");
    return planOrbitBatch(f.scene, f.inputs, orbit, f.output, settingPatch(f.settings), movie);
  }
  if (f.inputs.size() != 1) throw Error("batch", "give one manifest (or --scene S.json VOLUME...)");
  if (f.orbit || !f.output.empty() || f.orbitKind != "turn" || f.orbitAngle)
    throw Error("batch", "--orbit, --orbit-kind, --orbit-angle and -o go with --scene");
  return readBatchManifest(f.inputs[0], settingPatch(f.settings), movie);
}

// Every view's scene parsed (checked) before any volume is read; a view whose scene or
// output is bad keeps its error, to be reported as that view's failure.
struct ViewScenes {
  std::vector<std::optional<Scene>> scenes;
  std::vector<std::string> errors;
};
ViewScenes parseViewScenes(const BatchPlan& plan) {
  ViewScenes out{std::vector<std::optional<Scene>>(plan.views.size()),
                 std::vector<std::string>(plan.views.size())};
  for (std::size_t k = 0; k < plan.views.size(); ++k) {
    const BatchView& v = plan.views[k];
    const BatchJob& job = plan.jobs[v.job];
    try {
      Scene s = Scene::parse(v.scene, job.source + " (view " + std::to_string(v.frame) + ")",
                             job.baseDir, &job.origins);
      out.scenes[k] = std::move(s);
    } catch (const Error& e) {
      out.errors[k] = e.what();
    }
  }
  return out;
}

// Outputs the batch cannot write, refused before any work in one line (naming how many
// views share the fault): an image type it does not write, or an image or the scene beside
// it that would replace what its job reads (volume, scene file, TF file, the manifest).
void refuseBadOutputs(const BatchPlan& plan, const ViewScenes& views, const std::string& manifest) {
  std::optional<std::string> first;
  std::size_t bad = 0;
  for (std::size_t k = 0; k < plan.views.size(); ++k) {
    if (!views.scenes[k]) continue;  // its scene's error is the view's report
    const BatchView& v = plan.views[k];
    const Scene& s = *views.scenes[k];
    try {
      checkImageExtension(v.output);
      const auto& movie = plan.jobs[v.job].movie;
      std::vector<std::string> outputs = {v.output, v.output + ".json"};
      if (movie) outputs.insert(outputs.end(), {movie->path, movie->path + ".json"});
      for (const std::string& written : outputs)
        for (const std::string& input :
             {s.volume, plan.jobs[v.job].sceneFile, manifest, s.transferFunctionName.value_or("")})
          refuseOutputOverInput(written, input);
    } catch (const Error& e) {
      if (!first) first = e.what();
      ++bad;
    }
  }
  if (first)
    throw Error(*first + (bad > 1 ? " (and " + std::to_string(bad - 1) + " more views)" : ""));
}

// This shard's views that are still to render (with --resume, those whose image and scene
// are whole are skipped). A batch killed while writing (SIGKILL cannot be caught) leaves a
// temporary beside an output; this shard's views are its own, so their leftovers go.
std::vector<std::size_t> viewsToRender(const BatchPlan& plan, const ViewScenes& views,
                                       std::pair<int, int> shard, bool resume,
                                       std::size_t& skipped) {
  std::vector<std::size_t> items, mine = shardOf(plan.views.size(), shard.first, shard.second);
  std::vector<std::string> outputs;
  for (std::size_t k : mine) outputs.push_back(plan.views[k].output);
  for (const BatchJob& job : plan.jobs)
    if (job.movie) outputs.push_back(job.movie->path);
  removeStaleTemporaries(outputs);
  skipped = 0;
  // A movie that is whole holds its views already (its sidecar read once a job); else a
  // frame that is whole is kept.
  std::vector<bool> wholeMovie(plan.jobs.size(), false);
  if (resume)
    for (std::size_t j = 0; j < plan.jobs.size(); ++j)
      wholeMovie[j] =
          plan.jobs[j].movie && movieIsWhole(*plan.jobs[j].movie, plan.jobs[j].views.size());
  for (std::size_t k : mine) {
    const Scene* scene = views.scenes[k] ? &*views.scenes[k] : nullptr;
    if (resume && scene &&
        (wholeMovie[plan.views[k].job] ||
         imageIsWhole(plan.views[k].output, plan.views[k].slice
                                                ? plan.views[k].slice->size
                                                : writtenSize(*scene, plan.views[k].output))))
      ++skipped;
    else
      items.push_back(k);
  }
  return items;
}

// What the workers reported (Report's lines), counted and shown as it comes.
class BatchTally {
 public:
  BatchTally(const BatchPlan& plan, ProgressDisplay& progress)
      : plan_(plan), progress_(progress), reported_(plan.views.size(), false) {}
  void receive(const std::string& line) {
    std::istringstream in(line);
    char kind = 0;
    in >> kind;
    if (kind == 'B') {
      std::string rest;
      std::getline(in, rest);
      if (!backendPrinted_) std::printf("backend%s\n", rest.c_str());
      backendPrinted_ = true;
      return;
    }
    std::size_t item = 0;
    in >> item;
    if (item >= plan_.views.size()) return;
    reported_[item] = true;
    std::string rest;
    std::getline(in, rest);
    if (kind == 'D') {
      ++done;
      frameMs += std::atof(rest.c_str());
      progress_.update(done + failed, failed,
                       plan_.views[item].output + " (" + rest.substr(1) + " ms)");
    } else {
      // Most messages name the image already (they come from its write).
      std::string why = rest.substr(rest.empty() ? 0 : 1);
      const std::string& output = plan_.views[item].output;
      fail(why.rfind(output + ": ", 0) == 0 ? why : output + ": " + why);
    }
  }
  // A view no line reported: its worker died and took it along.
  void countUnreported(const std::vector<std::size_t>& items) {
    for (std::size_t k : items)
      if (!reported_[k]) fail(plan_.views[k].output + ": its worker process died");
  }
  std::size_t done = 0, failed = 0;
  double frameMs = 0;  // the frames alone, summed over the workers

 private:
  void fail(const std::string& message) {
    ++failed;
    progress_.failure(message);
    progress_.update(done + failed, failed, "");
  }
  const BatchPlan& plan_;
  ProgressDisplay& progress_;
  std::vector<bool> reported_;
  bool backendPrinted_ = false;
};

void runBatch(const BatchFlags& f) {
  auto start = std::chrono::steady_clock::now();
  if (f.jobs < 1 || f.jobs > 256) throw Error("--jobs", "must be in [1, 256]");
  auto shard = parseShard(f.shard);
  auto progressMode = enumFromName<Progress>(f.progress);
  if (!progressMode) throw Error("--progress", "is not one of " + enumChoices<Progress>());
  if (f.backend != "auto") backendFromString(f.backend);  // the name, checked now
  const BatchPlan plan = planOf(f);
  const ViewScenes views = parseViewScenes(plan);
  refuseBadOutputs(plan, views, f.scene.empty() ? f.inputs.front() : "");
  for (const BatchJob& job : plan.jobs)
    if (job.movie) requireMovieEncoder(job.source + ": " + job.movie->path);
  std::size_t failedJobs = 0, failedMovies = 0;
  for (const BatchJob& job : plan.jobs)
    if (job.error) {
      std::fprintf(stderr, "volray batch: %s\n", job.error->c_str());
      ++failedJobs;
    }
  std::size_t skipped = 0;
  const std::vector<std::size_t> items = viewsToRender(plan, views, shard, f.resume, skipped);
  ProgressDisplay progress(*progressMode, items.size());
  BatchTally tally(plan, progress);
  auto work = [&](const std::vector<std::size_t>& share, Report& report) {
    runWorker(plan, views.scenes, views.errors, share, f.backend, report);
  };
  std::fflush(stdout);
  if (f.jobs == 1 || items.size() < 2) {
    Report report{[&](const std::string& line) { tally.receive(line); }};
    work(items, report);
  } else {
    runWorkerPool(f.jobs, items, work, [&](const std::string& line) { tally.receive(line); });
    tally.countUnreported(items);
  }
  // Movies whose frames are now all whole (this shard's and the others').
  assembleMovies(plan, views.scenes, stdout, [&](const std::string& why) {
    progress.failure(why);
    ++failedMovies;
  });
  double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf(
      "%zu done, %zu skipped, %zu failed%s in %.1f s (%.2f images/s; frames %.1f s of "
      "worker time)\n",
      tally.done, skipped, tally.failed,
      failedJobs ? (" (+" + std::to_string(failedJobs) + " jobs)").c_str() : "", seconds,
      seconds > 0 ? tally.done / seconds : 0.0, tally.frameMs / 1000);
  if (tally.failed || failedJobs || failedMovies)
    throw Error("batch", std::to_string(tally.failed) + " view(s), " + std::to_string(failedJobs) +
                             " job(s) and " + std::to_string(failedMovies) + " movie(s) failed");
}

}  // namespace

Command addBatchCommand(CLI::App& app) {
  auto f = std::make_shared<BatchFlags>();
  CLI::App* sub = app.add_subcommand(
      "batch", "Render many views of many volumes: a manifest, or --scene with volumes");
  sub->add_option("inputs", f->inputs, "MANIFEST.json, or with --scene the volumes");
  sub->add_option("--scene", f->scene, "The short form: this scene through every volume");
  sub->add_option("--orbit", f->orbit, "The short form: N views turning about the view-up");
  sub->add_option("--orbit-kind", f->orbitKind,
                  enumChoices<OrbitKind>() +
                      ": a full turn (default), a rock of +-angle, or an "
                      "elevation sweep of +-angle");
  sub->add_option("--orbit-angle", f->orbitAngle, "Degrees of a rock or sweep (30)");
  sub->add_option("--fps", f->fps, "Movie outputs (.mp4, .webm, .gif): frames per second (30)");
  sub->add_option("--quality", f->quality,
                  "Movie outputs: " + enumChoices<MovieQuality>() + " (high)");
  sub->add_option("-o,--output", f->output,
                  "The short form: output pattern with {name}, {frame}, {frame:03}; the "
                  "extension picks the format (.mp4, .webm, .gif: one movie a volume)");
  sub->add_option("--jobs", f->jobs, "Worker processes (1)");
  sub->add_option("--shard", f->shard, "I/N: render the I-th of N stable shares of the views");
  sub->add_flag("--resume", f->resume, "Skip views whose image (and scene) exist and are whole");
  sub->add_option("--backend", f->backend, "osmesa (default), egl, or auto (EGL on a GPU)")
      ->check(CLI::IsMember({"osmesa", "egl", "auto"}));
  // --size, --step, --tf, --elevation, ...: every job's scene, before its views are made.
  addSettingFlags(sub, f->settings);
  sub->add_option("--progress", f->progress,
                  enumChoices<Progress>() + " (auto: a bar on a terminal)");
  return {sub, [f] { runBatch(*f); }};
}

}  // namespace volray
