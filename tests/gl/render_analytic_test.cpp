// Renders of analytic volumes, checked against numbers computed here from CONTRACT §2
// independently of the renderer.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "core/reference.hpp"
#include "render/raycaster.hpp"
#include "support/gl_fixture.hpp"
#include "support/image_checks.hpp"
#include "support/phantoms.hpp"

namespace volray {
namespace {

// An 11^3 cube of unit spacing: its box is 10 mm deep along every axis.
const Volume& cube() {
  static Volume v = test::constantCube(11, 1.0, 1.0);
  return v;
}

Camera straightOn(bool parallel) {
  CameraSpec spec;
  if (parallel) spec.parallelScale = 2.0;  // every pixel's ray crosses the full depth
  return spec.resolve(cube().bounds());
}

RenderSettings small(double termination = 0) {
  RenderSettings s;
  s.width = s.height = 33;  // odd: pixel 16 is the centre
  s.termination = termination;
  return s;
}

// A constant cube of extinction k seen straight on: alpha = 1 - exp(-k depth), and
// L = c alpha + (1 - alpha) background, for every step length (opacity correction).
TEST(RenderAnalytic, ConstantCubeAlphaIsOneMinusExpOfOpticalDepth) {
  const double kappa = 0.1, depth = 10.0;       // per mm, mm
  const double a = 1 - std::exp(-kappa * 1.0);  // opacity per unit distance 1 mm
  const glm::dvec3 color(1.0, 0.5, 0.25), background(0.2, 0.3, 0.4);
  const double alpha = 1 - std::exp(-kappa * depth);
  RenderSettings s = small();
  s.background = background;
  for (bool parallel : {true, false}) {
    for (double step : {0.1, 0.37, 1.0, 2.5, 3.0, 7.0}) {
      Image im =
          test::renderVolume(cube(), test::constantTf(color, a), straightOn(parallel), s, step);
      const glm::vec4 p = im.at(16, 16);
      EXPECT_NEAR(p.a, alpha, 1e-3) << "step " << step << " parallel " << parallel;
      for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(p[c], color[c] * alpha + (1 - alpha) * background[c], 1e-3) << "step " << step;
      if (parallel) {  // all of the orthographic view sees the same depth
        EXPECT_NEAR(im.at(0, 0).a, alpha, 1e-3);
        EXPECT_NEAR(im.at(32, 32).a, alpha, 1e-3);
      }
    }
  }
}

TEST(RenderAnalytic, UnitDistanceScalesExtinction) {
  // a = 0.5 per 2 mm is kappa = ln 2 / 2 per mm.
  Image im = test::renderVolume(cube(), test::constantTf({1, 1, 1}, 0.5, 2.0), straightOn(true),
                                small(), 0.5);
  EXPECT_NEAR(im.at(16, 16).a, 1 - std::pow(0.5, 10.0 / 2.0), 1e-3);
}

TEST(RenderAnalytic, RaysThatMissShowTheBackground) {
  RenderSettings s = small();
  s.background = {0.1, 0.2, 0.3};
  CameraSpec spec;
  spec.parallelScale = 20.0;  // the cube fills only the middle of the view
  Image im = test::renderVolume(cube(), test::constantTf({1, 1, 1}, 0.5),
                                spec.resolve(cube().bounds()), s, 0.5);
  EXPECT_FLOAT_EQ(im.at(0, 0).a, 0.0f);
  EXPECT_FLOAT_EQ(im.at(0, 0).b, 0.3f);
  EXPECT_GT(im.at(16, 16).a, 0.99f);
}

// Early termination stops after the first segment that brings T below epsilon; the
// rest of T still weighs the background.
TEST(RenderAnalytic, EarlyTerminationStopsAtTheFirstSampleBelowEpsilon) {
  const double a = 0.2, step = 0.5, epsilon = 0.3;
  const double segmentAlpha = 1 - std::pow(1 - a, step);
  double T = 1;
  while (T >= epsilon) T *= 1 - segmentAlpha;
  RenderSettings s = small(epsilon);
  s.background = {1, 1, 1};
  Image im = test::renderVolume(cube(), test::constantTf({0, 0, 0}, a), straightOn(true), s, step);
  EXPECT_NEAR(im.at(16, 16).a, 1 - T, 1e-4);
  EXPECT_NEAR(im.at(16, 16).r, T, 1e-4);  // black medium: only the background's share
  RenderSettings off = small(0);
  Image full =
      test::renderVolume(cube(), test::constantTf({0, 0, 0}, a), straightOn(true), off, step);
  EXPECT_NEAR(full.at(16, 16).a, 1 - std::pow(1 - a, 10.0), 1e-4);
}

// A ramp f = x seen along +y with a grey-ramp colour and constant opacity: each pixel's
// colour is c(x) of the column's x, so this checks the pixel -> ray mapping, the image's
// orientation (i to the right = +x, j down = -z) and trilinear reconstruction between
// voxel centres.
TEST(RenderAnalytic, PixelsMapToWorldAndTrilinearReconstructsARamp) {
  Volume ramp = test::makeVolume({9, 5, 9}, glm::dvec3(1.0), glm::dvec3(0),
                                 [](const glm::dvec3& p) { return p.x + 0.01 * p.z; });
  TransferFunction tf;
  tf.color = {{0, {0, 0, 0}}, {8.08, {1, 1, 1}}};
  tf.opacity = {{0, 0.5}};
  CameraSpec spec;
  spec.parallelScale = 4.0;  // the view spans x in [0, 8] over 16 pixels: 0.5 mm each
  RenderSettings s;
  s.width = s.height = 16;
  s.termination = 0;
  Camera cam = spec.resolve(ramp.bounds());
  Image im = test::renderVolume(ramp, tf, cam, s, 0.25);
  const double alpha = 1 - std::pow(0.5, 4.0);
  for (int i = 0; i < 16; ++i) {
    for (int j : {0, 7, 15}) {
      double x = (i + 0.5) * 0.5, z = 8 - (j + 0.5) * 0.5;
      double expected = (x + 0.01 * z) / 8.08 * alpha;
      EXPECT_NEAR(im.at(i, j).r, expected, 2e-3) << "pixel " << i << ", " << j;
    }
  }
}

TEST(RenderAnalytic, SixteenBitTextureMapsBackToDataUnitsExactly) {
  // Integer "HU" values: R16 holds value - min exactly; the image matches R32F.
  Volume ct = test::makeVolume(
      {16, 16, 16}, glm::dvec3(1.0), glm::dvec3(0),
      [](const glm::dvec3& p) { return std::round(-1024 + 250 * p.x + 3 * p.y * p.z); },
      ScalarType::i16);
  TransferFunction tf;
  tf.color = {{-1024, {0, 0, 0}}, {3000, {1, 0.8, 0.6}}};
  tf.opacity = {{-1024, 0}, {3000, 0.3}};
  Camera cam = CameraSpec{}.resolve(ct.bounds());
  RenderSettings s = small();
  Image a = test::renderVolume(ct, tf, cam, s, 0.5, TextureFormat::r32f);
  Image b = test::renderVolume(ct, tf, cam, s, 0.5, TextureFormat::r16);
  // texel filtering precision differs slightly between formats
  EXPECT_LT(test::maxDifference(a, b, 4), 2e-3);
  EXPECT_GT(a.at(16, 16).a, 0.1f);  // and the image is not empty
}

// An int16 volume is held as 16-bit codes; R32F takes them converted slab by slab (this
// one needs two slabs of z-slices), R16 as they are. Both images equal those of the same
// values held as floats and uploaded in one piece.
TEST(RenderAnalytic, CodesUploadSlabBySlabAsTheFloatsWould) {
  Volume codes = test::makeVolume(
      {300, 300, 60}, glm::dvec3(0.5), glm::dvec3(0),
      [](const glm::dvec3& p) { return std::round(-1000 + 80 * p.z + 4 * p.x); }, ScalarType::i16);
  ASSERT_TRUE(codes.compact());
  Volume floats = codes;
  floats.editValues();  // the same values, as floats, not finalized again
  ASSERT_FALSE(floats.compact());
  TransferFunction tf;
  tf.color = {{-1000, {0, 0, 0}}, {2000, {1, 0.8, 0.6}}};
  tf.opacity = {{-1000, 0}, {2000, 1}};
  Camera cam = CameraSpec{}.resolve(codes.bounds());
  RenderSettings s = small();
  s.blend = Blend::mip;
  Image fromFloats = test::renderVolume(floats, tf, cam, s, 0.5, TextureFormat::r32f);
  Image slabs = test::renderVolume(codes, tf, cam, s, 0.5, TextureFormat::r32f);
  Image r16 = test::renderVolume(codes, tf, cam, s, 0.5, TextureFormat::r16);
  EXPECT_EQ(test::maxDifference(fromFloats, slabs, 4), 0.0);
  EXPECT_LT(test::maxDifference(fromFloats, r16, 4), 2e-3);
  // Red above 0.8 needs a value above 1683, z > 26 mm: only the second slab holds them.
  float brightest = 0;
  for (int j = 0; j < fromFloats.height; ++j)
    for (int i = 0; i < fromFloats.width; ++i) brightest = std::max(brightest, slabs.at(i, j).r);
  EXPECT_GT(brightest, 0.8f);
}

// A grid longer than GL_MAX_3D_TEXTURE_SIZE along k is shown resampled onto the largest
// grid the GPU takes, with a warning that says so; the image agrees with the CPU
// reference of the full grid (a smooth field, so the resampling loses next to nothing).
TEST(RenderAnalytic, AGridBeyondTheTextureLimitIsShownResampled) {
  test::sharedContext();
  GLint maxSize = 0;
  glGetIntegerv(GL_MAX_3D_TEXTURE_SIZE, &maxSize);
  const int n = maxSize + 150;
  Volume tall = test::makeVolume(
      {20, 4, n}, glm::dvec3(1.0), glm::dvec3(0),
      [&](const glm::dvec3& p) { return 500 + 400 * std::sin(6.28 * p.z / 400) + 10 * p.x; });
  TransferFunction tf;
  tf.color = {{100, {0.1, 0.2, 1}}, {900, {1, 0.6, 0.2}}};
  tf.opacity = {{100, 0}, {900, 0.5}};
  CameraSpec spec;
  spec.parallelScale = 40;  // seen from -y: 80 mm of k around the middle, the whole width
  Camera cam = spec.resolve(tall.bounds());
  RenderSettings s;
  s.width = 8;
  s.height = 40;
  s.termination = 0;
  Frame frame = test::frameOf(tall, tf, cam, s, 0.5);
  Raycaster raycaster(test::sharedContext());
  raycaster.upload(tall, TextureFormat::r32f);
  ASSERT_EQ(raycaster.uploadWarnings().size(), 1u);
  const std::string& w = raycaster.uploadWarnings()[0];
  EXPECT_NE(w.find("20 x 4 x " + std::to_string(n) + " voxels exceed GL_MAX_3D_TEXTURE_SIZE"),
            std::string::npos)
      << w;
  EXPECT_NE(w.find("resampled to 20 x 4 x " + std::to_string(maxSize)), std::string::npos) << w;
  Image gpu = raycaster.render(frame);
  ReferenceResult ref = renderReference(tall, frame, {});
  EXPECT_LT(test::maxDifference(gpu, ref.image, 4), 4e-3);
  EXPECT_GT(gpu.at(4, 20).a, 0.05f);  // not empty
}

// `auto`: R16 on a GPU; on llvmpipe R16 for a volume held as codes, else R32F.
TEST(RenderAnalytic, AutomaticTextureFormatFollowsTheVolume) {
  Volume large;
  large.dims = {512, 512, 512};
  large.codes = {0};  // automaticFormat reads only how the values are held and the grid
  Volume small = large, floats = large;
  small.dims = {256, 256, 108};
  floats.codes = {};
  floats.values = std::vector<float>{0.5f};
  EXPECT_EQ(automaticFormat(large, true), TextureFormat::r16);
  EXPECT_EQ(automaticFormat(small, true), TextureFormat::r16);
  EXPECT_EQ(automaticFormat(floats, true), TextureFormat::r32f);
  for (const Volume* v : {&large, &small, &floats})
    EXPECT_EQ(automaticFormat(*v, false), TextureFormat::r16);
}

TEST(RenderAnalytic, IsosurfaceWithoutAnIsoValueIsAClearError) {
  RenderSettings s = small();
  s.blend = Blend::isosurface;
  try {
    test::renderVolume(cube(), test::constantTf({1, 1, 1}, 0.5), straightOn(true), s, 0.5);
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "render: blend isosurface needs an iso value (--iso, or render.iso)");
  }
}

}  // namespace
}  // namespace volray

