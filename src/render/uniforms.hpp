// The shaders' uniform blocks, one per concern (render/bindings.hpp: UniformBlock), each
// mirrored here member for member in std140 layout (alignas gives each member the offset
// std140 gives it: vec3 and vec4 on 16 bytes, vec2 on 8, mat3 as three vec4 columns) and
// filled by one function from the frame and the volume's GPU state. A shader file declares
// the same struct, takes the block once per pixel into a register copy in one line
// (shaders/lib/latch.glsl) and reads only the copy. tests/render/uniform_blocks_test.cpp
// checks every member's offset against the GL's.
//
// A new uniform: a member here and in the GLSL struct, and its value in the fill function.
#pragma once

#include <array>
#include <glm/glm.hpp>

#include "core/frame.hpp"
#include "core/lighting.hpp"
#include "gl/objects.hpp"
#include "render/bindings.hpp"
#include "render/gpu_plan.hpp"
#include "render/volume_gpu.hpp"

namespace volray {

// The camera and the image it makes (lib/image.glsl; CONTRACT §5).
struct alignas(16) CameraUniforms {
  alignas(16) glm::vec3 eye;  // world mm
  float tanHalfAngle;         // tan(view angle / 2), perspective
  alignas(16) glm::vec3 forward;
  float parallelScale;  // half the view height, orthographic
  alignas(16) glm::vec3 right;
  alignas(16) glm::vec3 up;
  alignas(16) glm::vec3 background;  // linear RGB
  alignas(8) glm::vec2 imageSize;    // W, H in pixels
};

// The volume's frame, value map and gradient map (lib/volume.glsl; CONTRACT §1, §3).
struct alignas(16) VolumeUniforms {
  alignas(16) glm::mat4 indexFromWorld;
  alignas(16) glm::mat3x4 worldFromIndexGradient;  // R diag(1 / spacing), std140 columns
  alignas(16) glm::vec3 dims;
  float valueScale;  // value = texel * valueScale + valueOffset
  float valueOffset;
  float gradientVolumeScale;  // the gradient texture holds grad f / this
  float gradientThreshold;    // |grad f| at or below it has no direction
};

// The TF table's axis and pre-integration's (lib/transfer_function.glsl; CONTRACT §2).
struct alignas(16) TransferUniforms {
  float tableLo, tableHi, tableSize;  // data values at the first and last texel centres
  float unitDistance;                 // u, mm
  float preintegrationLo, preintegrationHi, preintegrationSize;
  int tinted;  // absorption-only: the TF's colour is not grey (CONTRACT §10)
};

// The walk's step and the blend modes' settings (lib/blend.glsl; CONTRACT §2, §4).
struct alignas(16) BlendUniforms {
  float step;       // segment length d, mm
  int maxSegments;  // bound of the loop: the box diagonal / d, and 2 more
  float termination;
  float isoValue;
  float gradientOpacityLow, gradientOpacityHigh;  // |grad f| ramp: opacity x 0 .. 1
};

// What of a ray is rendered (lib/crop.glsl; CONTRACT §1).
struct alignas(16) CropUniforms {
  alignas(16) glm::vec3 cropLo;
  alignas(16) glm::vec3 cropHi;
  alignas(16) glm::vec3 clipOrigin;
  alignas(16) glm::vec3 clipNormal;  // kept where normal . (x - origin) >= 0
};

// The shading model (lib/shade.glsl; CONTRACT §3).
struct alignas(16) ShadingUniforms {
  float ambient, diffuse, specular, shininess;
  float roughness, fresnelF0;
  alignas(16) glm::vec3 lightDirection;  // unit, toward the light
  alignas(16) glm::vec3 lightColor;
};

// Empty-space skipping's brick grid, and MIP / MinIP's start (lib/skip.glsl).
struct alignas(16) SkipUniforms {
  alignas(16) glm::vec3 brickSize;  // voxels per brick edge
  alignas(16) glm::vec3 brickCount;
  float extremumStart;  // the TF's flat end (MIP: low, MinIP: high)
  float skipMargin;     // what the texture's quantisation may add to a brick's range
};

// Single scattering (lib/lights.glsl; CONTRACT §10).
struct alignas(16) ScatteringUniforms {
  // xyz: the unit direction toward a directional light (w = 0), or a point light's position
  // (w = 1); radiance: colour x intensity.
  alignas(16) glm::vec4 lightPlacement[kMaxLights];
  alignas(16) glm::vec4 lightRadiance[kMaxLights];
  alignas(16) glm::vec3 lightVolumeSize;  // texels per axis
  float lightMinDistance2;                // a point light's r^2 is taken as at least this
  float albedo, surfaceWeight;
  float phaseG, phaseG2, phaseWeight;
  float shadowStep;  // mm
  int maxShadowSegments;
  float shadowTermination;
};

// One volume after the first (lib/layers.glsl; CONTRACT §12).
struct alignas(16) LayerUniforms {
  alignas(16) glm::mat4 indexFromWorld;
  alignas(16) glm::mat3x4 worldFromIndexGradient;  // R diag(1 / spacing), std140 columns
  alignas(16) glm::vec3 dims;
  float valueScale;  // value = texel * valueScale + valueOffset
  float valueOffset;
  float tableLo, tableHi, tableSize;  // an intensity volume's table axis
  float gradientThreshold;            // |grad| at or below it has no direction
};
struct alignas(16) LayersUniforms {
  LayerUniforms layers[kMaxLayers];
};

CameraUniforms cameraUniforms(const Frame& frame);
VolumeUniforms volumeUniforms(const VolumeGeometry& g);
TransferUniforms transferUniforms(const Frame& frame, const VolumeGpu& volume);
BlendUniforms blendUniforms(const Frame& frame, const VolumeGeometry& g);
CropUniforms cropUniforms(const Frame& frame);
// The headlight, or single scattering's first light (its direction from the box's centre).
ShadingUniforms shadingUniforms(const Frame& frame, const VolumeGeometry& g);
SkipUniforms skipUniforms(const Frame& frame, const GpuPlan& plan, const VolumeGpu& volume);
ScatteringUniforms scatteringUniforms(const Frame& frame, const VolumeGpu& volume,
                                      double shadowStepMm);
LayersUniforms layersUniforms(const Frame& frame, const std::array<LayerGpu, kMaxLayers>& layers);

// One buffer per block, bound to its binding point once set.
class UniformBuffers {
 public:
  template <class Block>
  void set(UniformBlock binding, const Block& block) {
    gl::Buffer& b = buffers_[binding];
    if (!b) {
      b = gl::createBuffer();
      glNamedBufferStorage(b.id(), sizeof(Block), nullptr, GL_DYNAMIC_STORAGE_BIT);
    }
    glNamedBufferSubData(b.id(), 0, sizeof(Block), &block);
    glBindBufferBase(GL_UNIFORM_BUFFER, GLuint(binding), b.id());
  }

 private:
  gl::Buffer buffers_[kUniformBlockCount];
};

}  // namespace volray
