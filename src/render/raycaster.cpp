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

namespace {

// The compute programs get the texture units as defines (render/texture_units.hpp), as
// the fragment variants do through shaderVariant.
ShaderSource assemble(const std::string& entry, Defines defines) {
  for (auto& d : textureUnitDefines()) defines.push_back(d);
  return assembleShader(entry, defines, embeddedShaderFile);
}

// A 1D RGBA32F table, filtered linearly between texel centres, clamped at the ends: the TF
// table and the segment table.
gl::Texture createTableTexture(const std::vector<glm::vec4>& texels) {
  gl::Texture texture = gl::createTexture(GL_TEXTURE_1D);
  GLuint t = texture.id();
  GLsizei n = GLsizei(texels.size());
  glTextureStorage1D(t, 1, GL_RGBA32F, n);
  glTextureSubImage1D(t, 0, 0, n, GL_RGBA, GL_FLOAT, texels.data());
  glTextureParameteri(t, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTextureParameteri(t, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTextureParameteri(t, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  return texture;
}

}  // namespace

Raycaster::Raycaster(GlContext& context) : context_(context) {
  vertexArray_ = gl::createVertexArray();
}

void Raycaster::setTransferFunction(const TransferFunction& tf, int tableSize) {
  tableLo_ = tf.lowest();
  tableHi_ = tf.highest();
  if (tableHi_ <= tableLo_) tableHi_ = tableLo_ + 1;  // one x: a constant function
  tableSize_ = tableSize;
  unitDistance_ = tf.unitDistance;
  tf_ = tf;
  classifiedVolume_ = {};
  brickTexture_ = {};  // its emptiness follows the TF
  lightVolume_ = {};   // and so does the light's transmittance
  preintegrationTexture_ = {};
  segmentTexture_ = {};
  std::vector<glm::vec4> table = tf.table(tableSize, tableLo_, tableHi_);
  tableFlatEnds_ = flatEnds(table, tableLo_, tableHi_);
  tfTexture_ = createTableTexture(table);
  gl::checkError("transfer function upload");
}

GLuint Raycaster::program(const Frame& frame) {
  ShaderVariant variant = shaderVariant(frame);
  std::string budget = countsLoopIterations(frame) ? "1" : "0";
  variant.defines.push_back({"LOOP_BUDGET", budget});
  variant.key += "LOOP_BUDGET=" + budget + ";";
  std::string counting = countingSamples_ ? "1" : "0";
  variant.defines.push_back({"COUNT_SAMPLES", counting});
  variant.key += "COUNT_SAMPLES=" + counting + ";";
  auto it = programs_.find(variant.key);
  if (it == programs_.end()) {
    ShaderSource vs = assembleShader("raycast.vert", {}, embeddedShaderFile);
    ShaderSource fs = assembleShader("raycast.frag", variant.defines, embeddedShaderFile);
    it = programs_.emplace(variant.key, compileProgram(vs, fs)).first;
  }
  return it->second.id();
}

void Raycaster::ensureClassifiedVolume() {
  if (classifiedVolume_) return;
  if (!classifyProgram_) {
    ShaderSource cs = assemble("classify_voxels.comp", {});
    classifyProgram_ = compileComputeProgram(cs);
  }
  // RGBA16F: half the memory of RGBA32F for a legacy comparison mode; opacities within
  // 2^-11 of 1 round to 1 (opaque).
  classifiedVolume_ = gl::create3dTexture(GL_RGBA16F, dims_);
  GLuint t = classifiedVolume_.id();
  GLuint prog = classifyProgram_.id();
  glUseProgram(prog);
  glBindImageTexture(0, t, 0, GL_TRUE, 0, GL_WRITE_ONLY, GL_RGBA16F);
  glBindTextureUnit(kVolumeUnit, volumeTexture_.id());
  glBindTextureUnit(kTransferTableUnit, tfTexture_.id());
  glUniform1f(glGetUniformLocation(prog, "uValueScale"), float(valueScale_));
  glUniform1f(glGetUniformLocation(prog, "uValueOffset"), float(valueOffset_));
  glUniform1f(glGetUniformLocation(prog, "uTableLo"), float(tableLo_));
  glUniform1f(glGetUniformLocation(prog, "uTableHi"), float(tableHi_));
  glUniform1f(glGetUniformLocation(prog, "uTableSize"), float(tableSize_));
  glUniform3f(glGetUniformLocation(prog, "uDims"), float(dims_.x), float(dims_.y), float(dims_.z));
  glDispatchCompute((dims_.x + 7) / 8, (dims_.y + 7) / 8, dims_.z);
  glMemoryBarrier(GL_TEXTURE_FETCH_BARRIER_BIT);
  gl::checkError("voxel classification");
}

void Raycaster::ensureGradientVolume(GradientSource source, bool withField) {
  if (gradientVolume_ && gradientSource_ == source && gradientVolumeHoldsField_ == withField)
    return;
  int sobel = source == GradientSource::sobel ? 1 : 0, field = withField ? 1 : 0;
  auto it = gradientPrograms_.find(2 * field + sobel);
  if (it == gradientPrograms_.end()) {
    ShaderSource cs = assemble("compute_gradients.comp", {{"SOBEL", std::to_string(sobel)},
                                                          {"FIELD", std::to_string(field)}});
    it = gradientPrograms_.emplace(2 * field + sobel, compileComputeProgram(cs)).first;
  }
  // The gradient alone: RGBA16F, scaled by gradientVolumeScale_ (half floats keep 3 digits
  // of direction; 8 bytes a voxel). With f: RGBA32F, so that f keeps every digit the volume
  // texture has (16 bytes a voxel).
  GLenum format = withField ? GL_RGBA32F : GL_RGBA16F;
  gradientVolume_ = gl::create3dTexture(format, dims_);
  gradientSource_ = source;
  gradientVolumeHoldsField_ = withField;
  GLuint t = gradientVolume_.id();
  GLuint prog = it->second.id();
  glUseProgram(prog);
  glBindImageTexture(0, t, 0, GL_TRUE, 0, GL_WRITE_ONLY, format);
  glBindTextureUnit(kVolumeUnit, volumeTexture_.id());
  glUniform1f(glGetUniformLocation(prog, "uValueScale"), float(valueScale_));
  glUniform1f(glGetUniformLocation(prog, "uValueOffset"), float(valueOffset_));
  glm::mat3 m(worldFromIndexGradient_ / gradientVolumeScale_);  // stores g / scale
  glUniformMatrix3fv(glGetUniformLocation(prog, "uWorldFromIndexGradient"), 1, GL_FALSE,
                     glm::value_ptr(m));
  glUniform3f(glGetUniformLocation(prog, "uDims"), float(dims_.x), float(dims_.y), float(dims_.z));
  glDispatchCompute((dims_.x + 7) / 8, (dims_.y + 7) / 8, dims_.z);
  glMemoryBarrier(GL_TEXTURE_FETCH_BARRIER_BIT);
  gl::checkError("gradient precomputation");
}

void Raycaster::ensureBrickTexture(const Frame& frame) {
  const RenderSettings& s = frame.settings();
  // Which values the shader can map to an opacity differs by a table texel (linear
  // filtering of the TF table) and, pre-integrated, a table node: widen the ranges by both,
  // and by what a 16-bit texture quantises.
  double margin = (tableHi_ - tableLo_) / std::max(tableSize_ - 1, 1) + quantisationError_ +
                  1e-6 * (volumeMax_ - volumeMin_);
  if (frame.usesPreintegrationTable()) {
    double lo, hi;
    preintegrationRange(tf_, volumeMin_, volumeMax_, lo, hi);
    margin += (hi - lo) / std::max(s.preintegrationTableSize - 1, 1);
  }
  bool cubic = s.interpolation == Interpolation::cubic;
  // What the blend reads (shaders/lib/skip.glsl): the isosurface the ranges, MIP / MinIP
  // the fine grid's ranges over 2 x 2 x 2 blocks, compositing the leap distances of each
  // octant (0: not empty).
  bool iso = s.blend == Blend::isosurface;
  bool extremum = frame.skipsByExtremum();
  std::string key = iso ? std::string("iso") : extremum ? "extremum" : std::to_string(margin);
  key += cubic ? " cubic" : "";
  if (brickTexture_ && key == brickKey_) return;
  if (cubic && cubicBricks_.range.empty()) cubicBricks_ = mergedWithNeighbours(bricks_);
  if (extremum && (extremumBricks_.range.empty() || extremumBricksCubic_ != cubic)) {
    extremumBricks_ =
        mergedWithUpperNeighbours(cubic ? mergedWithNeighbours(fineBricks_) : fineBricks_);
    extremumBricksCubic_ = cubic;
  }
  const BrickGrid& grid = extremum ? extremumBricks_ : cubic ? cubicBricks_ : bricks_;
  brickTexture_ = gl::createTexture(GL_TEXTURE_3D);
  GLuint t = brickTexture_.id();
  const glm::ivec3& n = grid.count;
  if (!frame.skipsByLeapDistance()) {
    glTextureStorage3D(t, 1, GL_RG32F, n.x, n.y, n.z);
    glTextureSubImage3D(t, 0, 0, 0, 0, n.x, n.y, n.z, GL_RG, GL_FLOAT, grid.range.data());
  } else {
    std::vector<std::uint8_t> empty = emptyBricks(grid, tf_, margin);
    // The eight octants' distances stacked along z (lib/skip.glsl: brickAt).
    std::vector<float> leap = octantLeapDistances(empty, grid.count);
    glTextureStorage3D(t, 1, GL_R32F, n.x, n.y, 8 * n.z);
    glTextureSubImage3D(t, 0, 0, 0, 0, n.x, n.y, 8 * n.z, GL_RED, GL_FLOAT, leap.data());
  }
  glTextureParameteri(t, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTextureParameteri(t, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  for (GLenum wrap : {GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T, GL_TEXTURE_WRAP_R})
    glTextureParameteri(t, wrap, GL_CLAMP_TO_EDGE);  // read at cell centres (lib/skip.glsl)
  brickKey_ = key;
  gl::checkError("brick grid upload");
}

void Raycaster::ensurePreintegrationTable(const RenderSettings& settings, double step) {
  const PreintegrationTable& p = preintegration_;
  if (preintegrationTexture_ && p.size == settings.preintegrationTableSize &&
      p.segmentLength == step && preintegrationMethod_ == settings.preintegrationMethod)
    return;
  double lo, hi;
  preintegrationRange(tf_, volumeMin_, volumeMax_, lo, hi);
  preintegration_ = buildPreintegrationTable(tf_, lo, hi, settings.preintegrationTableSize, step,
                                             settings.preintegrationMethod);
  preintegrationMethod_ = settings.preintegrationMethod;
  int n = preintegration_.size;
  // RGBA32F: alpha of thin segments of faint tissue is ~1e-5; half floats would keep
  // only ~3 significant digits of it, and the table is small (n^2 texels).
  preintegrationTexture_ = gl::createTexture(GL_TEXTURE_2D);
  GLuint t = preintegrationTexture_.id();
  glTextureStorage2D(t, 1, GL_RGBA32F, n, n);
  glTextureSubImage2D(t, 0, 0, 0, n, n, GL_RGBA, GL_FLOAT, preintegration_.entries.data());
  glTextureParameteri(t, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTextureParameteri(t, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTextureParameteri(t, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTextureParameteri(t, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  preintegration_.entries.clear();
  preintegration_.entries.shrink_to_fit();
  gl::checkError("pre-integration table upload");
}

// Rebuilt for every new step (the viewer alternates two): 4096 texels, well under a ms.
void Raycaster::ensureSegmentTable(double step) {
  if (segmentTexture_ && segmentLength_ == step) return;
  segmentTexture_ = createTableTexture(tf_.segmentTable(tableSize_, tableLo_, tableHi_, step));
  segmentLength_ = step;
  gl::checkError("segment table upload");
}

std::vector<std::string> Raycaster::derivedTextures() const {
  std::vector<std::string> names;
  if (classifiedVolume_) names.emplace_back("uClassifiedVolume");
  if (gradientVolume_) names.emplace_back("uGradientVolume");
  if (brickTexture_) names.emplace_back("uBricks");
  if (preintegrationTexture_) names.emplace_back("uPreintegrationTable");
  if (segmentTexture_) names.emplace_back("uSegmentTable");
  if (lightVolume_) names.emplace_back("uLightVolume");
  return names;
}

void Raycaster::draw(const Frame& frame) {
  if (!volumeTexture_) throw Error("render", "no volume uploaded");
  const RenderSettings& settings = frame.settings();
  const double step = frame.step();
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
  // Every ray's loop is bounded by the segments the longest ray through the box can have;
  // llvmpipe also caps a pixel's loop iterations at 65535, which would cut rays short
  // silently.
  double segments = std::ceil(boxDiagonal_ / step) + 2;
  if (context_.isSoftware() && step < minimumStep(frame))
    throw Error("--step", "a step of " + std::to_string(step) + " mm needs " +
                              std::to_string(std::int64_t(segments)) +
                              " segments along the box's diagonal" +
                              (frame.defersBlend() ? ", two loop iterations each" : "") +
                              "; software GL runs at most 65535 iterations: use a step of at "
                              "least " +
                              std::to_string(minimumStep(frame)) + " mm");
  if (!tfTexture_ || tableSize_ != settings.tfTableSize || !(tf_ == frame.tf()))
    setTransferFunction(frame.tf(), settings.tfTableSize);
  GLuint prog = program(frame);
  lastProgram_ = prog;
  if (frame.usesValidityMask() != bool(validityTexture_))
    throw Error("render", "the frame was resolved against another volume (masked or not)");
  if (frame.usesClassifiedVolume()) ensureClassifiedVolume();
  if (frame.usesPreintegrationTable()) ensurePreintegrationTable(settings, step);
  if (frame.usesSegmentTable()) ensureSegmentTable(step);
  if (frame.usesGradientVolume())
    ensureGradientVolume(frame.gradientVolumeSource(), frame.usesFieldWithGradient());
  if (frame.usesEmptySpaceSkipping()) ensureBrickTexture(frame);
  if (frame.usesLightVolume()) ensureLightVolume(frame);

  ensureTarget(settings.width, settings.height, countsLoopIterations(frame) || countingSamples_);

  glUseProgram(prog);
  setUniforms(prog, frame);
  boundSamplers_.clear();
  // The samplers' units are fixed in the shaders (layout(binding), render/texture_units.hpp).
  auto bind = [&](const char* sampler, TextureUnit unit, const gl::Texture& texture) {
    glBindTextureUnit(unit, texture.id());
    boundSamplers_.emplace_back(sampler);
  };
  auto loc = [&](const char* name) { return glGetUniformLocation(prog, name); };
  bind("uVolume", kVolumeUnit, volumeTexture_);
  bind("uTransferTable", kTransferTableUnit, tfTexture_);
  if (frame.usesValidityMask()) bind("uValidity", kValidityUnit, validityTexture_);
  if (frame.usesClassifiedVolume())
    bind("uClassifiedVolume", kClassifiedVolumeUnit, classifiedVolume_);
  if (frame.usesGradientVolume()) bind("uGradientVolume", kGradientVolumeUnit, gradientVolume_);
  if (frame.usesEmptySpaceSkipping()) {
    bind("uBricks", kBricksUnit, brickTexture_);
  }
  if (frame.usesSegmentTable()) bind("uSegmentTable", kSegmentTableUnit, segmentTexture_);
  if (frame.usesPreintegrationTable()) {
    bind("uPreintegrationTable", kPreintegrationTableUnit, preintegrationTexture_);
    glUniform1f(loc("uPreLo"), float(preintegration_.lo));
    glUniform1f(loc("uPreHi"), float(preintegration_.hi));
    glUniform1f(loc("uPreSize"), float(preintegration_.size));
  }
  if (frame.usesLightVolume()) {
    bind("uLightVolume", kLightVolumeUnit, lightVolume_);
    glUniform3fv(loc("uLightVolumeSize"), 1, glm::value_ptr(glm::vec3(lightVolumeTexels_)));
  }
  std::sort(boundSamplers_.begin(), boundSamplers_.end());

  frameMs_ = drawIntoTarget(frame);
  gl::checkError("draw");
  if (countsLoopIterations(frame)) checkLoopIterations();
}

// The deferred walk (Frame::defersBlend) can take two loop iterations per segment, one in
// each of its loops; the segments are the box diagonal / step and 2 more.
double Raycaster::minimumStep(const Frame& frame) const {
  if (!context_.isSoftware()) return 0.0;
  double iterationsPerSegment = frame.defersBlend() ? 2.0 : 1.0;
  return boxDiagonal_ / (65535.0 / iterationsPerSegment - 3.0);
}

// The uniforms of the frame's camera, volume, TF, step, shading, cropping and lights: the
// fragment program's, and the light volume's compute program's (a location the compiler
// dropped is -1, which GL ignores).
void Raycaster::setUniforms(GLuint prog, const Frame& frame) {
  const RenderSettings& settings = frame.settings();
  const Camera& camera = frame.camera();
  const double step = frame.step();
  double segments = std::ceil(boxDiagonal_ / step) + 2;
  auto loc = [&](const char* name) { return glGetUniformLocation(prog, name); };
  auto vec3 = [](const glm::dvec3& v) { return glm::vec3(v); };
  glUniform3fv(loc("uEye"), 1, glm::value_ptr(vec3(camera.position)));
  glUniform3fv(loc("uForward"), 1, glm::value_ptr(vec3(camera.forward())));
  glUniform3fv(loc("uRight"), 1, glm::value_ptr(vec3(camera.right())));
  glUniform3fv(loc("uUp"), 1, glm::value_ptr(vec3(camera.up())));
  glUniform1f(loc("uTanHalfAngle"), float(std::tan(glm::radians(camera.viewAngle) * 0.5)));
  glUniform1f(loc("uParallelScale"), float(camera.parallelScale));
  glUniform2f(loc("uImageSize"), float(settings.width), float(settings.height));
  glm::mat4 indexFromWorld(indexFromWorld_);
  glUniformMatrix4fv(loc("uIndexFromWorld"), 1, GL_FALSE, glm::value_ptr(indexFromWorld));
  glUniform3f(loc("uDims"), float(dims_.x), float(dims_.y), float(dims_.z));
  glUniform1f(loc("uValueScale"), float(valueScale_));
  glUniform1f(loc("uValueOffset"), float(valueOffset_));
  glUniform1f(loc("uTableLo"), float(tableLo_));
  glUniform1f(loc("uTableHi"), float(tableHi_));
  glUniform1f(loc("uTableSize"), float(tableSize_));
  glUniform1f(loc("uUnitDistance"), float(unitDistance_));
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
  glUniform1f(loc("uGradientThreshold"), float(gradientThreshold_));
  if (frame.usesGradientVolume())
    glUniform1f(loc("uGradientVolumeScale"), float(gradientVolumeScale_));
  glm::mat3 gradientMatrix(worldFromIndexGradient_);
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
  if (frame.usesEmptySpaceSkipping()) {
    bool extremum = frame.skipsByExtremum();
    const BrickGrid& grid = extremum ? fineBricks_ : bricks_;
    glUniform3f(loc("uBrickSize"), float(grid.edge), float(grid.edge), float(grid.edge));
    glUniform3f(loc("uBrickCount"), float(grid.count.x), float(grid.count.y), float(grid.count.z));
    // MIP / MinIP (shaders/lib/extremum.glsl): the extremum starts at the TF's flat end,
    // and a brick's range is widened by what the texture's quantisation can add.
    if (extremum) {
      double start = settings.blend == Blend::mip ? tableFlatEnds_.low : tableFlatEnds_.high;
      glUniform1f(loc("uExtremumStart"), float(start));
      glUniform1f(loc("uSkipMargin"), float(quantisationError_ + 1e-6 * (volumeMax_ - volumeMin_)));
    }
  }
  if (settings.model == OpticalModel::absorptionOnly)
    glUniform1i(loc("uTinted"), frame.tf().isGrey() ? 0 : 1);
  if (settings.model == OpticalModel::singleScattering) setScatteringUniforms(prog, frame);
}

Image Raycaster::render(const Frame& frame) {
  draw(frame);
  const RenderSettings& settings = frame.settings();
  glBindFramebuffer(GL_FRAMEBUFFER, target_.id());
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
