// volray batch as a user runs it: a broken job among good ones, a killed batch resumed,
// shards that cover every view once, images equal to `volray render`'s, workers and
// backends that agree.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "io/image_io.hpp"
#include "io/volume_reader.hpp"
#include "support/image_checks.hpp"
#include "support/phantoms.hpp"
#include "support/run_volray.hpp"
#include "support/temp_dir.hpp"

namespace volray {
namespace {

namespace fs = std::filesystem;
using test::run;

// Two phantom volumes and a broken one, a small scene, and a manifest of 3 jobs x 4 views.
struct BatchDir {
  test::TempDir dir;
  explicit BatchDir(int frames = 4, int size = 40) {
    writeVolume(dir.file("a.vti"), test::blobPhantom());
    Volume b = test::blobPhantom();
    for (float& v : b.editValues()) v *= 0.7f;
    writeVolume(dir.file("b.vti"), b);
    dir.write("broken.vti", "<VTKFile type=\"ImageData\"> this is not a volume");
    dir.write("scene.json",
              R"({"volume": "a.vti", "transfer_function": "ramp", "render": {"width": )" +
                  std::to_string(size) + R"(, "height": 32, "step": 1}})");
    nlohmann::json jobs = nlohmann::json::array();
    for (const char* v : {"a.vti", "broken.vti", "b.vti"})
      jobs.push_back({{"scene", "scene.json"},
                      {"volume", v},
                      {"orbit", {{"frames", frames}, {"elevation", 15}}},
                      {"output", "out/{name}_{frame:02}.png"}});
    dir.write("batch.json", nlohmann::json{{"jobs", jobs}}.dump());
  }
  std::string manifest() const { return dir.file("batch.json"); }
  std::string out(const std::string& name) const { return dir.file("out/" + name); }
  std::set<std::string> images() const {
    std::set<std::string> names;
    if (!fs::exists(dir.file("out"))) return names;
    for (const auto& e : fs::directory_iterator(dir.file("out"))) names.insert(e.path().filename());
    return names;
  }
};

std::set<std::string> expectedImages(int frames) {
  std::set<std::string> names;
  for (const char* v : {"a", "b"})
    for (int k = 0; k < frames; ++k) {
      std::string n = std::string(v) + "_" + (k < 10 ? "0" : "") + std::to_string(k) + ".png";
      names.insert(n);
      names.insert(n + ".json");
    }
  return names;
}

TEST(Batch, ABrokenJobIsReportedAndTheOthersAreRendered) {
  BatchDir d;
  auto r = run("batch " + d.manifest() + " --progress lines");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("broken.vti: no WholeExtent in the ImageData element"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("8 done, 0 skipped, 4 failed"), std::string::npos) << r.output;
  EXPECT_EQ(d.images(), expectedImages(4));
}

TEST(Batch, ImagesEqualVolrayRenderOfTheirScene) {
  BatchDir d;
  run("batch " + d.manifest());
  for (const char* name : {"a_00.png", "a_03.png", "b_02.png"}) {
    // The scene written beside each image renders it again.
    auto r = run("render " + d.out(std::string(name) + ".json") + " -o " + d.dir.file("again.png"));
    ASSERT_EQ(r.status, 0) << r.output;
    Image batch = readImage(d.out(name)), again = readImage(d.dir.file("again.png"));
    EXPECT_LE(test::maxDifference(batch, again), 1.0 / 255) << name;
  }
  // The views differ: the orbit turns the camera.
  EXPECT_GT(test::maxDifference(readImage(d.out("a_00.png")), readImage(d.out("a_01.png"))),
            10.0 / 255);
}

TEST(Batch, ShardsCoverEveryViewExactlyOnce) {
  BatchDir d;
  std::set<std::string> seen;
  for (int i = 1; i <= 3; ++i) {
    std::set<std::string> before = d.images();
    run("batch " + d.manifest() + " --shard " + std::to_string(i) + "/3");
    std::set<std::string> after = d.images();
    for (const auto& n : after) {
      if (!before.count(n)) {
        EXPECT_TRUE(seen.insert(n).second) << n << " written twice";
      }
    }
    EXPECT_LT(after.size(), expectedImages(4).size() + (i == 3 ? 1 : 0)) << "shard " << i;
  }
  EXPECT_EQ(seen, expectedImages(4));
  EXPECT_NE(run("batch " + d.manifest() + " --shard 4/3").output.find("is not I/N"),
            std::string::npos);
}

TEST(Batch, AKilledBatchResumesWithoutRedoingFinishedImages) {
  BatchDir d(12, 400);  // big enough that the kill comes mid-batch
  BatchDir reference(12, 400);
  run("batch " + reference.manifest());
  pid_t pid = fork();
  if (pid == 0) {
    int null = open("/dev/null", O_WRONLY);
    dup2(null, 1);
    dup2(null, 2);
    execl(VOLRAY_EXE, VOLRAY_EXE, "batch", d.manifest().c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // Kill it once a few images exist (bounded: 60 s).
  auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (d.images().size() < 6 && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
  std::map<std::string, fs::file_time_type> finished;
  for (const auto& n : d.images())
    if (n.size() > 4 && n.substr(n.size() - 4) == ".png" && fs::exists(d.out(n + ".json")))
      finished[n] = fs::last_write_time(d.out(n));
  ASSERT_GE(finished.size(), 2u);
  ASSERT_LT(finished.size(), 24u) << "the batch ended before it was killed";
  auto r = run("batch " + d.manifest() + " --resume --progress none");
  EXPECT_NE(r.output.find("skipped"), std::string::npos) << r.output;
  EXPECT_EQ(d.images(), expectedImages(12));  // and no partial or temporary file
  for (const auto& [n, time] : finished) EXPECT_EQ(fs::last_write_time(d.out(n)), time) << n;
  for (const auto& n : expectedImages(12)) {
    if (n.substr(n.size() - 4) == ".png") {
      EXPECT_EQ(test::readFile(d.out(n)), test::readFile(reference.out(n))) << n;
    }
  }
}

TEST(Batch, TwoWorkersMakeTheSameImagesAsOne) {
  BatchDir one, two;
  run("batch " + one.manifest());
  auto r = run("batch " + two.manifest() + " --jobs 2");
  EXPECT_NE(r.output.find("8 done"), std::string::npos) << r.output;
  for (const auto& n : expectedImages(4)) {
    if (n.substr(n.size() - 4) == ".png") {
      EXPECT_EQ(test::readFile(one.out(n)), test::readFile(two.out(n))) << n;
    }
  }
}

TEST(Batch, TheShortFormAndTheEglBackend) {
  BatchDir d;
  auto r = run("batch --scene " + d.dir.file("scene.json") + " --orbit 3 -o '" +
               d.dir.file("turn/{name}-{frame}.exr") + "' " + d.dir.file("a.vti") + " " +
               d.dir.file("b.vti"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(fs::exists(d.dir.file("turn/b-2.exr")));
  // Scene flags apply to every job, before its views are made (--azimuth turns the start).
  auto sized =
      run("batch --scene " + d.dir.file("scene.json") + " --orbit 2 --size 20x10 " +
          "--azimuth 30 -o '" + d.dir.file("sized/{frame}.png") + "' " + d.dir.file("a.vti"));
  ASSERT_EQ(sized.status, 0) << sized.output;
  EXPECT_EQ(readImage(d.dir.file("sized/1.png")).width, 20);
  EXPECT_NE(test::readFile(d.dir.file("sized/1.png.json")).find("\"azimuth\": 210.0"),
            std::string::npos);
  EXPECT_NE(run("batch --scene " + d.dir.file("scene.json") + " --step -1 -o x.png " +
                d.dir.file("a.vti"))
                .output.find("--step (/render/step): must be positive"),
            std::string::npos);
  auto egl = run("batch --scene " + d.dir.file("scene.json") + " --orbit 3 --backend egl -o '" +
                 d.dir.file("egl/{name}-{frame}.exr") + "' " + d.dir.file("a.vti"));
  if (egl.status != 0) GTEST_SKIP() << "EGL is not available here: " << egl.output;
  EXPECT_NE(egl.output.find("backend egl"), std::string::npos) << egl.output;
  for (int k = 0; k < 3; ++k) {
    std::string n = "a-" + std::to_string(k) + ".exr";
    EXPECT_LE(test::maxDifference(readImage(d.dir.file("turn/" + n)),
                                  readImage(d.dir.file("egl/" + n)), 4),
              4.0 / 255);
  }
}

TEST(Batch, ManifestErrorsNameTheirJsonPath) {
  BatchDir d;
  d.dir.write("bad.json", R"({"jobs": [{"scene": "scene.json", "output": "x.png", "orbitt": 3}]})");
  EXPECT_NE(
      run("batch " + d.dir.file("bad.json")).output.find("bad.json: /jobs/0/orbitt: unknown field"),
      std::string::npos);
  d.dir.write("same.json", R"({"jobs": [{"scene": "scene.json", "output": "x.png",
                                          "orbit": {"frames": 2}}]})");
  EXPECT_NE(run("batch " + d.dir.file("same.json")).output.find("two views write"),
            std::string::npos);
  d.dir.write("over.json", R"({"jobs": [{"scene": "scene.json", "output": "o/{frame}.png",
                                          "overrides": {"render": {"step": -2}}}]})");
  auto r = run("batch " + d.dir.file("over.json"));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(
      r.output.find("over.json: /jobs/0/overrides/render/step (/render/step): must be positive"),
      std::string::npos)
      << r.output;
}

}  // namespace
}  // namespace volray

