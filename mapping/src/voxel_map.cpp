#include "robicp/mapping/voxel_map.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>

#include "robicp/error.hpp"
#include "voxel_index.hpp"

namespace robicp::mapping {

VoxelMap::VoxelMap(double cell, int capacity, int block)
    : cell_(cell), capacity_(capacity), index_(new VoxelIndex), block_(block), block_index_(new VoxelIndex) {
  if (!(cell > 0) || capacity < 1 || block < 1) throw Error("voxel map: cell must be > 0, capacity and block >= 1");
}

namespace {
std::int64_t floor_div(std::int64_t x, std::int64_t d) { return x >= 0 ? x / d : -((-x + d - 1) / d); }
}  // namespace

VoxelMap::~VoxelMap() = default;

int VoxelMap::voxel_for(std::int64_t x, std::int64_t y, std::int64_t z) {
  const std::int64_t key = packed_voxel(x, y, z);
  int v = index_->find(key);
  if (v >= 0) return v;
  if (free_voxels_.empty()) {
    v = static_cast<int>(voxel_.size());
    voxel_.emplace_back();
  } else {
    v = free_voxels_.back();  // its members' storage is reused
    free_voxels_.pop_back();
  }
  Voxel& vox = voxel_[static_cast<size_t>(v)];
  vox.x = x, vox.y = y, vox.z = z;
  index_->insert(key, v);
  ++live_voxels_;
  return v;
}

Index VoxelMap::add_scan(const PointCloud& world, const std::vector<Index>& order) {
  if (!world.has_normals() && !world.empty()) throw Error("voxel map: scans need normals");
  Index kept = 0;
  for (const Index i : order) {
    const auto p = world.points.col(i);
    if (!p.allFinite()) continue;
    const std::int64_t x = voxel_coordinate(p.x(), cell_), y = voxel_coordinate(p.y(), cell_),
                       z = voxel_coordinate(p.z(), cell_);
    const int found = index_->find(packed_voxel(x, y, z));
    if (found >= 0 && static_cast<int>(voxel_[static_cast<size_t>(found)].members.size()) >= capacity_) continue;
    const int v = found >= 0 ? found : voxel_for(x, y, z);
    Voxel& vox = voxel_[static_cast<size_t>(v)];
    point_voxel_.push_back(v);
    point_slot_.push_back(static_cast<int>(vox.members.size()));
    vox.members.push_back(static_cast<std::int64_t>(point_voxel_.size()) - 1 + dropped_);  // its serial number
    for (int d = 0; d < 3; ++d) world_.push_back(p[d]);
    for (int d = 0; d < 3; ++d) normals_.push_back(world.normals(d, i));
    ++kept;
  }
  scan_sizes_.push_back(kept);
  return kept;
}

void VoxelMap::remove_point(Index slot) {
  const int v = point_voxel_[static_cast<size_t>(slot)];
  std::vector<std::int64_t>& m = voxel_[static_cast<size_t>(v)].members;
  const int at = point_slot_[static_cast<size_t>(slot)];
  const std::int64_t last = m.back();  // the voxel's last member takes the freed place
  m[static_cast<size_t>(at)] = last;
  point_slot_[static_cast<size_t>(last - dropped_)] = at;
  m.pop_back();
  if (!m.empty()) return;
  const Voxel& vox = voxel_[static_cast<size_t>(v)];
  index_->erase(packed_voxel(vox.x, vox.y, vox.z));
  free_voxels_.push_back(v);
  --live_voxels_;
}

void VoxelMap::drop_oldest_scan() {
  if (scan_sizes_.empty()) return;
  const Index n = scan_sizes_.front();
  scan_sizes_.pop_front();
  for (Index s = head_; s < head_ + n; ++s) remove_point(s);
  head_ += n;
  if (head_ > size()) compact();  // the dropped slots outnumber the live ones: amortised O(1) per point
}

void VoxelMap::compact() {
  auto drop_front = [](auto& v, Index n) { v.erase(v.begin(), v.begin() + n); };
  drop_front(world_, 3 * head_);
  drop_front(normals_, 3 * head_);
  drop_front(point_voxel_, head_);
  drop_front(point_slot_, head_);
  dropped_ += head_;
  head_ = 0;
}

void VoxelMap::set_origin(const Eigen::Vector3d& origin) {
  origin_ = origin;
  local_ = centred_on(world_points(), origin);
  // The blocks of the live voxels, their point counts, then each voxel's first place in its block.
  block_index_ = std::make_unique<VoxelIndex>();
  block_xyz_.clear();
  std::vector<int> block_of(voxel_.size(), -1), count, voxels_in;
  for (size_t v = 0; v < voxel_.size(); ++v) {
    if (voxel_[v].members.empty()) continue;
    const std::int64_t b[3] = {floor_div(voxel_[v].x, block_), floor_div(voxel_[v].y, block_), floor_div(voxel_[v].z, block_)};
    const std::int64_t key = packed_voxel(b[0], b[1], b[2]);
    int at = block_index_->find(key);
    if (at < 0) {
      at = static_cast<int>(count.size());
      block_index_->insert(key, at);
      block_xyz_.insert(block_xyz_.end(), b, b + 3);
      count.push_back(0);
      voxels_in.push_back(0);
    }
    block_of[v] = at;
    count[static_cast<size_t>(at)] += static_cast<int>(voxel_[v].members.size());
    ++voxels_in[static_cast<size_t>(at)];
  }
  // Blocks one after the other: their voxels (start_), and their points from `first` on.
  const size_t blocks = count.size();
  start_.assign(blocks + 1, 0);
  std::vector<int> first(blocks + 1, 0);
  for (size_t b = 0; b < blocks; ++b) start_[b + 1] = start_[b] + voxels_in[b], first[b + 1] = first[b] + count[b];
  cells_.resize(static_cast<size_t>(start_[blocks]));
  std::vector<int> next_cell(start_.begin(), start_.end() - 1), voxel_start(voxel_.size(), 0);
  for (size_t v = 0; v < voxel_.size(); ++v) {
    if (block_of[v] < 0) continue;
    const size_t b = static_cast<size_t>(block_of[v]);
    const int n = static_cast<int>(voxel_[v].members.size());
    voxel_start[v] = first[b];
    cells_[static_cast<size_t>(next_cell[b]++)] = {voxel_[v].x, voxel_[v].y, voxel_[v].z, first[b], first[b] + n};
    first[b] += n;
  }
  packed_.resize(3, size());
  packed_id_.resize(static_cast<size_t>(size()));
  for (Index i = 0; i < size(); ++i) {  // a point's place: its voxel's first place plus its place among the members
    const size_t slot = static_cast<size_t>(head_ + i);
    const int at = voxel_start[static_cast<size_t>(point_voxel_[slot])] + point_slot_[slot];
    packed_.col(at) = local_.col(i);
    packed_id_[static_cast<size_t>(at)] = static_cast<int>(i);
  }
  const double largest = local_.size() > 0 ? static_cast<double>(local_.cwiseAbs().maxCoeff()) : 0.0;
  // Each coordinate was rounded once to float (half an ulp, < FLT_EPSILON |x|); 4x that covers the three.
  slack_ = 4 * FLT_EPSILON * (largest + cell_);
}

float VoxelMap::bound_of(const float* q, const int* ids, int n, float cap) const {
  return bound_of_points(local_, q, ids, n, cap);
}

}  // namespace robicp::mapping
