// Readers of the ETH datasets' pose and overlap files.
#include <cctype>
#include <cmath>
#include <set>

#include "number_lines.hpp"
#include "rigid.hpp"
#include "robicp/datasets/eth.hpp"

namespace robicp::study {

using detail::LineReader;

Environment eth_environment(const std::string& sequence) {
  std::string s;
  for (char c : sequence) s += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (s == "hauptgebaude") return Environment::Structured;
  if (s == "gazebo_summer" || s == "gazebo_winter") return Environment::SemiStructured;
  if (s == "wood_summer" || s == "wood_autumn") return Environment::Unstructured;
  return Environment::Unknown;
}

namespace {
bool all_numbers(const std::vector<std::string_view>& fields) {
  double v;
  for (std::string_view f : fields)
    if (!detail::parse_number(f, v)) return false;
  return !fields.empty();
}

EthPose parse_pose(const LineReader& in, const std::vector<std::string_view>& fields) {
  const std::vector<double> v = detail::parse_numbers(in, fields, 18, "id, timestamp, 16 matrix entries");
  if (v[0] < 0 || v[0] != std::floor(v[0]) || v[0] > 1e9)
    in.fail("expected a non-negative integer pose id in column 1, found " + detail::quote(fields[0]));
  Eigen::Matrix4d m;
  for (int k = 0; k < 16; ++k) m(k / 4, k % 4) = v[static_cast<std::size_t>(2 + k)];
  const bool last_row = (m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() < 1e-6;
  if (!last_row || !m.allFinite() || !detail::is_rotation(m.topLeftCorner<3, 3>()))
    in.fail("expected a rigid 4x4 transform (orthonormal rotation, last row 0 0 0 1)");
  EthPose p;
  p.id = static_cast<int>(v[0]);
  p.timestamp = v[1];
  p.pose.matrix() = m;
  return p;
}
}  // namespace

std::vector<EthPose> read_eth_poses(const std::string& path) {
  LineReader in(path);
  std::vector<EthPose> poses;
  std::set<int> ids;
  std::string_view line;
  bool first = true;
  while (in.next(line)) {
    const std::vector<std::string_view> fields = detail::split_fields(line);
    if (first && !all_numbers(fields)) {  // the header: poseId, timestamp, T00, ..., T33
      first = false;
      continue;
    }
    first = false;
    poses.push_back(parse_pose(in, fields));
    if (!ids.insert(poses.back().id).second) in.fail("pose id " + std::to_string(poses.back().id) + " appears twice");
  }
  if (poses.empty()) in.fail("expected a header line and one line per scan, found no pose");
  return poses;
}

Eigen::MatrixXd read_eth_overlap(const std::string& path, int n) {
  LineReader in(path);
  std::vector<std::vector<double>> rows;
  std::string_view line;
  while (in.next(line)) {
    const std::vector<std::string_view> fields = detail::split_fields(line);
    const std::size_t expected = n > 0 ? static_cast<std::size_t>(n) : rows.empty() ? fields.size() : rows[0].size();
    rows.push_back(detail::parse_numbers(in, fields, expected, "one overlap ratio per scan"));
    for (std::size_t c = 0; c < expected; ++c)
      if (!(rows.back()[c] >= 0 && rows.back()[c] <= 1))
        in.fail("expected an overlap ratio in [0, 1] in column " + std::to_string(c + 1) + ", found " +
                detail::quote(fields[c]));
  }
  if (rows.empty()) in.fail("expected rows of overlap ratios, found none");
  const std::size_t cols = rows[0].size();
  if (rows.size() != cols)
    in.fail("expected a square matrix of " + std::to_string(cols) + " rows, found " + std::to_string(rows.size()));
  Eigen::MatrixXd m(static_cast<Index>(rows.size()), static_cast<Index>(cols));
  for (std::size_t r = 0; r < rows.size(); ++r)
    for (std::size_t c = 0; c < cols; ++c) m(static_cast<Index>(r), static_cast<Index>(c)) = rows[r][c];
  return m;
}

}  // namespace robicp::study
