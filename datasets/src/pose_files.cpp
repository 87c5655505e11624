#include "robicp/datasets/pose_files.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>

#include "number_lines.hpp"
#include "rigid.hpp"
#include "robicp/error.hpp"

namespace robicp::study {

using detail::LineReader;
using Fields = std::vector<std::string_view>;

namespace {
// v = tx ty tz qx qy qz qw.
Eigen::Isometry3d from_tq(const LineReader& in, const double* v) {
  const Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);  // Eigen takes (w, x, y, z)
  if (!q.coeffs().allFinite() || !(q.norm() > 1e-9)) in.fail("expected a non-zero quaternion (qx qy qz qw)");
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = q.normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
  return T;
}

template <typename Parse>
std::vector<PoseEntry> read_lines(const std::string& path, Parse parse) {
  LineReader in(path);
  std::vector<PoseEntry> out;
  std::string_view line;
  while (in.next(line)) parse(in, detail::split_fields(line), out);
  if (out.empty()) in.fail("expected one pose per line, found none");
  return out;
}
}  // namespace

std::vector<PoseEntry> read_tum_poses(const std::string& path) {
  return read_lines(path, [](const LineReader& in, const Fields& f, std::vector<PoseEntry>& out) {
    const std::vector<double> v = detail::parse_numbers(in, f, 8, "timestamp tx ty tz qx qy qz qw");
    PoseEntry e;
    e.timestamp = v[0];
    e.pose = from_tq(in, v.data() + 1);
    out.push_back(e);
  });
}

std::vector<PoseEntry> read_kitti_poses(const std::string& path) {
  return read_lines(path, [](const LineReader& in, const Fields& f, std::vector<PoseEntry>& out) {
    const std::vector<double> v = detail::parse_numbers(in, f, 12, "a 3x4 matrix [R | t], row-major");
    Eigen::Matrix<double, 3, 4> m;
    for (int k = 0; k < 12; ++k) m(k / 4, k % 4) = v[static_cast<std::size_t>(k)];
    if (!m.allFinite() || !detail::is_rotation(m.leftCols<3>()))
      in.fail("expected an orthonormal rotation R in [R | t]");
    PoseEntry e;
    e.pose.linear() = m.leftCols<3>();
    e.pose.translation() = m.col(3);
    out.push_back(e);
  });
}

std::vector<PoseEntry> read_csv_poses(const std::string& path) {
  std::size_t columns = 0;  // 8 (with a file) or 7, fixed by the first line
  return read_lines(path, [&](const LineReader& in, const Fields& f, std::vector<PoseEntry>& out) {
    double tx;
    const bool first = columns == 0;
    if (first) {
      if (f.size() != 7 && f.size() != 8)
        in.fail("expected 8 columns (file,tx,ty,tz,qx,qy,qz,qw) or 7 (tx,...,qw), found " + std::to_string(f.size()));
      columns = f.size();
      if (!detail::parse_number(f[columns - 7], tx)) return;  // a header line
    }
    const bool has_file = columns == 8;
    if (f.size() != columns || (has_file && f[0].empty()))
      in.fail("expected " + std::to_string(columns) + " values (" + (has_file ? "file," : "") +
              "tx,ty,tz,qx,qy,qz,qw), found " + std::to_string(f.size()));
    const Fields numbers(f.begin() + (has_file ? 1 : 0), f.end());
    const std::vector<double> v = detail::parse_numbers(in, numbers, 7, "tx,ty,tz,qx,qy,qz,qw");
    PoseEntry e;
    if (has_file) e.file = std::string(f[0]);
    e.pose = from_tq(in, v.data());
    out.push_back(e);
  });
}

std::vector<PoseEntry> read_poses(const std::string& path, PoseFormat format) {
  if (format == PoseFormat::Auto) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    if (ext == ".csv") return read_csv_poses(path);
    LineReader in(path);
    std::string_view line;
    if (!in.next(line)) in.fail("expected one pose per line, found none");
    const std::size_t n = detail::split_fields(line).size();
    if (n != 8 && n != 12)
      in.fail("expected 8 values (TUM: timestamp tx ty tz qx qy qz qw) or 12 (KITTI: 3x4 matrix), found " +
              std::to_string(n));
    format = n == 8 ? PoseFormat::Tum : PoseFormat::Kitti;
  }
  switch (format) {
    case PoseFormat::Tum:
      return read_tum_poses(path);
    case PoseFormat::Kitti:
      return read_kitti_poses(path);
    default:
      return read_csv_poses(path);
  }
}

void write_tum_poses(const std::string& path, const std::vector<PoseEntry>& poses) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw robicp::FileError(path, "", "cannot write the trajectory");
  std::fprintf(f, "# timestamp tx ty tz qx qy qz qw\n");
  for (const PoseEntry& e : poses) {
    const Eigen::Quaterniond q(e.pose.linear());
    const Eigen::Vector3d t = e.pose.translation();
    std::fprintf(f, "%.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", e.timestamp, t.x(), t.y(), t.z(), q.x(), q.y(),
                 q.z(), q.w());
  }
  if (std::fclose(f) != 0) throw robicp::FileError(path, "", "cannot write the trajectory (disk full?)");
}

void write_kitti_poses(const std::string& path, const std::vector<Eigen::Isometry3d>& poses) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw robicp::FileError(path, "", "cannot write the poses");
  for (const Eigen::Isometry3d& T : poses)
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) std::fprintf(f, "%.17g%c", T.matrix()(r, c), r == 2 && c == 3 ? '\n' : ' ');
  if (std::fclose(f) != 0) throw robicp::FileError(path, "", "cannot write the poses (disk full?)");
}

}  // namespace robicp::study
