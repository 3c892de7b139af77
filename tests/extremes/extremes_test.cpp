// Numerical stability at the extremes (ctest -L extremes). Each case asserts that no pixel
// is NaN or infinite, and an error bound against an analytic value or the CPU reference.
// Limits (not bugs) are documented in the README's "Extremes" table.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "core/reference.hpp"
#include "io/volume_reader.hpp"
#include "support/frames.hpp"
#include "support/gl_fixture.hpp"
#include "support/image_checks.hpp"
#include "support/phantoms.hpp"
#include "support/temp_dir.hpp"

namespace volray {
namespace {

void expectFinite(const Image& im) {
  for (std::size_t p = 0; p < im.pixels.size(); ++p)
    for (int c = 0; c < 4; ++c)
      ASSERT_TRUE(std::isfinite(im.pixels[p][c]))
          << "pixel " << p % im.width << ", " << p / im.width;
}

double maxDifference(const Image& a, const Image& b) {
  return test::maxDifference(a, b, 4);
}

// An 11^3 cube of unit spacing seen straight on (orthographic): 10 mm deep everywhere.
struct Cube {
  Volume volume = test::constantCube(11, 1.0, 1.0);
  Camera camera;
  RenderSettings settings;
  Cube() {
    CameraSpec spec;
    spec.parallelScale = 2;
    camera = spec.resolve(volume.bounds());
    settings.width = settings.height = 8;
    settings.termination = 0;
  }
};

TEST(Extremes, StepLengthsFromAThousandthToTenVoxels) {
  Cube c;
  const double a = 0.1;
  for (double step : {1e-3, 1e-2, 0.1, 1.0, 3.3, 10.0}) {
    for (Classification k :
         {Classification::post, Classification::pre, Classification::preintegrated}) {
      c.settings.classification = k;
      Image im =
          test::renderVolume(c.volume, test::constantTf({1, 1, 1}, a), c.camera, c.settings, step);
      expectFinite(im);
      // float accumulation over 10^4 segments: 1e-3 still holds
      EXPECT_NEAR(im.at(4, 4).a, 1 - std::pow(1 - a, 10.0), 1e-3)
          << "step " << step << " " << toString(k);
    }
  }
}

// A shaded walk classifies in one loop and shades in another (GpuPlan::defersBlend), and
// software GL counts both loops' iterations against one budget of 65535 a pixel: its
// smallest step is twice the unshaded one's (at 40000 segments a shaded walk through this
// cube was cut short: alpha 0.579 for 0.651). Just above it the walk still reaches the far
// face; below it the step is refused, naming the reason, where the unshaded walk renders.
// (A shaded trilinear walk that takes f with its gradient does not defer: one loop, the
// unshaded walk's smallest step.)
TEST(Extremes, ShadedWalksAtTheSmallestStepSoftwareGlAllows) {
  Cube c;
  const double a = 0.1;
  TransferFunction tf = test::constantTf({1, 1, 1}, a);
  c.settings.shading.model = ShadingModel::blinnPhong;
  RenderSettings oneLoop = c.settings;
  c.settings.gradient = GradientSource::sobel;  // a texture of the gradient alone: deferred
  Raycaster raycaster(test::sharedContext());
  raycaster.upload(c.volume, TextureFormat::r32f);
  Frame shaded = test::frameOf(c.volume, tf, c.camera, c.settings, 1.0);
  ASSERT_TRUE(raycaster.planOf(shaded).defersBlend);
  double smallest = raycaster.minimumStep(shaded);
  RenderSettings flat = c.settings;
  flat.shading.model = ShadingModel::none;
  Frame unshaded = test::frameOf(c.volume, tf, c.camera, flat, 1.0);
  ASSERT_FALSE(raycaster.planOf(unshaded).defersBlend);
  EXPECT_NEAR(smallest / raycaster.minimumStep(unshaded), 2.0, 1e-3);
  Frame withField = test::frameOf(c.volume, tf, c.camera, oneLoop, 1.0);
  ASSERT_TRUE(raycaster.planOf(withField).samplesFieldWithGradient);
  ASSERT_FALSE(raycaster.planOf(withField).defersBlend);
  EXPECT_EQ(raycaster.minimumStep(withField), raycaster.minimumStep(unshaded));
  Image im = raycaster.render(test::frameOf(c.volume, tf, c.camera, c.settings, smallest * 1.01));
  expectFinite(im);
  EXPECT_NEAR(im.at(4, 4).a, 1 - std::pow(1 - a, 10.0), 1e-3);  // some 18700 segments, all taken
  double below = smallest * 0.75;
  try {
    raycaster.render(test::frameOf(c.volume, tf, c.camera, c.settings, below));
    ADD_FAILURE() << "a step below the smallest was rendered";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("two loop iterations each"), std::string::npos)
        << e.what();
  }
  im = raycaster.render(test::frameOf(c.volume, tf, c.camera, flat, below));
  EXPECT_NEAR(im.at(4, 4).a, 1 - std::pow(1 - a, 10.0), 1e-3);
}

TEST(Extremes, OpacitiesZeroTinyNearOneAndOne) {
  Cube c;
  for (double a : {0.0, 1e-7, 1 - 1e-7, 1.0}) {
    for (Classification k : {Classification::post, Classification::preintegrated}) {
      c.settings.classification = k;
      Image im = test::renderVolume(c.volume, test::constantTf({1, 0.5, 0.25}, a), c.camera,
                                    c.settings, 0.5);
      expectFinite(im);
      double alpha = a >= 1 ? 1.0 : -std::expm1(10 * std::log1p(-a));
      EXPECT_NEAR(im.at(4, 4).a, alpha, 1e-5) << "a = " << a << " " << toString(k);
      EXPECT_LE(im.at(4, 4).r, im.at(4, 4).a + 1e-6);  // premultiplied colour never exceeds alpha
    }
  }
}

// The TF table at its limits: 2 texels (the scene's least), the context's
// GL_MAX_TEXTURE_SIZE (the most a 1D texture takes here), and one above it, refused before
// any work with that limit. The cube's constant field gives alpha = 1 - (1 - a)^10 at
// every size.
TEST(Extremes, TransferFunctionTablesAtTheirLimits) {
  Cube c;
  test::sharedContext();
  GLint maxTexture = 0;
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &maxTexture);
  ASSERT_GE(maxTexture, 2);
  const double a = 0.2, alpha = 1 - std::pow(1 - a, 10.0);
  for (int size : {2, maxTexture - 1, maxTexture}) {
    c.settings.tfTableSize = size;
    Image im = test::renderVolume(c.volume, test::constantTf({1, 0.5, 0.25}, a), c.camera,
                                  c.settings, 0.5);
    expectFinite(im);
    EXPECT_NEAR(im.at(4, 4).a, alpha, 1e-5) << size;
  }
  c.settings.tfTableSize = maxTexture + 1;
  try {
    test::renderVolume(c.volume, test::constantTf({1, 0.5, 0.25}, a), c.camera, c.settings, 0.5);
    ADD_FAILURE() << "a table of " << maxTexture + 1 << " texels was not refused";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("GL_MAX_TEXTURE_SIZE"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(std::to_string(maxTexture)), std::string::npos)
        << e.what();
  }
}

