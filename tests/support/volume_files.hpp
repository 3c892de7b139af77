// Volumes and hand-written files for the reader tests (tests/io/volume/*), shared.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "core/error.hpp"
#include "io/volume_reader.hpp"
#include "support/phantoms.hpp"
#include "support/temp_dir.hpp"

namespace volray::test {

// int16 values over the CT range, different in every voxel.
inline Volume ctLike() {
  Volume v = test::makeVolume(
      {5, 4, 3}, {0.5, 0.75, 2.0}, {10, -20, 30},
      [](const glm::dvec3& p) { return std::round(-1024 + 37 * p.x + 11 * p.y + 3 * p.z); },
      ScalarType::i16);
  return v;
}

inline void expectSameVoxels(const Volume& a, const Volume& b) {
  ASSERT_EQ(a.dims, b.dims);
  ASSERT_EQ(a.storedCount(), b.storedCount());
  for (std::size_t k = 0; k < a.storedCount(); ++k) ASSERT_EQ(a.value(k), b.value(k)) << k;
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(a.spacing[c], b.spacing[c], 1e-6);
}

inline std::string errorOf(const std::string& path, const VolumeLoadOptions& options = {}) {
  try {
    readVolume(path, options);
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

// A header written by hand, as ITK and 3D Slicer write them, with the TransformMatrix
// that vtkMetaImageReader ignores.
inline std::string mhaHeader(const std::string& dims, const std::string& dataFile) {
  return "ObjectType = Image\nNDims = 3\nBinaryData = True\nBinaryDataByteOrderMSB = False\n"
         "CompressedData = False\nTransformMatrix = 0 1 0 -1 0 0 0 0 1\nOffset = 1 2 3\n"
         "ElementSpacing = 0.5 0.5 2\nDimSize = " +
         dims +
         "\nElementType = MET_SHORT\n"
         "ElementDataFile = " +
         dataFile + "\n";
}

inline std::string shorts(std::initializer_list<std::int16_t> values) {
  std::string s;
  for (std::int16_t v : values) s.append(reinterpret_cast<const char*>(&v), 2);
  return s;
}

inline std::string nrrd(const std::string& sizes, const std::string& extra) {
  return "NRRD0004\ntype: short\ndimension: 3\nsizes: " + sizes +
         "\nencoding: raw\nendian: little\n" + extra + "\n";
}

// A NIfTI-1 header for 2 x 2 x 2 int16 with 8 voxels after it; `patch` breaks a field.
inline std::string nifti(const std::function<void(std::string&)>& patch) {
  std::string h(352, '\0');
  auto put16 = [&](std::size_t at, std::int16_t v) { std::memcpy(&h[at], &v, 2); };
  auto put32 = [&](std::size_t at, std::int32_t v) { std::memcpy(&h[at], &v, 4); };
  auto putf = [&](std::size_t at, float v) { std::memcpy(&h[at], &v, 4); };
  put32(0, 348);
  for (int k = 0; k < 8; ++k) put16(40 + 2 * k, k == 0 ? 3 : (k <= 3 ? 2 : 1));
  put16(70, 4);   // int16
  put16(72, 16);  // bitpix
  for (int k = 0; k < 8; ++k) putf(76 + 4 * k, 1.0f);
  putf(108, 352);
  h.replace(344, 4, std::string("n+1\0", 4));
  patch(h);
  return h + shorts({0, 1, 2, 3, 4, 5, 6, 7});
}

}  // namespace volray::test
