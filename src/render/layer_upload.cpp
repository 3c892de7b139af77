// The GPU resources of the volumes after the first (CONTRACT §12, shaders/lib/layers.glsl).
#include <algorithm>
#include <cmath>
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

}  // namespace

void LayerGpu::update(const FrameLayer& layer, int size) {
  const Volume& v = *layer.volume;
  if (volume != layer.volume || labelIndices != layer.isLabels) {
    GLint maxSize = 0;
    glGetIntegerv(GL_MAX_3D_TEXTURE_SIZE, &maxSize);
    if (glm::any(glm::greaterThan(v.dims, glm::ivec3(maxSize))))
      throw Error(layer.source,
                  "its " + std::to_string(v.dims.x) + " x " + std::to_string(v.dims.y) + " x " +
                      std::to_string(v.dims.z) + " voxels exceed GL_MAX_3D_TEXTURE_SIZE = " +
                      std::to_string(maxSize) + " (a volume after the first is not resampled)");
    std::vector<float> texels(v.voxelCount());
    if (layer.isLabels) {
      // Entry k holds the k-th smallest label value the volume has (core/layers.cpp).
      std::vector<float> index(std::size_t(kMaxLabelValue) + 1, 0.0f);
      for (std::size_t k = 0; k < layer.labels.entries.size(); ++k)
        index[std::size_t(layer.labels.entries[k].value)] = float(k);
      for (std::size_t n = 0; n < texels.size(); ++n)
        texels[n] = index[std::size_t(std::clamp(int(v.value(n)), 0, kMaxLabelValue))];
    } else {
      for (std::size_t n = 0; n < texels.size(); ++n) texels[n] = v.value(n);
    }
    texture = gl::create3dTexture(GL_R32F, v.dims);
    glTextureSubImage3D(texture.id(), 0, 0, 0, 0, v.dims.x, v.dims.y, v.dims.z, GL_RED, GL_FLOAT,
                        texels.data());
    volume = layer.volume;
    labelIndices = layer.isLabels;
    table = {};
    gl::checkError("layer upload");
  }
  if (table && tableOf == layer && tableSize == size) return;
  std::vector<glm::vec4> texels;
  if (layer.isLabels) {
    for (const LabelEntry& e : layer.labels.entries) {
      float a = layer.mode == LabelMode::tint ? (e.visible && e.value != 0 ? 1.0f : 0.0f)
                                              : float(cappedExtinction(layer.extinction(e)));
      texels.emplace_back(glm::vec3(e.color), a);
    }
    GLint maxTexture = 0;
    glGetIntegerv(GL_MAX_TEXTURE_SIZE, &maxTexture);
    if (texels.size() > std::size_t(256) * std::size_t(maxTexture))
      throw Error(layer.source, "holds more labels than this GL context's table takes");
    table = tableTexture(texels, 256, false);
  } else {
    tableLo = v.minValue;
    tableHi = v.maxValue > v.minValue ? double(v.maxValue) : tableLo + 1;
    for (int k = 0; k < size; ++k) {
      double x = tableLo + (tableHi - tableLo) * k / (size - 1);
      texels.emplace_back(glm::vec3(layer.tf.colorAt(x)),
                          float(cappedExtinction(layer.tf.extinctionAt(x))));
    }
    table = tableTexture(texels, size, true);
  }
  tableOf = layer;
  tableSize = size;
  gl::checkError("layer table upload");
}

}  // namespace volray
