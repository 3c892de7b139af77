#include "io/volume_reader.hpp"

#include <unistd.h>
#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkDICOMCTGenerator.h>
#include <vtkDICOMDictHash.h>
#include <vtkDICOMDirectory.h>
#include <vtkDICOMMetaData.h>
#include <vtkDICOMReader.h>
#include <vtkDICOMUIDGenerator.h>
#include <vtkDICOMValue.h>
#include <vtkDICOMWriter.h>
#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkImageReader.h>
#include <vtkIntArray.h>
#include <vtkLogger.h>
#include <vtkMatrix3x3.h>
#include <vtkMatrix4x4.h>
#include <vtkMetaImageReader.h>
#include <vtkMetaImageWriter.h>
#include <vtkNIFTIImageHeader.h>
#include <vtkNIFTIImageReader.h>
#include <vtkNIFTIImageWriter.h>
#include <vtkNew.h>
#include <vtkNrrdReader.h>
#include <vtkObjectFactory.h>
#include <vtkOutputWindow.h>
#include <vtkPointData.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>
#include <vtkStructuredPoints.h>
#include <vtkStructuredPointsReader.h>
#include <vtkStructuredPointsWriter.h>
#include <vtkXMLImageDataReader.h>
#include <vtkXMLImageDataWriter.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>

#include "core/error.hpp"
#include "core/file_write.hpp"

namespace fs = std::filesystem;

namespace volray {

namespace {

enum class Format { vti, legacyVtk, nifti, metaImage, nrrd };

bool endsWith(const std::string& s, const std::string& suffix) {
  if (s.size() < suffix.size()) return false;
  return std::equal(suffix.rbegin(), suffix.rend(), s.rbegin(),
                    [](char a, char b) { return std::tolower(a) == std::tolower(b); });
}

Format formatOf(const std::string& path) {
  if (endsWith(path, ".vti")) return Format::vti;
  if (endsWith(path, ".vtk")) return Format::legacyVtk;
  if (endsWith(path, ".nrrd") || endsWith(path, ".nhdr")) return Format::nrrd;
  if (endsWith(path, ".nii") || endsWith(path, ".nii.gz")) return Format::nifti;
  if (endsWith(path, ".mha") || endsWith(path, ".mhd")) return Format::metaImage;
  std::string list;
  for (const auto& e : supportedVolumeExtensions()) list += (list.empty() ? "" : ", ") + e;
  throw Error(path, "unsupported volume format (expected one of " + list + ")");
}

// File text echoed in an error, with anything unprintable shown as '?'.
std::string printable(std::string s) {
  for (char& c : s)
    if (!std::isprint(static_cast<unsigned char>(c))) c = '?';
  return s;
}

std::string readPrefix(const std::string& path, std::size_t n) {
  std::ifstream in(path, std::ios::binary);
  std::string s(n, '\0');
  in.read(s.data(), std::streamsize(n));
  s.resize(std::size_t(in.gcount()));
  return s;
}

// The largest volume we agree to allocate: float values must fit in memory twice over.
constexpr std::uint64_t kMaxVoxels = std::uint64_t(1) << 32;

// What loading may take: half the machine's memory, or VOLRAY_MAX_VOLUME_MB.
double memoryLimitBytes() {
  if (const char* env = std::getenv("VOLRAY_MAX_VOLUME_MB")) return std::atof(env) * 1048576.0;
  return 0.5 * double(sysconf(_SC_PHYS_PAGES)) * double(sysconf(_SC_PAGE_SIZE));
}

void checkVoxelCount(const std::string& path, std::int64_t nx, std::int64_t ny, std::int64_t nz) {
  if (nx <= 0 || ny <= 0 || nz <= 0) {
    std::ostringstream s;
    s << "dimensions " << nx << " x " << ny << " x " << nz << " are not positive";
    throw Error(path, s.str());
  }
  if (double(nx) * double(ny) * double(nz) > double(kMaxVoxels)) {
    std::ostringstream s;
    s << "dimensions " << nx << " x " << ny << " x " << nz << " exceed the supported " << kMaxVoxels
      << " voxels";
    throw Error(path, s.str());
  }
  // The reader's array plus volray's float copy: up to 8 + 4 bytes a voxel.
  double need = double(nx) * double(ny) * double(nz) * 12.0, limit = memoryLimitBytes();
  if (need > limit) {
    std::ostringstream s;
    s.precision(4);
    s << "dimensions " << nx << " x " << ny << " x " << nz << " need about " << need / 1048576.0
      << " MiB to load; the limit is " << limit / 1048576.0
      << " MiB (half the machine's memory, or VOLRAY_MAX_VOLUME_MB)";
    throw Error(path, s.str());
  }
}

// VTK prints what its objects report to a console window of its own; volray reports through
// errors and Volume::warnings instead (the traps below still see every event).
class QuietOutputWindow : public vtkOutputWindow {
 public:
  static QuietOutputWindow* New();
  vtkTypeMacro(QuietOutputWindow, vtkOutputWindow) void DisplayText(const char*) override {}
};
vtkStandardNewMacro(QuietOutputWindow);

void quietVtk() {
  static std::once_flag once;
  std::call_once(once, [] {
    vtkNew<QuietOutputWindow> quiet;
    vtkOutputWindow::SetInstance(quiet);
    vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_OFF);  // VTK 9 also logs to stderr
  });
}

// Turns VTK's error and warning events into an exception: VTK readers report a truncated
// or corrupt file through its output window and then return garbage.
class VtkErrorTrap {
 public:
  explicit VtkErrorTrap(vtkObject* object) {
    callback_->SetClientData(this);
    callback_->SetCallback([](vtkObject*, unsigned long, void* self, void* text) {
      auto* trap = static_cast<VtkErrorTrap*>(self);
      if (trap->message_.empty() && text) trap->message_ = static_cast<const char*>(text);
    });
    object->AddObserver(vtkCommand::ErrorEvent, callback_);
    object->AddObserver(vtkCommand::WarningEvent, callback_);
  }
  void check(const std::string& path) const {
    if (message_.empty()) return;
    std::string m = message_;
    // VTK's messages start with "ERROR: In file.cxx, line N\nvtkReader (0x..): text".
    if (auto p = m.find("): "); p != std::string::npos) m = m.substr(p + 3);
    while (!m.empty() && std::isspace(static_cast<unsigned char>(m.back()))) m.pop_back();
    throw Error(path, "the VTK reader reported: " + m);
  }

