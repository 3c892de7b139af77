// The ray caster's volume upload: the grid the GPU takes (a larger one resampled), the
// texture format `auto` picks, and the texels from codes or floats without a second whole
// copy; the brick grid of the uploaded grid. Raycaster's other members: raycaster.cpp.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>

#include "core/resample.hpp"
#include "render/raycaster.hpp"

namespace volray {

TextureFormat automaticFormat(const Volume& volume, bool softwareGl) {
  // R16 where it holds the values exactly (codes: integer data spanning fewer than 65536
  // steps, CT in HU, most MRI): half the bytes of R32F, so more of the volume stays in the
  // caches, and the codes upload as they are (the process holds the voxels twice, not
  // three times). llvmpipe too samples it faster since the walk lost its other costs
  // (README: Formats). Other data: R32F on software GL, exact; R16 on a GPU.
  if (!softwareGl) return TextureFormat::r16;
  return volume.compact() ? TextureFormat::r16 : TextureFormat::r32f;
}

void Raycaster::upload(const Volume& volume, TextureFormat format) {
  uploadWarnings_.clear();
  GLint maxSize = 0;
  glGetIntegerv(GL_MAX_3D_TEXTURE_SIZE, &maxSize);
  if (glm::any(glm::greaterThan(volume.dims, glm::ivec3(maxSize)))) {
    // Shown resampled onto the largest grid the GPU takes, over the same box.
    Volume shown = resampled(volume, dimsWithin(volume, maxSize));
    uploadGrid(shown, format);
    std::ostringstream s;
    s << "the volume's " << volume.dims.x << " x " << volume.dims.y << " x " << volume.dims.z
      << " voxels exceed GL_MAX_3D_TEXTURE_SIZE = " << maxSize << ": shown resampled to "
      << shown.dims.x << " x " << shown.dims.y << " x " << shown.dims.z
      << " (box-filtered, the same box; the CPU reference integrates the full grid)";
    uploadWarnings_.push_back(s.str());
  } else {
    uploadGrid(volume, format);
  }
  if (quantisationError_ > 0) {
    std::ostringstream s;
    s.precision(4);
    s << "the R16 texture quantises values by up to " << quantisationError_
      << " (data units): they are not integers spanning < 65536 steps; R32F keeps them";
    uploadWarnings_.push_back(s.str());
  }
}

void Raycaster::uploadGrid(const Volume& volume, TextureFormat format) {
  if (format == TextureFormat::automatic) format = automaticFormat(volume, context_.isSoftware());
  format_ = format;
  dims_ = volume.dims;
  boxDiagonal_ = glm::length(glm::dvec3(volume.dims - 1) * volume.spacing);
  volumeMin_ = volume.minValue;
  volumeMax_ = volume.maxValue;
  classifiedVolume_ = {};
  preintegrationTexture_ = {};
  segmentTexture_ = {};
  gradientVolume_ = {};
  brickTexture_ = {};
  brickKey_.clear();
  fineBricks_ = buildBrickGrid(volume, kExtremumBrickVoxels);
  bricks_ = coarsenedByTwo(fineBricks_);  // kBrickVoxels = 2 kExtremumBrickVoxels
  cubicBricks_ = {};
  extremumBricks_ = {};
  // World gradient = R diag(1/spacing) (index-space differences); CONTRACT §3's threshold.
  worldFromIndexGradient_ = volume.direction * glm::dmat3(glm::dvec3(1 / volume.spacing.x, 0, 0),
                                                          glm::dvec3(0, 1 / volume.spacing.y, 0),
                                                          glm::dvec3(0, 0, 1 / volume.spacing.z));
  gradientThreshold_ = 1e-6 * (double(volume.maxValue) - volume.minValue) /
                       std::min({volume.spacing.x, volume.spacing.y, volume.spacing.z});
  // |g_i| = |sum_j M_ij (v+ - v-)_j / 2| <= (max - min) / 2 sum_j |M_ij|, for central
  // differences and Sobel's alike (its weights on either side sum to 1/2).
  double largest = 0;
  for (int i = 0; i < 3; ++i)
    largest = std::max(largest, std::abs(worldFromIndexGradient_[0][i]) +
                                    std::abs(worldFromIndexGradient_[1][i]) +
                                    std::abs(worldFromIndexGradient_[2][i]));
  largest *= 0.5 * (double(volume.maxValue) - volume.minValue);
  gradientVolumeScale_ =
      largest > 0 && std::isfinite(largest) ? std::exp2(std::ceil(std::log2(largest))) : 1.0;
  // world -> index: inverse of origin + R * diag(spacing) * ijk.
  glm::dmat4 worldFromIndex(glm::dmat3(volume.direction) *
                            glm::dmat3(glm::dvec3(volume.spacing.x, 0, 0),
                                       glm::dvec3(0, volume.spacing.y, 0),
                                       glm::dvec3(0, 0, volume.spacing.z)));
  worldFromIndex[3] = glm::dvec4(volume.origin, 1.0);
  indexFromWorld_ = glm::inverse(worldFromIndex);
  worldFromIndex_ = worldFromIndex;
  smallestSpacing_ = std::min({volume.spacing.x, volume.spacing.y, volume.spacing.z});
  lightVolume_ = {};
  lightVolumeKey_.clear();

  volumeTexture_ = gl::create3dTexture(format == TextureFormat::r32f ? GL_R32F : GL_R16, dims_);
  GLuint t = volumeTexture_.id();
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  quantisationError_ = 0;
  // What the volume holds as it is goes up in one call; a conversion goes slab by slab of
  // z-slices (about 4 M voxels each), so that no second whole copy is ever held.
  const std::size_t slice = std::size_t(dims_.x) * dims_.y;
  const int slabSlices = int(std::clamp<std::size_t>((std::size_t(1) << 22) / slice, 1, dims_.z));
  auto uploadSlabs = [&](GLenum type, auto texel) {
    using Texel = decltype(texel(std::size_t(0)));
    std::vector<Texel> slab(slice * slabSlices);
    for (int z0 = 0; z0 < dims_.z; z0 += slabSlices) {
      int depth = std::min(slabSlices, dims_.z - z0);
      for (std::size_t n = 0; n < slice * depth; ++n) slab[n] = texel(slice * z0 + n);
      glTextureSubImage3D(t, 0, 0, 0, z0, dims_.x, dims_.y, depth, GL_RED, type, slab.data());
    }
  };
  if (format == TextureFormat::r32f) {
    if (volume.compact())
      uploadSlabs(GL_FLOAT, [&](std::size_t n) { return volume.value(n); });
    else
      glTextureSubImage3D(t, 0, 0, 0, 0, dims_.x, dims_.y, dims_.z, GL_RED, GL_FLOAT,
                          volume.values.data());
    valueScale_ = 1;
    valueOffset_ = 0;
  } else if (volume.compact()) {
    // 16-bit normalised texels u / 65535 map back by value = texel * scale + offset: the
    // codes themselves, exact.
    glTextureSubImage3D(t, 0, 0, 0, 0, dims_.x, dims_.y, dims_.z, GL_RED, GL_UNSIGNED_SHORT,
                        volume.codes.data());
    valueScale_ = 65535.0;
    valueOffset_ = volume.codeOrigin;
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
        quantisationError_ =
            std::max(quantisationError_, std::abs(texel / 65535.0 * scale + lo - v));
      return texel;
    });
    valueScale_ = scale;
    valueOffset_ = lo;
  }
  validityTexture_ = {};
  if (volume.masked()) {
    std::vector<std::uint8_t> texels(volume.finite.size());
    for (std::size_t k = 0; k < texels.size(); ++k) texels[k] = volume.finite[k] ? 255 : 0;
    validityTexture_ = gl::create3dTexture(GL_R8, dims_);
    glTextureSubImage3D(validityTexture_.id(), 0, 0, 0, 0, dims_.x, dims_.y, dims_.z, GL_RED,
                        GL_UNSIGNED_BYTE, texels.data());
  }
  gl::checkError("volume upload");
}

}  // namespace volray
