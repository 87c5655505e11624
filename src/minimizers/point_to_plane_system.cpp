// One-pass accumulation of the point-to-plane normal equations (Chen & Medioni 1992), the ICP hot path.
#include "point_to_plane_system.hpp"

#include <algorithm>
#include <climits>
#include <cmath>

#include "pair_checks.hpp"
#include "robicp/error.hpp"

// GCC/Clang only (vector extensions, target attributes), like the rest of the build.
#define ROBICP_ALWAYS_INLINE inline __attribute__((always_inline))

namespace robicp {

namespace {

// L pairs per step, one per lane of an L x double vector (GCC/Clang vector extension). Each lane keeps its
// own partial sums, so no sum is re-associated; lanes are added once at the end. L = 2 is SSE2 on x86-64
// (generic code elsewhere); L = 4 runs where the CPU has AVX2 + FMA (checked at run time).
template <int L>
struct Lanes {
  typedef double V __attribute__((vector_size(8 * L)));  // (`using` would drop the attribute)
};
constexpr int kUpper = 21;                          // upper triangle of A, row-major
constexpr int kSums = kUpper + 6 + 1 + 3 + 1 + 1;  // A, b, sum w, sum w p, sum w |p|^2, #(w > 0)
constexpr long kPrefetch = 16;                      // pairs ahead: reference rows are scattered

// One pair as read from the clouds.
struct Pair {
  double px, py, pz, nx, ny, nz, qx, qy, qz, w;
};

// Whether every id is in [0, size): integer min/max, vectorises.
ROBICP_ALWAYS_INLINE bool ids_in_range(const int* ids, long n, long size) {
  int lo = INT_MAX, hi = INT_MIN;
  for (long m = 0; m < n; ++m) {
    lo = std::min(lo, ids[m]);
    hi = std::max(hi, ids[m]);
  }
  return n == 0 || (lo >= 0 && hi < size);
}

struct Source {
  const float *P, *Q, *N, *W;
  const int *ri, *qi;
  long n, np, nq;
  float nz_scale;  // 0 drops the normals' z (force2D)

  Source(const MatchedPairs& pairs, bool planar)
      : P(pairs.reading.data()), Q(pairs.reference.data()), N(pairs.reference_normals->data()),
        W(pairs.weights.data()), ri(pairs.reading_ids.data()), qi(pairs.reference_ids.data()),
        n(static_cast<long>(pairs.reading_ids.size())), np(pairs.reading.cols()), nq(pairs.reference.cols()),
        nz_scale(planar ? 0.f : 1.f) {}

