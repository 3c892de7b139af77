// Reads every supported volume format into core::Volume, and writes the formats the tests
// round-trip. The only place that includes VTK headers (volume_reader.cpp). Headers are
// checked here before a VTK reader sees a file, since VTK's readers do not always check.
#pragma once

#include <string>
#include <vector>

#include "core/volume.hpp"

namespace volray {

// .vti, .nii / .nii.gz, .mha / .mhd. Throws Error naming the file and what is wrong.
Volume readVolume(const std::string& path);
// The same formats; values are written in the volume's storedType.
void writeVolume(const std::string& path, const Volume& volume);

std::vector<std::string> supportedVolumeExtensions();

}  // namespace volray
