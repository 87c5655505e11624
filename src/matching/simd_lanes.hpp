#pragma once
// The SIMD shim of the searches, in namespace ROBICP_ISA (search_kernels.hpp): Float8 (8 float lanes, for the
// walk and the leaf scan) and the lane vectors of the sorted k-best lists (Lanes4: SSE, Lanes8: AVX2). Lane-wise
// IEEE operations only, so every copy computes the same bits. Masks of Float8 are 8-bit lane sets (bit l: lane l).
// SSE2 / AVX2 intrinsics where the CPU is x86, else (or with ROBICP_PORTABLE_SEARCH) simd_lanes_portable.hpp.
#if defined(__SSE2__) && !defined(ROBICP_PORTABLE_SEARCH)
#define ROBICP_SIMD_SSE2 1
#include <emmintrin.h>
#if defined(__AVX2__)
#define ROBICP_SIMD_AVX2 1
#include <immintrin.h>
#endif
#endif

namespace robicp::detail::ROBICP_ISA {

// Number of lanes in an 8-lane mask (no popcnt instruction in the x86-64 baseline).
inline int lane_count(unsigned m) {
  m = m - ((m >> 1) & 0x55u);
  m = (m & 0x33u) + ((m >> 2) & 0x33u);
  return static_cast<int>((m + (m >> 4)) & 0x0fu);
}

// The first `lanes` entries of one vector of a k-best list (slots, distances) as the caller's ids (-1 and +inf
// where empty).
inline void write_lanes(const int* slots, const float* d2, int lanes, const int* original, int* ids, float* out) {
  for (int j = 0; j < lanes; ++j) {
    const int s = slots[j];
    ids[j] = s < 0 ? -1 : original[s];
    out[j] = s < 0 ? __builtin_inff() : d2[j];
  }
}

}  // namespace robicp::detail::ROBICP_ISA

