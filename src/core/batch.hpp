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
//                                                   or "slices": {"plane": "axial", "count": 24}
//              "output": "out/{name}_{frame:03}.png",
//              "fps": 30, "quality": "high"}]}       movies only
// An orbit (Orbit below) turns the camera view by view; "views" replace the scene's camera
// one by one; neither: one view. An output ending in .mp4, .webm or .gif makes the job's
// views the frames of one movie (CONTRACT §13): each view is rendered to a numbered PNG in
// the folder "MOVIE.frames" beside it, and the movie is encoded once every frame is whole.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/json_fields.hpp"
#include "core/scene_patch.hpp"
#include "core/slice.hpp"

namespace volray {

// The views of an orbit (CONTRACT §13), view k of N with t = k / N:
//   turn:      azimuth + 360 t               (a full turn; the loop closes: view N is view 0)
//   rock:      azimuth + angle sin(2 pi t)   (back and forth, +-angle)
//   elevation: elevation + angle sin(2 pi t) (up and down, +-angle about the start)
// `elevation` (set) replaces the scene camera's elevation first.
enum class OrbitKind { turn, rock, elevation };
inline constexpr EnumName<OrbitKind> kOrbitKindNames[] = {
    {OrbitKind::turn, "turn"}, {OrbitKind::rock, "rock"}, {OrbitKind::elevation, "elevation"}};
constexpr std::span<const EnumName<OrbitKind>> enumNames(OrbitKind) {
  return kOrbitKindNames;
}
struct Orbit {
  int frames = 0;  // 0: no orbit
  OrbitKind kind = OrbitKind::turn;
  double angle = 30;  // degrees: rock and elevation
  std::optional<double> elevation;
  static constexpr int kDefaultFrames = 61;  // a smooth loop (3D Slicer's Screen Capture)
  // The camera object of view k (the scene's `base` camera turned); throws naming `where`
  // when the sweep would pass a pole (|elevation| must stay below 90 degrees).
  Json camera(const Json& base, int k, const std::string& where) const;
};

// A movie's encoding: frames per second and a quality (the encoder's constant-quality level,
// or for GIF its dithering), both checked where they are read.
enum class MovieQuality { high, medium, low };
inline constexpr EnumName<MovieQuality> kMovieQualityNames[] = {
    {MovieQuality::high, "high"}, {MovieQuality::medium, "medium"}, {MovieQuality::low, "low"}};
constexpr std::span<const EnumName<MovieQuality>> enumNames(MovieQuality) {
  return kMovieQualityNames;
}
struct MovieSettings {
  std::optional<int> fps;               // [1, 120]; none: 30
  std::optional<MovieQuality> quality;  // none: high
};
struct Movie {
  std::string path;       // the movie file (absolute)
  std::string framesDir;  // path + ".frames": the frames until the movie is encoded
  int fps = 30;
  MovieQuality quality = MovieQuality::high;
};
// Whether an output names a movie (.mp4, .webm, .gif).
bool isMovieOutput(const std::string& path);
// Throws naming `where` unless fps is in [1, 120].
void checkFps(int fps, const std::string& where);

// A job's slice views (its "slices": {"plane", "count", "size": [W, H], "annotate"}):
// view k of count is the slice at evenlySpacedPositions(count)[k] (CONTRACT §15), written
// as `volray slice` writes one; a movie of them scrolls through the volume.
struct BatchSlice {
  SlicePlane plane = SlicePlane::axial;
  int index = 0, count = 1;
  glm::ivec2 size{0};  // 0 x 0: the extent at the smallest spacing
  bool annotate = true;
};

struct BatchView {
  std::size_t job = 0;              // index into BatchPlan::jobs
  int frame = 0;                    // the view's index within its job
  std::string output;               // the image path, {name} and {frame} filled in
  Json scene;                       // the full scene JSON of this view (volume path absolute)
  std::optional<BatchSlice> slice;  // set: a slice, not a render
};

struct BatchJob {
  std::string name;                  // for {name} and messages
  std::string source;                // "manifest.json: /jobs/2", for errors
  std::string baseDir;               // the scene file's folder (relative paths in it)
  std::string sceneFile;             // the job's scene file (an input its outputs must spare)
  FieldOrigins origins;              // who set the overridden fields, for Scene::parse's errors
  std::optional<std::string> error;  // the job could not be planned: reported, skipped
  std::optional<Movie> movie;        // set: the job's views are the frames of this movie
  std::vector<std::size_t> views;    // its views (indices into BatchPlan::views), in order
};

struct BatchPlan {
  std::vector<BatchJob> jobs;
  std::vector<BatchView> views;  // in manifest order: jobs, then frames
};

// Reads the manifest; a job whose scene file is missing or not JSON gets an error and no
// views, the others go on. Throws for an invalid manifest (an unknown key names its path).
// `flags` (command-line settings) are applied to every job's scene after its overrides,
// before its views are made (so --azimuth turns an orbit's start).
// `movie` (command-line --fps, --quality) replaces every movie job's own.
BatchPlan readBatchManifest(const std::string& path, const ScenePatch& flags = {},
                            const MovieSettings& movie = {});

// The short form: one scene template through several volumes, `orbit` of each (frames 0:
// the scene's camera only), outputs by `pattern` (relative to the current folder).
BatchPlan planOrbitBatch(const std::string& scenePath, const std::vector<std::string>& volumes,
                         const Orbit& orbit, const std::string& pattern,
                         const ScenePatch& flags = {}, const MovieSettings& movie = {});

// "{name}", "{frame}" and "{frame:0N}" (zero-padded to N digits) filled in.
std::string expandOutputPattern(const std::string& pattern, const std::string& name, int frame,
                                const std::string& where);

// The views of shard `index` of `count` (1-based): every count-th view of the stable order
// above, starting at index - 1. Shards 1..count cover every view exactly once.
std::vector<std::size_t> shardOf(std::size_t views, int index, int count);

}  // namespace volray
