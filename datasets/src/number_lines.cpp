#include "number_lines.hpp"

#include "io/file_bytes.hpp"

namespace robicp::study::detail {

LineReader::LineReader(const std::string& path) : text_(io_detail::read_file_bytes(path)), scanner_(text_, path) {}

bool LineReader::next(std::string_view& line) {
  for (std::string_view l; scanner_.next_line(l);) {
    l = io_detail::trim(l);
    if (l.empty() || l.front() == '#') continue;
    line = l;
    return true;
  }
  return false;
}

std::vector<std::string_view> split_fields(std::string_view line) {
  std::vector<std::string_view> fields;
  const bool commas = line.find(',') != std::string_view::npos;
  io_detail::split_fields(line, commas ? ',' : ' ', fields);
  if (commas && fields.size() > 1 && fields.back().empty()) fields.pop_back();  // "a, b," has two fields
  return fields;
}

std::vector<double> parse_numbers(const LineReader& in, const std::vector<std::string_view>& fields,
                                  std::size_t expected, const std::string& what) {
  if (fields.size() != expected)
    in.fail("expected " + std::to_string(expected) + " values (" + what + "), found " + std::to_string(fields.size()));
  std::vector<double> values(fields.size());
  for (std::size_t c = 0; c < fields.size(); ++c)
    if (!parse_number(fields[c], values[c]))
      in.fail("expected a number in column " + std::to_string(c + 1) + ", found " +
              (fields[c].empty() ? std::string("an empty field") : quote(fields[c])));
  return values;
}

}  // namespace robicp::study::detail
