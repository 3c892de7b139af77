// The binding points of the ray caster's samplers and uniform blocks: the one list. The
// shaders bind each with layout(binding = TEXTURE_UNIT_... / UNIFORM_BLOCK_...), given to
// every program as defines.
#pragma once

#include <string>

#include "core/lighting.hpp"
#include "core/scene.hpp"
#include "gl/shader_source.hpp"

namespace volray {

enum TextureUnit : int {
  kVolumeUnit = 0,                     // uVolume: the field's texels
  kTransferTableUnit = 1,              // uTransferTable: the 1D TF table
  kClassifiedVolumeUnit = 2,           // uClassifiedVolume: (c, a) per voxel
  kPreintegrationTableUnit = 3,        // uPreintegrationTable
  kGradientVolumeUnit = 4,             // uGradientVolume: world gradient per voxel
  kBricksUnit = 5,                     // uBricks: empty-space skipping's brick grid
  kLightVolumeUnit = 6,                // uLightVolume: single scattering's light transmittance
  kValidityUnit = 7,                   // uValidity: 1 where a voxel is finite (masked volumes)
  kSampleCountsUnit = 8,               // uSampleCounts: benchmarks' samples per pixel
  kSegmentTableUnit = 9,               // uSegmentTable: the TF corrected for a segment of length d
  kLayerVolumeUnits = 10,              // uLayerVolume[MAX_LAYERS]: the volumes after the first
  kLayerTableUnits = 10 + kMaxLayers,  // uLayerTable[MAX_LAYERS]: their tables
  kLayerLabelUnits = 10 + 2 * kMaxLayers,  // uLayerLabels[MAX_LAYERS]: label maps' stencils
};

// The uniform blocks by concern (render/uniforms.hpp mirrors each; the shader file that
// declares it is named beside it).
enum UniformBlock : int {
  kCameraBlock = 0,      // lib/image.glsl: the camera and the image it makes
  kVolumeBlock = 1,      // lib/volume.glsl: the volume's frame, value map and gradient map
  kTransferBlock = 2,    // lib/transfer_function.glsl: the TF table's axis, pre-integration's
  kBlendBlock = 3,       // lib/blend.glsl: the walk's step and the blend's settings
  kCropBlock = 4,        // lib/crop.glsl: the crop box and the clip plane
  kShadingBlock = 5,     // lib/shade.glsl: the shading model's coefficients and light
  kSkipBlock = 6,        // lib/skip.glsl: the brick grid and MIP / MinIP's start
  kScatteringBlock = 7,  // lib/lights.glsl: single scattering's lights, phase and shadows
  kLayersBlock = 8,      // lib/layers.glsl: the frames and tables of the volumes after the first
  kUniformBlockCount = 9
};

inline Defines bindingDefines() {
  return {{"TEXTURE_UNIT_VOLUME", std::to_string(kVolumeUnit)},
          {"TEXTURE_UNIT_TRANSFER_TABLE", std::to_string(kTransferTableUnit)},
          {"TEXTURE_UNIT_CLASSIFIED_VOLUME", std::to_string(kClassifiedVolumeUnit)},
          {"TEXTURE_UNIT_PREINTEGRATION_TABLE", std::to_string(kPreintegrationTableUnit)},
          {"TEXTURE_UNIT_GRADIENT_VOLUME", std::to_string(kGradientVolumeUnit)},
          {"TEXTURE_UNIT_BRICKS", std::to_string(kBricksUnit)},
          {"TEXTURE_UNIT_LIGHT_VOLUME", std::to_string(kLightVolumeUnit)},
          {"TEXTURE_UNIT_VALIDITY", std::to_string(kValidityUnit)},
          {"TEXTURE_UNIT_SAMPLE_COUNTS", std::to_string(kSampleCountsUnit)},
          {"TEXTURE_UNIT_SEGMENT_TABLE", std::to_string(kSegmentTableUnit)},
          {"TEXTURE_UNIT_LAYER_VOLUMES", std::to_string(kLayerVolumeUnits)},
          {"TEXTURE_UNIT_LAYER_TABLES", std::to_string(kLayerTableUnits)},
          {"TEXTURE_UNIT_LAYER_LABELS", std::to_string(kLayerLabelUnits)},
          {"UNIFORM_BLOCK_CAMERA", std::to_string(kCameraBlock)},
          {"UNIFORM_BLOCK_VOLUME", std::to_string(kVolumeBlock)},
          {"UNIFORM_BLOCK_TRANSFER", std::to_string(kTransferBlock)},
          {"UNIFORM_BLOCK_BLEND", std::to_string(kBlendBlock)},
          {"UNIFORM_BLOCK_CROP", std::to_string(kCropBlock)},
          {"UNIFORM_BLOCK_SHADING", std::to_string(kShadingBlock)},
          {"UNIFORM_BLOCK_SKIP", std::to_string(kSkipBlock)},
          {"UNIFORM_BLOCK_SCATTERING", std::to_string(kScatteringBlock)},
          {"UNIFORM_BLOCK_LAYERS", std::to_string(kLayersBlock)},
          {"MAX_LAYERS", std::to_string(kMaxLayers)},   // the layers block's array
          {"MAX_LIGHTS", std::to_string(kMaxLights)}};  // the scattering block's arrays
}

}  // namespace volray
