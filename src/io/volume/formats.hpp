// The readers and writers, one file per format (src/io/volume/*.cpp), behind the dispatcher
// in io/volume_reader.cpp. Each checks its header against the file before a VTK reader
// sees it. Readers return a Volume that readVolume finalizes once; writers write `file`
// directly (the dispatcher makes it a temporary and renames it).
#pragma once

#include <string>

#include "io/volume_reader.hpp"

namespace volray {

Volume readVti(const std::string& path, const VolumeLoadOptions& options);
bool writeVti(const std::string& file, const Volume& v);

Volume readLegacyVtk(const std::string& path, const VolumeLoadOptions& options);
bool writeLegacyVtk(const std::string& file, const Volume& v);

Volume readNifti(const std::string& path, const VolumeLoadOptions& options);
bool writeNifti(const std::string& file, const Volume& v);

Volume readMetaImage(const std::string& path, const VolumeLoadOptions& options);
// Writes in place (vtkMetaImageWriter derives its .raw name from the file name).
void writeMetaImage(const std::string& path, const Volume& v);

Volume readNrrd(const std::string& path, const VolumeLoadOptions& options);

Volume readMinc(const std::string& path, const VolumeLoadOptions& options);

Volume readRaw(const std::string& path, const RawLayout& raw);

bool hasDicomMagic(const std::string& path);
Volume readDicom(const std::string& path, const VolumeLoadOptions& options);

}  // namespace volray