TEST(Extremes, ExtinctionSoLargeOneStepIsOpaque) {
  Cube c;
  c.settings.background = {0, 1, 0};
  TransferFunction tf = test::constantTf({1, 0, 0}, 1 - 1e-12);  // kappa = 27.6 per mm
  tf.unitDistance = 1e-3;                                        // kappa = 27600 per mm
  for (Classification k : {Classification::post, Classification::preintegrated}) {
    c.settings.classification = k;
    Image im = test::renderVolume(c.volume, tf, c.camera, c.settings, 2.0);
    expectFinite(im);
    EXPECT_FLOAT_EQ(im.at(4, 4).a, 1.0f) << toString(k);
    EXPECT_NEAR(im.at(4, 4).r, 1.0, 1e-6);
    EXPECT_NEAR(im.at(4, 4).g, 0.0, 1e-6);  // no background shows through
  }
}

TEST(Extremes, ConstantVolumeHasNoGradientAndPreintegrationOnTheDiagonal) {
  Cube c;
  c.settings.shading.model = ShadingModel::blinnPhong;
  for (GradientSource g :
       {GradientSource::central, GradientSource::precomputed, GradientSource::sobel}) {
    for (Classification k : {Classification::post, Classification::preintegrated}) {
      c.settings.gradient = g;
      c.settings.classification = k;
      Image im =
          test::renderVolume(c.volume, test::constantTf({1, 1, 1}, 0.2), c.camera, c.settings, 0.5);
      expectFinite(im);
      double alpha = 1 - std::pow(0.8, 10.0);
      EXPECT_NEAR(im.at(4, 4).r, 0.8 * alpha, 1e-4)
          << toString(g) << " " << toString(k);  // c (ka + kd)
    }
  }
}

