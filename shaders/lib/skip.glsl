// Empty-space skipping over a coarse grid of bricks (uBrickSize voxels an edge). Each
// brick's texel holds r: 1 when the transfer function makes every sample in it transparent
// (render/raycaster.cpp computes it from the TF as the shader samples it, so skipping does
// not change the image), g, b: the min and max of f over the voxels its samples can touch
// (core/bricks.hpp: the voxels of their cells; cubic reconstruction's grid is widened). A blend file decides from the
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

// The brick holding the ray's point at t, and where the ray crosses it.
Brick brickAt(Ray ray, float t) {
  vec3 cell = clamp(floor(indexAt(ray, t) / uBrickSize), vec3(0.0), uBrickCount - 1.0);
  Brick b;
  b.info = texelFetch(uBricks, ivec3(cell), 0);
  // The box is taken 1/1000 voxel inside the brick's, so that a sample the walk skips lies
  // in it despite float rounding: its cell's voxels are the ones the brick's range covers.
  vec3 lo = cell * uBrickSize + 1e-3, hi = min(cell * uBrickSize + uBrickSize, uDims - 1.0) - 1e-3;
  // Slab test without branches (software GL runs every branch for every lane anyway): an
  // axis the ray runs parallel to gets a huge finite slope, so its planes bound nothing
  // unless the ray lies on one, where the span only shrinks (and a skip is declined).
  vec3 d = ray.indexDirection;
  vec3 slope = 1.0 / mix(d, vec3(1e-30), lessThan(abs(d), vec3(1e-30)));
  vec3 ta = (lo - ray.indexOrigin) * slope, tb = (hi - ray.indexOrigin) * slope;
  vec3 near = min(ta, tb), far = max(ta, tb);
  b.span = vec2(max(max(near.x, near.y), near.z), min(min(far.x, far.y), far.z));
  return b;
}
#endif
