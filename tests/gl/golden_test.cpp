// Golden images: small offscreen renders compared with committed PNGs (tests/golden/).
// Tolerances, in 8-bit units of the PNG: RMSE over all channels <= 0.5 / 255 and max
// absolute error <= 4 / 255. llvmpipe is deterministic on one machine; the slack covers
// LLVM code generation on other CPUs. On failure the actual image and a x10 difference
// image are written to $VOLRAY_GOLDEN_OUT (default: the working directory).
// Regenerate with tools/regenerate_goldens.sh (sets VOLRAY_UPDATE_GOLDEN=1).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <optional>

#include "core/scene.hpp"
#include "io/image_io.hpp"
#include "io/volume_reader.hpp"
#include "support/gl_fixture.hpp"
#include "support/phantoms.hpp"

#ifndef VOLRAY_SOURCE_DIR
#error "VOLRAY_SOURCE_DIR must be defined by the build"
#endif

namespace volray {
namespace {

namespace fs = std::filesystem;

constexpr double kMaxRmse = 0.5 / 255.0;
constexpr double kMaxAbs = 4.0 / 255.0;

// Quantises as the PNG writer does, so the comparison is on what the file holds.
double quantised(float v) {
  return std::floor(255.0 * std::clamp(double(v), 0.0, 1.0) + 0.5) / 255.0;
}

void compareWithGolden(const std::string& name, const Image& actual) {
  fs::path golden = fs::path(VOLRAY_SOURCE_DIR) / "tests" / "golden" / (name + ".png");
  if (std::getenv("VOLRAY_UPDATE_GOLDEN")) {
    writeImage(golden.string(), actual);
    GTEST_SKIP() << "wrote " << golden;
  }
  ASSERT_TRUE(fs::exists(golden)) << golden << " is missing: run tools/regenerate_goldens.sh";
  Image expected = readImage(golden.string());
  ASSERT_EQ(expected.width, actual.width);
  ASSERT_EQ(expected.height, actual.height);
  double sum = 0, worst = 0;
  Image diff(actual.width, actual.height);
  for (std::size_t p = 0; p < actual.pixels.size(); ++p) {
    for (int c = 0; c < 3; ++c) {
      double e = std::abs(quantised(actual.pixels[p][c]) - expected.pixels[p][c]);
      sum += e * e;
      worst = std::max(worst, e);
      diff.pixels[p][c] = float(std::min(1.0, 10 * e));
    }
    diff.pixels[p].a = 1;
  }
  double rmse = std::sqrt(sum / (3.0 * actual.pixels.size()));
  bool ok = rmse <= kMaxRmse && worst <= kMaxAbs;
  if (!ok) {
    const char* outDir = std::getenv("VOLRAY_GOLDEN_OUT");
    fs::path dir = outDir ? outDir : ".";
    fs::create_directories(dir);
    writeImage((dir / (name + ".actual.png")).string(), actual);
    writeImage((dir / (name + ".diff.png")).string(), diff);
  }
  EXPECT_LE(rmse, kMaxRmse) << name << ": RMSE " << rmse * 255 << "/255";
  EXPECT_LE(worst, kMaxAbs) << name << ": max error " << worst * 255 << "/255";
}

TransferFunction phantomTf() {
  TransferFunction tf;
  tf.color = {
      {0, {0.1, 0.2, 0.6}}, {60, {0.2, 0.8, 0.4}}, {150, {1.0, 0.7, 0.2}}, {300, {1, 0.2, 0.1}}};
  tf.opacity = {{0, 0}, {20, 0}, {60, 0.05}, {150, 0.3}, {300, 0.9}};
  return tf;
}

TEST(Golden, BlobPhantomPostInterpolative) {
  Volume v = test::blobPhantom();
  CameraSpec spec;
  spec.azimuth = 30;
  spec.elevation = 20;
  RenderSettings s;
  s.width = s.height = 128;
  compareWithGolden("phantom_post",
                    test::renderVolume(v, phantomTf(), spec.resolve(v.bounds()), s, 0.5));
}

TEST(Golden, BlobPhantomNearestOrthographicJitter) {
  Volume v = test::blobPhantom();
  CameraSpec spec;
  spec.parallelScale = 30;
  spec.azimuth = -60;
  RenderSettings s;
  s.width = 128;
  s.height = 96;
  s.interpolation = Interpolation::nearest;
  s.jitter = true;
  s.background = {0.2, 0.2, 0.25};
  compareWithGolden("phantom_nearest_ortho_jitter",
                    test::renderVolume(v, phantomTf(), spec.resolve(v.bounds()), s, 1.0));
}

// Each shading model and blend mode on the phantom (96 x 96).
struct PhantomCase {
  const char* name;
  Blend blend;
  ShadingModel shading;
};

TEST(Golden, BlobPhantomShadingAndBlendModes) {
  Volume v = test::blobPhantom();
  CameraSpec spec;
  spec.azimuth = 30;
  spec.elevation = 20;
  Camera cam = spec.resolve(v.bounds());
  const PhantomCase cases[] = {
      {"phantom_blinn_phong", Blend::composite, ShadingModel::blinnPhong},
      {"phantom_cook_torrance", Blend::composite, ShadingModel::cookTorrance},
      {"phantom_mip", Blend::mip, ShadingModel::none},
      {"phantom_minip", Blend::minip, ShadingModel::none},
      {"phantom_average", Blend::average, ShadingModel::none},
      {"phantom_isosurface", Blend::isosurface, ShadingModel::blinnPhong},
  };
  TransferFunction ramp;
  ramp.color = {{0, {0, 0, 0}}, {300, {1, 0.9, 0.7}}};
  ramp.opacity = {{0, 0}, {300, 1}};
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    RenderSettings s;
    s.width = s.height = 96;
    s.blend = c.blend;
    s.iso = 60;
    s.shading.model = c.shading;
    bool composite = c.blend == Blend::composite || c.blend == Blend::isosurface;
    compareWithGolden(c.name, test::renderVolume(v, composite ? phantomTf() : ramp, cam, s, 0.5));
  }
}

// The real CT, read once for all tests that use it; null when it has not been fetched.
const Volume* realCt() {
  static const std::optional<Volume> ct = []() -> std::optional<Volume> {
    fs::path path = fs::path(VOLRAY_SOURCE_DIR) / "data" / "cranium_ct.vti";
    if (!fs::exists(path)) return std::nullopt;
    return readVolume(path.string());
  }();
  return ct ? &*ct : nullptr;
}

TEST(Golden, RealCranialCtShadedAndIsosurface) {
  const Volume* ct = realCt();
  if (!ct)
    GTEST_SKIP() << "data/cranium_ct.vti is absent: run tools/fetch_data.sh to include this test";
  const Volume& v = *ct;
  Scene scene;
  scene.camera.azimuth = 180;
  RenderSettings s;
  s.width = s.height = 96;
  s.shading.model = ShadingModel::blinnPhong;
  TransferFunction tf = scene.resolveTransferFunction(v.minValue, v.maxValue);
  Camera cam = scene.camera.resolve(v.bounds());
  compareWithGolden("cranium_ct_blinn_phong",
                    test::renderVolume(v, tf, cam, s, resolveStep(s.step, v)));
  s.shading.model = ShadingModel::cookTorrance;
  compareWithGolden("cranium_ct_cook_torrance",
                    test::renderVolume(v, tf, cam, s, resolveStep(s.step, v)));
  s.shading.model = ShadingModel::blinnPhong;
  s.blend = Blend::isosurface;
  s.iso = 400;
  compareWithGolden("cranium_ct_isosurface",
                    test::renderVolume(v, tf, cam, s, resolveStep(s.step, v)));
  s.blend = Blend::mip;
  compareWithGolden("cranium_ct_mip", test::renderVolume(v, preset("grey", v.minValue, v.maxValue),
                                                         cam, s, resolveStep(s.step, v)));
}

TEST(Golden, RealCranialCt) {
  const Volume* ct = realCt();
  if (!ct)
    GTEST_SKIP() << "data/cranium_ct.vti is absent: run tools/fetch_data.sh to include this test";
  const Volume& v = *ct;
  Scene scene;
  scene.camera.azimuth = 180;
  RenderSettings s;
  s.width = s.height = 128;
  compareWithGolden("cranium_ct", test::renderVolume(
                                      v, scene.resolveTransferFunction(v.minValue, v.maxValue),
                                      scene.camera.resolve(v.bounds()), s, resolveStep(s.step, v)));
}

}  // namespace
}  // namespace volray