 private:
  vtkNew<vtkCallbackCommand> callback_;
  std::string message_;
};

template <class T>
void copyValues(const T* src, std::size_t n, int stride, int offset, double slope, double intercept,
                std::vector<float>& dst) {
  dst.resize(n);
  for (std::size_t k = 0; k < n; ++k)
    dst[k] = float(double(src[k * stride + offset]) * slope + intercept);
}

// How the reader's image becomes a Volume.
struct Conversion {
  double slope = 1, intercept = 0;  // data units = stored * slope + intercept
  int component = 0;                // of a multi-component file
  // The grid the file's header describes, when a reader may have taken its first axis for
  // vector components (vtkNrrdReader does for a first size up to ~9): the values are the
  // same, x fastest, and are taken as scalars on this grid.
  std::optional<glm::ivec3> headerDims;
};

Volume fromImageData(const std::string& path, vtkImageData* image, const Conversion& conv = {}) {
  if (!image) throw Error(path, "the reader produced no image");
  vtkDataArray* scalars = image->GetPointData()->GetScalars();
  if (!scalars) throw Error(path, "the file holds no point scalars");
  Volume v;
  int d[3];
  image->GetDimensions(d);
  v.dims = {d[0], d[1], d[2]};
  double s[3], o[3];
  image->GetSpacing(s);
  image->GetOrigin(o);
  v.spacing = {s[0], s[1], s[2]};
  v.origin = {o[0], o[1], o[2]};
  vtkMatrix3x3* m = image->GetDirectionMatrix();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) v.direction[c][r] = m->GetElement(r, c);
  int comps = scalars->GetNumberOfComponents();
  int stride = comps, offset = conv.component;
  if (conv.headerDims && *conv.headerDims != v.dims) {
    glm::ivec3 h = *conv.headerDims;
    if (std::size_t(scalars->GetNumberOfTuples()) * comps != std::size_t(h.x) * h.y * h.z)
      throw Error(path, "the reader's grid does not match the header's");
    v.dims = h;
    stride = 1;
    offset = 0;
  } else if (conv.component >= comps) {
    throw Error(path, "has " + std::to_string(comps) + " component(s); component " +
                          std::to_string(conv.component) + " does not exist");
  }
  std::size_t n = v.voxelCount();
  if (std::size_t(scalars->GetNumberOfTuples()) * comps / stride != n) {
    std::ostringstream e;
    e << "holds " << scalars->GetNumberOfTuples() << " values for " << n << " voxels";
    throw Error(path, e.str());
  }
  const void* p = scalars->GetVoidPointer(0);
  switch (scalars->GetDataType()) {
#define VOLRAY_CASE(VTKTYPE, CTYPE, STYPE)                                                  \
  case VTKTYPE:                                                                             \
    copyValues(static_cast<const CTYPE*>(p), n, stride, offset, conv.slope, conv.intercept, \
               v.values);                                                                   \
    v.storedType = ScalarType::STYPE;                                                       \
    break;
    VOLRAY_CASE(VTK_UNSIGNED_CHAR, unsigned char, u8)
    VOLRAY_CASE(VTK_SIGNED_CHAR, signed char, i8)
    VOLRAY_CASE(VTK_CHAR, char, i8)
    VOLRAY_CASE(VTK_UNSIGNED_SHORT, unsigned short, u16)
    VOLRAY_CASE(VTK_SHORT, short, i16)
    VOLRAY_CASE(VTK_UNSIGNED_INT, unsigned int, u32)
    VOLRAY_CASE(VTK_INT, int, i32)
    VOLRAY_CASE(VTK_FLOAT, float, f32)
    VOLRAY_CASE(VTK_DOUBLE, double, f64)
#undef VOLRAY_CASE
    default:
      throw Error(path, std::string("unsupported scalar type ") + scalars->GetDataTypeAsString());
  }
  v.finalize(path);
  return v;
}

