#pragma once
// Stage 3: outlier filters map the match errors of one iteration to weights (paper Eq. 3).
#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "robicp/registry.hpp"

namespace robicp {

enum class DistanceType { PointToPoint, PointToPlane };

// Per-registration state of one filter (reset before each registration; filters themselves are immutable
// so one pipeline can run many registrations at once).
struct OutlierState {
  int iteration = 0;                                       // 0 on the first ICP iteration
  double scale = std::numeric_limits<double>::quiet_NaN(); // e.g. Berg's s, carried across iterations
  std::vector<float> scratch;                              // reusable buffer (medians), avoids allocations
  const Eigen::ArrayXf* point_to_point = nullptr;          // this iteration's |Tp - q|, same order as the errors
  bool refined = false;                                    // set once the registration first converged (refines())
};

class OutlierFilter {
 public:
  virtual ~OutlierFilter() = default;
  virtual std::string name() const = 0;
  // Which error the filter looks at: |Tp - q| or |n . (Tp - q)|.
  virtual DistanceType distance_type() const { return DistanceType::PointToPoint; }
  // Multiplies `weights` (one per error, same size) by this filter's weights; chained filters multiply.
  // `errors` are non-negative distances of the valid matches of this iteration.
  virtual void apply(const Eigen::ArrayXf& errors, OutlierState& state, Eigen::ArrayXf& weights) const = 0;
  // True if the filter changes once the registration converges (coarse to fine): ICP then sets
  // state.refined and goes on, within the same iteration cap, instead of stopping.
  virtual bool refines() const { return false; }
};

// Adds every outlier filter module (RobustOutlierFilter, TrimmedDistOutlierFilter, ...) to the registry.
void register_outlier_filters(Registry<OutlierFilter>& registry);

}  // namespace robicp
