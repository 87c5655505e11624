// VoxelMap's exact kNN: the query's block (of block^3 voxels), then shells of blocks around it (Chebyshev distance
// r = 1, 2, ...), each skipped when its box is provably farther than the k-th point found, until a whole shell is.
#include <algorithm>
#include <cmath>

#include "robicp/mapping/voxel_map.hpp"
#include "voxel_index.hpp"

namespace robicp::mapping {

namespace {
constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr double kDistanceRounding = 1e-6;          // relative error of a float squared distance, with margin
}  // namespace

class VoxelMap::Search {
 public:
  Search(const VoxelMap& map, const float* q, int k, int* ids, float* d2, float bound)
      : m_(map), q_(q), k_(k), ids_(ids), d2_(d2), size_(map.cell_ * map.block_) {
    std::fill_n(ids_, k_, -1);
    std::fill_n(d2_, k_, bound);
    update_limit();
    for (int a = 0; a < 3; ++a) {
      const double p = static_cast<double>(q[a]) + m_.origin_[a];  // the query in the world, exactly
      world_[a] = p;
      c_[a] = voxel_coordinate(p, size_);
      lo_[a] = p - static_cast<double>(c_[a]) * size_;  // to its block's lower face
      hi_[a] = size_ - lo_[a];                          // to its upper face
    }
  }

  // Fills the answer; returns the number found.
  int run() {
    if (!(std::isfinite(q_[0]) && std::isfinite(q_[1]) && std::isfinite(q_[2]))) return finish();
    const double nearest_face = std::min({lo_[0], hi_[0], lo_[1], hi_[1], lo_[2], hi_[2]});
    for (std::int64_t r = 0;; ++r) {
      // Every point of a block r or more away is at least (r - 1) size + nearest_face from the query.
      const double shell_gap = static_cast<double>(r - 1) * size_ + nearest_face;
      if (r > 0 && shell_gap * shell_gap >= limit2_) break;
      const double cube = static_cast<double>(2 * r + 1);
      if (cube * cube * cube > static_cast<double>(m_.block_xyz_.size() / 3)) {  // more blocks ahead than the map has
        every_block_from(r);
        break;
      }
      shell(r);
    }
    return finish();
  }

