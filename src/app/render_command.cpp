// volray render INPUT_OR_SCENE -o OUT: one scene (CONTRACT §6), flags override its fields.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <optional>

#include "app/commands.hpp"
#include "app/scene_flags.hpp"
#include "core/error.hpp"
#include "core/frame.hpp"
#include "core/paths.hpp"
#include "gl/context.hpp"
#include "io/image_io.hpp"
#include "io/volume_reader.hpp"
#include "render/accuracy_search.hpp"
#include "render/raycaster.hpp"

namespace volray {

namespace {

struct RenderFlags : SceneFlags {
  std::string output;
  std::optional<std::string> backend = "osmesa";
  int repeat = 1;
  bool json = false;
  bool interaction = false;
};

// What --max-error chose, and how sure the estimate is.
void printMaxError(std::FILE* log, const Frame& frame, const AccuracyChoice& accuracy) {
  // Sparse probes that were refined say so: the probe time grows fourfold a round.
  std::string rounds =
      accuracy.probeRounds > 1
          ? " (round " + std::to_string(accuracy.probeRounds) + ": the errors sat on few pixels)"
          : "";
  // The order is unknown for a step probed finer only to meet the reference.
  std::string order = accuracy.order > 0 ? "order " + readable(accuracy.order) + ", " : "";
  std::fprintf(log,
               "max-error %.4g: %s, step %.4g mm, estimated RMSE %.3g (%sthe reference on the "
               "probe's rays %.3g)%s; %zu probes at %d x %d%s, %.0f ms\n",
               *frame.settings().maxError, toString(frame.settings().classification), frame.step(),
               accuracy.estimate, order.c_str(), accuracy.referenceBound,
               accuracy.met ? "" : " - NOT met: the setting nearest the reference",
               accuracy.trials.size(), accuracy.probeWidth, accuracy.probeHeight, rounds.c_str(),
               accuracy.probeMs);
}

void runRender(const RenderFlags& flags) {
  auto start = std::chrono::steady_clock::now();
  checkOutputPath(flags.output);  // fail before any work, and before anything is written
  Scene scene = sceneFromFlags(flags);
  Backend backend = backendFromString(*flags.backend);
  refuseOutputOverInputs(flags.output, flags, scene);
  // With the image on stdout, the summary goes to stderr.
  std::FILE* log = flags.output == "-" ? stderr : stdout;

  Volume volume = loadVolume(scene.volume, flags.volume);
  Frame frame = resolve(scene, volume, loadLayers(scene));
  warnUnusedFlags(flags, scene);
  warnFrame(scene, frame, volume);

  // The annotations laid out once now: what cannot be drawn is refused before any work.
  figureOf(scene, frame, volume.units, volumeStem(scene.volume), 0, flags.output);
  auto context = GlContext::create(backend);
  Raycaster raycaster(*context);
  raycaster.upload(volume, frame.settings().textureFormat);
  printWarnings(scene.volume, raycaster.uploadWarnings());
  AccuracyChoice accuracy;
  frame = frameForMaxError(raycaster, frame, volume, &accuracy);
  if (flags.interaction)  // what the viewer draws while the camera moves
    frame = interactionFrame(frame, frame.settings().interaction.scale, volume);
  Image image;
  std::vector<double> frames;
  double lightVolumeMs = 0;  // the light volume is built by the first frame that needs it
  for (int n = 0; n < std::max(flags.repeat, 1); ++n) {
    image = raycaster.render(frame);
    frames.push_back(raycaster.lastFrameMs());
    lightVolumeMs = std::max(lightVolumeMs, raycaster.lastLightVolumeMs());
  }
  // The image says what it is: the frame (settings, camera, TF), and what --max-error chose.
  Json description = {{"volray_frame", frame.toJson()}};
  if (frame.settings().maxError) description["max_error"] = accuracy.toJson();
  writeImage(
      flags.output,
      annotated(image, scene, frame, volume.units, volumeStem(scene.volume), 0, flags.output),
      description.dump());
  double total =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  if (flags.json) {
    Json summary = {
        {"output", flags.output},     {"volume", scene.volume},
        {"width", image.width},       {"height", image.height},
        {"frame_ms", median(frames)}, {"frames_ms", frames},
        {"total_ms", total},          {"renderer", context->renderer()},
        {"backend", *flags.backend},  {"texture_format", toString(raycaster.textureFormat())},
        {"frame", frame.toJson()}};
    if (frame.settings().maxError) summary["max_error"] = accuracy.toJson();
    if (raycaster.planOf(frame).lightVolume) summary["light_volume_ms"] = lightVolumeMs;
    std::fprintf(log, "%s\n", summary.dump(1).c_str());
    return;
  }
  if (frame.settings().maxError) printMaxError(log, frame, accuracy);
  const RenderSettings& r = frame.settings();
  std::string model;  // what is not emission-absorption is named
  if (r.model != OpticalModel::emissionAbsorption) model = std::string(", ") + toString(r.model);
  if (r.model == OpticalModel::singleScattering)
    model += raycaster.planOf(frame).lightVolume
                 ? " (light-volume shadows, built in " + std::to_string(int(lightVolumeMs + 0.5)) +
                       " ms)"
                 : std::string(" (shadow rays)");
  std::fprintf(
      log, "%s: %d x %d, step %.4g mm, %s%s, %s texture, %s | frame %.1f ms%s, total %.0f ms\n",
      flags.output.c_str(), image.width, image.height, frame.step(), toString(r.classification),
      model.c_str(), toString(raycaster.textureFormat()), context->renderer().c_str(),
      median(frames),
      frames.size() > 1 ? (" (median of " + std::to_string(frames.size()) + ")").c_str() : "",
      total);
}

}  // namespace

Command addRenderCommand(CLI::App& app) {
  auto flags = std::make_shared<RenderFlags>();
  CLI::App* sub = app.add_subcommand("render", "Render a volume or a scene file to an image");
  addSceneFlags(sub, *flags);
  sub->add_option("-o,--output", flags->output,
                  "Output image: .png (8-bit RGB), .tif (16-bit RGB), .exr (float RGBA); - for PNG "
                  "on stdout")
      ->required();
  sub->add_option("--backend", flags->backend, "Offscreen OpenGL: osmesa (default) or egl")
      ->check(CLI::IsMember(enumNameList<Backend>()));
  sub->add_option("--repeat", flags->repeat, "Render N frames and report the median frame time")
      ->check(CLI::Range(1, 100000));
  sub->add_flag("--interaction", flags->interaction,
                "Render the viewer's interaction frame: render.interaction's scale of the size "
                "and its step factor (a quick preview)");
  sub->add_flag("--json", flags->json,
                "Print a JSON summary (frame times, resolved settings, renderer) instead of "
                "the line");
  return {sub, [flags] { runRender(*flags); }};
}

}  // namespace volray
