#version 450 core
// Benchmarks only (render/sample_cost.cpp): the ceiling of the ray caster's per-sample cost.
// Each pixel takes as many trilinear samples of the volume texture as the ray caster's walk
// blended segments for it (uSampleCounts, from a COUNT_SAMPLES pass), one per step along
// the same ray from the same entry, and nothing else: no transfer function, no blending,
// no skipping, no branches inside the loop. What the ray caster spends above this is its
// own per-sample work.
#define LATCH_BY_FRAG_COORD
#include "lib/constants.glsl"
#include "lib/blend.glsl"
#include "lib/image.glsl"
#include "lib/volume.glsl"
#include "lib/ray.glsl"
#include "lib/crop.glsl"

layout(binding = TEXTURE_UNIT_SAMPLE_COUNTS) uniform sampler2D uSampleCounts;

layout(location = 0) out vec4 fragColor;

void main() {
  Ray ray = cameraRay(gl_FragCoord.xy);
  vec2 span = visibleSpan(ray);
  int n = int(texelFetch(uSampleCounts, ivec2(gl_FragCoord.xy), 0).r);
  // Texture coordinates of the first midpoint and their change per step.
  vec3 first = (indexAt(ray, span.x + 0.5 * gBlend.step) + 0.5) / gVolume.dims;
  vec3 delta = ray.indexDirection * gBlend.step / gVolume.dims;
  float sum = 0.0;
  for (int k = 0; k < n; ++k) sum += texture(uVolume, first + float(k) * delta).r;
  fragColor = vec4(sum, 0.0, 0.0, 1.0);  // written, so the samples cannot be optimised away
}
