// The voxels of a NIfTI file streamed into a Volume, in plain C++ and zlib: one pass through
// the file (a .gz decompressed once, read to its end so that zlib checks its length and
// CRC), each slice converted as it arrives, so that a load holds the voxels once and never
// a reader's copy beside them. The header is checked and its geometry read in nifti.cpp.
#pragma once

#include <cstdint>
#include <glm/glm.hpp>
#include <string>

#include "core/volume.hpp"
#include "io/volume_reader.hpp"

namespace volray {

// Where a checked header says the voxels are and what they are.
struct NiftiVoxels {
  std::string file;             // the .nii (.gz), or the pair's .img (.gz)
  std::uint64_t offset = 0;     // vox_offset: where the voxels start in `file`
  std::uint64_t need = 0;       // offset + every time point's bytes: what `file` must hold
  bool gzip = false;            // `file` is a gzip stream (its length is known only at its end)
  bool pair = false;            // `file` is a pair's image file, not the header's
  glm::ivec3 dims{1};           // dim[1..3]
  std::int64_t frames = 1;      // dim[4], time points
  std::int64_t components = 1;  // dim[5], values per voxel (vectors)
  ScalarType type = ScalarType::i16;
  bool swap = false;           // the file's byte order is not this machine's
  bool reverseSlices = false;  // qfac = -1: volray's k (as VTK's) runs against the file's
};

// "truncated: the header promises NEED bytes, the file (image file) has HAVE".
[[noreturn]] void throwTruncatedNifti(const std::string& path, const NiftiVoxels& layout,
                                      std::uint64_t have);

// zlib's gzerror text without the file name it starts with ("FILE: incorrect data check").
std::string gzipErrorText(const char* text, const std::string& file);

// Reads time point `frame` (its component `choice`, or their magnitude) into v: dims,
// codes or values (data units = stored * slope + intercept), components and frames.
void readNiftiVoxels(const std::string& path, const NiftiVoxels& layout, std::int64_t frame,
                     const ComponentChoice& choice, double slope, double intercept, Volume& v);

}  // namespace volray
