// Camera rays and the volume box (CONTRACT §1, §5).
#include "lib/image.glsl"
#include "lib/volume.glsl"

struct Ray {
  vec3 origin;          // world mm
  vec3 direction;       // unit
  vec3 indexOrigin;     // the same ray in voxel index space (indexOf), so that the point at
  vec3 indexDirection;  // t costs three multiply-adds in the walk, not a matrix product
  vec3 indexSlope;      // 1 / indexDirection, huge and finite on an axis the ray runs along
  vec3 backward;        // 1 on an axis where the index direction is negative, else 0
};

Ray makeRay(vec3 origin, vec3 direction) {
  vec3 d = mat3(gVolume.indexFromWorld) * direction;
  vec3 slope = 1.0 / mix(d, vec3(1e-30), lessThan(abs(d), vec3(1e-30)));
  return Ray(origin, direction, indexOf(origin), d, slope, vec3(lessThan(d, vec3(0.0))));
}

vec3 pointAt(Ray ray, float t) { return ray.origin + t * ray.direction; }
vec3 indexAt(Ray ray, float t) { return ray.indexOrigin + t * ray.indexDirection; }

// gl_FragCoord is the pixel centre, y up from the bottom row: the same centre that CONTRACT §5
// names ((i + 0.5) / W, (j + 0.5) / H) with j down from the top.
Ray cameraRay(vec2 fragCoord) {
  const CameraUniforms c = gCamera;
  vec2 ndc = 2.0 * fragCoord / c.imageSize - 1.0;
  float aspect = c.imageSize.x / c.imageSize.y;
#if PARALLEL_PROJECTION
  return makeRay(c.eye + c.right * (ndc.x * c.parallelScale * aspect) + c.up * (ndc.y * c.parallelScale),
                 c.forward);
#else
  return makeRay(c.eye, normalize(c.forward + c.right * (ndc.x * c.tanHalfAngle * aspect) +
                                  c.up * (ndc.y * c.tanHalfAngle)));
#endif
}

// The ray's span inside the box of voxel centres, [0, dims - 1] in index space (slab test),
// with t >= 0 so that rays start at the eye. Empty when x >= y.
vec2 boxSpan(Ray ray) {
  vec3 o = ray.indexOrigin, d = ray.indexDirection;
  float t0 = 0.0, t1 = 3.0e38;
  for (int a = 0; a < 3; ++a) {
    float hi = gVolume.dims[a] - 1.0;
    if (abs(d[a]) < 1e-30) {
      if (o[a] < 0.0 || o[a] > hi) return vec2(1.0, 0.0);
    } else {
      float ta = (0.0 - o[a]) / d[a], tb = (hi - o[a]) / d[a];
      t0 = max(t0, min(ta, tb));
      t1 = min(t1, max(ta, tb));
    }
  }
  return vec2(t0, t1);
}
