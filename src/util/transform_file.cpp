#include "robicp/util/transform_file.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "robicp/error.hpp"

namespace robicp {

std::optional<Eigen::Isometry3d> rigid_transform(const Eigen::Matrix4d& M) {
  const Eigen::Matrix3d R = M.topLeftCorner<3, 3>();
  if (!M.allFinite() || (R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-4 ||
      std::abs(R.determinant() - 1) > 1e-4 || (M.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > 1e-9)
    return std::nullopt;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  // Re-orthonormalize so a matrix printed with 6 digits stays a rotation.
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  T.linear() = svd.matrixU() * svd.matrixV().transpose();
  T.translation() = M.topRightCorner<3, 1>();
  return T;
}

Eigen::Isometry3d read_transform(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw FileError(path, "", "cannot open");
  Eigen::Matrix4d M;
  int row = 0, line_no = 0;
  std::string line;
  while (row < 4 && std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r,") == std::string::npos || line[line.find_first_not_of(" \t")] == '#') continue;
    for (char& c : line)
      if (c == ',') c = ' ';
    std::istringstream ss(line);
    for (int c = 0; c < 4; ++c)
      if (!(ss >> M(row, c)) || !std::isfinite(M(row, c)))
        throw FileError(path, "line " + std::to_string(line_no), "expected 4 finite numbers (row " + std::to_string(row + 1) + " of a 4x4 matrix)");
    ++row;
  }
  if (row < 4) throw FileError(path, "line " + std::to_string(line_no), "expected 4 rows of a 4x4 matrix, found " + std::to_string(row));
  const std::optional<Eigen::Isometry3d> T = rigid_transform(M);
  if (!T) throw FileError(path, "", "not a rigid transform (rotation part not orthonormal or last row not 0 0 0 1)");
  return *T;
}

std::string format_transform(const Eigen::Matrix4d& M, int digits) {
  std::string out;
  char buf[160];
  for (int r = 0; r < 4; ++r) {
    std::snprintf(buf, sizeof buf, "%.*g %.*g %.*g %.*g\n", digits, M(r, 0), digits, M(r, 1), digits, M(r, 2), digits,
                  M(r, 3));
    out += buf;
  }
  return out;
}

std::string format_transform(const Eigen::Isometry3d& T, int digits) { return format_transform(T.matrix(), digits); }

void write_transform(const std::string& path, const Eigen::Matrix4d& M) {
  std::ofstream out(path);
  out << format_transform(M, 17);  // reads back exactly
  if (!out) throw FileError(path, "", "cannot write");
}

void write_transform(const std::string& path, const Eigen::Isometry3d& T) { write_transform(path, T.matrix()); }

}  // namespace robicp
