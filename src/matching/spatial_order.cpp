#include <algorithm>
#include <cstdint>
#include <limits>
#include <utility>

#include "tracked_knn.hpp"

namespace robicp {

std::vector<Index> spatial_order(const Matrix3Xf& pts) {
  const Index n = pts.cols();
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::infinity()), hi = -lo;
  for (Index i = 0; i < n; ++i)
    if (pts.col(i).allFinite()) {
      lo = lo.cwiseMin(pts.col(i));
      hi = hi.cwiseMax(pts.col(i));
    }
  const float cell = std::max((hi - lo).maxCoeff() / 1023.f, 1e-6f);
  auto spread = [](std::uint64_t v) {  // bits of v, two zeros between each
    std::uint64_t x = v & 0x3ff;
    x = (x | (x << 16)) & 0x30000ff;
    x = (x | (x << 8)) & 0x300f00f;
    x = (x | (x << 4)) & 0x30c30c3;
    return (x | (x << 2)) & 0x9249249;
  };
  std::vector<std::pair<std::uint64_t, Index>> keyed(static_cast<size_t>(n));
  for (Index i = 0; i < n; ++i) {
    std::uint64_t key = 0;
    if (pts.col(i).allFinite())
      for (int d = 0; d < 3; ++d)
        key |= spread(static_cast<std::uint64_t>(std::clamp((pts(d, i) - lo[d]) / cell, 0.f, 1023.f))) << d;
    keyed[static_cast<size_t>(i)] = {key, i};
  }
  std::sort(keyed.begin(), keyed.end());
  std::vector<Index> order(static_cast<size_t>(n));
  for (size_t j = 0; j < keyed.size(); ++j) order[j] = keyed[j].second;
  return order;
}

}  // namespace robicp
