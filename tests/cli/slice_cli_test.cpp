// `volray slice` and batch's slice views (CONTRACT §15) as a user runs them: the image's
// description says its grid, a label map is drawn over a slice in its colours without a
// colour between two labels, batch writes one slice a view (and --resume keeps them), and
// each mistake is refused naming its flag or field before anything is written.
#include <gtest/gtest.h>

#include <filesystem>

#include "core/json_fields.hpp"
#include "io/image_io.hpp"
#include "io/volume_reader.hpp"
#include "support/phantoms.hpp"
#include "support/run_volray.hpp"
#include "support/temp_dir.hpp"

namespace volray {
namespace {

namespace fs = std::filesystem;
using test::run;

struct SliceDir {
  test::TempDir dir;
  SliceDir() { writeVolume(dir.file("blob.vti"), test::blobPhantom()); }
  Json description(const std::string& png) {
    return parseJson(readImageDescription(dir.file(png)), png)["volray_slice"];
  }
};

TEST(SliceCli, WritesTheSliceItsDescriptionNames) {
  SliceDir d;
  auto r = run("slice " + d.dir.file("blob.vti") + " -o " + d.dir.file("c.png") +
               " --plane coronal --position 2.5 --window 1 --level 0.5 --plain");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("coronal y = 2.5 mm"), std::string::npos) << r.output;
  Json j = d.description("c.png");
  EXPECT_EQ(j["plane"], "coronal");
  EXPECT_DOUBLE_EQ(j["positions"][0].get<double>(), 2.5);
  EXPECT_EQ(j["down"], Json::array({0, 0, -1}));  // superior up
  Volume v = readVolume(d.dir.file("blob.vti"));
  Image image = readImage(d.dir.file("c.png"));
  EXPECT_EQ(image.width, int(std::floor((v.bounds().size().x) / v.smallestSpacing() + 1e-6)) + 1);
}

TEST(SliceCli, LabelsAreDrawnInTheirColoursNeverBetweenTwo) {
  SliceDir d;
  // Labels 1 (left half, x < 0) and 3 (right half) on the phantom's grid.
  Volume labels = test::blobPhantom();
  for (int k = 0; k < labels.dims.z; ++k)
    for (int j = 0; j < labels.dims.y; ++j)
      for (int i = 0; i < labels.dims.x; ++i)
        labels.editValues()[(std::size_t(k) * labels.dims.y + j) * labels.dims.x + i] =
            i < labels.dims.x / 2 ? 1 : 3;
  labels.finalize("labels");
  writeVolume(d.dir.file("labels.vti"), labels);
  d.dir.write("table.txt",  // ITK-SNAP's: IDX R G B A(opacity) VIS MSH LABEL
              "# ITK-SnAP Label Description File\n"
              "1 255 0 0 1 1 1 \"one\"\n2 0 255 0 1 1 1 \"two\"\n3 0 0 255 1 1 1 \"three\"\n");
  auto r = run("slice " + d.dir.file("blob.vti") + " -o " + d.dir.file("l.png") + " --labels " +
               d.dir.file("labels.vti") + " --label-table " + d.dir.file("table.txt") + " --plain");
  ASSERT_EQ(r.status, 0) << r.output;
  Image image = readImage(d.dir.file("l.png"));
  int red = 0, blue = 0;
  for (const glm::vec4& p : image.pixels) {
    EXPECT_LT(p.g, 0.5f) << "a colour of label 2 between labels 1 and 3";
    red += p.r > 0.9f, blue += p.b > 0.9f;
  }
  EXPECT_GT(red, int(image.pixels.size()) / 3);
  EXPECT_GT(blue, int(image.pixels.size()) / 3);
}

TEST(SliceCli, RefusesMistakesBeforeWriting) {
  SliceDir d;
  std::string in = d.dir.file("blob.vti"), out = d.dir.file("x.png");
  struct Case {
    std::string flags, message;
  } cases[] = {
      {"--plane oblique", "--plane: \"oblique\" is not axial|coronal|sagittal"},
      {"--window 10", "--window (/slices/window): needs \"level\" too"},
      {"--window -1 --level 0", "--window (/slices/window): must be a positive width"},
      {"--window-preset liver", "--window-preset: \"liver\" is not a preset"},
      {"--window-preset bone --level 3", "--window-preset: give either"},
      {"--montage 4 --position 1", "--position: is one slice's"},
      {"--size 1x100", "--size: \"1x100\" is not WIDTHxHEIGHT"},
      {"--convention mirrored", "--convention"},
      {"--position nan", "--position"},
  };
  for (const Case& c : cases) {
    auto r = run("slice " + in + " -o " + out + " " + c.flags);
    EXPECT_EQ(r.status, 1) << c.flags;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << c.flags << "\n" << r.output;
    EXPECT_FALSE(fs::exists(out)) << c.flags;
  }
  auto over =
      run("slice " + in + " -o " + d.dir.file("blob.png") + " --tf " + d.dir.file("blob.png"));
  EXPECT_EQ(over.status, 1);
}

TEST(SliceCli, BatchWritesOneSliceAViewAndResumes) {
  SliceDir d;
  d.dir.write("scene.json", R"({"volume": "blob.vti", "slices": {"window": 1, "level": 0.5}})");
  d.dir.write("jobs.json", R"({"jobs": [{"scene": "scene.json", "output": "s/{frame:02}.png",
      "slices": {"plane": "sagittal", "count": 4, "size": [64, 48], "annotate": false}}]})");
  auto r = run("batch " + d.dir.file("jobs.json"));
  ASSERT_EQ(r.status, 0) << r.output;
  std::vector<double> positions;
  for (int k = 0; k < 4; ++k) {
    std::string png = "s/0" + std::to_string(k) + ".png";
    Image image = readImage(d.dir.file(png));
    EXPECT_EQ(image.width, 64);
    EXPECT_EQ(image.height, 48);
    Json j = d.description(png);
    EXPECT_EQ(j["plane"], "sagittal");
    EXPECT_EQ(j["window"], 1);
    positions.push_back(j["positions"][0].get<double>());
    EXPECT_TRUE(fs::exists(d.dir.file(png + ".json")));
  }
  Volume v = readVolume(d.dir.file("blob.vti"));
  double step = v.bounds().size().x / 4;
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(positions[k], v.bounds().lo.x + (k + 0.5) * step, 1e-9);
  auto again = run("batch " + d.dir.file("jobs.json") + " --resume");
  ASSERT_EQ(again.status, 0) << again.output;
  EXPECT_NE(again.output.find("0 done, 4 skipped"), std::string::npos) << again.output;
  d.dir.write("bad.json", R"({"jobs": [{"scene": "scene.json", "output": "b{frame}.png",
      "slices": {"plane": "axial", "count": 0}}]})");
  auto bad = run("batch " + d.dir.file("bad.json"));
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.output.find("/jobs/0/slices/count: must be in [1, 100000]"), std::string::npos)
      << bad.output;
}

}  // namespace
}  // namespace volray