[[noreturn]] void throwTruncated(const std::string& path, std::uint64_t need, std::uint64_t have) {
  std::ostringstream s;
  s << "truncated: the header promises " << need << " bytes of voxels, the data has " << have;
  throw Error(path, s.str());
}

// Runs a VTK reader on `path` with its errors trapped, and converts its output.
template <class Reader>
Volume readWith(const std::string& path, Reader* reader, const Conversion& conv) {
  VtkErrorTrap trap(reader);
  reader->SetFileName(path.c_str());
  reader->Update();
  trap.check(path);
  return fromImageData(path, reader->GetOutput(), conv);
}

// --- .vti ------------------------------------------------------------------------------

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

  vtkNew<vtkXMLImageDataReader> reader;
  Conversion conv;
  conv.component = options.component;
  return readWith(path, reader.Get(), conv);
}

// --- NIfTI -----------------------------------------------------------------------------

// NIfTI's orientation (qform / sform) is kept in the file's own RAS frame: vtkNIFTIImageReader
// returns origin 0 and identity direction, so the matrix is applied here.
// The NIfTI-1 single-file header, checked before vtkNIFTIImageReader sees it: the reader
// dereferences null for some headers it accepts (found by tools/fuzz.sh: a .nii whose magic
// is not "n+1" is read as Analyze 7.5 and crashes), takes dim[0] = 0 and pixdim 0 silently,
// and throws std::bad_alloc for absurd dims.
void checkNiftiHeader(const std::string& path, bool gz) {
  // The bytes of the (decompressed) file: the header, and the total length.
  std::string header;
  std::uint64_t length = 0;
  if (gz) {
    gzFile f = gzopen(path.c_str(), "rb");
    if (!f) throw Error(path, "cannot open the gzip stream");
    char buffer[65536];
    int n;
    while ((n = gzread(f, buffer, sizeof buffer)) > 0) {
      if (header.size() < 352) header.append(buffer, std::min<std::size_t>(n, 352 - header.size()));
      length += std::uint64_t(n);
    }
    int err = 0;
    const char* message = gzerror(f, &err);
    gzclose(f);
    if (n < 0 || (err != Z_OK && err != Z_STREAM_END))
      throw Error(path, std::string("corrupt gzip stream: ") + (message ? message : "?"));
  } else {
    header = readPrefix(path, 352);
    length = fs::file_size(path);
  }
  if (header.size() < 348) throw Error(path, "too short for a NIfTI header (348 bytes)");
  auto i32 = [&](std::size_t at) {
    std::int32_t v;
    std::memcpy(&v, header.data() + at, 4);
    return v;
  };
  auto i16 = [&](std::size_t at) {
    std::int16_t v;
    std::memcpy(&v, header.data() + at, 2);
    return v;
  };
  auto f32 = [&](std::size_t at) {
    float v;
    std::memcpy(&v, header.data() + at, 4);
    return v;
  };
  if (i32(0) != 348) {
    std::int32_t swapped = __builtin_bswap32(std::uint32_t(i32(0)));
    if (swapped == 348) throw Error(path, "big-endian NIfTI files are not supported");
    if (i32(0) == 540) throw Error(path, "NIfTI-2 files are not supported");
    throw Error(path, "not a NIfTI-1 file (sizeof_hdr is " + std::to_string(i32(0)) + ", not 348)");
  }
  if (header.compare(344, 4, std::string("n+1\0", 4)) != 0)
    throw Error(path, "not a single-file NIfTI-1 (.nii) file: its magic is not \"n+1\"");
  int rank = i16(40);
  if (rank < 1 || rank > 7)
    throw Error(path, "dim[0] = " + std::to_string(rank) + " is not in 1..7");
  std::int64_t dims[3] = {1, 1, 1}, voxels = 1;
  for (int a = 1; a <= rank; ++a) {
    std::int64_t d = i16(40 + 2 * a);
    if (d < 1)
      throw Error(path,
                  "dim[" + std::to_string(a) + "] = " + std::to_string(d) + " is not positive");
    if (a <= 3) dims[a - 1] = d;
    voxels *= (a <= 3 ? d : 1);  // a 4th dimension (time) is read at its first step
    if (a <= 3 && !(std::abs(f32(76 + 4 * a)) > 0))
      throw Error(path, "pixdim[" + std::to_string(a) + "] = " + std::to_string(f32(76 + 4 * a)) +
                            " is not a positive spacing");
  }
  checkVoxelCount(path, dims[0], dims[1], dims[2]);
  static const std::map<int, int> bytes = {{2, 1},  {4, 2},   {8, 4},   {16, 4},
                                           {64, 8}, {256, 1}, {512, 2}, {768, 4}};
  auto type = bytes.find(i16(70));
  if (type == bytes.end())
    throw Error(path, "unsupported NIfTI datatype " + std::to_string(i16(70)));
  if (i16(72) != type->second * 8)
    throw Error(path, "bitpix " + std::to_string(i16(72)) + " does not match datatype " +
                          std::to_string(i16(70)));
  double offset = f32(108);
  if (!(offset >= 348) || !std::isfinite(offset))
    throw Error(path, "vox_offset " + std::to_string(offset) + " is before the header's end");
  std::uint64_t need = std::uint64_t(offset) + std::uint64_t(voxels) * std::uint64_t(type->second);
  if (length < need) {
    std::ostringstream s;
    s << "truncated: the header promises " << need << " bytes, the file has " << length;
    throw Error(path, s.str());
  }
}

