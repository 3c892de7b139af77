#include "core/volume.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/error.hpp"

namespace volray {

const char* toString(ScalarType t) {
  switch (t) {
    case ScalarType::u8:
      return "uint8";
    case ScalarType::i8:
      return "int8";
    case ScalarType::u16:
      return "uint16";
    case ScalarType::i16:
      return "int16";
    case ScalarType::u32:
      return "uint32";
    case ScalarType::i32:
      return "int32";
    case ScalarType::f32:
      return "float32";
    case ScalarType::f64:
      return "float64";
  }
  return "?";
}

std::size_t bytesPerValue(ScalarType t) {
  switch (t) {
    case ScalarType::u8:
    case ScalarType::i8:
      return 1;
    case ScalarType::u16:
    case ScalarType::i16:
      return 2;
    case ScalarType::u32:
    case ScalarType::i32:
    case ScalarType::f32:
      return 4;
    case ScalarType::f64:
      return 8;
  }
  return 4;
}

glm::dmat4 Volume::worldFromIndexMatrix() const {
  glm::dmat4 m(direction * glm::dmat3(glm::dvec3(spacing.x, 0, 0), glm::dvec3(0, spacing.y, 0),
                                      glm::dvec3(0, 0, spacing.z)));
  m[3] = glm::dvec4(origin, 1.0);
  return m;
}

Box Volume::bounds() const {
  Box box{glm::dvec3(INFINITY), glm::dvec3(-INFINITY)};
  for (const glm::dvec3& ijk : boxCorners(glm::dvec3(0.0), glm::dvec3(dims - 1))) {
    glm::dvec3 p = worldFromIndex(ijk);
    box.lo = glm::min(box.lo, p);
    box.hi = glm::max(box.hi, p);
  }
  return box;
}

bool Volume::integerValued() const {
  return compact() ||
         std::all_of(values.begin(), values.end(), [](float v) { return v == std::floor(v); });
}

std::vector<float>& Volume::editValues() {
  if (compact()) {
    std::vector<float> floats(codes.size());
    for (std::size_t n = 0; n < codes.size(); ++n) floats[n] = value(n);
    codes = {};  // frees them
    values = std::move(floats);
  }
  return values.held();
}

void Volume::checkGrid(const std::string& source) const {
  if (dims.x <= 0 || dims.y <= 0 || dims.z <= 0) {
    std::ostringstream s;
    s << "dimensions " << dims.x << " x " << dims.y << " x " << dims.z << " are not positive";
    throw Error(source, s.str());
  }
  for (int a = 0; a < 3; ++a) {
    if (!(spacing[a] > 0) || !std::isfinite(spacing[a])) {
      std::ostringstream s;
      s << "spacing " << spacing.x << " x " << spacing.y << " x " << spacing.z
        << " mm is not positive and finite";
      throw Error(source, s.str());
    }
  }
  if (storedCount() != voxelCount()) {
    std::ostringstream s;
    s << "holds " << storedCount() << " values for " << voxelCount() << " voxels";
    throw Error(source, s.str());
  }
  for (int a = 0; a < 3; ++a)
    if (!std::isfinite(origin[a]) || !std::isfinite(direction[a].x) ||
        !std::isfinite(direction[a].y) || !std::isfinite(direction[a].z))
      throw Error(source, "origin or direction holds a number that is not finite");
  glm::dmat3 gram = glm::transpose(direction) * direction;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      if (std::abs(gram[c][r] - (r == c ? 1.0 : 0.0)) > 1e-4)
        throw Error(source, "direction matrix is not orthonormal");
}

void Volume::finalize(const std::string& source) {
  checkGrid(source);
  // A second finalize (after an edit of the values) keeps the voxels masked before.
  std::vector<std::uint8_t> before = std::move(finite);
  finite.clear();
  if (compact())
    finalizeCodes(source, std::move(before));
  else
    finalizeValues(source, before);
}

// Codes are finite integers: the range is all there is to find.
void Volume::finalizeCodes(const std::string& source, std::vector<std::uint8_t> before) {
  std::uint16_t lo = 65535, hi = 0;
  if (before.empty()) {
    for (std::uint16_t c : codes) lo = std::min(lo, c), hi = std::max(hi, c);  // vectorised
  } else {
    for (std::size_t n = 0; n < codes.size(); ++n)
      if (before[n]) lo = std::min(lo, codes[n]), hi = std::max(hi, codes[n]);
  }
  if (lo > hi) throw Error(source, "no voxel is finite");
  if (before.empty() && lo > 0) {  // codes from 0: codeOrigin is the least value
    for (std::uint16_t& c : codes) c = std::uint16_t(c - lo);
    codeOrigin += lo;
    hi = std::uint16_t(hi - lo), lo = 0;
  }
  minValue = float(codeOrigin + lo);
  maxValue = float(codeOrigin + hi);
  finite = std::move(before);
}

void Volume::finalizeValues(const std::string& source, const std::vector<std::uint8_t>& before) {
  if (before.empty()) nanCount = positiveInfCount = negativeInfCount = 0;
  float lo = INFINITY, hi = -INFINITY;
  std::size_t nonFinite = 0;
  bool integers = true;
  for (std::size_t n = 0; n < values.size(); ++n) {
    float v = values[n];
    if (!std::isfinite(v))
      ++(std::isnan(v) ? nanCount : v > 0 ? positiveInfCount : negativeInfCount);
    if (std::isfinite(v) && (before.empty() || before[n])) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
      integers = integers && v == std::floor(v);
    } else {
      ++nonFinite;
    }
  }
  if (nonFinite == values.size())
    throw Error(source, "no voxel is finite (" + std::to_string(nanCount) + " NaN, " +
                            std::to_string(positiveInfCount) + " +inf, " +
                            std::to_string(negativeInfCount) + " -inf)");
  if (nonFinite > 0) {
    finite.assign(values.size(), 1);
    std::vector<float>& held = values.held();  // shared floats are copied to be masked
    for (std::size_t n = 0; n < held.size(); ++n)
      if (!std::isfinite(held[n]) || (!before.empty() && !before[n])) finite[n] = 0, held[n] = lo;
    std::ostringstream s;
    s << nonFinite << " of " << values.size() << " voxels are not finite (" << nanCount << " NaN, "
      << positiveInfCount << " +inf, " << negativeInfCount
      << " -inf): rendered as empty; the value range and histogram are over the finite ones";
    if (before.empty()) warnings.push_back(s.str());
  }
  minValue = lo;
  maxValue = hi;
  // Integers within 65536 steps, each exact as a float (|v| <= 2^24), are held as codes.
  constexpr double kExactFloat = 16777216;
  if (integers && double(hi) - lo <= kCodeSpan && std::max(-lo, hi) <= kExactFloat) {
    codeOrigin = lo;
    codes.resize(values.size());
    for (std::size_t n = 0; n < values.size(); ++n) codes[n] = std::uint16_t(values[n] - lo);
    values = {};  // frees them
  }
}

