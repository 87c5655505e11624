#pragma once
// VoxelGridDataPointsFilter: one point per occupied voxel. Voxels are counted from the cloud's minimum corner
// (libpointmatcher). Output order is that of each voxel's first point, so the result is deterministic.
#include <Eigen/Core>

#include "robicp/filters/data_filter.hpp"

namespace robicp {

struct VoxelGridOptions {
  Eigen::Vector3d size{1, 1, 1};           // vSizeX, vSizeY, vSizeZ (m)
  bool use_centroid = true;                 // the points' centroid, else the voxel's centre
  bool average_existing_descriptors = true; // average normals (re-normalised) and descriptors, else the first's
};

class VoxelGridFilter : public DataFilter {
 public:
  explicit VoxelGridFilter(VoxelGridOptions options = {});
  static ModuleSpec spec();
  static std::unique_ptr<DataFilter> create(const Params& params);
  std::string name() const override { return "VoxelGridDataPointsFilter"; }
  void apply(PointCloud& cloud, Rng& rng) const override;

 private:
  VoxelGridOptions o_;
};

}  // namespace robicp
