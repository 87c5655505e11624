// Stage 2: the kd-tree gives the exact k nearest neighbours, also when warm-started from stale ids.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>

#include "robicp/matching/kdtree.hpp"
#include "matching/tracked_knn.hpp"
#include "robicp/util/random.hpp"
#include "support/test_support.hpp"

using namespace robicp;

namespace {
Matrix3Xf random_points(int n, std::uint64_t seed, float extent) {
  Rng rng(seed);
  Matrix3Xf p(3, n);
  for (int i = 0; i < n; ++i)
    for (int r = 0; r < 3; ++r) p(r, i) = static_cast<float>(rng.uniform(-extent, extent));
  return p;
}

// Brute-force k nearest squared distances, sorted.
std::vector<float> brute_knn(const Matrix3Xf& pts, const Eigen::Vector3f& q, int k, float max_d2) {
  std::vector<float> d;
  for (Index i = 0; i < pts.cols(); ++i) {
    const float d2 = (pts.col(i) - q).squaredNorm();
    if (d2 <= max_d2) d.push_back(d2);
  }
  std::sort(d.begin(), d.end());
  d.resize(std::min<size_t>(d.size(), static_cast<size_t>(k)));
  return d;
}
}  // namespace

TEST(KdTree, MatchesBruteForce) {
  const Matrix3Xf pts = random_points(2000, 1, 5.f);
  const KdTree tree(pts);
  const Matrix3Xf queries = random_points(200, 2, 6.f);
  for (int k : {1, 3, 7}) {
    std::vector<int> ids(k);
    std::vector<float> d2(k);
    for (Index q = 0; q < queries.cols(); ++q) {
      const int found = tree.knn(queries.col(q).data(), k, ids.data(), d2.data());
      const auto expected = brute_knn(pts, queries.col(q), k, std::numeric_limits<float>::infinity());
      ASSERT_EQ(found, k);
      for (int j = 0; j < k; ++j) {
        EXPECT_FLOAT_EQ(d2[j], expected[j]);
        EXPECT_FLOAT_EQ((pts.col(ids[j]) - queries.col(q)).squaredNorm(), d2[j]);
      }
    }
  }
}

// Every k on both sides of the branch-free insertion's limit (32), on a grid where most distances tie: the
// distances are brute force's, the ids distinct and at the distance reported for them.
TEST(KdTree, EveryKMatchesBruteForceUnderTies) {
  Matrix3Xf pts(3, 6 * 6 * 6);
  for (int i = 0; i < pts.cols(); ++i) pts.col(i) << static_cast<float>(i % 6), static_cast<float>(i / 6 % 6), static_cast<float>(i / 36);
  const KdTree tree(pts, 4);
  const Matrix3Xf queries = random_points(40, 3, 3.f).array() + 2.5f;
  for (int k : {1, 2, 3, 4, 5, 8, 13, 20, 31, 32, 33, 47}) {
    for (Index q = 0; q < queries.cols() + 8; ++q) {
      const Eigen::Vector3f at = q < queries.cols() ? Eigen::Vector3f(queries.col(q)) : Eigen::Vector3f(pts.col((q - queries.cols()) * 17));  // on grid points
      std::vector<int> ids(static_cast<size_t>(k));
      std::vector<float> d2(ids.size());
      ASSERT_EQ(tree.knn(at.data(), k, ids.data(), d2.data()), k);
      const auto expected = brute_knn(pts, at, k, std::numeric_limits<float>::infinity());
      std::vector<int> sorted = ids;
      std::sort(sorted.begin(), sorted.end());
      ASSERT_EQ(std::adjacent_find(sorted.begin(), sorted.end()), sorted.end()) << "k " << k << ": an id twice";
      for (int j = 0; j < k; ++j) {
        ASSERT_FLOAT_EQ(d2[static_cast<size_t>(j)], expected[static_cast<size_t>(j)]) << "k " << k << " rank " << j;
        ASSERT_FLOAT_EQ((pts.col(ids[static_cast<size_t>(j)]) - at).squaredNorm(), d2[static_cast<size_t>(j)]);
      }
    }
  }
}

