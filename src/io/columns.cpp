#include "columns.hpp"

#include <algorithm>
#include <cctype>
#include <set>

#include "binary.hpp"
#include "robicp/error.hpp"
#include "text_scanner.hpp"

namespace robicp::io_detail {

namespace {
std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

int point_row(const std::string& lname) { return lname == "x" ? 0 : lname == "y" ? 1 : lname == "z" ? 2 : -1; }

int normal_row(const std::string& lname) {
  static const char* const names[][3] = {{"nx", "ny", "nz"}, {"normal_x", "normal_y", "normal_z"}};
  for (const auto& set : names)
    for (int r = 0; r < 3; ++r)
      if (lname == set[r]) return r;
  return -1;
}

// "name_<index>" -> (name, index); index -1 when the name has no such suffix.
std::pair<std::string, int> split_index(const std::string& name) {
  const std::size_t us = name.rfind('_');
  if (us == std::string::npos || us == 0 || us + 1 == name.size() || name.size() - us > 4) return {name, -1};
  int index = 0;
  for (std::size_t i = us + 1; i < name.size(); ++i) {
    if (!std::isdigit(static_cast<unsigned char>(name[i]))) return {name, -1};
    index = index * 10 + (name[i] - '0');
  }
  return {name.substr(0, us), index};
}
}  // namespace

std::string sanitize_name(std::string_view name) {
  std::string out;
  for (char c : name) {
    const bool keep = std::isalnum(static_cast<unsigned char>(c)) || c == '_';
    if (keep)
      out += c;
    else if (!out.empty() && out.back() != '_')
      out += '_';
  }
  while (!out.empty() && out.back() == '_') out.pop_back();
  return out;
}

std::uint64_t capacity_for(std::uint64_t count, std::uint64_t min_bytes, std::uint64_t bytes_left) {
  return min_bytes == 0 ? count : std::min(count, bytes_left / min_bytes + 1);
}

CloudBuilder::CloudBuilder(const std::vector<std::string>& names, const std::string& file, const std::string& where) {
  plan_.assign(names.size(), Plan{Skip, 0, {}});
  int point_col[3] = {-1, -1, -1}, normal_col[3] = {-1, -1, -1};
  std::set<std::string> taken;
  auto claim = [&](const std::string& name) {
    if (!taken.insert(name).second) throw FileError(file, where, "column '" + name + "' appears twice");
  };
  for (std::size_t c = 0; c < names.size(); ++c) {
    if (names[c].empty()) continue;
    const std::string l = lower(names[c]);
    if (int r = point_row(l); r >= 0) {
      claim(l);
      point_col[r] = static_cast<int>(c);
    } else if (int nr = normal_row(l); nr >= 0) {
      if (normal_col[nr] >= 0) throw FileError(file, where, "column '" + names[c] + "' appears twice");
      normal_col[nr] = static_cast<int>(c);
    }
  }
  if (point_col[0] < 0 || point_col[1] < 0)
    throw FileError(file, where,
                    std::string("expected columns named x and y, found no '") + (point_col[0] < 0 ? "x" : "y") + "'");
  has_z_ = point_col[2] >= 0;
  has_normals_ = normal_col[0] >= 0 && normal_col[1] >= 0 && normal_col[2] >= 0;
  for (int r = 0; r < 3; ++r) {
    if (point_col[r] >= 0) plan_[point_col[r]] = {Point, r, {}};
    if (has_normals_) plan_[normal_col[r]] = {Normal, r, {}};
  }
  // Everything else is a descriptor; consecutive name_0, name_1, ... form one multi-row descriptor.
  for (std::size_t c = 0; c < names.size();) {
    if (names[c].empty() || plan_[c].kind != Skip) {
      ++c;
      continue;
    }
    const auto [base, index] = split_index(names[c]);
    std::size_t rows = 1;
    if (index == 0)
      while (c + rows < names.size() && plan_[c + rows].kind == Skip &&
             split_index(names[c + rows]) == std::make_pair(base, static_cast<int>(rows)))
        ++rows;
    std::string name = sanitize_name(rows > 1 ? base : names[c]);
    if (name.empty()) name = "column" + std::to_string(c + 1);
    claim(name);
    for (std::size_t r = 0; r < rows; ++r) plan_[c + r] = {Descriptor, static_cast<int>(r), name};
    descriptors_.emplace_back(name, static_cast<int>(rows));
    c += rows;
  }
  const std::size_t shown = std::min<std::size_t>(names.size(), 8);
  for (std::size_t c = 0; c < shown; ++c)
    description_ += (c ? " " : "") + (names[c].empty() ? std::string("-") : names[c]);
  if (shown < names.size()) description_ += " ...";
}

void CloudBuilder::allocate(Index n) {
  allocated_ = n;
  cloud_.points.resize(3, n);
  if (has_normals_) cloud_.normals.resize(3, n);
  for (const auto& [name, rows] : descriptors_) cloud_.descriptors[name].resize(rows, n);
  targets_.assign(plan_.size(), Target{nullptr, 0});
  // Empty matrices have no storage: offsetting their null data (row(), data() + row) is undefined.
  if (n == 0) return;
  if (!has_z_) cloud_.points.row(2).setZero();
  for (std::size_t c = 0; c < plan_.size(); ++c) {
    const Plan& p = plan_[c];
    if (p.kind == Point) targets_[c] = {cloud_.points.data() + p.row, 3};
    if (p.kind == Normal) targets_[c] = {cloud_.normals.data() + p.row, 3};
    if (p.kind == Descriptor) {
      Eigen::MatrixXf& d = cloud_.descriptors[p.descriptor];
      targets_[c] = {d.data() + p.row, d.rows()};
    }
  }
}

PointCloud CloudBuilder::finish(Index n) {
  if (n < allocated_) {
    cloud_.points.conservativeResize(3, n);
    if (has_normals_) cloud_.normals.conservativeResize(3, n);
    for (auto& [name, d] : cloud_.descriptors) d.conservativeResize(d.rows(), n);
  }
  targets_.clear();
  return std::move(cloud_);
}

std::vector<OutColumn> output_columns(const PointCloud& cloud, const char* const (&normal_names)[3]) {
  cloud.check_consistent();
  std::vector<OutColumn> out;
  static const char* const xyz[3] = {"x", "y", "z"};
  for (int r = 0; r < 3; ++r) out.push_back({xyz[r], xyz[r], 0, 1, cloud.points.data() + r, 3});
  if (cloud.has_normals())
    for (int r = 0; r < 3; ++r) out.push_back({normal_names[r], normal_names[r], 0, 1, cloud.normals.data() + r, 3});
  for (const auto& [raw, d] : cloud.descriptors) {
    std::string name = sanitize_name(raw);
    if (name.empty()) name = "descriptor";
    const int rows = static_cast<int>(d.rows());
    for (int r = 0; r < rows; ++r)
      out.push_back({rows == 1 ? name : name + "_" + std::to_string(r), name, r, rows, d.data() + r, d.rows()});
  }
  return out;
}

void append_rows(std::string& out, const std::vector<OutColumn>& cols, Index n, bool binary, bool swap) {
  for (Index i = 0; i < n; ++i) {
    if (binary) {
      for (const OutColumn& c : cols) store<float>(out, c.at(i), swap);
      continue;
    }
    for (std::size_t c = 0; c < cols.size(); ++c) {
      if (c) out += ' ';
      append_float(out, cols[c].at(i));
    }
    out += '\n';
  }
}

}  // namespace robicp::io_detail
