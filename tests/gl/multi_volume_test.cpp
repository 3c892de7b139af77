// Several volumes in one ray caster (CONTRACT §12) on the GPU, against the CPU reference
// and against answers that hold by construction: the mixture rule (a volume twice at half
// extinction is the volume once), a one-label map as its indicator through a step TF, a
// label boundary that never shows the label between, and two grids that overlap where
// their world coordinates say.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/accuracy.hpp"
#include "core/layers.hpp"
#include "support/gl_fixture.hpp"
#include "support/image_checks.hpp"
#include "support/layers.hpp"
#include "support/phantoms.hpp"

namespace volray {
namespace {

using test::intensityLayer;
using test::labelLayer;
using test::shared;

TransferFunction invisible() {
  TransferFunction tf;
  tf.color = {{0, glm::dvec3(1.0)}};
  tf.opacity = {{0, 0.0}};
  return tf;
}

Image gpu(const Volume& first, const Frame& frame) {
  return test::renderFrame(first, frame);
}

Image referenceOf(const Volume& first, const Frame& frame) {
  ReferenceOptions o;
  o.tolerance = 1e-5;
  return renderReference(first, frame, o).image;
}

RenderSettings small(bool shaded) {
  RenderSettings s;
  s.width = s.height = 32;
  s.termination = 0;
  if (shaded) s.shading.model = ShadingModel::blinnPhong;
  return s;
}

// A second volume on a grid of its own: a ball on a rotated, coarser, shifted grid.
Volume rotatedBall() {
  Volume v =
      test::makeVolume({20, 24, 18}, {2.0, 1.5, 2.0}, {-18, -16, -15}, [](const glm::dvec3& p) {
        double d = glm::length(p - glm::dvec3(-6, 5, 4)) / 12;
        return d < 1 ? 50 * (1 - d * d) : 0.0;
      });
  double c = std::cos(0.4), sn = std::sin(0.4);
  v.direction = glm::dmat3(glm::dvec3(c, 0, sn), glm::dvec3(0, 1, 0), glm::dvec3(-sn, 0, c));
  return v;
}

// Its TF: green, transparent below 10.
TransferFunction greenTf() {
  TransferFunction green;
  green.color = {{0, {0.1, 0.9, 0.2}}, {50, {0.6, 1.0, 0.3}}};
  green.opacity = {{0, 0.0}, {10, 0.0}, {50, 0.4}};
  return green;
}

TEST(MultiVolume, TheSameVolumeTwiceAtHalfExtinctionIsItOnce) {
  auto blob = shared(test::blobPhantom());
  TransferFunction tf = test::blueToOrange(*blob, 0.5), half = tf;
  half.unitDistance *= 2;
  Camera camera = test::obliqueView(*blob);
  for (bool shaded : {false, true}) {
    Frame once = test::frameOf(*blob, tf, camera, small(shaded), 0.25);
    Frame twice = test::frameOf(*blob, half, camera, small(shaded), 0.25);
    twice.setLayers({intensityLayer(blob, half)});
    Image a = gpu(*blob, once), b = gpu(*blob, twice);
    // Measured 1.7e-6, shaded or not (float rounding of the two depths' sum).
    EXPECT_LT(test::maxDifference(a, b, 4), 1e-4) << "shaded " << shaded;
    EXPECT_GT(test::maxDifference(a, Image(32, 32)), 0.1) << "not empty";
  }
}

// Two intensity volumes on different grids (the second rotated, coarser, shifted), shaded
// and not, post-interpolative and pre-integrated first volumes: the GPU against the
// reference.
TEST(MultiVolume, FusedIntensityVolumesMatchTheReference) {
  auto blob = shared(test::blobPhantom());
  Volume second = rotatedBall();
  auto layer = shared(second);
  TransferFunction green = greenTf();
  Camera camera = test::obliqueView(*blob);
  for (int variant = 0; variant < 4; ++variant) {
    RenderSettings s = small(variant >= 1);
    if (variant == 2) s.classification = Classification::preintegrated;
    // Pre-integrated and cubic take the deferred walk, which asks the layers before it
    // passes a segment the first volume leaves empty.
    if (variant == 3) s.interpolation = Interpolation::cubic;
    Frame frame = test::frameOf(*blob, test::blueToOrange(*blob, 0.3), camera, s, 0.25);
    frame.setLayers({intensityLayer(layer, green)});
    ASSERT_EQ(plan(frame, *blob).defersBlend, variant >= 2) << variant;
    Image g = gpu(*blob, frame), r = referenceOf(*blob, frame);
    // Measured: 6.3e-5 unshaded, 2.7e-4 shaded, 3.6e-4 with a pre-integrated first volume,
    // 2.0e-4 cubic (the last two take the deferred walk).
    EXPECT_LT(test::maxDifference(g, r, 4), 1.5e-3) << variant;
    // The second volume shows: the image differs from the first volume's alone.
    Frame alone = test::frameOf(*blob, test::blueToOrange(*blob, 0.3), camera, s, 0.25);
    EXPECT_GT(test::maxDifference(g, gpu(*blob, alone)), 0.05) << variant;
  }
}

// A ball as a label map (0 outside, 1 inside), the first volume invisible: the same image
// as the ball's indicator volume through a step TF at 1/2 (CONTRACT §12: the vote of two
// labels is the trilinear indicator's side of 1/2).
TEST(MultiVolume, AOneLabelMapIsItsIndicatorThroughAStepTf) {
  auto ball = [](const glm::dvec3& p) {
    return glm::length(p - glm::dvec3(0.3, -0.4, 0.2)) < 6.2 ? 1.0 : 0.0;
  };
  auto labels = shared(test::makeVolume({17, 17, 17}, glm::dvec3(1), glm::dvec3(-8), ball));
  const glm::dvec3 colour(0.9, 0.5, 0.2);
  const double opacity = 0.3;
  TransferFunction step;
  step.color = {{0, colour}};
  step.opacity = {{0, 0.0}, {0.5, 0.0}, {0.5, opacity}, {1, opacity}};
  CameraSpec spec;
  spec.azimuth = 25;
  spec.elevation = 15;
  Camera camera = spec.resolve(labels->bounds());
  RenderSettings s = small(false);
  Frame indicator = test::frameOf(*labels, step, camera, s, 0.1);
  Frame layered = test::frameOf(*labels, invisible(), camera, s, 0.1);
  layered.setLayers({labelLayer(labels, {{1, colour}}, opacity)});
  Image a = gpu(*labels, indicator), b = gpu(*labels, layered);
  // Measured 2.8e-3: the step TF's table blurs the step over one of its 4096 texels.
  EXPECT_LT(test::maxDifference(a, b, 4), 1e-2);
  // Against the exact integral, 0.0217 both (a step medium sampled at the midpoints of
  // 0.1 mm segments; the two references agree to 0).
  EXPECT_LT(test::maxDifference(b, referenceOf(*labels, layered), 4), 3e-2);
  EXPECT_LT(test::maxDifference(referenceOf(*labels, indicator), referenceOf(*labels, layered), 4),
            1e-4);
  EXPECT_GT(test::maxDifference(b, Image(32, 32)), 0.1) << "not empty";
}

// Labels 1 and 3 side by side: no pixel shows label 2's colour (green), which a numeric
// interpolation of the labels would at the boundary; hiding label 3 leaves label 1 alone.
TEST(MultiVolume, ALabelBoundaryNeverShowsTheLabelBetween) {
  auto labels = shared(
      test::makeVolume({16, 16, 16}, glm::dvec3(1), glm::dvec3(-7.5), [](const glm::dvec3& p) {
        if (glm::length(p) > 6.5) return 0.0;
        return p.x + 0.3 * p.y < 0 ? 1.0 : 3.0;
      }));
  Volume withTwo = *labels;  // a single voxel of label 2 far from the boundary keeps 2 in the table
  withTwo.editValues()[0] = 2;
  withTwo.finalize("labels");
  auto three = shared(withTwo);
  {
    LabelMode mode = LabelMode::medium;
    for (bool shaded : {false, true}) {
      CameraSpec spec;
      spec.elevation = 30;
      Camera camera = spec.resolve(three->bounds());
      RenderSettings s = small(shaded);
      s.background = glm::dvec3(0.0);
      Frame frame = test::frameOf(*three, invisible(), camera, s, 0.1);
      FrameLayer layer =
          labelLayer(three, {{1, {1, 0, 0}}, {2, {0, 1, 0}}, {3, {0, 0, 1}}}, 0.6, mode);
      layer.labels.entries[2].visible = true;  // entries: 0, 1, 2, 3
      frame.setLayers({layer});
      Image g = gpu(*three, frame);
      double green = 0, red = 0, blue = 0;
      for (const glm::vec4& p : g.pixels)
        green = std::max(green, double(p.g)), red = std::max(red, double(p.r)),
        blue = std::max(blue, double(p.b));
      // Shading adds the light's white specular to every label: compare green with it.
      EXPECT_LT(green, shaded ? std::min(red, blue) * 0.5 : 1e-6) << "shaded " << shaded;
      EXPECT_GT(red, 0.2);
      EXPECT_GT(blue, 0.2);
      // A step medium sampled at midpoints (opacity 0.6 a mm, 0.1 mm segments), as above:
      // measured 0.049 unshaded, 0.046 shaded.
      EXPECT_LT(test::maxDifference(g, referenceOf(*three, frame), 4), 6e-2);
      layer.labels.entries[3].visible = false;
      frame.setLayers({layer});
      double blueHidden = 0;
      for (const glm::vec4& p : gpu(*three, frame).pixels)
        blueHidden = std::max(blueHidden, double(p.b) - p.r);
      EXPECT_LT(blueHidden, 0.05) << "label 3 hidden";
    }
  }
}

// A 2 mm label map over a 1 mm volume, its origin shifted: the labelled box shows where its
// world coordinates put it. Label voxels at x in [2, 8] mm (centres 2, 4, 6, 8): the vote's
// boundary is half a voxel out, x in [1, 9]; seen straight down the y axis, orthographic.
TEST(MultiVolume, TwoGridsOverlapWhereTheirWorldCoordinatesSay) {
  auto first = shared(
      test::makeVolume({21, 21, 21}, glm::dvec3(1), glm::dvec3(-10), [](auto&) { return 0.0; }));
  auto labels = shared(test::makeVolume(
      {10, 10, 10}, glm::dvec3(2), glm::dvec3(-8, -9, -8), [](const glm::dvec3& p) {
        return p.x >= 1.5 && p.x <= 8.5 && p.z >= -4.5 && p.z <= 4.5 && std::abs(p.y) < 6 ? 5.0
                                                                                          : 0.0;
      }));
  CameraSpec spec;
  spec.parallelScale = 10;  // 20 mm across 40 pixels: 0.5 mm a pixel
  spec.focalPoint = glm::dvec3(0);
  spec.position = glm::dvec3(0, -100, 0);
  spec.viewUp = glm::dvec3(0, 0, 1);
  Camera camera = spec.resolve(first->bounds());
  RenderSettings s = small(false);
  s.width = s.height = 40;
  s.background = glm::dvec3(0.0);
  Frame frame = test::frameOf(*first, invisible(), camera, s, 0.25);
  frame.setLayers({labelLayer(labels, {{5, {1, 1, 1}}}, 0.9)});
  Image g = gpu(*first, frame);
  // Pixel (i, j)'s centre: world x = -10 + 0.5 (i + 0.5) (the image's right is +x seen from
  // -y with z up), z = 10 - 0.5 (j + 0.5).
  int wrong = 0;
  for (int j = 0; j < 40; ++j)
    for (int i = 0; i < 40; ++i) {
      double x = -10 + 0.5 * (i + 0.5), z = 10 - 0.5 * (j + 0.5);
      bool inside = x > 1 && x < 9 && z > -5 && z < 5;
      bool nearEdge =
          std::abs(x - 1) < 0.6 || std::abs(x - 9) < 0.6 || std::abs(std::abs(z) - 5) < 0.6;
      if (nearEdge) continue;
      bool lit = g.at(i, j).a > 0.5;
      wrong += lit != inside;
    }
  EXPECT_EQ(wrong, 0);
  EXPECT_LT(test::maxDifference(g, referenceOf(*first, frame), 4), 1e-3);  // measured 1.8e-7
}

// Tint mode colours the first volume's samples by the label there, and changes nothing
// where the label is 0.
TEST(MultiVolume, TintColoursTheFirstVolumesSamples) {
  auto blob = shared(test::blobPhantom());
  auto half = shared(test::makeVolume(blob->dims, blob->spacing, blob->origin,
                                      [](const glm::dvec3& p) { return p.x > 0 ? 2.0 : 0.0; }));
  Camera camera = test::obliqueView(*blob);
  RenderSettings s = small(true);
  TransferFunction tf = test::blueToOrange(*blob, 0.5);
  Frame plain = test::frameOf(*blob, tf, camera, s, 0.25);
  Frame tinted = test::frameOf(*blob, tf, camera, s, 0.25);
  tinted.setLayers({labelLayer(half, {{2, {0, 1, 0}}}, 1.0, LabelMode::tint)});
  Image a = gpu(*blob, plain), b = gpu(*blob, tinted);
  EXPECT_LT(test::maxDifference(b, referenceOf(*blob, tinted), 4), 5e-3);  // measured 2.2e-3
  EXPECT_GT(test::maxDifference(a, b), 0.1);
  // Opacity is the first volume's: alpha unchanged.
  double alpha = 0;
  for (std::size_t n = 0; n < a.pixels.size(); ++n)
    alpha = std::max(alpha, double(std::abs(a.pixels[n].a - b.pixels[n].a)));
  EXPECT_LT(alpha, 1e-5);
}

}  // namespace
}  // namespace volray