TEST(KdTree, MaxDistanceLeavesEmptySlots) {
  const Matrix3Xf pts = random_points(500, 3, 5.f);
  const KdTree tree(pts);
  const Eigen::Vector3f far(100, 100, 100);
  int ids[3];
  float d2[3];
  EXPECT_EQ(tree.knn(far.data(), 3, ids, d2, 1.0f), 0);
  for (int j = 0; j < 3; ++j) {
    EXPECT_EQ(ids[j], -1);
    EXPECT_TRUE(std::isinf(d2[j]));
  }
  const Eigen::Vector3f q = pts.col(0);
  const auto expected = brute_knn(pts, q, 3, 0.25f);
  EXPECT_EQ(tree.knn(q.data(), 3, ids, d2, 0.25f), static_cast<int>(expected.size()));
}

TEST(KdTree, SeededSearchIsExact) {
  const Matrix3Xf pts = random_points(3000, 4, 5.f);
  const KdTree tree(pts);
  const Matrix3Xf queries = random_points(300, 5, 5.f);
  Rng rng(6);
  const int k = 3;
  for (Index q = 0; q < queries.cols(); ++q) {
    int seeds[k], ids[k], ref_ids[k];
    float d2[k], ref_d2[k];
    // Stale seeds: random ids, including a duplicate, and an invalid one every other query (a repeated id is
    // one point: it must not count twice towards the k that bound the search).
    seeds[0] = static_cast<int>(rng.uniform(0, 3000));
    seeds[1] = seeds[0];
    seeds[2] = q % 2 ? -1 : static_cast<int>(rng.uniform(0, 3000));
    tree.knn_seeded(queries.col(q).data(), k, seeds, k, ids, d2);
    tree.knn(queries.col(q).data(), k, ref_ids, ref_d2);
    for (int j = 0; j < k; ++j) EXPECT_FLOAT_EQ(d2[j], ref_d2[j]);
    EXPECT_NE(ids[0], ids[1]);
    EXPECT_NE(ids[1], ids[2]);
  }
}

// Seeds that are the true first and second neighbours, the first one twice: two points bound only the second
// neighbour, so the search must not stop at that radius and lose the third.
TEST(KdTree, RepeatedSeedsDoNotTightenTheBound) {
  const Matrix3Xf pts = random_points(3000, 7, 5.f);
  const KdTree tree(pts);
  const Matrix3Xf queries = random_points(100, 8, 5.f);
  for (Index q = 0; q < queries.cols(); ++q) {
    int ref_ids[3], ids[3];
    float ref_d2[3], d2[3];
    tree.knn(queries.col(q).data(), 3, ref_ids, ref_d2);
    const int seeds[3] = {ref_ids[0], ref_ids[0], ref_ids[1]};
    ASSERT_EQ(tree.knn_seeded(queries.col(q).data(), 3, seeds, 3, ids, d2), 3);
    for (int j = 0; j < 3; ++j) EXPECT_FLOAT_EQ(d2[j], ref_d2[j]);
  }
}

// More seeds than the seeded search keeps (64): the first 64 bound only the 64th neighbour, not the k-th.
TEST(KdTree, SeededSearchBeyondSixtyFourNeighboursIsExact) {
  const Matrix3Xf pts = random_points(3000, 9, 5.f);
  const KdTree tree(pts);
  const int k = 65;
  std::vector<int> ref_ids(k), ids(k);
  std::vector<float> ref_d2(k), d2(k);
  const Eigen::Vector3f q(0.1f, -0.2f, 0.3f);
  tree.knn(q.data(), k, ref_ids.data(), ref_d2.data());
  ASSERT_EQ(tree.knn_seeded(q.data(), k, ref_ids.data(), k, ids.data(), d2.data()), k);
  for (int j = 0; j < k; ++j) EXPECT_FLOAT_EQ(d2[j], ref_d2[j]);
}

TEST(KdTree, EmptyTreeFindsNothing) {
  const KdTree tree(Matrix3Xf(3, 0));
  const Eigen::Vector3f q(0, 0, 0);
  int ids[2];
  float d2[2];
  EXPECT_EQ(tree.knn(q.data(), 2, ids, d2), 0);
  EXPECT_EQ(ids[0], -1);
}

