// The voxel map: exact kNN (equal to brute force, with and without a bound, far queries, fewer than k in
// range), dropping a scan leaves what inserting only the rest would, and the window keeps what the block
// map with per-cell counts (the map's former form) kept, bit for bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <numeric>
#include <unordered_map>

#include "robicp/error.hpp"
#include "robicp/mapping/defaults.hpp"
#include "robicp/mapping/local_map.hpp"
#include "robicp/mapping/voxel_map.hpp"
#include "robicp/matching/kdtree.hpp"
#include "robicp/pipeline/icp.hpp"
#include "robicp/util/random.hpp"

using namespace robicp;
using namespace robicp::mapping;

namespace {
constexpr float kInf = std::numeric_limits<float>::infinity();

// n points with random unit normals: half on the plane z = 0 of a 4 m square, half in a 1 m cube at `centre`.
PointCloud scene(int n, const Eigen::Vector3f& centre, std::uint64_t seed) {
  Rng rng(seed);
  PointCloud c;
  c.points.resize(3, n);
  c.normals.resize(3, n);
  for (int i = 0; i < n; ++i) {
    for (int r = 0; r < 3; ++r) c.points(r, i) = centre[r] + static_cast<float>(rng.uniform(-0.5, 0.5)) * (i % 2 ? 1.f : 4.f);
    if (i % 2 == 0) c.points(2, i) = 0;
    c.normals.col(i) = Eigen::Vector3f(float(rng.uniform(-1, 1)), float(rng.uniform(-1, 1)), 1).normalized();
  }
  return c;
}

std::vector<Index> identity(Index n) {
  std::vector<Index> order(static_cast<size_t>(n));
  std::iota(order.begin(), order.end(), Index{0});
  return order;
}

// Squared distance as the searches compute it.
float dist2(const Matrix3Xf& points, Index i, const float* q) {
  const float dx = points(0, i) - q[0], dy = points(1, i) - q[1], dz = points(2, i) - q[2];
  return dx * dx + dy * dy + dz * dz;
}

// The k nearest of q among `points` with squared distance < bound, by (distance, id).
std::vector<std::pair<float, int>> brute_knn(const Matrix3Xf& points, const float* q, int k, float bound) {
  std::vector<std::pair<float, int>> all;
  for (Index i = 0; i < points.cols(); ++i) {
    const float d2 = dist2(points, i, q);
    if (d2 < bound) all.emplace_back(d2, static_cast<int>(i));
  }
  std::sort(all.begin(), all.end());
  all.resize(std::min(all.size(), static_cast<size_t>(k)));
  return all;
}

// Queries near the points, in their gaps and far away (50 m: no point within any bound below).
Matrix3Xf queries(const Matrix3Xf& points, int n, std::uint64_t seed) {
  Rng rng(seed);
  Matrix3Xf q(3, n);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3f near = points.col(static_cast<Index>(rng.next() % static_cast<std::uint64_t>(points.cols())));
    const float spread = i % 3 == 0 ? 0.05f : i % 3 == 1 ? 1.f : 50.f;
    for (int r = 0; r < 3; ++r) q(r, i) = near[r] + spread * static_cast<float>(rng.uniform(-1, 1));
  }
  return q;
}

// Every query's answer, by knn and by knn_packet (with the coordinates), equals brute force's.
void expect_exact(const VoxelMap& map, const Matrix3Xf& q, int k, float bound) {
  const Matrix3Xf& pts = map.local_points();
  for (Index i = 0; i < q.cols(); ++i) {
    const auto want = brute_knn(pts, q.col(i).data(), k, bound);
    std::vector<int> ids(static_cast<size_t>(k));
    std::vector<float> d2(static_cast<size_t>(k)), xyz(static_cast<size_t>(3 * k));
    const int found = map.knn(q.col(i).data(), k, ids.data(), d2.data(), bound);
    ASSERT_EQ(found, static_cast<int>(want.size())) << "query " << i << " k " << k;
    for (int j = 0; j < k; ++j) {
      if (j < found) {
        EXPECT_EQ(d2[j], want[j].first) << "query " << i << " slot " << j;
        EXPECT_EQ(dist2(pts, ids[j], q.col(i).data()), d2[j]) << "the id is the point at that distance";
      } else {
        EXPECT_EQ(ids[j], -1);
        EXPECT_EQ(d2[j], kInf);
      }
    }
    const float* qp = q.col(i).data();
    int* idp = ids.data();
    float* dp = d2.data();
    float* xp = xyz.data();
    map.knn_packet(1, &qp, k, &idp, &dp, &bound, &xp);
    for (int j = 0; j < k; ++j) {
      EXPECT_EQ(d2[j], j < found ? want[j].first : kInf);
      EXPECT_EQ(xyz[static_cast<size_t>(j)], j < found ? pts(0, ids[j]) : kInf);
      EXPECT_EQ(xyz[static_cast<size_t>(2 * k + j)], j < found ? pts(2, ids[j]) : kInf);
    }
  }
}

