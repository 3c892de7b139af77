#version 450 core
// The ray caster's only main(): cast the pixel's ray, walk it through the volume box in
// segments of the step length, and hand each segment to the blend mode (CONTRACT §2, §4).
// Features arrive as defines (render/shader_variant.cpp); the stepping is kept apart from
// what happens at each segment.
// Every lib file a blend file uses is included here, before the #if: the assembler includes
// each file once, so a file first met inside a disabled branch would be missing elsewhere.
#include "lib/constants.glsl"
#include "lib/image.glsl"
#include "lib/volume.glsl"
#include "lib/ray.glsl"
#include "lib/crop.glsl"
#include "lib/jitter.glsl"
#include "lib/sample.glsl"
#include "lib/transfer_function.glsl"
#include "lib/gradient.glsl"
#include "lib/shade.glsl"
#include "lib/skip.glsl"
#include "lib/lights.glsl"
#include "lib/phase.glsl"
#include "lib/shadow.glsl"
#include "lib/scattering.glsl"
#include "lib/classify.glsl"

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

uniform float uStep;       // segment length d, mm
uniform int uMaxSegments;  // bound of the loop: the box diagonal / d, and 2 more

layout(location = 0) out vec4 fragColor;
#if LOOP_BUDGET
// Software GL (llvmpipe) ends every loop of a pixel once their iterations together reach
// 65535 (one counter per shader invocation, not per loop), silently; shadow rays inside
// the walk can get there. 1 where the walk did not end by its own rule: the ray caster
// refuses such an image (render/lighting.cpp).
layout(location = 1) out float fragWalkCut;
#endif

void main() {
  Ray ray = cameraRay(gl_FragCoord.xy);
  vec2 span = visibleSpan(ray);  // [t0, t1], mm along the ray: box, crop, clip, t >= 0
  if (span.x >= span.y) {
    fragColor = vec4(uBackground, 0.0);
#if LOOP_BUDGET
    fragWalkCut = 0.0;
#endif
    return;
  }
  BlendState state = beginBlend(ray, span.x);
  // The cuts sit at t0 + firstCut + k d; without jitter firstCut = d (CONTRACT §2, Sampling).
  float firstCut = uStep * firstCutFraction(gl_FragCoord.xy);
#if SKIP_EMPTY
  float checkAfter = -1.0;  // the next t at which a brick is asked whether it may be skipped
#endif
  bool finished = false;  // the walk ended by its own rule (LOOP_BUDGET)
  int k = 0;
  for (; k <= uMaxSegments; ++k) {
    float ta = (k == 0) ? span.x : span.x + firstCut + float(k - 1) * uStep;
    if (ta >= span.y) {
      finished = true;
      break;
    }
    float tb = min(span.x + firstCut + float(k) * uStep, span.y);
    if (tb <= ta) continue;
#if SKIP_EMPTY
    // A segment inside a brick the blend may pass: skip every segment up to the brick's
    // exit (tb(j) = t0 + firstCut + j d <= exit), then resume on the same cuts. A brick
    // that may not be passed is not asked again until the ray leaves it.
    if (ta >= checkAfter) {
      Brick brick = brickAt(ray, ray.origin + 0.5 * (ta + tb) * ray.direction);
      if (!canSkip(state, brick.info)) {
        checkAfter = brick.span.y;
      } else if (ta >= brick.span.x && tb <= brick.span.y) {
        int last = int(floor((brick.span.y - span.x - firstCut) / uStep));
        if (last > k) {
          k = last;
          float resume = span.x + firstCut + float(k) * uStep;
          if (resume >= span.y) {
            finished = true;
            break;
          }
          resumeAfterSkip(state, ray, resume);
          continue;
        }
      }
    }
#endif
    // Full length d unless it is the (jittered) first or a shorter last segment; a last
    // segment within 0.1% of d (float rounding of the cuts) counts as full.
    bool fullLength = (k > 0 || JITTER == 0) && (tb < span.y || tb - ta >= 0.999 * uStep);
    if (blendSegment(state, ray, ta, tb, fullLength)) {
      finished = true;
      break;
    }
  }
  fragColor = endBlend(state, ray);
#if LOOP_BUDGET
  fragWalkCut = finished || k > uMaxSegments ? 0.0 : 1.0;
#endif
}
