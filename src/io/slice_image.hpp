// A slice, or a montage of slices, of a scene's first volume with its other volumes over
// it (CONTRACT §15): what `volray slice`, batch's slice views and the Python module's
// volray.slice draw. core/slice holds the geometry and the reslice; this lays the tiles out
// and annotates them (io/annotate).
#pragma once

#include <memory>
#include <vector>

#include "core/image.hpp"
#include "core/json_fields.hpp"
#include "core/scene.hpp"
#include "core/slice.hpp"
#include "core/volume.hpp"

namespace volray {

struct SliceRequest {
  SlicePlane plane = SlicePlane::axial;
  std::vector<double> positions;  // mm along the normal, one tile each (at least one)
  glm::ivec2 size{0};             // a tile's; 0 x 0: the extent at the smallest spacing
  bool annotate = true;           // letters, position, scale bar
};

struct SliceShot {
  Image image;
  Json description;  // the image's: the grid, the window, the scene's slices
  SliceGrid first;   // the first tile's grid
  WindowLevel windowLevel;
  double resliceMs = 0;  // a tile's, on average
};

// The tiles in a grid as square as their count allows, row by row; `layers` are the
// scene's volumes after the first (loadLayers). Throws for an image over 2^27 pixels.
SliceShot drawSlices(const Scene& scene, const Volume& volume,
                     const std::vector<std::shared_ptr<const Volume>>& layers,
                     const SliceRequest& request);

// The position the scene asks for when none is given: its crosshair's, else the centre.
double defaultSlicePosition(const Scene& scene, const Volume& volume, SlicePlane plane);

}  // namespace volray
