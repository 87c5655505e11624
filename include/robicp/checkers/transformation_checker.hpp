#pragma once
// Transformation checkers decide after each iteration: go on, converged, out of iterations, or failed.
#include <Eigen/Geometry>
#include <limits>
#include <string>
#include <vector>

#include "robicp/registry.hpp"

namespace robicp {

enum class CheckStatus { Continue, Converged, MaxIterations, Failed };

// The (rotation rad, translation m) changes of the last iterations, at most `capacity` of them: a ring, so a
// long registration keeps a fixed-size window.
class MotionWindow {
 public:
  void push(const Eigen::Vector2d& change, long capacity) {
    if (static_cast<long>(ring_.size()) < capacity) ring_.push_back(change);
    else ring_[static_cast<size_t>(pushed_ % capacity)] = change;
    ++pushed_;
  }
  long size() const { return static_cast<long>(ring_.size()); }  // min(changes pushed, capacity)
  const Eigen::Vector2d& newest() const { return ring_[static_cast<size_t>((pushed_ - 1) % size())]; }
  // Mean of the entries, summed oldest first.
  Eigen::Vector2d mean() const {
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    for (long j = 0; j < size(); ++j) sum += ring_[static_cast<size_t>((pushed_ + j) % size())];
    return sum / static_cast<double>(size());
  }
  void clear() {
    ring_.clear();
    pushed_ = 0;
  }

 private:
  std::vector<Eigen::Vector2d> ring_;  // push i (from 0, since the last clear) is ring_[i % capacity]
  long pushed_ = 0;
};

// Per-registration state of one checker.
struct CheckerState {
  Eigen::Isometry3d initial = Eigen::Isometry3d::Identity();  // the registration's starting estimate
  int iteration = 0;                  // number of iterations done so far (1 after the first)
  MotionWindow deltas;                // changes of the last iterations (DifferentialTransformationChecker)
  // The matches this iteration minimised (taken at `previous`), for checkers that use them: matches /
  // (reading points x knn), Open3D's fitness, and their RMS point-to-point distance (m).
  double fitness = 0, rmse = 0;
  // (fitness, rmse) of the previous iteration (ErrorChangeTransformationChecker); NaN: none yet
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
  // Forgets what earlier iterations told it, so that its convergence test starts over (when coarse-to-fine
  // filters switch to fine); the iteration count and the initial estimate go on. Each checker resets what it
  // keeps in `state`.
  virtual void restart(CheckerState&) const {}
  // Whether it reads state.fitness and state.rmse (the loop computes them only then).
  virtual bool uses_match_statistics() const { return false; }
};

// Adds Counter/Differential/ErrorChange/BoundTransformationChecker to the registry.
void register_transformation_checkers(Registry<TransformationChecker>& registry);

}  // namespace robicp
