#include <filesystem>

#include "robicp/datasets/eth.hpp"
#include "robicp/error.hpp"
#include "robicp/io/csv.hpp"

namespace robicp::study {

namespace fs = std::filesystem;

namespace {
// The published folder name, or the one the ETH archives use.
std::string pick_dir(const fs::path& root, const char* name, const char* alt) {
  if (fs::is_directory(root / name)) return (root / name).string();
  if (fs::is_directory(root / alt)) return (root / alt).string();
  throw FileError((root / name).string(), "", std::string("missing folder (expected ") + name + " or " + alt + ")");
}

std::string folder_name(const std::string& root) {
  fs::path p = fs::path(root).lexically_normal();
  if (p.filename().empty()) p = p.parent_path();  // "dir/" -> "dir"
  return p.filename().string();
}

// overlap_<sequence>.csv, else the folder's only overlap_*.csv (sequence names differ in case across copies).
std::string overlap_file(const fs::path& global, const std::string& sequence) {
  const fs::path exact = global / ("overlap_" + sequence + ".csv");
  if (fs::exists(exact)) return exact.string();
  std::vector<fs::path> found;
  for (const auto& e : fs::directory_iterator(global)) {
    const std::string f = e.path().filename().string();
    if (f.rfind("overlap_", 0) == 0 && e.path().extension() == ".csv") found.push_back(e.path());
  }
  if (found.size() == 1) return found[0].string();
  throw FileError(
      exact.string(), "",
      found.empty() ? "missing overlap matrix" : "missing, and several other overlap_*.csv files are present");
}
}  // namespace

EthDataset::EthDataset(const std::string& root, std::string sequence)
    : local_dir_(pick_dir(root, "local_frame", "csv_local")),
      global_dir_(pick_dir(root, "global_frame", "csv_global")),
      sequence_(sequence.empty() ? folder_name(root) : std::move(sequence)) {
  poses_ = read_eth_poses(global_dir_ + "/pose_scanner_leica.csv");
  overlap_ = read_eth_overlap(overlap_file(global_dir_, sequence_), size());
  for (const EthPose& p : poses_) {  // fail now rather than hours into a study
    const std::string f = local_dir_ + "/Hokuyo_" + std::to_string(p.id) + ".csv";
    if (!fs::exists(f))
      throw FileError(f, "", "missing scan (pose_scanner_leica.csv lists pose id " + std::to_string(p.id) + ")");
  }
}

const EthPose& EthDataset::at(int i) const {
  if (i < 0 || i >= size())
    throw Error("EthDataset " + sequence_ + ": scan " + std::to_string(i) + " out of range [0, " +
                std::to_string(size()) + ")");
  return poses_[static_cast<std::size_t>(i)];
}

PointCloud EthDataset::scan(int i) const {
  return read_csv(local_dir_ + "/Hokuyo_" + std::to_string(at(i).id) + ".csv");
}

PointCloud EthDataset::global_scan(int i) const {
  return read_csv(global_dir_ + "/PointCloud" + std::to_string(at(i).id) + ".csv");
}

Eigen::Isometry3d EthDataset::pose(int i) const { return at(i).pose; }
double EthDataset::timestamp(int i) const { return at(i).timestamp; }

}  // namespace robicp::study
