#include "robicp/io/pcd.hpp"

#include "binary.hpp"
#include "columns.hpp"
#include "file_bytes.hpp"
#include "robicp/error.hpp"
#include "text_scanner.hpp"

namespace robicp {

using namespace io_detail;

namespace {

struct Header {
  std::vector<std::string> fields;
  std::vector<std::uint64_t> sizes, counts;
  std::vector<std::string> types;
  std::uint64_t width = 0, height = 1, points = 0;
  bool has_width = false, has_points = false, ascii = false;
  std::size_t fields_line = 0, size_line = 0, type_line = 0, count_line = 0, data_line = 0;
};

std::vector<std::uint64_t> parse_uints(TextScanner& in, const std::vector<std::string_view>& f, const char* key) {
  std::vector<std::uint64_t> out;
  for (std::size_t i = 1; i < f.size(); ++i) {
    std::uint64_t v;
    if (!parse_uint(f[i], v)) in.fail(std::string("expected whole numbers after ") + key + ", found " + quote(f[i]));
    out.push_back(v);
  }
  return out;
}

Header parse_header(TextScanner& in) {
  Header h;
  std::string_view line;
  std::vector<std::string_view> f;
  auto single = [&](const char* key) {
    const auto v = parse_uints(in, f, key);
    if (v.size() != 1) in.fail(std::string("expected one number after ") + key + ", found " + std::to_string(v.size()));
    return v[0];
  };
  while (true) {
    if (!in.next_line(line)) in.fail("expected 'DATA ascii' or 'DATA binary', found end of file");
    split_fields(line, ' ', f);
    if (f.empty() || f[0][0] == '#') continue;
    const std::string_view key = f[0];
    if (key == "VERSION" || key == "VIEWPOINT") {
      continue;
    } else if (key == "FIELDS") {
      h.fields.assign(f.begin() + 1, f.end());
      h.fields_line = in.line();
    } else if (key == "SIZE") {
      h.sizes = parse_uints(in, f, "SIZE");
      h.size_line = in.line();
    } else if (key == "TYPE") {
      h.types.assign(f.begin() + 1, f.end());
      h.type_line = in.line();
    } else if (key == "COUNT") {
      h.counts = parse_uints(in, f, "COUNT");
      h.count_line = in.line();
    } else if (key == "WIDTH") {
      h.width = single("WIDTH");
      h.has_width = true;
    } else if (key == "HEIGHT") {
      h.height = single("HEIGHT");
    } else if (key == "POINTS") {
      h.points = single("POINTS");
      h.has_points = true;
    } else if (key == "DATA") {
      h.data_line = in.line();
      const std::string_view kind = f.size() > 1 ? f[1] : std::string_view();
      if (kind == "binary_compressed")
        in.fail(
            "DATA binary_compressed is not supported; save the cloud as 'binary' or 'ascii' "
            "(pcl_convert_pcd_ascii_binary)");
      if (f.size() != 2 || (kind != "ascii" && kind != "binary"))
        in.fail("expected 'DATA ascii' or 'DATA binary', found " + quote(line));
      h.ascii = kind == "ascii";
      return h;
    } else {
      in.fail(
          "expected a PCD header line (VERSION, FIELDS, SIZE, TYPE, COUNT, WIDTH, HEIGHT, VIEWPOINT, POINTS "
          "or DATA), found " +
          quote(key));
    }
  }
}

[[noreturn]] void header_fail(const std::string& path, std::size_t line, const std::string& what) {
  throw FileError(path, "line " + std::to_string(line), what);
}

// Resolves the per-field layout: one scalar type per column, checked against the header's own lists.
std::vector<Scalar> field_types(const std::string& path, Header& h) {
  const std::size_t n = h.fields.size();
  if (n == 0) header_fail(path, h.data_line, "expected a FIELDS line before DATA");
  auto check_len = [&](std::size_t len, std::size_t line, const char* key) {
    if (len != n)
      header_fail(path, line ? line : h.data_line,
                  std::string("expected ") + std::to_string(n) + " " + key + " values (one per field), found " +
                      std::to_string(len));
  };
  if (h.counts.empty() && h.count_line == 0) h.counts.assign(n, 1);
  check_len(h.sizes.size(), h.size_line, "SIZE");
  check_len(h.types.size(), h.type_line, "TYPE");
  check_len(h.counts.size(), h.count_line, "COUNT");
  std::vector<Scalar> types;
  for (std::size_t i = 0; i < n; ++i) {
    const std::string& t = h.types[i];
    const std::uint64_t s = h.sizes[i];
    Scalar sc;
    if (t == "F" && (s == 4 || s == 8))
      sc = s == 4 ? Scalar::F32 : Scalar::F64;
    else if ((t == "I" || t == "U") && (s == 1 || s == 2 || s == 4 || s == 8))
      sc = static_cast<Scalar>((s == 1 ? 0 : s == 2 ? 2 : s == 4 ? 4 : 6) + (t == "U" ? 1 : 0));
    else
      header_fail(path, h.type_line,
                  "expected TYPE F with SIZE 4 or 8, or I/U with SIZE 1, 2, 4 or 8, found " + t + " " +
                      std::to_string(s) + " for field '" + h.fields[i] + "'");
    types.push_back(sc);
  }
  return types;
}

// COUNT k fields flattened into k columns (name_0..name_{k-1}), with where each sits in a binary record.
struct Columns {
  std::vector<std::string> names;
  std::vector<Scalar> types;
  std::vector<std::size_t> offsets;
  std::size_t record = 0;  // bytes per binary point
};

// Their total is bounded by the file size (each column takes at least a byte per point).
Columns flatten_columns(const std::string& path, const Header& h, const std::vector<Scalar>& types,
                        std::size_t file_bytes) {
  Columns c;
  for (std::size_t i = 0; i < h.fields.size(); ++i) {
    if (h.counts[i] == 0 || h.counts[i] > file_bytes - c.names.size())
      header_fail(path, h.count_line,
                  "expected COUNT values from 1 to what the file can hold, found " + std::to_string(h.counts[i]) +
                      " for field '" + h.fields[i] + "'");
    for (std::uint64_t k = 0; k < h.counts[i]; ++k) {
      const std::string& f = h.fields[i];
      c.names.push_back(f == "_" ? "" : h.counts[i] == 1 ? f : f + "_" + std::to_string(k));
      c.types.push_back(types[i]);
      c.offsets.push_back(c.record);
      c.record += static_cast<std::size_t>(h.sizes[i]);
    }
  }
  return c;
}

// POINTS, or WIDTH * HEIGHT; both must agree when both are given.
std::uint64_t point_count(const std::string& path, const Header& h) {
  if (h.has_width && h.height != 0 && h.width > UINT64_MAX / h.height)
    header_fail(path, h.data_line, "WIDTH * HEIGHT overflows");
  const std::uint64_t wh = h.width * h.height;
  if (h.has_points && h.has_width && h.points != wh)
    header_fail(path, h.data_line,
                "header says POINTS " + std::to_string(h.points) + " but WIDTH * HEIGHT = " + std::to_string(wh));
  if (!h.has_points && !h.has_width) header_fail(path, h.data_line, "expected a POINTS or WIDTH line before DATA");
  return h.has_points ? h.points : wh;
}

// DATA ascii: one line of numbers per point (blank lines skipped).
void read_ascii_points(TextScanner& in, std::uint64_t n, const std::vector<std::string>& names,
                       CloudBuilder& builder) {
  // A text value takes at least two bytes (digit and separator).
  const std::uint64_t capacity = capacity_for(n, 2 * names.size(), in.remaining() + 1);
  builder.allocate(static_cast<Index>(capacity));
  const std::string expected = "expected " + std::to_string(names.size()) + " numbers (" + builder.description() + ")";
  std::string_view line;
  std::vector<std::string_view> f;
  for (std::uint64_t i = 0; i < n; ++i) {
    if (i == capacity) in.fail("header says " + std::to_string(n) + " points, more than the file can hold");
    do {
      if (!in.next_line(line))
        in.fail("header says " + std::to_string(n) + " points but the file ends after " + std::to_string(i));
      split_fields(line, ' ', f);
    } while (f.empty());
    if (f.size() != names.size()) in.fail(expected + ", found " + std::to_string(f.size()));
    for (std::size_t c = 0; c < f.size(); ++c) {
      float v;
      if (!parse_float(f[c], v))
        in.fail("expected a number for column " + std::to_string(c + 1) + " (" +
                (names[c].empty() ? std::string("_") : names[c]) + "), found " + quote(f[c]));
      builder.set(c, static_cast<Index>(i), v);
    }
  }
}

// DATA binary: n fixed-size records from byte `start`.
void read_binary_points(const std::string& path, std::string_view bytes, std::size_t start, std::uint64_t n,
                        const Columns& c, CloudBuilder& builder) {
  const std::size_t left = bytes.size() - start;
  if (n > left / c.record)
    throw FileError(path, "byte " + std::to_string(start + left / c.record * c.record),
                    "header says " + std::to_string(n) + " points of " + std::to_string(c.record) +
                        " bytes but the file ends after " + std::to_string(left / c.record));
  builder.allocate(static_cast<Index>(n));
  const bool swap = host_is_big_endian();  // PCL writes host order, which is little endian in practice
  for (std::uint64_t i = 0; i < n; ++i) {
    const char* p = bytes.data() + start + i * c.record;
    for (std::size_t k = 0; k < c.names.size(); ++k)
      builder.set(k, static_cast<Index>(i), load_scalar(p + c.offsets[k], c.types[k], swap));
  }
}

}  // namespace

// The reader proper; read_pcd adds the memory guard.
static PointCloud parse_pcd(const std::string& path) {
  const FileBytes file = map_file_bytes(path);
  const std::string_view bytes = file.view();
  TextScanner in(bytes, path);
  Header h = parse_header(in);
  const std::vector<Scalar> types = field_types(path, h);
  const Columns columns = flatten_columns(path, h, types, bytes.size());
  const std::uint64_t n = point_count(path, h);
  CloudBuilder builder(columns.names, path, "line " + std::to_string(h.fields_line));
  if (h.ascii)
    read_ascii_points(in, n, columns.names, builder);
  else
    read_binary_points(path, bytes, in.offset(), n, columns, builder);
  return builder.finish(static_cast<Index>(n));
}

void write_pcd(const std::string& path, const PointCloud& cloud, PcdEncoding encoding) {
  static const char* const normal_names[3] = {"normal_x", "normal_y", "normal_z"};
  const std::vector<OutColumn> cols = output_columns(cloud, normal_names);
  std::string fields, sizes, types, counts;
  for (const OutColumn& c : cols) {
    if (c.component != 0) continue;
    fields += " " + c.field;
    sizes += " 4";
    types += " F";
    counts += " " + std::to_string(c.components);
  }
  const std::string n = std::to_string(cloud.size());
  std::string out = "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS" + fields + "\nSIZE" + sizes +
                    "\nTYPE" + types + "\nCOUNT" + counts + "\nWIDTH " + n +
                    "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + n + "\nDATA " +
                    (encoding == PcdEncoding::Ascii ? "ascii" : "binary") + "\n";
  out.reserve(out.size() + static_cast<std::size_t>(cloud.size()) * cols.size() * 14);
  const bool swap = host_is_big_endian();
  append_rows(out, cols, cloud.size(), encoding == PcdEncoding::Binary, swap);
  write_file_bytes(path, out);
}

PointCloud read_pcd(const std::string& path) {
  return guard_memory(path, [&] { return parse_pcd(path); });
}

}  // namespace robicp
