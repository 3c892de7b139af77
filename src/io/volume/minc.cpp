// MINC (.mnc, the Montreal Neurological Institute's format): MINC 1 (netCDF) through
// vtkMINCImageReader, its values rescaled to real values (the file's image-min/max scaling)
// and its geometry from the direction cosines, start and step of each axis:
//   world_RAS(i) = D (start + i * step),
// D's columns the axes' direction cosines, MINC's world RAS as NIfTI's, then flipped to
// volray's LPS (CONTRACT §1). MINC 2 (HDF5) is refused by name.
#include <vtkImageData.h>
#include <vtkMINCImageReader.h>
#include <vtkMatrix4x4.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <vector>

#include "core/error.hpp"
#include "io/volume/formats.hpp"
#include "io/volume/guards.hpp"
#include "io/volume/vtk_bridge.hpp"

namespace volray {

namespace {

// The file's kind by its first bytes: netCDF classic ("CDF" 1 or 2) is MINC 1, HDF5 MINC 2.
int checkMincMagic(const std::string& path) {
  std::string head = readPrefix(path, 8);
  if (head.size() >= 4 && head.compare(0, 3, "CDF") == 0 && (head[3] == 1 || head[3] == 2))
    return head[3];
  if (head == std::string("\x89HDF\r\n\x1a\n", 8))
    throw Error(path,
                "MINC 2 (HDF5) is not read: volray reads MINC 1 (netCDF); convert it with "
                "`mincconvert FILE out.mnc` (MINC 1 by default) or to NIfTI with mnc2nii");
  throw Error(path, "not a MINC file (neither netCDF nor HDF5 at its start)");
}

// netCDF classic's header (the format's specification: magic, record count, dimensions,
// global attributes, variables each with its type, size and offset; big-endian, padded
// to 4 bytes), read far enough to know where every variable's data ends. VTK's reader reads
// a file cut short as zeros; this is the check that it is whole.
class NetcdfHeader {
 public:
  NetcdfHeader(const std::string& path, int version) : path_(path), in_(path, std::ios::binary) {
    in_.seekg(4);
    offsetBytes_ = version == 2 ? 8 : 4;
  }
  std::uint64_t dataEnd() {
    std::uint64_t records = word();
    if (records == 0xffffffffu) records = 0;  // streaming: no record count to check
    std::vector<std::uint64_t> dims;
    int recordDim = -1;
    for (std::uint64_t n = list(0x0a), k = 0; k < n; ++k) {
      name();
      dims.push_back(word());
      if (dims.back() == 0) recordDim = int(k);
    }
    attributes();
    std::uint64_t end = 0, recordSize = 0, recordsBegin = 0;
    bool image = false;  // MINC 1 keeps its voxels in the variable "image"
    for (std::uint64_t n = list(0x0b), k = 0; k < n; ++k) {
      image = name() == "image" || image;
      std::uint64_t rank = word(), bytes = 1;
      bool record = false;
      for (std::uint64_t d = 0; d < bounded(rank, 1024); ++d) {
        std::uint64_t id = word();
        if (id >= dims.size()) fail("a variable names dimension " + std::to_string(id));
        if (int(id) == recordDim && d == 0)
          record = true;
        else
          bytes *= dims[id];
      }
      attributes();
      bytes *= typeSize(word());
      word();  // vsize: recomputed above (it saturates past 4 GiB)
      std::uint64_t begin = offsetBytes_ == 8 ? (word() << 32 | word()) : word();
      bytes = (bytes + 3) / 4 * 4;
      if (record) {
        recordSize += bytes;
        recordsBegin = recordsBegin ? std::min(recordsBegin, begin) : begin;
      } else {
        end = std::max(end, begin + bytes);
      }
    }
    if (!image) throw Error(path_, "a netCDF file without an \"image\" variable: not MINC 1");
    return std::max(end, recordsBegin + records * recordSize);
  }

