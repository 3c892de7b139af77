#include "core/accuracy.hpp"

#include <algorithm>
#include <cmath>
#include <functional>

#include "core/reference.hpp"

namespace volray {

// An upper bound of the RMSE of the whole image from the probe's pixels: the mean squared
// difference plus twice its standard error (the probe is a sample of the image's rays).
// `effectivePixels`: how many pixels the squared differences are spread over,
// (sum e)^2 / sum e^2 (n when all are equal, 1 when one pixel holds them all).
double rmseUpperBound(const Image& a, const Image& b, double* effectivePixels = nullptr) {
  std::size_t n = std::min(a.pixels.size(), b.pixels.size());
  if (effectivePixels) *effectivePixels = double(n);
  if (n < 2) return rmseRgb(a, b);
  double sum = 0, sumSquares = 0;
  for (std::size_t p = 0; p < n; ++p) {
    double e = 0;
    for (int c = 0; c < 3; ++c) {
      double d = double(a.pixels[p][c]) - double(b.pixels[p][c]);
      e += d * d / 3;
    }
    sum += e;
    sumSquares += e * e;
  }
  if (effectivePixels && sumSquares > 0) *effectivePixels = sum * sum / sumSquares;
  double mean = sum / n;
  double variance = std::max(sumSquares / n - mean * mean, 0.0) * n / (n - 1);
  return std::sqrt(mean + 2 * std::sqrt(variance / n));
}

double rmseRgb(const Image& a, const Image& b) {
  double sum = 0;
  std::size_t n = std::min(a.pixels.size(), b.pixels.size());
  for (std::size_t p = 0; p < n; ++p)
    for (int c = 0; c < 3; ++c) {
      double d = double(a.pixels[p][c]) - double(b.pixels[p][c]);
      sum += d * d;
    }
  return n ? std::sqrt(sum / double(3 * n)) : 0.0;
}

Json AccuracyChoice::toJson() const {
  Json t = Json::array();
  for (const AccuracyTrial& trial : trials) {
    Json j = {{"classification", toString(trial.classification)},
              {"step_mm", trial.step},
              {"probe_ms", trial.ms}};
    if (trial.estimate >= 0) j["estimated_rmse"] = trial.estimate;
    if (trial.order > 0) j["order"] = trial.order;
    if (trial.effectivePixels > 0) j["effective_pixels"] = trial.effectivePixels;
    if (trial.referenceBound >= 0) j["reference_rmse_bound"] = trial.referenceBound;
    t.push_back(j);
  }
  return {{"met", met},
          {"classification", toString(settings.classification)},
          {"step_mm", settings.step ? settings.step->value : 0.0},
          {"estimated_rmse", estimate},
          {"reference_rmse_bound", referenceBound},
          {"reference_tolerance", referenceTolerance},
          {"order", order},
          {"probe_ms", probeMs},
          {"preintegration_cost", preintegrationCost},
          {"probe_size", {probeWidth, probeHeight}},
          {"probe_rounds", probeRounds},
          {"effective_pixels", effectivePixels},
          {"trials", t}};
}

namespace {

constexpr int kLevels = 9;  // 4 voxels down to 1/64 voxel
// Pre-integrated over post-interpolative time per segment on llvmpipe (CT and MRI, default
// and 40-HU / 8-unit peak TFs, 256^2, 1/4 to 1 voxel; measured 2026-12-20, after the loop
// held one rule per segment, on a noisy machine): unshaded 0.8 to 1.8, median 1.16;
// Blinn-Phong 0.9 to 2.5, median 1.6 (more of its segments are not zero, and each of those
// is shaded). Before that change: 1.8 and 2.0. Blinn-Phong re-measured the same day once
// post-interpolative shaded frames took f with its gradient in one fetch and
// pre-integration its gradient alone from the same texture: 0.96 to 2.29, median 1.71.
constexpr double kPreintegrationCost = 1.2;
constexpr double kPreintegrationCostShaded = 1.7;
// The probe's squared differences must be spread over at least this many pixels for its
// standard error to mean something (about where the mean of a sample is near normal).
constexpr double kMinEffectivePixels = 32;
// 1/8, 1/4, 1/2 of the frame per axis: each round costs four times the one before, and a
// probe of the frame's own size would cost as much as the ladder of full frames.
constexpr int kMaxProbeRounds = 3;

struct Ladder {
  std::vector<AccuracyTrial> trials;
  std::vector<Image> images;  // each trial's probe image
  int accepted = -1;          // index of the coarsest trial whose estimate meets E
};

// A frame's probe at one step (its size, classification and everything else fixed).
using StepProbe = std::function<ProbeImage(double step)>;

// The ladder of one classification as it is climbed: its trials, their images, the orders
// measured on the way, and the order taken for the finest probe's estimate.
struct Climb {
  Ladder ladder;
  std::vector<double> orders;
  double order = 1.0;
};

// The trial of a probe at `step`, its image kept beside it.
void addTrial(Climb& c, Classification mode, double step, ProbeImage probed) {
  AccuracyTrial t;
  t.classification = mode;
  t.step = step;
  t.ms = probed.ms;
  c.ladder.images.push_back(std::move(probed.image));
  c.ladder.trials.push_back(t);
}

// D_{k-2}, D_{k-1}: the order at step k-1, clamped (below 1/2 the extrapolation means
// little, the estimate grows fast; above 4 no scheme here converges); the order taken is
// the smaller of the last two, with only one measured at most first order (a coarse step
// may not yet be in the asymptotic regime: assuming less is safer).
void measureOrder(Climb& c, int k) {
  double d0 = c.ladder.trials[k - 2].difference, d1 = c.ladder.trials[k - 1].difference;
  double measured = (d0 > 0 && d1 > 0) ? std::log2(d0 / d1) : 2.0;
  c.orders.push_back(std::clamp(measured, 0.5, 4.0));
  const std::vector<double>& o = c.orders;
  c.order = o.size() > 1 ? std::min(o[o.size() - 1], o[o.size() - 2]) : std::min(o.back(), 1.0);
  c.ladder.trials[k - 1].order = c.order;
}

// The Richardson tail of the finest probe: D 2^-p / (1 - 2^-p).
double richardsonTail(double difference, double order) {
  return difference * std::pow(2.0, -order) / (1.0 - std::pow(2.0, -order));
}

// Enough reference already: with probe k as the finest, some step meets E, and the next
// coarser one misses it by more than a finer reference could take back (the estimates
// against probe k can fall by at most twice its own tail).
bool stepsMeetingAreSettled(const Climb& c, int k, double maxError) {
  double tailK = richardsonTail(c.ladder.trials[k - 1].difference, c.order);
  int coarsestMeeting = -1;
  for (int j = k - 1; j >= 0; --j)
    if (rmseUpperBound(c.ladder.images[j], c.ladder.images[k]) + tailK <= maxError)
      coarsestMeeting = j;
  return coarsestMeeting >= 0 && coarsestMeeting < k - 1 &&
         (coarsestMeeting == 0 ||
          rmseUpperBound(c.ladder.images[coarsestMeeting - 1], c.ladder.images[k]) - tailK >
              maxError);
}

// Probes from 4 voxels down by halves until the Richardson estimate of a step is a quarter
// of E, or a probe finer than `winningStep` could no longer win, or the steps meeting E
// are settled, or the finest step (and none below `minStep`).
Climb climbSteps(const StepProbe& probeAt, Classification mode, double spacing, double maxError,
                 double minStep, double winningStep) {
  Climb c;
  for (int k = 0; k < kLevels; ++k) {
    double step = 4.0 * spacing / std::pow(2.0, k);
    if (step < minStep) break;
    addTrial(c, mode, step, probeAt(step));
    if (k == 0) continue;
    c.ladder.trials[k - 1].difference = rmseRgb(c.ladder.images[k - 1], c.ladder.images[k]);
    if (k < 2) continue;
    measureOrder(c, k);
    double richardson = c.ladder.trials[k - 1].difference / (1.0 - std::pow(2.0, -c.order));
    if (richardson <= 0.25 * maxError) break;
    if (c.ladder.trials[k - 1].step < 0.25 * winningStep) break;
    if (stepsMeetingAreSettled(c, k, maxError)) break;
  }
  return c;
}

// Each step's estimate: its distance to the finest probe plus that probe's own tail; the
// coarsest meeting E is accepted. Returns the tail.
double estimateAgainstFinest(Climb& c, double maxError) {
  std::vector<AccuracyTrial>& trials = c.ladder.trials;
  const int finest = int(c.ladder.images.size()) - 1;
  double tail = 0;  // none known with one probe
  if (finest > 0) {
    tail = richardsonTail(trials[finest - 1].difference, c.order);
    trials[finest].order = c.order;
  }
  for (int k = finest; k >= 0; --k) {
    AccuracyTrial& t = trials[k];
    t.estimate = (k == finest ? 0.0
                              : rmseUpperBound(c.ladder.images[k], c.ladder.images[finest],
                                               &t.effectivePixels)) +
                 tail;
    if (t.order == 0) t.order = c.order;
    if (finest > 0 && t.estimate <= maxError) c.ladder.accepted = k;  // the coarsest wins
  }
  // The finest probe's estimate is its tail alone: spread as the difference it comes from,
  // the pair (finest - 1, finest) just measured.
  if (finest > 0) trials[finest].effectivePixels = trials[finest - 1].effectivePixels;
  return tail;
}

// Between the accepted step and the next coarser one (which failed), the step where the
// estimate crosses E by log-log interpolation of the two; probed and estimated against the
// same finest probe, and taken when its own estimate meets E. Halving steps alone could
// cost up to twice the time that E needs.
void probeBetween(Climb& c, const StepProbe& probeAt, Classification mode, double maxError,
                  double tail) {
  const int a = c.ladder.accepted, finest = int(c.ladder.images.size()) - 1;
  std::vector<AccuracyTrial>& trials = c.ladder.trials;
  if (!(a > 0 && a < finest && trials[a].estimate > 0)) return;
  double coarse = trials[a - 1].estimate, fine = trials[a].estimate;
  double t = std::log(maxError / fine) / std::log(coarse / fine);  // in [0, 1)
  double step = trials[a].step * std::pow(2.0, std::clamp(t, 0.0, 1.0));
  if (step <= 1.05 * trials[a].step) return;
  ProbeImage probed = probeAt(step);
  AccuracyTrial between;
  between.classification = mode;
  between.step = step;
  between.ms = probed.ms;
  between.order = c.order;
  between.estimate =
      rmseUpperBound(probed.image, c.ladder.images[finest], &between.effectivePixels) + tail;
  trials.push_back(between);
  c.ladder.images.push_back(std::move(probed.image));
  if (between.estimate <= maxError) c.ladder.accepted = int(trials.size()) - 1;
}

// Probes one classification from coarse to fine (climbSteps), then estimates each step
// against the finest probe: its distance to it plus the finest probe's own Richardson
// estimate, by the triangle inequality an upper bound of its error as long as that last
// estimate is one, and within it of the truth (estimateAgainstFinest); then one probe
// between the accepted step and the next coarser (probeBetween). `winningStep`: a probe
// finer than it cannot win (another mode met E at that step more cheaply): the climb stops
// two levels below it, those levels being the reference (a slowly converging mode needs a
// fine one: its Richardson tail is D / (2^p - 1)).
// The frame's probe at one step: its settings at the probe's size, `mode` and `step`.
StepProbe stepProbe(const Frame& frame, const Volume& volume, Classification mode, int width,
                    int height, const RenderProbe& probe) {
  return [&frame, &volume, &probe, mode, width, height](double step) {
    RenderSettings s = frame.settings();
    s.width = width, s.height = height;
    s.classification = mode;
    s.step = StepLength(step);
    return probe(withSettings(frame, s, volume));
  };
}

Ladder climb(const Frame& frame, const Volume& volume, Classification mode, double maxError,
             int width, int height, const RenderProbe& probe, double minStep,
             double winningStep = 0) {
  StepProbe probeAt = stepProbe(frame, volume, mode, width, height, probe);
  Climb c = climbSteps(probeAt, mode, volume.smallestSpacing(), maxError, minStep, winningStep);
  if (c.ladder.images.empty()) return std::move(c.ladder);
  double tail = estimateAgainstFinest(c, maxError);
  probeBetween(c, probeAt, mode, maxError, tail);
  return std::move(c.ladder);
}

// The truth on the probe's rays: the CPU reference (CONTRACT §2-§4, post-interpolative and
// pre-integrated share it) of the probe's frame, to E / 16 a pixel.
struct ProbeTruth {
  Image image;
  double tolerance = 0;
  bool wholeFrame = false;  // the probe is the frame: its RMSE is the image's, no sample
};

ProbeTruth probeTruth(const Frame& frame, const Volume& volume, double maxError, int width,
                      int height, const TruthProbe& given) {
  RenderSettings s = frame.settings();
  s.width = width, s.height = height;
  s.classification = Classification::post;
  ReferenceOptions options;
  options.tolerance = std::max(maxError / 16, 1e-6);
  Frame probe = withSettings(frame, s, volume);
  bool whole = width == frame.width() && height == frame.height();
  if (given) return {given(probe, options.tolerance), options.tolerance, whole};
  return {renderReference(volume, probe, options).image, options.tolerance, whole};
}

// The trial's distance to the truth: an upper bound of the RMSE over the probe's rays (+ 2
// standard errors; the RMSE itself where the probe is the whole frame) plus the
// reference's own tolerance. The Richardson estimate cannot see what no step refinement
// changes between two probes: two equal coarse probes of an isosurface that both miss a
// thin feature read as converged (estimate 0, truth 0.009).
void checkAgainstTruth(AccuracyTrial& t, const Image& image, const ProbeTruth& truth) {
  double bound = rmseUpperBound(image, truth.image, &t.referenceEffectivePixels);
  t.referenceBound = (truth.wholeFrame ? rmseRgb(image, truth.image) : bound) + truth.tolerance;
}

// No probed setting met E against the truth: the post-interpolative ladder goes on to finer
// steps, each checked, until one meets it (down to 1/64 voxel and the renderer's bound).
void probeFinerAgainstTruth(Ladder& post, const StepProbe& probeAt, const ProbeTruth& truth,
                            double spacing, double maxError, double minStep) {
  double finest = 4.0 * spacing;
  for (const AccuracyTrial& t : post.trials) finest = std::min(finest, t.step);
  const double floor = std::max(minStep, 4.0 * spacing / std::pow(2.0, kLevels - 1));
  for (double step = finest / 2; step >= floor * (1 - 1e-9); step /= 2) {
    ProbeImage probed = probeAt(step);
    AccuracyTrial t;
    t.classification = Classification::post;
    t.step = step;
    t.ms = probed.ms;
    checkAgainstTruth(t, probed.image, truth);
    t.estimate = t.referenceBound;  // no finer probe to extrapolate from: the truth's bound
    t.effectivePixels = t.referenceEffectivePixels;
    post.trials.push_back(t);
    post.images.push_back(std::move(probed.image));
    if (t.referenceBound <= maxError) return;
  }
}

// Both ladders, each trial checked against the truth on the probe's rays, and the cheapest
// setting whose estimate and check meet E (none meeting it: the one nearest the truth).
AccuracyChoice searchAtProbeSize(const Frame& frame, const Volume& volume, double maxError,
                                 const RenderProbe& probe, double minStep, int width, int height,
                                 const TruthProbe& given) {
  AccuracyChoice choice;
  choice.probeWidth = width;
  choice.probeHeight = height;
  std::vector<Ladder> ladders;
  ladders.push_back(
      climb(frame, volume, Classification::post, maxError, width, height, probe, minStep));
  // Pre-integration costs at least as much per segment: it can win only at a longer step.
  const Ladder& post = ladders[0];
  double postStep = post.accepted >= 0 ? post.trials[post.accepted].step : 0.0;
  ladders.push_back(climb(frame, volume, Classification::preintegrated, maxError, width, height,
                          probe, minStep, postStep));
  // The cost of a setting: segments per ray (1 / step) times the mode's cost per segment.
  // A constant, so that a scene's choice does not depend on how busy the machine was (the
  // viewer's saved scene renders its image).
  choice.preintegrationCost =
      frame.usesGradient() ? kPreintegrationCostShaded : kPreintegrationCost;
  auto cost = [&](const AccuracyTrial& t) {
    return (t.classification == Classification::preintegrated ? choice.preintegrationCost : 1.0) /
           t.step;
  };
  ProbeTruth truth = probeTruth(frame, volume, maxError, width, height, given);
  choice.referenceTolerance = truth.tolerance;
  auto meets = [&](const AccuracyTrial& t) {
    return t.estimate >= 0 && t.estimate <= maxError && t.referenceBound <= maxError;
  };
  bool any = false;
  for (Ladder& l : ladders)
    for (std::size_t k = 0; k < l.trials.size(); ++k) {
      checkAgainstTruth(l.trials[k], l.images[k], truth);
      any = any || meets(l.trials[k]);
    }
  if (!any)
    probeFinerAgainstTruth(ladders[0],
                           stepProbe(frame, volume, Classification::post, width, height, probe),
                           truth, volume.smallestSpacing(), maxError, minStep);
  const AccuracyTrial* best = nullptr;
  const AccuracyTrial* nearest = nullptr;
  for (const Ladder& l : ladders)
    for (const AccuracyTrial& t : l.trials) {
      choice.probeMs += t.ms;
      choice.trials.push_back(t);
      if (meets(t) && (!best || cost(t) < cost(*best))) best = &t;
      if (!nearest || t.referenceBound < nearest->referenceBound) nearest = &t;
    }
  choice.met = best != nullptr;
  const AccuracyTrial* chosen = best ? best : nearest;
  choice.settings = frame.settings();
  if (chosen) {
    choice.settings.classification = chosen->classification;
    choice.settings.step = StepLength(chosen->step);
    // The larger of the two: each bounds the error by what it can see.
    choice.estimate = std::max(chosen->estimate, chosen->referenceBound);
    choice.referenceBound = chosen->referenceBound;
    choice.order = chosen->order;
    // The weaker of the two samples decides whether the probe is refined.
    choice.effectivePixels = std::min(chosen->effectivePixels, chosen->referenceEffectivePixels);
  }
  return choice;
}

}  // namespace

AccuracyChoice chooseForMaxError(const Frame& frame, const Volume& volume, double maxError,
                                 const RenderProbe& probe, double minStep,
                                 const TruthProbe& truth) {
  // An isosurface's errors are rays that hit or miss a thin feature: a few pixels that a
  // sparse probe does not see (one of the CT's 128 x 128 pixels off by 0.88 is an RMSE of
  // 0.0069 by itself). Its frames are cheap: it is probed at the frame's size.
  const bool sparseErrors = frame.settings().blend == Blend::isosurface;
  // Single scattering's reference traces shadow rays from every piece (about 5 ms a ray
  // here, 50 times emission-absorption's): its probes, and so its check, stay at 32 x 32.
  const bool costlyTruth = frame.settings().model == OpticalModel::singleScattering;
  int width = std::max(frame.width() / 8, std::min(frame.width(), 32));
  int height = std::max(frame.height() / 8, std::min(frame.height(), 32));
  if (sparseErrors) width = frame.width(), height = frame.height();
  if (costlyTruth) width = std::min(width, 32), height = std::min(height, 32);
  double probeMs = 0;
  for (int round = 1;; ++round) {
    AccuracyChoice choice =
        searchAtProbeSize(frame, volume, maxError, probe, minStep, width, height, truth);
    probeMs += choice.probeMs;
    // The standard error trusts the probe's pixels to sample the image's errors; where a few
    // pixels hold them (a narrow TF peak's thin shells) a sparse probe can miss most of them
    // (the MRI's 8-unit peak at 32 x 32 saw 0.0075 where the image had 0.0170). Then the
    // search is repeated on a probe of twice the resolution per axis, up to the frame's.
    // Only a choice that met E is in doubt: a target no probe met is not met by a finer probe
    // of the same images, and would only cost four times as much again.
    bool full = width >= frame.width() && height >= frame.height();
    if (!choice.met || choice.effectivePixels >= kMinEffectivePixels || full || costlyTruth ||
        round >= kMaxProbeRounds) {
      choice.probeMs = probeMs;
      choice.probeRounds = round;
      return choice;
    }
    width = std::min(2 * width, frame.width());
    height = std::min(2 * height, frame.height());
  }
}

}  // namespace volray
