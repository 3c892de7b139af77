#version 450 core
// The ray caster's only main(): cast the pixel's ray, walk it through the volume box in
// segments of the step length, classify and composite each segment (SPEC §2).
// Features arrive as defines (render/shader_variant.cpp); the stepping is kept apart from
// what happens at each sample.
#include "lib/constants.glsl"
#include "lib/ray.glsl"
#include "lib/jitter.glsl"
#include "lib/sample.glsl"
#include "lib/classify.glsl"
#include "lib/composite.glsl"

uniform float uStep;  // segment length d, mm

layout(location = 0) out vec4 fragColor;

void main() {
  Ray ray = cameraRay(gl_FragCoord.xy);
  vec2 span = boxSpan(ray);  // [t0, t1], mm along the ray, clipped to t >= 0
  Accumulator acc = beginComposite();
  // The cuts sit at t0 + firstCut + k d; without jitter firstCut = d (SPEC §2, Sampling).
  float firstCut = uStep * firstCutFraction(gl_FragCoord.xy);
  for (int k = 0; span.x < span.y; ++k) {
    float ta = (k == 0) ? span.x : span.x + firstCut + float(k - 1) * uStep;
    if (ta >= span.y) break;
    float tb = min(span.x + firstCut + float(k) * uStep, span.y);
    if (tb <= ta) continue;
    float value = sampleVolume(ray.origin + 0.5 * (ta + tb) * ray.direction);
    composite(acc, classify(value, tb - ta));
    if (terminated(acc)) break;
  }
  fragColor = endComposite(acc);
}
