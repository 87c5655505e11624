#pragma once
// The arrays a FlatTree points to, built from nanoflann's kd-tree over a cloud (KdTree's state).
#include <vector>

#include "flat_tree.hpp"
#include "robicp/cloud.hpp"

namespace robicp::detail {

struct FlatTreeStorage {
  FlatTreeStorage(const Matrix3Xf& points, int leaf_size);
  FlatTreeStorage(const FlatTreeStorage&) = delete;
  FlatTreeStorage& operator=(const FlatTreeStorage&) = delete;

  std::vector<int> original;  // slot -> caller's id
  std::vector<FlatTree::Node> nodes;
  std::vector<float> x, y, z;   // coordinates by slot, padded with NaN to a whole block past the end
  std::vector<float> leaf_box;  // per leaf, in node order: its points' lo x, y, z, hi x, y, z
  FlatTree view;                // over the arrays above
};

}  // namespace robicp::detail
