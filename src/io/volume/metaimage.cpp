// MetaImage (.mha, .mhd): the header is read here (field names and values checked: VTK's
// MetaIO copies them into fixed buffers), the data's length checked against it, and its
// TransformMatrix and Offset applied (vtkMetaImageReader ignores them).
#include <vtkImageData.h>
#include <vtkMetaImageReader.h>
#include <vtkMetaImageWriter.h>
#include <zlib.h>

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

struct MetaHeader {
  std::map<std::string, std::string> fields;
  std::size_t headerBytes = 0;  // where the data starts in an .mha with LOCAL data
};

MetaHeader readMetaHeader(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  MetaHeader h;
  std::string line;
  while (std::getline(in, line)) {
    h.headerBytes += line.size() + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    auto eq = line.find('=');
    if (eq == std::string::npos) {
      if (line.find_first_not_of(" \t") == std::string::npos) continue;
      throw Error(path, "not a MetaImage header (line without '=': \"" +
                            printable(line.substr(0, 40)) + "\")");
    }
    auto trim = [](std::string s) {
      s.erase(0, s.find_first_not_of(" \t"));
      s.erase(s.find_last_not_of(" \t") + 1);
      return s;
    };
    std::string key = trim(line.substr(0, eq)), value = trim(line.substr(eq + 1));
    // VTK's MetaIO copies field names into fixed buffers (tools/dev/fuzz.sh overflowed one with
    // a long name): names are short words, values printable.
    bool wordKey = !key.empty() && key.size() <= 64 &&
                   std::all_of(key.begin(), key.end(),
                               [](unsigned char c) { return std::isalnum(c) || c == '_'; });
    if (!wordKey)
      throw Error(
          path, "not a MetaImage header (bad field name \"" + printable(key.substr(0, 40)) + "\")");
    if (value.size() > 4096 || std::any_of(value.begin(), value.end(), [](unsigned char c) {
          return std::iscntrl(c) && c != '\t';
        }))
      throw Error(path,
                  "the MetaImage field " + key + " has a value that is too long or not printable");
    h.fields[key] = value;
    if (key == "ElementDataFile") return h;  // the last header field by definition
    if (h.headerBytes > 65536) break;
  }
  throw Error(path, "not a MetaImage header (no ElementDataFile field)");
}

std::vector<double> metaNumbers(const std::string& path, const MetaHeader& h, const char* key,
                                std::size_t n, bool required) {
  auto it = h.fields.find(key);
  if (it == h.fields.end()) {
    if (required) throw Error(path, std::string("MetaImage header lacks ") + key);
    return {};
  }
  std::istringstream s(it->second);
  std::vector<double> out(n);
  for (auto& x : out) {
    if (!(s >> x)) throw Error(path, std::string(key) + " needs " + std::to_string(n) + " numbers");
    if (!std::isfinite(x))
      throw Error(path, std::string(key) + " holds a number that is not finite");
  }
  return out;
}

// The bytes a zlib stream from `offset` of `file` inflates to (counting stops past `limit`);
// throws for a corrupt stream. VTK's MetaIO reports neither and renders what it got.
std::uint64_t inflatedBytes(const std::string& file, std::size_t offset, std::uint64_t limit,
                            const std::string& path) {
  std::ifstream in(file, std::ios::binary);
  in.seekg(std::streamoff(offset));
  z_stream z{};
  if (inflateInit(&z) != Z_OK) throw Error(path, "cannot start zlib");
  std::vector<unsigned char> input(1 << 16), output(1 << 16);
  std::uint64_t total = 0;
  int status = Z_OK;
  while (status != Z_STREAM_END && total <= limit) {
    in.read(reinterpret_cast<char*>(input.data()), std::streamsize(input.size()));
    z.next_in = input.data();
    z.avail_in = uInt(in.gcount());
    if (z.avail_in == 0) break;  // the stream ends before its end marker
    do {
      z.next_out = output.data();
      z.avail_out = uInt(output.size());
      status = inflate(&z, Z_NO_FLUSH);
      if (status == Z_NEED_DICT || status == Z_DATA_ERROR || status == Z_MEM_ERROR) {
        inflateEnd(&z);
        throw Error(path, "its compressed data is corrupt (zlib)");
      }
      total += output.size() - z.avail_out;
    } while (z.avail_out == 0 && status != Z_STREAM_END && total <= limit);
  }
  inflateEnd(&z);
  return total;
}

}  // namespace