#if !defined(ROBICP_SIMD_SSE2)
#include "simd_lanes_portable.hpp"
#else
namespace robicp::detail::ROBICP_ISA {

#if defined(ROBICP_SIMD_AVX2)
struct Float8 {  // one AVX register
  __m256 v;
  static Float8 load(const float* p) { return {_mm256_load_ps(p)}; }  // 32-byte aligned
  static Float8 loadu(const float* p) { return {_mm256_loadu_ps(p)}; }
  static Float8 all(float x) { return {_mm256_set1_ps(x)}; }
  void store(float* p) const { _mm256_store_ps(p, v); }
  Float8 operator+(const Float8& o) const { return {_mm256_add_ps(v, o.v)}; }
  Float8 operator-(const Float8& o) const { return {_mm256_sub_ps(v, o.v)}; }
  Float8 operator*(const Float8& o) const { return {_mm256_mul_ps(v, o.v)}; }
};
inline Float8 max(const Float8& a, const Float8& b) { return {_mm256_max_ps(a.v, b.v)}; }
inline unsigned less(const Float8& a, const Float8& b) {
  return static_cast<unsigned>(_mm256_movemask_ps(_mm256_cmp_ps(a.v, b.v, _CMP_LT_OQ)));
}
inline unsigned less_equal(const Float8& a, const Float8& b) {
  return static_cast<unsigned>(_mm256_movemask_ps(_mm256_cmp_ps(a.v, b.v, _CMP_LE_OQ)));
}
// Lanes in m from a, the others from b.
inline Float8 select(unsigned m, const Float8& a, const Float8& b) {
  const __m256i bit = _mm256_setr_epi32(1, 2, 4, 8, 16, 32, 64, 128);
  const __m256i in = _mm256_cmpeq_epi32(_mm256_and_si256(_mm256_set1_epi32(static_cast<int>(m)), bit), bit);
  return {_mm256_blendv_ps(b.v, a.v, _mm256_castsi256_ps(in))};
}
#else
struct Float8 {  // two SSE registers
  __m128 lo, hi;
  static Float8 load(const float* p) { return {_mm_load_ps(p), _mm_load_ps(p + 4)}; }  // 16-byte aligned
  static Float8 loadu(const float* p) { return {_mm_loadu_ps(p), _mm_loadu_ps(p + 4)}; }
  static Float8 all(float x) { return {_mm_set1_ps(x), _mm_set1_ps(x)}; }
  void store(float* p) const { _mm_store_ps(p, lo), _mm_store_ps(p + 4, hi); }
  Float8 operator+(const Float8& o) const { return {_mm_add_ps(lo, o.lo), _mm_add_ps(hi, o.hi)}; }
  Float8 operator-(const Float8& o) const { return {_mm_sub_ps(lo, o.lo), _mm_sub_ps(hi, o.hi)}; }
  Float8 operator*(const Float8& o) const { return {_mm_mul_ps(lo, o.lo), _mm_mul_ps(hi, o.hi)}; }
};
inline Float8 max(const Float8& a, const Float8& b) { return {_mm_max_ps(a.lo, b.lo), _mm_max_ps(a.hi, b.hi)}; }
inline unsigned mask_bits(__m128 lo, __m128 hi) {
  return static_cast<unsigned>(_mm_movemask_ps(lo) | (_mm_movemask_ps(hi) << 4));
}
inline unsigned less(const Float8& a, const Float8& b) {
  return mask_bits(_mm_cmplt_ps(a.lo, b.lo), _mm_cmplt_ps(a.hi, b.hi));
}
inline unsigned less_equal(const Float8& a, const Float8& b) {
  return mask_bits(_mm_cmple_ps(a.lo, b.lo), _mm_cmple_ps(a.hi, b.hi));
}
// Lanes in m from a, the others from b.
inline Float8 select(unsigned m, const Float8& a, const Float8& b) {
  auto pick = [](unsigned m4, __m128 x, __m128 y) {
    const __m128i bit = _mm_setr_epi32(1, 2, 4, 8);
    const __m128 in = _mm_castsi128_ps(_mm_cmpeq_epi32(_mm_and_si128(_mm_set1_epi32(static_cast<int>(m4)), bit), bit));
    return _mm_or_ps(_mm_and_ps(in, x), _mm_andnot_ps(in, y));
  };
  return {pick(m & 15u, a.lo, b.lo), pick((m >> 4) & 15u, a.hi, b.hi)};
}
#endif

// The lane vectors of a sorted k-best list (k_best.hpp): distances D and slots I, the comparison of distances as
// a lane mask, the blend of slots by such a mask, and the shift right by one lane across consecutive vectors
// (a vector's left neighbours: `carry` holds what the vector before passes on to the next one's lane 0).
struct Lanes4 {
  static constexpr int kWidth = 4;
  using D = __m128;
  using I = __m128i;
  static D load(const float* p) { return _mm_load_ps(p); }
  static I load(const int* p) { return _mm_load_si128(reinterpret_cast<const I*>(p)); }
  static void store(float* p, D v) { _mm_store_ps(p, v); }
  static void store(int* p, I v) { _mm_store_si128(reinterpret_cast<I*>(p), v); }
  static D all(float x) { return _mm_set1_ps(x); }
  static I all(int x) { return _mm_set1_epi32(x); }
  static D min(D a, D b) { return _mm_min_ps(a, b); }
  static D max(D a, D b) { return _mm_max_ps(a, b); }
  static I greater(D a, D b) { return _mm_castps_si128(_mm_cmpgt_ps(a, b)); }
  // Lanes in m from a, the others from b.
  static I select(I m, I a, I b) {
#if defined(__SSE4_1__)
    return _mm_blendv_epi8(b, a, m);
#else
    return _mm_or_si128(_mm_and_si128(m, a), _mm_andnot_si128(m, b));
#endif
  }
  // own shifted right by one lane, lane 0 from the vector before (its carry).
  static I shifted(I own, I carry) { return _mm_or_si128(_mm_slli_si128(own, 4), _mm_srli_si128(carry, 12)); }
  static D shifted(D own, D carry) {
    return _mm_castsi128_ps(shifted(_mm_castps_si128(own), _mm_castps_si128(carry)));
  }
  static I carry(I own) { return own; }
  static D carry(D own) { return own; }
  static I zero_carry(I) { return _mm_setzero_si128(); }
  static D zero_carry(D) { return _mm_setzero_ps(); }

