// The --max-error search on probes whose error is known exactly: I(h) = I* + C h^p,
// so every estimate can be checked against the truth.
#include "core/accuracy.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "support/phantoms.hpp"

namespace volray {
namespace {

struct Model {
  double c, p, msPerSample;  // error C h^p (h in mm), cost per segment
};

// Probes of a fixed image plus an error image of RMSE C h^p (a pattern of +-1 scaled).
RenderProbe syntheticProbe(Model post, Model preint) {
  return [=](const Frame& f) {
    const Model& m = f.settings().classification == Classification::preintegrated ? preint : post;
    double error = m.c * std::pow(f.step(), m.p);
    Image im(f.width(), f.height());
    for (int j = 0; j < im.height; ++j)
      for (int i = 0; i < im.width; ++i) {
        double sign = ((i + j) % 2) ? 1.0 : -1.0;
        im.at(i, j) = glm::vec4(glm::vec3(float(0.5 + sign * error)), 1.0f);
      }
    return ProbeImage{im, m.msPerSample / f.step()};
  };
}

// The synthetic probes' truth: the image their error vanishes from (step -> 0).
TruthProbe syntheticTruth(RenderProbe probe) {
  return [probe](const Frame& f, double) {
    RenderSettings s = f.settings();
    s.step = StepLength(1e-9);
    return probe(withSettings(f, s, test::constantCube(9, 1.0, 1.0))).image;
  };
}

double trueError(Model m, double step) {
  return m.c * std::pow(step, m.p);
}

Frame frameOf(const Volume& v) {
  RenderSettings s;
  s.width = s.height = 128;
  TransferFunction tf;
  tf.opacity = {{0, 0.5}};
  tf.color = {{0, {1, 1, 1}}};
  return resolveFrame(s, tf, Camera::lookingAt(v.bounds(), 30), v);
}

TEST(Accuracy, TheChoiceMeetsTheTargetAndTheEstimateBoundsTheTruth) {
  Volume v = test::constantCube(9, 1.0, 1.0);  // spacing 1 mm: steps 4, 2, 1, 0.5, ... mm
  for (double order : {1.0, 2.0}) {
    for (double target : {1.0 / 255, 4.0 / 255, 16.0 / 255}) {
      Model post{0.01, order, 1.0}, never{10.0, order, 0.5};  // pre-integration never meets E
      AccuracyChoice c = chooseForMaxError(frameOf(v), v, target, syntheticProbe(post, never), 0,
                                           syntheticTruth(syntheticProbe(post, never)));
      ASSERT_TRUE(c.met) << order << " " << target;
      EXPECT_EQ(c.settings.classification, Classification::post);
      double step = c.settings.step->value;
      double truth = trueError(post, step);
      EXPECT_LE(truth, target);
      EXPECT_GE(c.estimate, truth * 0.999) << "order " << order;
      EXPECT_LE(c.estimate, 3 * truth) << "order " << order;
      // The next coarser step would not have met the target: the choice is the cheapest.
      EXPECT_GT(trueError(post, 2 * step), target * 0.5) << order << " " << target;
      // The order used is the measured one, or less (at most 1 while only one is known).
      EXPECT_LE(c.order, order + 1e-3);
      // The probes are a fraction of the frame: 1/8 per axis, at least 32.
      EXPECT_EQ(c.probeWidth, 32);
    }
  }
}

TEST(Accuracy, TheCheaperModeThatMeetsTheTargetWins) {
  Volume v = test::constantCube(9, 1.0, 1.0);
  // Pre-integration: ten times less error; it meets 4/255 at a step about three times as
  // long, more than its 1.8 times the cost per segment, so it is cheaper.
  Model post{0.01, 2.0, 1.0}, preint{0.001, 2.0, 1.5};
  AccuracyChoice c = chooseForMaxError(frameOf(v), v, 4.0 / 255, syntheticProbe(post, preint), 0,
                                       syntheticTruth(syntheticProbe(post, preint)));
  ASSERT_TRUE(c.met);
  EXPECT_EQ(c.settings.classification, Classification::preintegrated);
  EXPECT_FALSE(c.trials.empty());
  Json j = c.toJson();
  EXPECT_EQ(j["classification"], "preintegrated");
  EXPECT_TRUE(j["met"].get<bool>());
}

// Probes whose error C h^p sits only on a thin ring of the image (radius 0.3 of the
// height, 1/100 wide, in the frame's normalised coordinates: about 2 % of the pixels, as a
// narrow TF peak's shells): a 32 x 32 probe has about 19 pixels on it.
RenderProbe ringProbe(Model post) {
  return [=](const Frame& f) {
    double error = post.c * std::pow(f.step(), post.p);
    Image im(f.width(), f.height());
    for (int j = 0; j < im.height; ++j)
      for (int i = 0; i < im.width; ++i) {
        double x = (i + 0.5) / im.width - 0.5, y = (j + 0.5) / im.height - 0.5;
        double r = std::sqrt(x * x + y * y);
        bool onRing = r >= 0.3 && r < 0.31;
        im.at(i, j) = glm::vec4(glm::vec3(float(0.5 + (onRing ? error : 0.0))), 1.0f);
      }
    return ProbeImage{im, post.msPerSample / f.step()};
  };
}

TEST(Accuracy, ErrorsOnAFewPixelsAreProbedAtAHigherResolution) {
  Volume v = test::constantCube(9, 1.0, 1.0);
  Model post{0.1, 2.0, 1.0};
  RenderProbe probe = ringProbe(post);
  Frame frame = frameOf(v);  // 128 x 128
  for (double target : {1.0 / 255, 4.0 / 255}) {
    AccuracyChoice c = chooseForMaxError(frame, v, target, probe, 0, syntheticTruth(probe));
    ASSERT_TRUE(c.met);
    // 32 x 32 saw the ring on too few pixels to trust; the search was repeated larger.
    EXPECT_GE(c.probeRounds, 2) << target;
    EXPECT_GE(c.probeWidth, 64) << target;
    EXPECT_GE(c.effectivePixels, 32.0) << target;
    // The truth: the same images at the frame's own size.
    RenderSettings exact = c.settings;
    exact.step = StepLength(1e-6);
    double truth = rmseRgb(probe(resolveFrame(c.settings, frame.tf(), frame.camera(), v)).image,
                           probe(resolveFrame(exact, frame.tf(), frame.camera(), v)).image);
    EXPECT_LE(truth, target) << target;
    EXPECT_GE(c.estimate, truth) << target;
    EXPECT_LE(c.estimate, 3 * truth) << target;
  }
}

TEST(Accuracy, AnUnreachableTargetSaysSoAndTakesTheFinestSetting) {
  Volume v = test::constantCube(9, 1.0, 1.0);
  Model post{100.0, 1.0, 1.0};  // 1.5 RMSE even at 1/64 voxel
  AccuracyChoice c = chooseForMaxError(frameOf(v), v, 1.0 / 255, syntheticProbe(post, post), 0,
                                       syntheticTruth(syntheticProbe(post, post)));
  EXPECT_FALSE(c.met);
  EXPECT_LT(c.settings.step->value, 0.1);
  EXPECT_GT(c.estimate, 1.0 / 255);
}

// Probes that stop changing before they are right (an isosurface's coarse probes all miss
// the same thin edge): an error of 0.05 at every step down to 1/4 mm, none below. The
// Richardson estimate of equal probes is 0; the check against the truth refuses them.
TEST(Accuracy, ProbesThatAgreeButAreWrongAreCheckedAgainstTheTruth) {
  Volume v = test::constantCube(9, 1.0, 1.0);
  RenderProbe probe = [](const Frame& f) {
    double error = f.step() > 0.3 ? 0.05 : 0.0;
    Image im(f.width(), f.height());
    for (int j = 0; j < im.height; ++j)
      for (int i = 0; i < im.width; ++i)
        im.at(i, j) = glm::vec4(glm::vec3(float(0.5 + ((i + j) % 2 ? error : -error))), 1.0f);
    return ProbeImage{im, 1.0 / f.step()};
  };
  AccuracyChoice c = chooseForMaxError(frameOf(v), v, 4.0 / 255, probe, 0, syntheticTruth(probe));
  ASSERT_TRUE(c.met);
  EXPECT_LE(c.settings.step->value, 0.25 + 1e-9);  // the first step that is right
  EXPECT_LT(c.referenceBound, 4.0 / 255);
}

TEST(Accuracy, RmseIsOverPixelsAndRgb) {
  Image a(2, 1), b(2, 1);
  b.at(0, 0) = glm::vec4(0.3f, 0, 0, 1);  // alpha does not count
  EXPECT_NEAR(rmseRgb(a, b), std::sqrt(0.09 / 6), 1e-7);
}

}  // namespace
}  // namespace volray
