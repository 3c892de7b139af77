// The colour spaces a ParaView preset interpolates its colour function in ("ColorSpace"):
// RGB, HSV (the shorter way round the hue circle, vtkColorTransferFunction's HSVWrap),
// Lab / CIELAB (CIE L*a*b* through XYZ with the sRGB curve and the D65 white, as
// vtkMath::RGBToLab), Diverging (Moreland's Msh interpolation, "Diverging Color Maps for
// Scientific Visualization", 2009: through white where two saturated colours of distant
// hues meet) and Step (each node's colour held up to the next). volray's TF is piecewise
// linear in RGB (CONTRACT §2), so a preset in another space is baked into RGB nodes: every
// span between two of its nodes sampled at `kBakedPerSpan` points, the exact colour at each
// and linear between them, which is what every renderer and the CPU reference then use.
#pragma once

#include <glm/glm.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/transfer_function.hpp"

namespace volray {

enum class ColorSpace { rgb, hsv, lab, diverging, step };
// ParaView's names ("RGB", "HSV", "Lab", "CIELAB", "Diverging", "Step"; any case).
std::optional<ColorSpace> colorSpaceFromName(const std::string& name);
const char* colorSpaceName(ColorSpace space);  // as ParaView writes it

glm::dvec3 rgbToLab(const glm::dvec3& rgb);
glm::dvec3 labToRgb(const glm::dvec3& lab);
glm::dvec3 rgbToHsv(const glm::dvec3& rgb);
glm::dvec3 hsvToRgb(const glm::dvec3& hsv);

// The colour a fraction t in [0, 1] of the way from a to b in `space` (step: a).
glm::dvec3 interpolateColor(ColorSpace space, const glm::dvec3& a, const glm::dvec3& b, double t);

constexpr int kBakedPerSpan = 32;
// The nodes as RGB control points that reproduce `space`'s interpolation between them
// (RGB: the nodes themselves; step: two points at each inner node).
std::vector<ColorPoint> bakeColorSpace(ColorSpace space, const std::vector<ColorPoint>& nodes);

}  // namespace volray
