// The checks every reader makes before a VTK reader sees a file, in plain C++: the voxel
// count and memory guard, truncation against what a header declares, and small helpers.
#pragma once

#include <cstdint>
#include <glm/glm.hpp>
#include <string>
#include <vector>

#include "core/volume.hpp"
#include "io/volume_reader.hpp"

namespace volray {

// Throws unless nx x ny x nz is positive, at most 2^32 voxels, and fits the memory limit:
// half the machine's memory, or VOLRAY_MAX_VOLUME_MB (validated: a positive number).
// `bytesPerVoxel`: what loading holds at its peak per voxel. The default is the worst case
// of a file VTK reads whose type is not known yet: a float64 array beside volray's copy.
inline constexpr double kWorstLoadBytesPerVoxel = 8 + 4;
void checkVoxelCount(const std::string& path, std::int64_t nx, std::int64_t ny, std::int64_t nz,
                     double bytesPerVoxel = kWorstLoadBytesPerVoxel);
// The peak of a load through a VTK reader of `bytesPerValue`-byte values: VTK's array
// beside volray's copy (16-bit codes or floats; 4 bytes at most).
inline double vtkLoadBytesPerVoxel(std::size_t bytesPerValue) {
  return double(bytesPerValue) + 4;
}
// The peak of a NIfTI load, whose voxels volray streams itself (a slice at a time): floats,
// the codes that finalize packs integer-valued floats into beside them (core/volume.hpp),
// and a byte of validity mask where voxels are not finite.
inline constexpr double kNiftiLoadBytesPerVoxel = 4 + 2 + 1;
// The bytes a header's voxels can come from: the rest of the file after `headerBytes` when
// `dataFile` is empty, else the size of `dataFile` (relative to the header's folder), which
// must exist.
std::uint64_t dataBytes(const std::string& path, std::size_t headerBytes,
                        const std::string& dataFile);
// "truncated: the header promises NEED bytes of voxels, the data has HAVE".
[[noreturn]] void throwTruncated(const std::string& path, std::uint64_t need, std::uint64_t have);

// The component a load shows of `perVoxel` values per voxel: sets v.components and
// v.componentShown, warns when there are several and none was asked for, and throws for
// one that does not exist.
void chooseComponent(const std::string& path, int perVoxel, const ComponentChoice& choice,
                     Volume& v);

// The warning of a file of `frames` time points read without --frame: the first is shown.
void warnOfFirstTimePoint(Volume& v, std::int64_t frames, const VolumeLoadOptions& options);

// A header field's text read as exactly `count` finite numbers, whole ones if `whole`,
// with nothing after them; else throws naming the file and the field.
std::vector<double> headerNumbers(const std::string& path, const std::string& field,
                                  const std::string& text, std::size_t count, bool whole = false);

// The first n bytes of a file (fewer if it is shorter).
std::string readPrefix(const std::string& path, std::size_t n);
// File text echoed in an error, with anything unprintable shown as '?'.
std::string printable(std::string s);
// Case-insensitive suffix test.
bool endsWith(const std::string& s, const std::string& suffix);

// RAS (NIfTI's world, NRRD's "right-anterior-superior") <-> LPS (volray's, DICOM's and
// ITK's): negate x and y. Its own inverse.
inline const glm::dmat3 kRasLpsFlip(glm::dvec3(-1, 0, 0), glm::dvec3(0, -1, 0),
                                    glm::dvec3(0, 0, 1));

}  // namespace volray
