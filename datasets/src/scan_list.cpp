#include "robicp/datasets/scan_list.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "robicp/error.hpp"
#include "robicp/io/io.hpp"

namespace robicp::study {

namespace fs = std::filesystem;

namespace {
bool is_cloud_file(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  static const char* const exts[] = {".ply", ".pcd", ".vtk", ".csv", ".bin", ".xyz", ".txt"};
  return std::find(std::begin(exts), std::end(exts), ext) != std::end(exts);
}

// The folder's cloud files sorted by name, without the pose file itself.
std::vector<std::string> folder_clouds(const fs::path& dir, const fs::path& pose_file) {
  if (!fs::is_directory(dir)) throw FileError(dir.string(), "", "missing folder of clouds");
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file() && is_cloud_file(e.path()) && !fs::equivalent(e.path(), pose_file))
      files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  return files;
}
}  // namespace

ScanListDataset::ScanListDataset(const std::string& pose_file, ScanListOptions options)
    : name_(options.name.empty() ? fs::path(pose_file).stem().string() : options.name),
      environment_(options.environment) {
  const std::vector<PoseEntry> entries = read_poses(pose_file, options.format);
  const fs::path base = fs::path(pose_file).parent_path();
  const bool named = !entries.front().file.empty();
  if (named) {
    for (const PoseEntry& e : entries)
      files_.push_back((fs::path(e.file).is_absolute() ? fs::path(e.file) : base / e.file).string());
  } else {
    files_ = folder_clouds(options.cloud_dir.empty() ? base : fs::path(options.cloud_dir), pose_file);
    if (files_.size() != entries.size())
      throw FileError(pose_file, "",
                      "has " + std::to_string(entries.size()) + " poses but the folder of clouds has " +
                          std::to_string(files_.size()) + " cloud files");
  }
  for (const std::string& f : files_)
    if (!fs::exists(f)) throw FileError(f, "", "missing cloud listed in " + pose_file);
  for (const PoseEntry& e : entries) poses_.push_back(e.pose);
}

void ScanListDataset::check(int i) const {
  if (i < 0 || i >= size())
    throw Error("ScanListDataset " + name_ + ": scan " + std::to_string(i) + " out of range [0, " +
                std::to_string(size()) + ")");
}

PointCloud ScanListDataset::scan(int i) const { return read_cloud(file(i)); }

Eigen::Isometry3d ScanListDataset::pose(int i) const {
  check(i);
  return poses_[static_cast<std::size_t>(i)];
}

const std::string& ScanListDataset::file(int i) const {
  check(i);
  return files_[static_cast<std::size_t>(i)];
}

}  // namespace robicp::study