Volume readNifti(const std::string& path, const VolumeLoadOptions& options) {
  std::string head = readPrefix(path, 2);
  bool gz = head.size() == 2 && std::uint8_t(head[0]) == 0x1f && std::uint8_t(head[1]) == 0x8b;
  checkNiftiHeader(path, gz);
  vtkNew<vtkNIFTIImageReader> reader;
  if (!reader->CanReadFile(path.c_str())) throw Error(path, "not a NIfTI file (bad header)");
  VtkErrorTrap trap(reader);
  reader->SetFileName(path.c_str());
  reader->UpdateInformation();
  trap.check(path);
  vtkNIFTIImageHeader* h = reader->GetNIFTIHeader();
  if (h->GetDim(0) < 1 || h->GetDim(0) > 7)
    throw Error(path, "dim[0] = " + std::to_string(h->GetDim(0)) + " is not in 1..7");
  checkVoxelCount(path, h->GetDim(1), h->GetDim(0) >= 2 ? h->GetDim(2) : 1,
                  h->GetDim(0) >= 3 ? h->GetDim(3) : 1);
  for (int a = 1; a <= std::min<int>(3, int(h->GetDim(0))); ++a)
    if (!(std::abs(h->GetPixDim(a)) > 0))
      throw Error(path, "pixdim[" + std::to_string(a) + "] = " + std::to_string(h->GetPixDim(a)) +
                            " is not a positive spacing");
  reader->Update();
  trap.check(path);
  double slope = reader->GetRescaleSlope(), intercept = reader->GetRescaleIntercept();
  if (slope == 0 || !std::isfinite(slope)) slope = 1, intercept = 0;  // NIfTI: 0 means unset
  Conversion conv{slope, intercept, options.component, std::nullopt};
  Volume v = fromImageData(path, reader->GetOutput(), conv);

  auto orthonormalColumns = [](vtkMatrix4x4* m, glm::dmat3& dir) {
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
  // NIfTI's world is RAS; volray's is LPS (DICOM's and ITK's): negate x and y.
  const glm::dmat3 rasToLps(glm::dvec3(-1, 0, 0), glm::dvec3(0, -1, 0), glm::dvec3(0, 0, 1));
  v.direction = rasToLps * v.direction;
  v.origin = rasToLps * v.origin;
  v.finalize(path);
  return v;
}

// --- MetaImage -------------------------------------------------------------------------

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
    // VTK's MetaIO copies field names into fixed buffers (tools/fuzz.sh overflowed one with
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
  for (auto& x : out)
    if (!(s >> x)) throw Error(path, std::string(key) + " needs " + std::to_string(n) + " numbers");
  return out;
}

Volume readMetaImage(const std::string& path, const VolumeLoadOptions& options) {
  MetaHeader h = readMetaHeader(path);
  auto ndims = metaNumbers(path, h, "NDims", 1, true)[0];
  if (ndims != 3)
    throw Error(path, "NDims = " + std::to_string(int(ndims)) + "; only 3D volumes are supported");
  auto dims = metaNumbers(path, h, "DimSize", 3, true);
  checkVoxelCount(path, std::int64_t(dims[0]), std::int64_t(dims[1]), std::int64_t(dims[2]));
  static const std::map<std::string, int> sizes = {
      {"MET_UCHAR", 1}, {"MET_CHAR", 1}, {"MET_USHORT", 2}, {"MET_SHORT", 2},
      {"MET_UINT", 4},  {"MET_INT", 4},  {"MET_FLOAT", 4},  {"MET_DOUBLE", 8}};
  auto type = h.fields.count("ElementType") ? h.fields["ElementType"] : "";
  if (!sizes.count(type)) throw Error(path, "unsupported ElementType \"" + type + "\"");
  int components = 1;
  if (h.fields.count("ElementNumberOfChannels"))
    components = int(metaNumbers(path, h, "ElementNumberOfChannels", 1, true)[0]);
  std::string dataFile = h.fields["ElementDataFile"];
  bool compressed = h.fields.count("CompressedData") &&
                    (h.fields["CompressedData"] == "True" || h.fields["CompressedData"] == "true");
  std::uint64_t need = std::uint64_t(dims[0]) * std::uint64_t(dims[1]) * std::uint64_t(dims[2]) *
                       std::uint64_t(sizes.at(type)) * std::uint64_t(components);
  std::uint64_t have = 0;
  if (dataFile == "LOCAL") {
    have = fs::file_size(path) - h.headerBytes;
  } else {
    fs::path data = fs::path(path).parent_path() / dataFile;
    if (!fs::is_regular_file(data))
      throw Error(path, "its data file " + data.string() + " does not exist");
    have = fs::file_size(data);
  }
  if (!compressed && have < need) {
    throwTruncated(path, need, have);
  }

  vtkNew<vtkMetaImageReader> reader;
  Conversion conv;
  conv.component = options.component;
  Volume v = readWith(path, reader.Get(), conv);
  // vtkMetaImageReader ignores TransformMatrix: apply it here. Its nine numbers are the
  // directions of the i, j and k axes in turn (as ITK's MetaImageIO reads them).
  auto m = metaNumbers(path, h, "TransformMatrix", 9, false);
  if (m.empty()) m = metaNumbers(path, h, "Rotation", 9, false);
  if (m.empty()) m = metaNumbers(path, h, "Orientation", 9, false);
  if (!m.empty())
    for (int c = 0; c < 3; ++c) v.direction[c] = glm::dvec3(m[3 * c], m[3 * c + 1], m[3 * c + 2]);
  auto o = metaNumbers(path, h, "Offset", 3, false);
  if (o.empty()) o = metaNumbers(path, h, "Origin", 3, false);
  if (o.empty()) o = metaNumbers(path, h, "Position", 3, false);
  if (!o.empty()) v.origin = {o[0], o[1], o[2]};
  v.finalize(path);
  return v;
}

