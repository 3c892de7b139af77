// The volray program as a user runs it: exit codes, the one-line errors, and that a
// failure leaves no output file.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "io/image_io.hpp"
#include "io/volume_reader.hpp"
#include "support/image_checks.hpp"
#include "support/phantoms.hpp"
#include "support/run_volray.hpp"
#include "support/temp_dir.hpp"

namespace volray {
namespace {

using test::Result;
using test::run;

TEST(Cli, RendersAPhantomAndDescribesIt) {
  test::TempDir dir;
  writeVolume(dir.file("p.vti"), test::blobPhantom());
  Result r =
      run("render " + dir.file("p.vti") + " -o " + dir.file("p.png") + " --size 64x48 --step 1");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(std::filesystem::exists(dir.file("p.png")));
  // The phantom's values are not integers: a 16-bit texture quantises them, and says so.
  Result r16 = run("render " + dir.file("p.vti") + " -o " + dir.file("q.png") +
                   " --size 16x16 --texture-format r16");
  EXPECT_EQ(r16.status, 0) << r16.output;
  EXPECT_NE(r16.output.find("the R16 texture quantises values by up to"), std::string::npos)
      << r16.output;
  // A grid longer than llvmpipe's GL_MAX_3D_TEXTURE_SIZE (2048) renders, resampled, and says so.
  dir.write("tall.raw", std::string(std::size_t(4) * 4 * 2100 * 2, '\x01'));
  Result tall =
      run("render " + dir.file("tall.raw") +
          " --raw-dims 4,4,2100 --raw-type i16 --step 4 --size 16x16 -o " + dir.file("tall.png"));
  EXPECT_EQ(tall.status, 0) << tall.output;
  EXPECT_NE(tall.output.find("tall.raw: the volume's 4 x 4 x 2100 voxels exceed "
                             "GL_MAX_3D_TEXTURE_SIZE = 2048: shown resampled to 4 x 4 x 2048"),
            std::string::npos)
      << tall.output;
  // --interaction: the viewer's interaction frame, render.interaction's scale and step factor.
  Result quick = run("render " + dir.file("p.vti") + " -o " + dir.file("i.png") +
                     " --size 64x48 --step 1 --interaction --interaction-step-factor 3 --json");
  ASSERT_EQ(quick.status, 0) << quick.output;
  auto qj = nlohmann::json::parse(quick.output);
  EXPECT_EQ(qj["frame"]["render"]["width"], 32) << quick.output;
  EXPECT_EQ(qj["frame"]["render"]["height"], 24);
  EXPECT_DOUBLE_EQ(qj["frame"]["step_mm"].get<double>(), 3.0);
  Result info = run("info " + dir.file("p.vti") + " --json");
  EXPECT_EQ(info.status, 0) << info.output;
  auto j = nlohmann::json::parse(info.output);
  EXPECT_EQ(j["dims"], nlohmann::json({48, 48, 40}));
  EXPECT_EQ(j["scalar_type"], "float32");
}

// An image says what it is: the frame it was rendered with and what --max-error achieved,
// in its ImageDescription, which `volray info IMAGE` reads back (PNG and EXR).
TEST(Cli, ImagesCarryTheirFrameAndTheirAccuracy) {
  test::TempDir dir;
  writeVolume(dir.file("p.vti"), test::blobPhantom());
  for (const char* ext : {".png", ".exr"}) {
    std::string out = dir.file(std::string("m") + ext);
    Result r = run("render " + dir.file("p.vti") + " -o " + out +
                   " --size 48x48 --max-error 0.01 --shading blinn-phong --json");
    ASSERT_EQ(r.status, 0) << r.output;
    auto summary = nlohmann::json::parse(r.output);
    Result info = run("info " + out + " --json");
    ASSERT_EQ(info.status, 0) << info.output;
    auto j = nlohmann::json::parse(info.output);
    EXPECT_EQ(j["width"], 48);
    const auto& d = j["description"];
    EXPECT_EQ(d["max_error"]["estimated_rmse"], summary["max_error"]["estimated_rmse"]) << ext;
    EXPECT_EQ(d["volray_frame"]["render"]["max_error"], 0.01);
    EXPECT_EQ(d["volray_frame"]["step_mm"], summary["frame"]["step_mm"]);
    EXPECT_EQ(d["volray_frame"]["render"]["shading"]["model"], "blinn-phong");
    Result text = run("info " + out);
    EXPECT_NE(text.output.find("max error   target 0.01: estimated RMSE"), std::string::npos)
        << text.output;
  }
}

// The reference's image and its error estimate, and compare's error image, say what they
// are too: `volray info` reads them as volray's, not as foreign images.
TEST(Cli, ReferenceAndErrorImagesCarryWhatTheyAre) {
  test::TempDir dir;
  writeVolume(dir.file("p.vti"), test::blobPhantom());
  const std::string ref = dir.file("ref.exr"), err = dir.file("err.exr"), diff = dir.file("d.png");
  Result r =
      run("reference " + dir.file("p.vti") + " --size 8x8 -o " + ref + " --error-image " + err);
  ASSERT_EQ(r.status, 0) << r.output;
  Result info = run("info " + ref + " --json");
  ASSERT_EQ(info.status, 0) << info.output;
  auto j = nlohmann::json::parse(info.output)["description"];
  EXPECT_TRUE(j.contains("volray_frame")) << info.output;
  EXPECT_GT(j["volray_reference"]["tolerance"].get<double>(), 0);
  EXPECT_NE(run("info " + ref).output.find("reference   CPU integrator"), std::string::npos);
  EXPECT_NE(run("info " + err).output.find("the error estimate of " + ref), std::string::npos);
  ASSERT_EQ(run("compare " + ref + " " + ref + " --error-image " + diff).status, 0);
  Result text = run("info " + diff);
  EXPECT_NE(text.output.find("error image |" + ref), std::string::npos) << text.output;
  EXPECT_EQ(text.output.find("not written by volray"), std::string::npos) << text.output;
}

TEST(Cli, JsonSummariesCarryTheResolvedFrame) {
  test::TempDir dir;
  writeVolume(dir.file("p.vti"), test::blobPhantom());
  Result r = run("render " + dir.file("p.vti") + " -o " + dir.file("p.png") +
                 " --size 20x10 --step 2v --blend mip --shading blinn-phong --repeat 2 --json");
  ASSERT_EQ(r.status, 0) << r.output;
  // stderr first: "--shading has no effect with blend mip"
  EXPECT_NE(r.output.find("--shading has no effect with blend mip"), std::string::npos);
  auto j = nlohmann::json::parse(r.output.substr(r.output.find('{')));
  EXPECT_EQ(j["width"], 20);
  EXPECT_EQ(j["height"], 10);
  EXPECT_EQ(j["frames_ms"].size(), 2u);
  EXPECT_GT(j["frame_ms"].get<double>(), 0);
  EXPECT_DOUBLE_EQ(j["frame"]["step_mm"].get<double>(),
                   2 * test::blobPhantom().spacing.x);  // 2 voxels of the smallest spacing
  EXPECT_EQ(j["frame"]["render"]["blend"], "mip");
  EXPECT_EQ(j["frame"]["render"]["shading"]["model"], "none");  // MIP is unshaded
  Result b = run("bench " + dir.file("p.vti") +
                 " --size 8x8 --repeat 1 --tolerance 1e-3 --sweep step=1,0.5 --json");
  ASSERT_EQ(b.status, 0) << b.output;
  auto points = nlohmann::json::parse(b.output.substr(b.output.find("\n{") + 1))["points"];
  ASSERT_EQ(points.size(), 2u);
  EXPECT_EQ(points[1]["values"]["step"], "0.5");
  EXPECT_DOUBLE_EQ(points[1]["step_mm"].get<double>(), 0.5);
  // Halving the step brings the image closer to the reference.
  EXPECT_LT(points[1]["rmse"].get<double>(), points[0]["rmse"].get<double>());
}

// A flag the frame does not use, a crop box or clip plane that leaves nothing, an iso value
// outside the data: one warning line each, the image still written; a flag in use: none.
// Each flag's placeholder says what it takes: a list of labels is not a crop box.
TEST(Cli, HelpNamesWhatEachListFlagTakes) {
  Result r = run("render --help");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("--label-visible V,V,..."), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("--crop X0,X1,Y0,Y1,Z0,Z1"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("--clip-plane OX,OY,OZ,NX,NY,NZ"), std::string::npos) << r.output;
}

TEST(Cli, SettingsThatCannotMatterAreNamed) {
  test::TempDir dir;
  writeVolume(dir.file("p.vti"), test::blobPhantom());
  const std::string base =
      "render " + dir.file("p.vti") + " -o " + dir.file("p.png") + " --size 16 ";
  auto warnings = [&](const std::string& flags) {
    Result r = run(base + flags);
    EXPECT_EQ(r.status, 0) << r.output;
    std::vector<std::string> lines;
    std::istringstream in(r.output);
    for (std::string line; std::getline(in, line);)
      if (line.find("warning") != std::string::npos) lines.push_back(line);
    return lines;
  };
  auto one = [&](const std::string& flags, const std::string& want) {
    std::vector<std::string> lines = warnings(flags);
    ASSERT_EQ(lines.size(), 1u) << flags;
    EXPECT_NE(lines[0].find(want), std::string::npos) << flags << ": " << lines[0];
  };
  one("--iso 400", "--iso has no effect with blend composite");
  one("--blend mip --shading blinn-phong --termination 0.01",
      "--shading, --termination have no effect with blend mip");
  one("--model single-scattering --phase-g 0.3", "--phase-g has no effect");
  one("--crop=500,600,0,1,0,1", "the crop box lies outside the volume's box");
  one("--clip-plane 0,0,-1000,0,0,-1", "the clip plane keeps none of the volume");
  one("--blend isosurface --iso 99999", "iso 99999 is outside the data's range");
  EXPECT_TRUE(warnings("--blend isosurface --iso 100 --shading blinn-phong").empty());
  EXPECT_TRUE(
      warnings("--model single-scattering --phase henyey-greenstein --phase-g 0.3").empty());
  EXPECT_TRUE(warnings("--clip-plane 0,0,-1000,0,0,1 --termination 0.01").empty());
}

// bench --sweep max-error=...: each point renders the setting the search chooses for its
// E (every point rendered at the default step before), and meets it against the reference.
TEST(Cli, BenchSweepsOfMaxErrorRenderWhatEachChooses) {
  test::TempDir dir;
  writeVolume(dir.file("p.vti"), test::blobPhantom());
  Result b = run("bench " + dir.file("p.vti") +
                 " --size 48x48 --repeat 1 --tolerance 1e-4 --sweep max-error=0.06,0.0005 --json");
  ASSERT_EQ(b.status, 0) << b.output;
  auto points = nlohmann::json::parse(b.output.substr(b.output.find("\n{") + 1))["points"];
  ASSERT_EQ(points.size(), 2u);
  double loose = points[0]["step_mm"], tight = points[1]["step_mm"];
  EXPECT_GT(loose, tight) << b.output;
  EXPECT_LE(points[0]["rmse"].get<double>(), 0.06);
  EXPECT_LE(points[1]["rmse"].get<double>(), 0.0005);
  EXPECT_GT(points[0]["rmse"].get<double>(), points[1]["rmse"].get<double>());
  EXPECT_NE(b.output.find("chose "), std::string::npos) << b.output;
}

// The optical-model flags set render.model and render.scattering: the summary names the
// model and the light volume's build, the frame carries the light, and a value out of
// range is refused with the flag's name.
TEST(Cli, OpticalModelFlagsReachTheFrame) {
  test::TempDir dir;
  writeVolume(dir.file("p.vti"), test::blobPhantom());
  std::string base = "render " + dir.file("p.vti") + " -o " + dir.file("p.exr") + " --size 16x16 ";
  Result r = run(base + "--model single-scattering --light-direction 0,0,2 --shadows light-volume");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("single-scattering (light-volume shadows, built in"), std::string::npos)
      << r.output;
  Result j = run(base +
                 "--model single-scattering --phase henyey-greenstein --phase-g 0.5 "
                 "--light-position 1,2,3 --light-intensity 50 --json");
  ASSERT_EQ(j.status, 0) << j.output;
  auto sc = nlohmann::json::parse(j.output)["frame"]["render"]["scattering"];
  EXPECT_EQ(sc["phase"]["function"], "henyey-greenstein");
  EXPECT_EQ(sc["phase"]["g"], 0.5);
  EXPECT_EQ(sc["lights"][0]["position"], nlohmann::json({1, 2, 3}));
  EXPECT_EQ(sc["lights"][0]["intensity"], 50);
  Result bad = run(base + "--model single-scattering --phase-g 1");
  EXPECT_NE(bad.status, 0);
  EXPECT_NE(bad.output.find("--phase-g (/render/scattering/phase/g): must be in (-1, 1)"),
            std::string::npos)
      << bad.output;
  Result both = run(base + "--light-direction 1,0,0 --light-position 0,0,0");
  EXPECT_NE(both.status, 0);
  EXPECT_NE(both.output.find("give either direction"), std::string::npos) << both.output;
}

// A NaN-masked file (CONTRACT §11): render warns with the counts and writes the image;
// info reports them and the finite range.
TEST(Cli, NanMaskedVolumesRenderWithAWarning) {
  test::TempDir dir;
  Volume v = test::blobPhantom();
  std::vector<float>& values = v.editValues();
  for (std::size_t n = 0; n < values.size(); n += 10) values[n] = NAN;
  values[1] = INFINITY;
  writeVolume(dir.file("m.vti"), v);
  Result r = run("render " + dir.file("m.vti") + " -o " + dir.file("m.png") + " --size 16x16");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("voxels are not finite (" + std::to_string((values.size() + 9) / 10) +
                          " NaN, 1 +inf, 0 -inf): rendered as empty"),
            std::string::npos)
      << r.output;
  EXPECT_TRUE(std::filesystem::exists(dir.file("m.png")));
  Result info = run("info " + dir.file("m.vti") + " --json");
  ASSERT_EQ(info.status, 0) << info.output;
  EXPECT_NE(info.output.find("voxels are not finite"), std::string::npos);  // the warning
  auto j = nlohmann::json::parse(info.output.substr(info.output.find('{')));
  EXPECT_EQ(j["non_finite"]["+inf"], 1);
  EXPECT_TRUE(std::isfinite(j["range"][1].get<double>()));
}

