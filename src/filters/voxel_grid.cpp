#include "robicp/filters/voxel_grid.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include "robicp/error.hpp"

namespace robicp {

namespace {

using Key = std::array<std::int64_t, 3>;

// Points grouped by voxel: group g holds members[begin[g] .. begin[g + 1]), in increasing index, and groups
// are ordered by their first point (libpointmatcher puts each voxel where its first point was).
struct Groups {
  std::vector<Index> members;
  std::vector<size_t> begin;
  Index count() const { return static_cast<Index>(begin.size()) - 1; }
  Index first(Index g) const { return members[begin[g]]; }
};

// Voxel of each point, counted from the minimum corner: floor(x / size - min / size), as libpointmatcher.
std::vector<Key> voxel_keys(const Matrix3Xf& pts, const Eigen::Vector3d& size, const Eigen::Vector3d& lo) {
  std::vector<Key> keys(pts.cols());
  for (Index i = 0; i < pts.cols(); ++i)
    for (int a = 0; a < 3; ++a) {
      const double v = std::floor(pts(a, i) / size[a] - lo[a] / size[a]);
      if (!(v < 0x1p62)) throw Error("VoxelGridDataPointsFilter: voxels too small for the cloud's extent");
      keys[i][a] = static_cast<std::int64_t>(v);
    }
  return keys;
}

std::uint64_t hash_key(const Key& k) {
  std::uint64_t h = static_cast<std::uint64_t>(k[0]) * 0x9E3779B97F4A7C15ull;
  h ^= static_cast<std::uint64_t>(k[1]) * 0xC2B2AE3D27D4EB4Full;
  h ^= static_cast<std::uint64_t>(k[2]) * 0x165667B19E3779F9ull;
  return h ^ (h >> 29);
}

// Groups in order of first appearance through an open-addressing table of the keys, then a counting sort of
// the points by group: O(n), no comparison sort.
Groups group(const std::vector<Key>& keys) {
  const size_t n = keys.size();
  size_t cap = 16;
  while (cap < 2 * n) cap *= 2;
  std::vector<Index> slot(cap, -1);  // group id of the key hashed there
  std::vector<Index> of(n);          // group of point i
  std::vector<Index> firsts;         // first point of each group
  for (size_t i = 0; i < n; ++i) {
    size_t h = hash_key(keys[i]) & (cap - 1);
    while (slot[h] >= 0 && keys[static_cast<size_t>(firsts[static_cast<size_t>(slot[h])])] != keys[i])
      h = (h + 1) & (cap - 1);
    if (slot[h] < 0) {
      slot[h] = static_cast<Index>(firsts.size());
      firsts.push_back(static_cast<Index>(i));
    }
    of[i] = slot[h];
  }
  Groups g;
  g.begin.assign(firsts.size() + 1, 0);
  for (size_t i = 0; i < n; ++i) ++g.begin[static_cast<size_t>(of[i]) + 1];
  for (size_t c = 0; c < firsts.size(); ++c) g.begin[c + 1] += g.begin[c];
  std::vector<size_t> next(g.begin.begin(), g.begin.end() - 1);
  g.members.resize(n);
  for (size_t i = 0; i < n; ++i) g.members[next[static_cast<size_t>(of[i])]++] = static_cast<Index>(i);
  return g;
}

// One column per group: the members' mean (summed in double) or the first member's column.
template <class M>
M reduce(const M& m, const Groups& g, bool average) {
  M out(m.rows(), g.count());
  Eigen::Matrix<double, M::RowsAtCompileTime, 1> sum(m.rows());  // one buffer for every group
  for (Index c = 0; c < g.count(); ++c) {
    if (!average) {
      out.col(c) = m.col(g.first(c));
      continue;
    }
    sum.setZero();
    for (size_t j = g.begin[c]; j < g.begin[c + 1]; ++j) sum += m.col(g.members[j]).template cast<double>();
    out.col(c) = (sum / static_cast<double>(g.begin[c + 1] - g.begin[c])).template cast<float>();
  }
  return out;
}

// Centre of each group's voxel (useCentroid: 0).
Matrix3Xf centres(const std::vector<Key>& keys, const Groups& g, const Eigen::Vector3d& size, const Eigen::Vector3d& lo) {
  Matrix3Xf out(3, g.count());
  for (Index c = 0; c < g.count(); ++c)
    for (int a = 0; a < 3; ++a)
      out(a, c) = static_cast<float>(lo[a] + (static_cast<double>(keys[g.first(c)][a]) + 0.5) * size[a]);
  return out;
}

// A mean of unit normals is shorter than 1; zero (opposite normals) stays zero; lone points stay bit-exact.
void normalise(Matrix3Xf& normals, const Groups& g) {
  for (Index c = 0; c < normals.cols(); ++c) {
    const float len = normals.col(c).norm();
    if (g.begin[c + 1] - g.begin[c] > 1 && len > 0) normals.col(c) /= len;
  }
}

}  // namespace

VoxelGridFilter::VoxelGridFilter(VoxelGridOptions options) : o_(options) {}

void VoxelGridFilter::apply(PointCloud& cloud, Rng&) const {
  if (cloud.empty()) return;
  if (cloud.count_non_finite() > 0)
    throw Error("VoxelGridDataPointsFilter: the cloud has NaN or infinite points; put RemoveNaNDataPointsFilter first");
  const Eigen::Vector3d lo = cloud.points.rowwise().minCoeff().cast<double>();
  const std::vector<Key> keys = voxel_keys(cloud.points, o_.size, lo);
  const Groups g = group(keys);
  const bool avg = o_.average_existing_descriptors;
  if (cloud.has_normals()) {
    cloud.normals = reduce(cloud.normals, g, avg);
    if (avg) normalise(cloud.normals, g);
  }
  for (auto& [name, d] : cloud.descriptors) d = reduce(d, g, avg);
  cloud.points = o_.use_centroid ? reduce(cloud.points, g, true) : centres(keys, g, o_.size, lo);
}

ModuleSpec VoxelGridFilter::spec() {
  constexpr double inf = std::numeric_limits<double>::infinity();
  return {"VoxelGridDataPointsFilter",
          "Subsampling: one point per voxel, the centroid of its points or the voxel's centre",
          {double_param("vSizeX", 1, "voxel size along x (m)", 0.001, inf),
           double_param("vSizeY", 1, "voxel size along y (m)", 0.001, inf),
           double_param("vSizeZ", 1, "voxel size along z (m)", 0.001, inf),
           bool_param("useCentroid", true, "use the points' centroid (1) or the voxel's centre (0)"),
           bool_param("averageExistingDescriptors", true, "average normals and descriptors (1) or keep the first's")}};
}

std::unique_ptr<DataFilter> VoxelGridFilter::create(const Params& p) {
  VoxelGridOptions o;
  o.size = {p.get_double("vSizeX"), p.get_double("vSizeY"), p.get_double("vSizeZ")};
  o.use_centroid = p.get_bool("useCentroid");
  o.average_existing_descriptors = p.get_bool("averageExistingDescriptors");
  return std::make_unique<VoxelGridFilter>(o);
}

}  // namespace robicp
