// Golden images: every tests/golden/<case>.json is a scene with its tolerance,
//   {"description": ..., "tolerance": {"rmse": R, "max_error": M}, "scene": {...}},
// rendered as `volray render` renders a scene file (Scene::parse, readVolume, resolve, the
// ray caster) and compared through the project's image comparison (io/image_compare: RMSE
// and max error over RGB) with <case>.png, after quantising as the PNG writer does. The
// tolerances, in [0, 1] units: RMSE 0.5/255 and max error 4/255 — llvmpipe is
// deterministic on one machine; the slack covers LLVM code generation on other CPUs. On
// failure the actual image and a x10 difference image go to $VOLRAY_GOLDEN_OUT.
// Regenerate with tools/dev/regenerate_goldens.sh (VOLRAY_UPDATE_GOLDEN=1) and look at them.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>

#include "core/frame.hpp"
#include "io/image_compare.hpp"
#include "io/image_io.hpp"
#include "io/volume_reader.hpp"
#include "support/gl_fixture.hpp"
#include "support/image_checks.hpp"
#include "support/phantoms.hpp"
#include "support/volume_files.hpp"

#ifndef VOLRAY_SOURCE_DIR
#error "VOLRAY_SOURCE_DIR must be defined by the build"
#endif

namespace volray {
namespace {

namespace fs = std::filesystem;

fs::path goldenDir() {
  return fs::path(VOLRAY_SOURCE_DIR) / "tests" / "golden";
}

std::vector<std::string> caseNames() {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(goldenDir()))
    if (e.path().extension() == ".json") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

// Volumes read once per test binary (the CT is 512 x 512 x 200).
const Volume& volumeAt(const std::string& path) {
  static std::map<std::string, Volume> cache;
  auto it = cache.find(path);
  if (it == cache.end()) it = cache.emplace(path, readVolume(path)).first;
  return it->second;
}

class Golden : public ::testing::TestWithParam<std::string> {};

TEST_P(Golden, MatchesItsImage) {
  const std::string name = GetParam();
  fs::path file = goldenDir() / (name + ".json");
  std::ifstream in(file);
  Json c = Json::parse(in);
  double maxRmse = c.at("tolerance").at("rmse"), maxError = c.at("tolerance").at("max_error");
  Scene scene = Scene::parse(c.at("scene"), file.string() + " /scene", goldenDir().string());
  if (!fs::exists(scene.volume))
    GTEST_SKIP() << scene.volume << " is absent: run tools/fetch_data.sh to include this case";
  const Volume& volume = volumeAt(scene.volume);
  Frame frame = resolve(scene, volume);
  Raycaster raycaster(test::sharedContext());
  raycaster.upload(volume, frame.settings().textureFormat);
  Image actual = test::quantised8(raycaster.render(frame));

  fs::path golden = goldenDir() / (name + ".png");
  if (std::getenv("VOLRAY_UPDATE_GOLDEN")) {
    writeImage(golden.string(), actual);
    GTEST_SKIP() << "wrote " << golden;
  }
  ASSERT_TRUE(fs::exists(golden)) << golden << " is missing: run tools/dev/regenerate_goldens.sh";
  Image expected = readImage(golden.string());
  ImageDifference d = compareImages(actual, expected);
  if (d.rmse > maxRmse || d.maxError > maxError) {
    const char* outDir = std::getenv("VOLRAY_GOLDEN_OUT");
    fs::path dir = outDir ? outDir : ".";
    fs::create_directories(dir);
    writeImage((dir / (name + ".actual.png")).string(), actual);
    writeImage((dir / (name + ".diff.png")).string(), errorImage(actual, expected, 0.1));
  }
  EXPECT_LE(d.rmse, maxRmse) << name << ": RMSE " << d.rmse * 255 << "/255";
  EXPECT_LE(d.maxError, maxError) << name << ": max error " << d.maxError * 255 << "/255 at ("
                                  << d.maxX << ", " << d.maxY << ")";
}

INSTANTIATE_TEST_SUITE_P(Cases, Golden, ::testing::ValuesIn(caseNames()),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });

// The committed phantom is the one the tests build (tools/dev/regenerate_goldens.sh rewrites it).
TEST(GoldenPhantom, TheCommittedFileIsTheBlobPhantom) {
  fs::path file = goldenDir() / "blob_phantom.vti";
  if (std::getenv("VOLRAY_UPDATE_GOLDEN")) writeVolume(file.string(), test::blobPhantom());
  Volume committed = readVolume(file.string()), built = test::blobPhantom();
  ASSERT_EQ(committed.dims, built.dims);
  test::expectSameVoxels(committed, built);
  EXPECT_EQ(committed.spacing, built.spacing);
  EXPECT_EQ(committed.origin, built.origin);
}

}  // namespace
}  // namespace volray
