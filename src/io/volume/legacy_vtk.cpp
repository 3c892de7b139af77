// Legacy VTK structured points (.vtk): vtkStructuredPointsReader only warns on a truncated
// file and returns garbage, so the header is read here and a BINARY file's length checked.
#include <vtkImageData.h>
#include <vtkStructuredPoints.h>
#include <vtkStructuredPointsReader.h>
#include <vtkStructuredPointsWriter.h>

#include <algorithm>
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

// Bytes of a legacy file's SCALARS type, 0 when it is not one volray reads.
std::size_t typeSize(const std::string& vtkName) {
  static const std::map<std::string, ScalarType> types = {
      {"unsigned_char", ScalarType::u8}, {"char", ScalarType::i8},
      {"signed_char", ScalarType::i8},   {"unsigned_short", ScalarType::u16},
      {"short", ScalarType::i16},        {"unsigned_int", ScalarType::u32},
      {"int", ScalarType::i32},          {"float", ScalarType::f32},
      {"double", ScalarType::f64}};
  auto it = types.find(vtkName);
  return it == types.end() ? 0 : bytesPerValue(it->second);
}

}  // namespace

// vtkStructuredPointsReader only warns on a truncated file and returns garbage: the header
// is read here, and a BINARY file's length checked against what it promises.
Volume readLegacyVtk(const std::string& path, const VolumeLoadOptions& options) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  std::getline(in, line);
  if (line.rfind("# vtk DataFile", 0) != 0)
    throw Error(path, "not a legacy VTK file (no \"# vtk DataFile\" line)");
  std::getline(in, line);  // title
  std::string format;
  std::getline(in, format);
  while (!format.empty() && std::isspace(static_cast<unsigned char>(format.back())))
    format.pop_back();
  if (format != "ASCII" && format != "BINARY")
    throw Error(path, "the format line is \"" + format + "\", not ASCII or BINARY");
  std::int64_t dims[3] = {0, 0, 0}, points = -1;
  std::string scalarType, word;
  int components = 1;
  bool structuredPoints = false;
  std::size_t headerEnd = 0;
  while (in >> word) {
    if (word == "DATASET") {
      in >> word;
      structuredPoints = word == "STRUCTURED_POINTS";
      if (!structuredPoints)
        throw Error(path, "holds a " + word + " dataset; volumes are STRUCTURED_POINTS");
    } else if (word == "DIMENSIONS") {
      in >> dims[0] >> dims[1] >> dims[2];
    } else if (word == "POINT_DATA") {
      in >> points;
    } else if (word == "SCALARS") {
      std::string rest;
      in >> word >> scalarType;
      std::getline(in, rest);
      std::istringstream r(rest);
      if (!(r >> components)) components = 1;
    } else if (word == "LOOKUP_TABLE") {
      in >> word;
      std::getline(in, word);
      headerEnd = std::size_t(in.tellg());
      break;
    }
    if (!in) break;
  }
  if (!structuredPoints) throw Error(path, "no DATASET STRUCTURED_POINTS");
  checkVoxelCount(path, dims[0], dims[1], dims[2]);
  if (points != dims[0] * dims[1] * dims[2])
    throw Error(path, "POINT_DATA " + std::to_string(points) + " does not match DIMENSIONS");
  if (typeSize(scalarType) == 0)
    throw Error(path, "unsupported SCALARS type \"" + scalarType + "\"");
  if (format == "BINARY" && headerEnd > 0) {
    std::uint64_t need = std::uint64_t(points) * typeSize(scalarType) * components;
    std::uint64_t have = fs::file_size(path) - headerEnd;
    if (have < need) {
      throwTruncated(path, need, have);
    }
  }
  if (format == "ASCII") {
    // vtkStructuredPointsReader leaves the voxels it did not find uninitialised: count them.
    std::uint64_t need = std::uint64_t(points) * std::uint64_t(components), have = 0;
    for (double value; have < need && in >> value;) ++have;
    if (have < need)
      throw Error(path, "holds " + std::to_string(have) + " values; its header declares " +
                            std::to_string(need));
  }
  vtkNew<vtkStructuredPointsReader> reader;
  Conversion conv;
  conv.component = options.component;
  return readWith(path, reader.Get(), conv);
}

bool writeLegacyVtk(const std::string& file, const Volume& v) {
  vtkNew<vtkStructuredPointsWriter> w;
  w->SetInputData(toImageData(v, true));
  w->SetFileName(file.c_str());
  w->SetFileTypeToBinary();
  return w->Write() == 1;
}

}  // namespace volray
