// Everything a render needs (SPEC §6). A setting flows one way: struct defaults, then
// the scene JSON, then command-line flags (app), then the renderer. Scene::parse is the
// only place the JSON is read and validated.
#pragma once

#include <optional>
#include <string>

#include "core/camera.hpp"
#include "core/preintegration.hpp"
#include "core/transfer_function.hpp"

namespace volray {

enum class Classification { post, pre, preintegrated };
enum class Interpolation { nearest, linear, cubic };
enum class Blend { composite, mip, minip, average, isosurface };
enum class ShadingModel { none, blinnPhong, cookTorrance };
// Where the shading gradient comes from: central differences of the reconstructed field
// at the sample, or a texture of per-voxel gradients (central or Sobel 3x3x3), interpolated.
enum class GradientSource { central, precomputed, sobel };
// How the volume is stored on the GPU. `automatic`: R32F on llvmpipe (software samples
// it ~1.5x faster than R16), R16 on a hardware GPU (half the memory and bandwidth).
enum class TextureFormat { automatic, r16, r32f };

const char* toString(Classification c);
const char* toString(Interpolation i);
const char* toString(Blend b);
const char* toString(ShadingModel m);
const char* toString(GradientSource g);
const char* toString(TextureFormat f);

struct Shading {
  ShadingModel model = ShadingModel::none;
  // vtkVolumeProperty's defaults (SPEC §3).
  double ambient = 0.1, diffuse = 0.7, specular = 0.2, shininess = 10;
  double roughness = 0.4, fresnelF0 = 0.04;  // Cook-Torrance (GGX); F0 of a dielectric
  // Unit vector toward a directional light fixed in the scene; none: the headlight.
  std::optional<glm::dvec3> lightDirection;
  glm::dvec3 lightColour{1.0};
};

struct RenderSettings {
  int width = 512, height = 512;
  std::optional<double> step;  // mm; default: half the smallest spacing
  Classification classification = Classification::post;
  Interpolation interpolation = Interpolation::linear;
  Blend blend = Blend::composite;
  std::optional<double> iso;  // data units, for Blend::isosurface
  double termination = 1e-3;  // stop when transmittance < this; 0 turns it off
  glm::dvec3 background{0.0};
  Shading shading;
  GradientSource gradient = GradientSource::central;
  // Surface enhancement: opacity scaled by a ramp of |grad f| from low (x0) to high (x1).
  std::optional<glm::dvec2> gradientOpacity;
  bool jitter = false;
  TextureFormat textureFormat = TextureFormat::automatic;
  int tfTableSize = 4096;  // texels of the transfer-function lookup table
  // Pre-integration: nodes per axis of the (s_f, s_b) table (256, 512, 1024, ...).
  int preintegrationTableSize = 256;
  PreintegrationMethod preintegrationMethod = PreintegrationMethod::full;
};

// The camera as the scene gives it; resolved against the volume's box by `resolve`.
struct CameraSpec {
  std::optional<glm::dvec3> position, focalPoint, viewUp;
  std::optional<double> viewAngle, parallelScale;
  double azimuth = 0, elevation = 0;  // degrees, applied in that order

  Camera resolve(const Box& box) const;
};

struct Scene {
  std::string volume;  // path, relative paths resolved against the scene file's folder
  // Either a preset name / TF file path, or an inline TF; neither: the default preset.
  std::optional<std::string> transferFunctionName;
  std::optional<TransferFunction> transferFunction;
  bool transferFunctionNormalized = false;
  CameraSpec camera;
  RenderSettings render;

  // `source` names the file in errors; `baseDir` resolves a relative volume path.
  static Scene parse(const Json& json, const std::string& source, const std::string& baseDir);
  static Scene load(const std::string& path);
  Json toJson() const;

  // The transfer function for a volume with this value range.
  TransferFunction resolveTransferFunction(double minValue, double maxValue) const;
};

// Half the smallest spacing, or the settings' step.
double resolveStep(const RenderSettings& settings, const Volume& volume);

}  // namespace volray
