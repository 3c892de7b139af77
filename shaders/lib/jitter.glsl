// The jitter of the sampling cuts.
#include "lib/image.glsl"

// Where the first cut lies, as a fraction of the step (CONTRACT §2): 1 without jitter; with
// jitter a deterministic hash of the pixel in [0, 1) (PCG, Jarzynski & Olano 2020).
float firstCutFraction(vec2 fragCoord) {
#if JITTER
  // Pixel (i, j) with j down from the top row, as CONTRACT §5 numbers them.
  uvec2 p = uvec2(fragCoord.x, gCamera.imageSize.y - fragCoord.y);
  uint state = (p.x + p.y * 65536u) * 747796405u + 2891336453u;
  uint word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
  return float(((word >> 22u) ^ word) >> 8u) / 16777216.0;
#else
  return 1.0;
#endif
}
