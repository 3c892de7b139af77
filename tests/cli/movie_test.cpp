// Movies from batch (CONTRACT §13) as a user makes them: every frame in the file, the first
// decoding to `volray render` of its view, a killed job resumed or a job in shards equal to
// an uninterrupted run's movie byte for byte, the orbits' cameras, and the refusals.
#include "io/movie.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <thread>

#include "io/image_compare.hpp"
#include "io/image_io.hpp"
#include "io/volume_reader.hpp"
#include "support/phantoms.hpp"
#include "support/run_volray.hpp"
#include "support/temp_dir.hpp"

namespace volray {
namespace {

namespace fs = std::filesystem;
using test::run;
using test::shell;

bool haveFfmpeg() {
  return shell("command -v ffmpeg && command -v ffprobe").status == 0;
}
#define REQUIRE_FFMPEG()                                                               \
  if (!haveFfmpeg()) {                                                                 \
    if (std::getenv("CI")) FAIL() << "ffmpeg is missing (tools/setup.sh installs it)"; \
    GTEST_SKIP() << "ffmpeg is not installed";                                         \
  }

struct MovieDir {
  test::TempDir dir;
  explicit MovieDir(int width = 96, int height = 80) {
    writeVolume(dir.file("blob.vti"), test::blobPhantom());
    dir.write("scene.json", R"({"volume": "blob.vti", "transfer_function": "ramp",
        "camera": {"elevation": 20}, "render": {"width": )" +
                                std::to_string(width) + R"(, "height": )" + std::to_string(height) +
                                R"(, "step": 0.5}})");
  }
  std::string batch(int frames, const std::string& output, const std::string& more = "") {
    return "batch --scene " + dir.file("scene.json") + " --orbit " + std::to_string(frames) +
           " -o '" + dir.file(output) + "' " + dir.file("blob.vti") + " --progress none " + more;
  }
};

// Decodes frame `n` of the movie to a PNG beside it.
Image decodedFrame(const std::string& movie, int n, const std::string& png) {
  auto r = shell("ffmpeg -v error -y -i " + movie + " -vf \"select=eq(n\\," + std::to_string(n) +
                 ")\" -frames:v 1 " + png);
  EXPECT_EQ(r.status, 0) << r.output;
  return readImage(png);
}

TEST(Movie, EveryFrameIsInTheFileAndTheFirstIsTheRenderOfItsView) {
  REQUIRE_FFMPEG();
  MovieDir d;
  for (const char* ext : {"mp4", "webm", "gif"}) {
    std::string movie = d.dir.file(std::string("out/blob.") + ext);
    auto r = run(d.batch(24, std::string("out/{name}.") + ext));
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("24 frames at 30 fps"), std::string::npos) << r.output;
    EXPECT_EQ(countMovieFrames(movie), 24) << ext;
    EXPECT_FALSE(fs::exists(movie + ".frames")) << "the frames stay after the encode";
    // The sidecar holds the scene and each frame's camera.
    auto sidecar = nlohmann::json::parse(test::readFile(movie + ".json"));
    EXPECT_EQ(sidecar["movie"]["frames"], 24);
    EXPECT_EQ(sidecar["cameras"].size(), 24u);
    EXPECT_DOUBLE_EQ(sidecar["cameras"][6]["azimuth"].get<double>(), 90.0);
    // Frames 0 and 6 against `volray render` of their views.
    for (int n : {0, 6}) {
      auto render = run("render " + d.dir.file("scene.json") + " --azimuth " +
                        std::to_string(n * 15) + " -o " + d.dir.file("view.png"));
      ASSERT_EQ(render.status, 0) << render.output;
      Image frame = decodedFrame(movie, n, d.dir.file("frame.png"));
      ImageDifference diff = compareImages(readImage(d.dir.file("view.png")), frame);
      EXPECT_GE(diff.psnr, 35.0) << ext << " frame " << n;
    }
  }
  // Quality and frame rate reach the encoder.
  auto low = run(d.batch(24, "low/{name}.mp4", "--quality low --fps 12"));
  ASSERT_EQ(low.status, 0) << low.output;
  EXPECT_LT(fs::file_size(d.dir.file("low/blob.mp4")), fs::file_size(d.dir.file("out/blob.mp4")));
  auto rate = shell(
      "ffprobe -v error -select_streams v:0 -show_entries stream=r_frame_rate -of "
      "csv=p=0 " +
      d.dir.file("low/blob.mp4"));
  EXPECT_EQ(rate.output, "12/1\n");
}

TEST(Movie, AKilledMovieJobResumedEqualsAnUninterruptedOne) {
  REQUIRE_FFMPEG();
  MovieDir whole(320, 240), killed(320, 240);
  ASSERT_EQ(run(whole.batch(16, "{name}.mp4")).status, 0);
  std::string frames = killed.dir.file("blob.mp4.frames");
  std::string cmd = std::string(VOLRAY_EXE) + " " + killed.batch(16, "{name}.mp4");
  pid_t pid = fork();
  if (pid == 0) {
    int null = open("/dev/null", O_WRONLY);
    dup2(null, 1);
    dup2(null, 2);
    execl("/bin/bash", "bash", "-c", ("exec " + cmd).c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  auto count = [&] {
    std::size_t n = 0;
    std::error_code ec;
    if (fs::is_directory(frames, ec))
      for (const auto& e : fs::directory_iterator(frames, ec)) n += e.path().extension() == ".png";
    return n;
  };
  auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (count() < 4 && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
  ASSERT_FALSE(fs::exists(killed.dir.file("blob.mp4"))) << "the job ended before it was killed";
  std::size_t kept = count();
  ASSERT_GE(kept, 4u);
  auto r = run(killed.batch(16, "{name}.mp4", "--resume"));
  ASSERT_EQ(r.status, 0) << r.output;
  // The frames that were whole were not rendered again (the last one seen may have been a
  // temporary, or cut short).
  int done = -1, skipped = -1;
  std::size_t at = r.output.find(" done, ");
  ASSERT_NE(at, std::string::npos) << r.output;
  std::sscanf(r.output.c_str() + r.output.rfind('\n', at) + 1, "%d done, %d skipped", &done,
              &skipped);
  EXPECT_EQ(done + skipped, 16) << r.output;
  EXPECT_GE(skipped, int(kept) - 2) << r.output;
  EXPECT_GE(skipped, 2) << r.output;
  EXPECT_EQ(test::readFile(killed.dir.file("blob.mp4")),
            test::readFile(whole.dir.file("blob.mp4")));
  // Resumed again: nothing to do, the movie stays.
  auto again = run(killed.batch(16, "{name}.mp4", "--resume"));
  EXPECT_NE(again.output.find("0 done, 16 skipped"), std::string::npos) << again.output;
}

TEST(Movie, ShardsMakeTheMovieOfOneProcess) {
  REQUIRE_FFMPEG();
  MovieDir one, shards;
  ASSERT_EQ(run(one.batch(9, "{name}.gif")).status, 0);
  auto first = run(shards.batch(9, "{name}.gif", "--shard 1/2"));
  ASSERT_EQ(first.status, 0) << first.output;
  EXPECT_NE(first.output.find("5 of 9 frames whole"), std::string::npos) << first.output;
  EXPECT_FALSE(fs::exists(shards.dir.file("blob.gif")));
  auto second = run(shards.batch(9, "{name}.gif", "--shard 2/2"));
  ASSERT_EQ(second.status, 0) << second.output;
  EXPECT_EQ(test::readFile(shards.dir.file("blob.gif")), test::readFile(one.dir.file("blob.gif")));
}

TEST(Movie, OrbitsTurnRockAndSweepTheCamera) {
  MovieDir d(16, 16);
  auto camera = [&](const std::string& dir, int k) {
    return nlohmann::json::parse(
        test::readFile(d.dir.file(dir + "/" + std::to_string(k) + ".png.json")))["camera"];
  };
  ASSERT_EQ(run(d.batch(8, "rock/{frame}.png", "--orbit-kind rock --orbit-angle 20")).status, 0);
  ASSERT_EQ(run(d.batch(8, "sweep/{frame}.png", "--orbit-kind elevation --orbit-angle 40")).status,
            0);
  for (int k = 0; k < 8; ++k) {
    double wave = std::sin(2 * std::numbers::pi * k / 8);
    EXPECT_NEAR(camera("rock", k).value("azimuth", 0.0), 20 * wave, 1e-9) << k;
    EXPECT_NEAR(camera("sweep", k).value("elevation", 0.0), 20 + 40 * wave, 1e-9) << k;
  }
  // A sweep that would pass the pole (20 + 70 >= 90) is refused before any work.
  auto pole = run(d.batch(8, "pole/{frame}.png", "--orbit-kind elevation --orbit-angle 70"));
  EXPECT_EQ(pole.status, 1);
  EXPECT_NE(pole.output.find("passes a pole"), std::string::npos) << pole.output;
  EXPECT_FALSE(fs::exists(d.dir.file("pole")));
  // A manifest's orbit without "frames": 61 views (a smooth loop).
  d.dir.write("jobs.json", R"({"jobs": [{"scene": "scene.json", "orbit": {"kind": "turn"},
                                         "output": "loop/{frame:02}.png"}]})");
  ASSERT_EQ(run("batch " + d.dir.file("jobs.json") + " --progress none").status, 0);
  EXPECT_TRUE(fs::exists(d.dir.file("loop/60.png")));
  EXPECT_FALSE(fs::exists(d.dir.file("loop/61.png")));
}

TEST(Movie, RefusalsComeBeforeAnyWork) {
  MovieDir d(16, 16);
  struct Case {
    std::string args, message;
  } cases[] = {
      {d.batch(4, "{name}_{frame}.mp4"), "a movie holds every frame of its job: no {frame}"},
      {d.batch(4, "{name}.mp4", "--fps 0"), "--fps: must be in [1, 120]"},
      {d.batch(4, "{frame}.png", "--fps 24"), "--fps: is for movies"},
      {d.batch(4, "{name}.mp4", "--quality best"), "--quality: is not one of high|medium|low"},
      {d.batch(4, "{frame}.png", "--orbit-angle 10"), "--orbit-angle: is for --orbit-kind"},
      {d.batch(4, "{frame}.png", "--orbit-kind rock --orbit-angle 0"),
       "--orbit-angle: must be in (0, 180]"},
  };
  for (const Case& c : cases) {
    auto r = run(c.args);
    EXPECT_EQ(r.status, 1) << c.args;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << c.args << "\n" << r.output;
  }
  d.dir.write("jobs.json", R"({"jobs": [{"scene": "scene.json", "output": "a.png", "fps": 24}]})");
  EXPECT_NE(
      run("batch " + d.dir.file("jobs.json")).output.find("jobs.json: /jobs/0/fps: is for movies"),
      std::string::npos);
}

}  // namespace
}  // namespace volray
