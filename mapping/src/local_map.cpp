#include "robicp/mapping/local_map.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "robicp/error.hpp"
#include "robicp/util/random.hpp"

namespace robicp::mapping {

LocalMap::LocalMap(WindowOptions options, std::uint64_t seed) : options_(options), seed_(seed) {
  if (options_.scans < 0 || options_.distance < 0) throw Error("map window: scans and distance must be >= 0");
  if (!(options_.max_density > 0) || !(options_.cell > 0)) throw Error("map window: max_density and cell must be > 0");
  const int capacity = std::max(1, static_cast<int>(options_.max_density * std::pow(options_.cell, 3)));
  voxels_ = std::make_shared<VoxelMap>(options_.cell, capacity);
}

void LocalMap::add(const PointCloud& scan, const Eigen::Isometry3d& pose) {
  if (!scan.has_normals()) throw Error("map: scans need normals (SurfaceNormalDataPointsFilter with keepNormals)");
  std::vector<Index> order(static_cast<size_t>(scan.size()));
  std::iota(order.begin(), order.end(), Index{0});
  Rng rng(derive_seed(seed_, added_++));
  for (size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[rng.next() % i]);  // random decimation
  voxels_->add_scan(scan, order);  // descriptors are not kept in the map
  positions_.push_back(pose.translation());
  auto drop_oldest = [this] {
    voxels_->drop_oldest_scan();
    positions_.pop_front();
  };
  while (!positions_.empty() && options_.scans > 0 && static_cast<int>(positions_.size()) > options_.scans) drop_oldest();
  while (positions_.size() > 1 && options_.distance > 0 && (positions_.front() - positions_.back()).norm() > options_.distance)
    drop_oldest();
}

PointCloud LocalMap::cloud() const {
  PointCloud out;
  out.points = voxels_->world_points();
  out.normals = voxels_->normals();
  return out;
}

LocalMap::Centred LocalMap::centred() {
  // The origin index_reference would give this cloud: its centroid.
  voxels_->set_origin(finite_centroid(voxels_->world_points()));
  Centred c;
  c.cloud.points = voxels_->local_points();
  c.cloud.normals = voxels_->normals();
  c.origin = voxels_->origin();
  c.search = voxels_;
  return c;
}

}  // namespace robicp::mapping
