#include "render/raycaster.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <glm/gtc/type_ptr.hpp>

#include "core/error.hpp"
#include "render/embedded_shaders.hpp"
#include "render/shader_variant.hpp"
#include "render/texture_units.hpp"

namespace volray {

Raycaster::Raycaster(GlContext& context) : context_(context) {
  vertexArray_ = gl::createVertexArray();
}

void Raycaster::upload(const Volume& volume, TextureFormat format) {
  volume_.upload(volume, format, context_.isSoftware());
}

GLuint Raycaster::program(const Frame& frame, const GpuPlan& plan) {
  ShaderVariant variant = shaderVariant(frame, plan);
  std::string budget = countsLoopIterations(frame) ? "1" : "0";
  variant.defines.push_back({"LOOP_BUDGET", budget});
  variant.key += "LOOP_BUDGET=" + budget + ";";
  std::string counting = countingSamples_ ? "1" : "0";
  variant.defines.push_back({"COUNT_SAMPLES", counting});
  variant.key += "COUNT_SAMPLES=" + counting + ";";
  return cachedProgram(variant.key, [&] {
    ShaderSource vs = assembleShader("raycast.vert", {}, embeddedShaderFile);
    ShaderSource fs = assembleShader("raycast.frag", variant.defines, embeddedShaderFile);
    return compileProgram(vs, fs);
  });
}

// The size checks of a frame, before any work: the renderbuffer's limit, and the float
// image's memory.
void Raycaster::checkFrameSize(const Frame& frame) const {
  const RenderSettings& settings = frame.settings();
  GLint maxSize = 0;
  glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &maxSize);
  const std::string size = std::to_string(settings.width) + " x " + std::to_string(settings.height);
  if (settings.width > maxSize || settings.height > maxSize)
    throw Error(
        "/render/width, /render/height (--size)",
        size + " exceeds this GL context's limit of " + std::to_string(maxSize) + " pixels a side");
  // The float framebuffer and its read-back hold 16 bytes a pixel twice over.
  constexpr double kMaxPixels = double(1 << 27);
  if (double(settings.width) * settings.height > kMaxPixels)
    throw Error("/render/width, /render/height (--size)", size + " pixels exceed the supported " +
                                                              std::to_string(1 << 27) +
                                                              " (4 GiB of float image)");
}

void Raycaster::draw(const Frame& frame) {
  if (!volume_.texture) throw Error("render", "no volume uploaded");
  const GpuPlan plan = planOf(frame);
  const double step = frame.step();
  checkFrameSize(frame);
  // Every ray's loop is bounded by the segments the longest ray through the box can have;
  // llvmpipe also caps a pixel's loop iterations at 65535, which would cut rays short
  // silently.
  double segments = std::ceil(volume_.geometry.boxDiagonal / step) + 2;
  if (context_.isSoftware() && step < minimumStep(frame))
    throw Error("--step", "a step of " + std::to_string(step) + " mm needs " +
                              std::to_string(std::int64_t(segments)) +
                              " segments along the box's diagonal" +
                              (plan.defersBlend ? ", two loop iterations each" : "") +
                              "; software GL runs at most 65535 iterations: use a step of at "
                              "least " +
                              std::to_string(minimumStep(frame)) + " mm");
  if (plan.validityMask != bool(volume_.validity))
    throw Error("render", "the frame was resolved against another volume (masked or not)");
  if (!volume_.holdsTransferFunction(frame.tf(), frame.settings().tfTableSize))
    setTransferFunction(frame.tf(), frame.settings().tfTableSize);
  GLuint prog = program(frame, plan);
  lastProgram_ = prog;
  ensureDerived(frame, plan);
  ensureTarget(frame.width(), frame.height(), countsLoopIterations(frame) || countingSamples_);
  glUseProgram(prog);
  setUniforms(prog, frame, plan);
  bindTextures(plan);
  frameMs_ = drawIntoTarget(frame);
  gl::checkError("draw");
  if (countsLoopIterations(frame)) checkLoopIterations();
}

