#include "core/preintegration.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"

namespace volray {

const char* toString(PreintegrationMethod m) {
  return m == PreintegrationMethod::full ? "full" : "no-self-attenuation";
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Per node and per bin quantities of the TF, in table order (front to back along s).
struct Nodes {
  std::vector<glm::dvec3> colour;  // c(s_k)
  std::vector<double> extinction;  // kappa(s_k), per mm
  std::vector<double> binDepth;    // integral of kappa over bin k (data units * per mm)
};

Nodes sampleNodes(const TransferFunction& tf, double lo, double h, int n) {
  Nodes nodes;
  nodes.colour.resize(n);
  nodes.extinction.resize(n);
  nodes.binDepth.resize(n - 1);
  for (int k = 0; k < n; ++k) {
    double s = lo + k * h;
    nodes.colour[k] = tf.colorAt(s);
    nodes.extinction[k] = tf.extinctionAt(s);
  }
  // 3-point Gauss-Legendre: kappa = -ln(1 - a) has an integrable log singularity where a
  // reaches 1 at a node; Gauss points stay inside the bin, so such a bin stays finite.
  const double x[3] = {-std::sqrt(0.6), 0.0, std::sqrt(0.6)}, w[3] = {5 / 9.0, 8 / 9.0, 5 / 9.0};
  for (int k = 0; k + 1 < n; ++k) {
    double mid = lo + (k + 0.5) * h, sum = 0;
    for (int q = 0; q < 3; ++q) sum += w[q] * tf.extinctionAt(mid + 0.5 * h * x[q]);
    nodes.binDepth[k] = 0.5 * h * sum;  // inf when a = 1 across the bin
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
  const int n = int(nodes.colour.size());
  // Prefix sums of the finite bin depths, and a count of the infinite ones.
  std::vector<double> depth(n, 0.0);
  std::vector<int> infinite(n, 0);
  for (int k = 0; k + 1 < n; ++k) {
    bool inf = nodes.binDepth[k] == kInf;
    depth[k + 1] = depth[k] + (inf ? 0.0 : nodes.binDepth[k]);
    infinite[k + 1] = infinite[k] + (inf ? 1 : 0);
  }
  // m = 0: a constant value along the segment.
  for (int i = 0; i < n; ++i) {
    double alpha = nodes.extinction[i] == kInf ? 1.0 : -std::expm1(-nodes.extinction[i] * d);
    store(i, i, glm::dvec4(nodes.colour[i] * alpha, alpha));
  }
  std::vector<double> t(n);
  std::vector<glm::dvec3> w(n);
  for (int m = 1; m < n; ++m) {
    const double lambda = d / (m * h);  // mm of ray per data unit of value change
    for (int k = 0; k + 1 < n; ++k) {
      double tau = lambda * nodes.binDepth[k];
      if (method == PreintegrationMethod::full) {
        t[k] = std::exp(-tau);
        w[k] = nodes.colour[k] * (-std::expm1(-tau)) +
               (nodes.colour[k + 1] - nodes.colour[k]) * slopeWeight(tau);
      } else {  // emission without attenuation inside the segment: c kappa dt, summed
        double finite = std::min(tau, 1e30);
        w[k] = 0.5 * (nodes.colour[k] + nodes.colour[k + 1]) * finite;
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

void preintegrationRange(const TransferFunction& tf, double volumeMin, double volumeMax, double& lo,
                         double& hi) {
  lo = std::max(tf.lowest(), volumeMin);
  hi = std::min(tf.highest(), volumeMax);
  if (!(hi > lo)) {  // the TF's span misses the volume's, or one of them is a single value
    lo = volumeMin;
    hi = volumeMax > volumeMin ? volumeMax : volumeMin + 1;
  }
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
  std::reverse(reversed.colour.begin(), reversed.colour.end());
  std::reverse(reversed.extinction.begin(), reversed.extinction.end());
  std::reverse(reversed.binDepth.begin(), reversed.binDepth.end());
  forwardHalf(reversed, h, segmentLength, method, [&](int f, int b, const glm::dvec4& v) {
    if (f == b) return;
    table.entries[std::size_t(size - 1 - b) * size + (size - 1 - f)] = glm::vec4(v);
  });
  return table;
}

}  // namespace volray
