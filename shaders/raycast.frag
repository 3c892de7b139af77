#version 450 core
// The ray caster's only main(): cast the pixel's ray, walk it through the volume box in
// segments of the step length, and hand each segment to the blend mode (CONTRACT §2, §4).
// Features arrive as defines (render/shader_variant.cpp); the stepping is kept apart from
// what happens at each segment.
// The blend interface: lib/blend.glsl. Each lib file includes what it uses; the assembler
// includes a file once wherever that is certain, whatever #if it was first met in
// (gl/shader_source.cpp). Uniforms are read from blocks latched once per pixel
// (lib/latch.glsl).
#define LATCH_BY_FRAG_COORD
#include "lib/constants.glsl"
#include "lib/blend.glsl"
#include "lib/ray.glsl"
#include "lib/crop.glsl"
#include "lib/jitter.glsl"
#include "lib/skip.glsl"

#if BLEND == BLEND_COMPOSITE && MODEL == MODEL_EMISSION_ONLY
#include "lib/emission_only.glsl"
#elif BLEND == BLEND_COMPOSITE && MODEL == MODEL_ABSORPTION_ONLY
#include "lib/absorption_only.glsl"
#elif BLEND == BLEND_COMPOSITE
#include "lib/composite.glsl"
#elif BLEND == BLEND_ISOSURFACE
#include "lib/isosurface.glsl"
#else
#include "lib/extremum.glsl"
#endif
#ifndef BLEND_WALKS_MIDPOINTS
#define BLEND_WALKS_MIDPOINTS 0
#endif
#ifndef BLEND_SKIPS_BY_ITSELF
#define BLEND_SKIPS_BY_ITSELF 0
#endif
#if SKIP_EMPTY && !BLEND_SKIPS_BY_ITSELF && !BLEND_WALKS_MIDPOINTS
// The skipping of compositing, emission-only and absorption-only (lib/blend.glsl): a brick
// the TF makes transparent adds nothing and leaves T as it is, so the box of bricks its
// leap distance reaches may be passed.
float skipReach(BlendState s, vec4 brick) { return brick.r; }
#define SKIP_PRIMING SEGMENTS_CARRY_FRONT
void resumeAfterSkip(inout BlendState s) { resumeSegments(); }
#endif
// DEFERRED_BLEND: at most this many segments are classified between two blends, so that
// a lane in a run of visible segments waits for the others' search a bounded time.
#define DEFER_RUN 16

float gStep = gBlend.step;                // segment length d, mm
int gMaxSegments = gBlend.maxSegments;    // bound of the loop: the box diagonal / d, and 2 more

layout(location = 0) out vec4 fragColor;
#if LOOP_BUDGET
// Software GL (llvmpipe) ends every loop of a pixel once their iterations together reach
// 65535 (one counter per shader invocation, not per loop), silently; shadow rays inside
// the walk can get there. 1 where the walk did not end by its own rule: the ray caster
// refuses such an image (render/lighting.cpp).
layout(location = 1) out float fragWalkCut;
#elif COUNT_SAMPLES
// Benchmarks only (render/sample_cost.cpp): how many segments this pixel's walk classified.
layout(location = 1) out float fragSamples;
#endif

// Where the walk stands: segment k is [ta, tb]. The cuts sit at t0 + firstCut + k d;
// without jitter firstCut = d (CONTRACT §2, Sampling). Every segment the loop classifies
// has length d; the two that may be shorter, a jittered first and the span's last, are
// classified outside it (main), so that the loop holds one rule per segment: software GL
// runs both arms of a branch for every lane, and a short segment's opacity correction
// costs a log2 and an exp2 that a segment of length d takes from the segment table.
struct Walk {
  int k;
  float ta, tb;
  float checkAfter;  // SKIP_EMPTY: the next t at which a brick is asked whether to skip it
};

const int WALK_SEGMENT = 0;  // segment k, of length d, is ready to classify
const int WALK_PASSED = 1;   // nothing to classify at k (an empty cut, or skipped bricks)
const int WALK_ENDED = 2;    // the ray has left the visible span
const int WALK_LAST = 3;     // segment k is the span's last, shorter than d

#if !BLEND_WALKS_MIDPOINTS
int segmentAt(inout Walk w, inout BlendState state, Ray ray, vec2 span, float firstCut) {
  int k = w.k;
  w.ta = (k == 0) ? span.x : span.x + firstCut + float(k - 1) * gStep;
  if (w.ta >= span.y) return WALK_ENDED;
  w.tb = min(span.x + firstCut + float(k) * gStep, span.y);
  if (w.tb <= w.ta) return WALK_PASSED;
#if SKIP_EMPTY
  // A segment inside a box of bricks the blend may pass: skip every segment up to the
  // box's exit (tb(j) = t0 + firstCut + j d <= exit; k becomes the last of them), then
  // resume on the same cuts; a blend that carries the last cut's sample (SKIP_PRIMING 1)
  // resumes with the last skipped segment, which samples that cut (resumeAfterSkip). A
  // brick that may not be passed is not asked again until the ray leaves it.
  if (w.ta >= w.checkAfter) {
    Brick brick = brickAt(ray, 0.5 * (w.ta + w.tb));
    float reach = skipReach(state, brick.info);
    vec2 box = brickSpan(ray, brick.cell, max(reach, 1.0));
    if (reach == 0.0) {
      w.checkAfter = box.y;
    } else if (w.ta >= box.x && w.tb <= box.y) {
      int last = int(floor((box.y - span.x - firstCut) / gStep));
      if (last - SKIP_PRIMING > k) {
        w.k = last - SKIP_PRIMING;
        float resume = span.x + firstCut + float(last) * gStep;
        if (resume >= span.y) return WALK_ENDED;
        resumeAfterSkip(state);
        return WALK_PASSED;
      }
    }
  }
#endif
  // A last segment within 0.1% of d (float rounding of the cuts) counts as full.
  if (w.tb >= span.y && w.tb - w.ta < 0.999 * gStep) return WALK_LAST;
  return WALK_SEGMENT;
}
#endif

