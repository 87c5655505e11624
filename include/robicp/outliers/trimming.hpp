#pragma once
// Hard rejection thresholds (paper section "Hard rejection", Table I rows Max. Dist. and Trimmed): each
// gives a distance threshold t, and a match is kept (w = 1) iff d <= t, else w = 0. Ties at t are kept,
// so with repeated values a trim can keep more than its count.
//
// Inputs are distances >= 0, finite or +inf (no NaN), n = d.size() > 0; `scratch` is overwritten.
#include <Eigen/Core>
#include <vector>

namespace robicp {

// ceil(x) and floor(x), except that an x within 1e-9 (relative) of an integer counts as that integer, so a
// ratio like 0.07 (binary 0.07000000000000000666) times 100 gives 7, not 8.
Eigen::Index ceil_count(double x);
Eigen::Index floor_count(double x);

// Number of matches a trim at overlap ratio f in (0, 1] keeps among n: ceil(f n), clamped to [1, n].
// (libpointmatcher's TrimmedDistOutlierFilter keeps the values <= the element of rank floor(f n),
// i.e. floor(f n) + 1 of them when f < 1: the same count except when f n is an integer, where it keeps
// one more. robicp keeps exactly the fraction f, the f-quantile P_f of Table I in its usual sense.)
Eigen::Index trim_count(double ratio, Eigen::Index n);

// Trimmed: P_f, the trim_count(f, n)-th smallest distance.
float trim_threshold(const Eigen::ArrayXf& d, double ratio, std::vector<float>& scratch);

// MedianDistOutlierFilter: keeps d^2 <= factor median(d^2), i.e. d <= sqrt(factor) median(d), which is what
// libpointmatcher's code does (its distances are squared; its documentation says "factor * median").
// Upper median (see scale.hpp).
float median_dist_threshold(const Eigen::ArrayXf& d, double factor, std::vector<float>& scratch);

// Var. Trimmed (Phillips 2007, "Outlier robust ICP for minimizing fractional RMSD"): the fractional RMSD of
// overlap ratio f = m / n is
//     FRMSD(f) = f^(-lambda) sqrt( (1/m) sum of the m smallest d^2 ),
// evaluated for every m with f in [minRatio, maxRatio], i.e. m = ceil(minRatio n) .. floor(maxRatio n)
// (clamped to [1, n]; if that range is empty, m = ceil(minRatio n) alone). The m with the smallest FRMSD
// wins (the smallest such m on exact ties), and the trim keeps the m smallest distances.
// Cost: one partial sort of the floor(maxRatio n) smallest values (nth_element + sort, O(n + M log M)),
// then one pass with a running sum in double: exact, no allocation once `scratch` is warm.
struct OverlapEstimate {
  Eigen::Index count = 0;  // m, matches kept (before ties)
  double ratio = 0;        // m / n
  double frmsd = 0;        // FRMSD at m
  float threshold = 0;     // the m-th smallest distance
};
OverlapEstimate optimize_overlap(const Eigen::ArrayXf& d, double min_ratio, double max_ratio, double lambda,
                                 std::vector<float>& scratch);

// weights[i] *= (d[i] <= threshold ? 1 : 0).
void apply_threshold(const Eigen::ArrayXf& d, float threshold, Eigen::ArrayXf& weights);

}  // namespace robicp
