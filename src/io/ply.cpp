#include "robicp/io/ply.hpp"

#include <cstring>

#include "binary.hpp"
#include "columns.hpp"
#include "file_bytes.hpp"
#include "robicp/error.hpp"
#include "text_scanner.hpp"

namespace robicp {

using namespace io_detail;

namespace {

struct Property {
  std::string name;
  Scalar type;
  bool list;
  Scalar count_type;
};

struct Element {
  std::string name;
  std::uint64_t count;
  std::size_t line;
  std::vector<Property> props;
  bool is_vertex() const { return name == "vertex"; }
  std::string things() const { return is_vertex() ? "points" : "'" + name + "' elements"; }
};

bool ply_type(std::string_view t, Scalar& s) {
  static const std::pair<const char*, Scalar> types[] = {
      {"char", Scalar::I8},   {"int8", Scalar::I8},     {"uchar", Scalar::U8},   {"uint8", Scalar::U8},
      {"short", Scalar::I16}, {"int16", Scalar::I16},   {"ushort", Scalar::U16}, {"uint16", Scalar::U16},
      {"int", Scalar::I32},   {"int32", Scalar::I32},   {"uint", Scalar::U32},   {"uint32", Scalar::U32},
      {"float", Scalar::F32}, {"float32", Scalar::F32}, {"double", Scalar::F64}, {"float64", Scalar::F64}};
  for (const auto& [name, scalar] : types)
    if (t == name) {
      s = scalar;
      return true;
    }
  return false;
}

struct Header {
  bool ascii = true, swap = false;
  std::vector<Element> elements;
  std::size_t end_line = 0;
};

Header parse_header(TextScanner& in) {
  std::string_view line;
  std::vector<std::string_view> f;
  if (!in.next_line(line) || (split_fields(line, ' ', f), f.size() != 1 || f[0] != "ply"))
    in.fail("expected 'ply' (the PLY magic), found " + quote(line));
  Header h;
  bool has_format = false;
  auto bad_type = [&](std::string_view t) {
    in.fail("expected a PLY type (char uchar short ushort int uint float double, or int8 ... float64), found " +
            quote(t));
  };
  while (true) {
    if (!in.next_line(line)) in.fail("expected 'end_header', found end of file");
    split_fields(line, ' ', f);
    if (f.empty() || f[0] == "comment" || f[0] == "obj_info") continue;
    if (f[0] == "end_header") break;
    if (f[0] == "format") {
      if (f.size() != 3 || (f[1] != "ascii" && f[1] != "binary_little_endian" && f[1] != "binary_big_endian"))
        in.fail("expected 'format ascii|binary_little_endian|binary_big_endian 1.0', found " + quote(line));
      h.ascii = f[1] == "ascii";
      h.swap = !h.ascii && (f[1] == "binary_big_endian") != host_is_big_endian();
      has_format = true;
    } else if (f[0] == "element") {
      std::uint64_t count;
      if (f.size() != 3 || !parse_uint(f[2], count)) in.fail("expected 'element <name> <count>', found " + quote(line));
      for (const Element& e : h.elements)
        if (e.name == f[1]) in.fail("expected one 'element " + e.name + "', found a second");
      h.elements.push_back({std::string(f[1]), count, in.line(), {}});
    } else if (f[0] == "property") {
      if (h.elements.empty()) in.fail("expected an 'element' line before " + quote(line));
      Property p{};
      if (f.size() == 5 && f[1] == "list") {
        if (!ply_type(f[2], p.count_type)) bad_type(f[2]);
        if (!ply_type(f[3], p.type)) bad_type(f[3]);
        if (p.count_type == Scalar::F32 || p.count_type == Scalar::F64)
          in.fail("expected an integer type for the length of list '" + std::string(f[4]) + "', found " + quote(f[2]));
        p.list = true;
        p.name = std::string(f[4]);
      } else if (f.size() == 3) {
        if (!ply_type(f[1], p.type)) bad_type(f[1]);
        p.name = std::string(f[2]);
      } else {
        in.fail("expected 'property <type> <name>' or 'property list <type> <type> <name>', found " + quote(line));
      }
      h.elements.back().props.push_back(p);
    } else {
      in.fail("expected 'format', 'element', 'property', 'comment' or 'end_header', found " + quote(f[0]));
    }
  }
  h.end_line = in.line();
  if (!has_format) in.fail("expected a 'format' line before 'end_header'");
  return h;
}

// Vertex records of scalars only, `e.count` of them from `data`: the offsets computed once.
void read_records(const char* data, const Element& e, bool swap, CloudBuilder& builder) {
  std::vector<std::size_t> offsets;
  std::size_t record = 0;
  for (const Property& p : e.props) {
    offsets.push_back(record);
    record += static_cast<std::size_t>(scalar_size(p.type));
  }
  for (std::uint64_t i = 0; i < e.count; ++i) {
    const char* r = data + i * record;
    for (std::size_t c = 0; c < offsets.size(); ++c)
      builder.set(c, static_cast<Index>(i), load_scalar(r + offsets[c], e.props[c].type, swap));
  }
}

// Binary records: every read is bounds-checked against the buffer.
void read_binary(const std::string& path, std::string_view bytes, std::size_t pos, const Header& h,
                 CloudBuilder& builder) {
  for (const Element& e : h.elements) {
    std::size_t fixed = 0;
    bool has_list = false;
    for (const Property& p : e.props) {
      fixed += static_cast<std::size_t>(scalar_size(p.list ? p.count_type : p.type));
      has_list |= p.list;
    }
    const std::size_t left = bytes.size() - pos;
    auto truncated = [&](std::uint64_t done, std::size_t at) {
      throw FileError(path, "byte " + std::to_string(at),
                      "header says " + std::to_string(e.count) + " " + e.things() + " but the file ends after " +
                          std::to_string(done));
    };
    // Checked before allocating, so an absurd count fails cleanly.
    if (fixed > 0 && e.count > left / fixed) {
      if (!has_list) truncated(left / fixed, pos + left / fixed * fixed);
      throw FileError(path, "line " + std::to_string(e.line),
                      "header says " + std::to_string(e.count) + " " + e.things() + " but only " +
                          std::to_string(left) + " bytes of data follow (at least " + std::to_string(fixed) + " each)");
    }
    if (e.is_vertex()) builder.allocate(static_cast<Index>(e.count));
    if (!has_list) {  // fixed-size records, all within the buffer (checked above)
      if (e.is_vertex()) read_records(bytes.data() + pos, e, h.swap, builder);
      pos += static_cast<std::size_t>(e.count) * fixed;
      continue;
    }
    for (std::uint64_t i = 0; i < e.count; ++i) {
      for (std::size_t c = 0; c < e.props.size(); ++c) {
        const Property& p = e.props[c];
        if (!p.list) {
          const auto size = static_cast<std::size_t>(scalar_size(p.type));
          if (bytes.size() - pos < size) truncated(i, pos);
          if (e.is_vertex()) builder.set(c, static_cast<Index>(i), load_scalar(bytes.data() + pos, p.type, h.swap));
          pos += size;
          continue;
        }
        const auto size = static_cast<std::size_t>(scalar_size(p.count_type));
        std::uint64_t n;
        if (bytes.size() - pos < size) truncated(i, pos);
        if (!load_count(bytes.data() + pos, p.count_type, h.swap, n))
          throw FileError(path, "byte " + std::to_string(pos),
                          "expected a list length for '" + p.name + "', found a negative number");
        pos += size;
        const auto item = static_cast<std::uint64_t>(scalar_size(p.type));
        if (n > (bytes.size() - pos) / item) truncated(i, pos);
        pos += static_cast<std::size_t>(n * item);
      }
    }
  }
}

void read_ascii(TextScanner& in, const Header& h, CloudBuilder& builder) {
  std::string_view line;
  std::vector<std::string_view> f;
  for (const Element& e : h.elements) {
    // A text value takes at least two bytes (digit and separator).
    const std::uint64_t capacity = capacity_for(e.count, 2 * e.props.size(), in.remaining() + 1);
    if (e.is_vertex()) builder.allocate(static_cast<Index>(capacity));
    for (std::uint64_t i = 0; i < e.count; ++i) {
      if (i == capacity)
        in.fail("header says " + std::to_string(e.count) + " " + e.things() + ", more than the file can hold");
      do {
        if (!in.next_line(line))
          in.fail("header says " + std::to_string(e.count) + " " + e.things() + " but the file ends after " +
                  std::to_string(i));
        split_fields(line, ' ', f);
      } while (f.empty());
      std::size_t k = 0;
      for (std::size_t c = 0; c < e.props.size(); ++c) {
        const Property& p = e.props[c];
        std::uint64_t n = 0;
        if (p.list && (k >= f.size() || !parse_uint(f[k], n)))
          in.fail("expected the length of list '" + p.name + "', found " +
                  (k < f.size() ? quote(f[k]) : "end of line"));
        if (p.list) {
          if (n > f.size() - k - 1)
            in.fail("expected " + std::to_string(n) + " entries in list '" + p.name + "', found " +
                    std::to_string(f.size() - k - 1));
          k += 1 + static_cast<std::size_t>(n);
          continue;
        }
        float v;
        if (k >= f.size())
          in.fail("expected " + std::to_string(e.props.size()) + " numbers (" +
                  (e.is_vertex() ? builder.description() : "'" + e.name + "' properties") + "), found " +
                  std::to_string(f.size()));
        if (!parse_float(f[k], v)) in.fail("expected a number for property '" + p.name + "', found " + quote(f[k]));
        if (e.is_vertex()) builder.set(c, static_cast<Index>(i), v);
        ++k;
      }
      if (k != f.size())
        in.fail("expected " + std::to_string(k) + " values for one of the " + e.things() + ", found " +
                std::to_string(f.size()));
    }
  }
}

}  // namespace

// The reader proper; read_ply adds the memory guard.
static PointCloud parse_ply(const std::string& path) {
  const FileBytes file = map_file_bytes(path);
  const std::string_view bytes = file.view();
  TextScanner in(bytes, path);
  const Header h = parse_header(in);
  const Element* vertex = nullptr;
  for (const Element& e : h.elements)
    if (e.is_vertex()) vertex = &e;
  if (!vertex)
    throw FileError(path, "line " + std::to_string(h.end_line), "expected an 'element vertex' in the header");
  std::vector<std::string> names;
  for (const Property& p : vertex->props) names.push_back(p.list ? "" : p.name);
  CloudBuilder builder(names, path, "line " + std::to_string(vertex->line));
  if (h.ascii)
    read_ascii(in, h, builder);
  else
    read_binary(path, bytes, in.offset(), h, builder);
  return builder.finish(static_cast<Index>(vertex->count));
}

void write_ply(const std::string& path, const PointCloud& cloud, PlyEncoding encoding) {
  static const char* const normal_names[3] = {"nx", "ny", "nz"};
  const std::vector<OutColumn> cols = output_columns(cloud, normal_names);
  static const char* const formats[] = {"ascii", "binary_little_endian", "binary_big_endian"};
  std::string out = "ply\nformat " + std::string(formats[static_cast<int>(encoding)]) +
                    " 1.0\ncomment written by robicp\nelement vertex " + std::to_string(cloud.size()) + "\n";
  for (const OutColumn& c : cols) out += "property float " + c.name + "\n";
  out += "end_header\n";
  const std::size_t per_point = cols.size() * (encoding == PlyEncoding::Ascii ? 14 : 4);
  out.reserve(out.size() + static_cast<std::size_t>(cloud.size()) * per_point);
  const bool swap = (encoding == PlyEncoding::BinaryBigEndian) != host_is_big_endian();
  append_rows(out, cols, cloud.size(), encoding != PlyEncoding::Ascii, swap);
  write_file_bytes(path, out);
}

PointCloud read_ply(const std::string& path) {
  return guard_memory(path, [&] { return parse_ply(path); });
}

}  // namespace robicp
