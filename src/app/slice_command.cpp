// volray slice INPUT -o OUT --plane axial|coronal|sagittal: one slice, or a montage of N
// evenly spaced ones, as the viewer's slice views show them (core/slice.hpp, CONTRACT §15).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>

#include "app/commands.hpp"
#include "app/scene_flags.hpp"
#include "core/error.hpp"
#include "core/slice.hpp"
#include "io/annotate.hpp"
#include "io/image_io.hpp"

namespace volray {

namespace {

struct SliceFlags : SceneFlags {
  std::string output, plane = "axial", size;
  std::optional<double> position;
  std::optional<std::string> window, level, windowPreset, tf, convention, align;
  int montage = 1;
  bool plain = false;
};

// The flags as a patch of the scene's "slices" (and its TF): checked by Scene::parse with
// the messages a scene field gets, naming the flag.
ScenePatch slicePatch(const SliceFlags& f) {
  ScenePatch p;
  auto set = [&](const char* key, const std::optional<std::string>& text, const char* flag) {
    if (text) p.set(*findSettingKey(key), *text, flag);
  };
  if (f.windowPreset && (f.window || f.level))
    throw Error("--window-preset", "give either a preset or --window and --level, not both");
  if (f.windowPreset) {
    auto wl = windowPreset(*f.windowPreset);
    if (!wl) throw Error("--window-preset", "\"" + *f.windowPreset + "\" is not a preset");
    set("slice-window", readable(wl->window), "--window-preset");
    set("slice-level", readable(wl->level), "--window-preset");
  }
  set("slice-window", f.window, "--window");
  set("slice-level", f.level, "--level");
  set("convention", f.convention, "--convention");
  set("slice-align", f.align, "--align");
  set("tf", f.tf, "--tf");
  if (f.tf) set("slice-tf-colors", std::string("true"), "--tf");
  return p;
}

glm::ivec2 sizeOf(const std::string& text) {
  if (text.empty()) return {0, 0};
  int w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || x != 'x' || w < 2 ||
      h < 2 || w > 8192 || h > 8192)
    throw Error("--size", "\"" + text + "\" is not WIDTHxHEIGHT within 2x2..8192x8192");
  return {w, h};
}

// The positions of the slices: the one asked for (or the crosshair's, or the centre), or
// N evenly spaced through the extent, each at the middle of its Nth.
std::vector<double> positionsOf(const SliceFlags& f, const Scene& scene, const Volume& volume,
                                const SliceFrame& frame) {
  if (f.montage > 1) {
    if (f.position) throw Error("--position", "is one slice's; a montage spaces its own");
    glm::dvec2 n = sliceExtent(volume, frame).normal;
    std::vector<double> at;
    for (int k = 0; k < f.montage; ++k) at.push_back(n.x + (k + 0.5) / f.montage * (n.y - n.x));
    return at;
  }
  if (f.position) {
    if (!std::isfinite(*f.position)) throw Error("--position", "must be a finite number of mm");
    return {*f.position};
  }
  if (scene.slices.crosshair) return {glm::dot(*scene.slices.crosshair, frame.normal)};
  return {centrePosition(volume, frame)};
}

void runSlice(const SliceFlags& f) {
  auto start = std::chrono::steady_clock::now();
  checkOutputPath(f.output);
  auto plane = enumFromName<SlicePlane>(f.plane);
  if (!plane) throw Error("--plane", "\"" + f.plane + "\" is not " + enumChoices<SlicePlane>());
  glm::ivec2 size = sizeOf(f.size);
  Scene scene = sceneFromFlags(f, slicePatch(f));
  refuseOutputOverInputs(f.output, f, scene);
  Volume volume = loadVolume(scene.volume, f.volume);
  const SliceViews& s = scene.slices;
  SliceFrame frame = sliceFrame(*plane, s.convention, s.align, volume);
  std::vector<double> positions = positionsOf(f, scene, volume, frame);
  WindowLevel wl = s.windowLevel.value_or(defaultWindowLevel(volume));
  std::optional<TransferFunction> tf;
  if (s.tfColors) tf = scene.resolveTransferFunction(volume.minValue, volume.maxValue);

  // The tiles in a grid as square as the count allows, filled row by row.
  int columns = int(std::ceil(std::sqrt(double(positions.size()))));
  int rows = int((positions.size() + columns - 1) / columns);
  SliceGrid first = sliceGrid(volume, *plane, frame, positions[0], {size});
  if (double(first.width) * columns * first.height * rows > double(1 << 27))
    throw Error("--montage", "the image would be larger than 2^27 pixels: fewer slices or --size");
  Image canvas(first.width * columns, first.height * rows);
  for (glm::vec4& p : canvas.pixels) p = glm::vec4(0, 0, 0, 1);  // a montage's empty tiles
  Figure figure;
  figure.width = canvas.width, figure.height = canvas.height;
  double resliceMs = 0;
  for (std::size_t n = 0; n < positions.size(); ++n) {
    SliceGrid grid = sliceGrid(volume, *plane, frame, positions[n], {size});
    auto t0 = std::chrono::steady_clock::now();
    std::vector<float> values = reslice(volume, grid);
    resliceMs +=
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    Image tile = sliceImage(values, grid, wl, tf ? &*tf : nullptr);
    int x0 = int(n % columns) * grid.width, y0 = int(n / columns) * grid.height;
    for (int j = 0; j < grid.height; ++j)
      for (int i = 0; i < grid.width; ++i) canvas.at(x0 + i, y0 + j) = tile.at(i, j);
    if (!f.plain) addSliceAnnotations(figure, grid, s.align, x0, y0, n == 0);
  }
  // What a pixel means: its plane, the first tile's grid and the window (CONTRACT §15).
  Json description = {{"volray_slice",
                       {{"plane", f.plane},
                        {"positions", positions},
                        {"pixel_mm", first.pixelMm},
                        {"first", vec3Json(first.first)},
                        {"right", vec3Json(frame.right)},
                        {"down", vec3Json(frame.down)},
                        {"window", wl.window},
                        {"level", wl.level},
                        {"slices", sliceViewsJson(s)}}}};
  writeImage(f.output, f.plain ? canvas : drawFigure(canvas, figure), description.dump());
  double total =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  std::printf(
      "%s: %s%s, %d x %d, %.3g mm pixels, window %s / level %s | reslice %.1f ms%s, "
      "total %.0f ms\n",
      f.output.c_str(), slicePositionText(first, s.align).c_str(),
      positions.size() > 1 ? (" .. (" + std::to_string(positions.size()) + " slices)").c_str() : "",
      canvas.width, canvas.height, first.pixelMm, readable(wl.window).c_str(),
      readable(wl.level).c_str(), resliceMs / positions.size(),
      positions.size() > 1 ? " a slice" : "", total);
}

}  // namespace

