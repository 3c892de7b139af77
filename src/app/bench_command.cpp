// volray bench SCENE --sweep KEY=V1,V2 ... : the speed/accuracy trade, measured. For every
// point of the sweep's cartesian product: the median and spread of the frame time over
// repeated frames (after two warm-up frames; glFinish bounds each), and the error against the
// CPU reference of the same scene (SPEC's truth: linear reconstruction, the integral of §2).
// Writes a CSV, a Markdown table and a log-log plot with the Pareto front.
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "app/commands.hpp"
#include "app/scene_flags.hpp"
#include "core/error.hpp"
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
};

struct Axis {
  std::string key;
  std::vector<std::string> values;
};

const std::vector<std::string> kKeys = {"step",        "classification", "interpolation",
                                        "size",        "shading",        "gradient",
                                        "termination", "texture_format", "preint_size"};

std::vector<Axis> parseSweeps(const std::vector<std::string>& sweeps) {
  std::vector<Axis> axes;
  for (const auto& s : sweeps) {
    auto eq = s.find('=');
    Axis a{s.substr(0, eq), {}};
    if (eq == std::string::npos || std::find(kKeys.begin(), kKeys.end(), a.key) == kKeys.end()) {
      std::string list;
      for (const auto& k : kKeys) list += (list.empty() ? "" : ", ") + k;
      throw Error("--sweep", "\"" + s + "\" is not KEY=V1,V2,... with KEY one of " + list);
    }
    std::istringstream values(s.substr(eq + 1));
    for (std::string v; std::getline(values, v, ',');)
      if (!v.empty()) a.values.push_back(v);
    if (a.values.empty()) throw Error("--sweep", "\"" + s + "\" has no values");
    axes.push_back(a);
  }
  return axes;
}

// Applies one sweep value by the same rules as the scene file's fields.
void apply(const std::string& key, const std::string& value, const Volume& volume,
           RenderSettings& r) {
  auto number = [&] {
    try {
      return std::stod(value);
    } catch (...) {
      throw Error("--sweep " + key, "\"" + value + "\" is not a number");
    }
  };
  Json j;
  if (key == "step") {  // mm, or voxels with a trailing v (of the smallest spacing)
    bool voxels = !value.empty() && value.back() == 'v';
    double v = std::stod(voxels ? value.substr(0, value.size() - 1) : value);
    r.step = voxels ? v * std::min({volume.spacing.x, volume.spacing.y, volume.spacing.z}) : v;
    return;
  }
  if (key == "size") {
    int w = 0, h = 0;
    char x = 0;
    std::istringstream s(value);
    if (!(s >> w)) throw Error("--sweep size", "\"" + value + "\" is not N or WxH");
    h = (s >> x >> h) ? h : w;
    r.width = w;
    r.height = h;
    return;
  }
  // The rest are fields of the scene's render object: parse them the scene's way.
  if (key == "termination")
    j["termination"] = number();
  else if (key == "preint_size")
    j["preintegration"] = {{"table_size", int(number())}};
  else if (key == "shading")
    j["shading"] = {{"model", value}};
  else
    j[key] = value;
  Json scene = {{"volume", "-"}, {"render", j}};
  Scene parsed = Scene::parse(scene, "--sweep", "");
  const RenderSettings& p = parsed.render;
  if (key == "classification") r.classification = p.classification;
  if (key == "interpolation") r.interpolation = p.interpolation;
  if (key == "shading") r.shading.model = p.shading.model;
  if (key == "gradient") r.gradient = p.gradient;
  if (key == "termination") r.termination = p.termination;
  if (key == "texture_format") r.textureFormat = p.textureFormat;
  if (key == "preint_size") r.preintegrationTableSize = p.preintegrationTableSize;
}

struct Point {
  std::vector<std::string> values;  // one per axis
  RenderSettings settings;
  double step = 0, medianMs = 0, minMs = 0, maxMs = 0;
  ImageDifference error;
  bool front = false;
};

