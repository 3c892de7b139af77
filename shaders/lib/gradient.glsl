// The gradient of f in world units (CONTRACT §3). NEEDS_GRADIENT and GRADIENT_VOLUME are set by
// render/shader_variant.cpp from the resolved frame; GRADIENT_VOLUME = 1 reads a texture
// filled by compute_gradients.comp (precomputed and sobel differ only in how it was filled,
// so they share one variant). The three sources:
//   central:     central differences of the reconstructed field, one voxel per axis
//                (6 extra samples; at the faces the offset sample clamps to the face and the
//                difference is still divided by 2 spacings);
//   precomputed: central differences at the voxels (compute_gradients.comp), interpolated;
//                for a trilinear field these equal `central` (core/frame.cpp), so such a
//                frame's central differences read the texture too, which then holds f as
//                well: a post-interpolative composite takes both in one fetch
//                (FIELD_WITH_GRADIENT, fieldWithGradientAt);
//   sobel:       the 3x3x3 Sobel-smoothed gradient at the voxels, interpolated.
#include "lib/latch.glsl"
#include "lib/sample.glsl"

#if NEEDS_GRADIENT
#if GRADIENT_VOLUME
layout(binding = TEXTURE_UNIT_GRADIENT_VOLUME) uniform sampler3D uGradientVolume;  // world ∇f / scale per voxel

// (world grad f, f) at a voxel index point: one fetch of the texture (CONTRACT §3); w is f
// where the texture holds it (FIELD_WITH_GRADIENT), else 0.
vec4 fieldWithGradientAt(vec3 index) {
  vec4 texel = texture(uGradientVolume, (index + 0.5) * gInverseDims);
  return vec4(gVolume.gradientVolumeScale * texel.xyz, texel.w);
}
#endif

vec3 gradientAtIndex(vec3 index) {
#if !GRADIENT_VOLUME
#if MASKED
  // No normal where an offset sample is not valid (CONTRACT §11).
  for (int a = 0; a < 3; ++a) {
    vec3 e = vec3(0.0);
    e[a] = 1.0;
    if (!validIndex(index + e) || !validIndex(index - e)) return vec3(0.0);
  }
#endif
  vec3 differences = vec3(sampleIndex(index + vec3(1, 0, 0)) - sampleIndex(index - vec3(1, 0, 0)),
                          sampleIndex(index + vec3(0, 1, 0)) - sampleIndex(index - vec3(0, 1, 0)),
                          sampleIndex(index + vec3(0, 0, 1)) - sampleIndex(index - vec3(0, 0, 1)));
  return gVolume.worldFromIndexGradient * (0.5 * differences);
#else
  return fieldWithGradientAt(index).xyz;
#endif
}

vec3 gradientAt(vec3 world) { return gradientAtIndex(indexOf(world)); }
#endif