namespace volray {
namespace {

// Three labels meeting along a line (the vote's full count over the 8 voxels, not its
// two-label shortcut), nearest and vote, against the reference.
TEST(MultiVolume, AJunctionOfThreeLabelsMatchesTheReference) {
  auto labels = test::shared(
      test::makeVolume({14, 14, 14}, glm::dvec3(1), glm::dvec3(-6.5), [](const glm::dvec3& p) {
        if (glm::length(p) > 6) return 0.0;
        double a = std::atan2(p.y, p.x);
        return a < -1.0 ? 1.0 : a < 1.2 ? 2.0 : 3.0;
      }));
  CameraSpec spec;
  spec.position = glm::dvec3(0, 0, 60);  // down the junction's line
  spec.focalPoint = glm::dvec3(0);
  spec.viewUp = glm::dvec3(0, 1, 0);
  Camera camera = spec.resolve(labels->bounds());
  for (LabelInterpolation interpolation : {LabelInterpolation::vote, LabelInterpolation::nearest}) {
    RenderSettings s = small(false);
    Frame frame = test::frameOf(*labels, invisible(), camera, s, 0.1);
    FrameLayer layer = labelLayer(labels, {{1, {1, 0, 0}}, {2, {0, 1, 0}}, {3, {0, 0, 1}}}, 0.3);
    layer.interpolation = interpolation;
    frame.setLayers({layer});
    Image g = gpu(*labels, frame);
    // Measured 6.3e-3 (vote) and 1.6e-3 (nearest): the midpoint sampling of a step medium.
    EXPECT_LT(test::maxDifference(g, referenceOf(*labels, frame), 4), 3e-2) << int(interpolation);
    EXPECT_GT(test::maxDifference(g, Image(32, 32)), 0.1);
  }
}

// A label map of more labels than a byte indexes (its stencil packs 16 bits an entry,
// RGBA32UI, where fewer pack bytes, RG32UI): blocks of 400 labels, shaded, against the
// reference, and the same blocks under 256 labels agree with theirs too.
TEST(MultiVolume, LabelMapsOfManyLabelsMatchTheReference) {
  for (int count : {400, 200}) {
    auto labels = test::shared(
        test::makeVolume({20, 20, 20}, glm::dvec3(1), glm::dvec3(-9.5), [&](const glm::dvec3& p) {
          glm::ivec3 b = glm::ivec3(glm::floor((p + 9.5) / 2.0));
          return double(1 + (b.x + 10 * b.y + 100 * b.z) % count);
        }));
    FrameLayer layer = labelLayer(labels, {}, 0.3);
    ASSERT_EQ(int(layer.labels.entries.size()), count);
    Frame frame = test::frameOf(*labels, invisible(), test::obliqueView(*labels), small(true), 0.1);
    frame.setLayers({layer});
    Image g = gpu(*labels, frame);
    // Measured 0.0163 (400 labels) and 0.0158 (200): the midpoint sampling of a step medium.
    EXPECT_LT(test::maxDifference(g, referenceOf(*labels, frame), 4), 3e-2) << count;
    EXPECT_GT(test::maxDifference(g, Image(32, 32)), 0.1) << count;
  }
}

}  // namespace
}  // namespace volray