void runBench(const BenchFlags& f) {
  Scene scene = sceneFromFlags(f);
  std::vector<Axis> axes = parseSweeps(f.sweeps);
  if (axes.empty()) throw Error("bench", "give at least one --sweep KEY=V1,V2,...");
  Volume volume = loadVolume(scene.volume, f.volume);
  TransferFunction tf = scene.resolveTransferFunction(volume.minValue, volume.maxValue);
  Camera camera = scene.camera.resolve(volume.bounds());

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
  for (Point& p : points) {
    p.settings = scene.render;
    for (std::size_t k = 0; k < axes.size(); ++k)
      apply(axes[k].key, p.values[k], volume, p.settings);
    p.step = resolveStep(p.settings, volume);
  }

  auto context = GlContext::create(backendFromString(f.backend));
  std::map<TextureFormat, std::unique_ptr<Raycaster>> casters;
  std::map<std::pair<int, int>, Image> references;
  std::printf("%zu points, %d frames each after a warm-up; %s\n", points.size(), f.repeat,
              context->renderer().c_str());
  for (std::size_t n = 0; n < points.size(); ++n) {
    Point& p = points[n];
    auto size = std::pair{p.settings.width, p.settings.height};
    if (!references.count(size)) {
      RenderSettings truth = p.settings;
      truth.interpolation = Interpolation::linear;
      truth.classification = Classification::post;
      ReferenceOptions o;
      o.tolerance = f.tolerance;
      std::printf("reference %d x %d (tolerance %.3g) ...", size.first, size.second, f.tolerance);
      std::fflush(stdout);
      ReferenceResult r = renderReference(volume, tf, camera, truth, o);
      std::printf(" error estimate max %.3g\n", r.maxErrorEstimate);
      references[size] = r.image;
    }
    auto& caster = casters[p.settings.textureFormat];
    if (!caster) {
      caster = std::make_unique<Raycaster>(*context);
      caster->upload(volume, p.settings.textureFormat);
      caster->setTransferFunction(tf, p.settings.tfTableSize);
    }
    Image image = caster->render(camera, p.settings, p.step);  // warm-up: JIT, tables
    image = caster->render(camera, p.settings, p.step);
    std::vector<double> ms;
    for (int k = 0; k < f.repeat; ++k) {
      image = caster->render(camera, p.settings, p.step);
      ms.push_back(caster->lastFrameMs());
    }
    p.medianMs = median(ms);
    p.minMs = *std::min_element(ms.begin(), ms.end());
    p.maxMs = *std::max_element(ms.begin(), ms.end());
    p.error = compareImages(image, references[size]);
    std::string label;
    for (std::size_t k = 0; k < axes.size(); ++k) label += axes[k].key + "=" + p.values[k] + " ";
    std::printf("[%zu/%zu] %s median %.1f ms (%.1f .. %.1f), RMSE %.5f\n", n + 1, points.size(),
                label.c_str(), p.medianMs, p.minMs, p.maxMs, p.error.rmse);
    std::fflush(stdout);
  }
  for (Point& p : points) {
    p.front = std::none_of(points.begin(), points.end(), [&](const Point& q) {
      return (q.medianMs <= p.medianMs && q.error.rmse <= p.error.rmse) &&
             (q.medianMs < p.medianMs || q.error.rmse < p.error.rmse);
    });
  }
  if (!f.csv.empty()) {
    std::ofstream out(f.csv);
    out << "step_mm";
    for (const Axis& a : axes) out << "," << a.key;
    out << ",median_ms,min_ms,max_ms,rmse,psnr,max_error,share_above_1_255,pareto\n";
    for (const Point& p : points) {
      out << p.step;
      for (const auto& v : p.values) out << "," << v;
      out << "," << p.medianMs << "," << p.minMs << "," << p.maxMs << "," << p.error.rmse << ","
          << p.error.psnr << "," << p.error.maxError << "," << p.error.shareAbove1 << ","
          << (p.front ? 1 : 0) << "\n";
    }
    if (!out) throw Error(f.csv, "could not write the CSV");
  }
  std::vector<const Point*> sorted;
  for (const Point& p : points) sorted.push_back(&p);
  std::sort(sorted.begin(), sorted.end(),
            [](auto* a, auto* b) { return a->medianMs < b->medianMs; });
  std::ostringstream md;
  md << "|";
  for (const Axis& a : axes) md << " " << a.key << " |";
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
  if (!f.markdown.empty()) {
    std::ofstream out(f.markdown);
    out << md.str();
    if (!out) throw Error(f.markdown, "could not write the table");
  }
  std::printf("\n%s", md.str().c_str());
  if (!f.plot.empty()) {
    // Colour by the first axis that is not the step; label points with the step.
    int seriesAxis = -1;
    for (std::size_t k = 0; k < axes.size() && seriesAxis < 0; ++k)
      if (axes[k].key != "step") seriesAxis = int(k);
    PlotSpec spec;
    spec.title = f.title.empty() ? "speed against accuracy: " + scene.volume : f.title;
    spec.xLabel = "frame time, ms (median)";
    spec.yLabel = "RMSE against the reference";
    std::vector<PlotPoint> plotted;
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
    writeScatterPlot(f.plot, spec, plotted);
    std::printf("wrote %s\n", f.plot.c_str());
  }
}

}  // namespace

Command addBenchCommand(CLI::App& app) {
  auto f = std::make_shared<BenchFlags>();
  CLI::App* sub =
      app.add_subcommand("bench", "Sweep settings: frame time against error vs the reference");
  addSceneFlags(sub, *f);
  sub->add_option(
         "--sweep", f->sweeps,
         "KEY=V1,V2,... (repeatable): step (mm, or 0.5v for voxels), classification, "
         "interpolation, size, shading, gradient, termination, texture_format, preint_size")
      ->required();
  sub->add_option("--repeat", f->repeat, "Frames timed per point (5)")->check(CLI::PositiveNumber);
  sub->add_option("--csv", f->csv, "Write the points as CSV");
  sub->add_option("--markdown", f->markdown, "Write the table as Markdown");
  sub->add_option("--plot", f->plot, "Write the error-against-time plot (.png)");
  sub->add_option("--title", f->title, "The plot's title");
  sub->add_option("--tolerance", f->tolerance, "The reference's error bound (1e-4)");
  sub->add_option("--backend", f->backend, "osmesa (default) or egl")
      ->check(CLI::IsMember({"osmesa", "egl"}));
  return {sub, [f] { runBench(*f); }};
}

}  // namespace volray
