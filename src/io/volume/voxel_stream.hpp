// The voxels of a NIfTI or 4D NRRD file streamed into a Volume, in plain C++ and zlib: one
// pass through the file (a gzip stream decompressed once, read to its end so that zlib checks
// its length and CRC), each slice converted as it arrives, so that a load holds the voxels
// once and never a reader's copy beside them. The headers are checked and their geometry
// read in nifti.cpp and nrrd.cpp.
#pragma once

#include <cstdint>
#include <glm/glm.hpp>
#include <string>

#include "core/volume.hpp"
#include "io/volume_reader.hpp"

namespace volray {

// Where a checked header says the voxels are and what they are.
struct VoxelLayout {
  std::string file;             // the .nii (.gz), the pair's .img (.gz), the NRRD or its data
  std::uint64_t start = 0;      // where the stream begins in `file` (after an attached header)
  std::uint64_t offset = 0;     // where the voxels start in the (inflated) stream: vox_offset
  std::uint64_t need = 0;       // offset + every time point's bytes: what the stream must hold
  bool gzip = false;            // the stream is gzip (its length is known only at its end)
  bool pair = false;            // `file` is a data file of its own, not the header's
  glm::ivec3 dims{1};           // dim[1..3]
  std::int64_t frames = 1;      // dim[4], time points
  std::int64_t components = 1;  // dim[5], values per voxel (vectors)
  // Components fastest, voxel by voxel (a NRRD whose first axis is a list, as a 3D Slicer
  // segmentation's layers); else one whole block per component (NIfTI's dim[5]).
  bool interleaved = false;
  ScalarType type = ScalarType::i16;
  bool swap = false;           // the file's byte order is not this machine's
  bool reverseSlices = false;  // qfac = -1: volray's k (as VTK's) runs against the file's
};

// "truncated: the header promises NEED bytes, the file (image file) has HAVE".
[[noreturn]] void throwTruncatedVoxels(const std::string& path, const VoxelLayout& layout,
                                       std::uint64_t have);

// zlib's gzerror text without the file name it starts with ("FILE: incorrect data check").
std::string gzipErrorText(const char* text, const std::string& file);

// Reads time point `frame` (its component `choice`, or their magnitude) into v: dims,
// codes or values (data units = stored * slope + intercept), components and frames.
void readVoxels(const std::string& path, const VoxelLayout& layout, std::int64_t frame,
                const ComponentChoice& choice, double slope, double intercept, Volume& v);

}  // namespace volray
