#include "core/preintegration.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"

namespace volray {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Each bin between two table nodes is integrated as kSubBins slabs of constant extinction
// and linear colour (shifted to the slab's kappa-weighted mean colour); the error per bin
// falls as 1/kSubBins^2.
constexpr int kSubBins = 4;

// The TF sampled along s in table order (front to back): colour at every sub-node, the
// extinction at every node, and the integral of kappa over every sub-bin.
struct Nodes {
  std::vector<glm::dvec3> color;   // c at s_k + j h / kSubBins, (n - 1) kSubBins + 1 of them
  std::vector<double> extinction;  // kappa(s_k), per mm, n of them
  std::vector<double> subDepth;    // integral of kappa over each sub-bin
  // kappa-weighted mean colour of each sub-bin minus its plain mean: with it, a thin
  // sub-bin emits exactly the integral of c kappa (the product of two linear functions).
  std::vector<glm::dvec3> colorShift;
};

Nodes sampleNodes(const TransferFunction& tf, double lo, double h, int n) {
  Nodes nodes;
  const int subNodes = (n - 1) * kSubBins + 1;
  const double hs = h / kSubBins;
  nodes.color.resize(subNodes);
  nodes.extinction.resize(n);
  nodes.subDepth.resize(subNodes - 1);
  nodes.colorShift.assign(subNodes - 1, glm::dvec3(0.0));
  for (int k = 0; k < subNodes; ++k) nodes.color[k] = tf.colorAt(lo + k * hs);
  for (int k = 0; k < n; ++k) nodes.extinction[k] = tf.extinctionAt(lo + k * h);
  for (int k = 0; k + 1 < subNodes; ++k) {
    // Exact for the piecewise-linear opacity, log singularities (a reaching 1) included.
    double s0 = lo + k * hs, s1 = s0 + hs;
    double depth = tf.extinctionIntegral(s0, s1);
    nodes.subDepth[k] = depth;  // inf when a = 1 across part of the sub-bin
    if (depth > 0 && std::isfinite(depth)) {
      // kappa-weighted mean of the linear colour: c0 + c' * moment / depth.
      const glm::dvec3 &c0 = nodes.color[k], &c1 = nodes.color[k + 1];
      glm::dvec3 weighted = c0 + (c1 - c0) / hs * (tf.extinctionMoment(s0, s1) / depth);
      nodes.colorShift[k] = weighted - 0.5 * (c0 + c1);
    }
  }
  return nodes;
}

// (1 - e^-tau (1 + tau)) / tau: the weight of the colour's slope in a bin of optical
// depth tau (integral over x in [0,1] of x tau e^(-tau x)); series for small tau.
double slopeWeight(double tau) {
  if (tau == kInf) return 0;
  if (tau < 1e-4) return tau * (0.5 - tau / 3.0);
  return -(std::expm1(-tau) + tau * std::exp(-tau)) / tau;
}

// Fills the entries whose back node is at or after the front node (s_b >= s_f) for
// nodes given front to back; `store(front, back, value)` places them.
template <class Store>
void forwardHalf(const Nodes& nodes, double h, double d, PreintegrationMethod method, Store store) {
  const int n = int(nodes.extinction.size());
  // Prefix sums of the finite sub-bin depths per bin, and a count of the infinite ones.
  std::vector<double> depth(n, 0.0);
  std::vector<int> infinite(n, 0);
  for (int k = 0; k + 1 < n; ++k) {
    double bin = 0;
    bool inf = false;
    for (int j = 0; j < kSubBins; ++j) {
      double sub = nodes.subDepth[k * kSubBins + j];
      inf = inf || sub == kInf;
      bin += inf ? 0.0 : sub;
    }
    depth[k + 1] = depth[k] + (inf ? 0.0 : bin);
    infinite[k + 1] = infinite[k] + (inf ? 1 : 0);
  }
  // m = 0: a constant value along the segment.
  for (int i = 0; i < n; ++i) {
    double alpha = nodes.extinction[i] == kInf ? 1.0 : -std::expm1(-nodes.extinction[i] * d);
    store(i, i, glm::dvec4(nodes.color[i * kSubBins] * alpha, alpha));
  }
  std::vector<double> t(n);
  std::vector<glm::dvec3> w(n);
  for (int m = 1; m < n; ++m) {
    const double lambda = d / (m * h);  // mm of ray per data unit of value change
    // Per bin: its transmittance t_k and its emission w_k seen from its front.
    for (int k = 0; k + 1 < n; ++k) {
      t[k] = 1;
      w[k] = glm::dvec3(0.0);
      for (int j = 0; j < kSubBins; ++j) {
        int sub = k * kSubBins + j;
        double tau = lambda * nodes.subDepth[sub];
        const glm::dvec3 c0 = nodes.color[sub] + nodes.colorShift[sub],
                         c1 = nodes.color[sub + 1] + nodes.colorShift[sub];
        if (method == PreintegrationMethod::full) {
          w[k] += t[k] * (c0 * (-std::expm1(-tau)) + (c1 - c0) * slopeWeight(tau));
          t[k] *= std::exp(-tau);
        } else {  // emission without attenuation inside the segment: c kappa dt, summed
          w[k] += 0.5 * (c0 + c1) * std::min(tau, 1e30);
        }
      }
    }
    auto windowDepth = [&](int i) {  // optical depth across bins i .. i+m-1
      if (infinite[i + m] - infinite[i] > 0) return kInf;
      return lambda * std::max(depth[i + m] - depth[i], 0.0);
    };
    if (method == PreintegrationMethod::noSelfAttenuation) {
      glm::dvec3 sum(0.0);  // sliding window sum of w
      for (int k = 0; k < m; ++k) sum += w[k];
      for (int i = 0; i + m < n; ++i) {
        if (i > 0) sum += w[i + m - 1] - w[i - 1];
        double alpha = -std::expm1(-windowDepth(i));
        store(i, i + m, glm::dvec4(glm::clamp(sum, 0.0, 1.0), alpha));
      }
      continue;
    }
    // C(i) = sum_{k=i}^{i+m-1} w_k prod_{q=i}^{k-1} t_q; start at the last window, then
    // C(i) = w_i + t_i C(i+1) - w_{i+m} T(i .. i+m).
    int last = n - 1 - m;
    glm::dvec3 c(0.0);
    double through = 1;
    for (int k = last; k < last + m; ++k) {
      c += through * w[k];
      through *= t[k];
    }
    for (int i = last; i >= 0; --i) {
      double D = windowDepth(i);
      if (i < last) c = w[i] + t[i] * c - w[i + m] * std::exp(-D);
      double alpha = -std::expm1(-D);
      store(i, i + m, glm::dvec4(glm::clamp(c, 0.0, 1.0), alpha));
    }
  }
}

}  // namespace

