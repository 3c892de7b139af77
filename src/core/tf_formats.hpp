// Transfer-function interchange: ParaView's colour-map / opacity preset JSON (RGBPoints,
// Points) and 3D Slicer's volume property (.vp) files. Neither stores the opacity unit
// distance, so imports take VTK's default of 1 mm.
#pragma once

#include <string>

#include "core/enum_names.hpp"
#include "core/transfer_function.hpp"

namespace volray {

enum class TfFormat { volray, paraview, slicer };
inline constexpr EnumName<TfFormat> kTfFormatNames[] = {
    {TfFormat::volray, "volray"}, {TfFormat::paraview, "paraview"}, {TfFormat::slicer, "slicer"}};
constexpr std::span<const EnumName<TfFormat>> enumNames(TfFormat) {
  return kTfFormatNames;
}

// ParaView: one preset object, or an array of them (the first is taken). Opacity points
// are (x, a, midpoint, sharpness); only ParaView's linear segments (0.5, 0) are exact,
// others are refused with the point's index. A colour map with no Points gets ParaView's
// default opacity: a linear ramp from 0 to 1 over the colour range.
TransferFunction readParaViewPreset(const Json& json, const std::string& source);
Json writeParaViewPreset(const TransferFunction& tf, const std::string& name);

// Slicer .vp: interpolation, shade, diffuse, ambient, specular, power, then the scalar
// opacity, gradient opacity and colour functions, each "count v1 v2 ...". The shading
// values and the gradient opacity are not part of a 1D TF and are not imported.
TransferFunction readSlicerVolumeProperty(const std::string& text, const std::string& source);
std::string writeSlicerVolumeProperty(const TransferFunction& tf);

// Reads any of the three by content: ".vp" files as Slicer, JSON with RGBPoints (or an
// array) as ParaView, else volray's own object.
TransferFunction readTransferFunctionFile(const std::string& path, bool* normalized = nullptr);
void writeTransferFunctionFile(const std::string& path, const TransferFunction& tf,
                               TfFormat format);

}  // namespace volray
