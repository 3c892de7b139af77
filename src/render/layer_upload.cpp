// The GPU resources of the volumes after the first (CONTRACT §12, shaders/lib/layers.glsl).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "core/error.hpp"
#include "render/volume_gpu.hpp"

namespace volray {

namespace {

// The largest extinction a table holds (per mm): an opacity of 1 is infinite, which
// filtering and sums cannot carry; at this one a segment of 1 um is opaque to 1e-43.
constexpr double kMaxExtinction = 1e5;

double cappedExtinction(double kappa) {
  return std::min(kappa, kMaxExtinction);
}

gl::Texture tableTexture(const std::vector<glm::vec4>& texels, int width, bool filtered) {
  int rows = int((texels.size() + width - 1) / width);
  std::vector<glm::vec4> padded(texels);
  padded.resize(std::size_t(width) * rows, glm::vec4(0.0f));
  gl::Texture texture = gl::createTexture(GL_TEXTURE_2D);
  GLuint t = texture.id();
  glTextureStorage2D(t, 1, GL_RGBA32F, width, rows);
  glTextureSubImage2D(t, 0, 0, 0, width, rows, GL_RGBA, GL_FLOAT, padded.data());
  GLenum filter = filtered ? GL_LINEAR : GL_NEAREST;
  glTextureParameteri(t, GL_TEXTURE_MIN_FILTER, GLint(filter));
  glTextureParameteri(t, GL_TEXTURE_MAG_FILTER, GLint(filter));
  glTextureParameteri(t, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTextureParameteri(t, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  return texture;
}

// Voxel (i, j, k) clamped to the grid, as the samplers' clamp-to-edge.
float clampedAt(const Volume& v, int i, int j, int k) {
  return v.at(std::clamp(i, 0, v.dims.x - 1), std::clamp(j, 0, v.dims.y - 1),
              std::clamp(k, 0, v.dims.z - 1));
}

}  // namespace

// The entries and the non-finite voxels' category fit a byte.
bool byteLabelStencil(const FrameLayer& layer) {
  return layer.labels.entries.size() + 1 <= 256;
}

namespace {

gl::Texture labelStencilTexture(const FrameLayer& layer) {
  const Volume& v = *layer.volume;
  const std::size_t n = v.voxelCount();
  // Per voxel, the entries of its cell's 8 voxels (the cell whose low corner it is),
  // 16 bits each (entry k holds the k-th smallest label value the volume has,
  // core/layers.cpp): the vote reads one texel (shaders/lib/layers.glsl).
  // A non-finite voxel holds no label (CONTRACT §12): the entry after the last, hidden
  // (labelTable), which the vote counts as a category of its own, as the reference does.
  std::vector<std::uint16_t> index(std::size_t(kMaxLabelValue) + 2, 0);
  for (std::size_t k = 0; k < layer.labels.entries.size(); ++k)
    index[std::size_t(layer.labels.entries[k].value)] = std::uint16_t(k);
  index[std::size_t(kMaxLabelValue) + 1] = std::uint16_t(layer.labels.entries.size());
  auto labelOf = [&](int i, int j, int k) {
    int label = voxelLabel(v, i, j, k);
    return label == kNoLabel ? label : std::clamp(label, 0, kMaxLabelValue);
  };
  // Voxel (dx, dy, dz) of the cell at bit w (dx + 2 dy + 4 dz) of the texel's 8 w bits.
  const bool bytes = byteLabelStencil(layer);
  const int width = bytes ? 8 : 16, words = bytes ? 2 : 4;
  std::vector<std::uint32_t> texels(n * std::size_t(words), 0);
  std::size_t q = 0;
  for (int k = 0; k < v.dims.z; ++k)
    for (int j = 0; j < v.dims.y; ++j)
      for (int i = 0; i < v.dims.x; ++i, ++q)
        for (int c = 0; c < 8; ++c) {
          int label = labelOf(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1));
          int bit = width * c;
          texels[q * std::size_t(words) + std::size_t(bit / 32)] |=
              std::uint32_t(index[std::size_t(label)]) << (bit % 32);
        }
  gl::Texture texture = gl::create3dTexture(bytes ? GL_RG32UI : GL_RGBA32UI, v.dims);
  for (GLenum filter : {GL_TEXTURE_MIN_FILTER, GL_TEXTURE_MAG_FILTER})
    glTextureParameteri(texture.id(), filter, GL_NEAREST);  // integer textures are not filtered
  glTextureSubImage3D(texture.id(), 0, 0, 0, 0, v.dims.x, v.dims.y, v.dims.z,
                      bytes ? GL_RG_INTEGER : GL_RGBA_INTEGER, GL_UNSIGNED_INT, texels.data());
  return texture;
}

gl::Texture fieldWithGradientTexture(const Volume& v) {
  const std::size_t n = v.voxelCount();
  auto at = [&](int i, int j, int k) { return clampedAt(v, i, j, k); };
  // (world grad f, f) per voxel: central differences at the voxels, interpolated, are
  // central differences of the trilinear field (render/gpu_plan.cpp), one fetch a sample.
  glm::dmat3 toWorld = v.direction * glm::dmat3(glm::dvec3(0.5 / v.spacing.x, 0, 0),
                                                glm::dvec3(0, 0.5 / v.spacing.y, 0),
                                                glm::dvec3(0, 0, 0.5 / v.spacing.z));
  std::vector<glm::vec4> texels(n);
  std::size_t q = 0;
  for (int k = 0; k < v.dims.z; ++k)
    for (int j = 0; j < v.dims.y; ++j)
      for (int i = 0; i < v.dims.x; ++i, ++q) {
        glm::dvec3 d(double(at(i + 1, j, k)) - at(i - 1, j, k),
                     double(at(i, j + 1, k)) - at(i, j - 1, k),
                     double(at(i, j, k + 1)) - at(i, j, k - 1));
        texels[q] = glm::vec4(glm::vec3(toWorld * d), v.value(q));
      }
  gl::Texture texture = gl::create3dTexture(GL_RGBA32F, v.dims);
  glTextureSubImage3D(texture.id(), 0, 0, 0, 0, v.dims.x, v.dims.y, v.dims.z, GL_RGBA, GL_FLOAT,
                      texels.data());
  return texture;
}

// A masked intensity volume's (f, 1 where finite): filtered, g is the finite voxels' weight
// (CONTRACT §11); the shader takes central differences of f where all six are valid.
gl::Texture maskedValueTexture(const Volume& v) {
  const std::size_t n = v.voxelCount();
  std::vector<glm::vec2> texels(n);
  for (std::size_t q = 0; q < n; ++q) texels[q] = glm::vec2(v.value(q), v.finite[q] ? 1.0f : 0.0f);
  gl::Texture texture = gl::create3dTexture(GL_RG32F, v.dims);
  glTextureSubImage3D(texture.id(), 0, 0, 0, 0, v.dims.x, v.dims.y, v.dims.z, GL_RG, GL_FLOAT,
                      texels.data());
  return texture;
}

gl::Texture valueTexture(const Volume& v) {
  const std::size_t n = v.voxelCount();
  std::vector<float> texels(n);
  for (std::size_t q = 0; q < n; ++q) texels[q] = v.value(q);
  gl::Texture texture = gl::create3dTexture(GL_R32F, v.dims);
  glTextureSubImage3D(texture.id(), 0, 0, 0, 0, v.dims.x, v.dims.y, v.dims.z, GL_RED, GL_FLOAT,
                      texels.data());
  return texture;
}

// An intensity layer's table: (c, kappa) at `size` values over the volume's range.
std::vector<glm::vec4> intensityTable(const FrameLayer& layer, int size, double lo, double hi) {
  std::vector<glm::vec4> texels;
  for (int k = 0; k < size; ++k) {
    double x = lo + (hi - lo) * k / (size - 1);
    texels.emplace_back(glm::vec3(layer.tf.colorAt(x)),
                        float(cappedExtinction(layer.tf.extinctionAt(x))));
  }
  return texels;
}

// A label map's table: (c, kappa) per entry, or a tint's (c, 1 where visible).
std::vector<glm::vec4> labelTable(const FrameLayer& layer) {
  std::vector<glm::vec4> texels;
  for (const LabelEntry& e : layer.labels.entries) {
    float a = layer.mode == LabelMode::tint ? (e.visible && e.value != 0 ? 1.0f : 0.0f)
                                            : float(cappedExtinction(layer.extinction(e)));
    texels.emplace_back(glm::vec3(e.color), a);
  }
  texels.emplace_back(0.0f);  // a non-finite voxel's entry: no medium, no tint
  return texels;
}

}  // namespace

void LayerGpu::update(const FrameLayer& layer, int size, bool shaded) {
  const Volume& v = *layer.volume;
  bool gradients = shaded && !layer.isLabels && !v.masked();
  if (volume != layer.volume || labelIndices != layer.isLabels || withGradient != gradients) {
    GLint maxSize = 0;
    glGetIntegerv(GL_MAX_3D_TEXTURE_SIZE, &maxSize);
    if (glm::any(glm::greaterThan(v.dims, glm::ivec3(maxSize))))
      throw Error(layer.source,
                  "its " + std::to_string(v.dims.x) + " x " + std::to_string(v.dims.y) + " x " +
                      std::to_string(v.dims.z) + " voxels exceed GL_MAX_3D_TEXTURE_SIZE = " +
                      std::to_string(maxSize) + " (a volume after the first is not resampled)");
    texture = {};  // the old texture's memory goes before the new one is made
    texture = layer.isLabels ? labelStencilTexture(layer)
              : v.masked()   ? maskedValueTexture(v)
              : gradients    ? fieldWithGradientTexture(v)
                             : valueTexture(v);
    volume = layer.volume;
    labelIndices = layer.isLabels;
    withGradient = gradients;
    table = {};
    gl::checkError("layer upload");
  }
  if (table && tableOf == layer && tableSize == size) return;
  if (layer.isLabels) {
    std::vector<glm::vec4> texels = labelTable(layer);
    GLint maxTexture = 0;
    glGetIntegerv(GL_MAX_TEXTURE_SIZE, &maxTexture);
    if (texels.size() > std::size_t(256) * std::size_t(maxTexture))
      throw Error(layer.source, "holds more labels than this GL context's table takes");
    table = tableTexture(texels, 256, false);
  } else {
    tableLo = v.minValue;
    tableHi = v.maxValue > v.minValue ? double(v.maxValue) : tableLo + 1;
    table = tableTexture(intensityTable(layer, size, tableLo, tableHi), size, true);
  }
  tableOf = layer;
  tableSize = size;
  gl::checkError("layer table upload");
}

}  // namespace volray