namespace volray {
namespace {

// One process holds an OSMesa and an EGL context; makeCurrent reloads the GL entry points,
// and both give the same image of the same scene (both are llvmpipe here).
TEST(Backends, OsMesaAndEglInOneProcessGiveTheSameImage) {
  std::unique_ptr<GlContext> egl;
  try {
    egl = GlContext::create(Backend::egl);
  } catch (const Error& e) {
    GTEST_SKIP() << "no EGL here: " << e.what();
  }
  Volume v = test::blobPhantom();
  TransferFunction tf = test::constantTf({0.9, 0.6, 0.3}, 0.05);
  tf.opacity = {{0, 0}, {300, 0.6}};
  Camera cam = CameraSpec{}.resolve(v.bounds());
  RenderSettings s;
  s.width = s.height = 64;
  auto renderWith = [&](GlContext& context) {
    context.makeCurrent();
    Raycaster r(context);
    r.upload(v, TextureFormat::r32f);
    return r.render(test::frameOf(v, tf, cam, s, 0.5));
  };
  Image a = renderWith(test::sharedContext());
  Image b = renderWith(*egl);
  Image c = renderWith(test::sharedContext());  // and back again
  EXPECT_LT(test::maxDifference(a, b, 4), 1e-5);
  EXPECT_LT(test::maxDifference(a, c, 4), 1e-5);
  EXPECT_GT(a.at(32, 32).a, 0.05f);
}

}  // namespace
}  // namespace volray