Histogram Volume::histogram(int bins) const {
  Histogram h;
  h.lo = minValue;
  h.hi = maxValue;
  h.counts.assign(std::max(bins, 1), 0);
  double width = (h.hi - h.lo) / h.counts.size();
  auto bin = [&](float v) {
    std::size_t b = width > 0 ? std::size_t((v - h.lo) / width) : 0;
    return std::min(b, h.counts.size() - 1);
  };
  if (compact()) {  // count each code once, then bin the 65536 codes: one cheap pass
    std::vector<std::uint64_t> perCode(65536, 0);
    for (std::size_t n = 0; n < codes.size(); ++n)
      if (finite.empty() || finite[n]) ++perCode[codes[n]];
    for (std::size_t c = 0; c < perCode.size(); ++c)
      if (perCode[c]) h.counts[bin(float(codeOrigin + c))] += perCode[c];
    return h;
  }
  for (std::size_t n = 0; n < values.size(); ++n)
    if (finite.empty() || finite[n]) ++h.counts[bin(values[n])];
  return h;
}

std::string Volume::anatomicalAxes() const {
  // +x is the patient's left, +y posterior, +z superior (LPS).
  const char* from[3][2] = {{"L", "R"}, {"P", "A"}, {"S", "I"}};  // [axis][positive?0:1] -> start
  std::string out;
  const char* names[3] = {"i", "j", "k"};
  for (int a = 0; a < 3; ++a) {
    glm::dvec3 d = direction[a];
    int m = 0;
    for (int c = 1; c < 3; ++c)
      if (std::abs(d[c]) > std::abs(d[m])) m = c;
    bool positive = d[m] > 0;
    std::string start = from[m][positive ? 1 : 0], end = from[m][positive ? 0 : 1];
    out += std::string(a ? ", " : "") + names[a] + ": " + start + "->" + end +
           (std::abs(d[m]) < 0.99 ? "~" : "");
  }
  return out;
}

double Histogram::percentile(double p) const {
  std::uint64_t total = 0;
  for (auto c : counts) total += c;
  if (total == 0) return lo;
  double target = std::clamp(p, 0.0, 1.0) * double(total), seen = 0;
  double width = (hi - lo) / counts.size();
  for (std::size_t b = 0; b < counts.size(); ++b) {
    if (seen + counts[b] >= target && counts[b] > 0)
      return lo + width * (b + (target - seen) / counts[b]);
    seen += counts[b];
  }
  return hi;
}

void setGridFromRasAffine(Volume& v, const glm::dmat4& affine, const std::string& source) {
  const glm::dvec3 flip(-1, -1, 1);  // RAS -> LPS
  for (int c = 0; c < 3; ++c) {
    glm::dvec3 column(affine[c]);
    double length = glm::length(column);
    if (!std::isfinite(length) || length <= 0)
      throw Error(source, "affine column " + std::to_string(c) + " is zero or not finite");
    v.spacing[c] = length;
    v.direction[c] = flip * column / length;
  }
  glm::dvec3 t(affine[3]);
  if (!std::isfinite(t.x) || !std::isfinite(t.y) || !std::isfinite(t.z))
    throw Error(source, "the affine's translation is not finite");
  v.origin = flip * t;
}

}  // namespace volray
