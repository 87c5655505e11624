// Dataset loaders (ETH, scan lists, derived pairs), overlap and pair selection.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>

#include "robicp/datasets/derived_pair.hpp"
#include "robicp/datasets/eth.hpp"
#include "robicp/datasets/overlap.hpp"
#include "robicp/datasets/pairs.hpp"
#include "robicp/datasets/pose_files.hpp"
#include "robicp/datasets/scan_list.hpp"
#include "robicp/error.hpp"
#include "robicp/io/io.hpp"
#include "robicp/util/random.hpp"
#include "support/test_support.hpp"

namespace fs = std::filesystem;
using namespace robicp;
using namespace robicp::study;

namespace {

std::string fresh_dir(const std::string& name) {
  const fs::path d = fs::path(test::temp_dir()) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string();
}

void write_text(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

std::string read_text(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// Runs `f`, which must throw a FileError naming `file` at `where`, with `fragment` in its message.
void expect_file_error(const std::function<void()>& f, const std::string& file, const std::string& where,
                       const std::string& fragment) {
  try {
    f();
    ADD_FAILURE() << "expected a FileError from " << file;
  } catch (const FileError& e) {
    EXPECT_EQ(e.file, file) << e.what();
    EXPECT_EQ(e.where, where) << e.what();
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

// A small scan with the ETH columns as descriptors.
PointCloud eth_scan(int n, std::uint64_t seed) {
  PointCloud c = test::make_room(n, seed);
  c.normals.resize(3, 0);
  Eigen::MatrixXf t(1, n), inten(1, n), line(1, n), id(1, n);
  for (int i = 0; i < n; ++i) {
    t(0, i) = 1000.5f + 0.25f * static_cast<float>(i);
    inten(0, i) = static_cast<float>(i % 7);
    line(0, i) = static_cast<float>(i / 10);
    id(0, i) = static_cast<float>(i % 10);
  }
  c.set_descriptor("Time_in_sec", t);
  c.set_descriptor("Intensities", inten);
  c.set_descriptor("2DscanId", line);
  c.set_descriptor("PointId", id);
  return c;
}

struct EthFixture {
  std::string dir;
  std::vector<PointCloud> scans;
  std::vector<Eigen::Isometry3d> poses;
  Eigen::MatrixXd overlap;
};

EthFixture make_eth(const std::string& name) {
  EthFixture f;
  f.dir = fresh_dir(name) + "/gazebo_summer";
  for (int i = 0; i < 3; ++i) {
    f.scans.push_back(eth_scan(50 + 10 * i, 10 + i));
    f.poses.push_back(test::random_transform(20 + i, 5.0, 90.0));
  }
  f.overlap.resize(3, 3);
  f.overlap << 1, 0.8125, 0.4, 0.7953, 1, 0.123456789, 0.41, 0.1, 1;
  write_eth_fixture(f.dir, "gazebo_summer", f.scans, f.poses, f.overlap);
  return f;
}

// Scans and poses held in memory.
class MemoryDataset : public Dataset {
 public:
  std::vector<PointCloud> scans;
  std::vector<Eigen::Isometry3d> poses;
  std::string name() const override { return "memory"; }
  Environment environment() const override { return Environment::Unknown; }
  int size() const override { return static_cast<int>(poses.size()); }
  PointCloud scan(int i) const override { return scans.empty() ? PointCloud{} : scans[static_cast<std::size_t>(i)]; }
  Eigen::Isometry3d pose(int i) const override { return poses[static_cast<std::size_t>(i)]; }
};

PointCloud transformed(PointCloud c, const Eigen::Isometry3d& T) {
  c.transform(T);
  return c;
}

}  // namespace

// ---------------------------------------------------------------------------------------------- ETH

TEST(EthDataset, FixtureRoundTrips) {
  const EthFixture f = make_eth("eth_roundtrip");
  const EthDataset d(f.dir);
  EXPECT_EQ(d.name(), "gazebo_summer");
  EXPECT_EQ(d.environment(), Environment::SemiStructured);
  ASSERT_EQ(d.size(), 3);
  for (int i = 0; i < 3; ++i) {
    const PointCloud s = d.scan(i);
    EXPECT_EQ(s.points, f.scans[i].points) << i;  // shortest round-trip text: exact
    for (const char* name : {"Time_in_sec", "Intensities", "2DscanId", "PointId"})
      EXPECT_EQ(s.descriptor(name), f.scans[i].descriptor(name)) << name;
    EXPECT_EQ(d.pose(i).matrix(), f.poses[i].matrix()) << i;
    EXPECT_DOUBLE_EQ(d.timestamp(i), 1000.5);
    const PointCloud g = d.global_scan(i);
    EXPECT_LT((g.points - transformed(f.scans[i], f.poses[i]).points).cwiseAbs().maxCoeff(), 1e-5f);
  }
  EXPECT_EQ(d.overlap_matrix(), f.overlap);
  // The published format: every row of the overlap matrix ends with a comma.
  std::istringstream rows(read_text(f.dir + "/global_frame/overlap_gazebo_summer.csv"));
  std::string row;
  int n = 0;
  while (std::getline(rows, row)) {
    EXPECT_EQ(row.back(), ',') << row;
    ++n;
  }
  EXPECT_EQ(n, 3);
  const std::string scan_text = read_text(f.dir + "/local_frame/Hokuyo_0.csv");
  EXPECT_EQ(scan_text.substr(0, scan_text.find('\n')), "Time_in_sec,x,y,z,Intensities,2DscanId,PointId");
}

TEST(EthDataset, EnvironmentsFromSequenceNames) {
  EXPECT_EQ(eth_environment("hauptgebaude"), Environment::Structured);
  EXPECT_EQ(eth_environment("Gazebo_winter"), Environment::SemiStructured);
  EXPECT_EQ(eth_environment("wood_autumn"), Environment::Unstructured);
  EXPECT_EQ(eth_environment("wood_summer"), Environment::Unstructured);
  EXPECT_EQ(eth_environment("apartment"), Environment::Unknown);
}

TEST(EthDataset, ToleratesSpacesInHeadersAndFields) {
  const std::string dir = fresh_dir("eth_spaces") + "/hauptgebaude";
  const EthFixture f = make_eth("eth_spaces_src");
  fs::copy(f.dir, dir, fs::copy_options::recursive);
  fs::rename(dir + "/global_frame/overlap_gazebo_summer.csv", dir + "/global_frame/overlap_hauptgebaude.csv");
  write_text(
      dir + "/local_frame/Hokuyo_1.csv",
      "Time_in_sec, x, y, z, Intensities, 2DscanId, PointId\n 1.5 , 1 , 2 , 3 , 10 , 0 , 0 \n2, 4, 5, 6, 11, 0, 1\n");
  const EthDataset d(dir);
  EXPECT_EQ(d.environment(), Environment::Structured);
  const PointCloud s = d.scan(1);
  ASSERT_EQ(s.size(), 2);
  EXPECT_EQ(s.points.col(1), Eigen::Vector3f(4, 5, 6));
  EXPECT_EQ(s.descriptor("Intensities")(0, 1), 11.f);
}

TEST(EthDataset, MalformedPoseFileNamesFileAndLine) {
  const EthFixture f = make_eth("eth_bad_pose");
  const std::string path = f.dir + "/global_frame/pose_scanner_leica.csv";
  std::string text = read_text(path);
  const std::size_t line3 = text.find('\n', text.find('\n') + 1) + 1;  // drop the last value of line 3
  const std::size_t end3 = text.find('\n', line3);
  text.erase(text.rfind(',', end3), end3 - text.rfind(',', end3));
  write_text(path, text);
  expect_file_error([&] { EthDataset d(f.dir); }, path, "line 3",
                    "expected 18 values (id, timestamp, 16 matrix entries), found 17");

  write_text(path, "poseId, timestamp, T00\n0, 0, 2,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1\n");
  expect_file_error([&] { read_eth_poses(path); }, path, "line 2", "expected a rigid 4x4 transform");
  write_text(path, "poseId, timestamp, T00\n0, 0, 1,0,0,0, 0,1,0,0, 0,0,1,x, 0,0,0,1\n");
  expect_file_error([&] { read_eth_poses(path); }, path, "line 2", "expected a number in column 14, found 'x'");
}

TEST(EthDataset, MalformedOverlapFileNamesFileAndLine) {
  const EthFixture f = make_eth("eth_bad_overlap");
  const std::string path = f.dir + "/global_frame/overlap_gazebo_summer.csv";
  write_text(path, "1,0.5,0.4,\n0.5,1,\n0.4,0.3,1,\n");
  expect_file_error([&] { EthDataset d(f.dir); }, path, "line 2",
                    "expected 3 values (one overlap ratio per scan), found 2");
  write_text(path, "1,0.5,0.4,\n0.5,1,0.2,\n0.4,1.5,1,\n");
  expect_file_error([&] { EthDataset d(f.dir); }, path, "line 3", "expected an overlap ratio in [0, 1] in column 2");
  write_text(path, "1,0.5,\n0.5,1,\n");
  expect_file_error([&] { EthDataset d(f.dir); }, path, "line 1", "expected 3 values");
  write_text(path, "1,0.5,0.4,\n0.5,1,0.2,\n");
  expect_file_error([&] { read_eth_overlap(path); }, path, "line 2", "expected a square matrix of 3 rows, found 2");
}

TEST(EthDataset, MalformedOrMissingScanNamesFile) {
  const EthFixture f = make_eth("eth_bad_scan");
  const std::string path = f.dir + "/local_frame/Hokuyo_2.csv";
  write_text(path, "Time_in_sec,x,y,z,Intensities,2DscanId,PointId\n0,1,2,3,0,0,0\n0,1,2,abc,0,0,1\n");
  const EthDataset d(f.dir);  // scans load on demand
  expect_file_error([&] { d.scan(2); }, path, "line 3", "column 4");
  fs::remove(path);
  expect_file_error([&] { EthDataset d2(f.dir); }, path, "", "missing scan");
}

// ---------------------------------------------------------------------------------------------- pose files

TEST(PoseFiles, TumParsesQuaternionAsXyzw) {
  const std::string path = fresh_dir("tum") + "/poses.txt";
  write_text(path, "# timestamp tx ty tz qx qy qz qw\n1.5 1 2 3 0 0 0.70710678 0.70710678\n2 0 0 0 0 0 0 2\n");
  const std::vector<PoseEntry> p = read_tum_poses(path);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_DOUBLE_EQ(p[0].timestamp, 1.5);
  EXPECT_TRUE(p[0].pose.translation().isApprox(Eigen::Vector3d(1, 2, 3)));
  EXPECT_TRUE(
      (p[0].pose.linear() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY(), 1e-7));  // +90 deg about z
  EXPECT_TRUE(p[1].pose.linear().isApprox(Eigen::Matrix3d::Identity()));                          // normalized
  EXPECT_EQ(read_poses(path).size(), 2u);  // auto-detected as TUM

  write_text(path, "1.5 1 2 3 0 0 0 1\n2 0 0 0 0 0 1\n");
  expect_file_error([&] { read_tum_poses(path); }, path, "line 2",
                    "expected 8 values (timestamp tx ty tz qx qy qz qw), found 7");
  write_text(path, "1.5 1 2 3 0 0 0 0\n");
  expect_file_error([&] { read_tum_poses(path); }, path, "line 1", "non-zero quaternion");
}

TEST(PoseFiles, KittiParsesRowMajor3x4) {
  const std::string path = fresh_dir("kitti") + "/poses.txt";
  write_text(path, "1 0 0 1 0 1 0 2 0 0 1 3\n0 -1 0 4 1 0 0 5 0 0 1 6\n");
  const std::vector<PoseEntry> p = read_kitti_poses(path);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_TRUE(p[0].pose.isApprox(Eigen::Isometry3d(Eigen::Translation3d(1, 2, 3))));
  EXPECT_TRUE((p[1].pose * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d(4, 6, 6)));
  EXPECT_EQ(read_poses(path).size(), 2u);  // auto-detected as KITTI

  write_text(path, "1 0 0 1 0 1 0 2 0 0 1 3\n1 0 0 1 0 1 0 2 0 0 1\n");
  expect_file_error([&] { read_kitti_poses(path); }, path, "line 2", "expected 12 values");
  write_text(path, "2 0 0 1 0 1 0 2 0 0 1 3\n");
  expect_file_error([&] { read_kitti_poses(path); }, path, "line 1", "orthonormal rotation");
  write_text(path, "1 2 3 4 5\n");
  expect_file_error([&] { read_poses(path); }, path, "line 1", "expected 8 values (TUM");
}

// ---------------------------------------------------------------------------------------------- scan lists

TEST(ScanListDataset, CsvPoseFileNamesTheClouds) {
  const std::string dir = fresh_dir("scanlist_csv");
  fs::create_directories(dir + "/clouds");
  std::vector<PointCloud> clouds;
  for (int i = 0; i < 3; ++i) {
    clouds.push_back(test::make_room(40, 30 + i));
    clouds.back().normals.resize(3, 0);
    write_cloud(dir + "/clouds/s" + std::to_string(i) + ".csv", clouds.back());
  }
  write_text(dir + "/list.csv",
             "file,tx,ty,tz,qx,qy,qz,qw\nclouds/s2.csv, 1,2,3, 0,0,0,1\nclouds/s0.csv,0,0,0,0,0,0.70710678,0.70710678\n"
             "clouds/s1.csv,0,0,0,0,0,0,1\n");
  ScanListOptions o;
  o.environment = Environment::Structured;
  const ScanListDataset d(dir + "/list.csv", o);
  EXPECT_EQ(d.name(), "list");
  EXPECT_EQ(d.environment(), Environment::Structured);
  ASSERT_EQ(d.size(), 3);
  EXPECT_EQ(d.scan(0).points, clouds[2].points);
  EXPECT_EQ(d.scan(1).points, clouds[0].points);
  EXPECT_TRUE(d.pose(0).translation().isApprox(Eigen::Vector3d(1, 2, 3)));
  EXPECT_TRUE((d.pose(1) * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY(), 1e-7));

  write_text(dir + "/list.csv", "clouds/s2.csv,1,2,3,0,0,0,1\nclouds/missing.csv,0,0,0,0,0,0,1\n");
  expect_file_error([&] { ScanListDataset bad(dir + "/list.csv"); }, (fs::path(dir) / "clouds/missing.csv").string(),
                    "", "missing cloud");
  write_text(dir + "/list.csv", "clouds/s2.csv,1,2,3,0,0,0,1\nclouds/s1.csv,0,0,0,0,0,1\n");
  expect_file_error([&] { ScanListDataset bad(dir + "/list.csv"); }, dir + "/list.csv", "line 2", "expected 8 values");
}

TEST(ScanListDataset, SortedFolderWithTumPoses) {
  const std::string dir = fresh_dir("scanlist_folder");
  fs::create_directories(dir + "/clouds");
  for (const char* name : {"b", "a", "c"}) {
    PointCloud c = test::make_room(20, name[0]);
    c.normals.resize(3, 0);
    write_cloud(dir + "/clouds/" + name + ".xyz", c);
  }
  write_text(dir + "/clouds/notes.md", "not a cloud");
  write_text(dir + "/poses.txt", "0 0 0 0 0 0 0 1\n1 1 0 0 0 0 0 1\n2 2 0 0 0 0 0 1\n");
  ScanListOptions o;
  o.cloud_dir = dir + "/clouds";
  const ScanListDataset d(dir + "/poses.txt", o);
  ASSERT_EQ(d.size(), 3);
  EXPECT_EQ(fs::path(d.file(0)).filename(), "a.xyz");
  EXPECT_EQ(fs::path(d.file(2)).filename(), "c.xyz");
  EXPECT_DOUBLE_EQ(d.pose(2).translation().x(), 2.0);
  EXPECT_EQ(d.scan(1).size(), 20);

  write_text(dir + "/poses.txt", "0 0 0 0 0 0 0 1\n1 1 0 0 0 0 0 1\n");
  expect_file_error([&] { ScanListDataset bad(dir + "/poses.txt", o); }, dir + "/poses.txt", "", "has 2 poses but");
}

// ---------------------------------------------------------------------------------------------- overlap

TEST(Overlap, SelfIsOneDisjointIsZeroSubsetIsItsShare) {
  const PointCloud room = test::make_room(3000, 5);
  EXPECT_DOUBLE_EQ(overlap(room, room), 1.0);
  const PointCloud far = transformed(room, Eigen::Isometry3d(Eigen::Translation3d(100, 0, 0)));
  EXPECT_DOUBLE_EQ(overlap(far, room), 0.0);
  EXPECT_DOUBLE_EQ(overlap(room, far, OverlapOptions{0.1, 3.0, 4}), 0.0);
  // With a tiny threshold only identical points overlap: a reference holding 1/3 of the reading gives 1/3.
  PointCloud third = room;
  std::vector<Index> keep;
  for (Index i = 0; i < room.size(); i += 3) keep.push_back(i);
  third.select(keep);
  EXPECT_DOUBLE_EQ(overlap(room, third, OverlapOptions{1e-6, 0, 4}), 1000.0 / 3000.0);
  EXPECT_DOUBLE_EQ(overlap(third, room, OverlapOptions{1e-6, 0, 4}), 1.0);  // not symmetric
}

TEST(Overlap, MatrixPlacesScansByTheirPoses) {
  const PointCloud room = test::make_room(2000, 6);
  MemoryDataset d;
  for (int i = 0; i < 3; ++i) {
    d.poses.push_back(test::random_transform(40 + i, 3.0, 45.0));
    d.scans.push_back(transformed(room, d.poses.back().inverse()));  // all coincide in the world
  }
  d.poses.push_back(Eigen::Isometry3d(Eigen::Translation3d(0, 200, 0)));
  d.scans.push_back(room);
  const Eigen::MatrixXd m = compute_overlap_matrix(d);
  EXPECT_TRUE(m.topLeftCorner(3, 3).isApprox(Eigen::MatrixXd::Ones(3, 3), 1e-3)) << m;
  EXPECT_EQ(m.row(3).head(3).norm() + m.col(3).head(3).norm(), 0.0) << m;
  EXPECT_EQ(m(3, 3), 1.0);
}

// ---------------------------------------------------------------------------------------------- derived pairs

class DerivedPairs : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scan_ = new PointCloud(read_cloud(test::data_path("libpointmatcher/outdoor-cloud.00000.vtk")));
  }
  static void TearDownTestSuite() { delete scan_; }
  static PointCloud* scan_;
};
PointCloud* DerivedPairs::scan_ = nullptr;

TEST_F(DerivedPairs, RequestedOverlapAndExactTruth) {
  for (double target : {0.45, 0.7, 0.95}) {
    DerivedPairOptions o;
    o.overlap = target;
    o.seed = 7;
    const DerivedPair p = derive_pair(*scan_, o);
    EXPECT_NEAR(p.overlap, target, 0.05) << target;
    // Independently re-measured in the reference frame through the truth.
    EXPECT_NEAR(overlap(transformed(p.reading, p.truth), p.reference, o.measure), p.overlap, 1e-3);
    ASSERT_EQ(p.reading.size(), static_cast<Index>(p.reading_ids.size()));
    ASSERT_GT(p.reading.size(), 1000);
    float worst = 0;
    for (Index k = 0; k < p.reading.size(); ++k) {
      const Eigen::Vector3d back = p.truth * p.reading.points.col(k).cast<double>();
      worst =
          std::max(worst, (back.cast<float>() - scan_->points.col(p.reading_ids[static_cast<std::size_t>(k)])).norm());
    }
    EXPECT_LT(worst, 1e-4f) << target;  // noise-free: truth maps the reading exactly onto the scan
    for (Index k = 0; k < p.reference.size(); ++k)
      ASSERT_EQ(p.reference.points.col(k), scan_->points.col(p.reference_ids[static_cast<std::size_t>(k)]));
    EXPECT_FALSE(p.truth.isApprox(Eigen::Isometry3d::Identity()));
  }
}

TEST_F(DerivedPairs, RangeNoiseIsAlongTheRayAndSeedDeterministic) {
  DerivedPairOptions o;
  o.overlap = 0.6;
  o.range_noise = 0.02;
  o.seed = 11;
  const DerivedPair p = derive_pair(*scan_, o), again = derive_pair(*scan_, o);
  EXPECT_NEAR(p.overlap, 0.6, 0.05);
  EXPECT_EQ(p.reading.points, again.reading.points);
  EXPECT_EQ(p.truth.matrix(), again.truth.matrix());
  double moved = 0;
  for (Index k = 0; k < p.reference.size(); ++k) {
    const Eigen::Vector3d src = scan_->points.col(p.reference_ids[static_cast<std::size_t>(k)]).cast<double>();
    const Eigen::Vector3d d = p.reference.points.col(k).cast<double>() - src;
    EXPECT_LT(d.cross(src.normalized()).norm(), 1e-4) << k;  // radial only
    moved += d.squaredNorm();
  }
  EXPECT_NEAR(std::sqrt(moved / static_cast<double>(p.reference.size())), 0.02, 0.002);
  o.seed = 12;
  EXPECT_NE(derive_pair(*scan_, o).reading_ids, p.reading_ids);
}

TEST_F(DerivedPairs, AsTwoScanDataset) {
  DerivedPairOptions o;
  o.overlap = 0.8;
  const DerivedPairDataset d("derived", derive_pair(*scan_, o), Environment::Structured);
  ASSERT_EQ(d.size(), 2);
  const std::vector<ScanPair> pairs = select_pairs(d, 12, 0.4, 1.0);
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_EQ(pairs[0].reference, 0);
  EXPECT_EQ(pairs[0].reading, 1);
  EXPECT_DOUBLE_EQ(pairs[0].overlap, d.pair().overlap);
  EXPECT_TRUE(pairs[0].truth.isApprox(d.pair().truth));
}

// ---------------------------------------------------------------------------------------------- pair selection

TEST(SelectPairs, OverlapsSpreadUniformlyOverTheRange) {
  const int n = 30;
  MemoryDataset d;
  Eigen::MatrixXd m(n, n);
  Rng rng(3);
  for (int i = 0; i < n; ++i) d.poses.push_back(test::random_transform(100 + i, 10.0, 180.0));
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) m(r, c) = r == c ? 1.0 : rng.uniform();
  const std::vector<ScanPair> pairs = select_pairs(d, m, 12, 0.4, 1.0, 1);
  ASSERT_EQ(pairs.size(), 12u);
  const double ideal = 0.6 / 12, limit = 1.5 * ideal;
  EXPECT_LT(pairs.front().overlap - 0.4, limit);
  EXPECT_LT(1.0 - pairs.back().overlap, limit);
  std::set<std::pair<int, int>> seen;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const ScanPair& p = pairs[k];
    EXPECT_NE(p.reference, p.reading);
    EXPECT_GE(p.overlap, 0.4);
    EXPECT_LE(p.overlap, 1.0);
    EXPECT_EQ(p.overlap, m(p.reference, p.reading));
    EXPECT_TRUE(seen.insert({std::min(p.reference, p.reading), std::max(p.reference, p.reading)}).second);
    EXPECT_TRUE(p.truth.isApprox(d.poses[p.reference].inverse() * d.poses[p.reading]));
    if (k) {
      EXPECT_GE(p.overlap, pairs[k - 1].overlap);  // sorted
      EXPECT_LT(p.overlap - pairs[k - 1].overlap, limit) << k;
    }
  }
  EXPECT_EQ(select_pairs(d, m, 12, 0.4, 1.0, 1).front().reading, pairs.front().reading);  // deterministic
}

TEST(SelectPairs, FewerCandidatesGiveFewerPairsAndEthUsesItsMatrix) {
  const EthFixture f = make_eth("eth_pairs");
  const EthDataset d(f.dir);
  const std::vector<ScanPair> pairs = select_pairs(d, 12, 0.4, 1.0);
  // Off-diagonal overlaps >= 0.4: (0,1) .8125, (0,2) .4, (1,0) .7953, (2,0) .41 -> two unordered pairs.
  ASSERT_EQ(pairs.size(), 2u);
  for (const ScanPair& p : pairs) {
    EXPECT_EQ(p.overlap, f.overlap(p.reference, p.reading));
    EXPECT_TRUE(p.truth.isApprox(f.poses[p.reference].inverse() * f.poses[p.reading]));
  }
  EXPECT_LT(pairs[0].overlap, 0.5);
  EXPECT_GT(pairs[1].overlap, 0.79);
}
