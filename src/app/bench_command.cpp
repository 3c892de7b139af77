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
#include "core/sweep.hpp"
#include "gl/context.hpp"
#include "io/image_compare.hpp"
#include "io/plot.hpp"
#include "io/volume_reader.hpp"
#include "render/accuracy_search.hpp"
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
  truth.maxError.reset();  // what it chooses is sampling
  truth.textureFormat = defaults.textureFormat;
  truth.tfTableSize = defaults.tfTableSize;
  return withSettings(frame, truth, volume);
}

// Equal keys <=> equal reference images.
std::string truthKey(const Frame& truth) {
  Scene s;
  s.render = truth.settings();
  s.render.step.reset();
  s.transferFunction = truth.tf();
  s.camera = specOf(truth.camera());
  return s.toJson().dump();
}

// Every point of the sweep with its scene, parsed (and so checked) before the volume is read.
std::vector<Point> sweepScenes(const BenchFlags& f, const std::vector<SweepAxis>& axes) {
  constexpr double kMaxPoints = 10000;  // every point is a render and perhaps a reference
  std::vector<Point> points;
  for (auto& values : sweepPoints(axes, kMaxPoints)) {
    Point p;
    p.scene = sceneFromFlags(f, sweepPatch(axes, values));
    p.values = std::move(values);
    points.push_back(std::move(p));
  }
  return points;
}

// The reference image of `truth`, integrated once per distinct truth.
const Image& referenceOf(const Frame& truth, const Volume& volume, double tolerance,
                         std::map<std::string, Image>& references, std::FILE* log) {
  std::string key = truthKey(truth);
  auto it = references.find(key);
  if (it != references.end()) return it->second;
  ReferenceOptions o;
  o.tolerance = tolerance;
  std::fprintf(log, "reference %d x %d (tolerance %.3g) ...", truth.width(), truth.height(),
               tolerance);
  std::fflush(log);
  ReferenceResult r = renderReference(volume, truth, o);
  std::fprintf(log, " error estimate max %.3g\n", r.maxErrorEstimate);
  return references.emplace(key, std::move(r.image)).first->second;
}

// Two warm-up frames (JIT, tables), then `repeat` timed ones; the last image's error.
void measure(Point& p, Raycaster& caster, int repeat, const Image& reference) {
  Image image = caster.render(p.frame);
  image = caster.render(p.frame);
  std::vector<double> ms;
  for (int k = 0; k < repeat; ++k) {
    image = caster.render(p.frame);
    ms.push_back(caster.lastFrameMs());
  }
  p.medianMs = median(ms);
  p.minMs = *std::min_element(ms.begin(), ms.end());
  p.maxMs = *std::max_element(ms.begin(), ms.end());
  p.error = compareImages(image, reference);
}

// A point is on the front when no other is at least as fast and as accurate, and better in one.
void markParetoFront(std::vector<Point>& points) {
  for (Point& p : points)
    p.front = std::none_of(points.begin(), points.end(), [&](const Point& q) {
      return (q.medianMs <= p.medianMs && q.error.rmse <= p.error.rmse) &&
             (q.medianMs < p.medianMs || q.error.rmse < p.error.rmse);
    });
}

std::string csvOf(const std::vector<Point>& points, const std::vector<SweepAxis>& axes) {
  std::ostringstream out;
  out << "step_mm";
  for (const SweepAxis& a : axes) out << "," << a.name;
  out << ",median_ms,min_ms,max_ms,rmse,psnr,max_error,share_above_1_255,pareto\n";
  for (const Point& p : points) {
    out << p.frame.step();
    for (const auto& v : p.values) out << "," << v;
    out << "," << p.medianMs << "," << p.minMs << "," << p.maxMs << "," << p.error.rmse << ","
        << p.error.psnr << "," << p.error.maxError << "," << p.error.shareAbove1 << ","
        << (p.front ? 1 : 0) << "\n";
  }
  return out.str();
}

// The table, fastest first.
std::string markdownOf(const std::vector<Point>& points, const std::vector<SweepAxis>& axes) {
  std::vector<const Point*> sorted;
  for (const Point& p : points) sorted.push_back(&p);
  std::sort(sorted.begin(), sorted.end(),
            [](auto* a, auto* b) { return a->medianMs < b->medianMs; });
  std::ostringstream md;
  md << "|";
  for (const SweepAxis& a : axes) md << " " << a.name << " |";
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
  return md.str();
}

Json jsonOf(const std::vector<Point>& points, const std::vector<SweepAxis>& axes,
            const std::string& renderer, const std::string& volume) {
  Json out = {{"renderer", renderer}, {"volume", volume}};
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
  return out;
}

