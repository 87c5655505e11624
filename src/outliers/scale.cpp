#include "robicp/outliers/scale.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "select.hpp"
#include "util/parallel.hpp"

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

namespace {
// out[i] = sqrt |d_i^2 - m2| for i in [begin, end).
void deviations(const float* d, double m2, std::size_t begin, std::size_t end, float* out) {
  std::size_t i = begin;
#if defined(__SSE2__)
  // Two at a time: the same IEEE operations as the scalar loop (sqrt is exactly rounded), which calls
  // libm's sqrt for errno's sake and was a quarter of the MAD's time.
  const __m128d m2v = _mm_set1_pd(m2), sign = _mm_set1_pd(-0.0);
  for (; i + 2 <= end; i += 2) {
    const __m128d x = _mm_cvtps_pd(_mm_castsi128_ps(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(d + i))));
    const __m128d r = _mm_sqrt_pd(_mm_andnot_pd(sign, _mm_sub_pd(_mm_mul_pd(x, x), m2v)));
    _mm_storel_epi64(reinterpret_cast<__m128i*>(out + i), _mm_castps_si128(_mm_cvtpd_ps(r)));
  }
#endif
  for (; i < end; ++i) {
    const double x = d[i];
    out[i] = static_cast<float>(std::sqrt(std::abs(x * x - m2)));
  }
}
}  // namespace

double mad_scale(const Eigen::ArrayXf& d, std::vector<float>& scratch) {
  if (d.size() == 0) return 0;
  const double m = median(d, scratch), m2 = m * m;
  scratch.resize(static_cast<size_t>(d.size()));
  float* out = scratch.data();
  parallel_ranges(d.size(), kElementChunk, [&](Index begin, Index end) {  // each element alone: any thread order
    deviations(d.data(), m2, static_cast<size_t>(begin), static_cast<size_t>(end), out);
  });
  return select_median(out, scratch.size(), scratch);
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
