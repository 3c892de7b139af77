// The CPU reference integrator: CONTRACT §2-§4 computed to a known tolerance, in double
// precision, for the same Volume, TF, Camera and RenderSettings as the GPU path.
//
// Along each ray the span inside the box is cut at the voxel-cell faces (within a cell the
// trilinear field along a line is a cubic in t, so each piece is smooth), and each piece is
// integrated by adaptive subdivision: a slab of constant extinction at its midpoint is
// compared with its two halves; where they differ by more than the piece's share of the
// tolerance (proportional to its length), both halves are subdivided again. The sum of
// the accepted differences, weighted by the transmittance in front of them, is the
// pixel's error estimate (an over-estimate: the accepted halves are ~3x closer to the
// truth than the difference says).
#pragma once

#include <functional>

#include "core/camera.hpp"
#include "core/frame.hpp"
#include "core/image.hpp"
#include "core/volume.hpp"

namespace volray {

struct ReferenceOptions {
  double tolerance = 1e-4;  // per pixel, on every channel and alpha
  int threads = 0;          // 0: all cores
  // Called with the share of rows done, from one thread at a time.
  std::function<void(double)> progress;
};

struct ReferenceResult {
  Image image;          // as the GPU path's: (L.rgb, alpha), background included
  Image errorEstimate;  // per pixel, in .r
  double maxErrorEstimate = 0;
  double meanErrorEstimate = 0;
};

// Supports every classification (post and pre-integrated have one truth, the integral of
// CONTRACT §2; pre-interpolative is its own continuous model: (c, a) of the voxels
// interpolated), every reconstruction, shading model and blend mode. Early termination
// and jitter do not apply: the reference integrates until T < tolerance / 100.
// Throws unless tolerance >= 1e-7 (double precision leaves no room below it within a
// bounded time) and threads is in [0, 256]; the commands call it before reading any file.
void checkReferenceOptions(const ReferenceOptions& options);

ReferenceResult renderReference(const Volume& volume, const Frame& frame,
                                const ReferenceOptions& options = {});

}  // namespace volray
