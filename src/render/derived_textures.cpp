// The textures derived from the volume and its TF: the one table of them (kDerivedKinds),
// walked to build what a frame's plan uses, to bind it, to list what exists and to drop
// what a new TF invalidates; and each one's key and build. The light volume's are in
// render/lighting.cpp. Adding a derived texture: a Derived value, a GpuPlan flag, a
// texture unit, a row here, a key and a build (docs/architecture.md).
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <glm/gtc/type_ptr.hpp>

#include "core/error.hpp"
#include "render/bindings.hpp"
#include "render/embedded_shaders.hpp"
#include "render/raycaster.hpp"

namespace volray {

namespace {

// A double as a key's text, every bit kept (std::to_string rounds to 6 decimals).
std::string exact(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%a", x);
  return text;
}

// The compute programs get the texture units as defines (render/bindings.hpp), as
// the fragment variants do through shaderVariant.
ShaderSource assembleCompute(const std::string& entry, Defines defines) {
  for (auto& d : bindingDefines()) defines.push_back(d);
  return assembleShader(entry, defines, embeddedShaderFile);
}

}  // namespace

const std::array<Raycaster::DerivedKind, kDerivedCount> Raycaster::kDerivedKinds = {{
    {Derived::classifiedVolume, "uClassifiedVolume", kClassifiedVolumeUnit,
     &GpuPlan::classifiedVolume, true, &Raycaster::classifiedVolumeKey,
     &Raycaster::buildClassifiedVolume},
    {Derived::gradientVolume, "uGradientVolume", kGradientVolumeUnit, &GpuPlan::gradientVolume,
     false, &Raycaster::gradientVolumeKey, &Raycaster::buildGradientVolume},
    {Derived::bricks, "uBricks", kBricksUnit, &GpuPlan::emptySpaceSkipping, true,
     &Raycaster::bricksKey, &Raycaster::buildBricks},
    {Derived::preintegrationTable, "uPreintegrationTable", kPreintegrationTableUnit,
     &GpuPlan::preintegrationTable, true, &Raycaster::preintegrationTableKey,
     &Raycaster::buildPreintegrationTable},
    {Derived::segmentTable, "uSegmentTable", kSegmentTableUnit, &GpuPlan::segmentTable, true,
     &Raycaster::segmentTableKey, &Raycaster::buildSegmentTable},
    {Derived::lightVolume, "uLightVolume", kLightVolumeUnit, &GpuPlan::lightVolume, true,
     &Raycaster::lightVolumeKey, &Raycaster::buildLightVolume},
}};

void Raycaster::setTransferFunction(const TransferFunction& tf, int tableSize) {
  volume_.setTransferTable(tf, tableSize);
  for (const DerivedKind& kind : kDerivedKinds)
    if (kind.followsTf) volume_[kind.id] = {};
}

// In the table's order (the light volume skips by the brick texture built before it).
void Raycaster::ensureDerived(const Frame& frame, const GpuPlan& plan) {
  lightVolumeMs_ = 0;
  for (const DerivedKind& kind : kDerivedKinds) {
    if (!(plan.*kind.used)) continue;
    DerivedTexture& d = volume_[kind.id];
    std::string key = (this->*kind.key)(frame, plan);
    if (d.texture && d.key == key) continue;
    d = {};  // the old texture's memory goes before the new one is made
    d.texture = (this->*kind.build)(frame, plan);
    d.key = key;
  }
}

// The samplers' units are fixed in the shaders (layout(binding), render/bindings.hpp).
void Raycaster::bindTextures(const GpuPlan& plan) {
  boundSamplers_.clear();
  auto bind = [&](const char* sampler, int unit, const gl::Texture& texture) {
    glBindTextureUnit(GLuint(unit), texture.id());
    boundSamplers_.emplace_back(sampler);
  };
  bind("uVolume", kVolumeUnit, volume_.texture);
  bind("uTransferTable", kTransferTableUnit, volume_.table.texture);
  if (plan.validityMask) bind("uValidity", kValidityUnit, volume_.validity);
  for (const DerivedKind& kind : kDerivedKinds)
    if (plan.*kind.used) bind(kind.sampler, kind.unit, volume_[kind.id].texture);
  std::sort(boundSamplers_.begin(), boundSamplers_.end());
}

std::vector<std::string> Raycaster::derivedTextures() const {
  std::vector<std::string> names;
  for (const DerivedKind& kind : kDerivedKinds)
    if (volume_[kind.id].texture) names.emplace_back(kind.sampler);
  std::sort(names.begin(), names.end());
  return names;
}

// --- the pre-classified volume: (c, a) per voxel (CONTRACT §5, pre-interpolative) -------

std::string Raycaster::classifiedVolumeKey(const Frame&, const GpuPlan&) const {
  return "classified";  // the volume and the TF, whose change drops it
}

gl::Texture Raycaster::buildClassifiedVolume(const Frame& frame, const GpuPlan& plan) {
  GLuint prog = cachedProgram("compute classify_voxels", [] {
    return compileComputeProgram(assembleCompute("classify_voxels.comp", {}));
  });
  const VolumeGeometry& g = volume_.geometry;
  const TransferTable& t = volume_.table;
  // RGBA16F: half the memory of RGBA32F for a legacy comparison mode; opacities within
  // 2^-11 of 1 round to 1 (opaque).
  gl::Texture texture = gl::create3dTexture(GL_RGBA16F, g.dims);
  glUseProgram(prog);
  setUniforms(frame, plan);  // the volume's and the TF's blocks
  glBindImageTexture(0, texture.id(), 0, GL_TRUE, 0, GL_WRITE_ONLY, GL_RGBA16F);
  glBindTextureUnit(kVolumeUnit, volume_.texture.id());
  glBindTextureUnit(kTransferTableUnit, t.texture.id());
  glDispatchCompute((g.dims.x + 7) / 8, (g.dims.y + 7) / 8, g.dims.z);
  glMemoryBarrier(GL_TEXTURE_FETCH_BARRIER_BIT);
  gl::checkError("voxel classification");
  return texture;
}

// --- the gradient volume: world grad f per voxel, and f with it (GpuPlan) ---------------

std::string Raycaster::gradientVolumeKey(const Frame&, const GpuPlan& plan) const {
  return std::string(toString(plan.gradientVolumeSource)) +
         (plan.fieldWithGradient ? " with field" : "");
}

gl::Texture Raycaster::buildGradientVolume(const Frame& frame, const GpuPlan& plan) {
  const std::string sobel = plan.gradientVolumeSource == GradientSource::sobel ? "1" : "0";
  const std::string field = plan.fieldWithGradient ? "1" : "0";
  GLuint prog = cachedProgram("compute compute_gradients SOBEL=" + sobel + " FIELD=" + field, [&] {
    return compileComputeProgram(
        assembleCompute("compute_gradients.comp", {{"SOBEL", sobel}, {"FIELD", field}}));
  });
  const VolumeGeometry& g = volume_.geometry;
  // The gradient alone: RGBA16F, scaled by gradientVolumeScale (half floats keep 3 digits
  // of direction; 8 bytes a voxel). With f: RGBA32F, so that f keeps every digit the volume
  // texture has (16 bytes a voxel).
  GLenum format = plan.fieldWithGradient ? GL_RGBA32F : GL_RGBA16F;
  gl::Texture texture = gl::create3dTexture(format, g.dims);
  glUseProgram(prog);
  setUniforms(frame, plan);  // the volume's block
  glBindImageTexture(0, texture.id(), 0, GL_TRUE, 0, GL_WRITE_ONLY, format);
  glBindTextureUnit(kVolumeUnit, volume_.texture.id());
  glm::mat3 m(g.worldFromIndexGradient / g.gradientVolumeScale);  // stores g / scale
  glUniformMatrix3fv(glGetUniformLocation(prog, "uWorldFromIndexGradient"), 1, GL_FALSE,
                     glm::value_ptr(m));
  glDispatchCompute((g.dims.x + 7) / 8, (g.dims.y + 7) / 8, g.dims.z);
  glMemoryBarrier(GL_TEXTURE_FETCH_BARRIER_BIT);
  gl::checkError("gradient precomputation");
  return texture;
}

// --- the brick texture of empty-space skipping (shaders/lib/skip.glsl) ------------------

// Which values the shader can map to an opacity differs by a table texel (linear
// filtering of the TF table) and, pre-integrated, a table node: the ranges are widened by
// both, and by what a 16-bit texture quantises.
double Raycaster::bricksMargin(const Frame& frame, const GpuPlan& plan) const {
  const VolumeGeometry& g = volume_.geometry;
  const TransferTable& t = volume_.table;
  double margin = (t.hi - t.lo) / std::max(t.size - 1, 1) + g.quantisationError +
                  1e-6 * (g.maxValue - g.minValue);
  if (plan.preintegrationTable) {
    double lo, hi;
    preintegrationRange(t.tf, g.minValue, g.maxValue, lo, hi);
    margin += (hi - lo) / std::max(frame.settings().preintegrationTableSize - 1, 1);
  }
  return margin;
}

// What the blend reads: the isosurface the ranges, MIP / MinIP the fine grid's ranges over
// 2 x 2 x 2 blocks, compositing the leap distances of each octant (0: not empty).
std::string Raycaster::bricksKey(const Frame& frame, const GpuPlan& plan) const {
  std::string key = frame.settings().blend == Blend::isosurface ? std::string("iso")
                    : plan.skipsByExtremum                      ? "extremum"
                                                                : exact(bricksMargin(frame, plan));
  key += frame.settings().interpolation == Interpolation::cubic ? " cubic" : "";
  // The layers' media (their volumes and tables) shape which bricks are empty.
  for (const FrameLayer& l : frame.layers()) {
    key += " layer " + std::to_string(reinterpret_cast<std::uintptr_t>(l.volume.get()));
    if (l.isLabels)
      for (const LabelEntry& e : l.labels.entries)
        key += l.extinction(e) > 0 && l.mode == LabelMode::medium ? "1" : "0";
    else
      key += l.tf.toJson().dump();
  }
  return key;
}

gl::Texture Raycaster::buildBricks(const Frame& frame, const GpuPlan& plan) {
  VolumeBricks& b = volume_.bricks;
  bool cubic = frame.settings().interpolation == Interpolation::cubic;
  bool extremum = plan.skipsByExtremum;
  if (cubic && b.cubic.range.empty()) b.cubic = mergedWithNeighbours(b.coarse);
  if (extremum && b.fine.range.empty()) b.fine = volume_.fineBricksFromTexture();
  if (extremum && (b.extremum.range.empty() || b.extremumCubic != cubic)) {
    b.extremum = mergedWithUpperNeighbours(cubic ? mergedWithNeighbours(b.fine) : b.fine);
    b.extremumCubic = cubic;
  }
  const BrickGrid& grid = extremum ? b.extremum : cubic ? b.cubic : b.coarse;
  gl::Texture texture = gl::createTexture(GL_TEXTURE_3D);
  GLuint t = texture.id();
  const glm::ivec3& n = grid.count;
  if (!plan.skipsByLeapDistance) {
    glTextureStorage3D(t, 1, GL_RG32F, n.x, n.y, n.z);
    glTextureSubImage3D(t, 0, 0, 0, 0, n.x, n.y, n.z, GL_RG, GL_FLOAT, grid.range.data());
  } else {
    std::vector<std::uint8_t> empty =
        emptyBricks(grid, volume_.table.tf, bricksMargin(frame, plan));
    // With several volumes a brick is empty where every one is (CONTRACT §12).
    for (std::size_t k = 0; k < frame.layers().size(); ++k) {
      const LayerGpu& l = layers_[k];
      double margin = (l.tableHi - l.tableLo) / std::max(l.tableSize - 1, 1);
      std::vector<std::uint8_t> reached = layerOccupancy(
          frame.layers()[k], volume_.geometry.indexFromWorld, grid.edge, grid.count, margin);
      for (std::size_t q = 0; q < empty.size(); ++q) empty[q] &= reached[q] ^ 1;
    }
    // The eight octants' distances stacked along z (lib/skip.glsl: brickAt), made and
    // uploaded one at a time (an eighth of them held). Half floats hold them exactly (whole
    // numbers up to kLargestLeapDistance = 2048) in half the memory of R32F.
    glTextureStorage3D(t, 1, GL_R16F, n.x, n.y, 8 * n.z);
    for (int o = 0; o < 8; ++o) {
      std::vector<float> leap = octantLeapDistances(empty, grid.count, o);
      glTextureSubImage3D(t, 0, 0, 0, o * n.z, n.x, n.y, n.z, GL_RED, GL_FLOAT, leap.data());
    }
  }
  glTextureParameteri(t, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTextureParameteri(t, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  for (GLenum wrap : {GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T, GL_TEXTURE_WRAP_R})
    glTextureParameteri(t, wrap, GL_CLAMP_TO_EDGE);  // read at cell centres (lib/skip.glsl)
  gl::checkError("brick grid upload");
  return texture;
}

// --- the pre-integration table (CONTRACT §5, core/preintegration.hpp) -------------------

std::string Raycaster::preintegrationTableKey(const Frame& frame, const GpuPlan&) const {
  const RenderSettings& s = frame.settings();
  return std::to_string(s.preintegrationTableSize) + " " + exact(frame.step()) + " " +
         toString(s.preintegrationMethod);
}

gl::Texture Raycaster::buildPreintegrationTable(const Frame& frame, const GpuPlan&) {
  const RenderSettings& s = frame.settings();
  const VolumeGeometry& g = volume_.geometry;
  double lo, hi;
  preintegrationRange(volume_.table.tf, g.minValue, g.maxValue, lo, hi);
  PreintegrationTable p = volray::buildPreintegrationTable(
      volume_.table.tf, lo, hi, s.preintegrationTableSize, frame.step(), s.preintegrationMethod);
  volume_.derivedShape.preintegrationLo = p.lo;
  volume_.derivedShape.preintegrationHi = p.hi;
  volume_.derivedShape.preintegrationSize = p.size;
  int n = p.size;
  // RGBA32F: alpha of thin segments of faint tissue is ~1e-5; half floats would keep
  // only ~3 significant digits of it, and the table is small (n^2 texels).
  gl::Texture texture = gl::createTexture(GL_TEXTURE_2D);
  GLuint t = texture.id();
  glTextureStorage2D(t, 1, GL_RGBA32F, n, n);
  glTextureSubImage2D(t, 0, 0, 0, n, n, GL_RGBA, GL_FLOAT, p.entries.data());
  glTextureParameteri(t, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTextureParameteri(t, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTextureParameteri(t, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTextureParameteri(t, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  gl::checkError("pre-integration table upload");
  return texture;
}

// --- the segment table: the TF corrected for a segment of length d (CONTRACT §5) --------

// Rebuilt for every new step (the viewer alternates two): 4096 texels, well under a ms.
std::string Raycaster::segmentTableKey(const Frame& frame, const GpuPlan&) const {
  return exact(frame.step());
}

gl::Texture Raycaster::buildSegmentTable(const Frame& frame, const GpuPlan&) {
  const TransferTable& t = volume_.table;
  gl::Texture texture = createTableTexture(t.tf.segmentTable(t.size, t.lo, t.hi, frame.step()));
  gl::checkError("segment table upload");
  return texture;
}

}  // namespace volray
