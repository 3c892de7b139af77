// The GPU ray caster: holds the volume texture, the transfer-function table and a cache of
// compiled shader variants. Needs a current GlContext for its whole life.
#pragma once

#include <map>
#include <string>

#include "core/camera.hpp"
#include "core/image.hpp"
#include "core/scene.hpp"
#include "core/volume.hpp"
#include "gl/context.hpp"
#include "gl/objects.hpp"

namespace volray {

class Raycaster {
 public:
  explicit Raycaster(GlContext& context);

  // `automatic` picks R32F on a software rasteriser, R16 on a GPU (see core/scene.hpp).
  void upload(const Volume& volume, TextureFormat format);
  TextureFormat textureFormat() const { return format_; }
  // Largest |value - original| over the voxels the texture format introduces (0 when exact).
  double textureQuantisationError() const { return quantisationError_; }

  // Uploads the TF table; tables derived from it (pre-integration for a step length, the
  // pre-classified volume) are rebuilt lazily by the first render that needs them.
  void setTransferFunction(const TransferFunction& tf, int tableSize);

  Image render(const Camera& camera, const RenderSettings& settings, double step);
  // The last frame: draw until glFinish returns (tables and readback not included).
  double lastFrameMs() const { return frameMs_; }

 private:
  GLuint program(const RenderSettings& settings, bool parallel);
  void ensureClassifiedVolume();
  void ensurePreintegrationTable(const RenderSettings& settings, double step);
  void ensureGradientVolume(GradientSource source);

  GlContext& context_;
  std::map<std::string, gl::Program> programs_;
  gl::VertexArray vertexArray_;
  gl::Texture volumeTexture_, tfTexture_;
  glm::ivec3 dims_{0};
  glm::dmat4 indexFromWorld_{1.0};
  TextureFormat format_ = TextureFormat::r32f;
  double valueScale_ = 1, valueOffset_ = 0, quantisationError_ = 0;
  double tableLo_ = 0, tableHi_ = 1, unitDistance_ = 1;
  int tableSize_ = 0;
  double volumeMin_ = 0, volumeMax_ = 1;
  TransferFunction tf_;
  gl::Texture classifiedVolume_;  // valid for the current volume and TF, else empty
  gl::Texture preintegrationTexture_;
  PreintegrationTable preintegration_;  // entries emptied after upload; its key stays
  PreintegrationMethod preintegrationMethod_ = PreintegrationMethod::full;
  gl::Program classifyProgram_;
  gl::Texture gradientVolume_;  // for gradientSource_, else empty
  GradientSource gradientSource_ = GradientSource::central;
  std::map<int, gl::Program> gradientPrograms_;  // by SOBEL 0 / 1
  glm::dmat3 worldFromIndexGradient_{1.0};
  double gradientThreshold_ = 0;
  double frameMs_ = 0;
};

}  // namespace volray
