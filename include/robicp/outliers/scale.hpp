#pragma once
// Scale estimators for the scaled error e = d / s (paper Eq. 2, section "Estimating the scale"), as
// libpointmatcher's RobustOutlierFilter computes them. libpointmatcher works on squared distances d^2,
// which matters for MAD and std; the functions below take distances d and give the same values.
//
// Medians use libpointmatcher's convention: the element of rank floor(n/2) (0-based) of the sorted values,
// i.e. the upper median when n is even (no averaging of the two middle values).
//
// Every function takes a scratch buffer it may overwrite (OutlierState::scratch), so a warm call does not
// allocate. Inputs are distances >= 0, finite or +inf (no NaN). An empty input gives 0.
#include <Eigen/Core>
#include <vector>

namespace robicp {

enum class ScaleEstimator { None, Mad, Berg, Std };

// Smallest scale a filter uses: an estimate of 0 (all errors zero, or more than half of them equal) or
// NaN is raised to this, so e = d / s stays finite or +inf and never 0/0. In metres: 1 nm.
constexpr double kMinScale = 1e-9;

// Berg's auto-scaler (Bergstrom 2014; paper section "Estimating the scale", Experiments): s0 = 1.9 median(d)
// on the first iteration, then s <- xi (s - sigma*) + sigma* with xi = 0.85 (fixed in libpointmatcher).
constexpr double kBergInitialFactor = 1.9;
constexpr double kBergConvergenceRate = 0.85;

// Median (upper, see above) of `values`, by radix selection using `scratch`.
double median(const Eigen::ArrayXf& values, std::vector<float>& scratch);
// Median of absolute deviation of a sample x: median(|x - median(x)|), both medians upper, no 1.4826
// consistency factor (libpointmatcher's Matches::getMedianAbsDeviation).
double median_abs_deviation(const Eigen::ArrayXf& x, std::vector<float>& scratch);

// scaleEstimator "mad": s = sqrt(MAD(d^2)) = sqrt(median |d^2 - median(d^2)|), no 1.4826 factor:
// libpointmatcher's RobustOutlierFilter calls getMedianAbsDeviation() on its squared distances and takes
// the square root (OutlierFiltersImpl.cpp, robustFiltering: `scale = sqrt(input.getMedianAbsDeviation())`).
// Note this is not median(|d - median(d)|). Computed as median_i sqrt(|d_i^2 - m^2|), m = median(d), which
// is equal (sqrt is monotone, median(d^2) = median(d)^2) and cannot overflow for huge d.
double mad_scale(const Eigen::ArrayXf& d, std::vector<float>& scratch);
// scaleEstimator "std": s = sqrt(std(d^2)), std with n - 1 (libpointmatcher: sqrt(getStandardDeviation())
// on squared distances). 0 for n < 2.
double std_scale(const Eigen::ArrayXf& d);
// scaleEstimator "berg", first iteration: s0 = 1.9 median(d).
double berg_initial_scale(const Eigen::ArrayXf& d, std::vector<float>& scratch);
// scaleEstimator "berg", later iterations: s <- xi (s - sigma*) + sigma*. Converges geometrically to sigma*.
inline double berg_next_scale(double s, double target, double xi = kBergConvergenceRate) {
  return xi * (s - target) + target;
}

// The scale a filter divides by: `s`, or kMinScale if s is NaN or below it; finite.
double usable_scale(double s);

}  // namespace robicp
