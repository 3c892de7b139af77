// `volray view`: the window, its main loop and the actions the panels ask for.
#pragma once

#include <string>

#include "app/scene_flags.hpp"
#include "core/scene.hpp"

namespace volray::view {

struct ViewOptions {
  Scene scene;
  std::string inputPath;           // what was opened (a volume or a scene file): the recent list
  VolumeFlags volumeFlags;         // how the first volume is read
  int width = 1280, height = 800;  // the window
  bool alwaysFull = false;
  bool logFrames = false;  // one line per rendered frame on stdout (tools/bench/measure_viewer.py)
  std::string scenePath = "volray_scene.json";  // where "save scene" (Ctrl+S) writes
  std::string screenshotPath = "volray_screenshot.png";
};

// Opens the window and runs until it is closed. Throws Error when no window can be opened
// or the first volume cannot be read; later failures show in the window.
void runViewer(const ViewOptions& options);

}  // namespace volray::view
