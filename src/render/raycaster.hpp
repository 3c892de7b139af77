// The GPU ray caster: holds the volume texture, the transfer-function table and a cache of
// compiled shader variants. Needs a current GlContext for its whole life.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "core/bricks.hpp"
#include "core/camera.hpp"
#include "core/frame.hpp"
#include "core/image.hpp"
#include "core/volume.hpp"
#include "gl/context.hpp"
#include "gl/objects.hpp"

namespace volray {

// What `auto` picks: R16 on a GPU; on software GL R16 for a volume held as 16-bit codes
// (exact), else R32F (CONTRACT §6, texture_format).
TextureFormat automaticFormat(const Volume& volume, bool softwareGl);

class Raycaster {
 public:
  explicit Raycaster(GlContext& context);

  // `automatic`: automaticFormat(volume, this context is software).
  void upload(const Volume& volume, TextureFormat format);
  TextureFormat textureFormat() const { return format_; }
  // Largest |value - original| over the voxels the texture format introduces (0 when exact).
  double textureQuantisationError() const { return quantisationError_; }
  // What the last upload shows differently from the volume it was given, one line each:
  // a grid above GL_MAX_3D_TEXTURE_SIZE resampled onto one it takes (core/resample), an
  // R16 texture that quantises. Empty when it shows the volume as it is.
  const std::vector<std::string>& uploadWarnings() const { return uploadWarnings_; }

  // Renders a resolved frame. The TF table is uploaded when the frame's TF or table size
  // differs from the last frame's; the tables derived from it (pre-integration for a step
  // length, the pre-classified volume, the gradient volume) are built when the frame
  // uses them (Frame::uses*) and kept while they stay valid.
  Image render(const Frame& frame);
  // The same frame drawn into the ray caster's float framebuffer and left there (the
  // viewer blits it to its window): render() is draw() and a read-back.
  void draw(const Frame& frame);
  // The framebuffer the last draw() filled (RGBA32F, the frame's size, bottom row first).
  GLuint targetFramebuffer() const { return target_.id(); }
  glm::ivec2 targetSize() const { return targetSize_; }
  // The smallest step this context can render the uploaded volume at in `frame`'s walk
  // (software GL runs at most 65535 loop iterations a pixel; 0 on a GPU).
  double minimumStep(const Frame& frame) const;
  // The last frame: draw until glFinish returns (tables and readback not included).
  double lastFrameMs() const { return frameMs_; }
  // The last light-volume build (compute pass until glFinish), 0 when none was built.
  double lastLightVolumeMs() const { return lightVolumeMs_; }
  // The sampler uniforms the last render bound a texture to, sorted: tests compare them
  // with the samplers the compiled variant really reads.
  const std::vector<std::string>& boundSamplers() const { return boundSamplers_; }
  // The program the last render used.
  GLuint lastProgram() const { return lastProgram_; }
  // Which derived textures exist now: uClassifiedVolume, uPreintegrationTable,
  // uGradientVolume (by the sampler that reads each), sorted.
  std::vector<std::string> derivedTextures() const;

  // Benchmark instruments (render/sample_cost.cpp). The frame drawn once more with each
  // pixel's count of blended segments (samples) written beside it; the counts, row by row
  // from the bottom. Not available where the frame counts loop iterations (ray shadows on
  // software GL).
  std::vector<float> countSamples(const Frame& frame);
  // The ceiling (shaders/sample_ceiling.frag): as many samples of the volume texture per
  // pixel as `samples` gives, one per step along the frame's rays, and nothing else. The
  // draw's milliseconds, timed as lastFrameMs().
  double drawSampleCeiling(const Frame& frame, const std::vector<float>& samples);

