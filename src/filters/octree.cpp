#include "octree.hpp"

#include <algorithm>
#include <array>
#include <limits>

namespace robicp {

namespace {

class Builder {
 public:
  Builder(const Matrix3Xf& pts, size_t max_points, float max_size, OctreeLeaves& out)
      : pts_(pts), max_points_(max_points), max_size_(max_size), out_(out), scratch_(out.ids.size()) {}

  // Splits ids[b, e), the points of the cube (centre, half-side radius), recording its leaves in order.
  void split(size_t b, size_t e, const Eigen::Vector3f& centre, float radius) {
    if (b == e) return;  // an empty cell: libpointmatcher keeps it as a leaf that samples nothing
    // The side test is negated so that a NaN extent stops too; a shrinking radius ends at 0 in any case.
    if (e - b <= max_points_ || !(2 * radius > max_size_) || coincide(b, e)) {
      out_.begin.push_back(b);
      return;
    }
    std::array<size_t, 9> start{};  // a stable counting sort by child keeps each leaf's ids increasing
    for (size_t i = b; i < e; ++i) ++start[child(out_.ids[i], centre) + 1];
    for (int c = 0; c < 8; ++c) start[c + 1] += start[c];
    std::array<size_t, 8> next;
    for (int c = 0; c < 8; ++c) next[c] = b + start[c];
    for (size_t i = b; i < e; ++i) scratch_[next[child(out_.ids[i], centre)]++] = out_.ids[i];
    std::copy(scratch_.begin() + b, scratch_.begin() + e, out_.ids.begin() + b);
    for (int c = 0; c < 8; ++c) {
      Eigen::Vector3f sub = centre;
      for (int a = 0; a < 3; ++a) sub[a] += ((c >> a) & 1 ? 0.5f : -0.5f) * radius;
      split(b + start[c], b + start[c + 1], sub, radius * 0.5f);
    }
  }

 private:
  int child(Index i, const Eigen::Vector3f& centre) const {
    return int(pts_(0, i) > centre[0]) | int(pts_(1, i) > centre[1]) << 1 | int(pts_(2, i) > centre[2]) << 2;
  }
  bool coincide(size_t b, size_t e) const {
    const auto first = pts_.col(out_.ids[b]);
    for (size_t i = b + 1; i < e; ++i)
      if (pts_.col(out_.ids[i]) != first) return false;
    return true;
  }

  const Matrix3Xf& pts_;
  size_t max_points_;
  float max_size_;
  OctreeLeaves& out_;
  std::vector<Index> scratch_;
};

}  // namespace

OctreeLeaves octree_leaves(const Matrix3Xf& points, size_t max_points, float max_size) {
  OctreeLeaves out;
  out.ids.resize(static_cast<size_t>(points.cols()));
  for (size_t i = 0; i < out.ids.size(); ++i) out.ids[i] = static_cast<Index>(i);
  if (!out.ids.empty()) {
    // The box of the finite points: a NaN corner would send every point down one path.
    Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::infinity()), hi = -lo;
    for (Index i = 0; i < points.cols(); ++i)
      if (points.col(i).allFinite()) lo = lo.cwiseMin(points.col(i)), hi = hi.cwiseMax(points.col(i));
    if (!(lo.array() <= hi.array()).all()) lo = hi = Eigen::Vector3f::Zero();
    const Eigen::Vector3f extent = hi - lo;
    Builder(points, max_points, max_size, out).split(0, out.ids.size(), lo + extent * 0.5f, extent.maxCoeff() * 0.5f);
  }
  out.begin.push_back(out.ids.size());
  return out;
}

}  // namespace robicp
