// The GPU ray caster: holds one volume's GPU resources (render/volume_gpu.hpp), a cache of
// compiled programs and its render target. Needs a current GlContext for its whole life.
#pragma once

#include <array>
#include <map>
#include <string>
#include <vector>

#include "core/camera.hpp"
#include "core/frame.hpp"
#include "core/image.hpp"
#include "core/volume.hpp"
#include "gl/context.hpp"
#include "gl/objects.hpp"
#include "gl/shader_source.hpp"
#include "render/gpu_plan.hpp"
#include "render/uniforms.hpp"
#include "render/volume_gpu.hpp"

namespace volray {

class Raycaster {
 public:
  explicit Raycaster(GlContext& context);

  // `automatic`: automaticFormat(volume, this context is software).
  void upload(const Volume& volume, TextureFormat format);
  TextureFormat textureFormat() const { return volume_.format; }
  // Largest |value - original| over the voxels the texture format introduces (0 when exact).
  double textureQuantisationError() const { return volume_.geometry.quantisationError; }
  // What the last upload shows differently from the volume it was given, one line each:
  // a grid above GL_MAX_3D_TEXTURE_SIZE resampled onto one it takes (core/resample), an
  // R16 texture that quantises. Empty when it shows the volume as it is.
  const std::vector<std::string>& uploadWarnings() const { return volume_.uploadWarnings; }

  // Renders a resolved frame. The TF table is uploaded when the frame's TF or table size
  // differs from the last frame's; the textures derived from it (GpuPlan: pre-integration
  // for a step length, the pre-classified volume, the gradient volume, ...) are built when
  // the frame's plan uses them and kept while their keys stay.
  Image render(const Frame& frame);
  // The same frame drawn into the ray caster's float framebuffer and left there (the
  // viewer blits it to its window): render() is draw() and a read-back.
  void draw(const Frame& frame);
  // The framebuffer the last draw() filled (RGBA32F, the frame's size, bottom row first).
  GLuint targetFramebuffer() const { return target_.framebuffer.id(); }
  glm::ivec2 targetSize() const { return target_.size; }
  // The smallest step this context can render the uploaded volume at in `frame`'s walk
  // (software GL runs at most 65535 loop iterations a pixel; 0 on a GPU).
  double minimumStep(const Frame& frame) const;
  // The plan of `frame` over the uploaded volume (render/gpu_plan.hpp).
  GpuPlan planOf(const Frame& frame) const {
    return planOnGrid(frame, volume_.geometry.sourceVoxels, volume_.geometry.dims,
                      volume_.geometry.indexFromWorld);
  }
  // The last frame: draw until glFinish returns (tables and readback not included).
  double lastFrameMs() const { return frameMs_; }
  // The last light-volume build (compute pass until glFinish), 0 when none was built.
  double lastLightVolumeMs() const { return lightVolumeMs_; }
  // The sampler uniforms the last render bound a texture to, sorted: tests compare them
  // with the samplers the compiled variant really reads.
  const std::vector<std::string>& boundSamplers() const { return boundSamplers_; }
  // The program the last render used.
  GLuint lastProgram() const { return lastProgram_; }
  // Which derived textures exist now, by the sampler that reads each, sorted.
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
  // One kind of derived texture (render/derived_textures.cpp holds the table of them).
  struct DerivedKind {
    Derived id;
    const char* sampler;  // the uniform that reads it; its unit is the sampler's binding
    int unit;             // render/bindings.hpp
    bool GpuPlan::*used;  // whether a frame's plan uses it
    bool followsTf;       // dropped when the TF changes
    // What it is built for (equal keys: the texture built stays valid), and its build.
    std::string (Raycaster::*key)(const Frame&, const GpuPlan&) const;
    gl::Texture (Raycaster::*build)(const Frame&, const GpuPlan&);
  };
  static const std::array<DerivedKind, kDerivedCount> kDerivedKinds;

  // The float colour target (and the walk record: LOOP_BUDGET's flag, COUNT_SAMPLES' count).
  struct Target {
    gl::Framebuffer framebuffer;  // kept while the frame size stays
    gl::Texture color;
    gl::Texture walkRecord;  // R32F, while the frame counts loop iterations or samples
    glm::ivec2 size{0};
  };

  // A compiled program by key; on a miss `compile` makes it.
  template <class Compile>
  GLuint cachedProgram(const std::string& key, Compile compile);
  GLuint program(const Frame& frame, const GpuPlan& plan);
  void setTransferFunction(const TransferFunction& tf, int tableSize);
  void ensureDerived(const Frame& frame, const GpuPlan& plan);
  void bindTextures(const GpuPlan& plan);
  // render/derived_textures.cpp: each derived texture's key and build.
  std::string classifiedVolumeKey(const Frame&, const GpuPlan&) const;
  gl::Texture buildClassifiedVolume(const Frame&, const GpuPlan&);
  std::string gradientVolumeKey(const Frame&, const GpuPlan&) const;
  gl::Texture buildGradientVolume(const Frame&, const GpuPlan&);
  std::string bricksKey(const Frame&, const GpuPlan&) const;
  gl::Texture buildBricks(const Frame&, const GpuPlan&);
  std::string preintegrationTableKey(const Frame&, const GpuPlan&) const;
  gl::Texture buildPreintegrationTable(const Frame&, const GpuPlan&);
  std::string segmentTableKey(const Frame&, const GpuPlan&) const;
  gl::Texture buildSegmentTable(const Frame&, const GpuPlan&);
  // render/lighting.cpp: single scattering's light volume.
  std::string lightVolumeKey(const Frame&, const GpuPlan&) const;
  gl::Texture buildLightVolume(const Frame&, const GpuPlan&);
  double bricksMargin(const Frame& frame, const GpuPlan& plan) const;

  void ensureTarget(int width, int height, bool walkRecord);
  PixelRect pixelsMeetingVolume(const Frame& frame) const;
  double drawIntoTarget(const Frame& frame);  // ms
  void checkLimits(const Frame& frame) const;
  // Software GL with shadow rays: the shader counts each pixel's loop iterations.
  bool countsLoopIterations(const Frame& frame) const;
  void checkLoopIterations() const;
  // Every uniform block (render/uniforms.hpp) of the frame.
  void setUniforms(const Frame& frame, const GpuPlan& plan);
  // render/lighting.cpp: the shadow rays' step, and its limit on software GL.
  double shadowStepMm(const Frame& frame, const GpuPlan& plan) const;
  void checkShadowStep(double shadowStepMm) const;

  GlContext& context_;
  std::map<std::string, gl::Program> programs_;  // fragment and compute programs by key
  gl::VertexArray vertexArray_;
  VolumeGpu volume_;
  std::array<LayerGpu, kMaxLayers> layers_;  // the volumes after the first (CONTRACT §12)
  UniformBuffers uniforms_;
  Target target_;
  bool countingSamples_ = false;  // the draw in progress is countSamples'
  double frameMs_ = 0;
  double lightVolumeMs_ = 0;
  std::vector<std::string> boundSamplers_;
  GLuint lastProgram_ = 0;
};

template <class Compile>
GLuint Raycaster::cachedProgram(const std::string& key, Compile compile) {
  auto it = programs_.find(key);
  if (it == programs_.end()) it = programs_.emplace(key, compile()).first;
  return it->second.id();
}

}  // namespace volray
