// Image files through OpenImageIO (CONTRACT §5): 8-bit PNG and 16-bit TIFF hold RGB quantised
// as floor(N * clamp(L, 0, 1) + 0.5); EXR holds float RGBA (L unclamped, and alpha).
#pragma once

#include <string>

#include "core/file_write.hpp"
#include "core/image.hpp"

namespace volray {

// Writes to a temporary file beside `path` and renames it, so a failure leaves nothing.
// `description` (the frame's JSON: what the image means, and what --max-error achieved)
// goes into the file's ImageDescription (PNG text chunk, TIFF tag, EXR attribute).
// `alongside` (core/file_write.hpp) runs once the image is whole, before its rename.
void writeImage(const std::string& path, const Image& image, const std::string& description = "",
                const Alongside& alongside = {});
// Whether `path` starts with the PNG signature and ends with an IEND chunk.
bool isWholePng(const std::string& path);
// Any format OpenImageIO reads; RGB(A) as floats in [0, 1] for integer formats.
Image readImage(const std::string& path);
// The file's ImageDescription ("" when it has none).
std::string readImageDescription(const std::string& path);

}  // namespace volray
