#include "table.hpp"

#include <algorithm>

#include "columns.hpp"
#include "file_bytes.hpp"
#include "text_scanner.hpp"

namespace robicp::io_detail {

namespace {
bool skippable(std::string_view line) {
  const std::size_t i = line.find_first_not_of(" \t");
  return i == std::string_view::npos || line[i] == '#' || line[i] == '%';
}

char detect_delimiter(std::string_view line) {
  if (line.find(',') != std::string_view::npos) return ',';
  if (line.find(';') != std::string_view::npos) return ';';
  return ' ';
}
}  // namespace

// The reader proper; read_table adds the memory guard.
static PointCloud parse_table(const std::string& path, const DefaultNames& default_names) {
  const FileBytes file = map_file_bytes(path);
  const std::string_view bytes = file.view();
  TextScanner in(bytes, path);
  std::string_view line;
  bool found = false;
  while ((found = in.next_line(line)) && skippable(line)) {
  }
  if (!found) in.fail("expected a line of numbers, found only blank or comment lines");
  if (line.substr(0, 2) == "//") line.remove_prefix(2);  // CloudCompare writes "//X,Y,Z"
  const char delim = detect_delimiter(line);
  std::vector<std::string_view> fields;
  split_fields(line, delim, fields);
  const std::string first_where = "line " + std::to_string(in.line());
  float v;
  const bool header = std::any_of(fields.begin(), fields.end(), [&](std::string_view f) { return !parse_float(f, v); });
  std::vector<std::string> names;
  if (header) {
    if (std::any_of(fields.begin(), fields.end(), [&](std::string_view f) { return parse_float(f, v); }))
      in.fail("expected a header of column names or a line of numbers, found " + quote(line));
    for (std::string_view f : fields) {
      if (f.size() >= 2 && (f.front() == '"' || f.front() == '\'') && f.back() == f.front())
        f = f.substr(1, f.size() - 2);
      names.emplace_back(f);
    }
  } else {
    names = default_names(fields.size(), path, first_where);
  }
  CloudBuilder builder(names, path, first_where);
  const std::size_t ncols = names.size();
  const std::string expected = "expected " + std::to_string(ncols) + " numbers (" + builder.description() + ")";

  // Rows can start only on the remaining lines, and complete ones take 2 bytes per column; this bounds
  // the rows that can be (partly) stored.
  const std::size_t lines = 1 + static_cast<std::size_t>(std::count(
                                    bytes.begin() + static_cast<std::ptrdiff_t>(in.offset()), bytes.end(), '\n'));
  const std::size_t upper = capacity_for(lines, 2 * ncols, in.remaining() + 1) + (header ? 0 : 1);
  builder.allocate(static_cast<Index>(upper));
  Index n = 0;
  auto parse_row = [&]() {
    if (fields.size() != ncols) in.fail(expected + ", found " + std::to_string(fields.size()));
    for (std::size_t c = 0; c < ncols; ++c) {
      if (!parse_float(fields[c], v))
        in.fail("expected a number in column " + std::to_string(c + 1) + " (" + names[c] + "), found " +
                (fields[c].empty() ? std::string("an empty field") : quote(fields[c])));
      builder.set(c, n, v);
    }
    ++n;
  };
  if (!header) parse_row();
  while (in.next_line(line)) {
    if (skippable(line)) continue;
    split_fields(line, delim, fields);
    parse_row();
  }
  return builder.finish(n);
}

void write_table(const std::string& path, const PointCloud& cloud, char delim, bool header, bool descriptors) {
  static const char* const normal_names[3] = {"nx", "ny", "nz"};
  std::vector<OutColumn> cols = output_columns(cloud, normal_names);
  if (!descriptors) cols.resize(cloud.has_normals() ? 6 : 3);
  std::string out;
  out.reserve(static_cast<std::size_t>(cloud.size()) * cols.size() * 12 + 256);
  if (header) {
    for (std::size_t c = 0; c < cols.size(); ++c) {
      if (c) out += delim;
      out += cols[c].name;
    }
    out += '\n';
  }
  for (Index i = 0; i < cloud.size(); ++i) {
    for (std::size_t c = 0; c < cols.size(); ++c) {
      if (c) out += delim;
      append_float(out, cols[c].at(i));
    }
    out += '\n';
  }
  write_file_bytes(path, out);
}

PointCloud read_table(const std::string& path, const DefaultNames& default_names) {
  return guard_memory(path, [&] { return parse_table(path, default_names); });
}

}  // namespace robicp::io_detail
