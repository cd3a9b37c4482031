// Small numerical helpers shared by every family: finiteness, norms that
// neither overflow nor underflow, sines and cosines in degrees, and the
// canonical sign of a quaternion.
#pragma once

#include <cmath>
#include <limits>
#include <type_traits>

#include "simd.hpp"

namespace rigidkit {

/// k eps of the storage type S, as a double: the one form of a threshold
/// relative to the precision a result is stored in (the gimbal lock of
/// euler.hpp, the half turn of axis_angle.hpp).  The kernels that use it are
/// templates on S (def<template> in gufunc.hpp), since float32 data is
/// computed in double.
template <class S>
constexpr double eps_of(double k) noexcept {
  return k * double(std::numeric_limits<S>::epsilon());
}

/// The float32 overflow threshold of fits_storage: 2^128 − 2^103, exported
/// as FLOAT32_OVERFLOW (doubles at or above it round to inf in float32).
inline constexpr double kFloat32Overflow = 0x1.ffffffp+127;

/// Whether x (computed in double) is finite once stored as S: |x| ≤ max(S)
/// for double, which is false for inf and NaN too; for float, |x| below
/// 2^128 − 2^103, the midpoint between float32's largest number and 2^128,
/// from which round-to-nearest gives inf (a double just above max(float)
/// rounds to max(float): it fits).  The one overflow threshold of the
/// kernels; rigidkit._errors' reasons use the same.
template <class S, class V>
RK_INLINE auto fits_storage(V x) noexcept {
  if constexpr (std::is_same_v<S, float>) {
    return vabs(x) < kFloat32Overflow;
  } else {
    return vabs(x) <= std::numeric_limits<double>::max();
  }
}

/// Whether every a[0..n) is finite (a mask for lanes).
template <class V>
RK_INLINE Mask<V> all_finite(const V* a, int n) noexcept {
  Mask<V> ok = vfinite(a[0]);
  for (int i = 1; i < n; ++i) ok = mand(ok, vfinite(a[i]));
  return ok;
}

/// max_i |a_i|.
template <class V>
RK_INLINE V max_abs(const V* a, int n) noexcept {
  V m = vabs(a[0]);
  for (int i = 1; i < n; ++i) m = vmax(m, vabs(a[i]));
  return m;
}

/// Sum of squares of a[0..n) after scaling a so that its largest component
/// has magnitude in [lo, hi] (by default [1/2, 2]: unit scale): `scaled`
/// receives a/scale, and scale is 1 on the
/// common path (unit quaternions and axes always qualify) or else an exact
/// power of two, so the scaling itself rounds nothing.  Working on an operand
/// of unit scale means that neither |a|² nor the products of a with another
/// operand overflow or underflow, whatever the norm of a (1e-300 or 1e300).
/// Returns 0 for a zero vector.  Inputs must be finite.
template <class V>
RK_INLINE V scaled_norm2(const V* a, int n, V* scaled, V& scale, double lo = 0.5, double hi = 2.0) noexcept {
  const V m = max_abs(a, n);
  const Mask<V> inside = mand(m >= lo, m <= hi);
  scale = splat<V>(1.0);
  if (all_of(inside)) {  // every lane on the common path: a branch taken per call, not per lane
    for (int i = 0; i < n; ++i) scaled[i] = a[i];
  } else {
    // Subnormal m has no exponent bits to read: lift it by 2^600 first (exact).
    const Mask<V> tiny = m < 0x1p-900;
    const V lift = select(tiny, splat<V>(0x1p600), splat<V>(1.0));
    const V p = select(m > 0.0, pow2_floor(m * lift), splat<V>(1.0));  // 2^⌊log2(m·lift)⌋
    for (int i = 0; i < n; ++i) scaled[i] = select(inside, a[i], (a[i] * lift) / p);
    scale = select(inside, scale, p / lift);
  }
  V n2 = scaled[0] * scaled[0];
  for (int i = 1; i < n; ++i) n2 += scaled[i] * scaled[i];
  return n2;
}

/// b = a/scale exactly, with scale a power of two: 1 when max|a| is 0 or
/// within 2^±500 in every lane (a branch taken per call, not per lane), else,
/// lane by lane, 2^⌊log2 max|a|⌋ (max|b| ∈ [1, 2)) for the lanes outside.
/// Products of two operands within 2^±500 neither overflow nor underflow,
/// and sums of a few of them stay below 2^1003: a kernel computes on b, then
/// multiplies its result by the scale (mul_pow2), which rounds at most once
/// where the result is normal, overflows only if the result itself does, and
/// leaves the inside lanes untouched.  Returns whether every lane was inside
/// (scale 1, b = a): the rescaling can then be skipped.  a must be finite in
/// the lanes whose result is used.
template <class V>
RK_INLINE bool pow2_scale(const V* a, int n, V* b, V& scale) noexcept {
  const V m = max_abs(a, n);
  const Mask<V> inside = mor(mand(m >= 0x1p-500, m <= 0x1p500), m == 0.0);
  scale = splat<V>(1.0);
  if (all_of(inside)) {
    for (int i = 0; i < n; ++i) b[i] = a[i];
    return true;
  }
  // As scaled_norm2: a subnormal m is lifted by 2^600 first (exact).
  const Mask<V> tiny = m < 0x1p-900;
  const V lift = select(tiny, splat<V>(0x1p600), splat<V>(1.0));
  const V p = select(m > 0.0, pow2_floor(m * lift), splat<V>(1.0));
  for (int i = 0; i < n; ++i) b[i] = select(inside, a[i], (a[i] * lift) / p);
  scale = select(inside, scale, p / lift);
  return false;
}

/// x·s1·s2 for powers of two s1, s2 (pow2_scale's, so 2^-1074 ≤ s ≤ 2^1023),
/// without a spurious overflow or underflow of s1·s2 itself: when one is ≤ 1
/// and the other ≥ 1 their product is an exact power of two in range and x is
/// multiplied once; when both are ≥ 1 (or both ≤ 1) the partial product
/// x·lo overflows (underflows) only if the result does.  One rounding where
/// the result is normal; in the subnormal range at most two.
template <class V>
RK_INLINE V mul_pow2(V x, V s1, V s2) noexcept {
  const Mask<V> ordered = s1 <= s2;
  const V lo = select(ordered, s1, s2), hi = select(ordered, s2, s1);
  const Mask<V> mixed = mand(lo <= 1.0, hi >= 1.0);
  return select(mixed, x * (lo * hi), (x * lo) * hi);
}

/// x·s1·s2 + y·s3 for powers of two s1, s2, s3 (pow2_scale's) and x, y at
/// unit scale (|x|, |y| ≤ 16), without a spurious overflow: where either term
/// may be near the overflow threshold (scale above 2^900) both are formed at
/// 2^-8 of their size and the sum multiplied back by 2^8 (exact), so that
/// x·s1·s2 beyond the largest double with a finite sum (a large translation
/// cancelling a large product) is not inf − inf.  The other term is then at
/// most 2^-8 of the threshold scale: losing it to underflow costs nothing at
/// the result's scale.
template <class V>
RK_INLINE V mul_add_pow2(V x, V s1, V s2, V y, V s3) noexcept {
  const Mask<V> big = mor(s1 * s2 > 0x1p900, s3 > 0x1p900);  // s1·s2 = inf counts as big
  const V g = select(big, splat<V>(0x1p-8), splat<V>(1.0));
  const V hi = vmax(s1, s2), lo = select(s1 > s2, s2, s1);
  return (mul_pow2(x, lo, hi * g) + y * (s3 * g)) * select(big, splat<V>(0x1p8), splat<V>(1.0));
}

/// |a|² for a vector that is not needed at unit scale (an axis, a rotation
/// vector): as scaled_norm2, but left unscaled whenever its largest component
/// is within 2^±400, where the squares can neither overflow nor underflow.
template <class V>
RK_INLINE V safe_norm2(const V* a, int n, V* scaled, V& scale) noexcept {
  return scaled_norm2(a, n, scaled, scale, 0x1p-400, 0x1p400);
}

/// a² = hi + lo exactly: Dekker's product with Veltkamp's split (2²⁷ + 1),
/// exact without an FMA for |a| within 2^±400 (the build never contracts
/// a*b + c into one, -ffp-contract=off, which this relies on).
template <class V>
RK_INLINE void two_square(V a, V& hi, V& lo) noexcept {
  const V c = 134217729.0 * a;
  const V ah = c - (c - a), al = a - ah;
  hi = a * a;
  lo = ((ah * ah - hi) + 2.0 * ah * al) + al * al;
}

/// a + b = s + e exactly (Knuth's TwoSum).
template <class V>
RK_INLINE void two_sum(V a, V b, V& s, V& e) noexcept {
  s = a + b;
  const V bb = s - a;
  e = (a - (s - bb)) + (b - bb);
}

/// |a| of a 3-vector with components within 2^±400 (safe_norm2's scaled
/// vector), correctly rounded but for a few units in the 100th bit: the sum
/// of squares in double-double, then one Newton step on its square root.
/// (The plain sqrt of the rounded sum is off by up to 1.75 ulp, and near
/// θ = π that error, through u = ω/θ, weighs twice on the entries of R(θ, u).)
template <class V>
RK_INLINE V accurate_norm3(const V a[3]) noexcept {
  V h[3], l[3];
  for (int i = 0; i < 3; ++i) two_square(a[i], h[i], l[i]);
  V s1, e1, s2, e2;
  two_sum(h[0], h[1], s1, e1);
  two_sum(s1, h[2], s2, e2);
  const V lo = ((l[0] + l[1]) + (l[2] + e1)) + e2;
  const V r = vsqrt(s2);
  V rh, rl;
  two_square(r, rh, rl);
  const Mask<V> nonzero = r > 0.0;
  return r + select(nonzero, (((s2 - rh) - rl) + lo) / select(nonzero, 2.0 * r, splat<V>(1.0)), splat<V>(0.0));
}

/// Unit vector along a[0..n) (into u); false for a zero vector.
template <class V>
RK_INLINE Mask<V> normalize(const V* a, int n, V* u) noexcept {
  V scale;
  const V n2 = safe_norm2(a, n, u, scale);
  const Mask<V> nonzero = n2 > 0.0;
  const V inv = 1.0 / vsqrt(select(nonzero, n2, splat<V>(1.0)));
  for (int i = 0; i < n; ++i) u[i] *= inv;
  return nonzero;
}

/// a·b = p + e exactly (Dekker's product, Veltkamp's split; exact without
/// an FMA for |a|, |b| within 2^±400, as two_square).
template <class V>
RK_INLINE void two_prod(V a, V b, V& p, V& e) noexcept {
  const V ca = 134217729.0 * a, cb = 134217729.0 * b;
  const V ah = ca - (ca - a), al = a - ah, bh = cb - (cb - b), bl = b - bh;
  p = a * b;
  e = ((ah * bh - p) + ah * bl + al * bh) + al * bl;
}

/// Unit vector along a 3-vector (into u) and its norm |a| = n·scale, both
/// to about 1 ulp with a single division.  The sum of squares of
/// safe_norm2's scaled vector is formed exactly in double-word (s + lo, as
/// accurate_norm3), r = sqrt(s) and i = 1/r rounded; then, with the residual
/// d = (s + lo) − r² (exact) and the error e = 1 − r·i (exact by two_prod),
///   n   = r + d·i/2                   (= accurate_norm3, to a few 2^-100),
///   1/n = i + i·(e − d·i²/2)          (to first order in e and d, both
///                                      ≲ 2^-52: the neglected terms ~2^-104),
/// and u = a·(1/n): u_i within 1/2 ulp (1/n rounded) + 1/2 ulp (the product)
/// of the exact a_i/|a|, where normalize's rounded sum of squares, square root
/// and reciprocal give about 2.5 ulp: for axis_angle_apply near θ = π, where
/// v' ≈ 2 u (uᵀv) − v carries u's relative error twice.  (R(θ, u) itself is
/// better and cheaper on the unnormalised axis: matrix_from_axis_terms.)
/// Division per component would round once instead of twice but cost three
/// divisions.  For the zero vector: false, u = 0, n = 1.
template <class V>
RK_INLINE Mask<V> normalize3_accurate(const V a[3], V u[3], V& n, V& scale) noexcept {
  V b[3];
  const V n2 = safe_norm2(a, 3, b, scale);
  const Mask<V> nonzero = n2 > 0.0;
  V h[3], l[3];
  for (int k = 0; k < 3; ++k) two_square(b[k], h[k], l[k]);
  V s1, e1, s2, e2;
  two_sum(h[0], h[1], s1, e1);
  two_sum(s1, h[2], s2, e2);
  const V lo = ((l[0] + l[1]) + (l[2] + e1)) + e2;
  const V r = vsqrt(select(nonzero, s2, splat<V>(1.0)));
  const V inv0 = 1.0 / r;
  V rh, rl, p, pe;
  two_square(r, rh, rl);
  two_prod(r, inv0, p, pe);
  const V d = select(nonzero, ((s2 - rh) - rl) + lo, splat<V>(0.0));
  const V e = (1.0 - p) - pe;  // 1 − p is exact (p within an ulp of 1)
  const V hi = 0.5 * inv0;
  n = r + d * hi;
  const V inv = inv0 + inv0 * (e - d * (hi * inv0));
  for (int k = 0; k < 3; ++k) u[k] = b[k] * inv;
  return nonzero;
}

/// sin and cos of x degrees, exact at multiples of 90 (as scipy.special's
/// sindg/cosdg): reduce modulo 360 (fmod is exact), split off the nearest
/// quadrant q·90 (the remainder y = r − 90q is exact by Sterbenz' lemma, since
/// r and 90q are within a factor of two), and evaluate on |y| ≤ 45.  At
/// y = ±45 the radian argument fl(π/4) is below π/4 and its sine rounds to
/// the double below fl(√½) while its cosine rounds to fl(√½): there the sine
/// is taken as ±cos, so that sin 45° = cos 45° = fl(√½), both correctly
/// rounded.  The half angles of multiples of 90° then give quaternions whose
/// non-zero components are equal in magnitude, and matrix_from_quat turns
/// those into exact matrices.
template <class T>
inline void sincos_deg(T x, T& s, T& c) noexcept {
  const T r = std::fmod(x, T(360));
  const T q = std::nearbyint(r / T(90));
  const T y = r - q * T(90);
  const T a = y * T(0.017453292519943295769236907684886127L);  // π/180
  const T ca = std::cos(a);
  const T sa = std::fabs(y) == T(45) ? std::copysign(ca, y) : std::sin(a);
  switch (((static_cast<int>(q) % 4) + 4) % 4) {
    // 0 − x rather than −x: an exact zero comes out as +0, not −0.
    case 0: s = sa; c = ca; break;
    case 1: s = ca; c = T(0) - sa; break;
    case 2: s = T(0) - sa; c = T(0) - ca; break;
    default: s = T(0) - ca; c = sa; break;
  }
}

/// Canonical sign of a quaternion (w, x, y, z): w > 0, or at w = 0 the first
/// non-zero of x, y, z positive, so that q and −q map to one representative.
/// Selects, not branches: the sign of a random rotation's q is unpredictable.
template <class V>
RK_INLINE void canonicalize_quat(V q[4]) noexcept {
  Mask<V> flip = q[3] < 0.0;
  for (int i = 2; i >= 0; --i) flip = mselect(q[i] != 0.0, q[i] < 0.0, flip);
  for (int i = 0; i < 4; ++i) q[i] = select(flip, 0.0 - q[i], q[i]);  // 0 − x, not −x: zeros stay +0
  q[0] += 0.0;  // −0 → +0
}

}  // namespace rigidkit
