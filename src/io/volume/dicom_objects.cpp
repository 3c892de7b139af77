// DICOM objects that vtk-dicom hands over in a shape other than the one they mean, and the
// files it cannot read at all, told apart (io/volume/dicom_objects.hpp).
#include "io/volume/dicom_objects.hpp"

#include <vtkDICOMDictHash.h>
#include <vtkDICOMMetaData.h>
#include <vtkDICOMTag.h>
#include <vtkDICOMValue.h>
#include <vtkImageData.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "core/error.hpp"
#include "io/volume/guards.hpp"
#include "io/volume/vtk_bridge.hpp"

namespace volray {

std::string transferSyntaxOf(const std::string& path) {
  // The file meta group (PS3.10 7.1): explicit VR little endian after the 128-byte preamble
  // and "DICM", elements (group, element, VR, length, value) until the group leaves 0002.
  std::ifstream in(path, std::ios::binary);
  in.seekg(132);
  for (int n = 0; n < 64 && in; ++n) {
    unsigned char h[8];
    if (!in.read(reinterpret_cast<char*>(h), 8)) break;
    unsigned group = h[0] | h[1] << 8, element = h[2] | h[3] << 8;
    if (group != 0x0002) break;
    std::string vr(reinterpret_cast<char*>(h + 4), 2);
    std::uint32_t length = h[6] | h[7] << 8;
    if (vr == "OB" || vr == "OW" || vr == "OF" || vr == "SQ" || vr == "UT" || vr == "UN") {
      unsigned char l[4];
      if (!in.read(reinterpret_cast<char*>(l), 4)) break;
      length = l[0] | l[1] << 8 | l[2] << 16 | std::uint32_t(l[3]) << 24;
    }
    if (length > 1024) break;
    std::string value(length, '\0');
    if (!in.read(value.data(), length)) break;
    if (element == 0x0010) {
      while (!value.empty() && (value.back() == '\0' || value.back() == ' ')) value.pop_back();
      return printable(value);
    }
  }
  return "";
}

std::string transferSyntaxName(const std::string& uid) {
  struct Known {
    const char *uid, *name;
  };
  static const Known known[] = {{"1.2.840.10008.1.2", "Implicit VR Little Endian"},
                                {"1.2.840.10008.1.2.1", "Explicit VR Little Endian"},
                                {"1.2.840.10008.1.2.1.99", "Deflated Explicit VR Little Endian"},
                                {"1.2.840.10008.1.2.2", "Explicit VR Big Endian"},
                                {"1.2.840.10008.1.2.5", "RLE Lossless"},
                                {"1.2.840.10008.1.2.4.50", "JPEG Baseline"},
                                {"1.2.840.10008.1.2.4.70", "JPEG Lossless"},
                                {"1.2.840.10008.1.2.4.80", "JPEG-LS Lossless"},
                                {"1.2.840.10008.1.2.4.90", "JPEG 2000 Lossless"},
                                {"1.2.840.10008.1.2.4.91", "JPEG 2000"}};
  for (const Known& k : known)
    if (uid == k.uid) return std::string(k.name) + " (" + uid + ")";
  return uid.empty() ? "unknown" : uid;
}

void refuseMosaic(const std::string& path, vtkDICOMMetaData* meta) {
  if (!meta) return;
  const vtkDICOMValue& type = meta->Get(0, DC::ImageType);  // the first file's
  for (std::size_t i = 0; i < type.GetNumberOfValues(); ++i) {
    if (type.GetString(i) != "MOSAIC") continue;
    // Siemens' private NumberOfImagesInMosaic (0019,100A), when the block is where it
    // usually is.
    const vtkDICOMValue& count = meta->Get(0, vtkDICOMTag(0x0019, 0x100A));
    std::string images = count.GetNumberOfValues() ? count.AsString() + " slices" : "its slices";
    throw Error(path, "a Siemens mosaic (ImageType MOSAIC: " + images + " tiled in each " +
                          meta->Get(0, DC::Columns).AsString() + " x " +
                          meta->Get(0, DC::Rows).AsString() +
                          " image): volray does not unpack mosaics; convert the series with "
                          "dcm2niix, or read it with nibabel and pass the array");
  }
}

bool framesAreOffsets(vtkDICOMMetaData* meta) {
  const vtkDICOMValue& pointer = meta->Get(DC::FrameIncrementPointer);
  return pointer.GetNumberOfValues() > 0 &&
         pointer.GetTag(0) == vtkDICOMTag(DC::GridFrameOffsetVector) &&
         meta->Get(DC::GridFrameOffsetVector).GetNumberOfValues() > 1;
}

Volume stackFrames(const std::string& path, vtkImageData* image, vtkDICOMMetaData* meta,
                   const Volume& firstFrame) {
  const vtkDICOMValue& offsets = meta->Get(DC::GridFrameOffsetVector);
  int frames = int(offsets.GetNumberOfValues());
  if (image->GetNumberOfScalarComponents() != frames || firstFrame.dims.z != 1)
    throw Error(path, "a multi-frame object of " + std::to_string(frames) +
                          " frames at GridFrameOffsetVector came as " +
                          std::to_string(image->GetNumberOfScalarComponents()) + " components of " +
                          std::to_string(firstFrame.dims.z) + " slices");
  Volume v = firstFrame;
  v.dims.z = frames;
  v.components = 1, v.componentShown = 0;
  v.warnings.clear();
  std::vector<float>& dose = v.values.held();
  dose.assign(v.voxelCount(), 0.0f);
  v.codes.clear();
  std::size_t plane = std::size_t(v.dims.x) * v.dims.y;
  // DoseGridScaling (PS3.3 C.8.8.3): stored value x scaling = dose.
  double scaling = meta->Get(DC::DoseGridScaling).GetNumberOfValues()
                       ? meta->Get(DC::DoseGridScaling).GetDouble(0)
                       : 1.0;
  if (!(scaling > 0) || !std::isfinite(scaling))
    throw Error(path, "DoseGridScaling " + readable(scaling) + " is not a positive number");
  for (int k = 0; k < frames; ++k) {
    Conversion conv;
    conv.component = ComponentChoice(k);
    Volume frame = fromImageData(path, image, conv);
    for (std::size_t n = 0; n < plane; ++n)
      dose[std::size_t(k) * plane + n] = float(frame.value(n) * scaling);
  }
  // The frames stack along the slice normal at offsets from the first (PS3.3 C.8.8.3.2:
  // relative to ImagePositionPatient when the first is 0, else absolute; either way the
  // first frame is at the position).
  std::vector<double> at;
  for (int k = 0; k < frames; ++k) at.push_back(offsets.GetDouble(k) - offsets.GetDouble(0));
  double step = at[1];
  if (!(std::abs(step) > 0) || !std::isfinite(step))
    throw Error(path, "GridFrameOffsetVector does not advance: frames 0 and 1 at one offset");
  for (int k = 2; k < frames; ++k)
    if (std::abs(at[k] - at[k - 1] - step) > 0.01 * std::abs(step)) {
      std::ostringstream s;
      s << path << ": frames " << k - 1 << " and " << k << " are " << at[k] - at[k - 1]
        << " mm apart where the grid's spacing is " << step << " mm (uneven GridFrameOffsetVector)";
      v.warnings.push_back(s.str());
    }
  glm::dvec3 normal = glm::normalize(glm::cross(v.direction[0], v.direction[1]));
  v.spacing.z = std::abs(step);
  v.direction[2] = step > 0 ? normal : -normal;
  std::string units = meta->Get(DC::DoseUnits).AsString();
  if (units == "GY") v.units = "Gy";
  v.storedType = ScalarType::f32;
  return v;
}

}  // namespace volray
