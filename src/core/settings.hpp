// The render settings of a scene (docs/CONTRACT.md §6) and the names of their values.
// Each enum's {value, name} table below is the only list of its names: the scene's JSON,
// the command line (help and errors) and sweep keys all read it.
#pragma once

#include <glm/glm.hpp>
#include <optional>

#include "core/enum_names.hpp"
#include "core/lighting.hpp"
#include "core/preintegration.hpp"

namespace volray {

enum class Classification { post, pre, preintegrated };
inline constexpr EnumName<Classification> kClassificationNames[] = {
    {Classification::post, "post"},
    {Classification::pre, "pre"},
    {Classification::preintegrated, "preintegrated"}};
constexpr std::span<const EnumName<Classification>> enumNames(Classification) {
  return kClassificationNames;
}

enum class Interpolation { nearest, linear, cubic };
inline constexpr EnumName<Interpolation> kInterpolationNames[] = {
    {Interpolation::nearest, "nearest"},
    {Interpolation::linear, "linear"},
    {Interpolation::cubic, "cubic"}};
constexpr std::span<const EnumName<Interpolation>> enumNames(Interpolation) {
  return kInterpolationNames;
}

enum class Blend { composite, mip, minip, average, isosurface };
inline constexpr EnumName<Blend> kBlendNames[] = {{Blend::composite, "composite"},
                                                  {Blend::mip, "mip"},
                                                  {Blend::minip, "minip"},
                                                  {Blend::average, "average"},
                                                  {Blend::isosurface, "isosurface"}};
constexpr std::span<const EnumName<Blend>> enumNames(Blend) {
  return kBlendNames;
}
// MIP and MinIP: the pixel is the TF of one extremum of f along the ray (CONTRACT §4).
inline bool isExtremum(Blend b) {
  return b == Blend::mip || b == Blend::minip;
}

enum class ShadingModel { none, blinnPhong, cookTorrance };
inline constexpr EnumName<ShadingModel> kShadingModelNames[] = {
    {ShadingModel::none, "none"},
    {ShadingModel::blinnPhong, "blinn-phong"},
    {ShadingModel::cookTorrance, "cook-torrance"}};
constexpr std::span<const EnumName<ShadingModel>> enumNames(ShadingModel) {
  return kShadingModelNames;
}

// Where the shading gradient comes from: central differences of the reconstructed field
// at the sample, or a texture of per-voxel gradients (central or Sobel 3x3x3), interpolated.
enum class GradientSource { central, precomputed, sobel };
inline constexpr EnumName<GradientSource> kGradientSourceNames[] = {
    {GradientSource::central, "central"},
    {GradientSource::precomputed, "precomputed"},
    {GradientSource::sobel, "sobel"}};
constexpr std::span<const EnumName<GradientSource>> enumNames(GradientSource) {
  return kGradientSourceNames;
}

// How the volume is stored on the GPU. `automatic` (render/volume_upload.cpp,
// automaticFormat): R16 on a hardware GPU (half the memory and bandwidth); on llvmpipe R16
// where it is exact (integer data spanning fewer than 65536 steps: half the bytes, sampled
// faster too), else R32F.
enum class TextureFormat { automatic, r16, r32f };
inline constexpr EnumName<TextureFormat> kTextureFormatNames[] = {
    {TextureFormat::automatic, "auto"}, {TextureFormat::r16, "r16"}, {TextureFormat::r32f, "r32f"}};
constexpr std::span<const EnumName<TextureFormat>> enumNames(TextureFormat) {
  return kTextureFormatNames;
}

struct Shading {
  ShadingModel model = ShadingModel::none;
  // vtkVolumeProperty's defaults (docs/CONTRACT.md §3).
  double ambient = 0.1, diffuse = 0.7, specular = 0.2, shininess = 10;
  double roughness = 0.4, fresnelF0 = 0.04;  // Cook-Torrance (GGX); F0 of a dielectric
  // Unit vector toward a directional light fixed in the scene; none: the headlight.
  std::optional<glm::dvec3> lightDirection;
  glm::dvec3 lightColor{1.0};
  bool operator==(const Shading&) const = default;
};

// A step length as the scene gives it: millimetres, or voxels (of the smallest spacing),
// written "0.5v" in a scene file or on the command line. Resolved to mm by `resolve`.
struct StepLength {
  double value = 0;
  bool voxels = false;
  StepLength() = default;
  StepLength(double mm) : value(mm) {}  // NOLINT: a plain number is millimetres
  StepLength(double v, bool inVoxels) : value(v), voxels(inVoxels) {}
};

// Cropping (CONTRACT §1): only what lies inside the crop box (world mm, axis-aligned; VTK's
// cropping region planes xmin, xmax, ymin, ymax, zmin, zmax with its subvolume region) and
// on the side of the clip plane its normal points to (as VTK's clipping planes keep) is
// rendered.
struct CropBox {
  glm::dvec3 lo{0.0}, hi{0.0};
  bool operator==(const CropBox&) const = default;
};
struct ClipPlane {
  glm::dvec3 origin{0.0}, normal{0, 0, 1};  // normal: unit
  bool operator==(const ClipPlane&) const = default;
};

// What a viewer draws while the camera or the TF moves (CONTRACT §6, interaction): the
// image at `scale` of the view's width and height, adapted so that a frame is on screen
// about `targetMs` after the input (0: the scale stays), with the step `stepFactor` times
// the frame's; then the full frame once input has been idle `idleSeconds`. Inert for
// `volray render` unless --interaction asks for that frame.
struct InteractionSettings {
  double scale = 0.5;        // [1/8, 1]
  double stepFactor = 2;     // [1, 16]
  double targetMs = 45;      // [0, 10000]
  double idleSeconds = 0.2;  // [0, 60]
  bool operator==(const InteractionSettings&) const = default;
};

struct RenderSettings {
  int width = 512, height = 512;
  std::optional<StepLength> step;  // default: half the smallest spacing
  Classification classification = Classification::post;
  Interpolation interpolation = Interpolation::linear;
  Blend blend = Blend::composite;
  // What matter does to light along a composite ray (core/lighting.hpp, CONTRACT §10), and
  // single scattering's albedo, phase function, lights and shadows.
  OpticalModel model = OpticalModel::emissionAbsorption;
  Scattering scattering;
  std::optional<double> iso;  // data units, for Blend::isosurface
  double termination = 1e-3;  // stop when transmittance < this; 0 turns it off
  glm::dvec3 background{0.0};
  Shading shading;
  GradientSource gradient = GradientSource::central;
  // Surface enhancement: opacity scaled by a ramp of |grad f| from low (x0) to high (x1).
  std::optional<glm::dvec2> gradientOpacity;
  // --max-error: the RMSE (RGB in [0, 1]) against the exact integral that the step and
  // classification are chosen to meet (core/accuracy.hpp); none: the settings as given.
  std::optional<double> maxError;
  std::optional<CropBox> crop;
  std::optional<ClipPlane> clipPlane;
  bool jitter = false;
  // Empty-space skipping (shaders/lib/skip.glsl): exact, so on unless a measurement wants
  // it off.
  bool skipEmpty = true;
  TextureFormat textureFormat = TextureFormat::automatic;
  int tfTableSize = 4096;  // texels of the transfer-function lookup table
  // Pre-integration: nodes per axis of the (s_f, s_b) table (256, 512, 1024, ...).
  int preintegrationTableSize = 256;
  PreintegrationMethod preintegrationMethod = PreintegrationMethod::full;
  InteractionSettings interaction;
};

}  // namespace volray
