#include "select.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>

namespace robicp::select_detail {

namespace {
// Order-preserving key: negative floats reversed below the positive ones.
std::uint32_t key(float f) {
  std::uint32_t b;
  std::memcpy(&b, &f, sizeof b);
  return (b & 0x80000000u) ? ~b : (b | 0x80000000u);
}
float unkey(std::uint32_t k) {
  const std::uint32_t b = (k & 0x80000000u) ? (k & 0x7fffffffu) : ~k;
  float f;
  std::memcpy(&f, &b, sizeof f);
  return f;
}

// Digits of 11, 11 and 10 bits, most significant first.
constexpr int kShift[3] = {21, 10, 0};
constexpr std::uint32_t kMask[3] = {0x7ff, 0x7ff, 0x3ff};
std::uint32_t digit(std::uint32_t k, int d) { return (k >> kShift[d]) & kMask[d]; }
}  // namespace

float kth_smallest(const float* v, std::size_t n, std::size_t k, std::vector<float>& work) {
  std::uint32_t prefix = 0;  // the key bits fixed so far
  const float* src = v;
  std::size_t count = n;
  for (int d = 0; d < 3; ++d) {
    // Two interleaved histograms: ICP errors crowd into few buckets, and increments of one counter in a row
    // wait for each other.
    std::array<std::array<std::uint32_t, 2048>, 2> two{};
    std::size_t i = 0;
    for (; i + 1 < count; i += 2) {
      ++two[0][digit(key(src[i]), d)];
      ++two[1][digit(key(src[i + 1]), d)];
    }
    if (i < count) ++two[0][digit(key(src[i]), d)];
    std::uint32_t b = 0;
    for (; k >= two[0][b] + two[1][b]; ++b) k -= two[0][b] + two[1][b];
    const std::size_t in_bucket = two[0][b] + two[1][b];
    prefix |= b << kShift[d];
    if (d == 2) break;
    // Keep the bucket's elements, compacted in place after the first pass (work may even hold v: an
    // element is written at or before the position it is read from). Without a branch: a bucket holds a
    // sizeable, unpredictable share of the errors.
    if (work.size() < in_bucket) work.resize(in_bucket);
    std::size_t kept = 0;
    float* out = work.data();
    for (std::size_t j = 0; j < count; ++j) {
      const float f = src[j];
      out[kept] = f;
      kept += digit(key(f), d) == b;
      if (kept == in_bucket) break;  // the rest cannot be in it; also keeps the write inside work
    }
    src = work.data();
    count = kept;
  }
  return unkey(prefix);
}

void smallest_sorted(const float* v, std::size_t n, std::size_t m, std::vector<float>& out, std::vector<float>& work) {
  out.resize(m);
  if (m == 0) return;
  // The m smallest: every value below the m-th, then copies of the m-th up to m.
  const float t = m < n ? kth_smallest(v, n, m - 1, work) : 0.f;
  std::size_t kept = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (m == n || v[i] < t) out[kept++] = v[i];
  while (kept < m) out[kept++] = t;
  // LSD radix sort of out: three stable passes, one per digit.
  work.resize(m);
  std::array<std::array<std::uint32_t, 2048>, 3> hist{};
  for (float f : out)
    for (int d = 0; d < 3; ++d) ++hist[d][digit(key(f), d)];
  float* from = out.data();
  float* to = work.data();
  for (int d = 2; d >= 0; --d) {
    std::uint32_t sum = 0;
    for (auto& h : hist[d]) {
      const std::uint32_t c = h;
      h = sum;
      sum += c;
    }
    for (std::size_t i = 0; i < m; ++i) to[hist[d][digit(key(from[i]), d)]++] = from[i];
    std::swap(from, to);
  }
  if (from != out.data()) std::copy(from, from + m, out.data());
}

}  // namespace robicp::select_detail