// Three overlapping scans, so the later ones find voxels partly full.
void add_three_scans(VoxelMap& map, std::uint64_t seed) {
  for (int s = 0; s < 3; ++s) {
    const PointCloud c = scene(4000, Eigen::Vector3f(0.7f * s, 0.3f, 0.1f), seed + static_cast<std::uint64_t>(s));
    map.add_scan(c, identity(c.size()));
  }
}
}  // namespace

TEST(VoxelMap, KnnEqualsBruteForce) {
  VoxelMap map(0.2, 8);
  add_three_scans(map, 1);
  map.drop_oldest_scan();  // searches after a removal, too
  map.set_origin(Eigen::Vector3d(0.4, -0.2, 0.05));
  const Matrix3Xf q = queries(map.local_points(), 300, 7);
  for (int k = 1; k <= 5; ++k) {
    expect_exact(map, q, k, kInf);
    expect_exact(map, q, k, 0.3f * 0.3f);  // many with fewer than k in range, the far ones with none
    expect_exact(map, q, k, 1e-4f);        // a bound below most voxels' reach
  }
}

TEST(VoxelMap, KnnIsExactFarFromTheOrigin) {
  VoxelMap map(0.5, 4);
  PointCloud c = scene(3000, Eigen::Vector3f(3000.f, -2000.f, 10.f), 3);
  map.add_scan(c, identity(c.size()));
  map.set_origin(Eigen::Vector3d(2990.3, -1995.1, 0));  // local coordinates up to ~10 m
  const Matrix3Xf q = queries(map.local_points(), 200, 9);
  for (int k = 1; k <= 5; k += 2) {
    expect_exact(map, q, k, 0.5f * 0.5f);
    expect_exact(map, q, k, kInf);
  }
}

TEST(VoxelMap, KnnOfAnEmptyMapFindsNothing) {
  VoxelMap map(0.2, 8);
  map.set_origin(Eigen::Vector3d::Zero());
  int ids[2];
  float d2[2];
  const float q[3] = {0, 0, 0};
  EXPECT_EQ(map.knn(q, 2, ids, d2), 0);
  EXPECT_EQ(ids[1], -1);
  EXPECT_EQ(d2[0], kInf);
}

TEST(VoxelMap, DroppingAScanLeavesWhatInsertingTheRestWould) {
  VoxelMap map(0.2, 8);
  add_three_scans(map, 11);
  map.drop_oldest_scan();
  // The kept points of scans 1 and 2, inserted alone: they fit (they fitted beside scan 0).
  VoxelMap rest(0.2, 8);
  const Matrix3Xf pts = map.world_points(), nor = map.normals();
  PointCloud kept{pts};
  kept.normals = nor;
  rest.add_scan(kept, identity(kept.size()));
  ASSERT_EQ(rest.size(), map.size());
  EXPECT_EQ(rest.voxels(), map.voxels());
  EXPECT_EQ(Matrix3Xf(rest.world_points()), pts);
  EXPECT_EQ(Matrix3Xf(rest.normals()), nor);
  EXPECT_EQ(map.scans(), 2);
  map.set_origin(Eigen::Vector3d(0.1, 0.2, 0.3));
  rest.set_origin(Eigen::Vector3d(0.1, 0.2, 0.3));
  const Matrix3Xf q = queries(map.local_points(), 200, 5);
  for (Index i = 0; i < q.cols(); ++i) {
    int a[4], b[4];
    float da[4], db[4];
    map.knn(q.col(i).data(), 4, a, da, 0.25f);
    rest.knn(q.col(i).data(), 4, b, db, 0.25f);
    for (int j = 0; j < 4; ++j) {
      EXPECT_EQ(a[j], b[j]);
      EXPECT_EQ(da[j], db[j]);
    }
  }
  // Emptied and refilled: the freed voxels are reused, the answers the same.
  map.drop_oldest_scan();
  map.drop_oldest_scan();
  EXPECT_EQ(map.size(), 0);
  EXPECT_EQ(map.voxels(), 0);
  map.add_scan(kept, identity(kept.size()));
  map.set_origin(Eigen::Vector3d(0.1, 0.2, 0.3));
  EXPECT_EQ(map.local_points(), rest.local_points());
  expect_exact(map, q, 3, 0.25f);
}

