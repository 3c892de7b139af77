// The flags that set a Scene's fields, shared by render, reference and bench: a scene file
// (or a volume and defaults), then these flags, in one place (sceneFromFlags).
#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/scene.hpp"
#include "io/volume_reader.hpp"

namespace volray {

// How the volume file is read: a component of a multi-component file, or a raw layout.
struct VolumeFlags {
  int component = 0;
  std::optional<std::string> rawDims, rawType, rawSpacing;
  std::string rawEndian = "little";
  std::string series;  // DICOM SeriesInstanceUID
};
void addVolumeFlags(CLI::App* sub, VolumeFlags& f);
VolumeLoadOptions loadOptionsFromFlags(const VolumeFlags& f);
// readVolume with these flags; the reader's warnings go to stderr, one line each.
Volume loadVolume(const std::string& path, const VolumeFlags& f);

struct SceneFlags {
  std::string input, sceneFile;
  std::optional<std::string> size, tf, background, textureFormat, interpolation, classification,
      preintegrationMethod, blend, shading, gradient;
  std::optional<int> preintegrationSize;
  std::optional<double> iso, step, azimuth, elevation, termination;
  bool jitter = false;
  VolumeFlags volume;
};

void addSceneFlags(CLI::App* sub, SceneFlags& f);
Scene sceneFromFlags(const SceneFlags& f);

// Throws unless `path` ends in .png, .tif, .tiff or .exr and its folder exists.
void checkOutputPath(const std::string& path);
double median(std::vector<double> v);

}  // namespace volray
