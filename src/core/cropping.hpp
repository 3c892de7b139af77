// The part of a ray that is rendered (CONTRACT §1): inside the volume's box, inside the
// crop box, on the kept side of the clip plane. The CPU reference uses this; the shader's
// visibleSpan (shaders/lib/ray.glsl) is the same arithmetic in float.
#pragma once

#include <optional>

#include "core/camera.hpp"
#include "core/settings.hpp"

namespace volray {

// Narrows [t0, t1] (mm along the ray) to the crop box and the clip plane's kept side;
// leaves t0 >= t1 when nothing is left.
void cropSpan(const Ray& ray, const std::optional<CropBox>& crop,
              const std::optional<ClipPlane>& clip, double& t0, double& t1);

}  // namespace volray
