#include "text_scanner.hpp"

#include <charconv>
#include <cstdlib>
#include <cstring>

#include "robicp/error.hpp"

namespace robicp::io_detail {

namespace {
inline bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }
// Any char up to ' ' that is a blank or '\n': one compare rejects every printable char (the token scan's hot path).
inline bool is_space(char c) {
  return static_cast<unsigned char>(c) <= ' ' &&
         (c == ' ' || c == '\n' || c == '\t' || c == '\r' || c == '\v' || c == '\f');
}

template <class Real>
bool parse_real(std::string_view t, Real& out) {
  if (!t.empty() && t.front() == '+') {
    t.remove_prefix(1);
    if (!t.empty() && (t.front() == '-' || t.front() == '+')) return false;
  }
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

bool TextScanner::next_token(std::string_view& token) {
  const char* s = text_.data();
  const std::size_t n = text_.size();
  while (pos_ < n && is_space(s[pos_])) {
    if (s[pos_] == '\n') ++next_line_;
    ++pos_;
  }
  if (pos_ == n) {
    line_ = eof_line();
    return false;
  }
  line_ = next_line_;
  const std::size_t start = pos_;
  while (pos_ < n && !is_space(s[pos_])) ++pos_;
  token = std::string_view(s + start, pos_ - start);
  return true;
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