  // Pair m (ids already range-checked).
  ROBICP_ALWAYS_INLINE Pair load(long m) const {
    const long i = ri[m], j = qi[m];
    const float *p = P + 3 * i, *q = Q + 3 * j, *nn = N + 3 * j;
    return {p[0], p[1], p[2], nn[0], nn[1], nn[2] * nz_scale, q[0], q[1], q[2], W[m]};
  }
};

// Field f of the L pairs as one vector, built in registers (brace init, not lane-wise stores). Output by
// reference: returning an AVX vector from a function compiled without AVX would change the ABI.
template <int L>
ROBICP_ALWAYS_INLINE void lane(const Pair (&pr)[L], double Pair::*f, typename Lanes<L>::V& out) {
  if constexpr (L == 2)
    out = typename Lanes<L>::V{pr[0].*f, pr[1].*f};
  else
    out = typename Lanes<L>::V{pr[0].*f, pr[1].*f, pr[2].*f, pr[3].*f};
}

// J = [p x n ; n], d = n . (q - p); A += w J J^T (upper), b += w J d (Chen & Medioni 1992).
template <int L>
ROBICP_ALWAYS_INLINE void accumulate(const Pair (&pr)[L], typename Lanes<L>::V (&s)[kSums]) {
  using V = typename Lanes<L>::V;
  V px, py, pz, nx, ny, nz, qx, qy, qz, w;
  lane<L>(pr, &Pair::px, px), lane<L>(pr, &Pair::py, py), lane<L>(pr, &Pair::pz, pz);
  lane<L>(pr, &Pair::nx, nx), lane<L>(pr, &Pair::ny, ny), lane<L>(pr, &Pair::nz, nz);
  lane<L>(pr, &Pair::qx, qx), lane<L>(pr, &Pair::qy, qy), lane<L>(pr, &Pair::qz, qz);
  lane<L>(pr, &Pair::w, w);
  const V zero = V{}, positive = w > zero ? zero + 1 : zero;
  const V J[6] = {py * nz - pz * ny, pz * nx - px * nz, px * ny - py * nx, nx, ny, nz};
  const V d = nx * (qx - px) + ny * (qy - py) + nz * (qz - pz);
  int k = 0;
  for (int a = 0; a < 6; ++a) {
    const V wa = w * J[a];
    for (int c = a; c < 6; ++c) s[k++] += wa * J[c];
    s[kUpper + a] += wa * d;
  }
  s[27] += w;
  s[28] += w * px;
  s[29] += w * py;
  s[30] += w * pz;
  s[31] += w * (px * px + py * py + pz * pz);
  s[32] += positive;
}

// The whole pass; out[k] = sum over pairs of term k. False (nothing read) if an id is out of range.
template <int L>
ROBICP_ALWAYS_INLINE bool run(const Source& src, double (&out)[kSums]) {
  if (!ids_in_range(src.ri, src.n, src.np) || !ids_in_range(src.qi, src.n, src.nq)) return false;
  typename Lanes<L>::V s[kSums];
  for (auto& x : s) x = typename Lanes<L>::V{};
  Pair pr[L];
  long m = 0;
  for (; m + L <= src.n; m += L) {
    for (long k = m + kPrefetch; k < std::min(m + kPrefetch + L, src.n); ++k) {
      const long j = 3L * src.qi[k];
      __builtin_prefetch(src.Q + j);  // inline here: GCC drops prefetches in side-effect-free helpers
      __builtin_prefetch(src.N + j);
    }
    for (int l = 0; l < L; ++l) pr[l] = src.load(m + l);
    accumulate<L>(pr, s);
  }
  if (m < src.n) {  // tail: all-zero lanes add nothing
    for (int l = 0; l < L; ++l) pr[l] = m + l < src.n ? src.load(m + l) : Pair{};
    accumulate<L>(pr, s);
  }
  for (int k = 0; k < kSums; ++k) {
    out[k] = 0;
    for (int l = 0; l < L; ++l) out[k] += s[k][l];
  }
  return true;
}

bool run_baseline(const Source& src, double (&out)[kSums]) { return run<2>(src, out); }

#if defined(__x86_64__)
__attribute__((target("avx2,fma"))) bool run_avx2(const Source& src, double (&out)[kSums]) { return run<4>(src, out); }
bool has_avx2_fma() {
  static const bool yes = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return yes;
}
#endif

PointToPlaneSystem to_system(const double (&s)[kSums]) {
  PointToPlaneSystem sys;
  int k = 0;
  for (int a = 0; a < 6; ++a)
    for (int c = a; c < 6; ++c) sys.A(a, c) = sys.A(c, a) = s[k++];
  for (int a = 0; a < 6; ++a) sys.b(a) = s[kUpper + a];
  sys.weight_sum = s[27];
  sys.point_sum = Eigen::Vector3d(s[28], s[29], s[30]);
  sys.point_norm2_sum = s[31];
  sys.positive = static_cast<long>(s[32]);
  return sys;
}

}  // namespace

Eigen::Vector3d PointToPlaneSystem::centroid() const {
  return weight_sum > 0 ? Eigen::Vector3d(point_sum / weight_sum) : Eigen::Vector3d::Zero();
}

double PointToPlaneSystem::rms_radius() const {
  if (!(weight_sum > 0)) return 0;
  const double r2 = point_norm2_sum / weight_sum - centroid().squaredNorm();
  return std::sqrt(std::max(r2, 0.0));
}

PointToPlaneSystem accumulate_point_to_plane(const MatchedPairs& pairs, bool planar, AccumulateKernel kernel) {
  check_pair_counts(pairs, "PointToPlaneErrorMinimizer");
  const Source src(pairs, planar);
  double sums[kSums];
#if defined(__x86_64__)
  const bool avx2 = kernel == AccumulateKernel::Auto && has_avx2_fma();
  const bool ok = avx2 ? run_avx2(src, sums) : run_baseline(src, sums);
#else
  (void)kernel;
  const bool ok = run_baseline(src, sums);
#endif
  if (!ok) {
    check_pairs(pairs, "PointToPlaneErrorMinimizer");  // throws, naming the bad id range
    throw Error("PointToPlaneErrorMinimizer: an id is out of range");
  }
  return to_system(sums);
}

}  // namespace robicp

#undef ROBICP_ALWAYS_INLINE