// TrackedKnn gives exactly the tree's answer while the queries move, and skips the tree for small moves.
TEST(TrackedKnn, ExactUnderSmallAndLargeMotions) {
  const Matrix3Xf pts = random_points(5000, 7, 5.f);
  const KdTree tree(pts);
  Matrix3Xf queries = random_points(1000, 8, 5.f);
  for (int extra : {1, 4})
  for (float max_dist : {std::numeric_limits<float>::infinity(), 0.4f}) {
    TrackedKnn tracked(tree, 3, max_dist, extra);
    Index skipped_small = 0;
    Rng rng(9);
    for (int step = 0; step < 12; ++step) {
      // Alternate large jumps and sub-millimetre drifts.
      const float scale = step % 3 == 0 ? 0.3f : 0.0005f;
      for (Index i = 0; i < queries.cols(); ++i)
        for (int r = 0; r < 3; ++r) queries(r, i) += scale * static_cast<float>(rng.uniform(-1, 1));
      tracked.update(queries);
      if (step % 3 != 0) skipped_small += queries.cols() - tracked.searched();
      for (Index i = 0; i < queries.cols(); ++i) {
        int ids[3];
        float d2[3];
        tree.knn(queries.col(i).data(), 3, ids, d2, max_dist * max_dist);
        for (int j = 0; j < 3; ++j) {
          ASSERT_EQ(tracked.ids(i)[j] < 0, ids[j] < 0) << "step " << step << " query " << i;
          if (ids[j] >= 0) ASSERT_NEAR(tracked.dists2(i)[j], d2[j], 1e-5f * (1 + d2[j]));
        }
      }
    }
    EXPECT_GT(skipped_small, 8 * queries.cols() / 2) << "small moves should mostly skip the tree; max_dist " << max_dist << " extra " << extra;
  }
}

// All-kNN (each point's neighbours within its own cloud, bounded by a neighbouring query's answer) equals the
// brute-force kNN: each k-best list type (k <= 4, 8-lane lists of 2 and 3 vectors, one search per point above
// 32), the AVX2 copy (where the CPU has it) and the baseline copy.
TEST(KdTree, AllKnnMatchesBruteForce) {
  const Matrix3Xf pts = random_points(3000, 11, 5.f);
  const KdTree tree(pts, 64);
  for (const bool avx2 : {true, false}) {
    KdTree::allow_avx2(avx2);
    for (const int k : {4, 13, 20, 33}) {
      for (float max_dist : {std::numeric_limits<float>::infinity(), 0.5f}) {
        std::vector<int> ids(static_cast<size_t>(k * pts.cols()));
        std::vector<float> d2(ids.size());
        tree.knn_all(k, ids.data(), d2.data(), max_dist * max_dist);
        for (Index i = 0; i < pts.cols(); i += (k == 20 ? 1 : 7)) {
          const auto expected = brute_knn(pts, pts.col(i), k, max_dist * max_dist);
          ASSERT_EQ(ids[static_cast<size_t>(i * k)], i) << "a point is its own nearest neighbour";
          for (int j = 0; j < k; ++j) {
            const size_t at = static_cast<size_t>(i * k + j);
            if (j < static_cast<int>(expected.size())) {
              ASSERT_FLOAT_EQ(d2[at], expected[static_cast<size_t>(j)]) << "point " << i << " rank " << j << " k " << k;
              ASSERT_FLOAT_EQ((pts.col(ids[at]) - pts.col(i)).squaredNorm(), d2[at]);
            } else {
              ASSERT_EQ(ids[at], -1);
              ASSERT_EQ(d2[at], std::numeric_limits<float>::infinity());
            }
          }
        }
      }
    }
  }
  KdTree::allow_avx2(true);
}

