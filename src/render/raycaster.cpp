#include "render/raycaster.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "render/bindings.hpp"
#include "render/embedded_shaders.hpp"
#include "render/shader_variant.hpp"
#include "render/uniforms.hpp"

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
void Raycaster::checkLimits(const Frame& frame) const {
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
  // The TF table and the segment table are 1D textures of tf_table_size texels: the scene
  // allows 65536, this context what GL_MAX_TEXTURE_SIZE says (16384 on llvmpipe).
  GLint maxTexture = 0;
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &maxTexture);
  if (settings.tfTableSize > maxTexture)
    throw Error("/render/tf_table_size (--tf-table-size)",
                std::to_string(settings.tfTableSize) + " texels exceed this GL context's " +
                    std::to_string(maxTexture) + " (GL_MAX_TEXTURE_SIZE)");
}

void Raycaster::draw(const Frame& frame) {
  if (!volume_.texture) throw Error("render", "no volume uploaded");
  const GpuPlan plan = planOf(frame);
  const double step = frame.step();
  checkLimits(frame);
  // Every ray's loop is bounded by the segments the longest ray through the box can have;
  // llvmpipe also caps a pixel's loop iterations at 65535, which would cut rays short
  // silently. The step may come from --step, the scene, a sweep or the volume's spacing.
  if (const double smallest = minimumStep(frame); context_.isSoftware() && step < smallest) {
    double segments = volume_.geometry.segmentsAlongDiagonal(step);
    throw Error("/render/step (--step)",
                "a step of " + readable(step) + " mm needs " + readable(segments) +
                    " segments along the box's " + readable(volume_.geometry.boxDiagonal) +
                    " mm diagonal" + (plan.defersBlend ? ", two loop iterations each" : "") +
                    "; software GL runs at most 65535 iterations: use a step of at least " +
                    readable(smallest) + " mm");
  }
  if (plan.validityMask != bool(volume_.validity))
    throw Error("render", "the frame was resolved against another volume (masked or not)");
  if (!volume_.holdsTransferFunction(frame.tf(), frame.settings().tfTableSize))
    setTransferFunction(frame.tf(), frame.settings().tfTableSize);
  for (std::size_t k = 0; k < frame.layers().size(); ++k)
    layers_[k].update(frame.layers()[k], frame.settings().tfTableSize,
                      frame.settings().shading.model != ShadingModel::none);
  GLuint prog = program(frame, plan);
  lastProgram_ = prog;
  ensureDerived(frame, plan);
  ensureTarget(frame.width(), frame.height(), countsLoopIterations(frame) || countingSamples_);
  glUseProgram(prog);
  setUniforms(frame, plan);
  bindTextures(plan);
  for (std::size_t k = 0; k < frame.layers().size(); ++k) {
    bool labels = frame.layers()[k].isLabels;
    glBindTextureUnit(GLuint((labels ? kLayerLabelUnits : kLayerVolumeUnits) + k),
                      layers_[k].texture.id());
    glBindTextureUnit(GLuint(kLayerTableUnits + k), layers_[k].table.id());
  }
  if (!frame.layers().empty()) {
    bool labels = false, intensity = false;
    for (const FrameLayer& l : frame.layers()) (l.isLabels ? labels : intensity) = true;
    boundSamplers_.emplace_back("uLayerTable[0]");
    if (labels) boundSamplers_.emplace_back("uLayerLabels[0]");
    if (intensity) boundSamplers_.emplace_back("uLayerVolume[0]");
    std::sort(boundSamplers_.begin(), boundSamplers_.end());
  }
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

// Every uniform block of the frame (render/uniforms.hpp), for the fragment program and the
// compute programs alike: the blocks are bound to their binding points, not to a program.
void Raycaster::setUniforms(const Frame& frame, const GpuPlan& plan) {
  const VolumeGeometry& g = volume_.geometry;
  uniforms_.set(kCameraBlock, cameraUniforms(frame));
  uniforms_.set(kVolumeBlock, volumeUniforms(g));
  uniforms_.set(kTransferBlock, transferUniforms(frame, volume_));
  uniforms_.set(kBlendBlock, blendUniforms(frame, g));
  uniforms_.set(kCropBlock, cropUniforms(frame));
  uniforms_.set(kShadingBlock, shadingUniforms(frame, g));
  uniforms_.set(kSkipBlock, skipUniforms(frame, plan, volume_));
  if (!frame.layers().empty()) uniforms_.set(kLayersBlock, layersUniforms(frame, layers_));
  if (frame.settings().model == OpticalModel::singleScattering) {
    double shadowStep = shadowStepMm(frame, plan);  // the compute pass marches at the same step
    checkShadowStep(shadowStep);
    uniforms_.set(kScatteringBlock, scatteringUniforms(frame, volume_, shadowStep));
  }
}

// Read back in bands of rows of at most 256 MiB: one glReadPixels of 2^31 bytes or more
// (2^27 float pixels, the largest image allowed) overflows inside Mesa's read-back, and a
// whole second copy of the image would double its memory.
Image Raycaster::render(const Frame& frame) {
  draw(frame);
  const int width = frame.width(), height = frame.height();
  glBindFramebuffer(GL_FRAMEBUFFER, target_.framebuffer.id());
  Image image(width, height);
  constexpr std::size_t kBandBytes = std::size_t(1) << 28;
  const int bandRows = int(std::clamp<std::size_t>(
      kBandBytes / (sizeof(glm::vec4) * std::size_t(width)), 1, std::size_t(height)));
  std::vector<glm::vec4> band(std::size_t(bandRows) * width);
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  for (int y0 = 0; y0 < height; y0 += bandRows) {  // y0: GL's row, up from the bottom
    const int rows = std::min(bandRows, height - y0);
    glReadPixels(0, y0, width, rows, GL_RGBA, GL_FLOAT, band.data());
    // GL's first row is the bottom one; the Image's is the top.
    for (int r = 0; r < rows; ++r)
      std::copy_n(band.begin() + std::size_t(r) * width, width,
                  image.pixels.begin() + std::size_t(height - 1 - (y0 + r)) * width);
  }
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  gl::checkError("readback");
  return image;
}

}  // namespace volray
