// The 1D transfer function as a lookup table, and the opacity correction (CONTRACT §2).
#include "lib/latch.glsl"
layout(binding = TEXTURE_UNIT_TRANSFER_TABLE) uniform sampler1D uTransferTable;  // rgb = c, a = opacity
// The segment table: the same texels with the opacity corrected for a segment of the step's
// length d, (c, 1 - (1 - a)^(d / u)) (render/derived_textures.cpp, per TF and step), so that a
// segment of length d costs one lookup and no log2 / exp2. Filtering it differs from
// correcting the filtered a at second order in the texel spacing (CONTRACT §2).
layout(binding = TEXTURE_UNIT_SEGMENT_TABLE) uniform sampler1D uSegmentTable;

struct TransferUniforms {    // render/uniforms.hpp
  float tableLo;             // data value at the first texel's centre
  float tableHi;             // data value at the last texel's centre
  float tableSize;           // texels
  float unitDistance;        // u, mm
  float preintegrationLo;    // the pre-integration table's first node (lib/classify.glsl)
  float preintegrationHi;    // its last node
  float preintegrationSize;  // nodes per axis
  int tinted;                // absorption-only: the TF's colour is not grey
};
layout(std140, binding = UNIFORM_BLOCK_TRANSFER) uniform TransferBlock { TransferUniforms uTransfer; };
TransferUniforms latched(TransferUniforms u) {
  return LATCH_KEEPS ? u : TransferUniforms(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0);
}
TransferUniforms gTransfer = latched(uTransfer);

// The axis of a lookup table whose n texels hold the data values lo .. hi at their centres
// (texel k's centre, (k + 0.5) / n, holds lo + k (hi - lo) / (n - 1)), as the multiplies
// that map a value to its texture coordinate (made once per pixel: lib/latch.glsl).
struct TableAxis {
  float lo;
  float inverseRange;  // 1 / (hi - lo)
  float scale;         // (n - 1) / n
  float offset;        // 0.5 / n
};
TableAxis tableAxis(float lo, float hi, float n) {
  return TableAxis(lo, 1.0 / (hi - lo), (n - 1.0) / n, 0.5 / n);
}
float tableCoordinate(TableAxis a, float value) {
  return clamp((value - a.lo) * a.inverseRange, 0.0, 1.0) * a.scale + a.offset;
}
vec2 tableCoordinate(TableAxis a, vec2 values) {
  return clamp((values - a.lo) * a.inverseRange, 0.0, 1.0) * a.scale + a.offset;
}

// The TF table's and the segment table's.
TableAxis gTableAxis = tableAxis(gTransfer.tableLo, gTransfer.tableHi, gTransfer.tableSize);
float tableCoordinate(float value) { return tableCoordinate(gTableAxis, value); }

vec4 transferFunction(float value) { return texture(uTransferTable, tableCoordinate(value)); }

// Premultiplied (C, alpha) of a segment of length d whose classified value is `value`.
vec4 fullSegment(float value) {
  vec4 c = texture(uSegmentTable, tableCoordinate(value));
  return vec4(c.rgb * c.a, c.a);
}

// alpha = 1 - (1 - a)^(l / u); a = 1 stays opaque.
float correctedOpacity(float a, float segmentLength) {
  if (a >= 1.0) return 1.0;
  return 1.0 - exp2(segmentLength / gTransfer.unitDistance * log2(1.0 - a));
}

// Colour and opacity (c, a) -> premultiplied (C, alpha) of a segment of length l.
vec4 segmentFromPoint(vec4 colorOpacity, float segmentLength) {
  float alpha = correctedOpacity(colorOpacity.a, segmentLength);
  return vec4(colorOpacity.rgb * alpha, alpha);
}
