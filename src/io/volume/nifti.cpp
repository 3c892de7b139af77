// NIfTI-1 and -2 (.nii, .nii.gz, .hdr/.img pairs, Analyze 7.5): the header is checked here
// before vtkNIFTIImageReader reads it and its geometry; the orientation (sform, else qform)
// is applied and converted from RAS to LPS, since the reader returns origin 0 and an
// identity direction; the voxels are streamed by voxel_stream, not by VTK.
#include <vtkImageData.h>
#include <vtkMatrix4x4.h>
#include <vtkNIFTIImageHeader.h>
#include <vtkNIFTIImageReader.h>
#include <vtkNIFTIImageWriter.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "core/error.hpp"
#include "core/file_write.hpp"
#include "io/volume/formats.hpp"
#include "io/volume/guards.hpp"
#include "io/volume/voxel_stream.hpp"
#include "io/volume/vtk_bridge.hpp"

namespace fs = std::filesystem;

namespace volray {

// The NIfTI-1 single-file header, checked before vtkNIFTIImageReader sees it: the reader
// dereferences null for some headers it accepts (found by tools/dev/fuzz.sh: a .nii whose magic
// is not "n+1" is read as Analyze 7.5 and crashes), takes dim[0] = 0 and pixdim 0 silently,
// and throws std::bad_alloc for absurd dims.
namespace {

// The first `prefix` bytes of a file, inflated if it is a gzip stream (the rest is read,
// once, with the voxels).
bool isGzip(const std::string& path) {
  std::string first = readPrefix(path, 2);
  return first.size() == 2 && std::uint8_t(first[0]) == 0x1f && std::uint8_t(first[1]) == 0x8b;
}
std::string readHead(const std::string& path, std::size_t prefix) {
  if (!isGzip(path)) return readPrefix(path, prefix);
  gzFile f = gzopen(path.c_str(), "rb");
  if (!f) throw Error(path, "cannot open the gzip stream");
  std::string head(prefix, '\0');
  int n = gzread(f, head.data(), unsigned(prefix));
  int err = 0;
  const char* text = gzerror(f, &err);
  std::string message = gzipErrorText(text, path);  // zlib's text dies with the stream
  gzclose(f);
  if (n < 0 || (err != Z_OK && err != Z_STREAM_END))
    throw Error(path, "corrupt gzip stream: " + message);
  head.resize(std::size_t(n));
  return head;
}

bool endsWithAny(const std::string& s, std::initializer_list<const char*> ends) {
  for (const char* e : ends) {
    std::string x(e);
    if (s.size() >= x.size() && s.compare(s.size() - x.size(), x.size(), x) == 0) return true;
  }
  return false;
}

// Where the header and the voxels are: one .nii file, or a .hdr / .img pair.
struct NiftiFiles {
  std::string header, data;
  bool pair = false;
};

NiftiFiles niftiFiles(const std::string& path) {
  // A pair: NAME.hdr (+ .gz) holds the header, NAME.img (+ .gz) the voxels.
  for (const char* gz : {"", ".gz"}) {
    std::string g(gz);
    for (const char* ext : {".hdr", ".img"}) {
      std::string e = std::string(ext) + g;
      if (!endsWithAny(path, {e.c_str()})) continue;
      std::string stem = path.substr(0, path.size() - e.size());
      NiftiFiles f{stem + ".hdr", stem + ".img", true};
      for (std::string* file : {&f.header, &f.data})
        if (!fs::exists(*file) && fs::exists(*file + ".gz")) *file += ".gz";
      for (const std::string* file : {&f.header, &f.data}) {
        std::string what = file == &f.header ? "header" : "image";
        if (!fs::exists(*file))
          throw Error(path, "the pair's " + what + " file " + *file + " does not exist");
        requireRegularFile(*file, "the pair's " + what);  // a pipe would never end
      }
      return f;
    }
  }
  return {path, path, false};
}

// What dim[] declares: the grid, voxels per time point (space and vector components), time
// points and components; each dim and the spatial pixdims checked.
struct NiftiExtents {
  std::int64_t dims[3] = {1, 1, 1}, voxels = 1, frames = 1, components = 1;
};

template <class DimAt, class PixdimAt>
NiftiExtents niftiExtents(const std::string& path, DimAt dimAt, PixdimAt pixdimAt) {
  int rank = int(dimAt(0));
  if (rank < 1 || rank > 7)
    throw Error(path, "dim[0] = " + std::to_string(rank) + " is not in 1..7");
  NiftiExtents e;
  for (int a = 1; a <= rank; ++a) {
    std::int64_t d = dimAt(a);
    if (d < 1)
      throw Error(path,
                  "dim[" + std::to_string(a) + "] = " + std::to_string(d) + " is not positive");
    if (d > (std::int64_t(1) << 31))
      throw Error(path, "dim[" + std::to_string(a) + "] = " + std::to_string(d) + " is too large");
    if (a <= 3) e.dims[a - 1] = d;
    if (a == 4) e.frames = d;
    if (a == 5) e.components = d;
    e.voxels *= (a <= 3 || a == 5 ? d : 1);  // space and vector components, per time point
    if (a <= 3 && !(std::abs(pixdimAt(a)) > 0))
      throw Error(path, "pixdim[" + std::to_string(a) + "] = " + std::to_string(pixdimAt(a)) +
                            " is not a positive spacing");
  }
  return e;
}

// `frame`: the time point to be read (0-based); the file must hold it. Returns the number
// of time points (dim[4], 1 for a 3D file). NIfTI-1 (348-byte header) and NIfTI-2 (540),
// either byte order; single files (magic n+1 / n+2) and pairs (ni1 / ni2, or none: Analyze
// 7.5).
VoxelLayout checkNiftiHeader(const std::string& path, const NiftiFiles& files, std::int64_t frame) {
  const std::string header = readHead(files.header, 544);
  if (header.size() < 348) throw Error(path, "too short for a NIfTI header (348 bytes)");
  std::uint32_t size0;
  std::memcpy(&size0, header.data(), 4);
  const bool swap = size0 == __builtin_bswap32(348u) || size0 == __builtin_bswap32(540u);
  const std::uint32_t size = swap ? __builtin_bswap32(size0) : size0;
  if (size != 348 && size != 540)
    throw Error(path,
                "not a NIfTI file (sizeof_hdr is " + std::to_string(size0) + ", not 348 or 540)");
  const bool two = size == 540;
  if (two && header.size() < 540) throw Error(path, "too short for a NIfTI-2 header (540 bytes)");
  auto field = [&](std::size_t at, auto v) {
    std::memcpy(&v, header.data() + at, sizeof v);
    if (swap) {
      unsigned char* b = reinterpret_cast<unsigned char*>(&v);
      std::reverse(b, b + sizeof v);
    }
    return v;
  };
  auto dimAt = [&](int k) -> std::int64_t {
    return two ? field(16 + 8 * k, std::int64_t{}) : field(40 + 2 * k, std::int16_t{});
  };
  auto pixdimAt = [&](int k) -> double {
    return two ? field(104 + 8 * k, double{}) : field(76 + 4 * k, float{});
  };
  const int datatype = field(two ? 12 : 70, std::int16_t{}),
            bitpix = field(two ? 14 : 72, std::int16_t{});
  const double voxOffset = two ? double(field(168, std::int64_t{})) : field(108, float{});
  const std::string magic = header.substr(two ? 4 : 344, 4);
  const std::string single = two ? std::string("n+2\0", 4) : std::string("n+1\0", 4);
  const std::string paired = two ? std::string("ni2\0", 4) : std::string("ni1\0", 4);
  if (!files.pair && magic != single)
    throw Error(path, std::string("not a single-file NIfTI-") + (two ? "2" : "1") +
                          " (.nii) file: its magic is not \"" + single.substr(0, 3) + "\"");
  if (files.pair && two && magic != paired)
    throw Error(path, "not a NIfTI-2 pair: its magic is not \"ni2\"");
  const NiftiExtents extents = niftiExtents(path, dimAt, pixdimAt);
  const std::int64_t* dims = extents.dims;
  const std::int64_t voxels = extents.voxels, frames = extents.frames,
                     components = extents.components;
  checkVoxelCount(path, dims[0], dims[1], dims[2], kNiftiLoadBytesPerVoxel);
  // NIfTI's datatype codes of scalar voxels.
  static const std::map<int, ScalarType> types = {
      {2, ScalarType::u8},   {4, ScalarType::i16},  {8, ScalarType::i32},   {16, ScalarType::f32},
      {64, ScalarType::f64}, {256, ScalarType::i8}, {512, ScalarType::u16}, {768, ScalarType::u32}};
  auto type = types.find(datatype);
  if (type == types.end())
    throw Error(path, "unsupported NIfTI datatype " + std::to_string(datatype));
  const std::size_t bytes = bytesPerValue(type->second);
  if (std::size_t(bitpix) != bytes * 8)
    throw Error(path, "bitpix " + std::to_string(bitpix) + " does not match datatype " +
                          std::to_string(datatype));
  double minimumOffset = files.pair ? 0 : size;
  if (!(voxOffset >= minimumOffset) || !std::isfinite(voxOffset))
    throw Error(path, "vox_offset " + std::to_string(voxOffset) + " is before the header's end");
  if (frame >= frames)
    throw Error(path, "has " + std::to_string(frames) + " time point(s); frame " +
                          std::to_string(frame) + " does not exist");
  // Every time point the header declares, whichever is read: a file cut after the first
  // is cut, not a shorter series.
  VoxelLayout layout;
  layout.file = files.data;
  layout.offset = std::uint64_t(voxOffset);
  layout.need =
      layout.offset + std::uint64_t(voxels) * std::uint64_t(frames) * std::uint64_t(bytes);
  layout.gzip = isGzip(files.data);
  layout.dims = glm::ivec3(dims[0], dims[1], dims[2]);
  layout.frames = frames;
  layout.components = components;
  layout.type = type->second;
  layout.swap = swap;
  layout.pair = files.pair;
  // A gzip stream's length is known at its end, when the voxels are read.
  if (std::uint64_t length = fs::file_size(files.data); !layout.gzip && length < layout.need)
    throwTruncatedVoxels(path, layout, length);
  return layout;
}

// The Caret XML label table a single-file NIfTI may carry in a header extension
// (TotalSegmentator's multilabel output and the Caret/Connectome tools write one: an
// extension whose text holds <CaretExtension> ... <LabelTable>); empty when none. The
// extensions lie between the header (348 or 540 bytes and the 4-byte extender) and
// vox_offset, each an esize (a multiple of 16, at least 16) and an ecode, then its bytes.
std::string niftiLabelTableText(const std::string& path, const NiftiFiles& files,
                                const VoxelLayout& layout) {
  if (layout.pair || layout.offset <= 352) return "";
  constexpr std::uint64_t kMostExtensionBytes = std::uint64_t(16) << 20;
  const std::string head =
      readHead(files.header, std::size_t(std::min(layout.offset, kMostExtensionBytes)));
  std::uint32_t size = 0;
  std::memcpy(&size, head.data(), 4);
  if (layout.swap) size = __builtin_bswap32(size);
  std::size_t at = size;
  if (head.size() < at + 4 || head[at] == 0) return "";  // the extender says: none
  at += 4;
  for (int n = 0; n < 1024 && at + 8 <= head.size(); ++n) {  // bounded: at most 1024 extensions
    std::int32_t esize = 0;
    std::memcpy(&esize, head.data() + at, 4);
    if (layout.swap) esize = std::int32_t(__builtin_bswap32(std::uint32_t(esize)));
    if (esize < 16 || at + std::size_t(esize) > head.size())
      throw Error(path, "a NIfTI header extension of " + std::to_string(esize) +
                            " bytes does not fit before vox_offset");
    std::string text = head.substr(at + 8, std::size_t(esize) - 8);
    if (text.find("<CaretExtension") != std::string::npos &&
        text.find("<LabelTable") != std::string::npos)
      return text;
    at += std::size_t(esize);
  }
  return "";
}

}  // namespace

Volume readNifti(const std::string& path, const VolumeLoadOptions& options) {
  NiftiFiles files = niftiFiles(path);
  const std::int64_t frame = options.frame.value_or(0);
  VoxelLayout layout = checkNiftiHeader(path, files, frame);
  const std::int64_t frames = layout.frames;
  vtkNew<vtkNIFTIImageReader> reader;
  if (!reader->CanReadFile(path.c_str())) throw Error(path, "not a NIfTI file (bad header)");
  // Errors only: vtkNIFTIImageReader's warnings are about the orientation ("SFormMatrix is
  // flipped compared to QFormMatrix", Debian's JHU atlases), which is taken from the header
  // here (sform, else qform), and the header check has made sure of the sizes.
  VtkErrorTrap trap(reader, false);
  reader->SetFileName(files.header.c_str());
  // VTK reads the header and the geometry; the voxels are streamed here (voxel_stream).
  reader->UpdateInformation();
  trap.check(path);
  vtkNIFTIImageHeader* h = reader->GetNIFTIHeader();
  if (h->GetDim(0) < 1 || h->GetDim(0) > 7)
    throw Error(path, "dim[0] = " + std::to_string(h->GetDim(0)) + " is not in 1..7");
  checkVoxelCount(path, h->GetDim(1), h->GetDim(0) >= 2 ? h->GetDim(2) : 1,
                  h->GetDim(0) >= 3 ? h->GetDim(3) : 1, kNiftiLoadBytesPerVoxel);
  for (int a = 1; a <= std::min<int>(3, int(h->GetDim(0))); ++a)
    if (!(std::abs(h->GetPixDim(a)) > 0))
      throw Error(path, "pixdim[" + std::to_string(a) + "] = " + std::to_string(h->GetPixDim(a)) +
                            " is not a positive spacing");
  double slope = reader->GetRescaleSlope(), intercept = reader->GetRescaleIntercept();
  // NIfTI: 0 means unset, and so does NaN (nifti1_io's rule: written by some tools); an
  // infinite slope or intercept can mean nothing.
  if (std::isinf(slope) || (slope != 0 && std::isinf(intercept)))
    throw Error(path, std::string(std::isinf(slope) ? "scl_slope" : "scl_inter") + " is infinite");
  if (slope == 0 || std::isnan(slope)) slope = 1, intercept = 0;
  if (std::isnan(intercept)) intercept = 0;
  // qfac = -1: VTK's slice k is the file's nz - 1 - k, and its matrices say so.
  layout.reverseSlices = reader->GetQFac() < 0;
  Volume v;
  readVoxels(path, layout, frame, options.component, slope, intercept, v);
  v.labelTableText = niftiLabelTableText(path, files, layout);
  const double* spacing = reader->GetDataSpacing();
  v.spacing = {spacing[0], spacing[1], spacing[2]};
  warnOfFirstTimePoint(v, frames, options);

  auto orthonormalColumns = [](vtkMatrix4x4* m, glm::dmat3& dir) {
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c)
        if (!std::isfinite(m->GetElement(r, c))) return false;  // a NaN sform: the qform
    for (int c = 0; c < 3; ++c) {
      glm::dvec3 col(m->GetElement(0, c), m->GetElement(1, c), m->GetElement(2, c));
      if (glm::length(col) == 0) return false;
      dir[c] = glm::normalize(col);
    }
    glm::dmat3 g = glm::transpose(dir) * dir;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        if (std::abs(g[c][r] - (r == c ? 1.0 : 0.0)) > 1e-4) return false;
    return true;
  };
  vtkMatrix4x4* chosen = nullptr;
  glm::dmat3 dir(1.0);
  if (h->GetSFormCode() > 0 && reader->GetSFormMatrix() &&
      orthonormalColumns(reader->GetSFormMatrix(), dir))
    chosen = reader->GetSFormMatrix();
  else if (h->GetQFormCode() > 0 && reader->GetQFormMatrix() &&
           orthonormalColumns(reader->GetQFormMatrix(), dir))
    chosen = reader->GetQFormMatrix();
  if (chosen) {
    v.direction = dir;
    v.origin = {chosen->GetElement(0, 3), chosen->GetElement(1, 3), chosen->GetElement(2, 3)};
  }
  // NIfTI's world is RAS; volray's is LPS (DICOM's and ITK's).
  v.direction = kRasLpsFlip * v.direction;
  v.origin = kRasLpsFlip * v.origin;
  return v;
}

bool writeNifti(const std::string& file, const Volume& v) {
  vtkNew<vtkNIFTIImageWriter> w;
  w->SetInputData(toImageData(v, false));
  vtkNew<vtkMatrix4x4> m;
  // volray's LPS back to NIfTI's RAS.
  glm::dmat3 direction = kRasLpsFlip * v.direction;
  glm::dvec3 origin = kRasLpsFlip * v.origin;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) m->SetElement(r, c, direction[c][r]);
    m->SetElement(r, 3, origin[r]);
  }
  w->SetQFormMatrix(m);
  w->SetSFormMatrix(m);
  w->SetFileName(file.c_str());
  w->Write();
  return fs::exists(file);
}

}  // namespace volray
