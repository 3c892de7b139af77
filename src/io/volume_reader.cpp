// The dispatcher: which reader or writer a path takes (one table of extensions, also what
// --help, `info` and the fuzz target list), the checks every file gets first, and the one
// Volume::finalize of a load. The formats themselves live in src/io/volume/.
#include "io/volume_reader.hpp"

#include <filesystem>
#include <fstream>

#include "core/error.hpp"
#include "core/file_write.hpp"
#include "io/volume/formats.hpp"
#include "io/volume/guards.hpp"
#include "io/volume/vtk_bridge.hpp"

namespace fs = std::filesystem;

namespace volray {

namespace {

using Reader = Volume (*)(const std::string&, const VolumeLoadOptions&);
using Writer = bool (*)(const std::string&, const Volume&);

struct Format {
  const char* extension;
  Reader read;
  Writer write;  // nullptr: no writer (NRRD), or a writer of its own (MetaImage)
};

// Longer extensions first, so that ".nii.gz" is not taken for something else.
const Format kFormats[] = {
    {".vti", readVti, writeVti},
    {".vtk", readLegacyVtk, writeLegacyVtk},
    {".nii", readNifti, writeNifti},
    {".nii.gz", readNifti, writeNifti},
    {".mha", readMetaImage, nullptr},
    {".mhd", readMetaImage, nullptr},
    {".nrrd", readNrrd, nullptr},
    {".nhdr", readNrrd, nullptr},
    {".mnc", readMinc, nullptr},
    // NIfTI-1 / NIfTI-2 pairs and Analyze 7.5: NAME.hdr with NAME.img (either name).
    {".hdr", readNifti, nullptr},
    {".img", readNifti, nullptr},
    {".hdr.gz", readNifti, nullptr},
    {".img.gz", readNifti, nullptr},
};

const Format& formatOf(const std::string& path) {
  for (const Format& f : kFormats)
    if (endsWith(path, f.extension)) return f;
  std::string list;
  for (const auto& e : supportedVolumeExtensions()) list += (list.empty() ? "" : ", ") + e;
  throw Error(path, "unsupported volume format (expected one of " + list + ")");
}

Volume readFile(const std::string& path, const VolumeLoadOptions& options) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) return readDicom(path, options);
  requireRegularFile(path, "a volume");  // also: no such file, a link loop, a name too long
  if (fs::file_size(path, ec) == 0) throw Error(path, "the file is empty");
  if (!std::ifstream(path).good()) throw Error(path, "cannot be opened for reading");
  if (options.component.index < 0) throw Error(path, "the component index must not be negative");
  if (options.frame && *options.frame < 0) throw Error(path, "the frame must not be negative");
  if (options.raw) return readRaw(path, *options.raw);
  if (endsWith(path, ".dcm") || hasDicomMagic(path)) return readDicom(path, options);
  if (!options.series.empty())
    throw Error("--series", "picks a DICOM series; " + path + " is not DICOM");
  return formatOf(path).read(path, options);
}

}  // namespace

std::vector<std::string> supportedVolumeExtensions() {
  std::vector<std::string> out;
  for (const Format& f : kFormats) out.emplace_back(f.extension);
  return out;
}

Volume readVolume(const std::string& path, const VolumeLoadOptions& options) {
  quietVtk();
  try {
    Volume v = readFile(path, options);
    // Only 4D NIfTI has time points; --frame on any other file is no silent frame 0.
    if (options.frame && *options.frame >= v.frames)
      throw Error(path, "has " + std::to_string(v.frames) + " time point(s); frame " +
                            std::to_string(*options.frame) + " does not exist");
    v.finalize(path);  // once, after the reader has set the geometry the file states
    return v;
  } catch (const std::bad_alloc&) {
    throw Error(path, "not enough memory to read this volume");
  }
}

void writeVolume(const std::string& path, const Volume& v) {
  quietVtk();
  const Format& format = formatOf(path);
  if (format.read == readNrrd) throw Error(path, "VTK has no NRRD writer");
  if (format.read == readMetaImage) return writeMetaImage(path, v);
  writeThroughTemporary(path, [&](const std::string& tmp) {
    if (!format.write(tmp, v)) throw Error(path, "could not write the volume");
  });
}

}  // namespace volray
