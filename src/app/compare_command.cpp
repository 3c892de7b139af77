// volray compare A B [--json] [--error-image OUT]: how far apart two renders are.
#include <cmath>
#include <cstdio>
#include <iostream>

#include "app/commands.hpp"
#include "app/scene_flags.hpp"
#include "core/file_write.hpp"
#include "core/json_fields.hpp"
#include "io/image_compare.hpp"
#include "io/image_io.hpp"

namespace volray {

namespace {

struct CompareFlags {
  std::string a, b, errorImagePath;
  bool json = false;
  double scale = 16.0 / 255.0;
};

void runCompare(const CompareFlags& f) {
  if (!(f.scale > 0) || !std::isfinite(f.scale))
    throw Error("--error-scale", "must be a positive number (the error shown as white; 16/255)");
  if (!f.errorImagePath.empty()) {
    checkOutputPath(f.errorImagePath);
    refuseOutputOverInput(f.errorImagePath, f.a);
    refuseOutputOverInput(f.errorImagePath, f.b);
  }
  Image a = readImage(f.a), b = readImage(f.b);
  ImageDifference d = compareImages(a, b);
  if (!f.errorImagePath.empty()) {
    const Json description = {{"volray_error_image", {{"a", f.a}, {"b", f.b}, {"white", f.scale}}}};
    writeImage(f.errorImagePath, errorImage(a, b, f.scale), description.dump());
  }
  if (f.json) {
    Json j = {{"a", f.a},
              {"b", f.b},
              {"rmse", d.rmse},
              {"psnr", d.psnr},
              {"max_error", d.maxError},
              {"max_at", {d.maxX, d.maxY}},
              {"share_above_1_255", d.shareAbove1},
              {"share_above_8_255", d.shareAbove8},
              {"ssim", d.ssim}};
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::printf("RMSE %.6f (%.3f/255)  PSNR %.2f dB  max %.6f (%.2f/255) at (%d, %d)\n", d.rmse,
              d.rmse * 255, d.psnr, d.maxError, d.maxError * 255, d.maxX, d.maxY);
  std::printf("pixels above 1/255: %.3f%%, above 8/255: %.3f%%, SSIM %.5f\n", 100 * d.shareAbove1,
              100 * d.shareAbove8, d.ssim);
}

}  // namespace

Command addCompareCommand(CLI::App& app) {
  auto f = std::make_shared<CompareFlags>();
  CLI::App* sub =
      app.add_subcommand("compare", "Compare two images (RMSE, PSNR, max error, shares)");
  sub->add_option("a", f->a, "First image")->required();
  sub->add_option("b", f->b, "Second image")->required();
  sub->add_flag("--json", f->json, "Print JSON");
  sub->add_option("--error-image", f->errorImagePath, "Write a false-colour error image");
  sub->add_option("--error-scale", f->scale, "Error shown as white in the error image (16/255)");
  return {sub, [f] { runCompare(*f); }};
}

}  // namespace volray
