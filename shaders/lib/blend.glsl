// The blend interface, and the walk's and blends' settings (CONTRACT §2, §4).
//
// raycast.frag walks a ray in segments and hands them to the one blend file its variant
// includes (composite, emission_only, absorption_only, isosurface, extremum). Each defines:
//   struct BlendState;                          what the blend carries along the ray
//   BlendState beginBlend(Ray ray, float t0);   at the visible span's start
//   bool blendSegment(inout BlendState s, Ray ray, float ta, float tb, bool fullLength);
//                                               segment [ta, tb]; fullLength: tb - ta = d,
//                                               a constant at each call; true: the ray may stop
//   vec4 endBlend(BlendState s, Ray ray);       the pixel: (L, alpha = 1 - T)
// With SKIP_EMPTY (lib/skip.glsl) also:
//   float skipReach(BlendState s, vec4 brick);  0: the brick may not be passed; R: the box of
//                                               bricks up to R - 1 ahead may
//   #define SKIP_PRIMING 0 or 1                 1: resume by walking the last skipped segment
//   void resumeAfterSkip(inout BlendState s);   after a skip
//   (raycast.frag gives the three for blends that pass what the TF makes transparent,
//   unless the blend defines BLEND_SKIPS_BY_ITSELF 1, as the isosurface does.)
// Compositing with DEFERRED_BLEND (GpuPlan::defersBlend) splits blendSegment in two:
//   vec4 classifySegment(Ray, float ta, float tb, bool fullLength)   (lib/classify.glsl)
//   bool blendClassified(inout BlendState, Ray, vec4 segment, float ta, float tb)
// A blend that walks its own full segments (extremum.glsl) defines BLEND_WALKS_MIDPOINTS 1
// and
//   int blendMidpoints(inout BlendState s, Ray ray, float tMid, float d, int n);
//                                               n segments of length d from midpoint tMid;
//                                               returns the samples taken
#include "lib/latch.glsl"

struct BlendUniforms {        // render/uniforms.hpp
  float step;                 // segment length d, mm
  int maxSegments;            // bound of the loop: the box diagonal / d, and 2 more
  float termination;          // epsilon: compositing stops once T is below it
  float isoValue;             // the isosurface's value
  float gradientOpacityLow;   // |grad f| ramp: opacity x 0 .. 1 (GRADIENT_OPACITY)
  float gradientOpacityHigh;
};
layout(std140, binding = UNIFORM_BLOCK_BLEND) uniform BlendBlock { BlendUniforms uBlend; };
BlendUniforms latched(BlendUniforms u) {
  return LATCH_KEEPS ? u : BlendUniforms(0.0, 0, 0.0, 0.0, 0.0, 0.0);
}
BlendUniforms gBlend = latched(uBlend);
