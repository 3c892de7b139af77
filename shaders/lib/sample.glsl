// Reconstruction of the field f(x) in data units (SPEC §1): the texture holds texels
// that map back to data units by value = texel * uValueScale + uValueOffset (R32F: scale 1,
// offset 0; R16: the affine map of the 16-bit normalised values). Clamp-to-edge at the faces.
uniform sampler3D uVolume;
uniform float uValueScale;
uniform float uValueOffset;

float sampleVolume(vec3 world) {
  vec3 index = (uIndexFromWorld * vec4(world, 1.0)).xyz;
#if INTERP == INTERP_NEAREST
  ivec3 voxel = clamp(ivec3(floor(index + 0.5)), ivec3(0), ivec3(uDims) - 1);
  float texel = texelFetch(uVolume, voxel, 0).r;
#else
  // Voxel i's centre is at texture coordinate (i + 0.5) / dims: trilinear between centres.
  float texel = texture(uVolume, (index + 0.5) / uDims).r;
#endif
  return texel * uValueScale + uValueOffset;
}
