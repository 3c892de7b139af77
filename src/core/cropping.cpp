#include "core/cropping.hpp"

#include <algorithm>

namespace volray {

void cropSpan(const Ray& ray, const std::optional<CropBox>& crop,
              const std::optional<ClipPlane>& clip, double& t0, double& t1) {
  if (crop) {
    // The slab test against the world-aligned box.
    for (int a = 0; a < 3; ++a) {
      double o = ray.origin[a], d = ray.direction[a];
      if (d == 0) {
        if (o < crop->lo[a] || o > crop->hi[a]) t1 = t0;
        continue;
      }
      double ta = (crop->lo[a] - o) / d, tb = (crop->hi[a] - o) / d;
      t0 = std::max(t0, std::min(ta, tb));
      t1 = std::min(t1, std::max(ta, tb));
    }
  }
  if (clip) {
    // s(t) = n . (o + t d - p): kept where s >= 0.
    double s0 = glm::dot(clip->normal, ray.origin - clip->origin);
    double ds = glm::dot(clip->normal, ray.direction);
    if (ds == 0) {
      if (s0 < 0) t1 = t0;
    } else if (ds > 0) {
      t0 = std::max(t0, -s0 / ds);
    } else {
      t1 = std::min(t1, -s0 / ds);
    }
  }
}

}  // namespace volray
