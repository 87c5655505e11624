#pragma once
// Stage 3: outlier filters map the match errors of one iteration to weights (paper Eq. 3).
#include <Eigen/Core>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "robicp/cloud.hpp"
#include "robicp/registry.hpp"

namespace robicp {

enum class DistanceType { PointToPoint, PointToPlane };

// What a filter reads of the matched pairs beyond their errors (OutlierFilter::match_needs). The pipeline checks
// at prepare time that the clouds carry it (require_normals / require_descriptor).
struct MatchNeeds {
  struct Descriptor {
    std::string name;
    Index rows = -1;  // -1: any
  };
  bool reading_normals = false, reference_normals = false;
  std::vector<Descriptor> reading_descriptors, reference_descriptors;
  bool any() const {
    return reading_normals || reference_normals || !reading_descriptors.empty() || !reference_descriptors.empty();
  }
};

// The matched pairs of one iteration, pair m in the order of the errors. Filled by the loop only when a filter
// of the pipeline has match needs; then every member is set (normals and descriptors the filters need).
struct MatchView {
  const std::vector<int>* reading_ids = nullptr;    // the reading point of pair m, in the loop's order
  const std::vector<int>* reference_ids = nullptr;  // the reference point of pair m
  const Matrix3Xf* reading_normals = nullptr;       // loop order, rotated by the current estimate
  const Matrix3Xf* reference_normals = nullptr;
  const std::map<std::string, Eigen::MatrixXf>* reading_descriptors = nullptr;    // loop order, those needed
  const std::map<std::string, Eigen::MatrixXf>* reference_descriptors = nullptr;  // the filtered reference's
  // The descriptor, or robicp::Error naming `user` if it is not in the view.
  const Eigen::MatrixXf& descriptor(bool of_reading, const std::string& name, const std::string& user) const;
};

// Per-registration state of one filter (reset before each registration; filters themselves are immutable
// so one pipeline can run many registrations at once).
struct OutlierState {
  int iteration = 0;                                       // 0 on the first ICP iteration
  double scale = std::numeric_limits<double>::quiet_NaN(); // e.g. Berg's s, carried across iterations
  std::vector<float> scratch;                              // reusable buffer (medians), avoids allocations
  const Eigen::ArrayXf* point_to_point = nullptr;          // this iteration's |Tp - q|, same order as the errors
  bool refined = false;                                    // set once the registration first converged (refines())
  const MatchView* matches = nullptr;                      // the pairs, if the filter has match needs
};

class OutlierFilter {
 public:
  virtual ~OutlierFilter() = default;
  virtual std::string name() const = 0;
  // Which error the filter looks at: |Tp - q| or |n . (Tp - q)|.
  virtual DistanceType distance_type() const { return DistanceType::PointToPoint; }
  // What apply() reads of the pairs beyond the errors (normals, descriptors): state.matches is set only for a
  // filter with needs, so the others cost nothing more.
  virtual MatchNeeds match_needs() const { return {}; }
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
