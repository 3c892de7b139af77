#include "render/uniforms.hpp"

#include <algorithm>
#include <cmath>
#include <glm/gtx/matrix_operation.hpp>

namespace volray {

namespace {

glm::vec3 vec3(const glm::dvec3& v) {
  return glm::vec3(v);
}

// The loop bound of a walk of segments of `step` mm, as the shader's int holds it.
int segmentBound(const VolumeGeometry& g, double step) {
  return int(std::min(g.segmentsAlongDiagonal(step), 2.0e9));
}

}  // namespace

CameraUniforms cameraUniforms(const Frame& frame) {
  const Camera& camera = frame.camera();
  CameraUniforms u{};
  u.eye = vec3(camera.position);
  u.forward = vec3(camera.forward());
  u.right = vec3(camera.right());
  u.up = vec3(camera.up());
  u.tanHalfAngle = float(std::tan(glm::radians(camera.viewAngle) * 0.5));
  u.parallelScale = float(camera.parallelScale);
  u.background = vec3(frame.settings().background);
  u.imageSize = glm::vec2(frame.width(), frame.height());
  return u;
}

VolumeUniforms volumeUniforms(const VolumeGeometry& g) {
  VolumeUniforms u{};
  u.indexFromWorld = glm::mat4(g.indexFromWorld);
  glm::mat3 m(g.worldFromIndexGradient);
  u.worldFromIndexGradient =
      glm::mat3x4(glm::vec4(m[0], 0), glm::vec4(m[1], 0), glm::vec4(m[2], 0));
  u.dims = glm::vec3(g.dims);
  u.valueScale = float(g.valueScale);
  u.valueOffset = float(g.valueOffset);
  u.gradientVolumeScale = float(g.gradientVolumeScale);
  u.gradientThreshold = float(g.gradientThreshold);
  return u;
}

TransferUniforms transferUniforms(const Frame& frame, const VolumeGpu& volume) {
  const TransferTable& t = volume.table;
  const DerivedShape& d = volume.derivedShape;
  TransferUniforms u{};
  u.tableLo = float(t.lo);
  u.tableHi = float(t.hi);
  u.tableSize = float(t.size);
  u.unitDistance = float(t.unitDistance);
  u.preintegrationLo = float(d.preintegrationLo);
  u.preintegrationHi = float(d.preintegrationHi);
  u.preintegrationSize = float(d.preintegrationSize);
  u.tinted = frame.tf().isGrey() ? 0 : 1;
  return u;
}

BlendUniforms blendUniforms(const Frame& frame, const VolumeGeometry& g) {
  const RenderSettings& s = frame.settings();
  BlendUniforms u{};
  u.step = float(frame.step());
  u.maxSegments = segmentBound(g, frame.step());
  u.termination = float(s.termination);
  u.isoValue = float(s.iso.value_or(0.0));
  if (s.gradientOpacity) {
    u.gradientOpacityLow = float(s.gradientOpacity->x);
    u.gradientOpacityHigh = float(s.gradientOpacity->y);
  }
  return u;
}

CropUniforms cropUniforms(const Frame& frame) {
  const RenderSettings& s = frame.settings();
  CropUniforms u{};
  if (s.crop) {
    u.cropLo = vec3(s.crop->lo);
    u.cropHi = vec3(s.crop->hi);
  }
  if (s.clipPlane) {
    u.clipOrigin = vec3(s.clipPlane->origin);
    u.clipNormal = vec3(s.clipPlane->normal);
  }
  return u;
}

ShadingUniforms shadingUniforms(const Frame& frame, const VolumeGeometry& g) {
  const Shading& sh = frame.settings().shading;
  ShadingUniforms u{};
  u.ambient = float(sh.ambient);
  u.diffuse = float(sh.diffuse);
  u.specular = float(sh.specular);
  u.shininess = float(sh.shininess);
  u.roughness = float(sh.roughness);
  u.fresnelF0 = float(sh.fresnelF0);
  // The headlight: from the focal point toward the camera, the same for every pixel.
  u.lightDirection = vec3(glm::normalize(sh.lightDirection.value_or(-frame.camera().forward())));
  u.lightColor = vec3(sh.lightColor);
  if (frame.settings().model == OpticalModel::singleScattering) {
    // The surface shading's light (lib/scattering.glsl blends it in): the first light, a
    // point light's direction taken from the box's centre.
    const Light first = frame.lights().front();
    glm::dvec3 centre =
        glm::dvec3(g.worldFromIndex * glm::dvec4(glm::dvec3(g.dims - 1) * 0.5, 1.0));
    glm::dvec3 toward = first.direction ? *first.direction : *first.position - centre;
    if (glm::length(toward) > 0) toward = glm::normalize(toward);
    u.lightDirection = vec3(toward);
    u.lightColor = vec3(first.color);
  }
  return u;
}

SkipUniforms skipUniforms(const Frame& frame, const GpuPlan& plan, const VolumeGpu& volume) {
  const VolumeGeometry& g = volume.geometry;
  // MIP / MinIP ask the fine grid's blocks (lib/extremum.glsl); the others the coarse grid.
  const int edge = plan.skipsByExtremum ? kExtremumBrickVoxels : kBrickVoxels;
  SkipUniforms u{};
  u.brickSize = glm::vec3(float(edge));
  u.brickCount = glm::vec3(brickCount(g.dims, edge));
  // MIP / MinIP (shaders/lib/extremum.glsl): the extremum starts at the TF's flat end, and
  // a brick's range is widened by what the texture's quantisation can add.
  const TableFlatEnds& ends = volume.table.flatEnds;
  u.extremumStart = float(frame.settings().blend == Blend::mip ? ends.low : ends.high);
  u.skipMargin = float(g.quantisationError + 1e-6 * (g.maxValue - g.minValue));
  return u;
}

ScatteringUniforms scatteringUniforms(const Frame& frame, const VolumeGpu& volume,
                                      double shadowStepMm) {
  const Scattering& s = frame.settings().scattering;
  const VolumeGeometry& g = volume.geometry;
  ScatteringUniforms u{};
  std::vector<Light> lights = frame.lights();
  for (std::size_t l = 0; l < lights.size() && l < std::size_t(kMaxLights); ++l) {
    const Light& light = lights[l];
    u.lightPlacement[l] = light.direction ? glm::vec4(glm::vec3(*light.direction), 0.0f)
                                          : glm::vec4(glm::vec3(*light.position), 1.0f);
    u.lightRadiance[l] = glm::vec4(glm::vec3(light.color * light.intensity), 0.0f);
  }
  u.lightVolumeSize = glm::vec3(volume.derivedShape.lightVolumeTexels);
  u.lightMinDistance2 = float(g.smallestSpacing * g.smallestSpacing);
  u.albedo = float(s.albedo);
  u.surfaceWeight = float(s.surfaceWeight);
  u.phaseG = float(s.phase.g);
  u.phaseG2 = float(s.phase.g2);
  u.phaseWeight = float(s.phase.weight);
  u.shadowStep = float(shadowStepMm);
  u.maxShadowSegments = segmentBound(g, shadowStepMm);
  u.shadowTermination = float(frame.settings().termination);
  return u;
}

LayersUniforms layersUniforms(const Frame& frame, const std::array<LayerGpu, kMaxLayers>& gpu) {
  LayersUniforms u{};
  for (std::size_t k = 0; k < frame.layers().size(); ++k) {
    const Volume& v = *frame.layers()[k].volume;
    LayerUniforms& l = u.layers[k];
    l.indexFromWorld = glm::mat4(glm::inverse(v.worldFromIndexMatrix()));
    glm::mat3 m(v.direction * glm::dmat3(glm::diagonal3x3(1.0 / v.spacing)));
    l.worldFromIndexGradient =
        glm::mat3x4(glm::vec4(m[0], 0), glm::vec4(m[1], 0), glm::vec4(m[2], 0));
    l.dims = glm::vec3(v.dims);
    l.valueScale = 1;
    l.valueOffset = 0;
    l.tableLo = float(gpu[k].tableLo);
    l.tableHi = float(gpu[k].tableHi);
    l.tableSize = float(gpu[k].tableSize);
    double range = frame.layers()[k].isLabels ? 1.0 : double(v.maxValue) - v.minValue;
    l.gradientThreshold = float(1e-6 * range / v.smallestSpacing());
  }
  return u;
}

}  // namespace volray