namespace volray {
namespace {

// A scene of several volumes (CONTRACT §12) through batch: each view equals `volray render`
// of the scene written beside it (its paths absolute, so it renders from anywhere), and
// the label map shows in it.
TEST(Batch, ScenesOfSeveralVolumesRenderAsTheirWrittenScenes) {
  test::TempDir dir;
  Volume blob = test::blobPhantom();
  writeVolume(dir.file("a.vti"), blob);
  writeVolume(dir.file("labels.vti"),
              test::makeVolume(
                  blob.dims, blob.spacing, blob.origin,
                  [](const glm::dvec3& p) { return p.x > 3 ? 2.0 : 0.0; }, ScalarType::u8));
  dir.write("labels.ctbl", "2 green 0 255 0 255\n");
  dir.write("scene.json", R"({"volumes": [{"volume": "a.vti", "transfer_function": "ramp"},
      {"volume": "labels.vti", "labels": {"table": "labels.ctbl", "opacity": 0.3}}],
      "render": {"width": 32, "height": 32, "step": 1}})");
  // The short form's volume replaces the scene's first.
  auto r = run("batch --scene " + dir.file("scene.json") + " --orbit 2 -o " +
               dir.file("out/{frame}.png") + " " + dir.file("a.vti"));
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* name : {"0.png", "1.png"}) {
    std::string image = dir.file(std::string("out/") + name);
    auto again = run("render " + image + ".json -o " + dir.file("again.png"));
    ASSERT_EQ(again.status, 0) << again.output;
    EXPECT_LE(test::maxDifference(readImage(image), readImage(dir.file("again.png"))), 1.0 / 255)
        << name;
  }
  auto alone = run("render " + dir.file("a.vti") + " --tf ramp --size 32 --step 1 -o " +
                   dir.file("alone.png"));
  ASSERT_EQ(alone.status, 0) << alone.output;
  EXPECT_GT(test::maxDifference(readImage(dir.file("out/0.png")), readImage(dir.file("alone.png"))),
            0.05);
}

}  // namespace
}  // namespace volray
