#pragma once
// OctreeGridDataPointsFilter: one point per non-empty leaf of an octree of the cloud (libpointmatcher's
// DataPointsFilters/OctreeGrid), in the depth-first order of the leaves.
#include <cstddef>

#include "robicp/filters/data_filter.hpp"

namespace robicp {

enum class OctreeSampling {
  First = 0,     // the leaf's first point (lowest index)
  Random = 1,    // a point of the leaf, uniformly (drawn from the chain's Rng)
  Centroid = 2,  // the mean of the leaf's points, normals (re-normalised) and descriptors
  Medoid = 3     // the leaf's point nearest that mean
};

struct OctreeGridOptions {
  bool build_parallel = true;  // buildParallel: accepted; the build is one linear pass per level, in one thread
  size_t max_points = 1;       // maxPointByNode: a node with at most this many points is a leaf
  double max_size = 0;         // maxSizeByNode: a node with a side at most this (m) is a leaf
  OctreeSampling sampling = OctreeSampling::First;
};

class OctreeGridFilter : public DataFilter {
 public:
  explicit OctreeGridFilter(OctreeGridOptions options = {}) : o_(options) {}
  static ModuleSpec spec();
  static std::unique_ptr<DataFilter> create(const Params& params);
  std::string name() const override { return "OctreeGridDataPointsFilter"; }
  void apply(PointCloud& cloud, Rng& rng) const override;

 private:
  OctreeGridOptions o_;
};

}  // namespace robicp
