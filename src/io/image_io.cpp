#include "io/image_io.hpp"

#include <OpenImageIO/imageio.h>
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <vector>

#include "core/error.hpp"
#include "core/file_write.hpp"
#include "core/paths.hpp"
#include "io/quiet_stderr.hpp"

namespace fs = std::filesystem;

namespace volray {

namespace {

template <class T>
std::vector<T> quantise(const Image& image, double maxValue) {
  std::vector<T> out(std::size_t(image.width) * image.height * 3);
  for (std::size_t p = 0; p < image.pixels.size(); ++p)
    for (int c = 0; c < 3; ++c) out[3 * p + c] = T(quantised(image.pixels[p][c], maxValue));
  return out;
}

// Writes `image` at `tmp` in the format that `path`'s extension names.
void writeImageFile(const std::string& path, const std::string& tmp, const Image& image,
                    const std::string& description) {
  std::string ext = path == "-" ? ".png" : lowerExtension(path);  // "-": PNG on stdout
  auto out = OIIO::ImageOutput::create(ext.substr(1) == "tif" ? "tiff" : ext.substr(1));
  if (!out) throw Error(path, "cannot write this image format: " + OIIO::geterror());
  bool ok = false;
  if (ext == ".png") {
    auto data = quantise<std::uint8_t>(image, 255.0);
    OIIO::ImageSpec spec(image.width, image.height, 3, OIIO::TypeDesc::UINT8);
    if (!description.empty()) spec.attribute("ImageDescription", description);
    ok = out->open(tmp, spec) && out->write_image(OIIO::TypeDesc::UINT8, data.data());
  } else if (ext == ".tif" || ext == ".tiff") {
    auto data = quantise<std::uint16_t>(image, 65535.0);
    OIIO::ImageSpec spec(image.width, image.height, 3, OIIO::TypeDesc::UINT16);
    if (!description.empty()) spec.attribute("ImageDescription", description);
    ok = out->open(tmp, spec) && out->write_image(OIIO::TypeDesc::UINT16, data.data());
  } else if (ext == ".exr") {
    OIIO::ImageSpec spec(image.width, image.height, 4, OIIO::TypeDesc::FLOAT);
    spec.channelnames = {"R", "G", "B", "A"};
    spec.alpha_channel = 3;
    if (!description.empty()) spec.attribute("ImageDescription", description);
    ok = out->open(tmp, spec) && out->write_image(OIIO::TypeDesc::FLOAT, image.pixels.data());
  } else {
    throw Error(path, "unsupported image extension \"" + ext + "\" (use .png, .tif or .exr)");
  }
  std::string err = out->geterror();
  ok = out->close() && ok;
  // The write's and the close's messages, one line: "A; B" (OpenImageIO ran them together).
  std::string closing = out->geterror();
  if (!err.empty() && !closing.empty()) err += "; ";
  err += closing;
  for (char& c : err)
    if (c == '\n') c = ' ';
  // OpenImageIO names the file it was given, the temporary: the user knows only `path`.
  for (std::size_t at = err.find(tmp); !tmp.empty() && at != std::string::npos;
       at = err.find(tmp, at + path.size()))
    err.replace(at, tmp.size(), path);
  if (!ok) throw Error(path, "could not write the image" + (err.empty() ? "" : ": " + err));
}

// OpenImageIO's error text, first line only (the next ones repeat it in the reader's words).
std::string oneLine(std::string text) {
  while (!text.empty() && (text.front() == '\n' || text.front() == ' ')) text.erase(0, 1);
  text = text.substr(0, text.find_first_of("\r\n"));
  while (!text.empty() && text.back() == ' ') text.pop_back();
  return text;
}

// Whether every strip (or tile) of a classic TIFF's first image lies inside the file.
// OpenImageIO 2.4's TIFF reader inflates a strip cut by the file's end from a buffer whose
// tail it never filled (valgrind: uninitialised reads in zlib), so a cut TIFF is refused
// before it is opened. A file this does not understand (BigTIFF) is left to the reader.
bool tiffStripsInside(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) return false;
  const std::uint64_t size = std::uint64_t(in.tellg());
  // The `n` bytes at `at` (only those: the image data is OpenImageIO's to read), or "".
  auto bytesAt = [&](std::uint64_t at, std::uint64_t n) {
    std::string b;
    if (at > size || n > size - at) return b;
    b.resize(std::size_t(n));
    in.clear();
    in.seekg(std::streamoff(at));
    if (!in.read(b.data(), std::streamsize(n))) b.clear();
    return b;
  };
  const std::string head = bytesAt(0, 8);
  if (head.size() < 8) return false;
  const bool big = head[0] == 'M';
  // An unsigned integer of `n` bytes at `at` of `b`, in the file's byte order.
  auto u = [big](const std::string& b, std::size_t at, int n) {
    std::uint64_t v = 0;
    for (int k = 0; k < n; ++k)
      v |= std::uint64_t(std::uint8_t(b[at + (big ? n - 1 - k : k)])) << (8 * k);
    return v;
  };
  if (u(head, 2, 2) != 42) return u(head, 2, 2) == 43;  // BigTIFF: not checked here
  const std::uint64_t ifd = u(head, 4, 4);
  const std::string count = bytesAt(ifd, 2);
  if (count.size() < 2 || u(count, 0, 2) > 4096) return false;
  const std::string dir = bytesAt(ifd + 2, 12 * u(count, 0, 2));
  if (dir.empty()) return false;
  // Tag -> its values (SHORT or LONG), for the four tags that place the image data.
  std::map<int, std::vector<std::uint64_t>> values;
  for (std::size_t at = 0; at + 12 <= dir.size(); at += 12) {
    const int tag = int(u(dir, at, 2)), type = int(u(dir, at + 2, 2));
    const std::uint64_t n = u(dir, at + 4, 4);
    if (tag != 273 && tag != 279 && tag != 324 && tag != 325) continue;
    const int width = type == 3 ? 2 : type == 4 ? 4 : 0;
    if (!width || n > (1u << 24)) return false;
    const std::string array =
        n * width <= 4 ? dir.substr(at + 8, 4) : bytesAt(u(dir, at + 8, 4), n * width);
    if (array.size() < n * width) return false;
    for (std::uint64_t k = 0; k < n; ++k) values[tag].push_back(u(array, k * width, width));
  }
  for (auto [offsets, counts] : {std::pair{273, 279}, {324, 325}}) {
    const auto& o = values[offsets];
    const auto& c = values[counts];
    if (o.size() != c.size()) return false;
    for (std::size_t k = 0; k < o.size(); ++k)
      if (o[k] + c[k] > size) return false;
  }
  return true;
}

}  // namespace

