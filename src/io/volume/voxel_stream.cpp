#include "io/volume/voxel_stream.hpp"

#include <fcntl.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <type_traits>
#include <vector>

#include "core/error.hpp"
#include "io/volume/guards.hpp"

namespace volray {

namespace {

// A file read through zlib, which reads a plain file as it is and a gzip stream inflated.
class Stream {
 public:
  // zlib reads from where the descriptor stands: `start` (after an attached NRRD header).
  Stream(const std::string& path, const VoxelLayout& layout) : path_(path), layout_(layout) {
    int fd = ::open(layout.file.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0 || ::lseek(fd, off_t(layout.start), SEEK_SET) != off_t(layout.start) ||
        !(f_ = gzdopen(fd, "rb"))) {
      if (fd >= 0) ::close(fd);
      throw Error(path, "cannot open " + layout.file + " for reading");
    }
    gzbuffer(f_, 1 << 20);
  }
  ~Stream() { gzclose(f_); }
  Stream(const Stream&) = delete;
  Stream& operator=(const Stream&) = delete;

  // Exactly n bytes at the current position, or the error of a cut or corrupt file.
  void read(char* p, std::size_t n) {
    std::size_t got = take(p, n);
    if (got < n) truncated(position_ + toEnd());
  }
  // On to `at` (forward): an lseek in a plain file, inflating through a gzip stream.
  void skipTo(std::uint64_t at) {
    if (at <= position_) return;
    if (gzseek(f_, z_off_t(at - position_), SEEK_CUR) < 0) corrupt();
    position_ = at;
  }
  // A gzip stream is read to its end: zlib checks its CRC and length there, and the file
  // must hold every byte the header declares.
  void finish() {
    if (!layout_.gzip) return;
    std::uint64_t total = position_ + toEnd();
    if (total < layout_.need) truncated(total);
  }

 private:
  std::size_t take(char* p, std::size_t n) {
    std::size_t got = 0;
    while (got < n) {
      int r = gzread(f_, p + got, unsigned(std::min<std::size_t>(n - got, 1u << 30)));
      if (r < 0) corrupt();
      if (r == 0) break;
      got += std::size_t(r);
    }
    int err = Z_OK;
    gzerror(f_, &err);
    if (err != Z_OK && err != Z_STREAM_END) corrupt();
    position_ += got;
    return got;
  }
  std::uint64_t toEnd() {
    std::vector<char> scratch(1 << 20);
    std::uint64_t rest = 0;
    for (std::size_t got; (got = take(scratch.data(), scratch.size())) > 0;) rest += got;
    return rest;
  }
  [[noreturn]] void corrupt() {
    int err = Z_OK;
    const char* text = gzerror(f_, &err);
    throw Error(path_, "corrupt gzip stream: " + gzipErrorText(text, layout_.file));
  }
  [[noreturn]] void truncated(std::uint64_t have) { throwTruncatedVoxels(path_, layout_, have); }

