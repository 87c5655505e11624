#pragma once
// Filters that keep points by a test on their coordinates alone (libpointmatcher's semantics: strict bounds).
#include <Eigen/Core>

#include "robicp/filters/data_filter.hpp"

namespace robicp {

// MaxDistDataPointsFilter: keeps |p| < |maxDist| (dim -1) or p[dim] < maxDist (dim 0, 1, 2).
class MaxDistFilter : public DataFilter {
 public:
  MaxDistFilter(int dim = -1, double max_dist = 1);
  static ModuleSpec spec();
  static std::unique_ptr<DataFilter> create(const Params& params);
  std::string name() const override { return "MaxDistDataPointsFilter"; }
  void apply(PointCloud& cloud, Rng& rng) const override;

 private:
  int dim_;
  double max_dist_;
};

// MinDistDataPointsFilter: keeps |p| > |minDist| (dim -1) or p[dim] > minDist (dim 0, 1, 2).
class MinDistFilter : public DataFilter {
 public:
  MinDistFilter(int dim = -1, double min_dist = 1);
  static ModuleSpec spec();
  static std::unique_ptr<DataFilter> create(const Params& params);
  std::string name() const override { return "MinDistDataPointsFilter"; }
  void apply(PointCloud& cloud, Rng& rng) const override;

 private:
  int dim_;
  double min_dist_;
};

// BoundingBoxDataPointsFilter: "inside" is min < p < max on every axis; removes inside or outside points.
class BoundingBoxFilter : public DataFilter {
 public:
  BoundingBoxFilter(Eigen::Vector3d min = -Eigen::Vector3d::Ones(), Eigen::Vector3d max = Eigen::Vector3d::Ones(),
                    bool remove_inside = true);
  static ModuleSpec spec();
  static std::unique_ptr<DataFilter> create(const Params& params);
  std::string name() const override { return "BoundingBoxDataPointsFilter"; }
  void apply(PointCloud& cloud, Rng& rng) const override;

 private:
  Eigen::Vector3d min_, max_;
  bool remove_inside_;
};

// RemoveNaNDataPointsFilter: removes points with a NaN or infinite coordinate, or a NaN normal.
class RemoveNaNFilter : public DataFilter {
 public:
  static ModuleSpec spec();
  static std::unique_ptr<DataFilter> create(const Params& params);
  std::string name() const override { return "RemoveNaNDataPointsFilter"; }
  void apply(PointCloud& cloud, Rng& rng) const override;
};

// IdentityDataPointsFilter: leaves the cloud as it is (a placeholder in configurations).
class IdentityFilter : public DataFilter {
 public:
  static ModuleSpec spec();
  static std::unique_ptr<DataFilter> create(const Params& params);
  std::string name() const override { return "IdentityDataPointsFilter"; }
  void apply(PointCloud&, Rng&) const override {}
};

}  // namespace robicp
