#pragma once
// Transformation checkers decide after each iteration: go on, converged, out of iterations, or failed.
#include <Eigen/Geometry>
#include <limits>
#include <string>
#include <vector>

#include "robicp/registry.hpp"

namespace robicp {

enum class CheckStatus { Continue, Converged, MaxIterations, Failed };

// Per-registration state of one checker.
struct CheckerState {
  Eigen::Isometry3d initial = Eigen::Isometry3d::Identity();  // the registration's starting estimate
  int iteration = 0;                  // number of iterations done so far (1 after the first)
  std::vector<Eigen::Vector2d> deltas;  // (rotation rad, translation m) of past iterations, newest last
  // The matches this iteration minimised (taken at `previous`), for checkers that use them: matches /
  // (reading points x knn), Open3D's fitness, and their RMS point-to-point distance (m).
  double fitness = 0, rmse = 0;
  // (fitness, rmse) a checker kept from the previous iteration; NaN: none yet
  Eigen::Vector2d last_statistics = Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
  std::string message;                // why it stopped/failed
};

class TransformationChecker {
 public:
  virtual ~TransformationChecker() = default;
  virtual std::string name() const = 0;
  // Called after each iteration with the estimate before and after it.
  virtual CheckStatus check(const Eigen::Isometry3d& previous, const Eigen::Isometry3d& current,
                            CheckerState& state) const = 0;
  // Whether it reads state.fitness and state.rmse (the loop computes them only then).
  virtual bool uses_match_statistics() const { return false; }
};

// Adds Counter/Differential/ErrorChange/BoundTransformationChecker to the registry.
void register_transformation_checkers(Registry<TransformationChecker>& registry);

}  // namespace robicp
