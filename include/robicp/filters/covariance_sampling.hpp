#pragma once
// CovarianceSamplingDataPointsFilter: covariance sampling (Gelfand et al. 2003, after libpointmatcher's
// DataPointsFilters/CovarianceSampling): keeps the nbSample points that best constrain all six degrees of
// freedom of point-to-plane ICP, each pick taken from the top of the list of the least constrained eigenvector
// of the 6x6 covariance. Needs normals.
#include "robicp/filters/data_filter.hpp"

namespace robicp {

enum class TorqueNorm {
  None = 0,     // L = 1
  Average = 1,  // L = mean distance of the points to their centroid (scale-independent torques)
  Max = 2       // L = half the largest side of the bounding box
};

class CovarianceSamplingFilter : public DataFilter {
 public:
  explicit CovarianceSamplingFilter(Index nb_sample = 5000, TorqueNorm norm = TorqueNorm::Average)
      : nb_sample_(nb_sample), norm_(norm) {}
  static ModuleSpec spec();
  static std::unique_ptr<DataFilter> create(const Params& params);
  std::string name() const override { return "CovarianceSamplingDataPointsFilter"; }
  void apply(PointCloud& cloud, Rng& rng) const override;

 private:
  Index nb_sample_;
  TorqueNorm norm_;
};

}  // namespace robicp
