// One registration on several threads: the same bits whatever the thread count (util/parallel.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <stdexcept>
#include <vector>

#include "../src/outliers/select.hpp"

#include "robicp/filters/surface_normal.hpp"
#include "robicp/io/io.hpp"
#include "robicp/matching/kdtree.hpp"
#include "robicp/outliers/scale.hpp"
#include "robicp/pipeline/config.hpp"
#include "robicp/pipeline/presets.hpp"
#include "support/test_support.hpp"
#include "util/parallel.hpp"

namespace robicp {
namespace {
using namespace test;

TEST(ParallelChunks, RunsEveryChunkOnceOnTheBudgetsThreads) {
  const ThreadBudget budget(2);
  EXPECT_EQ(thread_budget(), 2);
  std::vector<std::atomic<int>> runs(37);
  std::atomic<int> inner_budget_max{0};
  parallel_chunks(37, [&](Index c) {
    ++runs[static_cast<size_t>(c)];
    inner_budget_max = std::max(inner_budget_max.load(), thread_budget());
  });
  for (const auto& r : runs) EXPECT_EQ(r.load(), 1);
  EXPECT_LE(inner_budget_max.load(), 2);
}

TEST(ParallelChunks, BudgetIsRestoredAndExceptionsReachTheCaller) {
  {
    const ThreadBudget budget(3);
    EXPECT_THROW(parallel_chunks(8, [](Index c) { if (c == 5) throw std::runtime_error("chunk 5"); }),
                 std::runtime_error);
  }
  EXPECT_EQ(thread_budget(), 1);
  const ThreadBudget all(0);
  EXPECT_EQ(thread_budget(), hardware_threads());
}

// The kd-tree built with its subtrees at once (3 threads) is nanoflann's serial tree: the same neighbours, ties
// included (their order follows the tree's slots).
TEST(ParallelKnn, TreeBuiltOnThreadsIsTheSerialTree) {
  PointCloud room = make_room(30000, 9);
  for (Index i = 0; i < room.size(); i += 5) room.points.col(i) = room.points.col(i / 2);  // exact duplicates
  const KdTree serial(room.points, 8);
  std::unique_ptr<KdTree> threaded;
  {
    const ThreadBudget budget(3);
    threaded = std::make_unique<KdTree>(room.points, 8);
  }
  const int k = 6;
  std::vector<int> ids1(static_cast<size_t>(k * room.size())), ids3(ids1.size());
  std::vector<float> d1(ids1.size()), d3(ids1.size());
  serial.knn_all(k, ids1.data(), d1.data());
  threaded->knn_all(k, ids3.data(), d3.data());
  EXPECT_EQ(ids1, ids3);
  EXPECT_EQ(d1, d3);
}

// Loops inside a loop's chunks (the two filter chains at once): every inner chunk once, with the outer budget,
// and an inner exception reaches the outermost caller.
TEST(ParallelChunks, NestedLoopsRunEveryChunkOnceWithTheOuterBudget) {
  const ThreadBudget budget(2);
  std::vector<std::atomic<int>> runs(2 * 300);
  std::atomic<int> inner_budget_min{100};
  parallel_chunks(2, [&](Index outer) {
    parallel_chunks(300, [&](Index c) {
      ++runs[static_cast<size_t>(outer * 300 + c)];
      inner_budget_min = std::min(inner_budget_min.load(), thread_budget());
    });
  });
  for (const auto& r : runs) EXPECT_EQ(r.load(), 1);
  EXPECT_EQ(inner_budget_min.load(), 2);
  EXPECT_THROW(parallel_chunks(2, [](Index outer) {
                 parallel_chunks(50, [outer](Index c) {
                   if (outer == 1 && c == 33) throw std::runtime_error("inner chunk");
                 });
               }),
               std::runtime_error);
}

// Errors as an ICP iteration's: many ties, a few negatives (the selection takes any float), enough of them for
// the chunked first digit.
std::vector<float> crowded_errors(size_t n) {
  std::mt19937 gen(5);
  std::exponential_distribution<float> spread(20.f);
  std::vector<float> v(n);
  for (size_t i = 0; i < n; ++i) v[i] = i % 7 == 0 ? 0.25f : i % 101 == 0 ? -spread(gen) : spread(gen);
  return v;
}

// The radix selection with its first digit in chunks: the k-th value of a sort, on 1 and 3 threads.
TEST(ParallelSelect, KthSmallestIsTheSortedKthOnAnyThreadCount) {
  const std::vector<float> v = crowded_errors(100003);
  std::vector<float> sorted = v;
  std::sort(sorted.begin(), sorted.end());
  std::vector<float> work;
  for (size_t k : {size_t{0}, size_t{1}, size_t{777}, v.size() / 2, v.size() - 2, v.size() - 1}) {
    const float one = select_detail::kth_smallest(v.data(), v.size(), k, work);
    float three;
    {
      const ThreadBudget budget(3);
      three = select_detail::kth_smallest(v.data(), v.size(), k, work);
    }
    EXPECT_EQ(one, sorted[k]) << k;
    EXPECT_EQ(three, sorted[k]) << k;
  }
}

// The MAD scale (its deviations in chunks, its medians chunked): the same bits on 1 and 3 threads.
TEST(ParallelSelect, MadScaleIsTheSameBitsOnAnyThreadCount) {
  const std::vector<float> v = crowded_errors(65537);
  const Eigen::ArrayXf d = Eigen::Map<const Eigen::ArrayXf>(v.data(), static_cast<Index>(v.size())).abs();
  std::vector<float> scratch;
  const double one = mad_scale(d, scratch);
  const ThreadBudget budget(3);
  EXPECT_EQ(mad_scale(d, scratch), one);
  EXPECT_GT(one, 0);
}

// The all-kNN of a cloud (SurfaceNormal's) in chunks: the same ids and distances on 1 and 3 threads.
TEST(ParallelKnn, AllKnnIsTheSameOnAnyThreadCount) {
  const PointCloud room = make_room(20000, 5);
  const KdTree tree(room.points, 16);
  const int k = 10;
  std::vector<int> ids1(static_cast<size_t>(k * room.size())), ids3(ids1.size());
  std::vector<float> d1(ids1.size()), d3(ids1.size());
  tree.knn_all(k, ids1.data(), d1.data());
  {
    const ThreadBudget budget(3);
    tree.knn_all(k, ids3.data(), d3.data());
  }
  EXPECT_EQ(ids1, ids3);
  EXPECT_EQ(d1, d3);
  // and exact: the first neighbour of a point is itself
  for (Index i = 0; i < room.size(); i += 997) EXPECT_EQ(ids1[static_cast<size_t>(i * k)], i);
}

Result register_outdoor(const Icp& icp) {
  const PointCloud ref = read_cloud(data_path("libpointmatcher/outdoor-cloud.00000.vtk"));
  const PointCloud reading = read_cloud(data_path("libpointmatcher/outdoor-cloud.00001.vtk"));
  return icp(reading, ref, random_transform(3, 0.5, 10), 7);
}

class ThreadCount : public ::testing::TestWithParam<const char*> {};

// The whole registration (both filter chains at once, chunked kNN) gives the same transform on 1, 2 and 3
// threads, for the default pipeline and a trimmed point-to-point one.
TEST_P(ThreadCount, RegistrationIsTheSameBitsOnAnyThreadCount) {
  Pipeline p = default_pipeline();
  if (std::string(GetParam()) != "Cauchy MAD") p = paper_pipeline(p, GetParam(), std::nan(""));
  Icp one(p), two(p), three(p);
  two.set_threads(2);
  three.set_threads(3);
  const Result a = register_outdoor(one), b = register_outdoor(two), c = register_outdoor(three);
  ASSERT_TRUE(a.ok()) << a.message;
  EXPECT_EQ(a.transform.matrix(), b.transform.matrix());
  EXPECT_EQ(a.transform.matrix(), c.transform.matrix());
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.knn_searches, c.knn_searches);
  EXPECT_EQ(a.reading_points, b.reading_points);
}

INSTANTIATE_TEST_SUITE_P(Filters, ThreadCount, ::testing::Values("Cauchy MAD", "Var. Trim.", "L2"),
                         [](const auto& info) {
                           std::string n = info.param;
                           for (char& ch : n) ch = std::isalnum(static_cast<unsigned char>(ch)) ? ch : '_';
                           return n;
                         });

}  // namespace
}  // namespace robicp
