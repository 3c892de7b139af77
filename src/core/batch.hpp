// A batch: jobs (a scene, optionally another volume and overrides, and its views), each
// view one image. Plain C++: the manifest is read and every view's scene JSON built here,
// before any volume is read; app/batch_command.cpp renders them.
//
// Manifest (JSON):
//   {"jobs": [{"name": "ct",                        optional; default: the volume's stem
//              "scene": "scenes/ct.json",           relative to the manifest
//              "volume": "ct.vti",                  optional: replaces the scene's
//              "overrides": {"render": {...}},      optional: any scene fields
//              "orbit": {"frames": 36, "elevation": 10},   or "views": [camera objects]
//              "output": "out/{name}_{frame:03}.png"}]}
// An orbit's view k turns the camera by 360 k / N degrees about the view-up (azimuth
// added to the scene's); "views" replace the scene's camera one by one; neither: one view.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/json_fields.hpp"
#include "core/scene_patch.hpp"

namespace volray {

struct BatchView {
  std::size_t job = 0;  // index into BatchPlan::jobs
  int frame = 0;        // the view's index within its job
  std::string output;   // the image path, {name} and {frame} filled in
  Json scene;           // the full scene JSON of this view (volume path absolute)
};

struct BatchJob {
  std::string name;                  // for {name} and messages
  std::string source;                // "manifest.json: /jobs/2", for errors
  std::string baseDir;               // the scene file's folder (relative paths in it)
  std::string sceneFile;             // the job's scene file (an input its outputs must spare)
  FieldOrigins origins;              // who set the overridden fields, for Scene::parse's errors
  std::optional<std::string> error;  // the job could not be planned: reported, skipped
};

struct BatchPlan {
  std::vector<BatchJob> jobs;
  std::vector<BatchView> views;  // in manifest order: jobs, then frames
};

// Reads the manifest; a job whose scene file is missing or not JSON gets an error and no
// views, the others go on. Throws for an invalid manifest (an unknown key names its path).
// `flags` (command-line settings) are applied to every job's scene after its overrides,
// before its views are made (so --azimuth turns an orbit's start).
BatchPlan readBatchManifest(const std::string& path, const ScenePatch& flags = {});

// The short form: one scene template through several volumes, an orbit of `frames` views
// each (0: the scene's camera only), outputs by `pattern` (relative to the current folder).
BatchPlan planOrbitBatch(const std::string& scenePath, const std::vector<std::string>& volumes,
                         int frames, const std::string& pattern, const ScenePatch& flags = {});

// "{name}", "{frame}" and "{frame:0N}" (zero-padded to N digits) filled in.
std::string expandOutputPattern(const std::string& pattern, const std::string& name, int frame,
                                const std::string& where);

// The views of shard `index` of `count` (1-based): every count-th view of the stable order
// above, starting at index - 1. Shards 1..count cover every view exactly once.
std::vector<std::size_t> shardOf(std::size_t views, int index, int count);

}  // namespace volray
