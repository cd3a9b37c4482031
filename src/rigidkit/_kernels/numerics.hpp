// Small numerical helpers shared by every family: finiteness, norms that
// neither overflow nor underflow, sines and cosines in degrees, and the
// canonical sign of a quaternion.
#pragma once

#include <cmath>
#include <limits>

#include "simd.hpp"

namespace rigidkit {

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

/// |a|² for a vector that is not needed at unit scale (an axis, a rotation
/// vector): as scaled_norm2, but left unscaled whenever its largest component
/// is within 2^±400, where the squares can neither overflow nor underflow.
template <class V>
RK_INLINE V safe_norm2(const V* a, int n, V* scaled, V& scale) noexcept {
  return scaled_norm2(a, n, scaled, scale, 0x1p-400, 0x1p400);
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

/// sin and cos of x degrees, exact at multiples of 90 (as scipy.special's
/// sindg/cosdg): reduce modulo 360 (fmod is exact), split off the nearest
/// quadrant q·90 (the remainder y = r − 90q is exact by Sterbenz' lemma, since
/// r and 90q are within a factor of two), and evaluate on |y| ≤ 45.
template <class T>
inline void sincos_deg(T x, T& s, T& c) noexcept {
  const T r = std::fmod(x, T(360));
  const T q = std::nearbyint(r / T(90));
  const T y = r - q * T(90);
  const T a = y * T(0.017453292519943295769236907684886127L);  // π/180
  const T sa = std::sin(a), ca = std::cos(a);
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