// The deferred walk (GpuPlan::defersBlend) can take two loop iterations per segment, one in
// each of its loops; the segments are the box diagonal / step and 2 more.
double Raycaster::minimumStep(const Frame& frame) const {
  if (!context_.isSoftware()) return 0.0;
  double iterationsPerSegment = planOf(frame).defersBlend ? 2.0 : 1.0;
  return volume_.geometry.boxDiagonal / (65535.0 / iterationsPerSegment - 3.0);
}

// The uniforms of the frame's camera, volume, TF, step, shading, cropping and lights: the
// fragment program's, and the light volume's compute program's (a location the compiler
// dropped is -1, which GL ignores).
void Raycaster::setUniforms(GLuint prog, const Frame& frame, const GpuPlan& plan) {
  const RenderSettings& settings = frame.settings();
  const Camera& camera = frame.camera();
  const VolumeGeometry& g = volume_.geometry;
  const TransferTable& t = volume_.table;
  const double step = frame.step();
  double segments = std::ceil(g.boxDiagonal / step) + 2;
  auto loc = [&](const char* name) { return glGetUniformLocation(prog, name); };
  auto vec3 = [](const glm::dvec3& v) { return glm::vec3(v); };
  glUniform3fv(loc("uEye"), 1, glm::value_ptr(vec3(camera.position)));
  glUniform3fv(loc("uForward"), 1, glm::value_ptr(vec3(camera.forward())));
  glUniform3fv(loc("uRight"), 1, glm::value_ptr(vec3(camera.right())));
  glUniform3fv(loc("uUp"), 1, glm::value_ptr(vec3(camera.up())));
  glUniform1f(loc("uTanHalfAngle"), float(std::tan(glm::radians(camera.viewAngle) * 0.5)));
  glUniform1f(loc("uParallelScale"), float(camera.parallelScale));
  glUniform2f(loc("uImageSize"), float(settings.width), float(settings.height));
  glm::mat4 indexFromWorld(g.indexFromWorld);
  glUniformMatrix4fv(loc("uIndexFromWorld"), 1, GL_FALSE, glm::value_ptr(indexFromWorld));
  glUniform3fv(loc("uDims"), 1, glm::value_ptr(glm::vec3(g.dims)));
  glUniform1f(loc("uValueScale"), float(g.valueScale));
  glUniform1f(loc("uValueOffset"), float(g.valueOffset));
  glUniform1f(loc("uTableLo"), float(t.lo));
  glUniform1f(loc("uTableHi"), float(t.hi));
  glUniform1f(loc("uTableSize"), float(t.size));
  glUniform1f(loc("uUnitDistance"), float(t.unitDistance));
  glUniform1f(loc("uStep"), float(step));
  glUniform1i(loc("uMaxSegments"), int(std::min(segments, 2.0e9)));
  glUniform1f(loc("uTermination"), float(settings.termination));
  if (settings.iso) glUniform1f(loc("uIsoValue"), float(*settings.iso));
  const Shading& sh = settings.shading;
  glUniform1f(loc("uAmbient"), float(sh.ambient));
  glUniform1f(loc("uDiffuse"), float(sh.diffuse));
  glUniform1f(loc("uSpecular"), float(sh.specular));
  glUniform1f(loc("uShininess"), float(sh.shininess));
  glUniform1f(loc("uRoughness"), float(sh.roughness));
  glUniform1f(loc("uFresnelF0"), float(sh.fresnelF0));
  // The headlight: from the focal point toward the camera, the same for every pixel.
  glm::dvec3 light = sh.lightDirection.value_or(-camera.forward());
  glUniform3fv(loc("uLightDirection"), 1, glm::value_ptr(vec3(glm::normalize(light))));
  glUniform3fv(loc("uLightColor"), 1, glm::value_ptr(vec3(sh.lightColor)));
  glUniform1f(loc("uGradientThreshold"), float(g.gradientThreshold));
  if (plan.gradientVolume) glUniform1f(loc("uGradientVolumeScale"), float(g.gradientVolumeScale));
  glm::mat3 gradientMatrix(g.worldFromIndexGradient);
  glUniformMatrix3fv(loc("uWorldFromIndexGradient"), 1, GL_FALSE, glm::value_ptr(gradientMatrix));
  if (settings.gradientOpacity) {
    glUniform1f(loc("uGradientOpacityLow"), float(settings.gradientOpacity->x));
    glUniform1f(loc("uGradientOpacityHigh"), float(settings.gradientOpacity->y));
  }
  glUniform3fv(loc("uBackground"), 1, glm::value_ptr(vec3(settings.background)));
  if (settings.crop) {
    glUniform3fv(loc("uCropLo"), 1, glm::value_ptr(vec3(settings.crop->lo)));
    glUniform3fv(loc("uCropHi"), 1, glm::value_ptr(vec3(settings.crop->hi)));
  }
  if (settings.clipPlane) {
    glUniform3fv(loc("uClipOrigin"), 1, glm::value_ptr(vec3(settings.clipPlane->origin)));
    glUniform3fv(loc("uClipNormal"), 1, glm::value_ptr(vec3(settings.clipPlane->normal)));
  }
  if (plan.emptySpaceSkipping) {
    const BrickGrid& grid = plan.skipsByExtremum ? volume_.bricks.fine : volume_.bricks.coarse;
    glUniform3f(loc("uBrickSize"), float(grid.edge), float(grid.edge), float(grid.edge));
    glUniform3fv(loc("uBrickCount"), 1, glm::value_ptr(glm::vec3(grid.count)));
    // MIP / MinIP (shaders/lib/extremum.glsl): the extremum starts at the TF's flat end,
    // and a brick's range is widened by what the texture's quantisation can add.
    if (plan.skipsByExtremum) {
      double start = settings.blend == Blend::mip ? t.flatEnds.low : t.flatEnds.high;
      glUniform1f(loc("uExtremumStart"), float(start));
      glUniform1f(loc("uSkipMargin"),
                  float(g.quantisationError + 1e-6 * (g.maxValue - g.minValue)));
    }
  }
  const DerivedShape& shape = volume_.derivedShape;
  if (plan.preintegrationTable) {
    glUniform1f(loc("uPreLo"), float(shape.preintegrationLo));
    glUniform1f(loc("uPreHi"), float(shape.preintegrationHi));
    glUniform1f(loc("uPreSize"), float(shape.preintegrationSize));
  }
  if (plan.lightVolume)
    glUniform3fv(loc("uLightVolumeSize"), 1, glm::value_ptr(glm::vec3(shape.lightVolumeTexels)));
  if (settings.model == OpticalModel::absorptionOnly)
    glUniform1i(loc("uTinted"), frame.tf().isGrey() ? 0 : 1);
  if (settings.model == OpticalModel::singleScattering) setScatteringUniforms(prog, frame, plan);
}

Image Raycaster::render(const Frame& frame) {
  draw(frame);
  const RenderSettings& settings = frame.settings();
  glBindFramebuffer(GL_FRAMEBUFFER, target_.framebuffer.id());
  Image image(settings.width, settings.height);
  std::vector<glm::vec4> rows(image.pixels.size());
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glReadPixels(0, 0, settings.width, settings.height, GL_RGBA, GL_FLOAT, rows.data());
  // GL's first row is the bottom one; the Image's is the top.
  for (int j = 0; j < settings.height; ++j)
    std::copy_n(rows.begin() + std::size_t(settings.height - 1 - j) * settings.width,
                settings.width, image.pixels.begin() + std::size_t(j) * settings.width);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  gl::checkError("readback");
  return image;
}

}  // namespace volray
