// The flags that set a Scene's fields, shared by render, reference and bench: a scene file
// (or a volume and defaults), then these flags as a patch of its JSON, parsed once
// (sceneFromFlags).
#pragma once

#include <CLI/CLI.hpp>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/figure.hpp"
#include "core/frame.hpp"
#include "core/image.hpp"
#include "core/scene.hpp"
#include "io/scene_volumes.hpp"
#include "io/volume_reader.hpp"

namespace volray {

// How the volume file is read: a component of a multi-component file, or a raw layout.
struct VolumeFlags {
  std::optional<std::string> component;  // an index, or "magnitude"
  std::optional<int> frame;              // a 4D NIfTI's time point
  std::optional<std::string> rawDims, rawType, rawSpacing;
  std::string rawEndian = "little";
  std::string series;  // DICOM SeriesInstanceUID
};
void addVolumeFlags(CLI::App* sub, VolumeFlags& f);
VolumeLoadOptions loadOptionsFromFlags(const VolumeFlags& f);
// readVolume with these flags; the reader's warnings go to stderr, one line each.
Volume loadVolume(const std::string& path, const VolumeFlags& f);
// The volumes of the scene after the first (CONTRACT §12), each read with its entry's
// component and time point (the volume flags are the first volume's), in the order of
// scene.layers; with `cache`, each read once across calls.
std::vector<std::shared_ptr<const Volume>> loadLayers(const Scene& scene,
                                                      LayerVolumes* cache = nullptr);
// Throws naming `path` unless its extension is an image type volray writes (.png, .tif,
// .tiff, .exr; any case).
void checkImageExtension(const std::string& path);
// "volray: warning: VOLUME: WARNING" on stderr, one line each (the ray caster's upload
// warnings: a resampled grid, a quantising texture).
void printWarnings(const std::string& volume, const std::vector<std::string>& warnings);

// The image as the scene's annotations draw it (CONTRACT §14): unchanged when there are
// none, and for an EXR output unless annotations.exr; `name` and `index` fill the label's
// {name} and {frame}. The one place render, batch and the viewer's screenshots annotate.
// `units`: the volume's (Volume::units).
// figureOf lays the figure out without drawing (none when nothing is drawn): called before
// the render, it refuses an image too small for its annotations before any work.
std::optional<Figure> figureOf(const Scene& scene, const Frame& frame, const std::string& units,
                               const std::string& name, int index, const std::string& output);
Image annotated(Image image, const Scene& scene, const Frame& frame, const std::string& units,
                const std::string& name, int index, const std::string& output);
// The size of the image written at `output` for this scene: the render's, or the figure's.
glm::ivec2 writtenSize(const Scene& scene, const std::string& output);

// The input and the scene settings as flags: one flag per row of core's settingKeys()
// (--step, --blend, ...), each turned into a ScenePatch entry, so a flag is checked by the
// same rule and message as the scene field it sets (Scene::parse).
// A flag per row of settingKeys() (--step, --blend, ...), its text by setting name.
using SettingValues = std::map<std::string, std::optional<std::string>>;
void addSettingFlags(CLI::App* sub, SettingValues& values);
// The flags given, as a patch of the scene JSON (errors name the flag).
ScenePatch settingPatch(const SettingValues& values);

struct SceneFlags {
  std::string input, sceneFile;
  SettingValues values;  // by setting name
  VolumeFlags volume;

  ScenePatch patch() const;
};

void addSceneFlags(CLI::App* sub, SceneFlags& f);
// The scene file (or the volume and defaults), the flags, then `extra` (a sweep point),
// parsed once.
Scene sceneFromFlags(const SceneFlags& f, const ScenePatch& extra = {});

// One warning line naming the flags given that the scene's blend, model or shading does not
// use (normalised() turns them off: --iso without the isosurface, a scattering flag
// without single scattering), and one a line for what frameWarnings() finds.
void warnUnusedFlags(const SceneFlags& f, const Scene& scene);
void warnFrame(const Scene& scene, const Frame& frame, const Volume& volume);

// Throws when `output` names the command's volume, its scene file or its TF file
// (refuseOutputOverInput).
void refuseOutputOverInputs(const std::string& output, const SceneFlags& f, const Scene& scene);

// Throws unless `path` is "-" (PNG on stdout) or ends in .png, .tif, .tiff or .exr and its
// folder exists.
void checkOutputPath(const std::string& path);
double median(std::vector<double> v);
// "WxH" as two integers (nothing after them); none when the text is not of that form. Each
// flag checks its own bounds (view's --window, slice's --size).
std::optional<glm::ivec2> parseWidthHeight(const std::string& text);

}  // namespace volray
