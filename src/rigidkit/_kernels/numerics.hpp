// Small numerical helpers shared by every family: finiteness, norms that
// neither overflow nor underflow, sines and cosines in degrees, and the
// canonical sign of a quaternion.
#pragma once

#include <cmath>
#include <limits>

namespace rigidkit {

template <class T>
inline bool all_finite(const T* a, int n) noexcept {
  bool ok = true;
  for (int i = 0; i < n; ++i) ok &= std::isfinite(a[i]);  // no branch: vectorises
  return ok;
}

/// Larger of two finite numbers.  Not std::fmax, whose NaN rules make GCC
/// call libm instead of emitting one max instruction.
template <class T>
inline T max2(T a, T b) noexcept { return a > b ? a : b; }

/// max_i |a_i| of finite a.
template <class T>
inline T max_abs(const T* a, int n) noexcept {
  T m = T(0);
  for (int i = 0; i < n; ++i) m = max2(m, std::fabs(a[i]));
  return m;
}

/// Sum of squares of a[0..n) after scaling a so that its largest component
/// has magnitude in [1/2, 2]: `scaled` receives a/scale, and scale is 1 on the
/// common path (unit quaternions and axes always qualify) or else an exact
/// power of two, so the scaling itself rounds nothing.  Working on an operand
/// of unit scale means that neither |a|² nor the products of a with another
/// operand overflow or underflow, whatever the norm of a (1e-300 or 1e300).
/// Returns 0 for a zero vector.  Inputs must be finite.
template <class T>
inline T scaled_norm2(const T* a, int n, T* scaled, T& scale) noexcept {
  const T m = max_abs(a, n);
  scale = T(1);
  if (m >= T(0.5) && m <= T(2)) {
    for (int i = 0; i < n; ++i) scaled[i] = a[i];
  } else if (m == T(0)) {
    for (int i = 0; i < n; ++i) scaled[i] = T(0);
    return T(0);
  } else {
    const int e = std::ilogb(m);  // m in [2^e, 2^(e+1))
    scale = std::ldexp(T(1), e);
    for (int i = 0; i < n; ++i) scaled[i] = std::ldexp(a[i], -e);
  }
  T n2 = T(0);
  for (int i = 0; i < n; ++i) n2 += scaled[i] * scaled[i];
  return n2;
}

/// Unit vector along a[0..n) (into u); false for a zero vector.
template <class T>
inline bool normalize(const T* a, int n, T* u) noexcept {
  T scale;
  const T n2 = scaled_norm2(a, n, u, scale);
  if (n2 == T(0)) return false;
  const T inv = T(1) / std::sqrt(n2);
  for (int i = 0; i < n; ++i) u[i] *= inv;
  return true;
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
template <class T>
inline void canonicalize_quat(T q[4]) noexcept {
  // Selects, not branches: the sign of a random rotation's q is unpredictable.
  const bool flip = q[0] != T(0) ? q[0] < T(0)
                  : q[1] != T(0) ? q[1] < T(0)
                  : q[2] != T(0) ? q[2] < T(0)
                                 : q[3] < T(0);
  for (int i = 0; i < 4; ++i) q[i] = flip ? T(0) - q[i] : q[i];  // 0 − x, not −x: zeros stay +0
  q[0] += T(0);  // −0 → +0
}

}  // namespace rigidkit
