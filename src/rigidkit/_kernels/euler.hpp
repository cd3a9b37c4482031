// Euler and roll-pitch-yaw angles: all 24 conventions (12 axis sequences,
// intrinsic or extrinsic), the direct problem R(angles) and q(angles), and the
// inverse problem with its whole solution set.
//
// The sequence reaches a kernel as one small integer code (a gufunc operand,
// so one gufunc serves all 24 conventions): code = 9·a0 + 3·a1 + a2, plus 27
// for an extrinsic sequence, with a0 a1 a2 ∈ {0, 1, 2} the axes as written.
// It is the same for every element of a call, so the branches it selects are
// perfectly predicted; one gufunc per convention would be 24 table rows per
// function for no measurable gain in these scalar (sin/cos/atan2-bound) loops.
//
// Internally every convention is the intrinsic product
//   R = R_i(α) R_j(β) R_k(γ)
// (rotating axes, i first).  An extrinsic sequence "ijk" with angles
// (t0, t1, t2) is the same rotation as the intrinsic "KJI" with (t2, t1, t0)
// (R_k(t2) R_j(t1) R_i(t0) read both ways), which is how it is decoded.
//
// The inverse problem is one method for all sequences: Bernardes & Viollet,
// "Quaternion to Euler angles conversion: A direct, general and
// computationally efficient method", PLoS ONE 17(11) e0276302, 2022, applied
// to the quaternion of Shepperd's method (quat_from_matrix), with atan2 for
// every angle.  Derived here for the intrinsic product (the paper writes the
// extrinsic one): for a proper sequence (i, j, i), with m the third axis and
// ε = ±1 the parity of (i, j, m) (e_i × e_j = ε e_m),
//   w = cos(β/2) cos((α+γ)/2),  q_i = cos(β/2) sin((α+γ)/2),
//   q_j = sin(β/2) cos((α−γ)/2),  ε q_m = sin(β/2) sin((α−γ)/2),
// so with (a, b, c, d) = (w, q_i, q_j, ε q_m):  β = 2 atan2(|(c, d)|, |(a, b)|),
// α = arg((a + ib)(c + id)), γ = arg((a + ib)(c − id)).  A Tait–Bryan
// sequence (i, j, k) becomes the proper (i, j, i) by q' = q ⊗ q_j(π/2), which
// turns R_k(γ) into R_i(−εγ) and β into β + π/2:
//   (a, b, c, d) = (w − q_j, q_i − ε q_k, w + q_j, q_i + ε q_k)  (times √2).
#pragma once

#include <cmath>
#include <limits>

#include "coords.hpp"
#include "matrix.hpp"
#include "numerics.hpp"
#include "quat.hpp"
#include "status.hpp"

