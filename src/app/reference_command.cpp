// volray reference INPUT_OR_SCENE -o OUT.exr: the CPU reference integrator (core/reference),
// with the same scene and flags as render, to a stated tolerance.
#include <unistd.h>

#include <chrono>
#include <cstdio>

#include "app/commands.hpp"
#include "app/scene_flags.hpp"
#include "core/error.hpp"
#include "core/reference.hpp"
#include "io/image_io.hpp"
#include "io/volume_reader.hpp"

namespace volray {

namespace {

struct ReferenceFlags : SceneFlags {
  std::string output, errorImage;
  double tolerance = 1e-4;
  int threads = 0;
};

void runReference(const ReferenceFlags& f) {
  checkOutputPath(f.output);
  if (!f.errorImage.empty()) checkOutputPath(f.errorImage);
  refuseRepeatedOutputs({f.output, f.errorImage});
  ReferenceOptions options;
  options.tolerance = f.tolerance;
  options.threads = f.threads;
  checkReferenceOptions(options);
  Scene scene = sceneFromFlags(f);
  // The CPU reference takes ~1 ms a pixel on a core: 4096 x 4096 is already hours.
  constexpr double kMaxReferencePixels = 4096.0 * 4096.0;
  if (double(scene.render.width) * scene.render.height > kMaxReferencePixels)
    throw Error("--size (/render/width, /render/height)",
                std::to_string(scene.render.width) + " x " + std::to_string(scene.render.height) +
                    " pixels: the reference integrates at most 4096 x 4096");
  Volume volume = loadVolume(scene.volume, f.volume);
  Frame frame = resolve(scene, volume, loadLayers(scene));
  warnUnusedFlags(f, scene);
  warnFrame(scene, frame, volume);
  bool tty = isatty(STDERR_FILENO);
  options.progress = [tty](double done) {
    if (!tty) return;
    int filled = int(done * 40);
    std::fprintf(stderr, "\rreference [%-40s] %3d%%", std::string(filled, '#').c_str(),
                 int(done * 100));
    if (done >= 1) std::fprintf(stderr, "\n");
  };
  auto start = std::chrono::steady_clock::now();
  ReferenceResult r = renderReference(volume, frame, options);
  double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // Both images or neither; each says what it is (volray info reads it).
  const Json reference = {{"tolerance", f.tolerance},
                          {"max_error_estimate", r.maxErrorEstimate},
                          {"mean_error_estimate", r.meanErrorEstimate}};
  const Json description = {{"volray_frame", frame.toJson()}, {"volray_reference", reference}};
  const Json errorDescription = {{"volray_reference_error", {{"of", f.output}}},
                                 {"volray_reference", reference}};
  writeImage(f.output, r.image, description.dump(), [&] {
    if (!f.errorImage.empty()) writeImage(f.errorImage, r.errorEstimate, errorDescription.dump());
  });
  std::printf(
      "%s: %d x %d, tolerance %.3g: error estimate max %.3g, mean %.3g (bound %s), %.1f s\n",
      f.output.c_str(), r.image.width, r.image.height, f.tolerance, r.maxErrorEstimate,
      r.meanErrorEstimate, r.maxErrorEstimate <= f.tolerance ? "met" : "NOT met", seconds);
}

}  // namespace

Command addReferenceCommand(CLI::App& app) {
  auto f = std::make_shared<ReferenceFlags>();
  CLI::App* sub =
      app.add_subcommand("reference", "The CPU reference integral of a scene, to a tolerance");
  addSceneFlags(sub, *f);
  sub->add_option("-o,--output", f->output, "Output image (.exr keeps floats and alpha)")
      ->required();
  sub->add_option("--tolerance", f->tolerance, "Error bound per pixel and channel (1e-4)");
  sub->add_option("--threads", f->threads, "Worker threads (0: all cores)");
  sub->add_option("--error-image", f->errorImage, "Write the per-pixel error estimate (.exr)");
  return {sub, [f] { runReference(*f); }};
}

}  // namespace volray
