#include "io/slice_image.hpp"

#include <chrono>
#include <cmath>

#include "core/error.hpp"
#include "core/layers.hpp"
#include "io/annotate.hpp"

namespace volray {

double defaultSlicePosition(const Scene& scene, const Volume& volume, SlicePlane plane) {
  const SliceViews& s = scene.slices;
  SliceFrame frame = sliceFrame(plane, s.convention, s.align, volume);
  return s.crosshair ? glm::dot(*s.crosshair, frame.normal) : centrePosition(volume, frame);
}

SliceShot drawSlices(const Scene& scene, const Volume& volume,
                     const std::vector<std::shared_ptr<const Volume>>& layerVolumes,
                     const SliceRequest& request) {
  const SliceViews& s = scene.slices;
  const std::vector<double>& positions = request.positions;
  if (positions.empty()) throw Error("", "no slice position");
  SliceFrame frame = sliceFrame(request.plane, s.convention, s.align, volume);
  SliceShot shot;
  shot.windowLevel = s.windowLevel.value_or(defaultWindowLevel(volume));
  std::optional<TransferFunction> tf;
  if (s.tfColors) tf = scene.resolveTransferFunction(volume.minValue, volume.maxValue);
  // The volumes after the first, resolved at opacity 1 with their factors kept apart.
  std::vector<FrameLayer> layers = resolveLayersAtFullOpacity(scene, layerVolumes);
  std::vector<SliceOverlay> overlays;
  for (std::size_t k = 0; k < layers.size(); ++k)
    if (scene.layers[k].visible) overlays.push_back({&layers[k], scene.layers[k].opacity});

  int columns = int(std::ceil(std::sqrt(double(positions.size()))));
  int rows = int((positions.size() + columns - 1) / columns);
  shot.first = sliceGrid(volume, request.plane, frame, positions[0], {request.size});
  const SliceGrid& first = shot.first;
  if (double(first.width) * columns * first.height * rows > double(1 << 27))
    throw Error("slices",
                "the image would be larger than 2^27 pixels: fewer slices or a smaller size");
  Image canvas(first.width * columns, first.height * rows);
  for (glm::vec4& p : canvas.pixels) p = glm::vec4(0, 0, 0, 1);  // a montage's empty tiles
  Figure figure;
  figure.width = canvas.width, figure.height = canvas.height;
  for (std::size_t n = 0; n < positions.size(); ++n) {
    SliceGrid grid = sliceGrid(volume, request.plane, frame, positions[n], {request.size});
    auto t0 = std::chrono::steady_clock::now();
    std::vector<float> values = reslice(volume, grid);
    shot.resliceMs +=
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    Image tile = sliceImage(values, grid, shot.windowLevel, tf ? &*tf : nullptr);
    overlaySlice(tile, grid, overlays);
    int x0 = int(n % columns) * grid.width, y0 = int(n / columns) * grid.height;
    for (int j = 0; j < grid.height; ++j)
      for (int i = 0; i < grid.width; ++i) canvas.at(x0 + i, y0 + j) = tile.at(i, j);
    if (request.annotate) addSliceAnnotations(figure, grid, s.align, x0, y0, n == 0);
  }
  shot.resliceMs /= double(positions.size());
  // What a pixel means: its plane, the first tile's grid and the window (CONTRACT §15).
  shot.description = {{"volray_slice",
                       {{"plane", toString(request.plane)},
                        {"positions", positions},
                        {"pixel_mm", first.pixelMm},
                        {"first", vec3Json(first.first)},
                        {"right", vec3Json(frame.right)},
                        {"down", vec3Json(frame.down)},
                        {"window", shot.windowLevel.window},
                        {"level", shot.windowLevel.level},
                        {"slices", sliceViewsJson(s)}}}};
  shot.image = request.annotate ? drawFigure(canvas, figure) : std::move(canvas);
  return shot;
}

}  // namespace volray
