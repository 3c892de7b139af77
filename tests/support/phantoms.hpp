// Small analytic volumes made in the tests, so every expected number can be computed
// independently of the renderer.
#pragma once

#include <cmath>
#include <functional>

#include "core/scene.hpp"
#include "core/transfer_function.hpp"
#include "core/volume.hpp"

namespace volray::test {

// dims voxels, spacing s, origin o; value(x) evaluated at each voxel centre's world point.
inline Volume makeVolume(glm::ivec3 dims, glm::dvec3 spacing, glm::dvec3 origin,
                         const std::function<double(const glm::dvec3&)>& value,
                         ScalarType type = ScalarType::f32) {
  Volume v;
  v.dims = dims;
  v.spacing = spacing;
  v.origin = origin;
  v.storedType = type;
  v.values.held().resize(v.voxelCount());
  std::size_t n = 0;
  for (int k = 0; k < dims.z; ++k)
    for (int j = 0; j < dims.y; ++j)
      for (int i = 0; i < dims.x; ++i)
        v.values.held()[n++] = float(value(v.worldFromIndex({i, j, k})));
  v.finalize("phantom");
  return v;
}

inline Volume constantCube(int n, double spacing, double value) {
  return makeVolume({n, n, n}, glm::dvec3(spacing), glm::dvec3(0), [=](auto&) { return value; });
}

// Three overlapping balls of different densities in a 48^3 grid: enough structure for a
// golden image to catch a change in sampling, classification or compositing.
inline Volume blobPhantom() {
  return makeVolume(
      {48, 48, 40}, {1.0, 1.0, 1.25}, {-23.5, -23.5, -24.375}, [](const glm::dvec3& p) {
        auto ball = [&](glm::dvec3 c, double r, double v) {
          double d = glm::length(p - c) / r;
          return d < 1 ? v * (1 - d * d) : 0.0;
        };
        return ball({0, 0, 0}, 20, 100) + ball({8, -6, 6}, 9, 250) + ball({-9, 4, -8}, 7, 400);
      });
}

// A TF over a volume's value range, opacity 0 to `opacity`, blue to orange: the one the
// phantom comparisons with the reference use.
inline TransferFunction blueToOrange(const Volume& v, double opacity) {
  TransferFunction tf;
  tf.opacity = {{v.minValue, 0.0}, {v.maxValue, opacity}};
  tf.color = {{v.minValue, {0.2, 0.4, 1.0}}, {v.maxValue, {1.0, 0.8, 0.3}}};
  return tf;
}

// The oblique view of those comparisons: azimuth 30, elevation 20 degrees.
inline Camera obliqueView(const Volume& v) {
  CameraSpec spec;
  spec.azimuth = 30;
  spec.elevation = 20;
  return spec.resolve(v.bounds());
}

}  // namespace volray::test