bool isWholePng(const std::string& path) {
  // A whole PNG starts with its signature and ends with its IEND chunk (checked without
  // libpng, which prints what it finds wrong to stderr).
  static const unsigned char signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  static const unsigned char iend[12] = {0, 0, 0, 0, 'I', 'E', 'N', 'D', 0xAE, 0x42, 0x60, 0x82};
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  std::streamoff size = in ? std::streamoff(in.tellg()) : 0;
  unsigned char head[8] = {}, tail[12] = {};
  if (size < 20) return false;
  in.seekg(0);
  in.read(reinterpret_cast<char*>(head), 8);
  in.seekg(size - 12);
  in.read(reinterpret_cast<char*>(tail), 12);
  return in && std::memcmp(head, signature, 8) == 0 && std::memcmp(tail, iend, 12) == 0;
}

void writeImage(const std::string& path, const Image& image, const std::string& description,
                const Alongside& alongside) {
  // Read back before it replaces anything: some writers (libpng on a full disk) report no
  // error for a file they cut short.
  writeThroughTemporary(
      path, [&](const std::string& tmp) { writeImageFile(path, tmp, image, description); },
      [&](const std::string& tmp) {
        if (path == "-" || lowerExtension(path) == ".png") {
          if (!isWholePng(tmp)) throw Error(path, "the written image is cut short (a full disk?)");
        } else {
          Image back;
          try {
            back = readImage(tmp);
          } catch (const Error&) {
            throw Error(path, "the written image does not read back whole (a full disk?)");
          }
          if (back.width != image.width || back.height != image.height)
            throw Error(path, "the written image does not read back at its size");
        }
        if (alongside) alongside();
      });
}

Image readImage(const std::string& path) {
  requireRegularFile(path, "an image");  // a pipe would block the reader until a writer came
  const std::string ext = lowerExtension(path);
  if (ext == ".png" && !isWholePng(path))
    throw Error(path, "cannot read the image: not a whole PNG (cut short, or not a PNG)");
  if ((ext == ".tif" || ext == ".tiff") && !tiffStripsInside(path))
    throw Error(path, "cannot read the image: its strips reach past the file's end (cut short?)");
  QuietStderr quiet;
  auto in = OIIO::ImageInput::open(path);
  if (!in) throw Error(path, "cannot read the image: " + oneLine(OIIO::geterror()));
  const OIIO::ImageSpec& spec = in->spec();
  int channels = spec.nchannels;
  // What a header declares is checked before it is allocated (a 100000 x 100000 PNG header
  // is 60 bytes): volray's own images are at most 2^27 pixels.
  constexpr double kMaxPixels = double(1 << 27);
  if (spec.width < 1 || spec.height < 1 || channels < 1 || channels > 64 ||
      double(spec.width) * spec.height > kMaxPixels)
    throw Error(path, "declares " + std::to_string(spec.width) + " x " +
                          std::to_string(spec.height) + " pixels of " + std::to_string(channels) +
                          " channels: not an image volray reads (at most 2^27 pixels)");
  std::vector<float> data(std::size_t(spec.width) * spec.height * channels);
  // A reader may fill what it could not read and say so only in its error text (libtiff
  // on a cut strip): any error text is a failed read.
  bool read = in->read_image(0, 0, 0, channels, OIIO::TypeDesc::FLOAT, data.data());
  std::string error = in->geterror();
  if (!read || !error.empty())
    throw Error(path, "cannot read the image: " + oneLine(error.empty() ? "unknown error" : error));
  Image image(spec.width, spec.height);
  for (std::size_t p = 0; p < image.pixels.size(); ++p) {
    const float* s = &data[p * channels];
    glm::vec4 v(0, 0, 0, 1);
    for (int c = 0; c < std::min(channels, 4); ++c) v[c] = s[c];
    if (channels < 3) v = glm::vec4(glm::vec3(s[0]), channels == 2 ? s[1] : 1.0f);
    image.pixels[p] = v;
  }
  return image;
}

std::string readImageDescription(const std::string& path) {
  requireRegularFile(path, "an image");
  QuietStderr quiet;
  auto in = OIIO::ImageInput::open(path);
  if (!in) throw Error(path, "cannot read the image: " + oneLine(OIIO::geterror()));
  std::string description = in->spec().get_string_attribute("ImageDescription");
  in->close();
  return description;
}

}  // namespace volray
