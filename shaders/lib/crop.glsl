// What of a ray is rendered (CONTRACT §1): the volume's box, narrowed to the crop box and
// to the clip plane's kept side. The same arithmetic as core/cropping.cpp.
#include "lib/latch.glsl"
#include "lib/ray.glsl"

#if CROP || CLIP_PLANE
struct CropUniforms {  // render/uniforms.hpp
  vec3 cropLo;         // world mm (CROP)
  vec3 cropHi;
  vec3 clipOrigin;     // world mm (CLIP_PLANE)
  vec3 clipNormal;     // kept where normal . (x - origin) >= 0
};
layout(std140, binding = UNIFORM_BLOCK_CROP) uniform CropBlock { CropUniforms uCrop; };
CropUniforms latched(CropUniforms u) {
  return LATCH_KEEPS ? u : CropUniforms(vec3(0.0), vec3(0.0), vec3(0.0), vec3(0.0));
}
CropUniforms gCrop = latched(uCrop);  // shadow rays ask for their span at every sample
#endif

vec2 visibleSpan(Ray ray) {
  vec2 span = boxSpan(ray);
#if CROP
  for (int a = 0; a < 3; ++a) {
    float o = ray.origin[a], d = ray.direction[a];
    if (abs(d) < 1e-30) {
      if (o < gCrop.cropLo[a] || o > gCrop.cropHi[a]) return vec2(1.0, 0.0);
    } else {
      float ta = (gCrop.cropLo[a] - o) / d, tb = (gCrop.cropHi[a] - o) / d;
      span.x = max(span.x, min(ta, tb));
      span.y = min(span.y, max(ta, tb));
    }
  }
#endif
#if CLIP_PLANE
  float s0 = dot(gCrop.clipNormal, ray.origin - gCrop.clipOrigin);
  float ds = dot(gCrop.clipNormal, ray.direction);
  if (abs(ds) < 1e-30) {
    if (s0 < 0.0) return vec2(1.0, 0.0);
  } else if (ds > 0.0) {
    span.x = max(span.x, -s0 / ds);
  } else {
    span.y = min(span.y, -s0 / ds);
  }
#endif
  return span;
}