  static void write_answer(const int* slots, const float* d2, int lanes, const int* original, int* ids, float* out) {
    write_lanes(slots, d2, lanes, original, ids, out);
  }
};

#if defined(ROBICP_SIMD_AVX2)
struct Lanes8 {
  static constexpr int kWidth = 8;
  using D = __m256;
  using I = __m256i;
  static D load(const float* p) { return _mm256_load_ps(p); }
  static I load(const int* p) { return _mm256_load_si256(reinterpret_cast<const I*>(p)); }
  static void store(float* p, D v) { _mm256_store_ps(p, v); }
  static void store(int* p, I v) { _mm256_store_si256(reinterpret_cast<I*>(p), v); }
  static D all(float x) { return _mm256_set1_ps(x); }
  static I all(int x) { return _mm256_set1_epi32(x); }
  static D min(D a, D b) { return _mm256_min_ps(a, b); }
  static D max(D a, D b) { return _mm256_max_ps(a, b); }
  static I greater(D a, D b) { return _mm256_castps_si256(_mm256_cmp_ps(a, b, _CMP_GT_OQ)); }
  static I select(I m, I a, I b) { return _mm256_blendv_epi8(b, a, m); }
  // A lane rotation (lane l takes lane l - 1) whose lane 0 takes the carry's: the rotated vector before.
  static I rotated(I v) { return _mm256_permutevar8x32_epi32(v, _mm256_setr_epi32(7, 0, 1, 2, 3, 4, 5, 6)); }
  static D rotated(D v) { return _mm256_permutevar8x32_ps(v, _mm256_setr_epi32(7, 0, 1, 2, 3, 4, 5, 6)); }
  static I shifted(I own, I carry) { return _mm256_blend_epi32(rotated(own), carry, 0x01); }
  static D shifted(D own, D carry) { return _mm256_blend_ps(rotated(own), carry, 0x01); }
  static I carry(I own) { return rotated(own); }
  static D carry(D own) { return rotated(own); }
  static I zero_carry(I) { return _mm256_setzero_si256(); }
  static D zero_carry(D) { return _mm256_setzero_ps(); }

  // Lanes4::write_answer by whole vectors, ids gathered: scalar reads of just-stored vectors stall on the
  // store-to-load forwarding.
  static void write_answer(const int* slots, const float* d2, int lanes, const int* original, int* ids, float* out) {
    const I none = _mm256_set1_epi32(-1);
    const I s = load(slots);
    const I found = _mm256_cmpgt_epi32(s, none);
    const I id = _mm256_mask_i32gather_epi32(none, original, s, found, 4);
    const D d = _mm256_blendv_ps(_mm256_set1_ps(__builtin_inff()), load(d2), _mm256_castsi256_ps(found));
    store_first(ids, id, lanes);
    store_first(reinterpret_cast<int*>(out), _mm256_castps_si256(d), lanes);
  }
  // The first `lanes` (1..8) of v to p, by whole stores: AVX2's masked stores cost more than the gather.
  static void store_first(int* p, I v, int lanes) {
    if (lanes == 8) return _mm256_storeu_si256(reinterpret_cast<I*>(p), v);
    __m128i part = _mm256_castsi256_si128(v);
    if (lanes >= 4) {
      _mm_storeu_si128(reinterpret_cast<__m128i*>(p), part);
      part = _mm256_extracti128_si256(v, 1);
      p += 4, lanes -= 4;
    }
    if (lanes >= 2) {
      _mm_storel_epi64(reinterpret_cast<__m128i*>(p), part);
      part = _mm_srli_si128(part, 8);
      p += 2, lanes -= 2;
    }
    if (lanes == 1) *p = _mm_cvtsi128_si32(part);
  }
};
#endif

}  // namespace robicp::detail::ROBICP_ISA
#endif  // ROBICP_SIMD_SSE2
