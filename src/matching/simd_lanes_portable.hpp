#pragma once
// simd_lanes.hpp's Float8 and Lanes4 in plain C++, for CPUs without SSE2 or with ROBICP_PORTABLE_SEARCH: lane
// loops of the same IEEE operations, with the SSE instructions' min / max / compare / select rules, so this copy
// computes the same bits as the SSE one (CMake turns off FMA contraction for the searches).
namespace robicp::detail::ROBICP_ISA {

// One lane of SSE's minps / maxps: the second operand unless the first is below / above it (NaN, -0 vs +0).
inline float lane_min(float a, float b) { return a < b ? a : b; }
inline float lane_max(float a, float b) { return a > b ? a : b; }

template <class T, int N>
struct LaneArray {
  alignas(4 * N) T v[N];
  static LaneArray load(const T* p) {
    LaneArray r;
    for (int l = 0; l < N; ++l) r.v[l] = p[l];
    return r;
  }
  static LaneArray all(T x) {
    LaneArray r;
    for (int l = 0; l < N; ++l) r.v[l] = x;
    return r;
  }
  void store(T* p) const {
    for (int l = 0; l < N; ++l) p[l] = v[l];
  }
  template <class Op>
  LaneArray zip(const LaneArray& o, Op op) const {
    LaneArray r;
    for (int l = 0; l < N; ++l) r.v[l] = op(v[l], o.v[l]);
    return r;
  }
  template <class Op>
  unsigned mask(const LaneArray& o, Op op) const {  // bit l: op holds in lane l
    unsigned m = 0;
    for (int l = 0; l < N; ++l) m |= unsigned{op(v[l], o.v[l])} << l;
    return m;
  }
};

struct Float8 : LaneArray<float, 8> {
  Float8(const LaneArray<float, 8>& a) : LaneArray(a) {}  // NOLINT: the same lanes
  static Float8 load(const float* p) { return LaneArray::load(p); }
  static Float8 loadu(const float* p) { return LaneArray::load(p); }
  static Float8 all(float x) { return LaneArray::all(x); }
  Float8 operator+(const Float8& o) const { return zip(o, [](float a, float b) { return a + b; }); }
  Float8 operator-(const Float8& o) const { return zip(o, [](float a, float b) { return a - b; }); }
  Float8 operator*(const Float8& o) const { return zip(o, [](float a, float b) { return a * b; }); }
};
inline Float8 max(const Float8& a, const Float8& b) { return a.zip(b, lane_max); }
inline unsigned less(const Float8& a, const Float8& b) { return a.mask(b, [](float x, float y) { return x < y; }); }
inline unsigned less_equal(const Float8& a, const Float8& b) {
  return a.mask(b, [](float x, float y) { return x <= y; });
}
// Lanes in m from a, the others from b.
inline Float8 select(unsigned m, const Float8& a, const Float8& b) {
  Float8 r = b;
  for (int l = 0; l < 8; ++l)
    if (m >> l & 1u) r.v[l] = a.v[l];
  return r;
}

struct Lanes4 {  // the interface of simd_lanes.hpp's Lanes4; masks are lanes of all ones or zeros
  static constexpr int kWidth = 4;
  using D = LaneArray<float, 4>;
  using I = LaneArray<int, 4>;
  static D load(const float* p) { return D::load(p); }
  static I load(const int* p) { return I::load(p); }
  static void store(float* p, const D& v) { v.store(p); }
  static void store(int* p, const I& v) { v.store(p); }
  static D all(float x) { return D::all(x); }
  static I all(int x) { return I::all(x); }
  static D min(const D& a, const D& b) { return a.zip(b, lane_min); }
  static D max(const D& a, const D& b) { return a.zip(b, lane_max); }
  static I greater(const D& a, const D& b) {
    I r;
    for (int l = 0; l < 4; ++l) r.v[l] = a.v[l] > b.v[l] ? -1 : 0;
    return r;
  }
  // Lanes in m from a, the others from b.
  static I select(const I& m, const I& a, const I& b) {
    I r;
    for (int l = 0; l < 4; ++l) r.v[l] = (m.v[l] & a.v[l]) | (~m.v[l] & b.v[l]);
    return r;
  }
  // own shifted right by one lane, lane 0 from the vector before (its carry).
  template <class V>
  static V shifted(const V& own, const V& carry) {
    V r;
    r.v[0] = carry.v[3];
    for (int l = 1; l < 4; ++l) r.v[l] = own.v[l - 1];
    return r;
  }
  template <class V>
  static V carry(const V& own) { return own; }
  template <class V>
  static V zero_carry(const V&) { return V::all(0); }
  static void write_answer(const int* slots, const float* d2, int lanes, const int* original, int* ids, float* out) {
    write_lanes(slots, d2, lanes, original, ids, out);
  }
};

}  // namespace robicp::detail::ROBICP_ISA