// NaN and infinite voxels are rejected at load (documented), naming the voxel.
// A file with NaN and infinite voxels loads with a warning giving the counts (CONTRACT §11)
// and renders with no NaN or Inf in any pixel, whatever the blend or texture format.
TEST(Extremes, NanAndInfiniteVoxelsLoadMaskedAndRenderFinite) {
  test::TempDir dir;
  Volume v = test::blobPhantom();
  std::vector<float>& values = v.editValues();
  for (std::size_t n = 0; n < values.size(); n += 7)
    values[n] = n % 3 == 0 ? NAN : (n % 3 == 1 ? INFINITY : -INFINITY);
  writeVolume(dir.file("bad.vti"), v);  // the writer does not validate
  Volume read = readVolume(dir.file("bad.vti"));
  ASSERT_TRUE(read.masked());
  ASSERT_FALSE(read.warnings.empty());
  EXPECT_NE(read.warnings.back().find("voxels are not finite"), std::string::npos);
  TransferFunction tf = test::constantTf({1, 0.5, 0.2}, 0.3);
  Camera camera = CameraSpec{}.resolve(read.bounds());
  for (Blend blend :
       {Blend::composite, Blend::mip, Blend::minip, Blend::average, Blend::isosurface})
    for (TextureFormat format : {TextureFormat::r32f, TextureFormat::r16}) {
      RenderSettings s;
      s.width = s.height = 16;
      s.blend = blend;
      if (blend == Blend::isosurface) s.iso = 50;
      s.shading.model = ShadingModel::blinnPhong;
      expectFinite(test::renderVolume(read, tf, camera, s, 0.5, format));
    }
}