// --- legacy VTK (structured points) ---------------------------------------------------

std::size_t typeSize(const std::string& vtkName) {
  static const std::map<std::string, std::size_t> sizes = {
      {"unsigned_char", 1}, {"char", 1}, {"signed_char", 1}, {"unsigned_short", 2}, {"short", 2},
      {"unsigned_int", 4},  {"int", 4},  {"float", 4},       {"double", 8}};
  auto it = sizes.find(vtkName);
  return it == sizes.end() ? 0 : it->second;
}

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
  vtkNew<vtkStructuredPointsReader> reader;
  Conversion conv;
  conv.component = options.component;
  return readWith(path, reader.Get(), conv);
}

// --- NRRD ------------------------------------------------------------------------------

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
    // vtkNrrdReader's parser never returns on a header line holding a NUL (tools/fuzz.sh).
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

// vtkNrrdReader ignores the sign of "space directions" and takes a small first axis for
// vector components: the grid's geometry comes from this header instead.
Volume readNrrd(const std::string& path, const VolumeLoadOptions& options) {
  NrrdHeader h = readNrrdHeader(path);
  auto field = [&](const char* key) -> std::string {
    auto it = h.fields.find(key);
    return it == h.fields.end() ? "" : it->second;
  };
  int dimension = std::atoi(field("dimension").c_str());
  if (dimension != 3)
    throw Error(path, "dimension " + field("dimension") + "; only 3D volumes are supported");
  std::istringstream sz(field("sizes"));
  std::int64_t sizes[3] = {0, 0, 0};
  if (!(sz >> sizes[0] >> sizes[1] >> sizes[2]))
    throw Error(path, "\"sizes\" needs three integers");
  checkVoxelCount(path, sizes[0], sizes[1], sizes[2]);
  static const std::map<std::string, int> typeSizes = {
      {"uchar", 1},       {"unsigned char", 1}, {"uint8", 1},        {"uint8_t", 1},
      {"signed char", 1}, {"int8", 1},          {"int8_t", 1},       {"short", 2},
      {"int16", 2},       {"int16_t", 2},       {"ushort", 2},       {"unsigned short", 2},
      {"uint16", 2},      {"uint16_t", 2},      {"int", 4},          {"int32", 4},
      {"int32_t", 4},     {"uint", 4},          {"unsigned int", 4}, {"uint32", 4},
      {"uint32_t", 4},    {"float", 4},         {"double", 8}};
  auto type = typeSizes.find(field("type"));
  if (type == typeSizes.end()) throw Error(path, "unsupported type \"" + field("type") + "\"");
  std::string encoding = field("encoding");
  if (encoding != "raw" && encoding != "gzip" && encoding != "gz")
    throw Error(path, "encoding \"" + encoding + "\" is not supported (raw or gzip)");
  std::string dataFile = field("data file").empty() ? field("datafile") : field("data file");
  std::uint64_t have = 0;
  if (dataFile.empty() && !h.terminated)
    throw Error(path, "the NRRD header has no blank line before its data, and no data file");
  if (dataFile.empty()) {
    have = fs::file_size(path) - h.headerBytes;
  } else {
    fs::path data = fs::path(path).parent_path() / dataFile;
    if (!fs::is_regular_file(data))
      throw Error(path, "its data file " + data.string() + " does not exist");
    have = fs::file_size(data);
  }
  std::uint64_t need = std::uint64_t(sizes[0]) * sizes[1] * sizes[2] * type->second;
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
    std::istringstream s(field("spacings"));
    s >> spacing.x >> spacing.y >> spacing.z;
  }
  std::string so = field("space origin");
  if (!so.empty()) {
    char open = 0, c1 = 0, c2 = 0;
    std::istringstream s(so);
    s >> open >> origin.x >> c1 >> origin.y >> c2 >> origin.z;
  }
  std::string space = field("space");
  if (space == "right-anterior-superior" || space == "RAS") {
    const glm::dmat3 rasToLps(glm::dvec3(-1, 0, 0), glm::dvec3(0, -1, 0), glm::dvec3(0, 0, 1));
    direction = rasToLps * direction;
    origin = rasToLps * origin;
  }
  vtkNew<vtkNrrdReader> reader;
  Conversion conv;
  conv.component = options.component;
  conv.headerDims = glm::ivec3(int(sizes[0]), int(sizes[1]), int(sizes[2]));
  Volume v = readWith(path, reader.Get(), conv);
  v.spacing = spacing;
  v.direction = direction;
  v.origin = origin;
  v.finalize(path);
  return v;
}