void preintegrationRange(const TransferFunction&, double volumeMin, double volumeMax, double& lo,
                         double& hi) {
  // The volume's range, not the TF's clamped to it: a segment whose back value lies beyond
  // the table would be looked up at the table's edge, as if all of its length were spent
  // at the edge value (a ramp through a narrow opacity peak then renders 0.95 opaque where
  // the truth is 0.70). Beyond its points the TF is constant, but the length spent there
  // still counts.
  lo = volumeMin;
  hi = volumeMax > volumeMin ? volumeMax : volumeMin + 1;
}

PreintegrationTable buildPreintegrationTable(const TransferFunction& tf, double lo, double hi,
                                             int size, double segmentLength,
                                             PreintegrationMethod method) {
  if (size < 2) throw Error("pre-integration", "the table needs at least 2 entries per axis");
  if (!(hi > lo)) throw Error("pre-integration", "the table's value range is empty");
  if (!(segmentLength > 0)) throw Error("pre-integration", "the segment length must be positive");
  PreintegrationTable table;
  table.size = size;
  table.lo = lo;
  table.hi = hi;
  table.segmentLength = segmentLength;
  table.entries.resize(std::size_t(size) * size);
  const double h = (hi - lo) / (size - 1);
  Nodes nodes = sampleNodes(tf, lo, h, size);
  forwardHalf(nodes, h, segmentLength, method, [&](int f, int b, const glm::dvec4& v) {
    table.entries[std::size_t(b) * size + f] = glm::vec4(v);
  });
  // s_b < s_f: the same integral over the nodes taken in reverse order.
  Nodes reversed = nodes;
  std::reverse(reversed.color.begin(), reversed.color.end());
  std::reverse(reversed.extinction.begin(), reversed.extinction.end());
  std::reverse(reversed.subDepth.begin(), reversed.subDepth.end());
  std::reverse(reversed.colorShift.begin(), reversed.colorShift.end());
  forwardHalf(reversed, h, segmentLength, method, [&](int f, int b, const glm::dvec4& v) {
    if (f == b) return;
    table.entries[std::size_t(size - 1 - b) * size + (size - 1 - f)] = glm::vec4(v);
  });
  return table;
}

}  // namespace volray