// Coloured by the first axis that is not the step; each point labelled with the others.
std::vector<PlotPoint> plotOf(const std::vector<Point>& points, const std::vector<SweepAxis>& axes,
                              PlotSpec& spec) {
  int seriesAxis = -1;
  for (std::size_t k = 0; k < axes.size() && seriesAxis < 0; ++k)
    if (std::string(axes[k].key->name) != "step") seriesAxis = int(k);
  spec.xLabel = "frame time, ms (median)";
  spec.yLabel = "RMSE against the reference";
  std::vector<PlotPoint> plotted;
  for (const Point& p : points) {
    std::string label;
    for (std::size_t k = 0; k < axes.size(); ++k) {
      if (int(k) == seriesAxis) continue;
      label += (label.empty() ? "" : " ") + p.values[k];
    }
    std::string name = seriesAxis >= 0 ? p.values[seriesAxis] : "all";
    auto it = std::find(spec.series.begin(), spec.series.end(), name);
    if (it == spec.series.end()) it = spec.series.insert(spec.series.end(), name);
    plotted.push_back(
        {p.medianMs, std::max(p.error.rmse, 1e-7), int(it - spec.series.begin()), label, p.front});
  }
  return plotted;
}

void runBench(const BenchFlags& f) {
  ReferenceOptions check;
  check.tolerance = f.tolerance;
  checkReferenceOptions(check);
  std::vector<SweepAxis> axes = parseSweeps(f.sweeps);
  if (axes.empty()) throw Error("bench", "give at least one --sweep KEY=V1,V2,...");
  std::vector<Point> points = sweepScenes(f, axes);
  const Scene& scene = points.front().scene;
  // The outputs are checked before the work: none is an input, none is named twice.
  refuseRepeatedOutputs({f.csv, f.markdown, f.plot});
  if (!f.plot.empty()) checkOutputPath(f.plot);
  for (const std::string* out : {&f.csv, &f.markdown, &f.plot})
    refuseOutputOverInputs(*out, f, scene);
  Volume volume = loadVolume(scene.volume, f.volume);
  auto layers = loadLayers(scene);
  for (Point& p : points) p.frame = resolve(p.scene, volume, layers);
  warnUnusedFlags(f, scene);
  warnFrame(scene, points.front().frame, volume);

  auto context = GlContext::create(backendFromString(f.backend));
  std::map<TextureFormat, std::unique_ptr<Raycaster>> casters;
  std::map<std::string, Image> references;
  std::FILE* log = f.json ? stderr : stdout;  // stdout carries the JSON summary
  std::fprintf(log, "%zu points, %d frames each after a warm-up; %s\n", points.size(), f.repeat,
               context->renderer().c_str());
  for (std::size_t n = 0; n < points.size(); ++n) {
    Point& p = points[n];
    const Image& reference =
        referenceOf(truthOf(p.frame, volume), volume, f.tolerance, references, log);
    auto& caster = casters[p.frame.settings().textureFormat];
    if (!caster) {
      caster = std::make_unique<Raycaster>(*context);
      caster->upload(volume, p.frame.settings().textureFormat);
    }
    // A point with max-error renders what the search chooses for it, as render does.
    std::string chose;
    if (p.frame.settings().maxError) {
      AccuracyChoice accuracy;
      p.frame = frameForMaxError(*caster, p.frame, volume, &accuracy);
      chose = std::string("chose ") + toString(p.frame.settings().classification) + " " +
              readable(p.frame.step()) + " mm" + (accuracy.met ? "" : " (NOT met)") + ", ";
    }
    measure(p, *caster, f.repeat, reference);
    std::string label;
    for (std::size_t k = 0; k < axes.size(); ++k) label += axes[k].name + "=" + p.values[k] + " ";
    label += chose;
    std::fprintf(log, "[%zu/%zu] %s median %.1f ms (%.1f .. %.1f), RMSE %.5f\n", n + 1,
                 points.size(), label.c_str(), p.medianMs, p.minMs, p.maxMs, p.error.rmse);
    std::fflush(log);
  }
  markParetoFront(points);
  const std::string md = markdownOf(points, axes);
  if (f.json)
    std::printf("%s\n", jsonOf(points, axes, context->renderer(), scene.volume).dump(1).c_str());
  else
    std::printf("\n%s", md.c_str());
  // The files, as one write (writeAll): a failure of any leaves all as they were.
  std::vector<Writer> writers;
  const std::string csv = f.csv.empty() ? std::string() : csvOf(points, axes);
  if (!f.csv.empty())
    writers.push_back([&](const Alongside& next) { writeTextFile(f.csv, csv, next); });
  if (!f.markdown.empty())
    writers.push_back([&](const Alongside& next) { writeTextFile(f.markdown, md, next); });
  PlotSpec spec;
  spec.title = f.title.empty() ? "speed against accuracy: " + scene.volume : f.title;
  std::vector<PlotPoint> plotted;
  if (!f.plot.empty()) {
    plotted = plotOf(points, axes, spec);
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
