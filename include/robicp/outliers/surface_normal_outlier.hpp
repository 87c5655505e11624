#pragma once
// SurfaceNormalOutlierFilter (libpointmatcher's name): hard rejection of the matches whose reading and reference
// normals make an angle above maxAngle in [0, 3.1416] rad [1.57]: w = 1 if n_p . n_q >= cos(maxAngle) for the
// unit normals (the reading's rotated by the current estimate), else 0. Normals are compared with their sign,
// so orient them (OrientNormalsDataPointsFilter). Both clouds need normals: robicp refuses the pipeline at prepare
// time where libpointmatcher, without them, keeps every match.
#include <memory>

#include "robicp/outliers/outlier_filter.hpp"

namespace robicp {

class SurfaceNormalOutlierFilter : public OutlierFilter {
 public:
  explicit SurfaceNormalOutlierFilter(double max_angle);
  static ModuleSpec spec();
  static std::unique_ptr<OutlierFilter> create(const Params& params);
  std::string name() const override { return "SurfaceNormalOutlierFilter"; }
  MatchNeeds match_needs() const override;
  void apply(const Eigen::ArrayXf& errors, OutlierState& state, Eigen::ArrayXf& weights) const override;

 private:
  float min_cos_;  // cos(maxAngle)
};

}  // namespace robicp
