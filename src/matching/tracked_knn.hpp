#pragma once
// Exact kNN of query points that move a little between ICP iterations.
//
// Each query keeps its k + extra nearest reference points from its last tree search and the position it was
// searched at. While it has moved by d, every point outside that set is still at least (D_out - d) away,
// D_out being the last tracked distance: if the k closest members (new distances) are closer than any
// outsider can be, they are the k nearest (triangle inequality) and the tree is skipped. More extra
// neighbours widen that margin at the price of a slightly longer search.
// Late iterations move by millimetres, so most queries skip the tree.
#include <limits>
#include <vector>

#include "robicp/matching/neighbour_search.hpp"

namespace robicp {

// An order of the points in which consecutive ones are close (Morton order on a 1024^3 grid over their box).
// TrackedKnn searches consecutive queries together, so queries in this order share most of their tree walk.
std::vector<Index> spatial_order(const Matrix3Xf& points);

class TrackedKnn {
 public:
  TrackedKnn(const NeighbourSearch& tree, int k, float max_dist = std::numeric_limits<float>::infinity(), int extra = 1);

  // New positions of the queries (same count every call; the first call searches all of them).
  void update(const Matrix3Xf& queries);

  int k() const { return k_; }
  // The k matches of query i, closest first; id -1 (distance inf) where fewer were found within max_dist.
  const int* ids(Index i) const { return ids_.data() + i * k_; }
  const float* dists2(Index i) const { return dists2_.data() + i * k_; }
  // How many queries the last update sent to the tree.
  Index searched() const { return searched_; }

 private:
  static constexpr Index kChunk = 2048;  // queries per chunk of an update (a multiple of the packet size)
  struct ThreeOfFour;  // the paper's k = 3 skip test's verdicts for up to 4 consecutive queries
  // Updates queries [begin, end); returns how many it searched.
  Index update_range(const Matrix3Xf& queries, Index begin, Index end, bool first);
  // The skip test of query i, whose chunk ends at `end` (tests read no query of another chunk).
  bool reuse(const Matrix3Xf& queries, Index i, Index end, ThreeOfFour& three, float& bound);
  void test_three_of_four(const Matrix3Xf& queries, Index i, Index end, ThreeOfFour& out) const;
  int sorted_members(const float* q, Index i, int* ids, float* d2) const;
  bool accept(Index i, const int* ids, const float* d2, int members, float outsider_min, float& bound);
  void write_answer(Index i, const int* ids, const float* d2, int have);
  // Searches the `count` queries `which` (bounds: squared) as one packet; count is reset to 0. Returns count.
  int search(const Matrix3Xf& queries, const Index* which, const float* bounds, int& count);

  const NeighbourSearch& tree_;
  int k_;                           // matches kept
  int tracked_;                     // neighbours tracked per query: k + extra
  float max_dist_;
  Matrix3Xf anchors_;               // where each query was last searched
  std::vector<int> tracked_ids_;    // tracked_ per query, closest first, at the anchor
  std::vector<float> tracked_d_;    // their distances (not squared) at the anchor
  std::vector<float> tracked_xyz_;  // their coordinates: tracked_ x, then y, then z per query (inf where no member)
  std::vector<int> ids_;            // k per query: the current answer
  std::vector<float> dists2_;
  std::vector<Index> chunk_searched_;  // per chunk, the last update's searches
  Index searched_ = 0;
};

}  // namespace robicp
