#include "robicp/io/vtk.hpp"

#include <cctype>

#include "columns.hpp"
#include "file_bytes.hpp"
#include "robicp/error.hpp"
#include "text_scanner.hpp"

namespace robicp {

using namespace io_detail;

namespace {

bool starts_with(std::string_view s, std::string_view prefix) { return s.substr(0, prefix.size()) == prefix; }

std::vector<std::string_view> fields_of(std::string_view line) {
  std::vector<std::string_view> f;
  split_fields(line, ' ', f);
  return f;
}

// The most groups of `dim` numbers the rest of the text can hold (each number takes a digit and a blank).
std::uint64_t text_capacity(const TextScanner& in, std::uint64_t items, std::uint64_t dim) {
  return capacity_for(items, 2 * dim, in.remaining() + 1);
}

// Free-format numbers are wrapped at a fixed count per line by every writer (libpointmatcher: one point per
// line, VTK: 9 values), so a line that breaks the block's pattern is where a value is missing or extra.
class LineLayout {
 public:
  void count(const TextScanner& in, const std::string& section) {
    if (in.line() != line_) {
      if (line_ != 0 && first_ == 0) {
        first_ = line_;
        per_line_ = on_line_;
      } else if (line_ != 0 && on_line_ != per_line_) {
        in.fail_at(line_, "expected " + std::to_string(per_line_) + " numbers on this line (" + section + " has " +
                              std::to_string(per_line_) + " per line from line " + std::to_string(first_) +
                              "), found " + std::to_string(on_line_));
      }
      line_ = in.line();
      on_line_ = 0;
    }
    ++on_line_;
  }

