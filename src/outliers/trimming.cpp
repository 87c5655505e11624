#include "robicp/outliers/trimming.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "robicp/outliers/scale.hpp"
#include "select.hpp"

namespace robicp {

namespace {
constexpr double kCountTolerance = 1e-9;

bool near_integer(double x, double& r) {
  r = std::round(x);
  return std::abs(x - r) <= kCountTolerance * std::max(1.0, std::abs(x));
}

Eigen::Index clamp_count(Eigen::Index m, Eigen::Index n) { return std::clamp<Eigen::Index>(m, 1, n); }

// The m-th smallest (1-based) of d.
float kth_smallest(const Eigen::ArrayXf& d, Eigen::Index m, std::vector<float>& scratch) {
  return select_detail::kth_smallest(d.data(), static_cast<size_t>(d.size()), static_cast<size_t>(m - 1), scratch);
}
}  // namespace

Eigen::Index ceil_count(double x) {
  double r = 0;
  return static_cast<Eigen::Index>(near_integer(x, r) ? r : std::ceil(x));
}

Eigen::Index floor_count(double x) {
  double r = 0;
  return static_cast<Eigen::Index>(near_integer(x, r) ? r : std::floor(x));
}

Eigen::Index trim_count(double ratio, Eigen::Index n) {
  return clamp_count(ceil_count(ratio * static_cast<double>(n)), n);
}

float trim_threshold(const Eigen::ArrayXf& d, double ratio, std::vector<float>& scratch) {
  if (d.size() == 0) return 0;
  return kth_smallest(d, trim_count(ratio, d.size()), scratch);
}

float median_dist_threshold(const Eigen::ArrayXf& d, double factor, std::vector<float>& scratch) {
  if (d.size() == 0) return 0;
  const double t = std::sqrt(factor) * median(d, scratch);
  return t >= static_cast<double>(std::numeric_limits<float>::max()) ? std::numeric_limits<float>::infinity()
                                                                      : static_cast<float>(t);
}

OverlapEstimate optimize_overlap(const Eigen::ArrayXf& d, double min_ratio, double max_ratio, double lambda,
                                 std::vector<float>& scratch) {
  OverlapEstimate best;
  const Eigen::Index n = d.size();
  if (n == 0) return best;
  const double nd = static_cast<double>(n);
  const Eigen::Index lo = clamp_count(ceil_count(min_ratio * nd), n);
  const Eigen::Index hi = std::max(lo, clamp_count(floor_count(max_ratio * nd), n));

  // Only the hi smallest values are needed, in order.
  thread_local std::vector<float> work;
  select_detail::smallest_sorted(d.data(), static_cast<size_t>(n), static_cast<size_t>(hi), scratch, work);

  // Minimize log FRMSD^2 = log(S_m / m) - 2 lambda log f (same argmin as FRMSD). In the log domain the
  // f term is finite for every m, so no inf * 0 when S_m = 0 and f^(-2 lambda) overflows.
  double sum = 0;
  double best_cost = std::numeric_limits<double>::infinity();
  best.count = lo;
  for (Eigen::Index m = 1; m <= hi; ++m) {
    const double v = scratch[static_cast<size_t>(m - 1)];
    sum += v * v;
    if (m < lo) continue;
    const double md = static_cast<double>(m);
    const double cost = std::log(sum / md) - 2.0 * lambda * std::log(md / nd);
    if (cost < best_cost) {
      best_cost = cost;
      best.count = m;
    }
  }
  best.ratio = static_cast<double>(best.count) / nd;
  best.frmsd = std::exp(0.5 * best_cost);
  best.threshold = scratch[static_cast<size_t>(best.count - 1)];
  return best;
}

void apply_threshold(const Eigen::ArrayXf& d, float threshold, Eigen::ArrayXf& weights) {
  const Eigen::Index n = d.size();
  const float* e = d.data();
  float* w = weights.data();
  for (Eigen::Index i = 0; i < n; ++i) w[i] *= e[i] <= threshold ? 1.f : 0.f;
}

}  // namespace robicp
