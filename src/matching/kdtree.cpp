#include "robicp/matching/kdtree.hpp"

#include <algorithm>
#include <atomic>

#include "flat_tree_storage.hpp"
#include "util/parallel.hpp"

namespace robicp {

namespace {
std::atomic<bool> g_avx2_allowed{true};

// CPU dispatch, the only one: the searches exist in two copies of search_kernels.hpp, the x86-64 baseline
// (search_baseline.cpp) and AVX2 (search_avx2.cpp, compiled with -mavx2 where the compiler has it, which defines
// ROBICP_KDTREE_AVX2). Both compute the same bits. Every search takes the AVX2 copy's table where the CPU has
// AVX2 and allow_avx2 has not turned it off, else the baseline's.
const detail::SearchKernels& kernels() {
#if defined(ROBICP_KDTREE_AVX2)
  static const bool has_avx2 = [] {
    __builtin_cpu_init();  // in case the first search runs in a static initializer
    return __builtin_cpu_supports("avx2") != 0;
  }();
  if (has_avx2 && g_avx2_allowed.load(std::memory_order_relaxed)) return detail::avx2::kKernels;
#endif
  return detail::baseline::kKernels;
}

// Neighbours found (the others are -1).
int found(int k, const int* ids) {
  return static_cast<int>(std::count_if(ids, ids + k, [](int id) { return id >= 0; }));
}
}  // namespace

void KdTree::allow_avx2(bool allowed) { g_avx2_allowed = allowed; }

struct KdTree::Impl : detail::FlatTreeStorage {
  using FlatTreeStorage::FlatTreeStorage;
};

KdTree::KdTree(Matrix3Xf points, int leaf_size) : points_(std::move(points)) {
  impl_ = std::make_unique<Impl>(points_, std::max(1, leaf_size));
}

KdTree::~KdTree() = default;

int KdTree::knn(const float* q, int k, int* ids, float* d2, float max_dist2) const {
  if (k <= 0) return 0;
  if (size() == 0) {
    std::fill_n(ids, k, -1);
    std::fill_n(d2, k, std::numeric_limits<float>::infinity());
    return 0;
  }
  kernels().knn(impl_->view, q, k, ids, d2, max_dist2);
  return found(k, ids);
}

int KdTree::knn_seeded(const float* q, int k, const int* seeds, int n_seeds, int* ids, float* d2,
                       float max_dist2) const {
  if (k <= 0) return 0;
  constexpr int kMaxSeeds = 64;
  if (size() == 0 || n_seeds < k || k > kMaxSeeds) return knn(q, k, ids, d2, max_dist2);
  // Only k distinct valid points bound the k-th neighbour: an invalid or repeated seed voids the bound.
  int valid[kMaxSeeds];
  for (int s = 0; s < k; ++s) {
    const bool ok = seeds[s] >= 0 && seeds[s] < size() && std::find(seeds, seeds + s, seeds[s]) == seeds + s;
    valid[s] = ok ? seeds[s] : -1;
  }
  kernels().knn(impl_->view, q, k, ids, d2, bound_of(q, valid, k, max_dist2));
  return found(k, ids);
}

float KdTree::bound_of(const float* q, const int* ids, int n, float cap) const {
  return bound_of_points(points_, q, ids, n, cap);
}

void KdTree::knn_packet(int count, const float* const* queries, int k, int* const* ids, float* const* dists2,
                        const float* max_dist2, float* const* xyz) const {
  count = std::clamp(count, 0, kPacket);
  if (count == 0) return;
  if (size() > 0 && kernels().knn_packet(impl_->view, count, queries, k, ids, dists2, max_dist2, xyz)) return;
  constexpr float kInf = std::numeric_limits<float>::infinity();
  for (int l = 0; l < count; ++l) {  // k out of the packet search's range, or an empty tree
    knn(queries[l], k, ids[l], dists2[l], max_dist2[l]);
    if (xyz != nullptr)
      for (int j = 0; j < k; ++j)
        for (int d = 0; d < 3; ++d) xyz[l][d * k + j] = ids[l][j] < 0 ? kInf : points_(d, ids[l][j]);
  }
}

// Fixed chunks of slots (a multiple of every packet width), each from a packet without seeds: the same answers
// whatever the threads (util/parallel.hpp).
void KdTree::knn_all(int k, int* ids, float* dists2, float max_dist2) const {
  if (k <= 0) return;
  constexpr Index kChunk = 1024;
  const Index n = size();
  parallel_chunks(chunk_count(n, kChunk), [&](Index c) {
    const int begin = static_cast<int>(c * kChunk), end = static_cast<int>(std::min(n, (c + 1) * kChunk));
    if (kernels().knn_all(impl_->view, k, ids, dists2, max_dist2, begin, end)) return;
    for (int s = begin; s < end; ++s) {  // k > 32: one search per point (in point order: slots are chunks too)
      knn(points_.col(s).data(), k, ids + static_cast<Index>(s) * k, dists2 + static_cast<Index>(s) * k, max_dist2);
    }
  });
}

}  // namespace robicp