TEST(VoxelMap, RollingWindowStaysExact) {
  VoxelMap map(0.2, 8);
  for (int s = 0; s < 12; ++s) {
    const PointCloud c = scene(3000, Eigen::Vector3f(0.3f * s, 0.2f, 0), static_cast<std::uint64_t>(50 + s));
    map.add_scan(c, identity(c.size()));
    if (map.scans() > 3) map.drop_oldest_scan();  // points leave voxels that later scans still fill
    map.set_origin(Eigen::Vector3d(0.3 * s, 0, 0));
    const Matrix3Xf q = queries(map.local_points(), 60, static_cast<std::uint64_t>(s));
    expect_exact(map, q, 3, kInf);
    expect_exact(map, q, 5, 0.2f * 0.2f);
  }
}

namespace {
// The map's former form: each scan a block of kept points; a point is kept while its cell holds fewer than cap.
struct BlockMap {
  WindowOptions o;
  std::uint64_t seed, added = 0;
  struct Block {
    Eigen::Vector3d position;
    PointCloud points;
    std::vector<std::int64_t> cells;
  };
  std::deque<Block> blocks;
  std::unordered_map<std::int64_t, int> occupancy;
  std::int64_t cell_of(const Eigen::Vector3f& p) const {
    auto c = [&](float v) { return static_cast<std::int64_t>(std::floor(v / o.cell)) & 0x1FFFFF; };
    return (c(p.x()) << 42) | (c(p.y()) << 21) | c(p.z());
  }
  void drop() {
    for (std::int64_t c : blocks.front().cells) --occupancy[c];
    blocks.pop_front();
  }
  void add(const PointCloud& scan, const Eigen::Vector3d& position) {
    const int cap = std::max(1, static_cast<int>(o.max_density * std::pow(o.cell, 3)));
    std::vector<Index> order = identity(scan.size());
    Rng rng(derive_seed(seed, added++));
    for (size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[rng.next() % i]);
    Block b{position, scan, {}};
    std::vector<Index> kept;
    for (Index i : order) {
      if (!scan.points.col(i).allFinite()) continue;
      const std::int64_t c = cell_of(scan.points.col(i));
      if (occupancy[c] >= cap) continue;
      ++occupancy[c];
      kept.push_back(i);
      b.cells.push_back(c);
    }
    b.points.select(kept);
    blocks.push_back(std::move(b));
    while (o.scans > 0 && static_cast<int>(blocks.size()) > o.scans) drop();
    while (blocks.size() > 1 && o.distance > 0 && (blocks.front().position - blocks.back().position).norm() > o.distance) drop();
  }
  Matrix3Xf points() const {
    Matrix3Xf out(3, 0);
    for (const Block& b : blocks) {
      out.conservativeResize(3, out.cols() + b.points.size());
      out.rightCols(b.points.size()) = b.points.points;
    }
    return out;
  }
};

void expect_same_window(WindowOptions o) {
  LocalMap map(o, 5);
  BlockMap former{o, 5};
  for (int s = 0; s < 25; ++s) {
    PointCloud c = scene(3000, Eigen::Vector3f(0.4f * s, 0.1f * s, 0), static_cast<std::uint64_t>(100 + s));
    c.points(0, 7) = std::numeric_limits<float>::quiet_NaN();  // skipped by both
    const Eigen::Isometry3d pose(Eigen::Translation3d(0.4 * s, 0.1 * s, 0));
    map.add(c, pose);
    former.add(c, pose.translation());
    ASSERT_EQ(map.scans(), static_cast<int>(former.blocks.size())) << "scan " << s;
    ASSERT_EQ(map.cloud().points, former.points()) << "scan " << s;
  }
}
}  // namespace