TEST(Cli, BadInputIsOneLineNamingTheFileAndNoOutput) {
  test::TempDir dir;
  dir.write("bad.json", R"({"volume": "x.vti", "render": {"blend": "maxip"}})");
  dir.write("junk.vti", "junk");
  writeVolume(dir.file("p.vti"), test::blobPhantom());
  ASSERT_EQ(mkfifo(dir.file("fifo.vti").c_str(), 0600), 0);
  ASSERT_EQ(mkfifo(dir.file("fifo.json").c_str(), 0600), 0);
  const std::pair<std::string, std::string> cases[] = {
      {"render " + dir.file("missing.vti") + " -o OUT", dir.file("missing.vti") + ": no such file"},
      {"render " + dir.file("junk.vti") + " -o OUT", "not a VTK XML file"},
      {"render " + dir.file("bad.json") + " -o OUT",
       "bad.json: /render/blend: \"maxip\" is not one of composite|mip|minip|average|isosurface"},
      {"render " + dir.file("p.vti") + " -o OUT --size 0x5",
       "--size (/render/width): must be positive"},
      {"render " + dir.file("p.vti") + " -o OUT --size 5y", "--size: \"5y\" is not WxH"},
      // The settings are checked, by the scene's rules, before any file is read.
      {"render " + dir.file("missing.vti") + " -o OUT --blend maxip",
       "--blend (/render/blend): \"maxip\" is not one of composite|mip|minip|average|isosurface"},
      {"render " + dir.file("missing.vti") + " -o OUT --blend isosurface",
       "/render/iso: is required with blend isosurface"},
      {"bench " + dir.file("missing.vti") + " --sweep step=abc",
       "--sweep step: \"abc\" is not a number"},
      {"bench " + dir.file("p.vti") + " --sweep stepp=1", "--sweep: \"stepp=1\" is not KEY=V1,V2"},
      {"render " + dir.file("p.vti") + " -o OUT --tf nope", "\"nope\" is neither a preset"},
      {"render " + dir.file("p.vti") + " -o " + dir.file("out.jpg2"),
       "unsupported image extension"},
      {"info " + dir.file("missing.nii"), "missing.nii: no such file"},
  };
  for (const auto& [pattern, message] : cases) {
    std::string args = pattern;
    if (auto at = pattern.find(" OUT"); at != std::string::npos)
      args = pattern.substr(0, at) + " " + dir.file("out.png") + pattern.substr(at + 4);
    Result r = run(args);
    EXPECT_EQ(r.status, 1) << args << "\n" << r.output;
    EXPECT_NE(r.output.find(message), std::string::npos) << args << "\n" << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
    EXPECT_FALSE(std::filesystem::exists(dir.file("out.png"))) << args;
  }
}

}  // namespace
}  // namespace volray