int vtkTypeOf(ScalarType t) {
  switch (t) {
    case ScalarType::u8:
      return VTK_UNSIGNED_CHAR;
    case ScalarType::i8:
      return VTK_SIGNED_CHAR;
    case ScalarType::u16:
      return VTK_UNSIGNED_SHORT;
    case ScalarType::i16:
      return VTK_SHORT;
    case ScalarType::u32:
      return VTK_UNSIGNED_INT;
    case ScalarType::i32:
      return VTK_INT;
    case ScalarType::f32:
      return VTK_FLOAT;
    case ScalarType::f64:
      return VTK_DOUBLE;
  }
  return VTK_FLOAT;
}

// --- raw -------------------------------------------------------------------------------

Volume readRaw(const std::string& path, const RawLayout& raw) {
  checkVoxelCount(path, raw.dims.x, raw.dims.y, raw.dims.z);
  int vtkType = vtkTypeOf(raw.type);
  std::size_t bytes = bytesPerValue(raw.type);
  std::uint64_t need =
      std::uint64_t(raw.dims.x) * raw.dims.y * raw.dims.z * bytes + raw.headerBytes;
  std::uint64_t have = fs::file_size(path);
  if (have != need) {
    std::ostringstream s;
    s << "holds " << have << " bytes; " << raw.dims.x << " x " << raw.dims.y << " x " << raw.dims.z
      << " " << toString(raw.type) << " voxels" << (raw.headerBytes ? " after the header" : "")
      << " need " << need;
    throw Error(path, s.str());
  }
  vtkNew<vtkImageReader> reader;
  VtkErrorTrap trap(reader);
  reader->SetFileName(path.c_str());
  reader->SetFileDimensionality(3);
  reader->SetDataScalarType(vtkType);
  reader->SetNumberOfScalarComponents(1);
  reader->SetDataExtent(0, raw.dims.x - 1, 0, raw.dims.y - 1, 0, raw.dims.z - 1);
  reader->SetDataSpacing(raw.spacing.x, raw.spacing.y, raw.spacing.z);
  reader->SetHeaderSize(raw.headerBytes);
  reader->FileLowerLeftOn();  // x fastest from the first row: no image-style row flip
  if (raw.bigEndian)
    reader->SetDataByteOrderToBigEndian();
  else
    reader->SetDataByteOrderToLittleEndian();
  reader->Update();
  trap.check(path);
  return fromImageData(path, reader->GetOutput());
}

// --- DICOM (vtk-dicom) -----------------------------------------------------------------

bool hasDicomMagic(const std::string& path) {
  std::string head = readPrefix(path, 132);
  return head.size() == 132 && head.compare(128, 4, "DICM") == 0;
}

struct ScannedFolder {
  vtkNew<vtkDICOMDirectory> directory;
  explicit ScannedFolder(const std::string& folder) {
    directory->SetDirectoryName(folder.c_str());
    directory->SetScanDepth(1);
    directory->RequirePixelDataOn();
    directory->Update();
  }
  std::string uid(int s) {
    return directory->GetMetaDataForSeries(s)->Get(DC::SeriesInstanceUID).AsString();
  }
};

DicomSeries describe(ScannedFolder& scan, int s) {
  vtkDICOMMetaData* meta = scan.directory->GetMetaDataForSeries(s);
  return {scan.uid(s), meta->Get(DC::Modality).AsString(),
          meta->Get(DC::SeriesDescription).AsString(),
          int(scan.directory->GetFileNamesForSeries(s)->GetNumberOfValues())};
}

// vtk-dicom's reader sorts slices by ImagePositionPatient along the slice normal and takes
// the spacing from the positions; it keeps a uniform grid across a missing slice, so the
// spacings are checked here and a gap or an uneven spacing becomes a warning with numbers.
void checkSliceSpacing(const std::string& path, vtkDICOMReader* reader, Volume& v) {
  vtkDICOMMetaData* meta = reader->GetMetaData();
  vtkIntArray* files = reader->GetFileIndexArray();
  if (!meta || !files || files->GetNumberOfTuples() < 3) return;
  const vtkDICOMValue& iop = meta->Get(0, DC::ImageOrientationPatient);
  if (iop.GetNumberOfValues() < 6) return;
  glm::dvec3 row(iop.GetDouble(0), iop.GetDouble(1), iop.GetDouble(2));
  glm::dvec3 col(iop.GetDouble(3), iop.GetDouble(4), iop.GetDouble(5));
  glm::dvec3 normal = glm::normalize(glm::cross(row, col));
  std::vector<double> positions;
  for (vtkIdType k = 0; k < files->GetNumberOfTuples(); ++k) {
    const vtkDICOMValue& ipp = meta->Get(int(files->GetComponent(k, 0)), DC::ImagePositionPatient);
    if (ipp.GetNumberOfValues() < 3) return;
    positions.push_back(
        glm::dot(normal, glm::dvec3(ipp.GetDouble(0), ipp.GetDouble(1), ipp.GetDouble(2))));
  }
  std::vector<double> gaps;
  for (std::size_t k = 1; k < positions.size(); ++k)
    gaps.push_back(std::abs(positions[k] - positions[k - 1]));
  std::vector<double> sorted = gaps;
  std::sort(sorted.begin(), sorted.end());
  double typical = sorted[sorted.size() / 2];
  for (std::size_t k = 0; k < gaps.size(); ++k) {
    if (std::abs(gaps[k] - typical) > 0.01 * typical + 1e-6) {
      std::ostringstream s;
      s.precision(4);
      s << path << ": slices " << k << " and " << k + 1 << " are " << gaps[k]
        << " mm apart where the series' "
        << "spacing is " << typical << " mm ("
        << (gaps[k] > typical ? "a gap: a missing slice?" : "uneven spacing") << "); the grid uses "
        << v.spacing.z << " mm throughout";
      v.warnings.push_back(s.str());
    }
  }
}

