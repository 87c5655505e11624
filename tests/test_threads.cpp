// One registration on several threads: the same bits whatever the thread count (util/parallel.hpp).
#include <gtest/gtest.h>

#include <atomic>
#include <cctype>
#include <cmath>
#include <string>
#include <stdexcept>
#include <vector>

#include "robicp/filters/surface_normal.hpp"
#include "robicp/io/io.hpp"
#include "robicp/matching/kdtree.hpp"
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
