#pragma once
// The robust functions of the paper's Table I, as pure inline functions of the scaled error e = d / s
// (paper Eq. 2) and the tuning parameter k > 0. Inline and branch-free (ternaries are selects), so a loop
// over the ~57k errors of an iteration can vectorize: GCC does it for all but Welsch and Student (exp/log)
// once it may assume no FP traps (-fno-trapping-math); with default flags the loop stays scalar, at
// ~2-5 ns per error (Student ~20 ns), far below the cost of matching.
//
// Each w() is Table I's weight column exactly, so w(0) = 1 for every bounded function (Student: (k+3)/k).
// Where Table I gives a cost rho(), it is here too (used by the tests: w = rho'(e) / e). Two of Table I's
// costs do not match their weights exactly: for GM, rho'(e)/e = w(e)/k, and for Tukey rho'(e)/e = 3 w(e).
// A constant factor on every weight does not change the IRLS minimum (paper Eq. 3), so the weights are
// kept as Table I (and libpointmatcher) give them.
//
// Every w() is finite and >= 0 for every e in [0, +inf] and every finite k > 0 (no NaN, no inf; e = +inf
// gives 0, or 1 for L2), except Student's at e = 0 when k is below ~1e-308 (+inf), which the filters clamp.
#include <algorithm>
#include <cmath>

namespace robicp::robust {

// L1's weight 1/|e| is infinite at e = 0 (Table I; paper Fig. 1: "L1 gives an infinite weight to a point
// directly on top of a reference point"). robicp uses 1 / max(|e|, kL1MinError) instead: the weight is capped
// at 1e6, well below float overflow. With s = 1 the cap is 1 um, below the resolution of float distances
// at scan ranges, so it never changes a real match.
constexpr double kL1MinError = 1e-6;

// ---- Weights w(e) -------------------------------------------------------------------------------------

// Table I, L2: w = 1.
template <class T>
inline T l2(T /*e*/, T /*k*/ = T(1)) { return T(1); }

// Table I, L1: w = 1/|e| (capped at 1/kL1MinError, see above).
template <class T>
inline T l1(T e, T /*k*/ = T(1)) { return T(1) / std::max(std::abs(e), T(kL1MinError)); }

// Table I, Huber: w = 1 if |e| <= k, else k/|e|.
template <class T>
inline T huber(T e, T k) { const T a = std::abs(e); return a <= k ? T(1) : k / a; }

// Table I, Cauchy: w = 1 / (1 + (e/k)^2).
template <class T>
inline T cauchy(T e, T k) { const T r = e / k; return T(1) / (T(1) + r * r); }

// Table I, GM (Geman-McClure): w = k^2 / (k + e^2)^2, evaluated as 1 / (1 + e^2/k)^2 (same value; no
// k^2 underflow for tiny k, no inf/inf for huge e).
template <class T>
inline T gm(T e, T k) { const T q = T(1) / (T(1) + e * e / k); return q * q; }

// Table I, SC (Switchable Constraint): w = 1 if e^2 <= k, else 4k^2 / (k + e^2)^2 = (2 / (1 + e^2/k))^2.
template <class T>
inline T sc(T e, T k) {
  const T e2 = e * e, q = T(2) / (T(1) + e2 / k);
  return e2 <= k ? T(1) : q * q;
}

// Table I, Welsch: w = exp(-(e/k)^2).
template <class T>
inline T welsch(T e, T k) { const T r = e / k; return std::exp(-(r * r)); }

// Table I, Tukey: w = (1 - (e/k)^2)^2 if |e| <= k, else 0.
template <class T>
inline T tukey(T e, T k) {
  const T r = e / k, u = T(1) - r * r;
  return std::abs(e) <= k ? u * u : T(0);
}

// The paper's Student weight uses d = 3 degrees of freedom (libpointmatcher's `const T d = 3`).
constexpr double kStudentDof = 3;

// Table I, Student: w = (k + d) (1 + e^2/k)^(-(k+d)/2) / (k + e^2), d = 3.
// Note: as k -> inf this tends to exp(-e^2/2), not to 1.
template <class T>
inline T student(T e, T k) {
  const T e2 = e * e, kd = k + T(kStudentDof);
  return kd / (k + e2) * std::exp(-kd / T(2) * std::log1p(e2 / k));
}

// Table I, Max. Dist.: w = 1 if |e| <= k, else 0.
template <class T>
inline T maxdist(T e, T k) { return std::abs(e) <= k ? T(1) : T(0); }

// ---- Costs rho(e), where Table I gives one (Student has none; Trimmed is not a function of e alone) ----

// Table I, L2: rho = e^2 / 2.
template <class T>
inline T rho_l2(T e, T /*k*/ = T(1)) { return e * e / T(2); }

// Table I, L1: rho = |e|.
template <class T>
inline T rho_l1(T e, T /*k*/ = T(1)) { return std::abs(e); }

// Table I, Huber: rho = e^2/2 if |e| <= k, else k (|e| - k/2).
template <class T>
inline T rho_huber(T e, T k) { const T a = std::abs(e); return a <= k ? e * e / T(2) : k * (a - k / T(2)); }

// Table I, Cauchy: rho = k^2/2 log(1 + (e/k)^2).
template <class T>
inline T rho_cauchy(T e, T k) { const T r = e / k; return k * k / T(2) * std::log1p(r * r); }

// Table I, GM: rho = (e^2/2) / (k + e^2).
template <class T>
inline T rho_gm(T e, T k) { return e * e / T(2) / (k + e * e); }

// Table I, SC: rho = e^2/2 if e^2 <= k, else 2k e^2 / (k + e^2) - k/2.
template <class T>
inline T rho_sc(T e, T k) {
  const T e2 = e * e;
  return e2 <= k ? e2 / T(2) : T(2) * k * e2 / (k + e2) - k / T(2);
}

// Table I, Welsch: rho = k^2/2 (1 - exp(-(e/k)^2)).
template <class T>
inline T rho_welsch(T e, T k) { const T r = e / k; return k * k / T(2) * (T(1) - std::exp(-(r * r))); }

// Table I, Tukey: rho = k^2 (1 - (1 - (e/k)^2)^3) / 2 if |e| <= k, else k^2/2.
template <class T>
inline T rho_tukey(T e, T k) {
  const T r = e / k, u = T(1) - r * r;
  return std::abs(e) <= k ? k * k * (T(1) - u * u * u) / T(2) : k * k / T(2);
}

// Table I, Max. Dist.: rho = e^2/2 if |e| <= k, else k^2/2.
template <class T>
inline T rho_maxdist(T e, T k) { return std::abs(e) <= k ? e * e / T(2) : k * k / T(2); }

}  // namespace robicp::robust
