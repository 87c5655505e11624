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
}

std::int64_t LocalMap::cell_of(const Eigen::Vector3f& p) const {
  // 21 bits per axis: +-1e6 cells, i.e. +-200 km at 0.2 m.
  auto q = [&](float v) { return static_cast<std::int64_t>(std::floor(v / options_.cell)) & 0x1FFFFF; };
  return (q(p.x()) << 42) | (q(p.y()) << 21) | q(p.z());
}

void LocalMap::add(const PointCloud& scan, const Eigen::Isometry3d& pose) {
  if (!scan.has_normals()) throw Error("map: scans need normals (SurfaceNormalDataPointsFilter with keepNormals)");
  const int cap = std::max(1, static_cast<int>(options_.max_density * std::pow(options_.cell, 3)));
  std::vector<Index> order(static_cast<size_t>(scan.size()));
  std::iota(order.begin(), order.end(), Index{0});
  Rng rng(derive_seed(seed_, added_++));
  for (size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[rng.next() % i]);  // random decimation
  Block b;
  b.position = pose.translation();
  std::vector<Index> kept;
  for (Index i : order) {
    if (!scan.points.col(i).allFinite()) continue;
    const std::int64_t c = cell_of(scan.points.col(i));
    int& n = occupancy_[c];
    if (n >= cap) continue;
    ++n;
    kept.push_back(i);
    b.cells.push_back(c);
  }
  b.points.points = scan.points;
  b.points.normals = scan.normals;  // descriptors are not kept in the map
  b.points.select(kept);
  points_ += b.points.size();
  blocks_.push_back(std::move(b));
  while (!blocks_.empty() && options_.scans > 0 && static_cast<int>(blocks_.size()) > options_.scans) drop_oldest();
  while (blocks_.size() > 1 && options_.distance > 0 &&
         (blocks_.front().position - blocks_.back().position).norm() > options_.distance)
    drop_oldest();
}

void LocalMap::drop_oldest() {
  const Block& b = blocks_.front();
  for (std::int64_t c : b.cells)
    if (--occupancy_[c] == 0) occupancy_.erase(c);
  points_ -= b.points.size();
  blocks_.pop_front();
}

PointCloud LocalMap::cloud() const {
  PointCloud out;
  out.points.resize(3, points_);
  out.normals.resize(3, points_);
  Index at = 0;
  for (const Block& b : blocks_) {
    out.points.middleCols(at, b.points.size()) = b.points.points;
    out.normals.middleCols(at, b.points.size()) = b.points.normals;
    at += b.points.size();
  }
  return out;
}

}  // namespace robicp::mapping
