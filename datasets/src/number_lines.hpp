#pragma once
// The datasets' small numeric text files (pose lists, overlap matrices, calibration) read with io's scanner,
// so their errors read like every cloud reader's: FileError "<file>: line N: expected ..., found ...".
#include <string>
#include <string_view>
#include <vector>

#include "io/text_scanner.hpp"

namespace robicp::study::detail {

class LineReader {
 public:
  // Reads the whole file; throws FileError "cannot open: <reason>" or "file is empty".
  explicit LineReader(const std::string& path);

  // The next line that is not blank and not a '#' comment, trimmed; false at end of file.
  bool next(std::string_view& line);
  [[noreturn]] void fail(const std::string& what) const { scanner_.fail(what); }

 private:
  std::string text_;
  io_detail::TextScanner scanner_;
};

// Fields split by ',' when the line has one (a trailing ',' ends the line, it adds no field), else by
// runs of blanks; each field trimmed.
std::vector<std::string_view> split_fields(std::string_view line);

// The whole field must be a number (leading '+' allowed).
inline bool parse_number(std::string_view field, double& out) { return io_detail::parse_double(field, out); }

// All fields as numbers; fails with "expected <what>, found N" or "expected a number in column k".
std::vector<double> parse_numbers(const LineReader& in, const std::vector<std::string_view>& fields,
                                  std::size_t expected, const std::string& what);

using io_detail::quote;

}  // namespace robicp::study::detail