 private:
  // limit2_: no point of a voxel whose box is that far (squared) can beat the k-th found, the float rounding of
  // the points (slack) and of their distances aside: (gap - slack)^2 (1 - rounding) >= k-th.
  void update_limit() {
    const double reach = std::sqrt(static_cast<double>(d2_[k_ - 1]) / (1 - kDistanceRounding)) + m_.slack_;
    limit2_ = reach * reach;
  }
  // The gap along one axis between the query and the voxel `offset` voxels away.
  double gap(int a, std::int64_t offset) const {
    if (offset > 0) return static_cast<double>(offset - 1) * size_ + hi_[a];
    if (offset < 0) return static_cast<double>(-offset - 1) * size_ + lo_[a];
    return 0;
  }
  double gap2(int a, std::int64_t offset) const {
    const double g = gap(a, offset);
    return g * g;
  }
  void visit(std::int64_t dx, std::int64_t dy, std::int64_t dz) {
    const int b = m_.block_index_->find(packed_voxel(c_[0] + dx, c_[1] + dy, c_[2] + dz));
    if (b >= 0) scan(b);
  }
  // The blocks at Chebyshev distance exactly r whose box is within the limit, pruned axis by axis.
  void shell(std::int64_t r) {
    for (std::int64_t dx = -r; dx <= r; ++dx) {
      const double gx2 = gap2(0, dx);
      if (gx2 >= limit2_) continue;
      for (std::int64_t dy = -r; dy <= r; ++dy) {
        const double gxy2 = gx2 + gap2(1, dy);
        if (gxy2 >= limit2_) continue;
        const bool side = dx == -r || dx == r || dy == -r || dy == r;
        const std::int64_t step = side || r == 0 ? 1 : 2 * r;  // inside the side faces: only the two caps
        for (std::int64_t dz = -r; dz <= r; dz += step)
          if (gxy2 + gap2(2, dz) < limit2_) visit(dx, dy, dz);
      }
    }
  }
  // Every block of the map at Chebyshev distance r or more.
  void every_block_from(std::int64_t r) {
    for (size_t b = 0; 3 * b < m_.block_xyz_.size(); ++b) {
      const std::int64_t* xyz = m_.block_xyz_.data() + 3 * b;
      const std::int64_t dx = xyz[0] - c_[0], dy = xyz[1] - c_[1], dz = xyz[2] - c_[2];
      if (std::max({std::abs(dx), std::abs(dy), std::abs(dz)}) < r) continue;  // visited
      if (gap2(0, dx) + gap2(1, dy) + gap2(2, dz) < limit2_) scan(static_cast<int>(b));
    }
  }
  // The squared gap between the query and voxel coordinate c's slab along axis a.
  double cell_gap2(int a, std::int64_t c) const {
    const double lo = static_cast<double>(c) * m_.cell_;
    const double g = std::max({0.0, lo - world_[a], world_[a] - (lo + m_.cell_)});
    return g * g;
  }
  // Block b's points, voxel by voxel, each voxel skipped when its box is beyond the limit.
  void scan(int b) {
    const int end = m_.start_[static_cast<size_t>(b) + 1];
    for (int c = m_.start_[static_cast<size_t>(b)]; c < end; ++c) {
      const Cell& cell = m_.cells_[static_cast<size_t>(c)];
      if (cell_gap2(0, cell.x) + cell_gap2(1, cell.y) + cell_gap2(2, cell.z) >= limit2_) continue;
      for (int j = cell.begin; j < cell.end; ++j) {
        const float* p = m_.packed_.col(j).data();
        const float dx = p[0] - q_[0], dy = p[1] - q_[1], dz = p[2] - q_[2];
        offer(dx * dx + dy * dy + dz * dz, m_.packed_id_[static_cast<size_t>(j)]);  // (dx^2 + dy^2) + dz^2, as the tree's
      }
      update_limit();
    }
  }
  // Keeps the k closest, sorted, a new one after equal ones (as the kd-tree's lists).
  void offer(float dist, int id) {
    if (!(dist < d2_[k_ - 1])) return;
    int i = k_ - 1;
    for (; i > 0 && d2_[i - 1] > dist; --i) {
      d2_[i] = d2_[i - 1];
      ids_[i] = ids_[i - 1];
    }
    d2_[i] = dist;
    ids_[i] = id;
  }
  int finish() {
    int found = 0;
    for (int j = 0; j < k_; ++j) {
      if (ids_[j] < 0) d2_[j] = kInf;
      else ++found;
    }
    return found;
  }
  const VoxelMap& m_;
  const float* q_;
  int k_;
  int* ids_;
  float* d2_;
  double size_;           // of a block, m
  double world_[3];       // the query in the world
  std::int64_t c_[3];     // the query's block
  double lo_[3], hi_[3];  // distances to its faces
  double limit2_ = 0;     // squared box distance from which a voxel cannot hold a better point
};

int VoxelMap::knn(const float* query, int k, int* ids, float* dists2, float max_dist2) const {
  if (k <= 0) return 0;
  return Search(*this, query, k, ids, dists2, max_dist2).run();
}

void VoxelMap::knn_packet(int count, const float* const* queries, int k, int* const* ids, float* const* dists2,
                          const float* max_dist2, float* const* xyz) const {
  count = std::clamp(count, 0, kPacket);
  for (int l = 0; l < count; ++l) {
    knn(queries[l], k, ids[l], dists2[l], max_dist2[l]);
    if (xyz == nullptr) continue;
    for (int j = 0; j < k; ++j)
      for (int d = 0; d < 3; ++d) xyz[l][d * k + j] = ids[l][j] < 0 ? kInf : local_(d, ids[l][j]);
  }
}

}  // namespace robicp::mapping
