// The 1D transfer function of CONTRACT §2: colour and opacity, each piecewise linear in the
// data value over its control points, constant beyond the ends; two points at one x make
// a step (the later one holds from x on). Opacity a is that of a slab of thickness
// `unitDistance` of constant value (VTK's ScalarOpacityUnitDistance).
#pragma once

#include <glm/glm.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/json_fields.hpp"

namespace volray {

struct ColorPoint {
  double x;
  glm::dvec3 rgb;
  bool operator==(const ColorPoint&) const = default;
};
struct OpacityPoint {
  double x;
  double a;
  bool operator==(const OpacityPoint&) const = default;
};

struct TransferFunction {
  std::vector<ColorPoint> color;
  std::vector<OpacityPoint> opacity;
  double unitDistance = 1.0;  // mm
  // A ParaView preset's colour nodes as it gave them in a space other than RGB
  // (core/color_spaces.hpp): `color` holds them baked into RGB points; the export writes
  // the space back while `color` is still their baking. Empty: the colour is RGB.
  std::string colorSpace;
  std::vector<ColorPoint> colorNodes;
  // The colour of a non-finite voxel where it is drawn as a colour: the slices (CONTRACT
  // §15; ParaView's NanColor). The renderers treat such samples as empty (§11).
  std::optional<glm::dvec3> nanColor;

  bool operator==(const TransferFunction&) const = default;

  glm::dvec3 colorAt(double v) const;
  double opacityAt(double v) const;
  // kappa(v) = -ln(1 - a(v)) / u, per mm; +infinity where a = 1.
  double extinctionAt(double v) const;
  // The integral of kappa(v) dv from v0 to v1 (v0 <= v1), exact for the piecewise-linear
  // opacity: on each linear piece y = 1 - a is linear and the integral of -ln y is
  // [y ln y - y] / y'. Finite where a reaches 1 at a single point (a log singularity),
  // infinite where a = 1 over an interval.
  double extinctionIntegral(double v0, double v1) const;
  // The first moment, integral of (v - v0) kappa(v) dv from v0 to v1, exact likewise;
  // with extinctionIntegral it gives the kappa-weighted mean of a linear colour.
  double extinctionMoment(double v0, double v1) const;
  // The span of all control points: outside it both functions are constant.
  // Every colour point has r = g = b (absorption-only then attenuates all channels alike).
  bool isGrey() const {
    for (const auto& c : color)
      if (c.rgb.r != c.rgb.g || c.rgb.g != c.rgb.b) return false;
    return true;
  }
  double lowest() const;
  double highest() const;
  // The x of every colour and opacity point, sorted, each once: where either function has
  // a kink or a step (the CPU reference cuts its pieces there).
  std::vector<double> controlValues() const;

  // n samples (r, g, b, a) at x_k = lo + k (hi - lo) / (n - 1), for a texture whose texel
  // centres sit on those x_k (so linear filtering reproduces the function between them).
  std::vector<glm::vec4> table(int n, double lo, double hi) const;
  // The same texels with each opacity corrected for a segment of length l (CONTRACT §2,
  // the segment table): (c, 1 - (1 - a)^(l / u)).
  std::vector<glm::vec4> segmentTable(int n, double lo, double hi, double length) const;

  // Checks every point (sorted by x, finite, colour and opacity in [0, 1], non-empty);
  // errors read "SOURCE: POINTER/opacity/3: ...".
  void validate(const std::string& source, const std::string& pointer = "") const;

  // The JSON object of CONTRACT §6 (`color`, `opacity`, `unit_distance`). Preset files may
  // add `name` and `description`, and `"normalized": true`, which means the x values are
  // fractions of the volume's value range: `rescaled()` maps them to data units.
  static TransferFunction fromJson(JsonFields fields, bool* normalized = nullptr);
  Json toJson() const;
  TransferFunction rescaled(double lo, double hi) const;
};

// Where a table of texels at x_k = lo + k (hi - lo) / (n - 1) is flat at its ends: every
// texel at or below `low` + half a texel holds texel 0's entry, every one at or above
// `high` - half a texel the last's, so a filtered lookup of any value <= low (>= high)
// returns exactly that entry. MIP / MinIP take their extremum as starting there (CONTRACT
// §4): an extremum beyond it maps to the same pixel.
struct TableFlatEnds {
  double low, high;
};
TableFlatEnds flatEnds(const std::vector<glm::vec4>& table, double lo, double hi);

// Opacity correction for a segment of length l (CONTRACT §2): 1 - (1 - a)^(l / u).
double correctedOpacity(double a, double length, double unitDistance);

// Built-in presets (data/presets/*.json, embedded in the binary).
std::vector<std::string> presetNames();
bool isPreset(const std::string& name);
// The preset, rescaled to [lo, hi] when it is given in normalised intensity.
TransferFunction preset(const std::string& name, double lo, double hi);
// A TF from a preset name or a file path; `technique` gets a Slicer file's shading.
struct Shading;
TransferFunction loadTransferFunction(const std::string& nameOrPath, double lo, double hi,
                                      std::optional<Shading>* technique = nullptr);
// The TF a scene without one gets: `ct-bone` when the value range looks like CT in
// Hounsfield units (min <= -900 and max >= 1000), else the grey `ramp` preset.
std::string defaultPresetFor(double minValue, double maxValue);

}  // namespace volray
