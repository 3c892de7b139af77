// Post-interpolative classification (SPEC §2): look the sample's value up in the transfer
// function and correct its opacity for the segment length l:
//   alpha = 1 - (1 - a)^(l / u),  C = c * alpha   (premultiplied)
uniform sampler1D uTransferTable;  // rgb = colour, a = opacity per unit distance
uniform float uTableLo;            // data value at the first texel's centre
uniform float uTableHi;            // data value at the last texel's centre
uniform float uTableSize;          // texels
uniform float uUnitDistance;       // u, mm

vec4 transferFunction(float value) {
  // Texel k's centre, (k + 0.5) / n, holds the TF at lo + k (hi - lo) / (n - 1).
  float x = clamp((value - uTableLo) / (uTableHi - uTableLo), 0.0, 1.0);
  return texture(uTransferTable, (x * (uTableSize - 1.0) + 0.5) / uTableSize);
}

float correctedOpacity(float a, float segmentLength) {
  if (a >= 1.0) return 1.0;
  return 1.0 - exp2(segmentLength / uUnitDistance * log2(1.0 - a));
}

vec4 classify(float value, float segmentLength) {
  vec4 tf = transferFunction(value);
  float alpha = correctedOpacity(tf.a, segmentLength);
  return vec4(tf.rgb * alpha, alpha);
}