TEST(Extremes, FullInt16RangeAndFloatsNearTenToThe30) {
  Volume i16 = test::makeVolume(
      {16, 16, 16}, glm::dvec3(1.0), glm::dvec3(0),
      [](const glm::dvec3& p) {
        return std::round(-32768 + 65535 * (p.x + 16 * p.y + 256 * p.z) / 4095.0);
      },
      ScalarType::i16);
  EXPECT_EQ(i16.minValue, -32768);
  EXPECT_EQ(i16.maxValue, 32767);
  TransferFunction tf;
  tf.color = {{-32768, {0, 0, 1}}, {32767, {1, 0, 0}}};
  tf.opacity = {{-32768, 0}, {32767, 0.2}};
  Camera cam = CameraSpec{}.resolve(i16.bounds());
  RenderSettings s;
  s.width = s.height = 16;
  Image f32 = test::renderVolume(i16, tf, cam, s, 0.5, TextureFormat::r32f);
  Image r16 = test::renderVolume(i16, tf, cam, s, 0.5, TextureFormat::r16);
  expectFinite(f32);
  expectFinite(r16);
  EXPECT_LT(maxDifference(f32, r16), 2e-3);  // value - min fits 16 bits exactly

  Volume huge = test::makeVolume({8, 8, 8}, glm::dvec3(1.0), glm::dvec3(0),
                                 [](const glm::dvec3& p) { return (p.x - 3.5) * 2.5e29; });
  TransferFunction htf;
  htf.color = {{-1e30, {0, 1, 0}}, {1e30, {1, 0, 1}}};
  htf.opacity = {{-1e30, 0.1}, {1e30, 0.5}};
  s.shading.model = ShadingModel::blinnPhong;
  Image im = test::renderVolume(huge, htf, CameraSpec{}.resolve(huge.bounds()), s, 0.5);
  expectFinite(im);
  EXPECT_GT(im.at(8, 8).a, 0.1f);
}

TEST(Extremes, DegenerateGridsOneByOneByNAndTwoCubed) {
  // 1 x 1 x N: the box of voxel centres has no width, so no ray enters it (a limit).
  Volume column =
      test::makeVolume({1, 1, 20}, glm::dvec3(1.0), glm::dvec3(0), [](auto&) { return 1.0; });
  RenderSettings s;
  s.width = s.height = 9;
  s.background = {0.25, 0.5, 0.75};
  Image im = test::renderVolume(column, test::constantTf({1, 1, 1}, 0.5),
                                CameraSpec{}.resolve(column.bounds()), s, 0.5);
  expectFinite(im);
  EXPECT_FLOAT_EQ(im.at(4, 4).a, 0.0f);
  EXPECT_FLOAT_EQ(im.at(4, 4).b, 0.75f);
  // 2 x 2 x 2 against the reference.
  Volume tiny = test::makeVolume({2, 2, 2}, glm::dvec3(1.0), glm::dvec3(0),
                                 [](const glm::dvec3& p) { return p.x + 2 * p.y + 4 * p.z; });
  TransferFunction tf;
  tf.color = {{0, {0, 0, 1}}, {7, {1, 1, 0}}};
  tf.opacity = {{0, 0.1}, {7, 0.9}};
  s.termination = 0;
  Camera cam = CameraSpec{}.resolve(tiny.bounds());
  Image gpu = test::renderVolume(tiny, tf, cam, s, 0.01);
  Image ref = test::reference(tiny, tf, cam, s).image;
  expectFinite(gpu);
  EXPECT_LT(maxDifference(gpu, ref), 2e-3);
}

TEST(Extremes, AnisotropicSpacingAgainstTheReference) {
  Volume v = test::makeVolume({20, 20, 4}, {0.1, 0.1, 10}, glm::dvec3(0), [](const glm::dvec3& p) {
    return std::sin(p.x * 3) + std::cos(p.y * 2) + 0.05 * p.z;
  });
  TransferFunction tf;
  tf.color = {{-2, {0, 0, 1}}, {3, {1, 0.5, 0}}};
  tf.opacity = {{-2, 0.0}, {3, 0.6}};
  RenderSettings s;
  s.width = s.height = 12;
  s.termination = 0;
  CameraSpec spec;
  spec.azimuth = 30;
  spec.elevation = 40;
  Camera cam = spec.resolve(v.bounds());
  Image gpu = test::renderVolume(v, tf, cam, s, 0.005);
  Image ref = test::reference(v, tf, cam, s).image;
  expectFinite(gpu);
  EXPECT_LT(maxDifference(gpu, ref), 5e-3);
}