Command addSliceCommand(CLI::App& app) {
  auto f = std::make_shared<SliceFlags>();
  CLI::App* sub = app.add_subcommand(
      "slice", "Write an axial, coronal or sagittal slice (or a montage) as the viewer shows it");
  addVolumeFlags(sub, f->volume);
  sub->add_option("input", f->input, "Volume or scene .json file")->required();
  sub->add_option("-o,--output", f->output, "Output image: .png, .tif, .exr")->required();
  sub->add_option("--plane", f->plane, enumChoices<SlicePlane>() + " (axial)");
  sub->add_option("--position", f->position,
                  "mm along the plane's normal (LPS x, y or z; default: the volume's centre)");
  sub->add_option("--size", f->size,
                  "WxH: the extent fitted in, square pixels (default: the smallest spacing)");
  sub->add_option("--window", f->window, "Window width, data units (with --level)");
  sub->add_option("--level", f->level, "Window centre, data units");
  std::string presets;
  for (const auto& p : windowPresetNames()) presets += (presets.empty() ? "" : "|") + p;
  sub->add_option("--window-preset", f->windowPreset, "A CT window (HU): " + presets);
  sub->add_option("--tf", f->tf,
                  "Show the transfer function's colours over the grey, by its opacity");
  sub->add_option("--montage", f->montage, "N evenly spaced slices in a grid")
      ->check(CLI::Range(1, 400));
  sub->add_option("--convention", f->convention, enumChoices<SliceConvention>());
  sub->add_option("--align", f->align, enumChoices<SliceAlign>() + " (world)");
  sub->add_flag("--plain", f->plain, "The slice alone: no letters, position or scale bar");
  return {sub, [f] { runSlice(*f); }};
}

}  // namespace volray
