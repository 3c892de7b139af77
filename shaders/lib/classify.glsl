// Classification of one segment [ta, tb] of the ray (CONTRACT §2), one mode per variant:
//   post-interpolative: sample f at the midpoint, then look the TF up (a segment of
//                       length d: the segment table, the TF with its opacity corrected);
//   pre-interpolative:  interpolate the classified voxels (c, a) to the midpoint;
//   pre-integrated:     look (f(ta), f(tb)) up in the pre-integration table for length d
//                       (Engel et al. 2001); a shorter first or last segment takes the
//                       post-interpolative rule at its midpoint.
#include "lib/latch.glsl"
#include "lib/constants.glsl"
#include "lib/ray.glsl"
#include "lib/sample.glsl"
#include "lib/transfer_function.glsl"

#if CLASSIFY == CLASSIFY_PRE
layout(binding = TEXTURE_UNIT_CLASSIFIED_VOLUME) uniform sampler3D uClassifiedVolume;  // (c, a) per voxel

vec4 classifiedAt(vec3 index) {
#if INTERP == INTERP_NEAREST
  return texelFetch(uClassifiedVolume, clamp(ivec3(floor(index + 0.5)), ivec3(0), ivec3(gVolume.dims) - 1), 0);
#else
  return texture(uClassifiedVolume, (index + 0.5) * gInverseDims);
#endif
}
#endif

#if CLASSIFY == CLASSIFY_PREINTEGRATED
// x: s_front, y: s_back; (C, alpha) for a segment of length d
layout(binding = TEXTURE_UNIT_PREINTEGRATION_TABLE) uniform sampler2D uPreintegrationTable;
// Both axes' (lib/transfer_function.glsl).
TableAxis gPreAxis = tableAxis(gTransfer.preintegrationLo, gTransfer.preintegrationHi,
                               gTransfer.preintegrationSize);

float gFrontValue;  // f at the current segment's front cut
bool gFrontValid;   // and whether that sample is valid (CONTRACT §11)

vec4 preintegratedSegment(float front, float back) {
  return texture(uPreintegrationTable, tableCoordinate(gPreAxis, vec2(front, back)));
}
#endif

// Called once per ray, before the first segment.
void beginSegments(Ray ray, float t0) {
#if CLASSIFY == CLASSIFY_PREINTEGRATED
  gFrontValue = sampleAt(ray, t0);
  gFrontValid = validAlong(ray, t0);
#endif
}

// Pre-integration carries f from one cut to the next. After skipped segments the walk
// resumes with the last skipped one (SEGMENTS_CARRY_FRONT: the blend's SKIP_PRIMING), whose
// front was not sampled: marked not valid, that segment is empty, as every skipped one is,
// and samples its back cut for the next. Sampling the resume cut here instead would put a
// volume fetch into every segment: software GL runs the skip's code for every lane
// whenever one lane skips.
#if CLASSIFY == CLASSIFY_PREINTEGRATED
#define SEGMENTS_CARRY_FRONT 1
#else
#define SEGMENTS_CARRY_FRONT 0
#endif
void resumeSegments() {
#if CLASSIFY == CLASSIFY_PREINTEGRATED
  gFrontValid = false;
#endif
}

// The colour and opacity (c, a) at the segment's midpoint, not corrected for its length:
// what the models other than emission-absorption classify (post or pre-interpolative).
vec4 classifyPoint(Ray ray, float ta, float tb) {
  vec3 midpoint = indexAt(ray, 0.5 * (ta + tb));
  if (!validIndex(midpoint)) return vec4(0.0);  // CONTRACT §11: empty
#if CLASSIFY == CLASSIFY_PRE
  return classifiedAt(midpoint);
#else
  return transferFunction(sampleIndex(midpoint));
#endif
}

// Post-interpolative: the segment whose midpoint's value is `value`. fullLength is a
// constant at every call (raycast.frag), so only one arm is compiled.
vec4 segmentOfValue(float value, float segmentLength, bool fullLength) {
  if (fullLength) return fullSegment(value);
  return segmentFromPoint(transferFunction(value), segmentLength);
}

// A segment touching a non-finite voxel is empty (CONTRACT §11): post and pre by the
// validity of the midpoint, pre-integrated by that of both cuts.
vec4 classifySegment(Ray ray, float ta, float tb, bool fullLength) {
  float segmentLength = tb - ta;
  vec3 midpoint = indexAt(ray, 0.5 * (ta + tb));  // voxel index space
#if CLASSIFY == CLASSIFY_POST
  if (!validIndex(midpoint)) return vec4(0.0);
  return segmentOfValue(sampleIndex(midpoint), segmentLength, fullLength);
#elif CLASSIFY == CLASSIFY_PRE
  if (!validIndex(midpoint)) return vec4(0.0);
  return segmentFromPoint(classifiedAt(midpoint), segmentLength);
#else
  vec3 backPoint = indexAt(ray, tb);
  float back = sampleIndex(backPoint);
  bool backValid = validIndex(backPoint);
  vec4 segment;
  // if/else, not ?: -- llvmpipe evaluates both arms of a ?: for every segment.
  if (fullLength) {
    segment = preintegratedSegment(gFrontValue, back);
    if (!gFrontValid || !backValid) segment = vec4(0.0);
  } else {
    segment = segmentFromPoint(transferFunction(sampleIndex(midpoint)), segmentLength);
    if (!validIndex(midpoint)) segment = vec4(0.0);
  }
  gFrontValue = back;
  gFrontValid = backValid;
  return segment;
#endif
}
