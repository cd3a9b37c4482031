// Position coordinates, the lecture's first section: cylindrical (r, θ, h)
// and spherical (r, θ, φ) in the ISO 80000-2 (physics) convention,
//
//   cylindrical  x = r cos θ,        y = r sin θ,        z = h
//   spherical    x = r sin θ cos φ,  y = r sin θ sin φ,  z = r cos θ
//
// with θ the azimuth of the cylindrical and the polar angle (from +z) of the
// spherical coordinates.  The inverse maps use the lecture's four-quadrant
// atan2 for every angle, never arccos or arcsin (which lose half the digits
// near the poles and the axes), and return canonical coordinates: r ≥ 0,
// azimuth in (−π, π], polar angle in [0, π].  Their singular cases are
// reported per element: at x = y = 0 the azimuth is undefined (0 returned,
// status AZIMUTH_UNDEFINED), at p = 0 every angle is (0 returned, ORIGIN).
//
// Every function takes the angle unit as `Degrees`; the inverse maps also the
// storage type S of their output (see azimuth below).  Scalar code: atan2,
// sin and cos have no lane versions here, and they dominate the cost.
#pragma once

#include <cmath>

#include "numerics.hpp"
#include "status.hpp"

namespace rigidkit {

/// Half a turn in the angle unit: π or 180.
template <class T, bool Degrees>
constexpr T half_turn() noexcept {
  return Degrees ? T(180) : T(3.141592653589793238462643383279502884L);
}

/// atan2(y, x) in degrees, for finite (y, x) ≠ (0, 0): exact on the axes
/// (0, ±90, 180).  The angle is taken in the first octant, a = atan2(lo, hi)
/// ∈ [0°, 45°] with lo = min(|x|, |y|) ≤ hi = max(|x|, |y|) (an exact swap),
/// and then placed by exact reflections: 90 − a above the diagonal, 180 − b
/// for x < 0, −b for y < 0.  Each reflection rounds once, at the scale of its
/// result: exact on the axes by construction, and more accurate than
/// atan2(y, x)·180/π, whose product rounds at the scale of 180° for every
/// angle (1.7 against 2.5 eps of the angle in radians, measured against
/// mpmath).  Signed zeros follow IEEE atan2 (x = −0 reads as x < 0, y = −0 as
/// y < 0).
template <class T>
inline T atan2_deg(T y, T x) noexcept {
  const T ax = std::fabs(x), ay = std::fabs(y);
  const bool steep = ay > ax;
  const T a = std::atan2(steep ? ax : ay, steep ? ay : ax) * T(57.295779513082320876798154814105170L);  // 180/π
  T b = steep ? T(90) - a : a;
  if (std::signbit(x)) b = T(180) - b;
  return std::signbit(y) ? -b : b;
}

template <bool Degrees, class T>
inline T atan2_in(T y, T x) noexcept {
  if constexpr (Degrees) return atan2_deg(y, x);
  else return std::atan2(y, x);
}

template <bool Degrees, class T>
inline void sincos_in(T a, T& s, T& c) noexcept {
  if constexpr (Degrees) {
    sincos_deg(a, s, c);
  } else {
    s = std::sin(a);
    c = std::cos(a);
  }
}

/// The azimuth atan2(y, x) in (−π, π], for (x, y) ≠ (0, 0).  atan2 gives −π
/// (or −180°) on the cut x < 0, y = −0 and for y a tiny negative number; the
/// same direction is returned as +π, so that each direction has one azimuth.
/// The test is made on the value as it will be stored in S: float32 data is
/// computed in double, and a double within half a float32 ulp of −π (y/x
/// down to about −1e-8) rounds to −π in float32.  Zero comes out as +0 (atan2
/// gives −0 for y = −0, x > 0).
template <class S, bool Degrees, class T>
inline T azimuth(T y, T x) noexcept {
  const T a = atan2_in<Degrees>(y, x);
  constexpr T half = half_turn<T, Degrees>();
  return static_cast<S>(a) == -static_cast<S>(half) ? half : a + T(0);
}

/// √(a0² + … + a(n−1)²) for finite a, n ≤ 3, without overflow or underflow in
/// the squares (scaled_norm2 works at unit scale and rescales exactly): the
/// sum of n squares carries a relative error of at most n·u (u = eps/2),
/// which the square root halves before rounding once more, so r is within
/// (n/2 + 1)·u, about an ulp (0.9 eps measured against mpmath).  inf when the
/// norm itself exceeds the largest finite number.
template <class T>
inline T radius(const T* a, int n) noexcept {
  T s[3], scale;
  return std::sqrt(scaled_norm2(a, n, s, scale)) * scale;
}

/// (r, θ, h) of p = (x, y, z): r = √(x² + y²), θ = atan2(y, x), h = z.
/// Invalid for non-finite p, or an r too large for the storage type.
template <class S, bool Degrees, class T>
inline bool cylindrical_from_cartesian(const T p[3], T c[3], T& status) noexcept {
  if (!all_finite(p, 3)) return false;
  const T r = radius(p, 2);
  if (!fits_storage<S>(r)) return false;  // |(x, y)| overflows S
  const bool on_axis = p[0] == T(0) && p[1] == T(0);  // the lecture's singularity x = y = 0
  c[0] = r;
  c[1] = on_axis ? T(0) : azimuth<S, Degrees>(p[1], p[0]);
  c[2] = p[2];
  status = status_code<T>(on_axis ? Status::azimuth_undefined : Status::regular);
  return true;
}

/// (x, y, z) = (r cos θ, r sin θ, h); r must be ≥ 0.  Any finite θ is
/// accepted (θ and θ + 2π give the same point).
template <bool Degrees, class T>
inline bool cartesian_from_cylindrical(const T c[3], T p[3]) noexcept {
  if (!all_finite(c, 3) || !(c[0] >= T(0))) return false;
  const T r = c[0] + T(0);  // −0 → +0
  T s, co;
  sincos_in<Degrees>(c[1], s, co);
  p[0] = r * co;
  p[1] = r * s;
  p[2] = c[2];
  return true;
}

/// (r, θ, φ) of p: r = |p|, polar θ = atan2(ρ, z) ∈ [0, π] with ρ = √(x² + y²),
/// azimuth φ = atan2(y, x) ∈ (−π, π].  θ from atan2 keeps full accuracy at
/// every θ, where arccos(z/r) would lose half the digits near the poles (its
/// derivative is infinite at ±1).  atan2 reads (ρ, z) at p's unit scale, so
/// that neither is rounded to a subnormal (which would cost θ its digits for
/// p of norm 1e-320); ρ is computed at its own scale and then brought to p's
/// by the exact ratio of the two powers of two (≤ 1 for ρ > 0), because at p's scale
/// x and y would underflow when |z| ≫ |x|, |y| (1e300 against 1e-300) and a
/// small θ would lose its digits instead.
/// Invalid for non-finite p, or an r too large for the storage type.
template <class S, bool Degrees, class T>
inline bool spherical_from_cartesian(const T p[3], T out[3], T& status) noexcept {
  if (!all_finite(p, 3)) return false;
  T u[3], scale, v[2], scale_xy;
  const T r = std::sqrt(scaled_norm2(p, 3, u, scale)) * scale;  // p = scale·u, |u|∞ ∈ [1/2, 2]
  if (!fits_storage<S>(r)) return false;  // |p| overflows S
  const T rho_u = std::sqrt(scaled_norm2(p, 2, v, scale_xy)) * (scale_xy / scale);  // ρ/scale
  const bool on_axis = p[0] == T(0) && p[1] == T(0);
  const bool origin = on_axis && p[2] == T(0);
  out[0] = r;
  out[1] = origin ? T(0) : atan2_in<Degrees>(rho_u, u[2]);  // ρ = +0 on the axis: 0 or π
  out[2] = on_axis ? T(0) : azimuth<S, Degrees>(p[1], p[0]);
  status = status_code<T>(origin    ? Status::origin
                          : on_axis ? Status::azimuth_undefined
                                    : Status::regular);
  return true;
}

/// (x, y, z) = (r sin θ cos φ, r sin θ sin φ, r cos θ); r must be ≥ 0.  Any
/// finite θ and φ are accepted.  Each component is a product of r and two
/// sines or cosines, four roundings: within 2 eps of r.
template <bool Degrees, class T>
inline bool cartesian_from_spherical(const T s[3], T p[3]) noexcept {
  if (!all_finite(s, 3) || !(s[0] >= T(0))) return false;
  const T r = s[0] + T(0);  // −0 → +0
  T st, ct, sp, cp;
  sincos_in<Degrees>(s[1], st, ct);
  sincos_in<Degrees>(s[2], sp, cp);
  const T rho = r * st;  // ρ = r sin θ
  p[0] = rho * cp;
  p[1] = rho * sp;
  p[2] = r * ct;
  return true;
}

}  // namespace rigidkit
