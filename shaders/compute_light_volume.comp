#version 450 core
// The light volume of single scattering (CONTRACT §10): per texel of a grid coarser than
// the volume's (render.scattering.light_volume_scale), the transmittance to each light
// along a shadow ray (lib/shadow.glsl), channel l for light l. Texel k's centre sits at
// voxel index k (dims - 1) / (size - 1), so the grid spans the box.
#include "lib/constants.glsl"
#include "lib/volume.glsl"
#include "lib/skip.glsl"
#include "lib/lights.glsl"
#include "lib/shadow.glsl"

layout(local_size_x = 4, local_size_y = 4, local_size_z = 4) in;
layout(rgba16f, binding = 0) uniform writeonly image3D uLightVolumeImage;
uniform vec3 uLightVolumeTexels;  // texels per axis
uniform mat4 uWorldFromIndex;

void main() {
  ivec3 texel = ivec3(gl_GlobalInvocationID);
  if (any(greaterThanEqual(texel, ivec3(uLightVolumeTexels)))) return;
  vec3 index = vec3(texel) * (gVolume.dims - 1.0) / max(uLightVolumeTexels - 1.0, vec3(1.0));
  vec3 x = (uWorldFromIndex * vec4(index, 1.0)).xyz;
  vec4 transmittance = vec4(1.0);
  for (int l = 0; l < LIGHTS; ++l) transmittance[l] = shadowRayTransmittance(x, lightPath(l, x));
  imageStore(uLightVolumeImage, texel, transmittance);
}