 private:
  std::size_t line_ = 0, first_ = 0, per_line_ = 0, on_line_ = 0;
};

// Reads `items` groups of `dim` numbers into out[i * dim + r] (column-major dim x items, room for
// text_capacity() groups), or drops them when `out` is null. `says` names the count's origin ("header",
// "POINT_DATA") for truncation messages.
void read_block(TextScanner& in, const std::string& section, const std::string& says, std::uint64_t items, int dim,
                float* out) {
  std::string_view t;
  LineLayout layout;
  const std::uint64_t capacity = text_capacity(in, items, static_cast<std::uint64_t>(dim));
  for (std::uint64_t i = 0; i < items; ++i) {
    if (i == capacity) in.fail(says + " says " + std::to_string(items) + " points, more than the file can hold");
    for (int r = 0; r < dim; ++r) {
      float v;
      const TextScanner::Scan got = in.next_float(v, t);
      if (got == TextScanner::Scan::Number) {
        layout.count(in, section);
        if (out) out[i * static_cast<std::uint64_t>(dim) + static_cast<std::uint64_t>(r)] = v;
        continue;
      }
      const std::string n = std::to_string(items);
      if (got == TextScanner::Scan::End)
        in.fail(says + " says " + n + " points but the file ends after " + std::to_string(i) + " (in " + section + ")");
      if (r == 0 && std::isalpha(static_cast<unsigned char>(t[0])) && t != "nan" && t != "inf")
        in.fail(says + " says " + n + " points but " + section + " ends after " + std::to_string(i) + " (found " +
                quote(t) + ")");
      in.fail("expected " + std::to_string(dim) + " numbers (" + section + ") for point " + std::to_string(i + 1) +
              " of " + n + ", found " + quote(t));
    }
  }
}

// Cell lists (VERTICES, POLYGONS, ...): skipped, but every entry must be a whole number.
void skip_cells(TextScanner& in, const std::string& section) {
  const std::uint64_t a = in.expect_count("the cell count after " + section);
  const std::uint64_t b = in.expect_count("the list size after " + section + " " + std::to_string(a));
  auto skip = [&](std::uint64_t count, const std::string& what) {
    std::string_view t;
    std::uint64_t v;
    for (std::uint64_t i = 0; i < count; ++i) {
      const TextScanner::Scan got = in.next_uint(v, t);
      if (got == TextScanner::Scan::End)
        in.fail(what + " says " + std::to_string(count) + " numbers but the file ends after " + std::to_string(i));
      if (got == TextScanner::Scan::NotNumber)
        in.fail("expected " + std::to_string(count) + " whole numbers in " + what + ", found " + quote(t) + " after " +
                std::to_string(i));
    }
  };
  if (in.peek_token() != "OFFSETS") return skip(b, section);
  // VTK 5.1 layout: "OFFSETS type" and a values, then "CONNECTIVITY type" and b values.
  in.expect_token("OFFSETS");
  in.expect_token("the OFFSETS type");
  skip(a, section + " OFFSETS");
  if (const std::string_view t = in.expect_token("'CONNECTIVITY'"); t != "CONNECTIVITY")
    in.fail("expected 'CONNECTIVITY', found " + quote(t));
  in.expect_token("the CONNECTIVITY type");
  skip(b, section + " CONNECTIVITY");
}

// The four header lines: magic, title, ASCII, DATASET POLYDATA.
void read_preamble(TextScanner& in) {
  std::string_view line;
  if (!in.next_line(line) || !starts_with(line, "# vtk DataFile Version"))
    in.fail("expected '# vtk DataFile Version x.y' (the VTK magic), found " + quote(line));
  if (!in.next_line(line)) in.fail("expected a title line, found end of file");
  if (!in.next_line(line) || fields_of(line) != std::vector<std::string_view>{"ASCII"})
    in.fail("expected 'ASCII', found " + quote(line) +
            (starts_with(line, "BINARY") ? " (binary VTK files are not supported)" : ""));
  if (!in.next_line(line) || fields_of(line) != std::vector<std::string_view>{"DATASET", "POLYDATA"})
    in.fail("expected 'DATASET POLYDATA', found " + quote(line));
}

// What the sections read so far established: the points, and which data block attributes belong to.
struct VtkState {
  PointCloud cloud;
  bool have_points = false;
  std::uint64_t n = 0;
  enum { None, PointData, CellData } owner = None;
  std::uint64_t owner_items = 0;
};

bool is_cell_section(const std::string& key) {
  return key == "VERTICES" || key == "LINES" || key == "POLYGONS" || key == "TRIANGLE_STRIPS";
}

bool is_attribute_section(const std::string& key) {
  return key == "SCALARS" || key == "VECTORS" || key == "NORMALS" || key == "TENSORS" || key == "COLOR_SCALARS" ||
         key == "TEXTURE_COORDINATES" || key == "FIELD";
}

void read_points(TextScanner& in, VtkState& s) {
  if (s.have_points) in.fail("expected one POINTS section, found a second");
  s.n = in.expect_count("a point count after POINTS");
  in.expect_token("a type after POINTS " + std::to_string(s.n));
  s.cloud.points.resize(3, static_cast<Index>(text_capacity(in, s.n, 3)));
  read_block(in, "POINTS (x y z)", "header", s.n, 3, s.cloud.points.data());
  s.have_points = true;
}

// POINT_DATA n or CELL_DATA n: the owner of the attribute sections that follow.
void read_data_owner(TextScanner& in, const std::string& key, VtkState& s) {
  s.owner_items = in.expect_count("a count after " + key);
  s.owner = key == "POINT_DATA" ? VtkState::PointData : VtkState::CellData;
  if (s.owner == VtkState::PointData && (!s.have_points || s.owner_items != s.n))
    in.fail("expected POINT_DATA " + std::to_string(s.n) + " (as many as POINTS), found POINT_DATA " +
            std::to_string(s.owner_items) + (s.have_points ? "" : " before POINTS"));
}

// The rest of an attribute's first line: its name, components per item and (FIELD) number of arrays.
struct AttributeHeader {
  std::string name;
  std::uint64_t dim = 1, arrays = 1;
};

AttributeHeader read_attribute_header(TextScanner& in, const std::string& key, const std::string& path) {
  const std::size_t at = in.line();
  const std::vector<std::string_view> f = fields_of(in.rest_of_line());
  auto bad_line = [&]() {
    throw FileError(path, "line " + std::to_string(at), "expected a name and a type after " + key);
  };
  if (f.empty()) bad_line();
  AttributeHeader a;
  a.name = std::string(f[0]);
  a.dim = key == "TENSORS" ? 9 : key == "SCALARS" ? 1 : 3;
  if (key == "SCALARS" && f.size() >= 3 && !parse_uint(f[2], a.dim)) bad_line();
  if ((key == "COLOR_SCALARS" || key == "TEXTURE_COORDINATES") && (f.size() < 2 || !parse_uint(f[1], a.dim)))
    bad_line();
  if (key == "FIELD" && (f.size() < 2 || !parse_uint(f[1], a.arrays))) bad_line();
  if (key != "FIELD" && key != "COLOR_SCALARS" && f.size() < 2) bad_line();
  if (key == "SCALARS" && in.peek_token() == "LOOKUP_TABLE") {
    std::string_view t;
    in.next_token(t);
    in.rest_of_line();
  }
  return a;
}

// One array of `items` groups of `dim` values: kept (normals or a descriptor) if it has one per point.
void read_attribute_array(TextScanner& in, const std::string& key, const std::string& name, std::uint64_t dim,
                          std::uint64_t items, VtkState& s) {
  if (dim == 0 || dim > 1024)
    in.fail("expected 1 to 1024 components in " + key + " '" + name + "', found " + std::to_string(dim));
  const bool keep = s.owner == VtkState::PointData && items == s.n;
  Eigen::MatrixXf values;
  if (keep) values.resize(static_cast<Index>(dim), static_cast<Index>(text_capacity(in, s.n, dim)));
  const std::string says = key == "FIELD"                    ? "FIELD array '" + name + "'"
                           : s.owner == VtkState::PointData ? "POINT_DATA"
                                                            : "CELL_DATA";
  read_block(in, key + " '" + name + "'", says, items, static_cast<int>(dim), keep ? values.data() : nullptr);
  if (!keep) return;
  if (key == "NORMALS" && dim == 3 && !s.cloud.has_normals())
    s.cloud.normals = values;
  else
    s.cloud.descriptors[sanitize_name(name)] = std::move(values);
}

// SCALARS, VECTORS, NORMALS, ... of the current POINT_DATA or CELL_DATA block; FIELD holds several arrays.
void read_attribute(TextScanner& in, const std::string& key, const std::string& path, VtkState& s) {
  if (s.owner == VtkState::None) in.fail("expected POINT_DATA or CELL_DATA before " + key);
  const AttributeHeader header = read_attribute_header(in, key, path);
  if (key != "FIELD") return read_attribute_array(in, key, header.name, header.dim, s.owner_items, s);
  for (std::uint64_t a = 0; a < header.arrays; ++a) {  // each array: name components tuples type
    const std::string name(in.expect_token("a FIELD array name"));
    const std::uint64_t dim = in.expect_count("the component count of FIELD array '" + name + "'");
    const std::uint64_t items = in.expect_count("the tuple count of FIELD array '" + name + "'");
    in.expect_token("the type of FIELD array '" + name + "'");
    read_attribute_array(in, key, name, dim, items, s);
  }
}

// VTK 9 writes METADATA blocks ending at a blank line.
void skip_metadata(TextScanner& in) {
  std::string_view line;
  in.rest_of_line();
  while (in.next_line(line) && !fields_of(line).empty()) {
  }
}

}  // namespace

// The reader proper; read_vtk adds the memory guard.
static PointCloud parse_vtk(const std::string& path) {
  const FileBytes file = map_file_bytes(path);
  const std::string_view bytes = file.view();
  TextScanner in(bytes, path);
  read_preamble(in);
  VtkState s;
  std::string_view t;
  while (in.next_token(t)) {
    const std::string key(t);
    if (key == "POINTS")
      read_points(in, s);
    else if (is_cell_section(key))
      skip_cells(in, key);
    else if (key == "POINT_DATA" || key == "CELL_DATA")
      read_data_owner(in, key, s);
    else if (is_attribute_section(key))
      read_attribute(in, key, path, s);
    else if (key == "METADATA")
      skip_metadata(in);
    else
      in.fail("expected a VTK section (POINTS, VERTICES, POINT_DATA, SCALARS, VECTORS, NORMALS, ...), found " +
              quote(t));
  }
  if (!s.have_points) in.fail("expected a POINTS section, found end of file");
  return std::move(s.cloud);
}

void write_vtk(const std::string& path, const PointCloud& cloud) {
  cloud.check_consistent();
  const Index n = cloud.size();
  const std::string ns = std::to_string(n);
  std::string out =
      "# vtk DataFile Version 3.0\nFile created by robicp\nASCII\nDATASET POLYDATA\nPOINTS " + ns + " float\n";
  out.reserve(static_cast<std::size_t>(n) * 48 + 256);
  auto write_rows = [&](const float* data, Index rows) {
    for (Index i = 0; i < n; ++i) {
      for (Index r = 0; r < rows; ++r) {
        if (r) out += ' ';
        append_float(out, data[i * rows + r]);
      }
      out += '\n';
    }
  };
  write_rows(cloud.points.data(), 3);
  out += "VERTICES " + ns + " " + std::to_string(2 * n) + "\n";
  for (Index i = 0; i < n; ++i) out += "1 " + std::to_string(i) + "\n";
  if (!cloud.has_normals() && cloud.descriptors.empty()) return write_file_bytes(path, out);
  out += "POINT_DATA " + ns + "\n";
  if (cloud.has_normals()) {
    out += "NORMALS normals float\n";
    write_rows(cloud.normals.data(), 3);
  }
  for (const auto& [raw, d] : cloud.descriptors) {
    if (d.rows() == 0) continue;
    std::string name = sanitize_name(raw);
    if (name.empty()) name = "descriptor";
    if (d.rows() == 1)
      out += "SCALARS " + name + " float\nLOOKUP_TABLE default\n";
    else if (d.rows() == 3)
      out += "VECTORS " + name + " float\n";
    else if (d.rows() == 9)
      out += "TENSORS " + name + " float\n";
    else
      out += "SCALARS " + name + " float " + std::to_string(d.rows()) + "\nLOOKUP_TABLE default\n";
    write_rows(d.data(), d.rows());
  }
  write_file_bytes(path, out);
}

PointCloud read_vtk(const std::string& path) {
  return guard_memory(path, [&] { return parse_vtk(path); });
}

}  // namespace robicp