namespace volray {
namespace {

// Each volume keeps its own non-finite mask (CONTRACT §11, §12): a NaN slab through the
// second volume empties the samples that weigh it (shaded: no normal where a central
// difference reaches it), as the reference says; and a label map's NaN voxels hold no
// label. Each mask shows: the image differs from the unmasked layer's.
TEST(MultiVolume, ALayersNonFiniteVoxelsAreEmpty) {
  auto blob = shared(test::blobPhantom());
  auto ball = [](const glm::dvec3& p) {
    double d = glm::length(p - glm::dvec3(-2, 3, 1)) / 10;
    return d < 1 ? 50 * (1 - d * d) : 0.0;
  };
  auto slab = [](const glm::dvec3& p) { return std::abs(p.x + 1) < 2; };
  const glm::ivec3 dims(20, 24, 18);
  const glm::dvec3 spacing(1.5), origin(-14, -17, -12);
  auto whole = shared(test::makeVolume(dims, spacing, origin, ball));
  auto holed = shared(test::makeVolume(dims, spacing, origin, [&](const glm::dvec3& p) {
    return slab(p) ? std::numeric_limits<double>::quiet_NaN() : ball(p);
  }));
  ASSERT_TRUE(holed->masked());
  TransferFunction green = greenTf();
  Camera camera = test::obliqueView(*blob);
  for (bool shaded : {false, true}) {
    RenderSettings s = small(shaded);
    Frame frame = test::frameOf(*blob, test::blueToOrange(*blob, 0.3), camera, s, 0.125);
    frame.setLayers({intensityLayer(holed, green)});
    Image g = gpu(*blob, frame), r = referenceOf(*blob, frame);
    // Measured at 0.25 / 0.125 mm steps: unshaded 1.0e-3 / 9.7e-4 (the table's floor),
    // shaded 4.4e-3 / 1.6e-3 (the normal's on/off at an offset sample's validity boundary
    // converges at first order in the step, as the first volume's, masked_volume_test).
    EXPECT_LT(test::maxDifference(g, r, 4), shaded ? 3e-3 : 1.5e-3) << shaded;
    Frame unmasked = frame;
    unmasked.setLayers({intensityLayer(whole, green)});
    EXPECT_GT(test::maxDifference(g, gpu(*blob, unmasked)), 0.05) << shaded;
  }
  // Labels 1 (a ball) and 0, NaN in the slab: no medium there, and the vote counts the NaN
  // voxels as a category of their own.
  auto labelValue = [&](const glm::dvec3& p) { return ball(p) > 0 ? 1.0 : 0.0; };
  auto labels = shared(test::makeVolume(dims, spacing, origin, [&](const glm::dvec3& p) {
    return slab(p) ? std::numeric_limits<double>::quiet_NaN() : labelValue(p);
  }));
  auto solid = shared(test::makeVolume(dims, spacing, origin, labelValue));
  for (bool shaded : {false, true}) {
    RenderSettings s = small(shaded);
    Frame frame = test::frameOf(*blob, invisible(), camera, s, 0.125);
    frame.setLayers({labelLayer(labels, {{1, {0.9, 0.5, 0.2}}}, 0.3)});
    Image g = gpu(*blob, frame), r = referenceOf(*blob, frame);
    // Measured 0.030 / 0.023 at 0.25 / 0.125 mm: the midpoint sampling of a step medium
    // (opacity 0.3 at 1 mm), as AOneLabelMapIsItsIndicatorThroughAStepTf's.
    EXPECT_LT(test::maxDifference(g, r, 4), 3e-2) << shaded;
    Frame unmasked = frame;
    unmasked.setLayers({labelLayer(solid, {{1, {0.9, 0.5, 0.2}}}, 0.3)});
    EXPECT_GT(test::maxDifference(g, gpu(*blob, unmasked)), 0.05) << shaded;
  }
}

}  // namespace
}  // namespace volray