// Queries walked as one packet get what each gets alone: every count of lanes, k on both sides of the
// branch-free insertion's limit, bounds from none to tight, queries near and far from the cloud; with the
// packet search's AVX2 copy (where the CPU has it) and with the baseline copy.
TEST(KdTree, PacketMatchesSingleQueries) {
  const Matrix3Xf pts = random_points(3000, 11, 5.f);
  const KdTree tree(pts, 16);
  const Matrix3Xf queries = random_points(400, 12, 7.f);
  for (const bool avx2 : {true, false}) {
    KdTree::allow_avx2(avx2);
    for (int k : {1, 4, 5, 7, 8, 9, 11, 14, 20, 32, 33}) {  // every tail of an 8-lane list
      for (int count = 1; count <= KdTree::kPacket; ++count) {
        for (Index first = 0; first + count <= queries.cols(); first += 37) {
          const float* q[KdTree::kPacket];
          std::vector<std::vector<int>> ids(count, std::vector<int>(k));
          std::vector<std::vector<float>> d2(count, std::vector<float>(k));
          int* id_ptr[KdTree::kPacket];
          float* d2_ptr[KdTree::kPacket];
          float bounds[KdTree::kPacket];
          std::vector<std::vector<float>> xyz(count, std::vector<float>(3 * k));
          float* xyz_ptr[KdTree::kPacket];
          for (int l = 0; l < count; ++l) {
            q[l] = queries.col(first + l).data();
            id_ptr[l] = ids[l].data();
            d2_ptr[l] = d2[l].data();
            xyz_ptr[l] = xyz[l].data();
            bounds[l] = l % 3 == 0 ? std::numeric_limits<float>::infinity() : 0.3f * static_cast<float>(l);
          }
          tree.knn_packet(count, q, k, id_ptr, d2_ptr, bounds, xyz_ptr);
          for (int l = 0; l < count; ++l) {
            for (int j = 0; j < k; ++j)
              for (int d = 0; d < 3; ++d)
                ASSERT_EQ(xyz[l][d * k + j],
                          ids[l][j] < 0 ? std::numeric_limits<float>::infinity() : pts(d, ids[l][j]))
                    << "neighbour coordinates, k " << k << " lane " << l << " rank " << j;
            std::vector<int> alone_ids(k);
            std::vector<float> alone_d2(k);
            tree.knn(q[l], k, alone_ids.data(), alone_d2.data(), bounds[l]);
            ASSERT_EQ(ids[l], alone_ids) << "k " << k << " lane " << l << " of " << count << ", avx2 " << avx2;
            ASSERT_EQ(d2[l], alone_d2);
          }
        }
      }
    }
  }
  KdTree::allow_avx2(true);
}

// A single query gets the same answer, bit for bit and in the same order, from the AVX2 copy (where the CPU has
// it) and from the baseline copy: every k-best list type, bounded and not.
TEST(KdTree, SingleQueryCopiesAgree) {
  const Matrix3Xf pts = random_points(3000, 14, 5.f);
  const KdTree tree(pts, 16);
  const Matrix3Xf queries = random_points(300, 15, 6.f);
  for (int k : {1, 3, 4, 5, 9, 20, 32, 33}) {
    for (float max_d2 : {std::numeric_limits<float>::infinity(), 0.5f}) {
      for (Index q = 0; q < queries.cols(); ++q) {
        std::vector<int> ids[2] = {std::vector<int>(k), std::vector<int>(k)};
        std::vector<float> d2[2] = {std::vector<float>(k), std::vector<float>(k)};
        for (int copy = 0; copy < 2; ++copy) {
          KdTree::allow_avx2(copy == 0);
          tree.knn(queries.col(q).data(), k, ids[copy].data(), d2[copy].data(), max_d2);
        }
        ASSERT_EQ(ids[0], ids[1]) << "k " << k << " query " << q;
        ASSERT_EQ(d2[0], d2[1]) << "k " << k << " query " << q;
      }
    }
  }
  KdTree::allow_avx2(true);
}

TEST(SpatialOrder, IsAPermutationThatKeepsNeighboursClose) {
  const Matrix3Xf pts = random_points(5000, 13, 10.f);
  const std::vector<Index> order = spatial_order(pts);
  std::vector<Index> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  for (Index i = 0; i < pts.cols(); ++i) ASSERT_EQ(sorted[static_cast<size_t>(i)], i);
  // Consecutive points are much closer than random pairs (mean 2 * 10 * 0.66 ~ 13 m apart).
  double step = 0;
  for (size_t j = 1; j < order.size(); ++j) step += (pts.col(order[j]) - pts.col(order[j - 1])).norm();
  EXPECT_LT(step / static_cast<double>(order.size() - 1), 2.0);
}
