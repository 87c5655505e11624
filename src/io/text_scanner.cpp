#include "text_scanner.hpp"

#include <charconv>
#include <cstdlib>
#include <cstring>
#include <type_traits>

#include "robicp/error.hpp"

namespace robicp::io_detail {

namespace {
inline bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }
// Any char up to ' ' that is a blank or '\n': one compare rejects every printable char (the token scan's hot path).
inline bool is_space(char c) {
  return static_cast<unsigned char>(c) <= ' ' &&
         (c == ' ' || c == '\n' || c == '\t' || c == '\r' || c == '\v' || c == '\f');
}

constexpr double kPow10[] = {1e0, 1e1, 1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                             1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15};

// Clinger's fast path (Clinger 1990, "How to read floating point numbers accurately"): "[-]ddd[.ddd]" with at
// most 15 digits is m / 10^k with m < 2^53 and k <= 15, both exact in double, so one IEEE division rounds it
// correctly to double. Rounding that to float gives the correctly rounded float (the value from_chars gives,
// bit for bit) unless the double lies exactly halfway between two floats, which is left to from_chars.
// Parses from `p` and moves it past the number; false (p unspecified) leaves the text to from_chars.
inline bool parse_plain_float(const char*& p, const char* end, float& out) {
  const bool negative = p != end && *p == '-';
  p += negative;
  std::uint64_t m = 0;  // may wrap past 19 digits: such numbers are rejected below
  const char* const int_begin = p;
  for (; p != end && static_cast<unsigned>(*p - '0') < 10; ++p) m = m * 10 + static_cast<unsigned>(*p - '0');
  std::ptrdiff_t digits = p - int_begin;
  if (digits == 0) return false;
  std::ptrdiff_t k = 0;
  if (p != end && *p == '.') {
    const char* const frac_begin = ++p;
    for (; p != end && static_cast<unsigned>(*p - '0') < 10; ++p) m = m * 10 + static_cast<unsigned>(*p - '0');
    k = p - frac_begin;
    if (k == 0) return false;
    digits += k;
  }
  if (digits > 15) return false;
  // m / 10^k is 0 or in [1e-15, 1e15): a normal float, where a halfway double has its 29 bits below float
  // precision equal to 1000...0.
  const double d = static_cast<double>(m) / kPow10[k];
  std::uint64_t bits;
  std::memcpy(&bits, &d, sizeof bits);
  if ((bits & ((std::uint64_t{1} << 29) - 1)) == (std::uint64_t{1} << 28)) return false;
  const auto v = static_cast<float>(d);
  out = negative ? -v : v;
  return true;
}

// Digits only, below 10^19 (no overflow); false leaves the text to from_chars.
inline bool parse_plain_uint(const char*& p, const char* end, std::uint64_t& out) {
  const char* const begin = p;
  std::uint64_t v = 0;
  for (; p != end && static_cast<unsigned>(*p - '0') < 10; ++p) v = v * 10 + static_cast<unsigned>(*p - '0');
  out = v;
  return p != begin && p - begin <= 19;
}

template <class Number, class Plain>
bool parse_whole(std::string_view t, Number& out, Plain plain) {
  const char* p = t.data();
  const char* const end = p + t.size();
  return plain(p, end, out) && p == end;
}

template <class Real>
bool parse_real(std::string_view t, Real& out) {
  if (!t.empty() && t.front() == '+') {
    t.remove_prefix(1);
    if (!t.empty() && (t.front() == '-' || t.front() == '+')) return false;
  }
  if constexpr (std::is_same_v<Real, float>)
    if (parse_whole(t, out, parse_plain_float)) return true;
  const char* end = t.data() + t.size();
  auto r = std::from_chars(t.data(), end, out);
  if (r.ptr != end) return false;
  if (r.ec == std::errc::result_out_of_range) {
    // Rare: let strtod saturate to inf or flush to 0, as C does.
    if (t.size() > 100) return false;
    char buf[128];
    std::memcpy(buf, t.data(), t.size());
    buf[t.size()] = '\0';
    out = static_cast<Real>(std::strtod(buf, nullptr));
    return true;
  }
  return r.ec == std::errc();
}
}  // namespace

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_blank(s.back())) s.remove_suffix(1);
  return s;
}

bool parse_float(std::string_view t, float& out) { return parse_real(t, out); }
bool parse_double(std::string_view t, double& out) { return parse_real(t, out); }

bool parse_uint(std::string_view t, std::uint64_t& out) {
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  if (parse_whole(t, out, parse_plain_uint)) return true;
  const char* end = t.data() + t.size();
  auto r = std::from_chars(t.data(), end, out);
  return !t.empty() && r.ec == std::errc() && r.ptr == end;
}

