// A volume's upload (VolumeGpu): the grid the GPU takes (a larger one resampled), the
// texture format `auto` picks, and the texels from codes or floats without a second whole
// copy; the brick grid of the uploaded grid; the TF table.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>

#include "core/resample.hpp"
#include "gl/objects.hpp"
#include "render/volume_gpu.hpp"

namespace volray {

// A 1D RGBA32F table, filtered linearly between texel centres, clamped at the ends: the TF
// table and the segment table.
gl::Texture createTableTexture(const std::vector<glm::vec4>& texels) {
  gl::Texture texture = gl::createTexture(GL_TEXTURE_1D);
  GLuint t = texture.id();
  GLsizei n = GLsizei(texels.size());
  glTextureStorage1D(t, 1, GL_RGBA32F, n);
  glTextureSubImage1D(t, 0, 0, n, GL_RGBA, GL_FLOAT, texels.data());
  glTextureParameteri(t, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTextureParameteri(t, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTextureParameteri(t, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  return texture;
}

// Whole z-slices of about `texels` a slab, at least one: what a texel conversion or read-back
// holds at a time.
static int slicesPerSlab(glm::ivec3 dims, std::size_t texels) {
  const std::size_t slice = std::size_t(dims.x) * dims.y;
  return int(std::clamp<std::size_t>(texels / slice, 1, dims.z));
}

TextureFormat automaticFormat(const Volume& volume, bool softwareGl) {
  // R16 where it holds the values exactly (codes: integer data spanning fewer than 65536
  // steps, CT in HU, most MRI): half the bytes of R32F, so more of the volume stays in the
  // caches, and the codes upload as they are (the process holds the voxels twice, not
  // three times). llvmpipe too samples it faster since the walk lost its other costs
  // (README: Formats). Other data: R32F on software GL, exact; R16 on a GPU.
  if (!softwareGl) return TextureFormat::r16;
  return volume.compact() ? TextureFormat::r16 : TextureFormat::r32f;
}

void VolumeGpu::upload(const Volume& volume, TextureFormat requested, bool softwareGl) {
  uploadWarnings.clear();
  derived = {};
  derivedShape = {};
  table = {};
  GLint maxSize = 0;
  glGetIntegerv(GL_MAX_3D_TEXTURE_SIZE, &maxSize);
  if (glm::any(glm::greaterThan(volume.dims, glm::ivec3(maxSize)))) {
    // Shown resampled onto the largest grid the GPU takes, over the same box.
    Volume shown = resampled(volume, dimsWithin(volume, maxSize));
    uploadGrid(shown, requested, softwareGl);
    std::ostringstream s;
    s << "the volume's " << volume.dims.x << " x " << volume.dims.y << " x " << volume.dims.z
      << " voxels exceed GL_MAX_3D_TEXTURE_SIZE = " << maxSize << ": shown resampled to "
      << shown.dims.x << " x " << shown.dims.y << " x " << shown.dims.z
      << " (box-filtered, the same box; the CPU reference integrates the full grid)";
    uploadWarnings.push_back(s.str());
  } else {
    uploadGrid(volume, requested, softwareGl);
  }
  geometry.sourceVoxels = volume.voxelCount();
  if (geometry.quantisationError > 0) {
    std::ostringstream s;
    s.precision(4);
    s << "the R16 texture quantises values by up to " << geometry.quantisationError
      << " (data units): they are not integers spanning < 65536 steps; R32F keeps them";
    uploadWarnings.push_back(s.str());
  }
}

void VolumeGpu::uploadGrid(const Volume& volume, TextureFormat requested, bool softwareGl) {
  format = requested == TextureFormat::automatic ? automaticFormat(volume, softwareGl) : requested;
  VolumeGeometry& g = geometry;
  g = {};
  g.dims = volume.dims;
  g.boxDiagonal = glm::length(glm::dvec3(volume.dims - 1) * volume.spacing);
  g.minValue = volume.minValue;
  g.maxValue = volume.maxValue;
  bricks = {};
  // The 8-voxel grid only: MIP / MinIP's 4-voxel one (8 times the bricks, 16 MiB for 512^3)
  // is read from the texture when their first frame needs it (fineBricksFromTexture).
  bricks.coarse = buildBrickGrid(volume, kBrickVoxels);
  // World gradient = R diag(1/spacing) (index-space differences); CONTRACT §3's threshold.
  g.worldFromIndexGradient = volume.direction * glm::dmat3(glm::dvec3(1 / volume.spacing.x, 0, 0),
                                                           glm::dvec3(0, 1 / volume.spacing.y, 0),
                                                           glm::dvec3(0, 0, 1 / volume.spacing.z));
  g.smallestSpacing = volume.smallestSpacing();
  g.gradientThreshold = 1e-6 * (double(volume.maxValue) - volume.minValue) / g.smallestSpacing;
  // |g_i| = |sum_j M_ij (v+ - v-)_j / 2| <= (max - min) / 2 sum_j |M_ij|, for central
  // differences and Sobel's alike (its weights on either side sum to 1/2).
  double largest = 0;
  for (int i = 0; i < 3; ++i)
    largest = std::max(largest, std::abs(g.worldFromIndexGradient[0][i]) +
                                    std::abs(g.worldFromIndexGradient[1][i]) +
                                    std::abs(g.worldFromIndexGradient[2][i]));
  largest *= 0.5 * (double(volume.maxValue) - volume.minValue);
  g.gradientVolumeScale =
      largest > 0 && std::isfinite(largest) ? std::exp2(std::ceil(std::log2(largest))) : 1.0;
  g.worldFromIndex = volume.worldFromIndexMatrix();
  g.indexFromWorld = glm::inverse(g.worldFromIndex);
  uploadTexels(volume);
}

void VolumeGpu::setTransferTable(const TransferFunction& tf, int tableSize) {
  TransferTable& t = table;
  t.lo = tf.lowest();
  t.hi = tf.highest();
  if (t.hi <= t.lo) t.hi = t.lo + 1;  // one x: a constant function
  t.size = tableSize;
  t.unitDistance = tf.unitDistance;
  t.tf = tf;
  std::vector<glm::vec4> texels = tf.table(tableSize, t.lo, t.hi);
  t.flatEnds = flatEnds(texels, t.lo, t.hi);
  t.texture = createTableTexture(texels);
  gl::checkError("transfer function upload");
}

void VolumeGpu::uploadTexels(const Volume& volume) {
  VolumeGeometry& g = geometry;
  const glm::ivec3 dims = g.dims;
  texture = gl::create3dTexture(format == TextureFormat::r32f ? GL_R32F : GL_R16, dims);
  GLuint t = texture.id();
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  // What the volume holds as it is goes up in one call; a conversion goes slab by slab of
  // z-slices (about 4 M voxels each), so that no second whole copy is ever held.
  const std::size_t slice = std::size_t(dims.x) * dims.y;
  const int slabSlices = slicesPerSlab(dims, std::size_t(1) << 22);
  auto uploadSlabs = [&](GLenum type, auto texel) {
    using Texel = decltype(texel(std::size_t(0)));
    std::vector<Texel> slab(slice * slabSlices);
    for (int z0 = 0; z0 < dims.z; z0 += slabSlices) {
      int depth = std::min(slabSlices, dims.z - z0);
      for (std::size_t n = 0; n < slice * depth; ++n) slab[n] = texel(slice * z0 + n);
      glTextureSubImage3D(t, 0, 0, 0, z0, dims.x, dims.y, depth, GL_RED, type, slab.data());
    }
  };
  if (format == TextureFormat::r32f) {
    if (volume.compact())
      uploadSlabs(GL_FLOAT, [&](std::size_t n) { return volume.value(n); });
    else
      glTextureSubImage3D(t, 0, 0, 0, 0, dims.x, dims.y, dims.z, GL_RED, GL_FLOAT,
                          volume.values.data());
    g.valueScale = 1;
    g.valueOffset = 0;
  } else if (volume.compact()) {
    // 16-bit normalised texels u / 65535 map back by value = texel * scale + offset: the
    // codes themselves, exact.
    glTextureSubImage3D(t, 0, 0, 0, 0, dims.x, dims.y, dims.z, GL_RED, GL_UNSIGNED_SHORT,
                        volume.codes.data());
    g.valueScale = 65535.0;
    g.valueOffset = volume.codeOrigin;
  } else {
    // Floats quantised to 65536 levels over the range (integers past 2^24 stay exact when
    // they span fewer than 65536 steps).
    double lo = volume.minValue, span = double(volume.maxValue) - lo;
    bool exact = span < 65536 && volume.integerValued();
    double scale = exact ? 65535.0 : std::max(span, 1e-30);
    uploadSlabs(GL_UNSIGNED_SHORT, [&](std::size_t n) {
      double v = volume.values[n];
      double u = exact ? v - lo : std::round((v - lo) / span * 65535.0);
      auto texel = std::uint16_t(std::clamp(u, 0.0, 65535.0));
      if (!exact)
        g.quantisationError =
            std::max(g.quantisationError, std::abs(texel / 65535.0 * scale + lo - v));
      return texel;
    });
    g.valueScale = scale;
    g.valueOffset = lo;
  }
  validity = {};
  if (volume.masked()) {
    std::vector<std::uint8_t> texels(volume.finite.size());
    for (std::size_t k = 0; k < texels.size(); ++k) texels[k] = volume.finite[k] ? 255 : 0;
    validity = gl::create3dTexture(GL_R8, dims);
    glTextureSubImage3D(validity.id(), 0, 0, 0, 0, dims.x, dims.y, dims.z, GL_RED, GL_UNSIGNED_BYTE,
                        texels.data());
  }
  gl::checkError("volume upload");
}

BrickGrid VolumeGpu::fineBricksFromTexture() const {
  // Slabs of z-slices (about 1 M texels each) read back and given to the builder in order:
  // the grid of what the shaders sample (the texels, quantised or not), with no copy of the
  // voxels held beside the texture.
  const glm::ivec3 dims = geometry.dims;
  const std::size_t slice = std::size_t(dims.x) * dims.y;
  const int slabSlices = slicesPerSlab(dims, std::size_t(1) << 20);
  BrickGridBuilder builder(dims, kExtremumBrickVoxels);
  auto readSlabs = [&](GLenum type, auto texel, double origin, double scale) {
    std::vector<decltype(texel)> slab(slice * slabSlices);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    for (int z0 = 0; z0 < dims.z; z0 += slabSlices) {
      int depth = std::min(slabSlices, dims.z - z0);
      glGetTextureSubImage(texture.id(), 0, 0, 0, z0, dims.x, dims.y, depth, GL_RED, type,
                           GLsizei(slab.size() * sizeof(texel)), slab.data());
      for (int k = 0; k < depth; ++k) builder.addSlice(&slab[slice * k], origin, scale);
    }
  };
  // value = texel * valueScale + valueOffset, the R16 texel read as u = 65535 texel.
  if (format == TextureFormat::r32f)
    readSlabs(GL_FLOAT, 0.0f, 0.0, 1.0);
  else
    readSlabs(GL_UNSIGNED_SHORT, std::uint16_t(0), geometry.valueOffset,
              geometry.valueScale / 65535.0);
  gl::checkError("brick grid read-back");
  return std::move(builder).finish();
}

}  // namespace volray
