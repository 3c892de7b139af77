// NRRD (.nrrd, .nhdr): the header is read here (vtkNrrdReader never returns on a NUL in it),
// and the geometry taken from it: the reader ignores the sign of "space directions". A 4D
// file (a 3D Slicer segmentation's layers, vectors, time points) is streamed by volray
// (voxel_stream): Debian's VTK 9.1 vtkNrrdReader drops its fourth axis.
#include <vtkImageData.h>
#include <vtkNrrdReader.h>

#include <algorithm>
#include <bit>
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
#include "io/volume/voxel_stream.hpp"
#include "io/volume/vtk_bridge.hpp"

namespace fs = std::filesystem;

namespace volray {

namespace {

struct NrrdHeader {
  std::map<std::string, std::string> fields;
  std::size_t headerBytes = 0;
  bool terminated = false;  // by a blank line
  // A field's value, "" where the header has none.
  std::string field(const char* key) const {
    auto it = fields.find(key);
    return it == fields.end() ? "" : it->second;
  }
};

// The first `most` whitespace-separated words of a field's value (one per axis).
std::vector<std::string> words(const std::string& text, std::size_t most) {
  std::vector<std::string> w;
  std::istringstream in(text);
  for (std::string x; w.size() < most && in >> x;) w.push_back(x);
  return w;
}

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

// The axis that is not space in a 4D file: its "kinds" entry is not "domain"/"space", or
// its "space directions" entry is "none". -1 in a 3D file.
int listAxis(const std::string& path, const NrrdHeader& h, int dimension) {
  if (dimension == 3) return -1;
  std::vector<std::string> kinds = words(h.field("kinds"), 8);
  int axis = -1;
  if (kinds.size() == 4) {
    for (int a = 0; a < 4; ++a)
      if (kinds[a] != "domain" && kinds[a] != "space" && axis < 0) axis = a;
  } else if (!h.field("space directions").empty()) {
    std::vector<std::string> dirs = words(h.field("space directions"), 8);
    for (int a = 0; a < int(dirs.size()); ++a)
      if (dirs[a] == "none" && axis < 0) axis = a;
  }
  if (axis != 0 && axis != 3)
    throw Error(path,
                "a 4D NRRD needs its one non-spatial axis (kinds: list, vector, time, ...; space "
                "direction none) first or last");
  return axis;
}

struct NrrdGeometry {
  glm::dvec3 spacing{1.0}, origin{0.0};
  glm::dmat3 direction{1.0};
};

// "space directions" (with their signs; `skip`: the entry "none" of the non-spatial axis),
// else "spacings"; "space origin"; RAS converted to LPS.
NrrdGeometry nrrdGeometry(const std::string& path, const NrrdHeader& h, int skip) {
  NrrdGeometry g;
  std::string dirs = h.field("space directions");
  if (!dirs.empty()) {
    std::istringstream d(dirs);
    for (int a = 0, axis = 0; a < 3; ++axis) {
      if (axis == skip) {
        std::string none;
        if (!(d >> none) || none != "none")
          throw Error(path, "\"space directions\" needs \"none\" for the non-spatial axis");
        continue;
      }
      char open = 0, c1 = 0, c2 = 0, close = 0;
      glm::dvec3 v;
      if (!(d >> open >> v.x >> c1 >> v.y >> c2 >> v.z >> close) || open != '(' || close != ')')
        throw Error(path, "\"space directions\" needs three vectors (x,y,z)");
      g.spacing[a] = glm::length(v);
      if (!(g.spacing[a] > 0)) throw Error(path, "a space direction is zero");
      g.direction[a] = v / g.spacing[a];
      ++a;
    }
  } else if (!h.field("spacings").empty()) {
    std::vector<std::string> all = words(h.field("spacings"), 5);
    if (skip >= 0 && int(all.size()) == 4) all.erase(all.begin() + skip);
    std::string spatial;
    for (const std::string& x : all) spatial += x + " ";
    std::vector<double> s = headerNumbers(path, "spacings", spatial, 3);
    g.spacing = glm::dvec3(s[0], s[1], s[2]);
    if (!(g.spacing.x > 0 && g.spacing.y > 0 && g.spacing.z > 0))
      throw Error(path, "\"spacings\" must be positive");
  }
  std::string so = h.field("space origin");
  if (!so.empty()) {
    char open = 0, c1 = 0, c2 = 0, close = 0;
    std::istringstream s(so);
    if (!(s >> open >> g.origin.x >> c1 >> g.origin.y >> c2 >> g.origin.z >> close) ||
        open != '(' || close != ')' || !std::isfinite(g.origin.x + g.origin.y + g.origin.z))
      throw Error(path, "\"space origin\" needs one vector (x,y,z) of finite numbers");
  }
  std::string space = h.field("space");
  if (space == "right-anterior-superior" || space == "RAS") {
    g.direction = kRasLpsFlip * g.direction;
    g.origin = kRasLpsFlip * g.origin;
  }
  return g;
}

// A 4D file's voxels, streamed: the list axis first is components (interleaved), last is
// time points.
Volume readNrrd4d(const std::string& path, const NrrdHeader& h, const std::int64_t sizes[4],
                  int axis, ScalarType type, const std::string& dataFile,
                  const VolumeLoadOptions& options) {
  if (!h.field("line skip").empty() && h.field("line skip") != "0")
    throw Error(path, "\"line skip\" is not supported in a 4D NRRD");
  double skip = h.field("byte skip").empty()
                    ? 0
                    : headerNumbers(path, "byte skip", h.field("byte skip"), 1, true)[0];
  if (skip < 0) throw Error(path, "\"byte skip\" must be zero or positive in a 4D NRRD");
  VoxelLayout layout;
  const int first = axis == 0 ? 1 : 0;
  layout.dims = glm::ivec3(int(sizes[first]), int(sizes[first + 1]), int(sizes[first + 2]));
  layout.interleaved = axis == 0;
  (axis == 0 ? layout.components : layout.frames) = sizes[axis];
  layout.type = type;
  std::string endian = h.field("endian");
  if (bytesPerValue(type) > 1 && endian != "little" && endian != "big")
    throw Error(path, "\"endian\" must be little or big for " + std::string(toString(type)));
  layout.swap =
      bytesPerValue(type) > 1 && (endian == "big") != (std::endian::native == std::endian::big);
  layout.gzip = h.field("encoding") != "raw";
  layout.pair = !dataFile.empty();
  layout.file = layout.pair ? (fs::path(path).parent_path() / dataFile).string() : path;
  layout.start = layout.pair ? 0 : h.headerBytes;
  layout.offset = std::uint64_t(skip);
  layout.need = layout.offset +
                std::uint64_t(sizes[0]) * sizes[1] * sizes[2] * sizes[3] * bytesPerValue(type);
  const std::int64_t frame = options.frame.value_or(0);
  if (frame >= layout.frames)
    throw Error(path, "has " + std::to_string(layout.frames) + " time point(s); frame " +
                          std::to_string(frame) + " does not exist");
  if (!layout.gzip) {
    std::uint64_t have = dataBytes(path, h.headerBytes, dataFile);
    if (have < layout.need) throwTruncatedVoxels(path, layout, have);
  }
  Volume v;
  readVoxels(path, layout, frame, options.component, 1, 0, v);
  warnOfFirstTimePoint(v, layout.frames, options);
  return v;
}

}  // namespace

// vtkNrrdReader ignores the sign of "space directions" and takes a small first axis for
// vector components: the grid's geometry comes from this header instead.
Volume readNrrd(const std::string& path, const VolumeLoadOptions& options) {
  NrrdHeader h = readNrrdHeader(path);
  double dimension = headerNumbers(path, "dimension", h.field("dimension"), 1, true)[0];
  if (dimension != 3 && dimension != 4)
    throw Error(path,
                "dimension " + h.field("dimension") + "; only 3D and 4D volumes are supported");
  const int axis = listAxis(path, h, int(dimension));
  std::vector<double> size =
      headerNumbers(path, "sizes", h.field("sizes"), std::size_t(dimension), true);
  std::int64_t sizes[4] = {std::int64_t(size[0]), std::int64_t(size[1]), std::int64_t(size[2]),
                           dimension == 4 ? std::int64_t(size[3]) : 1};
  const int first = axis == 0 ? 1 : 0;
  checkVoxelCount(path, sizes[first], sizes[first + 1], sizes[first + 2],
                  dimension == 4 ? kNiftiLoadBytesPerVoxel : kWorstLoadBytesPerVoxel);
  if (dimension == 4 && !(sizes[axis] >= 1 && sizes[axis] <= (std::int64_t(1) << 16)))
    throw Error(path, "the non-spatial axis has " + std::to_string(sizes[axis]) +
                          " entries (at most 65536)");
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
  auto type = types.find(h.field("type"));
  if (type == types.end()) throw Error(path, "unsupported type \"" + h.field("type") + "\"");
  std::string encoding = h.field("encoding");
  if (encoding != "raw" && encoding != "gzip" && encoding != "gz")
    throw Error(path, "encoding \"" + encoding + "\" is not supported (raw or gzip)");
  std::string dataFile = h.field("data file").empty() ? h.field("datafile") : h.field("data file");
  if (dataFile.empty() && !h.terminated)
    throw Error(path, "the NRRD header has no blank line before its data, and no data file");
  NrrdGeometry g = nrrdGeometry(path, h, axis);
  Volume v;
  if (dimension == 4) {
    v = readNrrd4d(path, h, sizes, axis, type->second, dataFile, options);
  } else {
    std::uint64_t have = dataBytes(path, h.headerBytes, dataFile);
    std::uint64_t need =
        std::uint64_t(sizes[0]) * sizes[1] * sizes[2] * bytesPerValue(type->second);
    if (encoding == "raw" && have < need) throwTruncated(path, need, have);
    vtkNew<vtkNrrdReader> reader;
    Conversion conv;
    conv.component = options.component;
    conv.headerDims = glm::ivec3(int(sizes[0]), int(sizes[1]), int(sizes[2]));
    v = readWith(path, reader.Get(), conv);
  }
  v.spacing = g.spacing;
  v.direction = g.direction;
  v.origin = g.origin;
  return v;
}

}  // namespace volray
