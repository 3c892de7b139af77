// Annotated figures (CONTRACT §14) as `volray render` and `volray batch` write them: each
// annotation changes only its region, margin bands never cover the render, EXR keeps the
// render alone unless asked, and batch's --resume knows an annotated image is whole.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>

#include "core/figure.hpp"
#include "core/frame.hpp"
#include "core/scene.hpp"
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

struct FigureDir {
  test::TempDir dir;
  FigureDir() {
    writeVolume(dir.file("blob.vti"), test::blobPhantom());
    dir.write("scene.json", R"({"volume": "blob.vti", "transfer_function": "ramp",
        "camera": {"azimuth": 30, "elevation": 20}, "render": {"width": 240, "height": 200,
        "step": 0.5}})");
  }
  std::string render(const std::string& flags, const std::string& name) {
    auto r = run("render " + dir.file("scene.json") + " " + flags + " -o " + dir.file(name));
    EXPECT_EQ(r.status, 0) << flags << "\n" << r.output;
    return dir.file(name);
  }
  // The regions the layout gives these flags' annotations (the same scene and camera).
  Figure layout(const std::string& patch) {
    ScenePatch p;
    for (std::size_t start = 0; start < patch.size();) {
      std::size_t end = patch.find(' ', start);
      if (end == std::string::npos) end = patch.size();
      p.set(patch.substr(start, end - start), "test");
      start = end + 1;
    }
    Scene scene = Scene::load(dir.file("scene.json"), p);
    Volume volume = readVolume(dir.file("blob.vti"));
    Frame frame = resolve(scene, volume, {});
    FigureInputs in;
    in.width = 240;
    in.height = 200;
    in.camera = frame.camera();
    in.tf = &frame.tf();
    in.label = "label";
    return layoutFigure(scene.annotations, in);
  }
};

TEST(Annotations, EachChangesOnlyItsRegion) {
  FigureDir d;
  Image plain = readImage(d.render("--annotation-placement overlay", "plain.png"));
  struct Case {
    const char* flag;
    const char* patch;
    const char* region;
  } cases[] = {
      {"--orientation-marker", "orientation-marker=cube", "orientation_marker"},
      {"--orientation-marker=axes", "orientation-marker=axes", "orientation_marker"},
      {"--color-bar", "color-bar=true", "color_bar"},
      {"--scale-bar", "scale-bar=true", "scale_bar"},
      {"--label label", "label=label", "label"},
  };
  for (const Case& c : cases) {
    Image im =
        readImage(d.render(std::string(c.flag) + " --annotation-placement overlay", "a.png"));
    ASSERT_EQ(im.width, plain.width);
    FigureRect r =
        d.layout(std::string(c.patch) + " annotation-placement=overlay").regions.at(c.region);
    int changed = 0, outside = 0;
    for (int j = 0; j < im.height; ++j)
      for (int i = 0; i < im.width; ++i)
        if (glm::any(glm::greaterThan(glm::abs(glm::vec3(im.at(i, j)) - glm::vec3(plain.at(i, j))),
                                      glm::vec3(0.5f / 255)))) {
          ++changed;
          outside += !r.contains(i, j);
        }
    EXPECT_GT(changed, 20) << c.flag << " drew nothing";
    EXPECT_EQ(outside, 0) << c.flag << " drew outside its region";
  }
}

TEST(Annotations, MarginBandsNeverCoverTheRender) {
  FigureDir d;
  Image plain = readImage(d.render("", "plain.png"));
  std::string all =
      "--orientation-marker --color-bar --scale-bar --label \"{name} {camera.azimuth}\"";
  Image im = readImage(d.render(all, "all.png"));
  Figure f = d.layout("orientation-marker=cube color-bar=true scale-bar=true label=x");
  ASSERT_EQ(im.width, f.width);
  ASSERT_EQ(im.height, f.height);
  EXPECT_GT(im.height, plain.height);
  Image inner(plain.width, plain.height);
  for (int j = 0; j < plain.height; ++j)
    for (int i = 0; i < plain.width; ++i) inner.at(i, j) = im.at(i + f.imageX, j + f.imageY);
  EXPECT_EQ(test::maxDifference(inner, plain), 0.0);
  // The same scene written beside as JSON renders it again (the annotations are scene fields).
  auto r = run("render " + d.dir.file("scene.json") + " " + all + " --json -o " +
               d.dir.file("again.png"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(test::maxDifference(readImage(d.dir.file("again.png")), im), 0.0);
}

TEST(Annotations, ExrHoldsTheRenderAloneUnlessAsked) {
  FigureDir d;
  Image plain = readImage(d.render("", "plain.exr"));
  Image kept = readImage(d.render("--color-bar", "kept.exr"));
  EXPECT_EQ(kept.height, plain.height);
  EXPECT_EQ(test::maxDifference(kept, plain, 4), 0.0);
  d.dir.write("exr.json", R"({"volume": "blob.vti", "transfer_function": "ramp",
      "render": {"width": 240, "height": 200, "step": 0.5},
      "annotations": {"color_bar": true, "exr": true}})");
  auto r = run("render " + d.dir.file("exr.json") + " -o " + d.dir.file("asked.exr"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_GT(readImage(d.dir.file("asked.exr")).height, plain.height);
}

TEST(Annotations, BatchLabelsEachViewAndResumesAnnotatedImages) {
  FigureDir d;
  auto batch = [&](const std::string& more) {
    return run("batch --scene " + d.dir.file("scene.json") +
               " --orbit 3 --label \"view {frame}\" " + "--scale-bar -o " +
               d.dir.file("out/{frame}.png") + " " + d.dir.file("blob.vti") + " --progress none " +
               more);
  };
  auto r = batch("");
  ASSERT_EQ(r.status, 0) << r.output;
  Image v0 = readImage(d.dir.file("out/0.png")), v1 = readImage(d.dir.file("out/1.png"));
  EXPECT_GT(v0.height, 200);
  // The labels differ ("view 0", "view 1"): rows of the label band differ.
  FigureRect label = d.layout("label=x scale-bar=true").regions.at("label");
  double most = 0;
  for (int j = label.y0; j < label.y1; ++j)
    for (int i = 0; i < v0.width; ++i)
      most = std::max(most, double(std::abs(v0.at(i, j).r - v1.at(i, j).r)));
  EXPECT_GT(most, 0.3);
  auto again = batch("--resume");
  EXPECT_NE(again.output.find("0 done, 3 skipped"), std::string::npos) << again.output;
}

TEST(Annotations, RefusedBeforeAnyWork) {
  FigureDir d;
  auto r = run("render " + d.dir.file("scene.json") + " --scale-bar --scale-bar-length 900 -o " +
               d.dir.file("x.png"));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("/annotations/scale_bar_length: 900 mm is"), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(d.dir.file("x.png")));
  r = run("render " + d.dir.file("scene.json") + " --label {camera.azimut} -o " +
          d.dir.file("x.png"));
  EXPECT_NE(r.output.find("--label (/annotations/label): {camera.azimut} is not"),
            std::string::npos)
      << r.output;
  r = run("render " + d.dir.file("scene.json") + " --font-size 2 -o " + d.dir.file("x.png"));
  EXPECT_NE(r.output.find("--font-size (/annotations/font_size): must be in [6, 200]"),
            std::string::npos)
      << r.output;
}

}  // namespace
}  // namespace volray
