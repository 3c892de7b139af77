// `--max-error E`: the cheapest step and classification whose image is within E of the
// exact integral (CONTRACT §9), chosen by an a-posteriori estimate.
//
// The estimate (Richardson extrapolation with the order measured, not assumed): probe
// images of the same camera at 1/8 of the resolution per axis, at least 32 (a regular subset of the
// rays, so their RMSE estimates the full image's) are rendered at steps h_k = h_0 / 2^k.
// If the error of I_k against the exact image behaves as C h_k^p, then
//   D_k = RMSE(I_k - I_{k+1}) = C h_k^p (1 - 2^-p),  p = log2(D_k / D_{k+1}),
// and the error of I_{k+1} is D_{k+1} 2^-p / (1 - 2^-p) too. The order is the smaller of
// the last two measured (at most 1 while only one is known), which only makes estimates
// larger. The probes go on until a step's estimate is a quarter of E; then the estimate
// of each step k is RMSE(I_k - I_K) + the finest probe K's own estimate (an upper bound
// by the triangle inequality, tight when K is much finer than k; the RMSE is taken at the
// upper end of its probe-sampling uncertainty, + 2 standard errors). Between the coarsest
// step that meets E and the next coarser one, the step where the estimates cross E (by
// log-log interpolation) is probed and estimated too. The cheapest step
// and classification whose estimate meets E wins: cost = segments (1 / step) times the
// mode's time per segment relative to post-interpolative (a constant measured once, so
// that the choice is the same on every run).
// The standard error assumes the probe's pixels sample the image's errors; when the chosen
// estimate's squared differences sit on fewer than 32 effective pixels ((sum e)^2 / sum e^2)
// the search is repeated at twice the probe resolution per axis (at most three rounds).
// Every probe is then checked against the truth on its rays: the CPU reference integral of
// the probe's frame (core/reference.hpp, to E / 16 a pixel; its cost is that of a few
// probes). A setting is chosen only when both its estimate and its check meet E; where none
// does, finer post-interpolative steps are probed and checked until one does, and failing
// that the setting nearest the truth is chosen and reported as not met. Richardson alone
// reads two equal probes as converged: an isosurface's hits, or a thin feature both miss.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "core/frame.hpp"
#include "core/image.hpp"

namespace volray {

struct AccuracyTrial {
  Classification classification = Classification::post;
  double step = 0;         // mm
  double ms = 0;           // the probe's frame time
  double difference = -1;  // RMSE to the next finer probe (-1: not yet known)
  double order = 0;        // measured convergence order at this step (0: not yet known)
  double estimate = -1;    // estimated RMSE against the exact image (-1: not yet known)
  // Over how many of the probe's pixels the estimate's differences are spread (0: none).
  double effectivePixels = 0;
  // The RMSE to the CPU reference of the probe's rays (upper bound, + 2 standard errors,
  // + the reference's tolerance; -1: not checked), and over how many pixels it is spread.
  double referenceBound = -1;
  double referenceEffectivePixels = 0;
};

struct AccuracyChoice {
  bool met = false;         // false: no probed setting reached E (the finest one is chosen)
  RenderSettings settings;  // the frame's settings with the chosen step and classification
  // The chosen setting's estimated RMSE: the larger of the Richardson estimate and the
  // check against the reference on the probe's rays (referenceBound).
  double estimate = 0;
  double referenceBound = 0;
  double referenceTolerance = 0;  // of the reference the probes were checked against
  double order = 0;
  double probeMs = 0;  // frame time spent on probes
  // Pre-integrated over post-interpolative time per segment (the cost model: segments,
  // 1 / step, times this for pre-integration).
  double preintegrationCost = 1;
  int probeWidth = 0, probeHeight = 0;  // of the last round
  int probeRounds = 1;         // searches run: each round doubles the probe's resolution per axis
  double effectivePixels = 0;  // of the chosen setting's estimate (AccuracyTrial)
  std::vector<AccuracyTrial> trials;
  Json toJson() const;
};

// What the search asks of a renderer: the image and frame time of a probe frame.
struct ProbeImage {
  Image image;
  double ms = 0;
};
using RenderProbe = std::function<ProbeImage(const Frame&)>;
// The truth on a probe's rays: the exact image of the probe's frame, to `tolerance` a pixel.
// Empty: the CPU reference (core/reference.hpp); the search's own tests give a known one.
using TruthProbe = std::function<Image(const Frame&, double tolerance)>;

// RMSE over pixels and RGB of a - b (images of one size).
double rmseRgb(const Image& a, const Image& b);

// The settings of `frame` with its step and classification chosen for `maxError`:
// post-interpolative and pre-integrated classification are probed from a step of four
// voxels down to 1/64 voxel (fewer where `minStep` forbids: the renderer's own bound).
AccuracyChoice chooseForMaxError(const Frame& frame, const Volume& volume, double maxError,
                                 const RenderProbe& probe, double minStep = 0,
                                 const TruthProbe& truth = {});

}  // namespace volray
