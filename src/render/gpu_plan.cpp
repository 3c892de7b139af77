#include "render/gpu_plan.hpp"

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

}  // namespace volray
