// A scalar field on a uniform grid (CONTRACT §1): voxel (i, j, k) is a sample at its centre,
// world point origin + direction * (i*sx, j*sy, k*sz); the box spans the first to the
// last voxel centre. Values are stored in data units (after the file's rescale).
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <glm/glm.hpp>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace volray {

enum class ScalarType { u8, i8, u16, i16, u32, i32, f32, f64 };
const char* toString(ScalarType t);
std::size_t bytesPerValue(ScalarType t);

// An axis-aligned box in world coordinates (mm).
struct Box {
  glm::dvec3 lo{0.0}, hi{0.0};
  glm::dvec3 centre() const { return 0.5 * (lo + hi); }
  glm::dvec3 size() const { return hi - lo; }
};

// The eight corners of the axis-aligned box [lo, hi]: corner n takes hi on axis a where
// bit a of n is set.
inline std::array<glm::dvec3, 8> boxCorners(const glm::dvec3& lo, const glm::dvec3& hi) {
  std::array<glm::dvec3, 8> corners;
  for (int n = 0; n < 8; ++n)
    corners[n] = {(n & 1) ? hi.x : lo.x, (n & 2) ? hi.y : lo.y, (n & 4) ? hi.z : lo.z};
  return corners;
}

struct Histogram {
  double lo = 0, hi = 0;  // the value range the bins span
  std::vector<std::uint64_t> counts;
  double percentile(double p) const;  // p in [0, 1], linear within a bin
};

// A volume's float voxels: held (a vector of their own) or shared with the memory of whoever
// made them (the Python module's numpy arrays: no copy), read alike. Changing them goes
// through held(), which copies shared ones first, so nothing writes into memory it shares.
class FloatVoxels {
 public:
  FloatVoxels() = default;
  FloatVoxels(std::vector<float> held) : held_(std::move(held)) {}  // NOLINT: floats are voxels
  // `data` stays valid as long as `owner` lives.
  static FloatVoxels sharing(std::span<const float> data, std::shared_ptr<const void> owner) {
    FloatVoxels f;
    f.shared_ = data;
    f.owner_ = std::move(owner);
    return f;
  }
  bool isShared() const { return owner_ != nullptr; }
  std::size_t size() const { return owner_ ? shared_.size() : held_.size(); }
  bool empty() const { return size() == 0; }
  const float* data() const { return owner_ ? shared_.data() : held_.data(); }
  float operator[](std::size_t n) const { return data()[n]; }
  const float* begin() const { return data(); }
  const float* end() const { return data() + size(); }
  // The floats to change (shared ones copied into a vector of their own first).
  std::vector<float>& held() {
    if (owner_) {
      held_.assign(shared_.begin(), shared_.end());
      shared_ = {};
      owner_.reset();
    }
    return held_;
  }

 private:
  std::vector<float> held_;
  std::span<const float> shared_;
  std::shared_ptr<const void> owner_;
};

struct Volume {
  glm::ivec3 dims{0};
  glm::dvec3 spacing{1.0};
  glm::dvec3 origin{0.0};
  glm::dmat3 direction{1.0};                // columns: world directions of the i, j, k axes
  ScalarType storedType = ScalarType::f32;  // the file's type
  // The voxel values in data units, i fastest, then j, then k, held one of two ways:
  // - `codes`, value = codeOrigin + code, where that is exact: integer data spanning fewer
  //   than 65536 steps (CT in HU, most MRI); after finalize() the least code is 0. Two bytes a
  //   voxel, half the floats', and what an R16 texture holds as it is, so a large volume is held
  //   once and uploaded without a staging copy (the memory bound at scale: about twice the voxel
  //   bytes).
  // - `values`, floats, otherwise: held, or shared with the caller's memory (FloatVoxels).
  // A reader fills either; finalize() moves integer-valued floats into codes. Read them
  // through value() / at(); edit them through editValues() and finalize() again.
  FloatVoxels values;
  std::vector<std::uint16_t> codes;
  double codeOrigin = 0;
  float minValue = 0, maxValue = 0;  // set by finalize()
  // What the reader noticed but did not refuse (a DICOM gap, uneven slice spacing, ...).
  std::vector<std::string> warnings;
  // The values' units when the file says them ("HU" for a DICOM CT), else "": what an
  // annotation's colour bar writes beside its values.
  std::string units;
  // A label table the file carries (a NIfTI header extension's Caret XML, as
  // TotalSegmentator writes): read by core/labels.hpp's labelTableOf.
  std::string labelTableText;
  // NaN and infinite voxels (CONTRACT §11): finalize() counts them, sets `finite` (1 per
  // finite voxel; empty when every voxel is finite) and replaces their values by minValue
  // so that everything that reads `values` sees finite numbers; the renderers treat any
  // sample whose reconstruction weighs such a voxel as empty.
  std::vector<std::uint8_t> finite;
  // What the file held beyond one scalar field: components per voxel (the one rendered:
  // its index, or -1 for their magnitude) and time points (the one rendered).
  int components = 1, componentShown = 0;
  int frames = 1, frameShown = 0;
  std::size_t nanCount = 0, positiveInfCount = 0, negativeInfCount = 0;
  bool masked() const { return !finite.empty(); }
  bool finiteAt(int i, int j, int k) const {
    return finite.empty() || finite[(std::size_t(k) * dims.y + j) * dims.x + i];
  }

  // mm: the smallest of the three spacings (the unit of a step given in voxels).
  double smallestSpacing() const { return std::min({spacing.x, spacing.y, spacing.z}); }
  std::size_t voxelCount() const {
    return std::size_t(dims.x) * std::size_t(dims.y) * std::size_t(dims.z);
  }
  bool compact() const { return !codes.empty(); }
  std::size_t storedCount() const { return compact() ? codes.size() : values.size(); }
  float value(std::size_t n) const { return compact() ? float(codeOrigin + codes[n]) : values[n]; }
  float at(int i, int j, int k) const { return value((std::size_t(k) * dims.y + j) * dims.x + i); }
  // The values as floats to change (codes expanded into `values`); finalize() after.
  std::vector<float>& editValues();
  glm::dvec3 worldFromIndex(const glm::dvec3& ijk) const {
    return origin + direction * (ijk * spacing);
  }
  glm::dvec3 indexFromWorld(const glm::dvec3& p) const {
    return (glm::transpose(direction) * (p - origin)) / spacing;
  }
  // worldFromIndex as one affine matrix (origin + R diag(spacing) ijk): the GPU's transform.
  glm::dmat4 worldFromIndexMatrix() const;
  // World bounds of the box of voxel centres (of its eight corners, for a rotated grid).
  Box bounds() const;
  // True when every value is an integer (as CT in HU is): a 16-bit texture then holds
  // value - minValue exactly when the range spans fewer than 65536 steps.
  bool integerValued() const;
  // The largest value span codes hold: 65536 steps of one data unit.
  static constexpr double kCodeSpan = 65535;

  // Checks the invariants (positive dims, spacing, one value per voxel, orthonormal
  // direction, at least one finite value), computes the value range over the finite
  // voxels and masks the others (a warning with their counts), and holds integer-valued
  // floats as codes; `source` names the file.
  void finalize(const std::string& source);
  Histogram histogram(int bins) const;
  // Where each index axis runs in the LPS patient frame, e.g. "i: R->L, j: A->P, k: I->S"
  // (by the largest component of its direction; "~" marks an oblique axis).
  std::string anatomicalAxes() const;

 private:
  // finalize's parts: the grid's own checks; the range (and masking) of codes or floats,
  // keeping the voxels masked `before`.
  void checkGrid(const std::string& source) const;
  void finalizeCodes(const std::string& source, std::vector<std::uint8_t> before);
  void finalizeValues(const std::string& source, const std::vector<std::uint8_t>& before);
};

// The grid of an affine from voxel index to RAS millimetres (NIfTI's sform, nibabel's
// `affine`): spacing the columns' lengths, direction the columns normalised, origin the
// translation, the last two flipped to volray's LPS (x and y negated, CONTRACT §1).
// Throws naming `source` when a column is zero or the matrix is not finite.
void setGridFromRasAffine(Volume& v, const glm::dmat4& affine, const std::string& source);

}  // namespace volray