TEST(Extremes, CameraInsideTheVolumeSeesFromWhereItStands) {
  Cube c;
  CameraSpec spec;
  spec.position = glm::dvec3(5, 5, 5);  // the cube's centre
  spec.focalPoint = glm::dvec3(5, 6, 5);
  spec.viewUp = glm::dvec3(0, 0, 1);
  spec.viewAngle = 10;
  RenderSettings s = c.settings;
  s.width = s.height = 9;
  Image im = test::renderVolume(c.volume, test::constantTf({1, 1, 1}, 0.1),
                                spec.resolve(c.volume.bounds()), s, 0.1);
  expectFinite(im);
  EXPECT_NEAR(im.at(4, 4).a, 1 - std::pow(0.9, 5.0), 1e-3);  // 5 mm to the face
}

TEST(Extremes, RaysGrazingAnEdgeAndACorner) {
  Cube c;
  RenderSettings s = c.settings;
  s.width = s.height = 11;
  // Orthographic rays along +y on the plane x = 0 (a face) and through the edge x = z = 0.
  CameraSpec spec;
  spec.position = glm::dvec3(0, -50, 0);
  spec.focalPoint = glm::dvec3(0, 5, 0);
  spec.viewUp = glm::dvec3(0, 0, 1);
  spec.parallelScale = 5.5;  // pixel (5, 5) is the edge x = z = 0
  Image im = test::renderVolume(c.volume, test::constantTf({1, 1, 1}, 0.1),
                                spec.resolve(c.volume.bounds()), s, 0.5);
  expectFinite(im);
  // The box is closed (CONTRACT §1): rays on its face and along its edge cross its full
  // 10 mm depth, as the reference integrates them.
  Image ref = test::reference(c.volume, test::constantTf({1, 1, 1}, 0.1),
                              spec.resolve(c.volume.bounds()), s)
                  .image;
  const double full = 1 - std::pow(0.9, 10.0);
  EXPECT_NEAR(ref.at(5, 5).a, full, 1e-4);
  EXPECT_NEAR(im.at(5, 5).a, full, 1e-3);  // the edge x = z = 0
  EXPECT_NEAR(im.at(5, 2).a, full, 1e-3);  // the face x = 0
  EXPECT_EQ(im.at(0, 5).a, 0.0f);          // beyond the face: x < 0 misses the box
  // A diagonal ray through two opposite corners.
  CameraSpec diagonal;
  diagonal.position = glm::dvec3(-10, -10, -10);
  diagonal.focalPoint = glm::dvec3(10, 10, 10);
  diagonal.viewUp = glm::dvec3(0, 0, 1);
  diagonal.parallelScale = 1;
  s.width = s.height = 3;
  Image d = test::renderVolume(c.volume, test::constantTf({1, 1, 1}, 0.1),
                               diagonal.resolve(c.volume.bounds()), s, 0.5);
  expectFinite(d);
  EXPECT_NEAR(d.at(1, 1).a, 1 - std::pow(0.9, 10 * std::sqrt(3.0)), 2e-3);
}

TEST(Extremes, SixteenBitAgainstFloatOnATwelveBitCt) {
  Volume ct = test::makeVolume(
      {32, 32, 32}, glm::dvec3(0.8), glm::dvec3(0),
      [](const glm::dvec3& p) {
        return std::round(2047 + 2047 * std::sin(p.x * 0.4) * std::cos(p.y * 0.3) *
                                     std::sin(p.z * 0.2 + 1));
      },
      ScalarType::u16);
  TransferFunction tf;
  tf.color = {{0, {0, 0, 0}}, {4095, {1, 0.9, 0.8}}};
  tf.opacity = {{0, 0}, {2000, 0}, {2100, 0.5}, {4095, 0.5}};
  RenderSettings s;
  s.width = s.height = 32;
  s.shading.model = ShadingModel::blinnPhong;
  Camera cam = CameraSpec{}.resolve(ct.bounds());
  Image f32 = test::renderVolume(ct, tf, cam, s, 0.2, TextureFormat::r32f);
  Image r16 = test::renderVolume(ct, tf, cam, s, 0.2, TextureFormat::r16);
  expectFinite(r16);
  EXPECT_LT(maxDifference(f32, r16), 1e-2);
}

