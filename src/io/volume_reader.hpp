// Reads every supported volume format into core::Volume, and writes the formats the tests
// round-trip. The only place that includes VTK headers (volume_reader.cpp). Headers are
// checked here before a VTK reader sees a file, since VTK's readers do not always check.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/volume.hpp"

namespace volray {

// The layout of a headerless raw file (--raw-dims, --raw-type, --raw-spacing, --raw-endian).
struct RawLayout {
  glm::ivec3 dims{0};
  ScalarType type = ScalarType::u8;
  glm::dvec3 spacing{1.0};
  bool bigEndian = false;
  std::size_t headerBytes = 0;
};

// Which component of a multi-component file is the scalar field: an index, or the
// magnitude (Euclidean length) of all of them. Not `given`: component 0, with a warning.
struct ComponentChoice {
  int index = 0;
  bool magnitude = false;
  bool given = false;
  ComponentChoice() = default;
  ComponentChoice(int i) : index(i), given(true) {}  // NOLINT: an index is a choice
  static ComponentChoice length() {
    ComponentChoice c;
    c.magnitude = c.given = true;
    return c;
  }
};

struct VolumeLoadOptions {
  ComponentChoice component;     // of a multi-component file
  std::optional<int> frame;      // of a 4D NIfTI (time point); none: the first, with a warning
  std::optional<RawLayout> raw;  // read the file as raw voxels with this layout
  std::string series;            // DICOM: the SeriesInstanceUID to read from a folder
};

struct DicomSeries {
  std::string uid, modality, description;
  int files = 0;
};
// The series in a DICOM folder (vtk-dicom's vtkDICOMDirectory), for `volray info`.
std::vector<DicomSeries> listDicomSeries(const std::string& folder);
// Writes `volume` as a DICOM series (CT, int16 with the given rescale), one file a slice,
// named PREFIX0000.dcm, PREFIX0001.dcm, ... in `folder`; returns its SeriesInstanceUID.
std::string writeDicomSeries(const std::string& folder, const std::string& prefix,
                             const Volume& volume, double rescaleSlope = 1,
                             double rescaleIntercept = -1024);

// .vti, legacy .vtk (structured points), .nii / .nii.gz, .mha / .mhd, .nrrd / .nhdr, a
// DICOM series (a folder, or any one file of it), and raw files given a layout. World coordinates
// are LPS (DICOM's and ITK's patient frame): NIfTI's RAS, and NRRD's when its space says so, are
// converted; files that state no frame
// (.vti, .vtk, raw) are taken as LPS. Throws Error naming the file and what is wrong.
Volume readVolume(const std::string& path, const VolumeLoadOptions& options = {});
// .vti, .vtk, .nii / .nii.gz, .mha / .mhd; values are written in the volume's storedType.
void writeVolume(const std::string& path, const Volume& volume);

// A .vti whose appended data is laid out as asked (writeVolume takes VTK's defaults):
// base64 or raw, zlib-compressed or not. For the reader's tests of each layout.
struct VtiLayout {
  bool base64 = true;
  bool compressed = true;
};
void writeVtiWithLayout(const std::string& path, const Volume& volume, VtiLayout layout);

std::vector<std::string> supportedVolumeExtensions();

}  // namespace volray
