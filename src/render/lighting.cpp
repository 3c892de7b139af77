// Single scattering on the GPU (CONTRACT §10): the shadow step, and the light volume
// (shaders/compute_light_volume.comp), built when the frame uses it and kept while its lights, TF,
// step and cropping stay.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <glm/gtc/type_ptr.hpp>

#include "core/error.hpp"
#include "render/bindings.hpp"
#include "render/embedded_shaders.hpp"
#include "render/raycaster.hpp"
#include "render/shader_variant.hpp"

namespace volray {

// Shadow rays march at shadow_step primary steps; the light volume's at shadow_step default
// steps (half the smallest spacing): its accuracy is its grid's, and a frame at another
// step (the viewer's interaction frames take twice the step) then reuses it.
double Raycaster::shadowStepMm(const Frame& frame, const GpuPlan& plan) const {
  double unit = plan.lightVolume ? 0.5 * volume_.geometry.smallestSpacing : frame.step();
  return frame.settings().scattering.shadowStep * unit;
}

void Raycaster::checkShadowStep(double shadowStepMm) const {
  if (context_.isSoftware() && volume_.geometry.segmentsAlongDiagonal(shadowStepMm) > 65535)
    throw Error("render.scattering.shadow_step",
                "shadow rays of " + readable(shadowStepMm) +
                    " mm need more than the 65535 segments software GL runs along the box's "
                    "diagonal: use a longer shadow step");
}

bool Raycaster::countsLoopIterations(const Frame& frame) const {
  return context_.isSoftware() && frame.settings().model == OpticalModel::singleScattering &&
         frame.settings().scattering.shadows == ShadowMethod::ray;
}

// llvmpipe ends all of a pixel's loops once they have run 65535 iterations together
// (shaders/raycast.frag, LOOP_BUDGET): a pixel whose walk did not end by its own rule was
// cut short.
void Raycaster::checkLoopIterations() const {
  glm::ivec2 n = target_.size;
  std::vector<float> cut(std::size_t(n.x) * n.y);
  glGetTextureImage(target_.walkRecord.id(), 0, GL_RED, GL_FLOAT,
                    GLsizei(cut.size() * sizeof(float)), cut.data());
  gl::checkError("walk read-back");
  std::size_t over = std::count_if(cut.begin(), cut.end(), [](float c) { return c > 0.5f; });
  if (over > 0)
    throw Error("render", std::to_string(over) +
                              " pixels' shadow rays need more than the 65535 "
                              "loop iterations software GL runs per pixel, so their image would be "
                              "cut short: use --shadows light-volume, a longer --shadow-step or "
                              "--step, or a GPU");
}

// What the light's transmittance depends on (the TF too: a new TF drops the light volume).
std::string Raycaster::lightVolumeKey(const Frame& frame, const GpuPlan& plan) const {
  const RenderSettings& r = frame.settings();
  Json key = {{"lights", scatteringJson({.lights = frame.lights()})["lights"]},
              {"shadow_step_mm", shadowStepMm(frame, plan)},  // not the primary step
              {"scale", r.scattering.lightVolumeScale},
              {"interpolation", toString(r.interpolation)},
              {"termination", r.termination},
              {"skip_empty", r.skipEmpty}};
  Json render = renderSettingsJson(r);
  for (const char* k : {"crop", "clip_plane"})
    if (render.contains(k)) key[k] = render[k];
  return key.dump();
}

gl::Texture Raycaster::buildLightVolume(const Frame& frame, const GpuPlan& plan) {
  const VolumeGeometry& g = volume_.geometry;
  ShaderVariant variant = shaderVariant(frame, plan);
  GLuint prog = cachedProgram("compute light volume " + variant.key, [&] {
    return compileComputeProgram(
        assembleShader("compute_light_volume.comp", variant.defines, embeddedShaderFile));
  });
  glm::ivec3 n;
  for (int a = 0; a < 3; ++a)
    n[a] = std::max(2, int(std::ceil(g.dims[a] * frame.settings().scattering.lightVolumeScale)));
  n = glm::min(n, g.dims);
  n = glm::max(n, glm::ivec3(1));
  volume_.derivedShape.lightVolumeTexels = n;
  // RGBA16F: a transmittance in [0, 1] to ~3 digits, one channel per light.
  gl::Texture texture = gl::create3dTexture(GL_RGBA16F, n);
  glUseProgram(prog);
  setUniforms(frame, plan);
  glUniform3fv(glGetUniformLocation(prog, "uLightVolumeTexels"), 1, glm::value_ptr(glm::vec3(n)));
  glm::mat4 worldFromIndex(g.worldFromIndex);
  glUniformMatrix4fv(glGetUniformLocation(prog, "uWorldFromIndex"), 1, GL_FALSE,
                     glm::value_ptr(worldFromIndex));
  glBindImageTexture(0, texture.id(), 0, GL_TRUE, 0, GL_WRITE_ONLY, GL_RGBA16F);
  glBindTextureUnit(kVolumeUnit, volume_.texture.id());
  glBindTextureUnit(kTransferTableUnit, volume_.table.texture.id());
  if (plan.emptySpaceSkipping)
    glBindTextureUnit(kBricksUnit, volume_[Derived::bricks].texture.id());
  if (plan.validityMask) glBindTextureUnit(kValidityUnit, volume_.validity.id());
  glFinish();
  auto start = std::chrono::steady_clock::now();
  glDispatchCompute((n.x + 3) / 4, (n.y + 3) / 4, (n.z + 3) / 4);
  glMemoryBarrier(GL_TEXTURE_FETCH_BARRIER_BIT);
  glFinish();
  lightVolumeMs_ =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  gl::checkError("light volume");
  return texture;
}

}  // namespace volray
