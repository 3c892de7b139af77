// Single scattering on the GPU (CONTRACT §10): the lights, phase function and shadow
// uniforms of a frame, and the light volume (shaders/compute_light_volume.comp), built
// when the frame uses it and kept while its lights, TF, step and cropping stay.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <glm/gtc/type_ptr.hpp>

#include "core/error.hpp"
#include "render/embedded_shaders.hpp"
#include "render/raycaster.hpp"
#include "render/shader_variant.hpp"
#include "render/texture_units.hpp"

namespace volray {

// Shadow rays march at shadow_step primary steps; the light volume's at shadow_step default
// steps (half the smallest spacing): its accuracy is its grid's, and a frame at another
// step (the viewer's interaction frames take twice the step) then reuses it.
double Raycaster::shadowStepMm(const Frame& frame, const GpuPlan& plan) const {
  double unit = plan.lightVolume ? 0.5 * volume_.geometry.smallestSpacing : frame.step();
  return frame.settings().scattering.shadowStep * unit;
}

void Raycaster::setScatteringUniforms(GLuint prog, const Frame& frame, const GpuPlan& plan) {
  const VolumeGeometry& g = volume_.geometry;
  const Scattering& s = frame.settings().scattering;
  auto loc = [&](const char* name) { return glGetUniformLocation(prog, name); };
  std::vector<Light> lights = frame.lights();
  std::vector<glm::vec4> placement;
  std::vector<glm::vec3> radiance;
  for (const Light& l : lights) {
    placement.push_back(l.direction ? glm::vec4(glm::vec3(*l.direction), 0.0f)
                                    : glm::vec4(glm::vec3(*l.position), 1.0f));
    radiance.push_back(glm::vec3(l.color * l.intensity));
  }
  glUniform4fv(loc("uLightPlacement"), GLsizei(lights.size()), glm::value_ptr(placement[0]));
  glUniform3fv(loc("uLightRadiance"), GLsizei(lights.size()), glm::value_ptr(radiance[0]));
  glUniform1f(loc("uLightMinDistance2"), float(g.smallestSpacing * g.smallestSpacing));
  glUniform1f(loc("uAlbedo"), float(s.albedo));
  glUniform1f(loc("uSurfaceWeight"), float(s.surfaceWeight));
  glUniform1f(loc("uPhaseG"), float(s.phase.g));
  glUniform1f(loc("uPhaseG2"), float(s.phase.g2));
  glUniform1f(loc("uPhaseWeight"), float(s.phase.weight));
  double shadowStep = shadowStepMm(frame, plan);  // the compute pass marches at the same step
  double segments = std::ceil(g.boxDiagonal / shadowStep) + 2;
  if (context_.isSoftware() && segments > 65535)
    throw Error("render.scattering.shadow_step",
                "shadow rays of " + std::to_string(shadowStep) +
                    " mm need more than the 65535 segments software GL runs along the box's "
                    "diagonal: use a longer shadow step");
  glUniform1f(loc("uShadowStep"), float(shadowStep));
  glUniform1i(loc("uMaxShadowSegments"), int(std::min(segments, 2.0e9)));
  glUniform1f(loc("uShadowTermination"), float(frame.settings().termination));
  // The surface shading's light (scattering.glsl blends it in): the first light, a point
  // light's direction taken from the box's centre.
  const Light& first = lights.front();
  glm::dvec3 centre = glm::dvec3(g.worldFromIndex * glm::dvec4(glm::dvec3(g.dims - 1) * 0.5, 1.0));
  glm::dvec3 toward = first.direction ? *first.direction : *first.position - centre;
  if (glm::length(toward) > 0) toward = glm::normalize(toward);
  glUniform3fv(loc("uLightDirection"), 1, glm::value_ptr(glm::vec3(toward)));
  glUniform3fv(loc("uLightColor"), 1, glm::value_ptr(glm::vec3(first.color)));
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
  setUniforms(prog, frame, plan);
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
