// Benchmark instruments of the ray caster: how many samples a frame takes, and the least
// those samples can cost here (tests/bench/sample_cost_bench.cpp reports ns per sample of
// both). A sample is one blended segment: the walk's unit of work, whatever the segment
// then reads (one value for post-interpolative, six more for a central-difference normal).
#include <glm/gtc/type_ptr.hpp>

#include "core/error.hpp"
#include "render/bindings.hpp"
#include "render/embedded_shaders.hpp"
#include "render/raycaster.hpp"
#include "render/shader_variant.hpp"

namespace volray {

std::vector<float> Raycaster::countSamples(const Frame& frame) {
  if (countsLoopIterations(frame))
    throw Error("render",
                "samples cannot be counted where the walk counts loop iterations "
                "(ray-traced shadows on software GL)");
  countingSamples_ = true;
  try {
    draw(frame);
  } catch (...) {
    countingSamples_ = false;
    throw;
  }
  countingSamples_ = false;
  glm::ivec2 n = target_.size;
  std::vector<float> samples(std::size_t(n.x) * n.y);
  glGetTextureImage(target_.walkRecord.id(), 0, GL_RED, GL_FLOAT,
                    GLsizei(samples.size() * sizeof(float)), samples.data());
  gl::checkError("sample-count read-back");
  return samples;
}

double Raycaster::drawSampleCeiling(const Frame& frame, const std::vector<float>& samples) {
  const RenderSettings& settings = frame.settings();
  if (samples.size() != std::size_t(settings.width) * settings.height)
    throw Error("render", "the sample counts are not of the frame's size");
  ensureTarget(settings.width, settings.height, false);
  const GpuPlan plan = planOf(frame);
  ShaderVariant variant = shaderVariant(frame, plan);
  GLuint prog = cachedProgram("sample_ceiling;" + variant.key, [&] {
    ShaderSource vs = assembleShader("raycast.vert", {}, embeddedShaderFile);
    ShaderSource fs = assembleShader("sample_ceiling.frag", variant.defines, embeddedShaderFile);
    return compileProgram(vs, fs);
  });
  gl::Texture counts = gl::createTexture(GL_TEXTURE_2D);
  glTextureStorage2D(counts.id(), 1, GL_R32F, settings.width, settings.height);
  glTextureSubImage2D(counts.id(), 0, 0, 0, settings.width, settings.height, GL_RED, GL_FLOAT,
                      samples.data());
  glUseProgram(prog);
  setUniforms(frame, plan);
  glBindTextureUnit(kVolumeUnit, volume_.texture.id());
  glBindTextureUnit(kSampleCountsUnit, counts.id());
  double ms = drawIntoTarget(frame);
  gl::checkError("sample ceiling");
  return ms;
}

}  // namespace volray