Volume readMetaImage(const std::string& path, const VolumeLoadOptions& options) {
  MetaHeader h = readMetaHeader(path);
  auto ndims = metaNumbers(path, h, "NDims", 1, true)[0];
  if (ndims != 3)
    throw Error(path, "NDims = " + std::to_string(int(ndims)) + "; only 3D volumes are supported");
  auto dims = metaNumbers(path, h, "DimSize", 3, true);
  // VTK's MetaIO takes the absolute value of a negative spacing; every other format refuses
  // it, and so does this one.
  for (const char* key : {"ElementSpacing", "ElementSize"})
    for (double s : metaNumbers(path, h, key, 3, false))
      if (!(s > 0))
        throw Error(path,
                    std::string(key) + " " + std::to_string(s) + " is not a positive spacing");
  checkVoxelCount(path, std::int64_t(dims[0]), std::int64_t(dims[1]), std::int64_t(dims[2]));
  static const std::map<std::string, ScalarType> types = {
      {"MET_UCHAR", ScalarType::u8},   {"MET_CHAR", ScalarType::i8},
      {"MET_USHORT", ScalarType::u16}, {"MET_SHORT", ScalarType::i16},
      {"MET_UINT", ScalarType::u32},   {"MET_INT", ScalarType::i32},
      {"MET_FLOAT", ScalarType::f32},  {"MET_DOUBLE", ScalarType::f64}};
  auto type = h.fields.count("ElementType") ? h.fields["ElementType"] : "";
  if (!types.count(type)) throw Error(path, "unsupported ElementType \"" + type + "\"");
  int components = 1;
  if (h.fields.count("ElementNumberOfChannels")) {
    double n = metaNumbers(path, h, "ElementNumberOfChannels", 1, true)[0];
    if (!(n >= 1 && n <= 64) || n != std::floor(n))
      throw Error(path, "ElementNumberOfChannels must be an integer in [1, 64]");
    components = int(n);
  }
  std::string dataFile = h.fields["ElementDataFile"];
  bool compressed = h.fields.count("CompressedData") &&
                    (h.fields["CompressedData"] == "True" || h.fields["CompressedData"] == "true");
  std::uint64_t need = std::uint64_t(dims[0]) * std::uint64_t(dims[1]) * std::uint64_t(dims[2]) *
                       std::uint64_t(bytesPerValue(types.at(type))) * std::uint64_t(components);
  std::uint64_t have = dataBytes(path, h.headerBytes, dataFile == "LOCAL" ? "" : dataFile);
  if (!compressed && have < need) {
    throwTruncated(path, need, have);
  }
  if (compressed) {
    // Without its size VTK's MetaIO reads a compressed block as zeros, silently.
    auto declared = metaNumbers(path, h, "CompressedDataSize", 1, false);
    if (declared.empty())
      throw Error(path, "compressed data without CompressedDataSize cannot be read reliably");
    if (!(declared[0] > 0) || declared[0] > double(have))
      throw Error(path, "CompressedDataSize " + std::to_string(std::int64_t(declared[0])) +
                            " is not within the " + std::to_string(have) + " bytes of data");
    std::uint64_t inflated = inflatedBytes(
        dataFile == "LOCAL" ? path : (fs::path(path).parent_path() / dataFile).string(),
        dataFile == "LOCAL" ? h.headerBytes : 0, need, path);
    if (inflated < need) {
      std::ostringstream s;
      s << "its compressed data inflates to " << inflated << " bytes; the header declares " << need;
      throw Error(path, s.str());
    }
  }

  // vtkMetaImageReader ignores TransformMatrix: it is applied below. Its nine numbers are
  // the directions of the i, j and k axes in turn (as ITK's MetaImageIO reads them). Read
  // (and checked) before VTK sees the file.
  auto m = metaNumbers(path, h, "TransformMatrix", 9, false);
  if (m.empty()) m = metaNumbers(path, h, "Rotation", 9, false);
  if (m.empty()) m = metaNumbers(path, h, "Orientation", 9, false);
  auto o = metaNumbers(path, h, "Offset", 3, false);
  if (o.empty()) o = metaNumbers(path, h, "Origin", 3, false);
  if (o.empty()) o = metaNumbers(path, h, "Position", 3, false);

  vtkNew<vtkMetaImageReader> reader;
  Conversion conv;
  conv.component = options.component;
  Volume v = readWith(path, reader.Get(), conv);
  if (!m.empty())
    for (int c = 0; c < 3; ++c) v.direction[c] = glm::dvec3(m[3 * c], m[3 * c + 1], m[3 * c + 2]);
  if (!o.empty()) v.origin = {o[0], o[1], o[2]};
  return v;
}

void writeMetaImage(const std::string& path, const Volume& v) {
  // It writes neither direction nor origin: it serves the voxels and spacing, and the
  // tests check the rest with hand-written headers.
  vtkNew<vtkMetaImageWriter> w;
  w->SetInputData(toImageData(v, true));
  w->SetFileName(path.c_str());
  w->SetCompression(false);
  w->Write();
  if (!fs::exists(path)) throw Error(path, "could not write the volume");
}

}  // namespace volray
