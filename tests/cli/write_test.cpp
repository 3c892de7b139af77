// What volray writes, under a hostile environment: a full disk (ulimit -f) never replaces a
// good file and leaves no temporary, "-" is standard output, an output that is an input is
// refused, a symbolic link stays a link, racing writers leave one whole image.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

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

std::string bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

bool hasTemporaries(const std::string& dir) {
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().find(".part-") != std::string::npos) return true;
  return false;
}

struct WriteDir {
  test::TempDir dir;
  WriteDir() { writeVolume(dir.file("p.vti"), test::blobPhantom()); }
  std::string volume() const { return dir.file("p.vti"); }
  std::string folder() const { return fs::path(dir.file("p.vti")).parent_path().string(); }
};

TEST(Writes, AFullDiskNeverReplacesAGoodImage) {
  WriteDir d;
  for (const char* ext : {".png", ".tif", ".exr"}) {
    std::string out = d.dir.file(std::string("good") + ext);
    ASSERT_EQ(run("render " + d.volume() + " --size 32x32 -o " + out).status, 0);
    std::string before = bytes(out);
    // One block of 1 KiB: less than a 300 x 300 image needs in any format.
    auto r = shell("ulimit -f 1; volray render " + d.volume() + " --size 300x300 -o " + out);
    EXPECT_EQ(r.status, 1) << ext << ": " << r.output;
    EXPECT_NE(r.output.find(std::string("good") + ext), std::string::npos) << r.output;
    // The message names the file asked for, never the temporary it was written through.
    EXPECT_EQ(r.output.find(".part-"), std::string::npos) << r.output;
    EXPECT_EQ(bytes(out), before) << ext;
    EXPECT_FALSE(hasTemporaries(d.folder())) << ext;
  }
}

TEST(Writes, TextOutputsOnAFullDiskLeaveNothing) {
  WriteDir d;
  auto r = shell("ulimit -f 0; volray tf ct-bone -o " + d.dir.file("bone.json") + " 2>/dev/null");
  EXPECT_NE(r.status, 0);
  EXPECT_FALSE(fs::exists(d.dir.file("bone.json")));
  EXPECT_FALSE(hasTemporaries(d.folder()));
}

TEST(Writes, DashIsStandardOutput) {
  WriteDir d;
  auto r = shell("volray render " + d.volume() + " --size 24x16 -o - > " + d.dir.file("s.png"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("frame"), std::string::npos);  // the summary went to stderr
  Image im = readImage(d.dir.file("s.png"));
  EXPECT_EQ(im.width, 24);
  EXPECT_EQ(im.height, 16);
}

TEST(Writes, AnOutputThatIsAnInputIsRefused) {
  WriteDir d;
  ASSERT_EQ(run("tf ct-bone -o " + d.dir.file("t.json")).status, 0);
  std::string before = bytes(d.dir.file("t.json"));
  auto r = run("tf " + d.dir.file("t.json") + " -o " + d.dir.file("t.json") + " --format paraview");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("is also an input of this command"), std::string::npos) << r.output;
  EXPECT_EQ(bytes(d.dir.file("t.json")), before);
}

TEST(Writes, ASymbolicLinkStaysALink) {
  WriteDir d;
  fs::create_directories(d.dir.file("real"));
  fs::create_symlink(d.dir.file("real/image.png"), d.dir.file("link.png"));
  ASSERT_EQ(run("render " + d.volume() + " --size 20x20 -o " + d.dir.file("link.png")).status, 0);
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(d.dir.file("link.png"))));
  EXPECT_EQ(readImage(d.dir.file("real/image.png")).width, 20);
}

TEST(Writes, RacingWritersLeaveOneWholeImage) {
  WriteDir d;
  std::string out = d.dir.file("race.png");
  auto r = shell("for s in 48 64 80 96; do volray render " + d.volume() + " --size ${s}x${s} -o " +
                 out + " >/dev/null & done; wait");
  ASSERT_EQ(r.status, 0) << r.output;
  Image im = readImage(out);  // whole: one of the four, not a mix
  EXPECT_TRUE(im.width == 48 || im.width == 64 || im.width == 80 || im.width == 96);
  EXPECT_EQ(im.width, im.height);
  EXPECT_FALSE(hasTemporaries(d.folder()));
}

}  // namespace
}  // namespace volray
