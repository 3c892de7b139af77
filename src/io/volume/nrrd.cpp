// NRRD (.nrrd, .nhdr): the header is read here (vtkNrrdReader never returns on a NUL in it),
// and the geometry taken from it: the reader ignores the sign of "space directions".
#include <vtkImageData.h>
#include <vtkNrrdReader.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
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

struct NrrdHeader {
  std::map<std::string, std::string> fields;
  std::size_t headerBytes = 0;
  bool terminated = false;  // by a blank line
};

NrrdHeader readNrrdHeader(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  std::getline(in, line);
  if (!line.empty() && line.back() == '\r') line.pop_back();
  if (line.size() != 8 || line.rfind("NRRD000", 0) != 0 || line[7] < '1' || line[7] > '5')
    throw Error(path, "not a NRRD file (no NRRD000x magic)");
  NrrdHeader h;
  h.headerBytes = line.size() + 1;
  while (std::getline(in, line)) {
    h.headerBytes += line.size() + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) {  // the blank line ends the header of an attached .nrrd
      h.terminated = true;
      break;
    }
    // vtkNrrdReader's parser never returns on a header line holding a NUL (tools/dev/fuzz.sh).
    if (std::any_of(line.begin(), line.end(), [](char c) {
          return std::iscntrl(static_cast<unsigned char>(c)) && c != '\t';
        }))
      throw Error(path, "a NRRD header line holds control characters");
    if (line[0] == '#') continue;
    auto colon = line.find(": ");
    if (colon == std::string::npos) {
      if (line.find(":=") != std::string::npos) continue;  // key/value pairs
      throw Error(path, "not a NRRD header line: \"" + printable(line.substr(0, 40)) + "\"");
    }
    h.fields[line.substr(0, colon)] = line.substr(colon + 2);
    if (h.headerBytes > 65536) break;
  }
  return h;
}

}  // namespace

// vtkNrrdReader ignores the sign of "space directions" and takes a small first axis for
// vector components: the grid's geometry comes from this header instead.
Volume readNrrd(const std::string& path, const VolumeLoadOptions& options) {
  NrrdHeader h = readNrrdHeader(path);
  auto field = [&](const char* key) -> std::string {
    auto it = h.fields.find(key);
    return it == h.fields.end() ? "" : it->second;
  };
  double dimension = headerNumbers(path, "dimension", field("dimension"), 1, true)[0];
  if (dimension != 3)
    throw Error(path, "dimension " + field("dimension") + "; only 3D volumes are supported");
  std::vector<double> size = headerNumbers(path, "sizes", field("sizes"), 3, true);
  std::int64_t sizes[3] = {std::int64_t(size[0]), std::int64_t(size[1]), std::int64_t(size[2])};
  checkVoxelCount(path, sizes[0], sizes[1], sizes[2]);
  using T = ScalarType;
  static const std::map<std::string, ScalarType> types = {
      {"uchar", T::u8},         {"unsigned char", T::u8}, {"uint8", T::u8},
      {"uint8_t", T::u8},       {"signed char", T::i8},   {"int8", T::i8},
      {"int8_t", T::i8},        {"short", T::i16},        {"int16", T::i16},
      {"int16_t", T::i16},      {"ushort", T::u16},       {"unsigned short", T::u16},
      {"uint16", T::u16},       {"uint16_t", T::u16},     {"int", T::i32},
      {"int32", T::i32},        {"int32_t", T::i32},      {"uint", T::u32},
      {"unsigned int", T::u32}, {"uint32", T::u32},       {"uint32_t", T::u32},
      {"float", T::f32},        {"double", T::f64}};
  auto type = types.find(field("type"));
  if (type == types.end()) throw Error(path, "unsupported type \"" + field("type") + "\"");
  std::string encoding = field("encoding");
  if (encoding != "raw" && encoding != "gzip" && encoding != "gz")
    throw Error(path, "encoding \"" + encoding + "\" is not supported (raw or gzip)");
  std::string dataFile = field("data file").empty() ? field("datafile") : field("data file");
  if (dataFile.empty() && !h.terminated)
    throw Error(path, "the NRRD header has no blank line before its data, and no data file");
  std::uint64_t have = dataBytes(path, h.headerBytes, dataFile);
  std::uint64_t need = std::uint64_t(sizes[0]) * sizes[1] * sizes[2] * bytesPerValue(type->second);
  if (encoding == "raw" && have < need) {
    throwTruncated(path, need, have);
  }
  // Geometry: space directions (with their signs) give spacing and direction.
  glm::dvec3 spacing(1.0), origin(0.0);
  glm::dmat3 direction(1.0);
  std::string dirs = field("space directions");
  if (!dirs.empty()) {
    std::istringstream d(dirs);
    for (int a = 0; a < 3; ++a) {
      char open = 0, c1 = 0, c2 = 0, close = 0;
      glm::dvec3 v;
      if (!(d >> open >> v.x >> c1 >> v.y >> c2 >> v.z >> close) || open != '(' || close != ')')
        throw Error(path, "\"space directions\" needs three vectors (x,y,z)");
      spacing[a] = glm::length(v);
      if (!(spacing[a] > 0)) throw Error(path, "a space direction is zero");
      direction[a] = v / spacing[a];
    }
  } else if (!field("spacings").empty()) {
    std::vector<double> s = headerNumbers(path, "spacings", field("spacings"), 3);
    spacing = glm::dvec3(s[0], s[1], s[2]);
    if (!(spacing.x > 0 && spacing.y > 0 && spacing.z > 0))
      throw Error(path, "\"spacings\" must be positive");
  }
  std::string so = field("space origin");
  if (!so.empty()) {
    char open = 0, c1 = 0, c2 = 0, close = 0;
    std::istringstream s(so);
    if (!(s >> open >> origin.x >> c1 >> origin.y >> c2 >> origin.z >> close) || open != '(' ||
        close != ')' || !std::isfinite(origin.x + origin.y + origin.z))
      throw Error(path, "\"space origin\" needs one vector (x,y,z) of finite numbers");
  }
  std::string space = field("space");
  if (space == "right-anterior-superior" || space == "RAS") {
    direction = kRasLpsFlip * direction;
    origin = kRasLpsFlip * origin;
  }
  vtkNew<vtkNrrdReader> reader;
  Conversion conv;
  conv.component = options.component;
  conv.headerDims = glm::ivec3(int(sizes[0]), int(sizes[1]), int(sizes[2]));
  Volume v = readWith(path, reader.Get(), conv);
  v.spacing = spacing;
  v.direction = direction;
  v.origin = origin;
  return v;
}

}  // namespace volray