TEST(VoxelMap, WindowByCountKeepsWhatTheBlockMapKept) {
  WindowOptions o;
  o.scans = 6;
  expect_same_window(o);
}

TEST(VoxelMap, WindowByDistanceKeepsWhatTheBlockMapKept) {
  WindowOptions o;
  o.scans = 0;
  o.distance = 2.5;
  o.cell = 0.3;
  expect_same_window(o);
}

TEST(VoxelMap, CentredMapIsAReferenceWithoutATree) {
  WindowOptions o;
  LocalMap map(o);
  for (int s = 0; s < 3; ++s) map.add(scene(2000, Eigen::Vector3f(float(s), 0, 0), static_cast<std::uint64_t>(s)), Eigen::Isometry3d::Identity());
  LocalMap::Centred c = map.centred();
  const Icp icp(default_mapping_pipeline());
  EXPECT_EQ(c.origin, finite_centroid(map.cloud().points)) << "the origin index_reference would choose";
  EXPECT_EQ(c.cloud.points, centred_on(map.cloud().points, c.origin));
  const auto ref = icp.reference_of(c.cloud, c.origin, c.search);
  EXPECT_EQ(ref->search->size(), ref->cloud.size());
  PointCloud fewer = c.cloud;
  fewer.select({0, 1, 2});
  EXPECT_THROW(icp.reference_of(fewer, c.origin, c.search), Error) << "the search's ids are not the cloud's";
  const PointCloud shifted = scene(2000, Eigen::Vector3f(1.02f, 0.01f, 0), 1);
  const Result r = icp.register_reading(shifted, *ref, Eigen::Isometry3d::Identity());
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_LT((r.transform.translation() - Eigen::Vector3d(-0.02, -0.01, 0)).norm(), 5e-3) << "the shift undone";
}

TEST(VoxelMap, PacketAnswersEqualTheKdTrees) {
  VoxelMap map(0.2, 8);
  add_three_scans(map, 1);
  map.set_origin(finite_centroid(map.world_points()));
  const KdTree tree(map.local_points());
  const Matrix3Xf q = queries(map.local_points(), 4000, 7);
  constexpr int kP = NeighbourSearch::kPacket, k = 4;
  for (Index i = 0; i + kP <= q.cols(); i += kP) {
    const float* qs[kP];
    float bounds[kP];
    int ids[2][kP][k];
    float d2[2][kP][k], xyz[2][kP][3 * k];
    int* id_rows[2][kP];
    float *d2_rows[2][kP], *xyz_rows[2][kP];
    for (int l = 0; l < kP; ++l) {
      qs[l] = q.col(i + l).data();
      bounds[l] = l % 2 ? 0.39f : 0.01f;  // TrackedKnn's reach, and a tight bound
      for (int s = 0; s < 2; ++s) id_rows[s][l] = ids[s][l], d2_rows[s][l] = d2[s][l], xyz_rows[s][l] = xyz[s][l];
    }
    map.knn_packet(kP, qs, k, id_rows[0], d2_rows[0], bounds, xyz_rows[0]);
    tree.knn_packet(kP, qs, k, id_rows[1], d2_rows[1], bounds, xyz_rows[1]);
    for (int l = 0; l < kP; ++l)
      for (int j = 0; j < k; ++j) {
        EXPECT_EQ(d2[0][l][j], d2[1][l][j]) << "query " << i + l;
        EXPECT_EQ(ids[0][l][j], ids[1][l][j]) << "query " << i + l << " (no ties in random points)";
        EXPECT_EQ(xyz[0][l][k + j], xyz[1][l][k + j]);
      }
  }
}
