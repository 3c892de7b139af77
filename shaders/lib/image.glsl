// The camera and the image it makes (CONTRACT §5): where each pixel's ray starts, its size
// in pixels, and the background behind the volume. Read once per pixel.
#include "lib/latch.glsl"

struct CameraUniforms {  // render/uniforms.hpp
  vec3 eye;             // camera position, world mm
  float tanHalfAngle;   // tan(view angle / 2), perspective
  vec3 forward;         // unit view direction
  float parallelScale;  // half the view height, orthographic
  vec3 right;           // unit, image +x
  vec3 up;              // unit, image +y (up)
  vec3 background;      // linear RGB
  vec2 imageSize;       // W, H in pixels
};
layout(std140, binding = UNIFORM_BLOCK_CAMERA) uniform CameraBlock { CameraUniforms uCamera; };
CameraUniforms latched(CameraUniforms u) {
  return LATCH_KEEPS ? u : CameraUniforms(vec3(0.0), 0.0, vec3(0.0), 0.0, vec3(0.0), vec3(0.0), vec3(0.0), vec2(0.0));
}
CameraUniforms gCamera = latched(uCamera);