Volume readDicom(const std::string& path, const VolumeLoadOptions& options) {
  bool isFolder = fs::is_directory(path);
  std::string folder = isFolder ? path : fs::path(path).parent_path().string();
  if (folder.empty()) folder = ".";
  ScannedFolder scan(folder);
  int n = scan.directory->GetNumberOfSeries();
  if (n == 0) throw Error(path, "no DICOM series with pixel data in " + folder);
  int chosen = -1;
  for (int s = 0; s < n && chosen < 0; ++s) {
    if (!options.series.empty()) {
      if (scan.uid(s) == options.series) chosen = s;
    } else if (!isFolder) {
      vtkStringArray* names = scan.directory->GetFileNamesForSeries(s);
      for (vtkIdType k = 0; k < names->GetNumberOfValues(); ++k)
        if (std::error_code e;
            fs::equivalent(fs::path(std::string(names->GetValue(k))), fs::path(path), e))
          chosen = s;
    } else if (n == 1) {
      chosen = 0;
    }
  }
  if (chosen < 0) {
    std::string list;
    for (int s = 0; s < n; ++s) {
      DicomSeries d = describe(scan, s);
      list += (s ? "; " : "") + d.uid + " (" + d.modality + ", " + std::to_string(d.files) +
              " files" + (d.description.empty() ? "" : ", \"" + d.description + "\"") + ")";
    }
    throw Error(path,
                (options.series.empty()
                     ? "holds " + std::to_string(n) + " series: choose one with --series UID: "
                     : "has no series " + options.series + "; it holds: ") +
                    list);
  }
  vtkNew<vtkDICOMReader> reader;
  VtkErrorTrap trap(reader);
  reader->SetFileNames(scan.directory->GetFileNamesForSeries(chosen));
  reader->SetMemoryRowOrderToFileNative();  // rows as stored; the patient matrix places them
  reader->AutoRescaleOn();                  // RescaleSlope / RescaleIntercept applied (CT in HU)
  reader->Update();
  trap.check(path);
  Conversion conv;
  conv.component = options.component;
  Volume v = fromImageData(path, reader->GetOutput(), conv);
  // vtkDICOMReader's output is right only with its PatientMatrix applied (LPS).
  if (vtkMatrix4x4* m = reader->GetPatientMatrix()) {
    glm::dmat3 dir;
    for (int c = 0; c < 3; ++c)
      dir[c] = glm::dvec3(m->GetElement(0, c), m->GetElement(1, c), m->GetElement(2, c));
    glm::dvec3 t(m->GetElement(0, 3), m->GetElement(1, 3), m->GetElement(2, 3));
    v.origin = dir * v.origin + t;
    v.direction = dir * v.direction;
  }
  checkSliceSpacing(path, reader, v);
  v.finalize(path);
  return v;
}

// --- writing ---------------------------------------------------------------------------

vtkSmartPointer<vtkImageData> toImageData(const Volume& v, bool withGeometry) {
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(v.dims.x, v.dims.y, v.dims.z);
  image->SetSpacing(v.spacing.x, v.spacing.y, v.spacing.z);
  if (withGeometry) {
    image->SetOrigin(v.origin.x, v.origin.y, v.origin.z);
    double m[9];
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) m[3 * r + c] = v.direction[c][r];
    image->SetDirectionMatrix(m);
  }
  image->AllocateScalars(vtkTypeOf(v.storedType), 1);
  vtkDataArray* a = image->GetPointData()->GetScalars();
  for (std::size_t k = 0; k < v.values.size(); ++k) a->SetComponent(vtkIdType(k), 0, v.values[k]);
  return image;
}

}  // namespace

std::vector<DicomSeries> listDicomSeries(const std::string& folder) {
  ScannedFolder scan(folder);
  std::vector<DicomSeries> out;
  for (int s = 0; s < scan.directory->GetNumberOfSeries(); ++s) out.push_back(describe(scan, s));
  return out;
}

