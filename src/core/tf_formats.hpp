// Transfer-function interchange: ParaView's colour-map / opacity preset JSON (RGBPoints,
// Points) and 3D Slicer's volume property (.vp) files. Neither stores the opacity unit
// distance, so imports take VTK's default of 1 mm.
#pragma once

#include <string>

#include "core/enum_names.hpp"
#include "core/settings.hpp"
#include "core/transfer_function.hpp"

namespace volray {

enum class TfFormat { volray, paraview, slicer, slicerJson };
inline constexpr EnumName<TfFormat> kTfFormatNames[] = {{TfFormat::volray, "volray"},
                                                        {TfFormat::paraview, "paraview"},
                                                        {TfFormat::slicer, "slicer"},
                                                        {TfFormat::slicerJson, "slicer-json"}};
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
// opacity, gradient opacity and colour functions, each "count v1 v2 ...". The shade flag
// and coefficients are the preset's technique, as Slicer applies them: `technique` gets
// Blinn-Phong with them when the flag is 1, no shading when it is 0 (CONTRACT §6: a scene
// that sets render.shading overrides it). The gradient opacity is not imported.
TransferFunction readSlicerVolumeProperty(const std::string& text, const std::string& source,
                                          std::optional<Shading>* technique = nullptr);
// `technique`: the shade flag and coefficients to write (none: unshaded, VTK's defaults).
std::string writeSlicerVolumeProperty(const TransferFunction& tf,
                                      const Shading* technique = nullptr);

// Slicer's .vp.json (since Slicer 5.9; volume-property-schema v1): the first volume
// property's first component: its rgbTransferFunction and scalarOpacity points
// ({x, color} and {x, y}; a midpoint other than 0.5 or a sharpness other than 0 is refused
// as for ParaView), its scalarOpacityUnitDistance (the TF's unit distance), and its shade
// flag and lighting as the technique, as for .vp. The gradient opacity is not imported.
TransferFunction readSlicerVolumePropertyJson(const Json& json, const std::string& source,
                                              std::optional<Shading>* technique = nullptr);
Json writeSlicerVolumePropertyJson(const TransferFunction& tf, const Shading* technique = nullptr);

// The format a file name asks for: ".vp" Slicer, ".vp.json" Slicer's JSON; none otherwise.
std::optional<TfFormat> tfFormatOfPath(const std::string& path);

// Reads any of the four by content: ".vp" files as Slicer, JSON with "volumeProperties" as
// Slicer's JSON, with RGBPoints (or an array) as ParaView, else volray's own object.
// `technique`: a Slicer file's shading (other formats carry none).
TransferFunction readTransferFunctionFile(const std::string& path, bool* normalized = nullptr,
                                          std::optional<Shading>* technique = nullptr);
void writeTransferFunctionFile(const std::string& path, const TransferFunction& tf, TfFormat format,
                               const Shading* technique = nullptr);

}  // namespace volray