// A 4096 x 4096 image of the cube seen straight on (orthographic, the box's face filling
// the middle half): every pixel whose ray crosses the face holds the analytic
// 1 - 0.9^10, every other one the background, with the boundary where CONTRACT §5 puts it.
// The constant cube seen orthographically over 20 mm of height at W x H pixels: alpha is
// 1 - 0.9^10 on the cube's face and 0 off it, at pixels sampled across the whole image (so
// a row or band of rows read back wrong, or flipped, shows).
void expectCubeImage(int width, int height) {
  Cube c;
  RenderSettings s = c.settings;
  s.width = width;
  s.height = height;
  CameraSpec spec;
  spec.parallelScale = 10;  // 20 mm of view height over the 10 mm face
  Image im = test::renderVolume(c.volume, test::constantTf({1, 1, 1}, 0.1),
                                spec.resolve(c.volume.bounds()), s, 0.5);
  ASSERT_EQ(im.width, width);
  ASSERT_EQ(im.height, height);
  const double full = 1 - std::pow(0.9, 10.0), aspect = double(width) / height;
  int inside = 0, outside = 0;
  for (int j = 1; j < height; j += std::max(height / 42, 1) + 1)
    for (int i = 3; i < width; i += std::max(width / 46, 1) + 1) {
      ASSERT_TRUE(std::isfinite(im.at(i, j).a) && std::isfinite(im.at(i, j).r)) << i << ", " << j;
      // Pixel centre in mm from the face's centre; the face spans [-5, 5].
      double x = ((i + 0.5) / width - 0.5) * 20 * aspect, z = (0.5 - (j + 0.5) / height) * 20;
      bool hit = std::abs(x) < 5 - 1e-3 && std::abs(z) < 5 - 1e-3;
      bool miss = std::abs(x) > 5 + 1e-3 || std::abs(z) > 5 + 1e-3;
      if (hit) {
        EXPECT_NEAR(im.at(i, j).a, full, 1e-3) << i << ", " << j;
        ++inside;
      }
      if (miss) {
        EXPECT_EQ(im.at(i, j).a, 0.0f) << i << ", " << j;
        ++outside;
      }
    }
  EXPECT_GT(inside, 100);
  EXPECT_GT(outside, 300);
}

TEST(Extremes, A4096By4096Image) {
  expectCubeImage(4096, 4096);
}

