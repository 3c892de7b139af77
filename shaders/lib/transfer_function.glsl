// The 1D transfer function as a lookup table, and the opacity correction (CONTRACT §2).
#include "lib/latch.glsl"
layout(binding = TEXTURE_UNIT_TRANSFER_TABLE) uniform sampler1D uTransferTable;  // rgb = c, a = opacity
// The segment table: the same texels with the opacity corrected for a segment of the step's
// length d, (c, 1 - (1 - a)^(d / u)) (render/raycaster.cpp, per TF and step), so that a
// segment of length d costs one lookup and no log2 / exp2. Filtering it differs from
// correcting the filtered a at second order in the texel spacing (CONTRACT §2).
layout(binding = TEXTURE_UNIT_SEGMENT_TABLE) uniform sampler1D uSegmentTable;
uniform float uTableLo;            // data value at the first texel's centre
float gTableLo;
uniform float uTableHi;            // data value at the last texel's centre
float gTableHi;
float gInverseTableRange;  // 1 / (hi - lo)
uniform float uTableSize;          // texels
float gTableSize;
float gTableScale, gTableOffset;  // (n - 1) / n and 0.5 / n
uniform float uUnitDistance;       // u, mm
float gUnitDistance;

// Texel k's centre, (k + 0.5) / n, holds the TF at lo + k (hi - lo) / (n - 1).
float tableCoordinate(float value) {
  float x = clamp((value - gTableLo) * gInverseTableRange, 0.0, 1.0);
  return x * gTableScale + gTableOffset;
}

vec4 transferFunction(float value) { return texture(uTransferTable, tableCoordinate(value)); }

// Premultiplied (C, alpha) of a segment of length d whose classified value is `value`.
vec4 fullSegment(float value) {
  vec4 c = texture(uSegmentTable, tableCoordinate(value));
  return vec4(c.rgb * c.a, c.a);
}

// alpha = 1 - (1 - a)^(l / u); a = 1 stays opaque.
float correctedOpacity(float a, float segmentLength) {
  if (a >= 1.0) return 1.0;
  return 1.0 - exp2(segmentLength / gUnitDistance * log2(1.0 - a));
}

// Colour and opacity (c, a) -> premultiplied (C, alpha) of a segment of length l.
vec4 segmentFromPoint(vec4 colorOpacity, float segmentLength) {
  float alpha = correctedOpacity(colorOpacity.a, segmentLength);
  return vec4(colorOpacity.rgb * alpha, alpha);
}

// The uniforms above, latched into their copies (lib/latch.glsl).
void latchTransferFunction() {
  gTableLo = latched(uTableLo);
  gTableHi = latched(uTableHi);
  gInverseTableRange = 1.0 / (gTableHi - gTableLo);
  gTableSize = latched(uTableSize);
  gTableScale = (gTableSize - 1.0) / gTableSize;
  gTableOffset = 0.5 / gTableSize;
  gUnitDistance = latched(uUnitDistance);
}
