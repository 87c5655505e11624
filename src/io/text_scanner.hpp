#pragma once
// Number parsing/printing and a line/token scanner over an in-memory file, tracking line numbers so
// every text reader reports "line N" the same way.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace robicp::io_detail {

// Whole token must be a number; accepts a leading '+', nan and inf; out-of-range values become inf or 0.
bool parse_float(std::string_view token, float& out);
bool parse_uint(std::string_view token, std::uint64_t& out);
// As parse_float, in double precision (pose files, overlap matrices).
bool parse_double(std::string_view token, double& out);
// Without the blanks (' ', '\t', '\r', '\v', '\f') at either end.
std::string_view trim(std::string_view s);
// "'token'" (shortened if long) or "end of file" when empty, for messages.
std::string quote(std::string_view token);
// Shortest text that reads back to the same float (std::to_chars).
void append_float(std::string& out, float value);

// Splits `line` into trimmed fields separated by `delim`, or by runs of blanks when delim == ' '.
void split_fields(std::string_view line, char delim, std::vector<std::string_view>& fields);

class TextScanner {
 public:
  TextScanner(std::string_view text, std::string file);

  // Line mode: the next line without its "\r\n"; false at end of text.
  bool next_line(std::string_view& line);
  // Token mode: the next blank-separated token, crossing lines; false at end of text.
  bool next_token(std::string_view& token);
  // Token mode, one number read in place (no token for the common plain decimals): Number sets `out`;
  // NotNumber sets `token` to the token that is not one; End at end of text. Same values as parse_float
  // (parse_uint) of next_token's token.
  enum class Scan { Number, NotNumber, End };
  Scan next_float(float& out, std::string_view& token);
  Scan next_uint(std::uint64_t& out, std::string_view& token);
  // Token mode with errors naming what was expected: "expected <what>, found ...".
  std::string_view expect_token(const std::string& what);
  std::uint64_t expect_count(const std::string& what);
  // Token mode: the rest of the line of the last token, consuming its newline.
  std::string_view rest_of_line();
  // The next token without consuming it ("" at end of text).
  std::string_view peek_token() const;

  std::size_t line() const { return line_; }  // line of the last line/token returned
  std::size_t offset() const { return pos_; }
  std::size_t remaining() const { return text_.size() - pos_; }
  [[noreturn]] void fail(const std::string& what) const { fail_at(line_, what); }
  [[noreturn]] void fail_at(std::size_t line, const std::string& what) const;

 private:
  // Errors at end of file name the last line, not the empty one after the final newline.
  std::size_t eof_line() const {
    return !text_.empty() && text_.back() == '\n' && next_line_ > 1 ? next_line_ - 1 : next_line_;
  }

  // Past blanks and newlines: the token's first char, or null at end of text (line_ set either way).
  const char* skip_spaces();
  // The token starting at `p`; pos_ moves past it.
  std::string_view take_token(const char* p);
  template <class Number, class Plain, class Parse>
  Scan next_number(Number& out, std::string_view& token, Plain plain, Parse parse);

  std::string_view text_;
  std::string file_;
  std::size_t pos_;
  std::size_t line_ = 0;       // line of the last returned item
  std::size_t next_line_ = 1;  // line at pos_
};

}  // namespace robicp::io_detail
