// Writer of the ETH layout, so tests build a tiny dataset in exactly the published format.
#include <charconv>
#include <filesystem>
#include <fstream>

#include "robicp/datasets/eth.hpp"
#include "robicp/error.hpp"

namespace robicp::study {

namespace fs = std::filesystem;

namespace {
// Shortest text that reads back to the same value.
template <typename T>
void append(std::string& out, T v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  if (!f || !f.write(text.data(), static_cast<std::streamsize>(text.size())) || !f.flush())
    throw FileError(path.string(), "", "write failed");
}

// A 1-row descriptor's value, or `fallback` when the cloud has none.
float value_or(const PointCloud& c, const char* name, Index i, float fallback) {
  const auto it = c.descriptors.find(name);
  return it != c.descriptors.end() && it->second.rows() == 1 ? it->second(0, i) : fallback;
}

std::string scan_csv(const PointCloud& c) {
  std::string out = "Time_in_sec,x,y,z,Intensities,2DscanId,PointId\n";
  for (Index i = 0; i < c.size(); ++i) {
    const float row[7] = {value_or(c, "Time_in_sec", i, 0.f),
                          c.points(0, i),
                          c.points(1, i),
                          c.points(2, i),
                          value_or(c, "Intensities", i, -1.f),
                          value_or(c, "2DscanId", i, 0.f),
                          value_or(c, "PointId", i, static_cast<float>(i))};
    for (int k = 0; k < 7; ++k) {
      if (k) out += ',';
      append(out, row[k]);
    }
    out += '\n';
  }
  return out;
}

std::string pose_csv(const std::vector<PointCloud>& scans, const std::vector<Eigen::Isometry3d>& poses) {
  std::string out =
      "poseId, timestamp, T00, T01, T02, T03, T10, T11, T12, T13, T20, T21, T22, T23, T30, T31, T32, T33\n";
  for (std::size_t i = 0; i < poses.size(); ++i) {
    out += std::to_string(i) + ", ";
    append(out, scans[i].empty() ? 0.0 : static_cast<double>(value_or(scans[i], "Time_in_sec", 0, 0.f)));
    for (int k = 0; k < 16; ++k) {
      out += ", ";
      append(out, poses[i].matrix()(k / 4, k % 4));
    }
    out += '\n';
  }
  return out;
}

std::string overlap_csv(const Eigen::MatrixXd& m) {
  std::string out;
  for (Index r = 0; r < m.rows(); ++r) {
    for (Index c = 0; c < m.cols(); ++c) {
      append(out, m(r, c));
      out += ',';  // every value, the last one too: the published files end rows with ','
    }
    out += '\n';
  }
  return out;
}
}  // namespace

void write_eth_fixture(const std::string& dir, const std::string& sequence, const std::vector<PointCloud>& scans,
                       const std::vector<Eigen::Isometry3d>& poses, const Eigen::MatrixXd& overlap) {
  const Index n = static_cast<Index>(scans.size());
  if (static_cast<Index>(poses.size()) != n || overlap.rows() != n || overlap.cols() != n)
    throw Error("write_eth_fixture: expected as many poses and an n x n overlap matrix for " + std::to_string(n) +
                " scans");
  const fs::path root(dir), local = root / "local_frame", global = root / "global_frame";
  fs::create_directories(local);
  fs::create_directories(global);
  for (std::size_t i = 0; i < scans.size(); ++i) {
    write_text(local / ("Hokuyo_" + std::to_string(i) + ".csv"), scan_csv(scans[i]));
    PointCloud world = scans[i];
    world.transform(poses[i]);
    write_text(global / ("PointCloud" + std::to_string(i) + ".csv"), scan_csv(world));
  }
  write_text(global / "pose_scanner_leica.csv", pose_csv(scans, poses));
  write_text(global / ("overlap_" + sequence + ".csv"), overlap_csv(overlap));
}

}  // namespace robicp::study
