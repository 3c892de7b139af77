// Empty-space skipping over a coarse grid of bricks (brickSize voxels an edge). Each
// brick's texel holds what the blend asks of it, and no more (one channel fetched per
// segment costs less than four on software GL, which fetches for every lane every segment):
// compositing (and its shadow rays): r = the leap distance D of a brick the transfer
// function makes transparent (0: not transparent) for the ray's octant, so that the box of
// bricks up to D - 1 ahead of it on every axis may be leapt at once (core/bricks.hpp,
// octantLeapDistances: the eight octants' grids are stacked along z); render/derived_textures.cpp
// computes emptiness from the TF as the shader samples it, so skipping does not change the
// image. The isosurface: (r, g) = the min and max of f over the voxels its samples can
// touch (core/bricks.hpp: the voxels of their cells; cubic reconstruction's grid is
// widened). MIP and MinIP: (r, g) = that range over the 2 x 2 x 2 block of finer
// bricks the brick is the low corner of (extremum.glsl asks it once per run of segments).
// A blend file says how far a run of segments may be skipped from the texel (skipReach:
// 0, not at all; R, the box of bricks up to R - 1 ahead) and resynchronises after one
// (resumeAfterSkip; SKIP_PRIMING 1: by walking the last skipped segment, which samples the
// resume cut); the stepping stays on the same cuts, so the image is unchanged.
#include "lib/latch.glsl"
#include "lib/ray.glsl"
#include "lib/volume.glsl"

#if SKIP_EMPTY
layout(binding = TEXTURE_UNIT_BRICKS) uniform sampler3D uBricks;
struct SkipUniforms {    // render/uniforms.hpp
  vec3 brickSize;        // voxels per brick edge
  vec3 brickCount;       // bricks per axis
  float extremumStart;   // MIP / MinIP: the TF's flat end (lib/extremum.glsl)
  float skipMargin;      // what the texture's quantisation may add to a brick's range
};
layout(std140, binding = UNIFORM_BLOCK_SKIP) uniform SkipBlock { SkipUniforms uSkip; };
SkipUniforms latched(SkipUniforms u) {
  return LATCH_KEEPS ? u : SkipUniforms(vec3(0.0), vec3(0.0), 0.0, 0.0);
}
SkipUniforms gSkip = latched(uSkip);
vec3 gInverseBrickSize = 1.0 / gSkip.brickSize;  // exact: edges are powers of two (core/bricks.hpp)
vec3 gInverseBrickCount = 1.0 / gSkip.brickCount;

struct Brick {
  vec4 info;  // compositing: (leap distance, 0, 0, 1); the isosurface: (min, max, 0, 1)
  vec3 cell;  // the brick's index in the grid
};

// The brick holding the voxel index point p, and the one holding the ray's point at t.
vec3 brickCell(vec3 p) { return clamp(floor(p * gInverseBrickSize), vec3(0.0), gSkip.brickCount - 1.0); }
// Fetched by textureLod at the cell's centre (the grid samples nearest), not texelFetch:
// llvmpipe's texelFetch works out each lane's level and bounds, 179 instructions against
// 59 (tools/bench/jit_loops.sh), and software GL runs the brick test at every segment.
vec4 brickTexel(vec3 cell) { return textureLod(uBricks, (cell + 0.5) * gInverseBrickCount, 0.0); }
vec4 brickInfoAt(vec3 p) { return brickTexel(brickCell(p)); }
Brick brickAt(Ray ray, float t) {
  vec3 cell = brickCell(indexAt(ray, t));
#if SKIP_BY_LEAP_DISTANCE
  // Octant o = backward . (1, 2, 4) is slice o of eight along z: exact, as 1/8 is.
  vec3 coordinate = (cell + 0.5) * gInverseBrickCount;
  coordinate.z = (coordinate.z + dot(ray.backward, vec3(1.0, 2.0, 4.0))) * 0.125;
  return Brick(textureLod(uBricks, coordinate, 0.0), cell);
#else
  return Brick(brickTexel(cell), cell);
#endif
}

// [t enter, t exit] of the ray in the box of the bricks up to reach - 1 ahead of `cell` on
// each axis, in the ray's direction (reach 1: the brick itself). The box is taken 1/1000
// voxel inside, so that a sample the walk skips lies in it despite float rounding: its
// cell's voxels are ones the ranges cover.
vec2 brickSpan(Ray ray, vec3 cell, float reach) {
  vec3 behind = (reach - 1.0) * ray.backward, ahead = (reach - 1.0) - behind;
  vec3 lo = (cell - behind) * gSkip.brickSize + 1e-3;
  vec3 hi = min((cell + 1.0 + ahead) * gSkip.brickSize, gVolume.dims - 1.0) - 1e-3;
  // Slab test without branches (software GL runs every branch for every lane anyway): an
  // axis the ray runs parallel to gets a huge finite slope, so its planes bound nothing
  // unless the ray lies on one, where the span only shrinks (and a skip is declined).
  vec3 ta = (lo - ray.indexOrigin) * ray.indexSlope, tb = (hi - ray.indexOrigin) * ray.indexSlope;
  vec3 near = min(ta, tb), far = max(ta, tb);
  return vec2(max(max(near.x, near.y), near.z), min(min(far.x, far.y), far.z));
}
#endif
