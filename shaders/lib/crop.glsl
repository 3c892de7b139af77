// What of a ray is rendered (CONTRACT §1): the volume's box, narrowed to the crop box and
// to the clip plane's kept side. The same arithmetic as core/cropping.cpp.
#include "lib/ray.glsl"

#if CROP
uniform vec3 uCropLo, uCropHi;  // world mm
#endif
#if CLIP_PLANE
uniform vec3 uClipOrigin, uClipNormal;  // world mm; kept where normal . (x - origin) >= 0
#endif

vec2 visibleSpan(Ray ray) {
  vec2 span = boxSpan(ray);
#if CROP
  for (int a = 0; a < 3; ++a) {
    float o = ray.origin[a], d = ray.direction[a];
    if (abs(d) < 1e-30) {
      if (o < uCropLo[a] || o > uCropHi[a]) return vec2(1.0, 0.0);
    } else {
      float ta = (uCropLo[a] - o) / d, tb = (uCropHi[a] - o) / d;
      span.x = max(span.x, min(ta, tb));
      span.y = min(span.y, max(ta, tb));
    }
  }
#endif
#if CLIP_PLANE
  float s0 = dot(uClipNormal, ray.origin - uClipOrigin);
  float ds = dot(uClipNormal, ray.direction);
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