 private:
  GLuint program(const Frame& frame);
  void setTransferFunction(const TransferFunction& tf, int tableSize);
  void ensureClassifiedVolume();
  void ensurePreintegrationTable(const RenderSettings& settings, double step);
  void ensureSegmentTable(double step);
  void ensureGradientVolume(GradientSource source, bool withField);
  void ensureBrickTexture(const Frame& frame);
  void ensureTarget(int width, int height, bool loopCount);
  PixelRect pixelsMeetingVolume(const Frame& frame) const;
  double drawIntoTarget(const Frame& frame);  // ms
  // Software GL with shadow rays: the shader counts each pixel's loop iterations.
  bool countsLoopIterations(const Frame& frame) const;
  void checkLoopIterations() const;
  void setUniforms(GLuint program, const Frame& frame);
  // render/lighting.cpp: single scattering's lights, phase function and shadows.
  void setScatteringUniforms(GLuint program, const Frame& frame);
  void ensureLightVolume(const Frame& frame);
  double shadowStepMm(const Frame& frame) const;

  GlContext& context_;
  std::map<std::string, gl::Program> programs_;
  gl::VertexArray vertexArray_;
  gl::Texture volumeTexture_, tfTexture_;
  gl::Texture validityTexture_;  // R8: 1 where the voxel is finite; only for a masked volume
  glm::ivec3 dims_{0};
  glm::dmat4 indexFromWorld_{1.0};
  void uploadGrid(const Volume& volume, TextureFormat format);
  TextureFormat format_ = TextureFormat::r32f;
  std::vector<std::string> uploadWarnings_;
  double valueScale_ = 1, valueOffset_ = 0, quantisationError_ = 0;
  double tableLo_ = 0, tableHi_ = 1, unitDistance_ = 1;
  int tableSize_ = 0;
  TableFlatEnds tableFlatEnds_{0, 0};  // of the TF table (MIP / MinIP's start)
  double volumeMin_ = 0, volumeMax_ = 1;
  TransferFunction tf_;
  gl::Texture classifiedVolume_;  // valid for the current volume and TF, else empty
  gl::Texture preintegrationTexture_;
  gl::Texture segmentTexture_;  // the TF corrected for segmentLength_ (Frame::usesSegmentTable)
  double segmentLength_ = 0;
  PreintegrationTable preintegration_;  // entries emptied after upload; its key stays
  PreintegrationMethod preintegrationMethod_ = PreintegrationMethod::full;
  gl::Program classifyProgram_;
  gl::Texture gradientVolume_;  // for gradientSource_, else empty
  GradientSource gradientSource_ = GradientSource::central;
  bool gradientVolumeHoldsField_ = false;        // f in its alpha (Frame::usesFieldWithGradient)
  std::map<int, gl::Program> gradientPrograms_;  // by 2 FIELD + SOBEL
  glm::dmat3 worldFromIndexGradient_{1.0};
  double gradientThreshold_ = 0;
  // The gradient texture holds g / this (a power of two at or above the largest |g_i| the
  // volume's range allows), so that half floats neither overflow on data of large values
  // nor lose digits to the scale of small ones.
  double gradientVolumeScale_ = 1;
  BrickGrid bricks_;          // of the uploaded volume, nearest and trilinear samples
  BrickGrid cubicBricks_;     // widened for cubic samples when a frame first needs it
  BrickGrid fineBricks_;      // kExtremumBrickVoxels a brick (bricks_ is made from it)
  BrickGrid extremumBricks_;  // MIP / MinIP: fineBricks_ (cubic: widened) in 2^3 blocks
  bool extremumBricksCubic_ = false;
  gl::Texture brickTexture_;  // for brickKey_, else empty
  std::string brickKey_;
  gl::Texture lightVolume_;  // for lightVolumeKey_, else empty
  std::string lightVolumeKey_;
  glm::ivec3 lightVolumeTexels_{0};
  std::map<std::string, gl::Program> lightVolumePrograms_;  // by variant key
  double lightVolumeMs_ = 0;
  double smallestSpacing_ = 1;
  glm::dmat4 worldFromIndex_{1.0};
  double boxDiagonal_ = 0;  // mm: the longest ray through the box
  gl::Framebuffer target_;  // kept while the frame size stays
  gl::Texture targetColor_;
  gl::Texture targetLoopCount_;   // R32F, while the frame counts loop iterations or samples
  bool countingSamples_ = false;  // the draw in progress is countSamples'
  glm::ivec2 targetSize_{0};
  double frameMs_ = 0;
  std::vector<std::string> boundSamplers_;
  GLuint lastProgram_ = 0;
};

}  // namespace volray
