// One volume's GPU resources, as one type a scene can hold N of: its texture and frame
// (world <-> index, texels <-> data units), the brick grids of its values, its transfer
// function's table, and the textures derived from those (render/derived_textures.cpp:
// the one table of them, walked to build, list, bind and drop them).
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "core/bricks.hpp"
#include "core/layers.hpp"
#include "core/preintegration.hpp"
#include "core/settings.hpp"
#include "core/transfer_function.hpp"
#include "core/volume.hpp"
#include "gl/objects.hpp"

namespace volray {

// A 1D RGBA32F table, filtered linearly between texel centres, clamped at the ends: the TF
// table and the segment table.
gl::Texture createTableTexture(const std::vector<glm::vec4>& texels);

// What `auto` picks: R16 on a GPU; on software GL R16 for a volume held as 16-bit codes
// (exact), else R32F (CONTRACT §6, texture_format).
TextureFormat automaticFormat(const Volume& volume, bool softwareGl);

// The textures derived from a volume (and its TF), in the order they are built: the light
// volume skips empty space with the brick texture.
enum class Derived {
  classifiedVolume,
  gradientVolume,
  bricks,
  preintegrationTable,
  segmentTable,
  lightVolume
};
inline constexpr std::size_t kDerivedCount = 6;

// A derived texture and what it was built for (empty key: not built).
struct DerivedTexture {
  gl::Texture texture;
  std::string key;
};

// The volume's frame and value map as the shaders read them (CONTRACT §1, §3).
struct VolumeGeometry {
  glm::ivec3 dims{0};            // of the texture (a resampled grid if too large)
  std::size_t sourceVoxels = 0;  // of the volume given (GpuPlan's size test)
  glm::dmat4 worldFromIndex{1.0}, indexFromWorld{1.0};
  glm::dmat3 worldFromIndexGradient{1.0};  // R diag(1 / spacing)
  double smallestSpacing = 1;
  double boxDiagonal = 0;  // mm: the longest ray through the box
  double minValue = 0, maxValue = 1;
  // value = texel * valueScale + valueOffset; quantisationError: the largest |value -
  // original| the texture format introduces (0 when exact).
  double valueScale = 1, valueOffset = 0, quantisationError = 0;
  double gradientThreshold = 0;  // CONTRACT §3: |grad f| below it has no direction
  // The gradient texture holds g / this (a power of two at or above the largest |g_i| the
  // volume's range allows), so that half floats neither overflow on data of large values
  // nor lose digits to the scale of small ones.
  double gradientVolumeScale = 1;

  // The segments of `step` mm the longest ray through the box can have, and 2 more (the
  // bound of every walk's loop).
  double segmentsAlongDiagonal(double step) const { return std::ceil(boxDiagonal / step) + 2; }
};

// The brick grids of the volume's values (core/bricks.hpp), the wider ones made when a
// frame first needs them.
struct VolumeBricks {
  BrickGrid fine;      // kExtremumBrickVoxels a brick: MIP / MinIP, made from the texture
  BrickGrid coarse;    // nearest and trilinear samples, made at the upload
  BrickGrid cubic;     // widened for cubic samples
  BrickGrid extremum;  // MIP / MinIP: fine (cubic: widened) in 2^3 blocks
  bool extremumCubic = false;
};

// The transfer function's 1D table (CONTRACT §5) and what the shaders read with it.
struct TransferTable {
  gl::Texture texture;
  TransferFunction tf;
  int size = 0;
  double lo = 0, hi = 1, unitDistance = 1;
  TableFlatEnds flatEnds{0, 0};  // MIP / MinIP's start
};

// What the shaders read beside two of the derived textures, set when they are built.
struct DerivedShape {
  // The pre-integration table's value range and size (its entries are not kept).
  double preintegrationLo = 0, preintegrationHi = 1;
  int preintegrationSize = 0;
  glm::ivec3 lightVolumeTexels{0};
};

struct VolumeGpu {
  TextureFormat format = TextureFormat::r32f;
  gl::Texture texture;   // R16 or R32F
  gl::Texture validity;  // R8: 1 where the voxel is finite; only for a masked volume
  VolumeGeometry geometry;
  VolumeBricks bricks;
  TransferTable table;
  std::array<DerivedTexture, kDerivedCount> derived;
  DerivedShape derivedShape;
  // What the upload shows differently from the volume it was given, one line each.
  std::vector<std::string> uploadWarnings;

  DerivedTexture& operator[](Derived d) { return derived[std::size_t(d)]; }
  const DerivedTexture& operator[](Derived d) const { return derived[std::size_t(d)]; }

  // The grid (resampled when above GL_MAX_3D_TEXTURE_SIZE) and its bricks; every derived
  // texture and the TF table dropped.
  void upload(const Volume& volume, TextureFormat requested, bool softwareGl);
  // The TF's table. The derived textures that follow the TF are the caller's to drop
  // (Raycaster::setTransferFunction walks the table of derived textures).
  void setTransferTable(const TransferFunction& tf, int tableSize);
  bool holdsTransferFunction(const TransferFunction& tf, int tableSize) const {
    return table.texture && table.size == tableSize && table.tf == tf;
  }
  // The kExtremumBrickVoxels grid of the texture's values, read back a slab at a time.
  BrickGrid fineBricksFromTexture() const;

 private:
  void uploadGrid(const Volume& volume, TextureFormat requested, bool softwareGl);
  void uploadTexels(const Volume& volume);
};

// A volume after the first (CONTRACT §12, render/layer_upload.cpp): its texture (an
// intensity volume's values, R32F, or with a shaded frame (world grad f, f), RGBA32F, or
// with non-finite voxels (f, finite), RG32F; a label map's stencil: per voxel the entry
// indices of its cell's 8 voxels, in bytes (RG32UI) where they fit, else 16 bits
// (RGBA32UI)), and its table (an intensity volume's (c, kappa) over its value range, or
// (c, kappa) per label entry), each kept while what it was made from stays.
// Whether a label map's stencil packs its entry indices in bytes (their count, with the
// non-finite voxels' category, at most 256): shaders/lib/layers.glsl's LAYERn_BYTE_LABELS.
bool byteLabelStencil(const FrameLayer& layer);

struct LayerGpu {
  gl::Texture texture;
  std::shared_ptr<const Volume> volume;  // what the texture holds
  bool labelIndices = false;             // the texture holds entry indices
  bool withGradient = false;             // the texture holds (world grad f, f)
  gl::Texture table;
  FrameLayer tableOf;  // the layer the table was made for
  int tableSize = 0;
  double tableLo = 0, tableHi = 1;

  // The texture and table for `layer` (made where they differ from it); throws where its
  // grid exceeds GL_MAX_3D_TEXTURE_SIZE or its table GL_MAX_TEXTURE_SIZE.
  void update(const FrameLayer& layer, int tableSize, bool shaded);
};

}  // namespace volray