namespace volray {
namespace {

// The crop box, the clip plane and jitter cut every volume of the scene, not only the
// first (CONTRACT §1 and §12): a fused scene (a second intensity volume on a rotated grid
// and a label map) cut by both, shaded, against the reference, which cuts the ray itself;
// and with jitter, whose per-pixel offsets the reference's exact integral averages over.
TEST(MultiVolume, CroppingClippingAndJitterCutEveryVolume) {
  auto blob = shared(test::blobPhantom());
  Volume second = rotatedBall();
  TransferFunction green = greenTf();
  auto half = shared(test::makeVolume(blob->dims, blob->spacing, blob->origin,
                                      [](const glm::dvec3& p) { return p.x > 0 ? 2.0 : 0.0; }));
  Box box = blob->bounds();
  glm::dvec3 size = box.size();
  Camera camera = test::obliqueView(*blob);
  // The scene with the first volume through `tf` (invisible(): the layers alone).
  auto fused = [&](RenderSettings s, const TransferFunction& tf) {
    Frame frame = test::frameOf(*blob, tf, camera, s, 0.1);
    frame.setLayers(
        {intensityLayer(shared(second), green), labelLayer(half, {{2, {1, 0, 1}}}, 0.15)});
    return frame;
  };
  const TransferFunction first = test::blueToOrange(*blob, 0.3);
  RenderSettings whole = small(true), cut = whole;
  cut.crop = CropBox{box.lo + 0.15 * size, box.hi - glm::dvec3(0.3, 0.0, 0.2) * size};
  cut.clipPlane = ClipPlane{box.centre(), glm::normalize(glm::dvec3(1, -1, 0.5))};
  // The intensity volumes alone: both cut as the reference cuts them (measured 4.2e-5).
  Frame intensities = test::frameOf(*blob, first, camera, cut, 0.1);
  intensities.setLayers({intensityLayer(shared(second), green)});
  EXPECT_LT(test::maxDifference(gpu(*blob, intensities), referenceOf(*blob, intensities), 4),
            1.5e-3);
  // With the label map: measured 4.1e-3, the midpoint sampling of its step medium (8.5e-3
  // at a 0.25 mm step, uncut 1.6e-2 there).
  Frame cutFrame = fused(cut, first);
  Image g = gpu(*blob, cutFrame), r = referenceOf(*blob, cutFrame);
  EXPECT_LT(test::maxDifference(g, r, 4), 1.5e-2);
  EXPECT_GT(test::maxDifference(g, gpu(*blob, fused(whole, first))), 0.05) << "the cut shows";
  // It shows in the layers: with the first volume invisible, the cut image of the layers
  // alone matches the reference too (measured 4.6e-3) and differs from the whole.
  Frame layersCut = fused(cut, invisible());
  Image layers = gpu(*blob, layersCut);
  EXPECT_LT(test::maxDifference(layers, referenceOf(*blob, layersCut), 4), 1.5e-2);
  EXPECT_GT(test::maxDifference(layers, gpu(*blob, fused(whole, invisible()))), 0.05);
  EXPECT_GT(test::maxDifference(layers, Image(32, 32)), 0.05) << "the layers show";
  // Jitter moves each pixel's samples (measured: up to 6.5e-3 from the image without) and
  // the image stays at the exact one (RMSE 1.4e-4, as 1.3e-4 without; largest 3.2e-3).
  RenderSettings jittered = cut;
  jittered.jitter = true;
  Image j = gpu(*blob, fused(jittered, first));
  EXPECT_GT(test::maxDifference(j, g, 4), 1e-3) << "jitter is on";
  EXPECT_LT(rmseRgb(j, r), 1e-3);
  EXPECT_LT(test::maxDifference(j, r, 4), 1.5e-2);
}

}  // namespace
}  // namespace volray
