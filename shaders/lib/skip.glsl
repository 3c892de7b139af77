// Empty-space skipping over a coarse grid of bricks (uBrickSize voxels an edge). Each
// brick's texel holds r: 1 when the transfer function makes every sample in it transparent
// (render/raycaster.cpp computes it from the TF as the shader samples it, so skipping does
// not change the image), g, b: the min and max of f over the voxels its samples can touch
// (a two-voxel margin: trilinear and cubic reconstruction). A blend file decides from the
// texel whether a run of segments may be skipped (canSkip) and resynchronises after one
// (resumeAfterSkip); the stepping stays on the same cuts, so the image is unchanged.
#include "lib/ray.glsl"
#include "lib/volume.glsl"

#if SKIP_EMPTY
layout(binding = TEXTURE_UNIT_BRICKS) uniform sampler3D uBricks;
uniform vec3 uBrickSize;   // voxels per brick edge
uniform vec3 uBrickCount;  // bricks per axis

struct Brick {
  vec4 info;  // (empty, min, max, 0)
  vec2 span;  // [t enter, t exit] of the ray in the brick's box
};

// The brick holding world point x, and where the ray crosses it.
Brick brickAt(Ray ray, vec3 x) {
  vec3 cell = clamp(floor(indexOf(x) / uBrickSize), vec3(0.0), uBrickCount - 1.0);
  Brick b;
  b.info = texelFetch(uBricks, ivec3(cell), 0);
  vec3 lo = cell * uBrickSize, hi = min(lo + uBrickSize, uDims - 1.0);
  vec3 o = indexOf(ray.origin);
  vec3 d = mat3(uIndexFromWorld) * ray.direction;
  float t0 = -3.0e38, t1 = 3.0e38;
  for (int a = 0; a < 3; ++a) {
    if (abs(d[a]) < 1e-30) continue;  // parallel: inside on this axis (x is in the brick)
    float ta = (lo[a] - o[a]) / d[a], tb = (hi[a] - o[a]) / d[a];
    t0 = max(t0, min(ta, tb));
    t1 = min(t1, max(ta, tb));
  }
  b.span = vec2(t0, t1);
  return b;
}
#endif
