// The CPU reference's part of the volumes after the first (CONTRACT §12): the tint of the
// first volume's samples, the mixture of overlapping media, and the cuts that keep each
// piece of a ray smooth in every volume. Internal to core/reference.cpp.
#pragma once

#include <vector>

#include "core/camera.hpp"
#include "core/field.hpp"
#include "core/frame.hpp"

namespace volray {

// Colour and extinction of the medium at a point: for single scattering the colour is the
// source term per unit extinction (CONTRACT §10).
struct Medium {
  glm::dvec3 color;
  double extinction;
};

class ReferenceLayers {
 public:
  // `light`: the surface shading's light, which shades every volume alike.
  ReferenceLayers(const Frame& frame, const RenderSettings& settings, const glm::dvec3& light);
  bool empty() const { return layers_.empty(); }

  // A label map in tint mode colours the first volume's samples where its label is visible.
  void tint(glm::dvec3& color, const glm::dvec3& world) const;
  // Overlapping media: kappa = sum kappa_i, c = sum kappa_i c_i / kappa, each c_i shaded
  // with its own volume's gradient; where some are opaque (kappa_i = inf), the mean of
  // their colours. `first`: the first volume's medium, shaded.
  Medium mixed(const Medium& first, const glm::dvec3& world, const glm::dvec3& towardEye) const;
  // The layers' cell faces (integer index planes, and half-integer ones where a label map
  // is nearest) added to `cuts` in [t0, t1], and within those pieces where a layer's medium
  // has a kink or a step: an intensity volume's crossings of its TF's control values, a
  // label map's changes of label (found at 8 points a piece, then bisected; a label region
  // thinner than 1/8 of a piece along the ray can be missed), so that adaptive refinement
  // meets smooth pieces. Sorted.
  void addCuts(const Ray& ray, double t0, double t1, std::vector<double>& cuts) const;

 private:
  // A layer with its field (trilinear), its shading's gradient threshold and its TF's kinks.
  struct Sampler {
    const FrameLayer* layer;
    Field field;
    SurfaceShader shader;
    std::vector<double> controlValues;
  };
  void addCellFaces(const Ray& ray, double t0, double t1, std::vector<double>& cuts) const;
  void addLabelChanges(const Sampler& l, const glm::dvec3& o, const glm::dvec3& d, double a,
                       double b, std::vector<double>& out) const;
  bool shaded_;
  std::vector<Sampler> layers_;
};

}  // namespace volray
