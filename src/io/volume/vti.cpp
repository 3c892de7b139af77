// VTK XML image data (.vti).
#include <vtkImageData.h>
#include <vtkXMLImageDataReader.h>
#include <vtkXMLImageDataWriter.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "core/error.hpp"
#include "io/volume/formats.hpp"
#include "io/volume/guards.hpp"
#include "io/volume/vtk_bridge.hpp"

namespace fs = std::filesystem;

namespace volray {

namespace {

// The value of attribute `name` in the element text `element`, or "" when absent.
std::string attribute(const std::string& element, const std::string& name) {
  std::string key = " " + name + "=\"";
  auto at = element.find(key);
  if (at == std::string::npos) return "";
  auto end = element.find('"', at + key.size());
  return end == std::string::npos ? "" : element.substr(at + key.size(), end - at - key.size());
}

// A DataArray's integer attribute `key` (`fallback` when absent): digits only, at most `limit`.
std::uint64_t countAttribute(const std::string& path, const std::string& array,
                             const std::string& key, std::uint64_t fallback, std::uint64_t limit) {
  std::string text = attribute(array, key);
  if (text.empty()) return fallback;
  auto refuse = [&] {
    throw Error(path, "a DataArray's " + key + " \"" + printable(text) +
                          "\" is not a whole number up to " + std::to_string(limit));
  };
  std::uint64_t v = 0;
  for (char c : text) {
    if (c < '0' || c > '9') refuse();
    v = v * 10 + std::uint64_t(c - '0');  // v <= limit before: no overflow for limit < 2^60
    if (v > limit) refuse();
  }
  return v;
}

std::uint64_t scalarBytes(const std::string& path, const std::string& type) {
  static const std::map<std::string, std::uint64_t> sizes = {
      {"Int8", 1},   {"UInt8", 1}, {"Int16", 2},  {"UInt16", 2},  {"Int32", 4},
      {"UInt32", 4}, {"Int64", 8}, {"UInt64", 8}, {"Float32", 4}, {"Float64", 8}};
  auto it = sizes.find(type);
  if (it == sizes.end()) throw Error(path, "a DataArray has the unknown type \"" + type + "\"");
  return it->second;
}

std::string decodeBase64(const std::string& text) {
  static const std::string digits =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  std::uint32_t bits = 0;
  int count = 0;
  for (char c : text) {
    auto d = digits.find(c);
    if (d == std::string::npos) break;  // '=' padding or the end
    bits = (bits << 6) | std::uint32_t(d);
    if ((count += 6) >= 8) out.push_back(char((bits >> (count -= 8)) & 0xFF));
  }
  return out;
}

// The appended data ends before the closing tag: its last occurrence, in the file's last
// 4 KiB (after the data, only whitespace and the closing tags follow).
std::uint64_t appendedDataEnd(const std::string& path) {
  std::uint64_t fileSize = fs::file_size(path);
  std::uint64_t tailStart = fileSize > 4096 ? fileSize - 4096 : 0;
  std::ifstream in(path, std::ios::binary);
  in.seekg(std::streamoff(tailStart));
  std::string tail((std::istreambuf_iterator<char>(in)), {});
  auto close = tail.rfind("</AppendedData>");
  if (close == std::string::npos) throw Error(path, "no </AppendedData> after the appended data");
  return tailStart + close;
}

// Inline arrays (format="binary", base64 in the element, or "ascii"), checked against the
// extent before VTK reads them: VTK fills what a cut array lacks with zeros, with no error.
// An uncompressed binary array's characters must decode to its header and every byte of
// the extent's voxels x components; an ascii array must hold as many numbers. (A
// compressed inline array's blocks are checked by the decompressor, which fails on a cut.)
void checkInlineData(const std::string& path, std::uint64_t voxels) {
  std::ifstream in(path, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  const std::string vtkFile = text.substr(0, text.find('>', text.find("<VTKFile")));
  const std::uint64_t headerBytes = attribute(vtkFile, "header_type") == "UInt64" ? 8 : 4;
  const bool compressed = !attribute(vtkFile, "compressor").empty();
  // The point data's arrays hold a value per voxel (cell and field data hold other counts).
  const auto pointData = text.find("<PointData"), pointDataEnd = text.find("</PointData>");
  if (pointData == std::string::npos || pointDataEnd == std::string::npos) return;
  for (auto at = text.find("<DataArray", pointData); at != std::string::npos && at < pointDataEnd;
       at = text.find("<DataArray", at + 1)) {
    const auto tagEnd = text.find('>', at);
    if (tagEnd == std::string::npos) break;
    const std::string array = text.substr(at, tagEnd - at);
    const std::string format = attribute(array, "format");
    if (format != "binary" && format != "ascii") continue;
    if (array.back() == '/') continue;  // an empty element: VTK refuses it itself
    const auto close = text.find("</DataArray>", tagEnd);
    if (close == std::string::npos)
      throw Error(path, "a DataArray has no </DataArray>: the file is cut");
    const std::string name = attribute(array, "Name");
    std::uint64_t components = countAttribute(path, array, "NumberOfComponents", 1, 1 << 20);
    const std::uint64_t values = voxels * components;
    const std::uint64_t need = values * scalarBytes(path, attribute(array, "type"));
    std::uint64_t held = 0;
    if (format == "ascii") {
      std::istringstream numbers(text.substr(tagEnd + 1, close - tagEnd - 1));
      for (std::string token; held < values && numbers >> token;) ++held;
      if (held < values)
        throw Error(path, "DataArray \"" + name + "\" holds " + std::to_string(held) +
                              " numbers; its extent needs " + std::to_string(values));
    } else if (!compressed) {
      std::uint64_t chars = 0;
      for (std::size_t k = tagEnd + 1; k < close; ++k)
        chars +=
            std::isalnum(static_cast<unsigned char>(text[k])) || text[k] == '+' || text[k] == '/';
      held = chars * 6 / 8;  // the bytes those base64 characters decode to
      // (2 bytes of slack: a header encoded apart from the data pads its own group.)
      if (held + 2 < headerBytes + need)
        throw Error(path, "truncated: DataArray \"" + name + "\" decodes to " +
                              std::to_string(held) + " bytes; its header and extent need " +
                              std::to_string(headerBytes + need));
    }
  }
}

// What the appended data's headers declare, checked against the file before VTK reads it:
// VTK reads an appended block cut short as zeros, with no error. Per DataArray with
// format="appended": the block header (header_type, UInt32 by default) gives the bytes of
// an uncompressed array, or a compressed one's blocks; those must be the extent's voxels x
// components x type size, and the file must hold every byte of the block (base64: every
// character).
void checkAppendedData(const std::string& path, const std::string& head, std::uint64_t voxels) {
  auto appended = head.find("<AppendedData");
  if (appended == std::string::npos) return;  // inline arrays: VTK checks their length
  std::string element = head.substr(appended, head.find('>', appended) - appended);
  bool base64 = attribute(element, "encoding") != "raw";
  auto marker = head.find('_', appended + element.size());
  if (marker == std::string::npos) throw Error(path, "AppendedData has no '_' before its data");
  const std::string vtkFile = head.substr(0, head.find('>', head.find("<VTKFile")));
  std::string headerType = attribute(vtkFile, "header_type");
  const std::uint64_t hs = headerType == "UInt64" ? 8 : 4;
  if (!headerType.empty() && headerType != "UInt64" && headerType != "UInt32")
    throw Error(path, "header_type \"" + headerType + "\" is not UInt32 or UInt64");
  bool compressed = !attribute(vtkFile, "compressor").empty();
  const std::uint64_t start = marker + 1;
  const std::uint64_t fileSize = appendedDataEnd(path);
  auto cutShort = [&](const std::string& name, std::uint64_t end) {
    throw Error(path, "truncated: DataArray \"" + name + "\"'s appended block ends at byte " +
                          std::to_string(end) + ", the data at " + std::to_string(fileSize));
  };

  // n header integers of the block at `offset` (base64: decoded from its own group).
  auto readHeader = [&](const std::string& name, std::uint64_t offset, std::uint64_t n) {
    std::uint64_t bytes = n * hs, chars = base64 ? 4 * ((bytes + 2) / 3) : bytes;
    if (start + offset + chars > fileSize) cutShort(name, start + offset + chars);
    std::ifstream in(path, std::ios::binary);
    in.seekg(std::streamoff(start + offset));
    std::string raw(chars, '\0');
    in.read(raw.data(), std::streamsize(chars));
    if (base64) raw = decodeBase64(raw);
    if (raw.size() < bytes) cutShort(name, start + offset + chars);
    std::vector<std::uint64_t> values(n);
    for (std::uint64_t i = 0; i < n; ++i) {
      std::uint64_t v = 0;
      for (std::uint64_t b = 0; b < hs; ++b)
        v |= std::uint64_t(std::uint8_t(raw[i * hs + b])) << (8 * b);
      values[i] = v;  // little-endian: VTK writes the header in the file's byte order, and
    }                 // readVti refuses big-endian files before this
    return std::make_pair(values, chars);
  };
  for (auto at = head.find("<DataArray"); at != std::string::npos && at < appended;
       at = head.find("<DataArray", at + 1)) {
    std::string array = head.substr(at, head.find('>', at) - at);
    if (attribute(array, "format") != "appended") continue;
    std::string name = attribute(array, "Name");
    // 2^20 components of 8 bytes over at most 2^32 voxels still fit 64 bits.
    std::uint64_t components = countAttribute(path, array, "NumberOfComponents", 1, 1 << 20);
    const std::uint64_t need = voxels * components * scalarBytes(path, attribute(array, "type"));
    std::uint64_t offset = countAttribute(path, array, "offset", 0, fileSize);
    std::uint64_t declared = 0, payload = 0, headerChars = 0;
    if (!compressed) {
      auto [h, chars] = readHeader(name, offset, 1);
      declared = payload = h[0];
      headerChars = chars;
    } else {
      auto [first, chars0] = readHeader(name, offset, 3);  // blocks, block size, last block's size
      if (first[0] > need + 1)
        throw Error(path, "DataArray \"" + name + "\": its header declares " +
                              std::to_string(first[0]) + " compressed blocks");
      auto [h, chars] = readHeader(name, offset, 3 + first[0]);
      declared = first[0] == 0 ? 0 : (first[0] - 1) * first[1] + (first[2] ? first[2] : first[1]);
      for (std::uint64_t b = 0; b < first[0]; ++b) payload += h[3 + b];
      headerChars = chars;
    }
    if (declared != need)
      throw Error(path, "DataArray \"" + name + "\" declares " + std::to_string(declared) +
                            " bytes; its extent needs " + std::to_string(need));
    std::uint64_t payloadChars = base64 ? 4 * ((payload + 2) / 3) : payload;
    std::uint64_t end = start + offset + headerChars + payloadChars;
    if (end > fileSize) cutShort(name, end);
  }
}

}  // namespace

Volume readVti(const std::string& path, const VolumeLoadOptions& options) {
  std::string head = readPrefix(path, 4096);
  if (head.find("<VTKFile") == std::string::npos)
    throw Error(path, "not a VTK XML file (no <VTKFile> element)");
  if (head.find("type=\"ImageData\"") == std::string::npos)
    throw Error(path, "not a VTK XML image (.vti files hold ImageData)");
  auto at = head.find("WholeExtent=\"");
  if (at == std::string::npos) throw Error(path, "no WholeExtent in the ImageData element");
  std::istringstream ext(head.substr(at + 13));
  std::int64_t e[6];
  for (auto& x : e)
    if (!(ext >> x)) throw Error(path, "WholeExtent is not six integers");
  checkVoxelCount(path, e[1] - e[0] + 1, e[3] - e[2] + 1, e[5] - e[4] + 1);
  // The geometry as written: VTK's reader replaces a number it cannot read (NaN, text) by
  // its default (spacing 1, origin 0, identity) without a word.
  std::string image = head.substr(head.find("<ImageData"));
  image = image.substr(0, image.find('>'));
  for (auto [name, count] : {std::pair{"Spacing", 3}, {"Origin", 3}, {"Direction", 9}})
    if (image.find(std::string(" ") + name + "=\"") != std::string::npos)
      headerNumbers(path, name, attribute(image, name), std::size_t(count));
  // One piece covering the whole extent: VTK leaves the voxels outside a smaller piece
  // uninitialised.
  auto piece = head.find("<Piece", at);
  if (piece != std::string::npos) {
    auto pe = head.find("Extent=\"", piece);
    std::istringstream pext(pe == std::string::npos ? "" : head.substr(pe + 8));
    for (std::int64_t x : e) {
      std::int64_t y = 0;
      if (!(pext >> y) || y != x)
        throw Error(path,
                    "its Piece extent is not its WholeExtent (pieces that do not cover the "
                    "whole image are not supported)");
    }
  }

  const std::uint64_t voxels = std::uint64_t(e[1] - e[0] + 1) * std::uint64_t(e[3] - e[2] + 1) *
                               std::uint64_t(e[5] - e[4] + 1);
  if (head.find("byte_order=\"BigEndian\"") == std::string::npos) {
    if (head.find("<AppendedData") == std::string::npos)
      checkInlineData(path, voxels);
    else
      checkAppendedData(path, head, voxels);
  }

  vtkNew<vtkXMLImageDataReader> reader;
  Conversion conv;
  conv.component = options.component;
  return readWith(path, reader.Get(), conv);
}

bool writeVti(const std::string& file, const Volume& v) {
  vtkNew<vtkXMLImageDataWriter> w;
  w->SetInputData(toImageData(v, true));
  w->SetFileName(file.c_str());
  return w->Write() == 1;
}

void writeVtiWithLayout(const std::string& path, const Volume& v, VtiLayout layout) {
  vtkNew<vtkXMLImageDataWriter> w;
  w->SetInputData(toImageData(v, true));
  w->SetFileName(path.c_str());
  w->SetDataModeToAppended();
  w->SetEncodeAppendedData(layout.base64 ? 1 : 0);
  if (layout.compressed)
    w->SetCompressorTypeToZLib();
  else
    w->SetCompressorTypeToNone();
  if (w->Write() != 1) throw Error(path, "VTK's writer failed");
}

}  // namespace volray
