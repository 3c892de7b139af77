// volray view INPUT_OR_SCENE: the interactive viewer (app/view/). The scene flags are
// render's, so a view opens as `volray render` with the same flags would draw it.
#include <memory>

#include "app/commands.hpp"
#include "app/scene_flags.hpp"
#include "app/view/viewer.hpp"
#include "core/error.hpp"

namespace volray {

namespace {

struct ViewFlags : SceneFlags {
  std::string window = "1280x800";
  bool fullQuality = false, logFrames = false;
  std::string sceneOut = "volray_scene.json", screenshot = "volray_screenshot.png";
};

void runView(const ViewFlags& f) {
  view::ViewOptions options;
  auto size = parseWidthHeight(f.window);
  if (!size || size->x < 320 || size->y < 240 || size->x > 16384 || size->y > 16384)
    throw Error("--window", "\"" + f.window + "\" is not WIDTHxHEIGHT within 320x240..16384x16384");
  options.width = size->x, options.height = size->y;
  options.scene = sceneFromFlags(f);
  warnUnusedFlags(f, options.scene);
  options.inputPath = f.sceneFile.empty() ? f.input : f.sceneFile;
  options.volumeFlags = f.volume;
  options.alwaysFull = f.fullQuality;
  options.logFrames = f.logFrames;
  options.scenePath = f.sceneOut;
  options.screenshotPath = f.screenshot;
  view::runViewer(options);
}

}  // namespace

Command addViewCommand(CLI::App& app) {
  auto f = std::make_shared<ViewFlags>();
  CLI::App* sub = app.add_subcommand(
      "view", "Open the interactive viewer (a window; press h in it for the controls)");
  addSceneFlags(sub, *f);
  sub->add_option("--window", f->window, "Window size WIDTHxHEIGHT (1280x800)");
  sub->add_flag("--full-quality", f->fullQuality,
                "Always render full quality, also while dragging");
  sub->add_flag("--log-frames", f->logFrames,
                "Print each rendered frame's size and times (tools/bench/measure_viewer.py)");
  sub->add_option("--save-scene", f->sceneOut,
                  "Where \"save scene\" and Ctrl+S write (volray_scene.json)");
  sub->add_option("--screenshot", f->screenshot,
                  "Where \"screenshot\" and F12 write (volray_screenshot.png)");
  return {sub, [f] { runView(*f); }};
}

}  // namespace volray