namespace rigidkit {

/// A decoded sequence, as the equivalent intrinsic product R_i(α) R_j(β) R_k(γ).
struct EulerSeq {
  int i, j, k;
  bool proper;     // i == k
  bool extrinsic;  // the caller's angles are (γ, β, α)
  int parity;      // ε: e_i × e_j = ε e_m, m the axis other than i and j
};

/// Decode a sequence code (see the top of this file); false for anything else.
template <class T>
inline bool decode_euler_seq(T code, EulerSeq& s) noexcept {
  if (!(code >= T(0) && code < T(54)) || code != std::floor(code)) return false;
  int c = static_cast<int>(code);
  s.extrinsic = c >= 27;
  c %= 27;
  const int a0 = c / 9, a1 = (c / 3) % 3, a2 = c % 3;
  if (a0 == a1 || a1 == a2) return false;
  s.i = s.extrinsic ? a2 : a0;
  s.j = a1;
  s.k = s.extrinsic ? a0 : a2;
  s.proper = s.i == s.k;
  s.parity = (s.j - s.i + 3) % 3 == 1 ? 1 : -1;  // (i, j, m) cyclic (x→y→z) or not
  return true;
}

/// R_axis(θ) from (sin θ, cos θ) into M, for a run-time axis.
template <class T>
inline void elementary_rt(int axis, T s, T c, T M[9]) noexcept {
  switch (axis) {
    case 0: elementary<0>(s, c, M); break;
    case 1: elementary<1>(s, c, M); break;
    default: elementary<2>(s, c, M); break;
  }
}

/// The caller's angles (t0, t1, t2) as (α, β, γ) of the intrinsic product.
template <class T>
inline void intrinsic_angles(const T t[3], const EulerSeq& s, T& a, T& b, T& g) noexcept {
  a = s.extrinsic ? t[2] : t[0];
  b = t[1];
  g = s.extrinsic ? t[0] : t[2];
}

/// R = R_i(α) R_j(β) R_k(γ), the product of the three elementary matrices
/// (two 3×3 products).  In degrees the sines and cosines of multiples of 90
/// are exact (sincos_deg), so the matrix is too: every product and sum is of
/// 0 and ±1 or of one non-trivial factor.
template <bool Degrees, class T>
inline bool matrix_from_euler(const T t[3], T code, T R[9]) noexcept {
  EulerSeq s;
  if (!all_finite(t, 3) || !decode_euler_seq(code, s)) return false;
  T a, b, g;
  intrinsic_angles(t, s, a, b, g);
  T sa, ca, sb, cb, sg, cg;
  sincos_in<Degrees>(a, sa, ca);
  sincos_in<Degrees>(b, sb, cb);
  sincos_in<Degrees>(g, sg, cg);
  T A[9], B[9], AB[9];
  elementary_rt(s.i, sa, ca, A);
  elementary_rt(s.j, sb, cb, B);
  mat_mul(A, B, AB);
  elementary_rt(s.k, sg, cg, A);
  mat_mul(AB, A, R);
  return true;
}

/// q = q_i(α) ⊗ q_j(β) ⊗ q_k(γ) with q_n(θ) = (cos θ/2, sin θ/2 e_n), canonical
/// (w ≥ 0).  θ/2 is exact, in radians and in degrees.
template <bool Degrees, class T>
inline bool quat_from_euler(const T t[3], T code, T q[4]) noexcept {
  EulerSeq s;
  if (!all_finite(t, 3) || !decode_euler_seq(code, s)) return false;
  T a, b, g;
  intrinsic_angles(t, s, a, b, g);
  T qa[4] = {0, 0, 0, 0}, qb[4] = {0, 0, 0, 0}, qg[4] = {0, 0, 0, 0}, p[4];
  sincos_in<Degrees>(T(0.5) * a, qa[1 + s.i], qa[0]);
  sincos_in<Degrees>(T(0.5) * b, qb[1 + s.j], qb[0]);
  sincos_in<Degrees>(T(0.5) * g, qg[1 + s.k], qg[0]);
  hamilton(qa, qb, p);
  hamilton(p, qg, q);
  canonicalize_quat(q);
  return true;
}


/// The lock threshold, in eps of the storage type S: a lock is declared when
/// sin(d/2) ≤ eps, d the distance of the middle angle from the lock, i.e.
/// when the middle angle is within about 2 eps of it.  There the first/third
/// split is not determined to working precision (the direction of the small
/// pair, rounding noise of about eps, is off by about eps/sin(d/2) ≥ 1 rad),
/// and setting the third angle to 0 moves R by at most about
/// 4 sin(d/2) |sin(γ/2)|: measured, the round trip matrix → angles → matrix is
/// as accurate at the lock as off it (a threshold of 2 or 4 eps is not).
inline constexpr double kLockEps = 1.0;

/// An angle in (−π, π] (or (−180, 180]) as it will be stored in S: atan2
/// gives −π for y = −0, x < 0, and a double within half an S ulp of −π rounds
/// to −π in float32; both are returned as +π.  −0 becomes +0.
template <class S, bool Degrees, class T>
inline T canonical_angle(T x) noexcept {
  constexpr T half = half_turn<T, Degrees>();
  return static_cast<S>(x) <= -static_cast<S>(half) ? half : x + T(0);
}

/// x + π wrapped into (−π, π], accurate to the rounding of the result: π is
/// taken in two parts (fl(π) + 1.22e-16), and x ∓ fl(π) is exact for
/// |x| ≥ π/2 (Sterbenz).
template <class T>
inline T add_half_turn(T x) noexcept {
  constexpr T hi = T(3.141592653589793116), lo = T(1.2246467991473532e-16);
  return x > T(0) ? (x - hi) - lo : (x + hi) + lo;
}

/// Every Euler-angle answer of a unit quaternion (either sign):
/// ang[0..2] the canonical solution (the first branch), ang[3..5] the second
/// branch (radians only: NaN-free but unused in degrees), in the caller's
/// angle order; locked tells whether the middle angle is at a lock, where
/// both rows are representatives of the one-parameter family (first row:
/// third angle 0; second row: first angle 0).
template <class S, bool Degrees, class T>
inline void euler_of_unit_quat(const T q[4], const EulerSeq& s, T ang[6], bool& locked) noexcept {
  const T w = q[0], qi = q[1 + s.i], qj = q[1 + s.j];
  const T eps = T(s.parity);
  const T qk = q[1 + (s.proper ? 3 - s.i - s.j : s.k)];  // the third axis, m for proper sequences
  T a, b, c, d, beta, n;
  if (s.proper) {
    a = w; b = qi; c = qj; d = eps * qk;
    n = T(1);
  } else {
    a = w - qj; b = qi - eps * qk; c = w + qj; d = qi + eps * qk;
    n = T(1.4142135623730950488016887242096981L);  // |(a, b, c, d)| = √2 |q|
  }
  const T hab = std::hypot(a, b), hcd = std::hypot(c, d);  // √2·(cos, sin)(β'/2) for TB, β' = β + π/2
  if (s.proper) {
    beta = T(2) * atan2_in<Degrees>(hcd, hab);  // β ∈ [0, π]; doubling is exact
  } else {
    // sin β = (c² + d² − a² − b²)/2 = 2(w q_j + ε q_i q_k) without the
    // cancellation, cos β = sin β' = |(a, b)| |(c, d)|: β ∈ [−π/2, π/2] to
    // full relative accuracy near 0 and to an eps near ±π/2.
    beta = atan2_in<Degrees>(T(2) * (w * qj + eps * (qi * qk)), hab * hcd);
  }
  const T lock = T(kLockEps) * T(std::numeric_limits<S>::epsilon()) * n;
  const bool lock0 = hcd <= lock, lock_pi = hab <= lock;  // β' ≈ 0 or β' ≈ π
  locked = lock0 || lock_pi;
  T alpha, gp;  // α and γ' (γ' = γ for proper sequences, −εγ for Tait–Bryan)
  T sigma = T(1);  // at a lock only α + σγ is determined
  if (locked) {
    // The determined combination goes to α (γ' = 0): at β' ≈ 0, α + γ' =
    // arg((a + ib)²); at β' ≈ π, α − γ' = arg((c + id)²).  Each is read off the
    // pair of unit size, so it is accurate; the other pair is rounding noise.
    alpha = lock0 ? atan2_in<Degrees>(T(2) * a * b, (a - b) * (a + b))
                  : atan2_in<Degrees>(T(2) * c * d, (c - d) * (c + d));
    gp = T(0);
    const T sgp = lock0 ? T(1) : T(-1);  // α + sgp·γ' is determined
    sigma = s.proper ? sgp : -eps * sgp;
  } else {
    // θ± = arg(a + ib) ± arg(c + id), each as one atan2 of a complex product:
    // already in (−π, π], no wrap to round.  Near (not at) a lock the small
    // pair's direction is noisy, but R depends on it only through the small
    // pair itself, so the rebuilt R stays within rounding.
    alpha = atan2_in<Degrees>(a * d + b * c, a * c - b * d);
    gp = atan2_in<Degrees>(b * c - a * d, a * c + b * d);
  }
  T gamma = s.proper ? gp : -eps * gp;
  if (locked) {
    // The caller's (u1, u3): u1 + σ u3 = cu is determined.  Row 0: (cu, β, 0),
    // row 1: (0, β, σ cu).
    const T cu = s.extrinsic ? sigma * alpha : alpha;
    ang[0] = canonical_angle<S, Degrees>(cu);
    ang[1] = beta + T(0);
    ang[2] = T(0);
    ang[3] = T(0);
    ang[4] = beta + T(0);
    ang[5] = canonical_angle<S, Degrees>(sigma * cu);
    return;
  }
  alpha = canonical_angle<S, Degrees>(alpha);
  gamma = canonical_angle<S, Degrees>(gamma);
  const T u1 = s.extrinsic ? gamma : alpha, u3 = s.extrinsic ? alpha : gamma;
  ang[0] = u1;
  ang[1] = beta + T(0);
  ang[2] = u3;
  if constexpr (!Degrees) {
    // The second branch: (α + π, π − β, γ + π) for Tait–Bryan, (α + π, −β,
    // γ + π) for proper sequences, wrapped into (−π, π].
    ang[3] = canonical_angle<S, false>(add_half_turn(u1));
    ang[5] = canonical_angle<S, false>(add_half_turn(u3));
    if (s.proper) {
      ang[4] = T(0) - beta;
    } else {
      const T m = add_half_turn(beta);  // β − π or β + π; π − β = −(β − π)
      ang[4] = canonical_angle<S, false>(T(0) - m);
    }
  } else {
    ang[3] = ang[4] = ang[5] = T(0);
  }
}

/// Canonical Euler angles of a quaternion (any finite non-zero norm, either sign).
template <class S, bool Degrees, class T>
inline bool euler_from_quat(const T q_in[4], T code, T out[3]) noexcept {
  EulerSeq s;
  T q[4];
  if (!decode_euler_seq(code, s) || !quat_normalize(q_in, q)) return false;
  T ang[6];
  bool locked;
  euler_of_unit_quat<S, Degrees>(q, s, ang, locked);
  for (int n = 0; n < 3; ++n) out[n] = ang[n];
  return true;
}

/// Canonical Euler angles of a rotation matrix (is_rotation with tol).
template <class S, bool Degrees, class T>
inline bool euler_from_matrix(const T R[9], T code, T tol, T out[3]) noexcept {
  EulerSeq s;
  T q[4];
  if (!decode_euler_seq(code, s) || !quat_from_matrix(R, tol, q)) return false;
  T ang[6];
  bool locked;
  euler_of_unit_quat<S, Degrees>(q, s, ang, locked);
  for (int n = 0; n < 3; ++n) out[n] = ang[n];
  return true;
}

/// Both branches (radians) and the status (REGULAR or GIMBAL_LOCK).
template <class S, class T>
inline bool euler_solutions(const T R[9], T code, T tol, T ang[6], T& status) noexcept {
  EulerSeq s;
  T q[4];
  if (!decode_euler_seq(code, s) || !quat_from_matrix(R, tol, q)) return false;
  bool locked;
  euler_of_unit_quat<S, false>(q, s, ang, locked);
  status = status_code<T>(locked ? Status::gimbal_lock : Status::regular);
  return true;
}

}  // namespace rigidkit