namespace volray {
namespace {

// A label map over a volume from the command line (CONTRACT §12): the image changes where
// the labels are, a scene file saying the same renders the same image, and `volray info`
// lists the labels with their counts and the table's names.
TEST(Cli, LabelMapsRenderFromFlagsAndSceneFilesAlike) {
  test::TempDir dir;
  Volume blob = test::blobPhantom();
  writeVolume(dir.file("p.vti"), blob);
  writeVolume(dir.file("labels.vti"), test::makeVolume(
                                          blob.dims, blob.spacing, blob.origin,
                                          [](const glm::dvec3& p) {
                                            return p.x > 4 ? 7.0 : p.x < -4 ? 2.0 : 0.0;
                                          },
                                          ScalarType::u8));
  dir.write("labels.ctbl", "# Color table file\n2 left 255 0 0 255\n7 right 0 0 255 128\n");
  std::string common = " --size 32x32 --step 0.5 --shading blinn-phong -o ";
  Result alone = run("render " + dir.file("p.vti") + common + dir.file("alone.exr"));
  Result flags = run("render " + dir.file("p.vti") + " --labels " + dir.file("labels.vti") +
                     " --label-table " + dir.file("labels.ctbl") + common + dir.file("flags.exr"));
  ASSERT_EQ(flags.status, 0) << flags.output;
  dir.write("scene.json", R"({"volumes": [{"volume": "p.vti"},
      {"volume": "labels.vti", "labels": {"table": "labels.ctbl"}}]})");
  Result scene = run("render " + dir.file("scene.json") + common + dir.file("scene.exr"));
  ASSERT_EQ(scene.status, 0) << scene.output;
  Image a = readImage(dir.file("alone.exr")), b = readImage(dir.file("flags.exr")),
        c = readImage(dir.file("scene.exr"));
  EXPECT_GT(test::maxDifference(a, b), 0.1);
  EXPECT_EQ(test::maxDifference(b, c, 4), 0.0);
  Result info = run("info " + dir.file("labels.vti") + " --label-table " + dir.file("labels.ctbl"));
  ASSERT_EQ(info.status, 0) << info.output;
  EXPECT_NE(info.output.find("3 values"), std::string::npos) << info.output;
  EXPECT_NE(info.output.find("right"), std::string::npos) << info.output;
  EXPECT_NE(info.output.find("3D Slicer"), std::string::npos) << info.output;
  // A Slicer segmentation (.seg.nrrd) over the same grid names its segments itself.
  {
    std::string voxels;
    Volume labels = test::makeVolume(blob.dims, blob.spacing, blob.origin,
                                     [](const glm::dvec3& p) { return p.x > 4 ? 7.0 : 0.0; });
    for (std::size_t n = 0; n < labels.voxelCount(); ++n) voxels.push_back(char(labels.value(n)));
    std::ostringstream h;
    h << "NRRD0004\ntype: uint8\ndimension: 3\nspace: left-posterior-superior\nsizes: "
      << blob.dims.x << " " << blob.dims.y << " " << blob.dims.z << "\nspace directions: ("
      << blob.spacing.x << ",0,0) (0," << blob.spacing.y << ",0) (0,0," << blob.spacing.z
      << ")\nspace origin: (" << blob.origin.x << "," << blob.origin.y << "," << blob.origin.z
      << ")\nencoding: raw\nSegment0_Name:=tumour\nSegment0_Color:=0 1 0\n"
         "Segment0_LabelValue:=7\nSegment0_Layer:=0\n\n";
    dir.write("case.seg.nrrd", h.str() + voxels);
    Result seg = run("info " + dir.file("case.seg.nrrd"));
    EXPECT_NE(seg.output.find("tumour"), std::string::npos) << seg.output;
    Result drawn = run("render " + dir.file("p.vti") + " --labels " + dir.file("case.seg.nrrd") +
                       common + dir.file("seg.exr"));
    ASSERT_EQ(drawn.status, 0) << drawn.output;
    double green = 0;
    for (const glm::vec4& p : readImage(dir.file("seg.exr")).pixels)
      green = std::max(green, double(p.g) - p.r);
    EXPECT_GT(green, 0.2) << "the segment's own colour";
    // Two layers (a 4D NRRD, the layer its first axis; layer 1's "oedema" overlaps the
    // tumour) render as two label maps: the same image as each layer in a file of its own.
    std::string both;
    for (std::size_t n = 0; n < labels.voxelCount(); ++n) {
      both.push_back(char(labels.value(n)));
      both.push_back(char(n % std::size_t(blob.dims.x) > std::size_t(blob.dims.x / 2) ? 1 : 0));
    }
    std::string layers = h.str();
    layers.replace(layers.find("dimension: 3"), 12, "dimension: 4");
    layers.replace(layers.find("sizes: "), 7, "sizes: 2 ");
    layers.replace(layers.find("space directions: "), 18, "space directions: none ");
    layers.insert(layers.size() - 1,
                  "Segment1_Name:=oedema\nSegment1_Color:=0 0 1\nSegment1_LabelValue:=1\n"
                  "Segment1_Layer:=1\n");
    dir.write("two.seg.nrrd", layers + both);
    std::string second;
    for (std::size_t n = 0; n < labels.voxelCount(); ++n) second.push_back(both[2 * n + 1]);
    std::string own = h.str();
    own.replace(own.find("Segment0_Name:=tumour\nSegment0_Color:=0 1 0\nSegment0_LabelValue:=7"),
                67, "Segment0_Name:=oedema\nSegment0_Color:=0 0 1\nSegment0_LabelValue:=1");
    dir.write("oedema.seg.nrrd", own + second);
    dir.write("layers.json", R"({"volumes": [{"volume": "p.vti"},
        {"volume": "case.seg.nrrd", "labels": {}}, {"volume": "oedema.seg.nrrd", "labels": {}}]})");
    Result two = run("render " + dir.file("p.vti") + " --labels " + dir.file("two.seg.nrrd") +
                     common + dir.file("two.exr"));
    ASSERT_EQ(two.status, 0) << two.output;
    Result apart = run("render " + dir.file("layers.json") + common + dir.file("apart.exr"));
    ASSERT_EQ(apart.status, 0) << apart.output;
    Image layered = readImage(dir.file("two.exr"));
    EXPECT_EQ(test::maxDifference(layered, readImage(dir.file("apart.exr")), 4), 0.0);
    EXPECT_GT(test::maxDifference(layered, readImage(dir.file("seg.exr"))), 0.05);
    Result named = run("info " + dir.file("two.seg.nrrd") + " --component 1");
    EXPECT_NE(named.output.find("oedema"), std::string::npos) << named.output;
    EXPECT_EQ(named.output.find("tumour"), std::string::npos) << named.output;
  }
  // A label the volume does not hold is refused by name.
  Result missing = run("render " + dir.file("p.vti") + " --labels " + dir.file("labels.vti") +
                       " --label-visible 5" + common + dir.file("x.png"));
  EXPECT_NE(missing.status, 0);
  EXPECT_NE(missing.output.find("label 5"), std::string::npos) << missing.output;
  EXPECT_FALSE(std::filesystem::exists(dir.file("x.png")));
}

}  // namespace
}  // namespace volray
