#include "app/batch_render.hpp"

#include <chrono>
#include <filesystem>
#include <future>
#include <map>
#include <memory>

#include "app/scene_flags.hpp"
#include "core/error.hpp"
#include "core/file_write.hpp"
#include "core/frame.hpp"
#include "gl/context.hpp"
#include "io/image_io.hpp"
#include "io/slice_image.hpp"
#include "render/accuracy_search.hpp"
#include "render/raycaster.hpp"

namespace fs = std::filesystem;

namespace volray {

namespace {

std::unique_ptr<GlContext> openContext(const std::string& backend, std::string& chosen) {
  if (backend != "auto") {
    chosen = backend;
    return GlContext::create(backendFromString(backend));
  }
  // auto: EGL where a GPU answers; software EGL gains nothing over OSMesa's determinism.
  try {
    auto egl = GlContext::create(Backend::egl);
    if (!egl->isSoftware()) {
      chosen = "egl";
      return egl;
    }
  } catch (const Error&) {
  }
  chosen = "osmesa";
  return GlContext::create(Backend::osmesa);
}

// The image and, beside it, its scene, so that `volray render IMAGE.json` makes it again.
void writeView(const BatchView& view, const std::string& sceneText, const Image& image,
               const std::string& description) {
  fs::path out(view.output);
  if (out.has_parent_path()) fs::create_directories(out.parent_path());
  // Both or neither: the scene takes its place only once the image is whole.
  writeImage(view.output, image, description,
             [&] { writeTextFile(view.output + ".json", sceneText); });
}

// The view's image annotated (CONTRACT §14) and written with its scene on another thread,
// while the next view renders (one write in flight). With --max-error the scene beside the
// image and the image itself carry what it achieved.
std::future<void> writeLater(const BatchPlan& plan, const BatchView& view, const Scene& scene,
                             const Frame& frame, const std::string& units, Image image,
                             const AccuracyChoice& accuracy) {
  Json sceneJson = scene.toJson();
  Json description = {{"volray_frame", frame.toJson()}};
  if (frame.settings().maxError) {
    sceneJson["accuracy"] = accuracy.toJson();
    description["max_error"] = accuracy.toJson();
  }
  return std::async(std::launch::async, [&view, &plan, sceneText = sceneJson.dump(2) + "\n", scene,
                                         frame, units, image = std::move(image),
                                         text = description.dump()] {
    writeView(
        view, sceneText,
        annotated(image, scene, frame, units, plan.jobs[view.job].name, view.frame, view.output),
        text);
  });
}

void writeSliceView(const BatchView& view, const Scene& scene, const Volume& volume,
                    const std::vector<std::shared_ptr<const Volume>>& layers) {
  const BatchSlice& s = *view.slice;
  SliceFrame frame = sliceFrame(s.plane, scene.slices.convention, scene.slices.align, volume);
  SliceRequest request{s.plane,
                       {evenlySpacedPositions(volume, frame, s.count)[std::size_t(s.index)]},
                       s.size,
                       s.annotate};
  SliceShot shot = drawSlices(scene, volume, layers, request);
  writeView(view, scene.toJson().dump(2) + "\n", shot.image, shot.description.dump());
}

}  // namespace

void runWorker(const BatchPlan& plan, const std::vector<std::optional<Scene>>& scenes,
               const std::vector<std::string>& sceneErrors, const std::vector<std::size_t>& items,
               const std::string& backend, Report& report) {
  std::unique_ptr<GlContext> context;
  std::unique_ptr<Raycaster> raycaster;
  std::string loadedPath, chosen;
  TextureFormat uploadedFormat = TextureFormat::automatic;
  Volume volume;
  std::map<std::string, std::string> badVolumes;  // path -> why it could not be read
  std::future<void> pending;
  std::size_t pendingItem = 0;
  double pendingMs = 0;
  auto finishWrite = [&] {
    if (!pending.valid()) return;
    try {
      pending.get();
      report.done(pendingItem, pendingMs);
    } catch (const std::exception& e) {
      report.failed(pendingItem, e.what());
    }
  };
  LayerVolumes layerVolumes;
  for (std::size_t item : items) {
    const BatchView& view = plan.views[item];
    try {
      if (!scenes[item]) throw Error(sceneErrors[item]);
      const Scene& scene = *scenes[item];
      if (auto bad = badVolumes.find(scene.volume); bad != badVolumes.end())
        throw Error(bad->second);
      if (scene.volume != loadedPath) {
        loadedPath.clear();
        raycaster.reset();
        try {
          volume = loadVolume(scene.volume, VolumeFlags{});
        } catch (const Error& e) {
          badVolumes[scene.volume] = e.what();
          throw;
        }
        loadedPath = scene.volume;
      }
      // The volumes after the first, read once each across the views.
      std::vector<std::shared_ptr<const Volume>> layers = loadLayers(scene, &layerVolumes);
      if (view.slice) {  // no GL: the slice written as `volray slice` writes one
        finishWrite();
        auto start = std::chrono::steady_clock::now();
        writeSliceView(view, scene, volume, layers);
        report.done(item, std::chrono::duration<double, std::milli>(
                              std::chrono::steady_clock::now() - start)
                              .count());
        continue;
      }
      Frame frame = resolve(scene, volume, layers);
      if (!context) {
        context = openContext(backend, chosen);
        report.backend(chosen, context->renderer());
      }
      if (!raycaster || uploadedFormat != frame.settings().textureFormat) {
        raycaster = std::make_unique<Raycaster>(*context);
        raycaster->upload(volume, frame.settings().textureFormat);
        uploadedFormat = frame.settings().textureFormat;
        printWarnings(scene.volume, raycaster->uploadWarnings());
      }
      // Its annotations laid out before the render (a failure costs no frame).
      figureOf(scene, frame, volume.units, plan.jobs[view.job].name, view.frame, view.output);
      AccuracyChoice accuracy;
      frame = frameForMaxError(*raycaster, frame, volume, &accuracy);
      Image image = raycaster->render(frame);
      double ms = raycaster->lastFrameMs();
      finishWrite();  // the previous view's
      pending = writeLater(plan, view, scene, frame, volume.units, std::move(image), accuracy);
      pendingItem = item;
      pendingMs = ms;
    } catch (const std::exception& e) {
      report.failed(item, e.what());
    }
  }
  finishWrite();
}

}  // namespace volray
