#include "robicp/outliers/scale.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "select.hpp"

namespace robicp {

namespace {
// Upper median of v[0, n) (rank n / 2), by radix selection; `work` may be the vector holding v.
double select_median(const float* v, size_t n, std::vector<float>& work) {
  return select_detail::kth_smallest(v, n, n / 2, work);
}

// f(x_i) for each i into scratch, then their upper median.
template <class F>
double median_of(const Eigen::ArrayXf& x, std::vector<float>& scratch, F&& f) {
  const size_t n = static_cast<size_t>(x.size());
  scratch.resize(n);
  for (size_t i = 0; i < n; ++i) scratch[i] = static_cast<float>(f(static_cast<double>(x[static_cast<Eigen::Index>(i)])));
  return select_median(scratch.data(), n, scratch);
}
}  // namespace

double median(const Eigen::ArrayXf& values, std::vector<float>& scratch) {
  if (values.size() == 0) return 0;
  return select_median(values.data(), static_cast<size_t>(values.size()), scratch);
}

double median_abs_deviation(const Eigen::ArrayXf& x, std::vector<float>& scratch) {
  if (x.size() == 0) return 0;
  const double m = median(x, scratch);
  return median_of(x, scratch, [m](double v) { return std::abs(v - m); });
}

double mad_scale(const Eigen::ArrayXf& d, std::vector<float>& scratch) {
  if (d.size() == 0) return 0;
  const double m = median(d, scratch), m2 = m * m;
  return median_of(d, scratch, [m2](double x) { return std::sqrt(std::abs(x * x - m2)); });
}

double std_scale(const Eigen::ArrayXf& d) {
  const Eigen::Index n = d.size();
  if (n < 2) return 0;
  double mean = 0;
  for (Eigen::Index i = 0; i < n; ++i) mean += static_cast<double>(d[i]) * d[i];
  mean /= static_cast<double>(n);
  double ss = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double r = static_cast<double>(d[i]) * d[i] - mean;
    ss += r * r;
  }
  return std::sqrt(std::sqrt(ss / static_cast<double>(n - 1)));
}

double berg_initial_scale(const Eigen::ArrayXf& d, std::vector<float>& scratch) {
  return kBergInitialFactor * median(d, scratch);
}

double usable_scale(double s) {
  if (!(s >= kMinScale)) return kMinScale;  // also NaN
  return std::min(s, std::numeric_limits<double>::max());
}

}  // namespace robicp
