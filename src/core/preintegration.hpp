// The pre-integration table (Engel, Kraus & Ertl 2001): entry (s_f, s_b) is the exact
// emission-absorption integral of CONTRACT §2 over one segment of length d along which the
// value runs linearly from s_f (front) to s_b (back), with self-attenuation:
//   alpha = 1 - exp(-(d / (s_b - s_f)) (K(s_b) - K(s_f))),  K(s) = integral of kappa
//   C     = integral over the segment of c kappa T dt          (premultiplied colour)
// built in double and stored as float. The table nodes are s_k = lo + k (hi - lo)/(n - 1).
#pragma once

#include <glm/glm.hpp>
#include <vector>

#include "core/enum_names.hpp"
#include "core/transfer_function.hpp"

namespace volray {

enum class PreintegrationMethod {
  full,               // with self-attenuation (default)
  noSelfAttenuation,  // Engel's integral functions: C = d/(s_b - s_f) (KC(s_b) - KC(s_f))
};
inline constexpr EnumName<PreintegrationMethod> kPreintegrationMethodNames[] = {
    {PreintegrationMethod::full, "full"},
    {PreintegrationMethod::noSelfAttenuation, "no-self-attenuation"}};
constexpr std::span<const EnumName<PreintegrationMethod>> enumNames(PreintegrationMethod) {
  return kPreintegrationMethodNames;
}

struct PreintegrationTable {
  int size = 0;                    // n nodes per axis
  double lo = 0, hi = 1;           // data values of the first and last node
  double segmentLength = 0;        // d, mm
  std::vector<glm::vec4> entries;  // (C.rgb, alpha), index back * n + front

  const glm::vec4& at(int front, int back) const {
    return entries[std::size_t(back) * size + front];
  }
};

// O(n^2): per diagonal (fixed s_b - s_f, hence fixed d / (s_b - s_f)) one sliding-window
// recurrence over the bins between nodes; each bin is integrated exactly for constant
// extinction and linearly varying colour. Stable: every term is bounded by 1.
PreintegrationTable buildPreintegrationTable(
    const TransferFunction& tf, double lo, double hi, int size, double segmentLength,
    PreintegrationMethod method = PreintegrationMethod::full);

// The value range a table spans: the volume's (see the .cpp for why not the TF's).
void preintegrationRange(const TransferFunction& tf, double volumeMin, double volumeMax, double& lo,
                         double& hi);

}  // namespace volray