// The largest image allowed, 2^27 pixels (16384 x 8192: a 2 GiB float target and a 2 GiB
// image; its single read-back overflowed inside Mesa until it went in bands), and one row
// more, refused before any work with the limit.
TEST(Extremes, AnImageAtThePixelLimit) {
  expectCubeImage(16384, 8192);
  Cube c;
  c.settings.width = 16384;
  c.settings.height = 8193;
  try {
    test::renderVolume(c.volume, test::constantTf({1, 1, 1}, 0.1), c.camera, c.settings, 0.5);
    ADD_FAILURE() << "16384 x 8193 was not refused";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("134217728"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace volray

namespace volray {
namespace {

// Single scattering (CONTRACT §10) in the cube lit from behind along the view axis: every
// sample scatters at cos theta = +1, so L = (1 - A) c (1 - e^-kD) + A c E p(1) k D e^-kD
// + bg e^-kD for any phase function (the derivation is in tests/gl/optical_models_test.cpp).
// Anisotropy g = +-0.999 (p(1) ~ 1.6e5 or ~1e-8), albedo 0 and 1, extinction 0 and
// infinite, the light volume at its smallest, and a point light inside the volume.
TEST(Extremes, SingleScatteringAtItsLimits) {
  Cube c;
  c.settings.model = OpticalModel::singleScattering;
  c.settings.background = {0.25, 0.25, 0.25};
  const glm::dvec3 color(0.8, 0.5, 0.2);
  const double kappa = 0.2, D = 10, E = 1e-3;  // E small: p(1) E stays ~100 at g = 0.999
  Light behind;
  behind.direction = glm::dvec3(0, 1, 0);
  behind.intensity = E;
  c.settings.scattering.lights = {behind};
  auto expected = [&](double A, const Phase& phase) {
    double through = std::exp(-kappa * D);
    return (1 - A) * color * (1 - through) +
           A * color * E * phaseValue(phase, 1) * kappa * D * through +
           c.settings.background * through;
  };
  TransferFunction tf = test::constantTf(color, 1 - std::exp(-kappa));
  for (PhaseFunction f : {PhaseFunction::henyeyGreenstein, PhaseFunction::schlick})
    for (double g : {-0.999, 0.999})
      for (double A : {0.0, 1.0}) {
        c.settings.scattering.albedo = A;
        c.settings.scattering.phase.function = f;
        c.settings.scattering.phase.g = g;
        Image im = test::renderVolume(c.volume, tf, c.camera, c.settings, 0.25);
        expectFinite(im);
        glm::dvec3 want = expected(A, c.settings.scattering.phase);
        for (int ch = 0; ch < 3; ++ch)
          EXPECT_NEAR(im.at(4, 4)[ch], want[ch], 1e-3 * std::max(1.0, want[ch]))
              << toString(f) << " g " << g << " albedo " << A;
      }
  c.settings.scattering.phase = Phase{};
  c.settings.scattering.albedo = 0.5;
  // No extinction: the background, exactly.
  Image clear =
      test::renderVolume(c.volume, test::constantTf(color, 0.0), c.camera, c.settings, 0.25);
  expectFinite(clear);
  EXPECT_FLOAT_EQ(clear.at(4, 4).r, 0.25f);
  // Infinite extinction lit from the front: the first segment is opaque and its midpoint
  // lies behind half a segment of it, in full shadow: L = (1 - A) c. (The integral's limit
  // as k -> inf keeps a lit skin of zero thickness, (1 - A) c + A c E p / 2: a limit of
  // sampling, stated in the README.)
  Light front = behind;
  front.direction = glm::dvec3(0, -1, 0);
  c.settings.scattering.lights = {front};
  for (ShadowMethod m : {ShadowMethod::ray, ShadowMethod::lightVolume}) {
    c.settings.scattering.shadows = m;
    c.settings.scattering.lightVolumeScale = 0.01;  // 2 texels per axis, the fewest
    Image opaque =
        test::renderVolume(c.volume, test::constantTf(color, 1.0), c.camera, c.settings, 0.25);
    expectFinite(opaque);
    if (m == ShadowMethod::ray) {
      for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(opaque.at(4, 4)[ch], 0.5 * color[ch], 1e-5);
    }
  }
  // A point light at the cube's centre: 1 / r^2 is bounded by the smallest spacing, so
  // nothing is infinite; what reaches the eye is at most (1 - A) c + A c E' p / s^2.
  c.settings.scattering.shadows = ShadowMethod::ray;
  Light inside;
  inside.position = c.volume.bounds().centre();
  inside.intensity = 4 * M_PI;
  c.settings.scattering.lights = {inside};
  Frame frame = test::frameOf(c.volume, tf, c.camera, c.settings, 0.25);
  Image lit = test::renderFrame(c.volume, frame);
  expectFinite(lit);
  ReferenceResult ref = renderReference(c.volume, frame, {});
  expectFinite(ref.image);
  for (const Image* im : {&lit, &ref.image})
    for (const auto& p : im->pixels)
      for (int ch = 0; ch < 3; ++ch)
        EXPECT_LE(p[ch], 0.5 * color[ch] + 0.5 * color[ch] * 1.0 + 0.25);
  EXPECT_LT(maxDifference(lit, ref.image), 0.02);
}

}  // namespace
}  // namespace volray
