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
#include "io/image_io.hpp"
#include "io/slice_image.hpp"

namespace volray {

namespace {

struct SliceFlags : SceneFlags {
  std::string output, plane = "axial", size;
  std::optional<double> position;
  std::optional<std::string> window, level, windowPreset, tf, convention, align;
  std::optional<std::string> labels, labelTable, labelVisible, overlay, overlayTf;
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
  set("labels", f.labels, "--labels");
  set("label-table", f.labelTable, "--label-table");
  set("label-visible", f.labelVisible, "--label-visible");
  set("overlay", f.overlay, "--overlay");
  set("overlay-tf", f.overlayTf, "--overlay-tf");
  return p;
}

glm::ivec2 sizeOf(const std::string& text) {
  if (text.empty()) return {0, 0};
  auto size = parseWidthHeight(text);
  if (!size || size->x < 2 || size->y < 2 || size->x > 8192 || size->y > 8192)
    throw Error("--size", "\"" + text + "\" is not WIDTHxHEIGHT within 2x2..8192x8192");
  return *size;
}

void runSlice(const SliceFlags& f) {
  auto start = std::chrono::steady_clock::now();
  checkOutputPath(f.output);
  auto plane = enumFromName<SlicePlane>(f.plane);
  if (!plane) throw Error("--plane", "\"" + f.plane + "\" is not " + enumChoices<SlicePlane>());
  SliceRequest request{*plane, {}, sizeOf(f.size), !f.plain};
  if (f.montage > 1 && f.position)
    throw Error("--position", "is one slice's; a montage spaces its own");
  if (f.position && !std::isfinite(*f.position))
    throw Error("--position", "must be a finite number of mm");
  Scene scene = sceneFromFlags(f, slicePatch(f));
  refuseOutputOverInputs(f.output, f, scene);
  Volume volume = loadVolume(scene.volume, f.volume);
  const SliceViews& s = scene.slices;
  SliceFrame frame = sliceFrame(*plane, s.convention, s.align, volume);
  request.positions = f.montage > 1 ? evenlySpacedPositions(volume, frame, f.montage)
                      : f.position
                          ? std::vector<double>{*f.position}
                          : std::vector<double>{defaultSlicePosition(scene, volume, *plane)};
  SliceShot shot = drawSlices(scene, volume, loadLayers(scene), request);
  writeImage(f.output, shot.image, shot.description.dump());
  double total =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  std::size_t n = request.positions.size();
  std::printf(
      "%s: %s%s, %d x %d, %.3g mm pixels, window %s / level %s | reslice %.1f ms%s, "
      "total %.0f ms\n",
      f.output.c_str(), slicePositionText(shot.first, s.align).c_str(),
      n > 1 ? (" .. (" + std::to_string(n) + " slices)").c_str() : "", shot.image.width,
      shot.image.height, shot.first.pixelMm, readable(shot.windowLevel.window).c_str(),
      readable(shot.windowLevel.level).c_str(), shot.resliceMs, n > 1 ? " a slice" : "", total);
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
  sub->add_option("--labels", f->labels, "A label map over the volume, in its table's colours");
  sub->add_option("--label-table", f->labelTable, "The label map's names and colours");
  sub->add_option("--label-visible", f->labelVisible, "The labels drawn, V,V,...");
  sub->add_option("--overlay", f->overlay, "A second intensity volume, in its TF's colours");
  sub->add_option("--overlay-tf", f->overlayTf, "The overlay's transfer function");
  sub->add_option("--convention", f->convention, enumChoices<SliceConvention>());
  sub->add_option("--align", f->align, enumChoices<SliceAlign>() + " (world)");
  sub->add_flag("--plain", f->plain, "The slice alone: no letters, position or scale bar");
  return {sub, [f] { runSlice(*f); }};
}

}  // namespace volray