 private:
  [[noreturn]] void fail(const std::string& what) {
    throw Error(path_, "not a whole MINC 1 (netCDF) header: " + what);
  }
  std::uint64_t word() {
    unsigned char b[4];
    if (!in_.read(reinterpret_cast<char*>(b), 4)) fail("it ends early");
    return std::uint64_t(b[0]) << 24 | std::uint64_t(b[1]) << 16 | std::uint64_t(b[2]) << 8 | b[3];
  }
  std::uint64_t bounded(std::uint64_t n, std::uint64_t limit) {
    if (n > limit) fail("a count of " + std::to_string(n));
    return n;
  }
  // A list's element count after its tag (ABSENT: two zero words).
  std::uint64_t list(std::uint64_t tag) {
    std::uint64_t t = word(), n = word();
    if (t == 0 && n == 0) return 0;
    if (t != tag)
      fail("a list tag " + std::to_string(t) + " where " + std::to_string(tag) + " belongs");
    return bounded(n, 1 << 20);
  }
  void skip(std::uint64_t bytes) {
    in_.seekg(std::streamoff((bytes + 3) / 4 * 4), std::ios::cur);
    if (!in_) fail("it ends early");
  }
  std::string name() {
    std::string text(bounded(word(), 1 << 16), '\0');
    if (!in_.read(text.data(), std::streamsize(text.size()))) fail("it ends early");
    in_.seekg(std::streamoff((4 - text.size() % 4) % 4), std::ios::cur);  // padded to 4 bytes
    if (!in_) fail("it ends early");
    return text;
  }
  std::uint64_t typeSize(std::uint64_t type) {
    static const std::uint64_t sizes[] = {0, 1, 1, 2, 4, 4, 8};
    if (type < 1 || type > 6) fail("a value type " + std::to_string(type));
    return sizes[type];
  }
  void attributes() {
    for (std::uint64_t n = list(0x0c), k = 0; k < n; ++k) {
      name();
      std::uint64_t size = typeSize(word());
      skip(bounded(word(), 1ull << 31) * size);
    }
  }
  std::string path_;
  std::ifstream in_;
  int offsetBytes_ = 4;
};

}  // namespace

Volume readMinc(const std::string& path, const VolumeLoadOptions& options) {
  int version = checkMincMagic(path);
  // What the header declares against the file: VTK reads a cut file as zeros.
  std::uint64_t need = NetcdfHeader(path, version).dataEnd(),
                have = std::filesystem::file_size(path);
  if (have < need) throwTruncated(path, need, have);
  quietVtk();
  vtkNew<vtkMINCImageReader> reader;
  VtkErrorTrap trap(reader);
  reader->SetFileName(path.c_str());
  reader->RescaleRealValuesOn();  // real values as floats, each slice's scaling applied
  reader->UpdateInformation();
  trap.check(path);
  int extent[6];
  reader->GetDataExtent(extent);
  checkVoxelCount(path, std::int64_t(extent[1]) - extent[0] + 1,
                  std::int64_t(extent[3]) - extent[2] + 1, std::int64_t(extent[5]) - extent[4] + 1,
                  vtkLoadBytesPerVoxel(4));
  int frames = std::max(reader->GetNumberOfTimeSteps(), 1);
  int frame = options.frame.value_or(0);
  if (frame < 0 || frame >= frames)
    throw Error(path, "has " + std::to_string(frames) + " time point(s); frame " +
                          std::to_string(frame) + " does not exist");
  reader->SetTimeStep(frame);
  reader->Update();
  trap.check(path);
  Conversion conv;
  conv.component = options.component;
  Volume v = fromImageData(path, reader->GetOutput(), conv);
  // The geometry: each axis's start and step (VTK's origin and spacing, a step may be
  // negative) along its direction cosine, RAS to LPS.
  vtkImageData* image = reader->GetOutput();
  double* s = image->GetSpacing();
  double* o = image->GetOrigin();
  vtkMatrix4x4* m = reader->GetDirectionCosines();
  glm::dmat3 d(1.0);
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) d[c][r] = m->GetElement(r, c);
  glm::dvec3 start(o[0], o[1], o[2]);
  v.origin = kRasLpsFlip * (d * start);
  for (int a = 0; a < 3; ++a) {
    if (!(s[a] != 0) || !std::isfinite(s[a]))
      throw Error(path, "the MINC step of axis " + std::to_string(a) + " is " + readable(s[a]));
    v.spacing[a] = std::abs(s[a]);
    v.direction[a] = kRasLpsFlip * d[a] * (s[a] < 0 ? -1.0 : 1.0);
  }
  v.frames = frames, v.frameShown = frame;
  warnOfFirstTimePoint(v, frames, options);
  return v;
}

}  // namespace volray
