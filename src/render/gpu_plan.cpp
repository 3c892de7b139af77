#include "render/gpu_plan.hpp"

#include <cmath>

namespace volray {

namespace {

// The frames shaders/lib/composite.glsl draws: segments classified, then blended front to
// back (emission-only and absorption-only have blend files of their own).
bool compositesSegments(const RenderSettings& s) {
  return s.blend == Blend::composite &&
         (s.model == OpticalModel::emissionAbsorption || s.model == OpticalModel::singleScattering);
}

}  // namespace

GpuPlan plan(const Frame& frame, std::size_t voxelCount) {
  const RenderSettings& r = frame.settings();
  GpuPlan p;
  p.validityMask = frame.masked();
  // Central differences of the trilinear field, one voxel apart, are the trilinear
  // interpolation of the voxels' central differences: along x, with x = i + a,
  //   f(x + 1) - f(x - 1) = (1 - a) (v[i+1] - v[i-1]) + a (v[i+2] - v[i]),
  // and the other axes' weights are common to both samples (at a face, clamp-to-edge gives
  // v[-1] = v[0] in both). So one texel fetch gives the gradient that six samples would
  // (CONTRACT §3), and f with it where the walk samples f at the point it shades: a
  // post-interpolative segment's midpoint (pre-interpolative and pre-integrated classify
  // elsewhere, the isosurface shades at its refined crossing).
  p.fieldWithGradient = frame.usesGradient() && r.gradient != GradientSource::sobel &&
                        r.interpolation == Interpolation::linear && !frame.masked() &&
                        voxelCount <= kFieldWithGradientVoxels;
  p.samplesFieldWithGradient = p.fieldWithGradient && r.blend == Blend::composite &&
                               r.model == OpticalModel::emissionAbsorption &&
                               r.classification == Classification::post;
  p.gradientVolume =
      frame.usesGradient() && (r.gradient != GradientSource::central || p.fieldWithGradient);
  p.gradientVolumeSource =
      r.gradient == GradientSource::sobel ? GradientSource::sobel : GradientSource::precomputed;
  p.classifiedVolume = r.classification == Classification::pre;
  p.preintegrationTable = r.classification == Classification::preintegrated;
  p.segmentTable = compositesSegments(r) && r.classification == Classification::post;
  p.earlyTermination = r.blend == Blend::composite && r.termination > 0;
  // The field with its gradient makes a segment's normal free: nothing costly to defer.
  p.defersBlend = compositesSegments(r) && !p.samplesFieldWithGradient &&
                  (frame.usesGradient() || r.model == OpticalModel::singleScattering);
  // With several volumes (CONTRACT §12) a segment the first volume's TF makes empty may
  // hold another's medium: the deferred walk asks the layers before it passes one
  // (raycast.frag), and skipping passes only the bricks empty in every volume
  // (Raycaster::buildBricks).
  p.emptySpaceSkipping = r.skipEmpty;
  p.skipsByExtremum = p.emptySpaceSkipping && isExtremum(r.blend);
  p.skipsByLeapDistance =
      p.emptySpaceSkipping && !isExtremum(r.blend) && r.blend != Blend::isosurface;
  p.lightVolume = r.model == OpticalModel::singleScattering &&
                  r.scattering.shadows == ShadowMethod::lightVolume;
  return p;
}

GpuPlan planOnGrid(const Frame& frame, std::size_t voxelCount, glm::ivec3 dims,
                   const glm::dmat4& indexFromWorld) {
  GpuPlan p = plan(frame, voxelCount);
  for (std::size_t k = 0; k < frame.layers().size() && k < p.layerOnFirstGrid.size(); ++k) {
    const Volume& v = *frame.layers()[k].volume;
    glm::dmat4 own = glm::inverse(v.worldFromIndexMatrix());
    bool same = v.dims == dims;
    for (int c = 0; c < 4 && same; ++c)
      for (int r = 0; r < 4 && same; ++r)
        same = std::abs(own[c][r] - indexFromWorld[c][r]) <= 1e-9 * (1 + std::abs(own[c][r]));
    p.layerOnFirstGrid[k] = same;
  }
  return p;
}

}  // namespace volray