std::string quote(std::string_view t) {
  if (t.empty()) return "end of file";
  if (t.size() > 40) return "'" + std::string(t.substr(0, 40)) + "...'";
  return "'" + std::string(t) + "'";
}

void append_float(std::string& out, float v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

void split_fields(std::string_view line, char delim, std::vector<std::string_view>& fields) {
  fields.clear();
  if (delim == ' ') {
    std::size_t i = 0;
    while (true) {
      while (i < line.size() && is_blank(line[i])) ++i;
      if (i == line.size()) return;
      const std::size_t start = i;
      while (i < line.size() && !is_blank(line[i])) ++i;
      fields.push_back(line.substr(start, i - start));
    }
  }
  if (trim(line).empty()) return;
  std::size_t start = 0;
  while (true) {
    const std::size_t end = line.find(delim, start);
    fields.push_back(trim(line.substr(start, end == std::string_view::npos ? std::string_view::npos : end - start)));
    if (end == std::string_view::npos) return;
    start = end + 1;
  }
}

TextScanner::TextScanner(std::string_view text, std::string file) : text_(text), file_(std::move(file)), pos_(0) {}

bool TextScanner::next_line(std::string_view& line) {
  if (pos_ >= text_.size()) {
    line_ = eof_line();
    return false;
  }
  const char* begin = text_.data() + pos_;
  const void* nl = std::memchr(begin, '\n', text_.size() - pos_);
  const std::size_t len = nl ? static_cast<const char*>(nl) - begin : text_.size() - pos_;
  line = std::string_view(begin, len);
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  pos_ += len + (nl ? 1 : 0);
  line_ = next_line_++;
  return true;
}

inline const char* TextScanner::skip_spaces() {
  // Locals, not members, in the loop: a store to a member could alias the chars read.
  const char* const end = text_.data() + text_.size();
  const char* p = text_.data() + pos_;
  std::size_t lines = 0;
  for (; p != end && is_space(*p); ++p) lines += *p == '\n';
  next_line_ += lines;
  pos_ = static_cast<std::size_t>(p - text_.data());
  if (p == end) {
    line_ = eof_line();
    return nullptr;
  }
  line_ = next_line_;
  return p;
}

inline std::string_view TextScanner::take_token(const char* p) {
  const char* const end = text_.data() + text_.size();
  const char* const start = p;
  while (p != end && !is_space(*p)) ++p;
  pos_ = static_cast<std::size_t>(p - text_.data());
  return {start, static_cast<std::size_t>(p - start)};
}

bool TextScanner::next_token(std::string_view& token) {
  const char* p = skip_spaces();
  if (!p) return false;
  token = take_token(p);
  return true;
}

template <class Number, class Plain, class Parse>
TextScanner::Scan TextScanner::next_number(Number& out, std::string_view& token, Plain plain, Parse parse) {
  const char* const start = skip_spaces();
  if (!start) return Scan::End;
  const char* const end = text_.data() + text_.size();
  const char* p = start;
  // The plain number must fill the token; anything else goes through the whole-token parse.
  if (plain(p, end, out) && (p == end || is_space(*p))) {
    pos_ = static_cast<std::size_t>(p - text_.data());
    return Scan::Number;
  }
  token = take_token(start);
  return parse(token, out) ? Scan::Number : Scan::NotNumber;
}

TextScanner::Scan TextScanner::next_float(float& out, std::string_view& token) {
  return next_number(out, token, parse_plain_float, parse_float);
}

TextScanner::Scan TextScanner::next_uint(std::uint64_t& out, std::string_view& token) {
  return next_number(out, token, parse_plain_uint, parse_uint);
}

std::string_view TextScanner::expect_token(const std::string& what) {
  std::string_view t;
  if (!next_token(t)) fail("expected " + what + ", found end of file");
  return t;
}

std::uint64_t TextScanner::expect_count(const std::string& what) {
  std::string_view t = expect_token(what);
  std::uint64_t v;
  if (!parse_uint(t, v)) fail("expected " + what + ", found " + quote(t));
  return v;
}

std::string_view TextScanner::rest_of_line() {
  std::string_view rest;
  const std::size_t keep = line_;
  if (pos_ < text_.size()) next_line(rest);
  line_ = keep;
  return rest;
}

std::string_view TextScanner::peek_token() const {
  std::size_t p = pos_;
  while (p < text_.size() && is_space(text_[p])) ++p;
  std::size_t e = p;
  while (e < text_.size() && !is_space(text_[e])) ++e;
  return text_.substr(p, e - p);
}

void TextScanner::fail_at(std::size_t line, const std::string& what) const {
  throw FileError(file_, "line " + std::to_string(line), what);
}

}  // namespace robicp::io_detail
