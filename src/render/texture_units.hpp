// The texture units of the ray caster's samplers: the one list. The shaders bind each
// sampler with layout(binding = TEXTURE_UNIT_...), given to every program as defines.
#pragma once

#include "gl/shader_source.hpp"

namespace volray {

enum TextureUnit : int {
  kVolumeUnit = 0,               // uVolume: the field's texels
  kTransferTableUnit = 1,        // uTransferTable: the 1D TF table
  kClassifiedVolumeUnit = 2,     // uClassifiedVolume: (c, a) per voxel
  kPreintegrationTableUnit = 3,  // uPreintegrationTable
  kGradientVolumeUnit = 4,       // uGradientVolume: world gradient per voxel
  kBricksUnit = 5,               // uBricks: empty-space skipping's brick grid
  kLightVolumeUnit = 6,          // uLightVolume: single scattering's light transmittance
  kValidityUnit = 7,             // uValidity: 1 where a voxel is finite (masked volumes)
  kSampleCountsUnit = 8,         // uSampleCounts: benchmarks' samples per pixel
  kSegmentTableUnit = 9,         // uSegmentTable: the TF corrected for a segment of length d
};

inline Defines textureUnitDefines() {
  return {{"TEXTURE_UNIT_VOLUME", std::to_string(kVolumeUnit)},
          {"TEXTURE_UNIT_TRANSFER_TABLE", std::to_string(kTransferTableUnit)},
          {"TEXTURE_UNIT_CLASSIFIED_VOLUME", std::to_string(kClassifiedVolumeUnit)},
          {"TEXTURE_UNIT_PREINTEGRATION_TABLE", std::to_string(kPreintegrationTableUnit)},
          {"TEXTURE_UNIT_GRADIENT_VOLUME", std::to_string(kGradientVolumeUnit)},
          {"TEXTURE_UNIT_BRICKS", std::to_string(kBricksUnit)},
          {"TEXTURE_UNIT_LIGHT_VOLUME", std::to_string(kLightVolumeUnit)},
          {"TEXTURE_UNIT_VALIDITY", std::to_string(kValidityUnit)},
          {"TEXTURE_UNIT_SAMPLE_COUNTS", std::to_string(kSampleCountsUnit)},
          {"TEXTURE_UNIT_SEGMENT_TABLE", std::to_string(kSegmentTableUnit)}};
}

}  // namespace volray
