#include "select.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <utility>

#include "util/parallel.hpp"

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

using Histogram = std::array<std::uint32_t, 2048>;

// How many of src[0, count) have each value of digit d. Two interleaved histograms: ICP errors crowd into few
// buckets, and increments of one counter in a row wait for each other.
void count_digits(const float* src, std::size_t count, int d, Histogram& h) {
  std::array<Histogram, 2> two{};
  std::size_t i = 0;
  for (; i + 1 < count; i += 2) {
    ++two[0][digit(key(src[i]), d)];
    ++two[1][digit(key(src[i + 1]), d)];
  }
  if (i < count) ++two[0][digit(key(src[i]), d)];
  for (std::size_t b = 0; b < h.size(); ++b) h[b] = two[0][b] + two[1][b];
}

// The digits `first`.. of the k-th smallest of src[0, count), whose higher digits are `prefix`.
float select_from(const float* src, std::size_t count, std::size_t k, std::uint32_t prefix, int first,
                  std::vector<float>& work) {
  for (int d = first; d < 3; ++d) {
    Histogram h;
    count_digits(src, count, d, h);
    std::uint32_t b = 0;
    for (; k >= h[b]; ++b) k -= h[b];
    const std::size_t in_bucket = h[b];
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

// The first digit's pass in fixed chunks on the caller's threads (util/parallel.hpp): a histogram per chunk,
// then each chunk's elements of the k-th's bucket copied to the chunk's place in `out` (a buffer of its own:
// in place, a chunk would overwrite the previous one's). Integer counts, so the same k-th for any threads.
constexpr Index kChunk = 8192;
constexpr std::size_t kParallelFrom = 4 * kChunk;  // fewer: one thread is quicker than the handing out

float kth_smallest_parallel(const float* v, std::size_t n, std::size_t k, std::vector<float>& work) {
  // The caller's buffers, kept between calls (named here: a chunk on another thread must not see its own).
  thread_local std::vector<Histogram> kept_hist;
  thread_local std::vector<std::size_t> kept_at;
  thread_local std::vector<float> kept_out;
  std::vector<Histogram>& hist = kept_hist;
  std::vector<std::size_t>& at = kept_at;
  std::vector<float>& out = kept_out;
  const Index chunks = chunk_count(static_cast<Index>(n), kChunk);
  hist.resize(static_cast<std::size_t>(chunks));
  at.resize(static_cast<std::size_t>(chunks));
  const auto range = [n](Index c) {
    return std::pair<std::size_t, std::size_t>(static_cast<std::size_t>(c * kChunk),
                                               std::min(n, static_cast<std::size_t>((c + 1) * kChunk)));
  };
  parallel_chunks(chunks, [&](Index c) {
    const auto [begin, end] = range(c);
    count_digits(v + begin, end - begin, 0, hist[static_cast<std::size_t>(c)]);
  });
  std::uint32_t b = 0;
  for (;; ++b) {
    std::size_t in_bucket = 0;
    for (const Histogram& h : hist) in_bucket += h[b];
    if (k < in_bucket) break;
    k -= in_bucket;
  }
  std::size_t total = 0;
  for (Index c = 0; c < chunks; ++c) {
    at[static_cast<std::size_t>(c)] = total;
    total += hist[static_cast<std::size_t>(c)][b];
  }
  out.resize(total);
  parallel_chunks(chunks, [&](Index c) {
    const std::size_t mine = hist[static_cast<std::size_t>(c)][b];
    if (mine == 0) return;
    float* to = out.data() + at[static_cast<std::size_t>(c)];
    std::size_t kept = 0;
    const auto [begin, end] = range(c);
    for (std::size_t i = begin; i < end; ++i) {  // as select_from's copy: no branch, no write past `mine`
      to[kept] = v[i];
      kept += digit(key(v[i]), 0) == b;
      if (kept == mine) break;
    }
  });
  return select_from(out.data(), total, k, b << kShift[0], 1, work);
}
}  // namespace

float kth_smallest(const float* v, std::size_t n, std::size_t k, std::vector<float>& work) {
  if (n >= kParallelFrom && thread_budget() > 1) return kth_smallest_parallel(v, n, k, work);
  return select_from(v, n, k, 0, 0, work);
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