void main() {
  Ray ray = cameraRay(gl_FragCoord.xy);
  vec2 span = visibleSpan(ray);  // [t0, t1], mm along the ray: box, crop, clip, t >= 0
  // A ray that misses keeps the target's clear value, (background, 0) and no walk record
  // (render/render_target.cpp). Software GL runs the code after this for every lane of the
  // group, masked, even when all have missed (Mesa 22.3 ends no group at a discard), so
  // the draw is scissored to the pixels whose rays can meet the volume; this discard is
  // for those in that rectangle that do not.
  if (span.x >= span.y) discard;
  BlendState state = beginBlend(ray, span.x);
  float firstCut = gStep * firstCutFraction(gl_FragCoord.xy);
  Walk w = Walk(0, 0.0, 0.0, -1.0);
  bool finished = false;    // the walk ended by its own rule (LOOP_BUDGET)
  bool terminated = false;  // the blend said the ray may stop
  int samples = 0;          // segments classified (COUNT_SAMPLES)
  int next = WALK_PASSED;
#if JITTER
  // The jittered first segment [t0, t0 + firstCut], shorter than d.
  w.tb = min(span.x + firstCut, span.y);
  ++samples;
  terminated = blendSegment(state, ray, span.x, w.tb, false);
  w.k = terminated ? gMaxSegments + 1 : 1;
#endif
#if BLEND_WALKS_MIDPOINTS
  {
    // The full segments from k on, [ta(k), ta(k) + d] within the span (the last within
    // 0.1% of d, as segmentAt counts it), to the blend; then the span's last, if any.
    float ta = span.x + firstCut + float(w.k - 1) * gStep;
    float full = clamp(floor((span.y - ta) / gStep + 0.001), 0.0, float(gMaxSegments + 1 - w.k));
    int n = int(full);
    samples += blendMidpoints(state, ray, ta + 0.5 * gStep, gStep, n);
    w.k += n;
    w.ta = span.x + firstCut + float(w.k - 1) * gStep;
    w.tb = span.y;
    next = w.ta < span.y ? WALK_LAST : WALK_ENDED;
  }
#elif !DEFERRED_BLEND
  for (; w.k <= gMaxSegments; ++w.k) {
    next = segmentAt(w, state, ray, span, firstCut);
    if (next == WALK_ENDED || next == WALK_LAST) break;
    if (next == WALK_PASSED) continue;
    ++samples;
    if (blendSegment(state, ray, w.ta, w.tb, true)) {
      terminated = true;
      break;
    }
  }
#else
  // Software GL runs an if's body for every lane of its SIMD group, needed or not; it
  // leaves a loop only when every lane has. So segments are classified in an inner loop
  // that each lane leaves at its next segment that is not zero, and the group pays the
  // costly blend once per such segment instead of once per segment (the segments it
  // passes over are zero: blending them changes nothing).
  for (int outer = 0; outer <= gMaxSegments && w.k <= gMaxSegments; ++outer) {
    vec4 segment = vec4(0.0);
    bool visible = false;  // the segment blends to something
    next = WALK_PASSED;
    for (int i = 0; i < DEFER_RUN && w.k <= gMaxSegments; ++i) {
      next = segmentAt(w, state, ray, span, firstCut);
      if (next == WALK_ENDED || next == WALK_LAST) break;
      if (next == WALK_SEGMENT) {
        ++samples;
        segment = classifySegment(ray, w.ta, w.tb, true);
        visible = segment != vec4(0.0);
#if LAYERS > 0 && LAYER_MEDIA
        // Where the first volume is empty another volume's medium may be there (CONTRACT
        // §12): it is blended here, as it needs none of the first volume's costly part, so
        // that the group leaves this loop only where some lane's first volume is visible.
        if (!visible && blendLayersAlone(state, ray, w.ta, w.tb)) {
          terminated = true;
          break;
        }
#endif
        if (visible) break;
      }
      ++w.k;
    }
    if (terminated || next == WALK_ENDED || next == WALK_LAST) break;
    if (visible) {
      if (blendClassified(state, ray, segment, w.ta, w.tb)) {
        terminated = true;
        break;
      }
      ++w.k;
    }
  }
#endif
  // The span's last segment, shorter than d: its own length's rule, once per ray.
  if (next == WALK_LAST) {
    ++samples;
    terminated = blendSegment(state, ray, w.ta, w.tb, false);
  }
  finished = terminated || next == WALK_ENDED || next == WALK_LAST;
  fragColor = endBlend(state, ray);
#if LOOP_BUDGET
  fragWalkCut = finished || w.k > gMaxSegments ? 0.0 : 1.0;
#elif COUNT_SAMPLES
  fragSamples = float(samples);
#endif
}
