// The 1D transfer function as a lookup table, and the opacity correction (CONTRACT §2).
layout(binding = TEXTURE_UNIT_TRANSFER_TABLE) uniform sampler1D uTransferTable;  // rgb = c, a = opacity
uniform float uTableLo;            // data value at the first texel's centre
uniform float uTableHi;            // data value at the last texel's centre
uniform float uTableSize;          // texels
uniform float uUnitDistance;       // u, mm

vec4 transferFunction(float value) {
  // Texel k's centre, (k + 0.5) / n, holds the TF at lo + k (hi - lo) / (n - 1).
  float x = clamp((value - uTableLo) / (uTableHi - uTableLo), 0.0, 1.0);
  return texture(uTransferTable, (x * (uTableSize - 1.0) + 0.5) / uTableSize);
}

// alpha = 1 - (1 - a)^(l / u); a = 1 stays opaque.
float correctedOpacity(float a, float segmentLength) {
  if (a >= 1.0) return 1.0;
  return 1.0 - exp2(segmentLength / uUnitDistance * log2(1.0 - a));
}

// Colour and opacity (c, a) -> premultiplied (C, alpha) of a segment of length l.
vec4 segmentFromPoint(vec4 colorOpacity, float segmentLength) {
  float alpha = correctedOpacity(colorOpacity.a, segmentLength);
  return vec4(colorOpacity.rgb * alpha, alpha);
}
