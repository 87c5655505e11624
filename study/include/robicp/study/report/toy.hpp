#pragma once
// The paper's Fig. 1: a 2D toy registration of two overlapping curves, and the weight w(e) each outlier
// filter gives a reading point around the reference (Table I's weight functions, scaled as the study's
// filters scale them, from the toy's initial errors).
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "robicp/pipeline/presets.hpp"  // paper_parameter: the toy's parameter when the results have none

namespace robicp::study::report {

struct Toy {
  Eigen::Matrix2Xd reference;            // the reference curve
  Eigen::Matrix2Xd reading;              // the reading curve at the initial (perturbed) pose
  Eigen::Matrix2Xd final_reading;        // the reading after register_toy(), or = reading
  std::vector<int> initial_match;        // nearest reference point of each reading point, initially
  std::vector<double> initial_errors;    // and its distance (m): the errors the scales are estimated from
};

// Two noisy samplings of one wavy curve, overlapping over about 60 % of each, the reading perturbed by a
// random rotation (up to 10 deg) and translation (up to 0.35 m). Same seed, same toy.
Toy make_toy(std::uint64_t seed);

// The weight of a reading point at distance d (m) from the reference under `filter` (a paper name) at
// `parameter`, with the scale s of e = d / s estimated from `errors` (the toy's initial errors) as the
// filter does on its first iteration: MAD for the * MAD filters, 1.9 median for Cauchy Berg, 1 otherwise;
// Trim and Var. Trim. threshold at their quantile of `errors`. Throws robicp::Error for an unknown name.
std::function<double(double)> toy_weight(const std::string& filter, double parameter, const std::vector<double>& errors);

// A few iterations of 2D point-to-point ICP with `weight` recomputed from each iteration's errors (IRLS,
// paper Eq. 3); fills toy.final_reading.
void register_toy(Toy& toy, const std::string& filter, double parameter, int iterations = 40);


// Distance from p to the nearest column of `points`, and its index.
double nearest(const Eigen::Matrix2Xd& points, const Eigen::Vector2d& p, int* index = nullptr);

}  // namespace robicp::study::report