  const std::string& path_;
  const VoxelLayout& layout_;
  gzFile f_ = nullptr;
  std::uint64_t position_ = 0;
};

template <class T>
T element(const char* p, bool swap) {
  T x;
  std::memcpy(&x, p, sizeof x);
  if (swap) {
    auto* b = reinterpret_cast<unsigned char*>(&x);
    std::reverse(b, b + sizeof x);
  }
  return x;
}

template <class T>
void readAs(Stream& in, const VoxelLayout& layout, std::int64_t frame,
            const ComponentChoice& choice, double slope, double intercept, Volume& v) {
  const std::size_t slice = std::size_t(layout.dims.x) * layout.dims.y, n = v.voxelCount();
  // Interleaved: a block is one time point of every component, read a slice of voxels (each
  // its `components` values) at a time. Else NIfTI's order: x, y, z, t, then the vector
  // component, block c * frames + t, one component of one time point.
  const std::size_t perVoxel = layout.interleaved ? std::size_t(layout.components) : 1;
  const std::uint64_t block = std::uint64_t(n) * perVoxel * sizeof(T);
  std::vector<std::int64_t> blocks;
  if (layout.interleaved)
    blocks.push_back(frame);
  else if (choice.magnitude)
    for (std::int64_t c = 0; c < layout.components; ++c)
      blocks.push_back(c * layout.frames + frame);
  else
    blocks.push_back(std::int64_t(choice.index) * layout.frames + frame);
  // The values taken of a voxel's `perVoxel` in a block: one (the chosen), or all (magnitude).
  const std::size_t first = layout.interleaved && !choice.magnitude ? choice.index : 0,
                    taken = layout.interleaved && choice.magnitude ? perVoxel : 1;
  // Integers of up to 16 bits with a unit slope go straight to codes: code = stored - the
  // type's least value. Anything else to floats (finalize holds integer ones as codes).
  constexpr bool small = std::is_integral_v<T> && sizeof(T) <= 2;
  const bool toCodes = small && !choice.magnitude && slope == 1 &&
                       intercept == std::floor(intercept) && std::abs(intercept) < 1 << 23;
  std::vector<float>& floats = v.values.held();
  if (toCodes) {
    v.codes.resize(n);
    v.codeOrigin = double(std::numeric_limits<T>::lowest()) + intercept;
  } else {
    floats.assign(n, 0.0f);
  }
  std::vector<char> bytes(slice * perVoxel * sizeof(T));
  for (std::int64_t b : blocks) {
    in.skipTo(layout.offset + std::uint64_t(b) * block);
    for (int k = 0; k < layout.dims.z; ++k) {
      in.read(bytes.data(), bytes.size());
      std::size_t to = std::size_t(layout.reverseSlices ? layout.dims.z - 1 - k : k) * slice;
      for (std::size_t i = 0; i < slice; ++i) {
        for (std::size_t c = first; c < first + taken; ++c) {
          T x = element<T>(&bytes[(i * perVoxel + c) * sizeof(T)], layout.swap);
          if (toCodes) {
            v.codes[to + i] = std::uint16_t(std::int32_t(x) - std::numeric_limits<T>::lowest());
          } else {
            double value = double(x) * slope + intercept;
            floats[to + i] =
                choice.magnitude ? float(floats[to + i] + value * value) : float(value);
          }
        }
      }
    }
  }
  if (choice.magnitude)
    for (float& x : floats) x = std::sqrt(x);
}

}  // namespace

void throwTruncatedVoxels(const std::string& path, const VoxelLayout& layout, std::uint64_t have) {
  std::ostringstream s;
  s << "truncated: the header promises " << layout.need << " bytes, the "
    << (layout.pair ? "image file" : "file") << " has " << have;
  throw Error(path, s.str());
}

std::string gzipErrorText(const char* text, const std::string& file) {
  std::string t = text && *text ? text : "?";
  if (t.rfind(file + ": ", 0) == 0) t.erase(0, file.size() + 2);
  // A stream opened on a descriptor (gzdopen) names itself "<fd:N>".
  if (std::size_t colon = t.find(">: "); t.rfind("<fd:", 0) == 0 && colon != std::string::npos)
    t.erase(0, colon + 3);
  return t;
}

void readVoxels(const std::string& path, const VoxelLayout& layout, std::int64_t frame,
                const ComponentChoice& choice, double slope, double intercept, Volume& v) {
  v.dims = layout.dims;
  chooseComponent(path, int(layout.components), choice, v);
  v.frames = int(layout.frames);
  v.frameShown = int(frame);
  Stream in(path, layout);
  switch (layout.type) {
#define VOLRAY_CASE(STYPE, CTYPE)                                  \
  case ScalarType::STYPE:                                          \
    readAs<CTYPE>(in, layout, frame, choice, slope, intercept, v); \
    break;
    VOLRAY_CASE(u8, std::uint8_t)
    VOLRAY_CASE(i8, std::int8_t)
    VOLRAY_CASE(u16, std::uint16_t)
    VOLRAY_CASE(i16, std::int16_t)
    VOLRAY_CASE(u32, std::uint32_t)
    VOLRAY_CASE(i32, std::int32_t)
    VOLRAY_CASE(f32, float)
    VOLRAY_CASE(f64, double)
#undef VOLRAY_CASE
  }
  v.storedType = layout.type;
  in.finish();
}

}  // namespace volray
