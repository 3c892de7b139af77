// DICOM objects vtk-dicom hands over in a shape other than the one they mean (io/volume/
// dicom.cpp reads the series): a multi-frame RT Dose, whose frames are slices at its
// GridFrameOffsetVector and come as vector components; a Siemens mosaic, slices tiled in
// one image, refused by name; a file it cannot read, named with its transfer syntax.
#pragma once

#include <string>

#include "core/volume.hpp"

class vtkDICOMMetaData;
class vtkImageData;

namespace volray {

// The TransferSyntaxUID of a file's meta group, read here (it is always explicit VR little
// endian); "" when there is none.
std::string transferSyntaxOf(const std::string& path);
// "Deflated Explicit VR Little Endian (1.2.840.10008.1.2.1.99)" for the common ones, else
// the UID.
std::string transferSyntaxName(const std::string& uid);

// Throws naming the file when ImageType holds MOSAIC.
void refuseMosaic(const std::string& path, vtkDICOMMetaData* meta);

// Whether the frames are slices at GridFrameOffsetVector (FrameIncrementPointer names it).
bool framesAreOffsets(vtkDICOMMetaData* meta);
// The frames, delivered as the components of one slice (`firstFrame`: the read's Volume,
// its in-plane geometry already in LPS), stacked along the normal at their offsets,
// DoseGridScaling applied (Gy when DoseUnits is GY).
Volume stackFrames(const std::string& path, vtkImageData* image, vtkDICOMMetaData* meta,
                   const Volume& firstFrame);

}  // namespace volray