std::string writeDicomSeries(const std::string& folder, const std::string& prefix, const Volume& v,
                             double rescaleSlope, double rescaleIntercept) {
  vtkNew<vtkDICOMCTGenerator> generator;
  vtkNew<vtkDICOMMetaData> meta;
  std::string uid = vtkDICOMUIDGenerator::GetDefault()->GenerateUID(DC::SeriesInstanceUID);
  meta->Set(DC::SeriesInstanceUID, uid);
  meta->Set(DC::SeriesDescription, prefix);
  // Stored integers, as a scanner writes them: stored = (value - intercept) / slope.
  Volume stored = v;
  stored.storedType = ScalarType::u16;
  for (float& x : stored.values) {
    double s = std::round((x - rescaleIntercept) / rescaleSlope);
    if (s < 0 || s > 65535) throw Error(folder, "a value does not fit 16 bits with this rescale");
    x = float(s);
  }
  vtkSmartPointer<vtkImageData> image = toImageData(stored, false);
  vtkNew<vtkMatrix4x4> m;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) m->SetElement(r, c, v.direction[c][r]);
    m->SetElement(r, 3, v.origin[r]);
  }
  vtkNew<vtkDICOMWriter> writer;
  VtkErrorTrap trap(writer), generatorTrap(generator);
  writer->SetInputData(image);
  writer->SetGenerator(generator);
  writer->SetMetaData(meta);
  writer->SetPatientMatrix(m);
  writer->SetMemoryRowOrderToFileNative();
  writer->SetRescaleSlope(rescaleSlope);
  writer->SetRescaleIntercept(rescaleIntercept);
  writer->SetFilePrefix(folder.c_str());
  writer->SetFilePattern(("%s/" + prefix + "%04d.dcm").c_str());
  writer->Write();
  generatorTrap.check(folder);
  trap.check(folder);
  // The generator makes its own SeriesInstanceUID: find the series by its description.
  for (const DicomSeries& s : listDicomSeries(folder))
    if (s.description == prefix) return s.uid;
  throw Error(folder, "the written series is not found");
}

std::vector<std::string> supportedVolumeExtensions() {
  return {".vti", ".vtk", ".nii", ".nii.gz", ".mha", ".mhd", ".nrrd", ".nhdr"};
}

Volume readVolume(const std::string& path, const VolumeLoadOptions& options) {
  quietVtk();
  std::error_code ec;
  if (!fs::exists(path, ec)) throw Error(path, "no such file");
  if (fs::is_directory(path, ec)) return readDicom(path, options);
  if (fs::file_size(path, ec) == 0) throw Error(path, "the file is empty");
  if (!std::ifstream(path).good()) throw Error(path, "cannot be opened for reading");
  if (options.component < 0) throw Error(path, "the component index must not be negative");
  try {
    if (options.raw) return readRaw(path, *options.raw);
    if (endsWith(path, ".dcm") || hasDicomMagic(path)) return readDicom(path, options);
    switch (formatOf(path)) {
      case Format::vti:
        return readVti(path, options);
      case Format::legacyVtk:
        return readLegacyVtk(path, options);
      case Format::nifti:
        return readNifti(path, options);
      case Format::metaImage:
        return readMetaImage(path, options);
      case Format::nrrd:
        return readNrrd(path, options);
    }
  } catch (const std::bad_alloc&) {
    throw Error(path, "not enough memory to read this volume");
  }
  throw Error(path, "unsupported volume format");
}

void writeVolume(const std::string& path, const Volume& v) {
  quietVtk();
  Format format = formatOf(path);
  if (format == Format::nrrd) throw Error(path, "VTK has no NRRD writer");
  if (format == Format::metaImage) {
    // vtkMetaImageWriter derives its .raw name from the file name, so it writes in place.
    // It writes neither direction nor origin: it serves the voxels and spacing, and the
    // tests check the rest with hand-written headers.
    vtkNew<vtkMetaImageWriter> w;
    w->SetInputData(toImageData(v, true));
    w->SetFileName(path.c_str());
    w->SetCompression(false);
    w->Write();
    if (!fs::exists(path)) throw Error(path, "could not write the volume");
    return;
  }
  writeThroughTemporary(path, [&](const std::string& tmp) {
    bool ok = false;
    if (format == Format::vti) {
      vtkNew<vtkXMLImageDataWriter> w;
      w->SetInputData(toImageData(v, true));
      w->SetFileName(tmp.c_str());
      ok = w->Write() == 1;
    } else if (format == Format::legacyVtk) {
      vtkNew<vtkStructuredPointsWriter> w;
      w->SetInputData(toImageData(v, true));
      w->SetFileName(tmp.c_str());
      w->SetFileTypeToBinary();
      ok = w->Write() == 1;
    } else {  // NIfTI
      vtkNew<vtkNIFTIImageWriter> w;
      w->SetInputData(toImageData(v, false));
      vtkNew<vtkMatrix4x4> m;
      // volray's LPS back to NIfTI's RAS.
      const glm::dmat3 lpsToRas(glm::dvec3(-1, 0, 0), glm::dvec3(0, -1, 0), glm::dvec3(0, 0, 1));
      glm::dmat3 direction = lpsToRas * v.direction;
      glm::dvec3 origin = lpsToRas * v.origin;
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) m->SetElement(r, c, direction[c][r]);
        m->SetElement(r, 3, origin[r]);
      }
      w->SetQFormMatrix(m);
      w->SetSFormMatrix(m);
      w->SetFileName(tmp.c_str());
      w->Write();
      ok = fs::exists(tmp);
    }
    if (!ok) throw Error(path, "could not write the volume");
  });
}

}  // namespace volray
