// volray bench SCENE --sweep KEY=V1,V2 ... : the speed/accuracy trade, measured. For every
// point of the sweep's cartesian product: the median and spread of the frame time over
// repeated frames (after two warm-up frames; glFinish bounds each), and the error against the
// CPU reference of the same scene (docs/CONTRACT.md's truth: linear reconstruction, the integral of
// §2). Writes a CSV, a Markdown table and a log-log plot with the Pareto front.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "app/commands.hpp"
#include "app/scene_flags.hpp"
#include "core/error.hpp"
#include "core/file_write.hpp"
#include "core/reference.hpp"
#include "gl/context.hpp"
#include "io/image_compare.hpp"
#include "io/plot.hpp"
#include "io/volume_reader.hpp"
#include "render/raycaster.hpp"

namespace volray {

namespace {

struct BenchFlags : SceneFlags {
  std::vector<std::string> sweeps;
  std::string csv, markdown, plot, title;
  std::string backend = "osmesa";
  int repeat = 5;
  double tolerance = 1e-4;
  bool json = false;
};

struct Axis {
  std::string name;  // as the user wrote it
  const SettingKey* key;
  std::vector<std::string> values;
};

// KEY=V1,V2,... with KEY any scene setting (core/scene_patch.hpp): each value becomes a
// patch of the scene, checked by the scene's own rules.
std::vector<Axis> parseSweeps(const std::vector<std::string>& sweeps) {
  std::vector<Axis> axes;
  for (const auto& s : sweeps) {
    auto eq = s.find('=');
    const SettingKey* key = eq == std::string::npos ? nullptr : findSettingKey(s.substr(0, eq));
    if (!key)
      throw Error("--sweep",
                  "\"" + s + "\" is not KEY=V1,V2,... with KEY one of " + settingKeyNames());
    Axis a{s.substr(0, eq), key, {}};
    std::istringstream values(s.substr(eq + 1));
    for (std::string v; std::getline(values, v, ',');)
      if (!v.empty()) a.values.push_back(v);
    if (a.values.empty()) throw Error("--sweep", "\"" + s + "\" has no values");
    axes.push_back(a);
  }
  return axes;
}

struct Point {
  std::vector<std::string> values;  // one per axis
  Scene scene;
  Frame frame;
  double medianMs = 0, minMs = 0, maxMs = 0;
  ImageDifference error;
  bool front = false;
};

// The frame whose integral is the truth for `frame`: the same model (TF, camera, blend,
// shading) with linear reconstruction and post-classification, integrated by the
// reference to its tolerance; the sampling settings do not enter it.
Frame truthOf(const Frame& frame, const Volume& volume) {
  RenderSettings truth = frame.settings();
  const RenderSettings defaults;
  truth.interpolation = Interpolation::linear;
  truth.classification = Classification::post;
  truth.termination = defaults.termination;
  truth.jitter = false;
  truth.textureFormat = defaults.textureFormat;
  truth.tfTableSize = defaults.tfTableSize;
  return resolveFrame(truth, frame.tf(), frame.camera(), volume);
}

// Equal keys <=> equal reference images.
std::string truthKey(const Frame& truth) {
  Scene s;
  s.render = truth.settings();
  s.render.step.reset();
  s.transferFunction = truth.tf();
  const Camera& c = truth.camera();
  Json camera = {c.position.x,   c.position.y,   c.position.z, c.focalPoint.x,
                 c.focalPoint.y, c.focalPoint.z, c.viewUp.x,   c.viewUp.y,
                 c.viewUp.z,     c.parallel,     c.viewAngle,  c.parallelScale};
  return s.toJson().dump() + camera.dump();
}

void runBench(const BenchFlags& f) {
  ReferenceOptions check;
  check.tolerance = f.tolerance;
  checkReferenceOptions(check);
  std::vector<Axis> axes = parseSweeps(f.sweeps);
  if (axes.empty()) throw Error("bench", "give at least one --sweep KEY=V1,V2,...");
  // A bound on the work asked for: every point is a render and perhaps a reference.
  constexpr double kMaxPoints = 10000;
  double count = 1;
  for (const Axis& a : axes) count *= double(a.values.size());
  if (count > kMaxPoints)
    throw Error("--sweep", "asks for " + std::to_string(std::int64_t(count)) +
                               " points; a bench runs at most 10000 (split the sweep)");
  std::vector<Point> points(1);
  for (const Axis& a : axes) {
    std::vector<Point> next;
    for (const Point& p : points)
      for (const auto& v : a.values) {
        Point q = p;
        q.values.push_back(v);
        next.push_back(q);
      }
    points = next;
  }
  // Every point's scene is parsed (and so checked) before the volume is read.
  for (Point& p : points) {
    ScenePatch patch;
    for (std::size_t k = 0; k < axes.size(); ++k)
      patch.set(*axes[k].key, p.values[k], "--sweep " + axes[k].name);
    p.scene = sceneFromFlags(f, patch);
  }
  const Scene& scene = points.front().scene;
  // The outputs are checked before the work: none is an input, none is named twice.
  refuseRepeatedOutputs({f.csv, f.markdown, f.plot});
  if (!f.plot.empty()) checkOutputPath(f.plot);
  for (const std::string* out : {&f.csv, &f.markdown, &f.plot})
    refuseOutputOverInputs(*out, f, scene);
  Volume volume = loadVolume(scene.volume, f.volume);
  for (Point& p : points) p.frame = resolve(p.scene, volume);

  auto context = GlContext::create(backendFromString(f.backend));
  std::map<TextureFormat, std::unique_ptr<Raycaster>> casters;
  std::map<std::string, Image> references;
  // Progress goes to stderr when stdout carries the JSON summary.
  std::FILE* log = f.json ? stderr : stdout;
  std::fprintf(log, "%zu points, %d frames each after a warm-up; %s\n", points.size(), f.repeat,
               context->renderer().c_str());
  for (std::size_t n = 0; n < points.size(); ++n) {
    Point& p = points[n];
    const RenderSettings& settings = p.frame.settings();
    Frame truth = truthOf(p.frame, volume);
    std::string key = truthKey(truth);
    if (!references.count(key)) {
      ReferenceOptions o;
      o.tolerance = f.tolerance;
      std::fprintf(log, "reference %d x %d (tolerance %.3g) ...", truth.width(), truth.height(),
                   f.tolerance);
      std::fflush(log);
      ReferenceResult r = renderReference(volume, truth, o);
      std::fprintf(log, " error estimate max %.3g\n", r.maxErrorEstimate);
      references[key] = r.image;
    }
    auto& caster = casters[settings.textureFormat];
    if (!caster) {
      caster = std::make_unique<Raycaster>(*context);
      caster->upload(volume, settings.textureFormat);
    }
    Image image = caster->render(p.frame);  // warm-up: JIT, tables
    image = caster->render(p.frame);
    std::vector<double> ms;
    for (int k = 0; k < f.repeat; ++k) {
      image = caster->render(p.frame);
      ms.push_back(caster->lastFrameMs());
    }
    p.medianMs = median(ms);
    p.minMs = *std::min_element(ms.begin(), ms.end());
    p.maxMs = *std::max_element(ms.begin(), ms.end());
    p.error = compareImages(image, references[key]);
    std::string label;
    for (std::size_t k = 0; k < axes.size(); ++k) label += axes[k].name + "=" + p.values[k] + " ";
    std::fprintf(log, "[%zu/%zu] %s median %.1f ms (%.1f .. %.1f), RMSE %.5f\n", n + 1,
                 points.size(), label.c_str(), p.medianMs, p.minMs, p.maxMs, p.error.rmse);
    std::fflush(log);
  }
  for (Point& p : points) {
    p.front = std::none_of(points.begin(), points.end(), [&](const Point& q) {
      return (q.medianMs <= p.medianMs && q.error.rmse <= p.error.rmse) &&
             (q.medianMs < p.medianMs || q.error.rmse < p.error.rmse);
    });
  }
  std::string csvText;
  if (!f.csv.empty()) {
    std::ostringstream out;
    out << "step_mm";
    for (const Axis& a : axes) out << "," << a.name;
    out << ",median_ms,min_ms,max_ms,rmse,psnr,max_error,share_above_1_255,pareto\n";
    for (const Point& p : points) {
      out << p.frame.step();
      for (const auto& v : p.values) out << "," << v;
      out << "," << p.medianMs << "," << p.minMs << "," << p.maxMs << "," << p.error.rmse << ","
          << p.error.psnr << "," << p.error.maxError << "," << p.error.shareAbove1 << ","
          << (p.front ? 1 : 0) << "\n";
    }
    csvText = out.str();
  }
  std::vector<const Point*> sorted;
  for (const Point& p : points) sorted.push_back(&p);
  std::sort(sorted.begin(), sorted.end(),
            [](auto* a, auto* b) { return a->medianMs < b->medianMs; });
  std::ostringstream md;
  md << "|";
  for (const Axis& a : axes) md << " " << a.name << " |";
  md << " ms (median) | RMSE | max error | Pareto |\n|";
  for (std::size_t k = 0; k < axes.size() + 4; ++k) md << " --- |";
  md << "\n";
  for (const Point* p : sorted) {
    md << "|";
    for (const auto& v : p->values) md << " " << v << " |";
    char buf[128];
    std::snprintf(buf, sizeof buf, " %.1f | %.5f | %.4f | %s |\n", p->medianMs, p->error.rmse,
                  p->error.maxError, p->front ? "yes" : "");
    md << buf;
  }
  if (f.json) {
    Json out = {{"renderer", context->renderer()}, {"volume", scene.volume}};
    for (const Point& p : points) {
      Json values = Json::object();
      for (std::size_t k = 0; k < axes.size(); ++k) values[axes[k].key->name] = p.values[k];
      out["points"].push_back({{"values", values},
                               {"step_mm", p.frame.step()},
                               {"median_ms", p.medianMs},
                               {"min_ms", p.minMs},
                               {"max_ms", p.maxMs},
                               {"rmse", p.error.rmse},
                               {"psnr", p.error.psnr},
                               {"max_error", p.error.maxError},
                               {"share_above_1_255", p.error.shareAbove1},
                               {"pareto", p.front},
                               {"frame", p.frame.toJson()}});
    }
    std::printf("%s\n", out.dump(1).c_str());
  } else {
    std::printf("\n%s", md.str().c_str());
  }
  // The files, as one write (writeAll): a failure of any leaves all as they were.
  std::vector<Writer> writers;
  if (!f.csv.empty())
    writers.push_back([&](const Alongside& next) { writeTextFile(f.csv, csvText, next); });
  if (!f.markdown.empty())
    writers.push_back([&](const Alongside& next) { writeTextFile(f.markdown, md.str(), next); });
  PlotSpec spec;
  std::vector<PlotPoint> plotted;
  if (!f.plot.empty()) {
    // Colour by the first axis that is not the step; label points with the step.
    int seriesAxis = -1;
    for (std::size_t k = 0; k < axes.size() && seriesAxis < 0; ++k)
      if (std::string(axes[k].key->name) != "step") seriesAxis = int(k);
    spec.title = f.title.empty() ? "speed against accuracy: " + scene.volume : f.title;
    spec.xLabel = "frame time, ms (median)";
    spec.yLabel = "RMSE against the reference";
    for (const Point& p : points) {
      std::string label;
      for (std::size_t k = 0; k < axes.size(); ++k) {
        if (int(k) == seriesAxis) continue;
        label += (label.empty() ? "" : " ") + p.values[k];
      }
      if (seriesAxis >= 0) {
        std::string name = p.values[seriesAxis];
        auto it = std::find(spec.series.begin(), spec.series.end(), name);
        if (it == spec.series.end()) spec.series.push_back(name), it = spec.series.end() - 1;
        plotted.push_back({p.medianMs, std::max(p.error.rmse, 1e-7), int(it - spec.series.begin()),
                           label, p.front});
      } else {
        if (spec.series.empty()) spec.series.push_back("all");
        plotted.push_back({p.medianMs, std::max(p.error.rmse, 1e-7), 0, label, p.front});
      }
    }
    writers.push_back(
        [&](const Alongside& next) { writeScatterPlot(f.plot, spec, plotted, next); });
  }
  writeAll(writers);
  if (!f.plot.empty()) std::fprintf(log, "wrote %s\n", f.plot.c_str());
}

}  // namespace

Command addBenchCommand(CLI::App& app) {
  auto f = std::make_shared<BenchFlags>();
  CLI::App* sub =
      app.add_subcommand("bench", "Sweep settings: frame time against error vs the reference");
  addSceneFlags(sub, *f);
  sub->add_option("--sweep", f->sweeps,
                  "KEY=V1,V2,... (repeatable), KEY any scene setting: " + settingKeyNames() +
                      " (step in mm, or 0.5v for voxels)")
      ->required();
  sub->add_option("--repeat", f->repeat, "Frames timed per point (5)")
      ->check(CLI::Range(1, 100000));
  sub->add_option("--csv", f->csv, "Write the points as CSV");
  sub->add_option("--markdown", f->markdown, "Write the table as Markdown");
  sub->add_option("--plot", f->plot, "Write the error-against-time plot (.png)");
  sub->add_option("--title", f->title, "The plot's title");
  sub->add_option("--tolerance", f->tolerance, "The reference's error bound (1e-4)");
  sub->add_flag("--json", f->json, "Print the points as JSON on stdout (progress goes to stderr)");
  sub->add_option("--backend", f->backend, "osmesa (default) or egl")
      ->check(CLI::IsMember(enumNameList<Backend>()));
  return {sub, [f] { runBench(*f); }};
}

}  // namespace volray
