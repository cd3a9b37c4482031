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
// The inverse problem is one method for all sequences, read off the matrix
// entries (the inverse problem section below; a quaternion goes through its matrix): the matrix
// form of Shuster & Markley, "General formula for extracting the Euler
// angles", J. Guidance, Control, and Dynamics 29(1), 215–221, 2006, with
// atan2 for every angle, and near gimbal lock the determined combination of
// the first and third angles from the 2×2 block sums that correspond to the
// half-angle pairs of Bernardes & Viollet, "Quaternion to Euler angles
// conversion: A direct, general and computationally efficient method", PLoS
// ONE 17(11) e0276302, 2022.  Reading the entries directly, not a quaternion
// of R, keeps the round trip matrix → angles → matrix within 3 eps
// (benchmarks/README.md, "Kernel design measurements").
#pragma once

#include <cmath>
#include <limits>

#include "coords.hpp"
#include "matrix.hpp"
#include "numerics.hpp"
#include "quat.hpp"
#include "status.hpp"
#include "trig.hpp"

namespace rigidkit {

/// A decoded sequence, as the equivalent intrinsic product R_i(α) R_j(β) R_k(γ).
struct EulerSeq {
  int i, j, k;
  bool proper;     // i == k
  bool extrinsic;  // the caller's angles are (γ, β, α)
  int parity;      // ε: e_i × e_j = ε e_m, m the axis other than i and j
};

/// The code of the sequence with axes a0 a1 a2 as written (0, 1, 2 for x,
/// y, z; upper-case letters intrinsic): the one rule, exported with the
/// sequence names as EULER_SEQUENCE_CODES (module.cpp) for the Python side.
constexpr int euler_seq_code(int a0, int a1, int a2, bool extrinsic) noexcept {
  return 9 * a0 + 3 * a1 + a2 + (extrinsic ? 27 : 0);
}

/// Decode an integer code (the inverse of euler_seq_code); false for anything else.
constexpr bool decode_euler_code(int c, EulerSeq& s) noexcept {
  if (c < 0 || c >= 54) return false;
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

/// Decode a sequence code as a kernel operand; false for anything else.
template <class T>
RK_INLINE bool decode_euler_seq(T code, EulerSeq& s) noexcept {
  if (!(code >= T(0) && code < T(54)) || code != std::floor(code)) return false;
  return decode_euler_code(static_cast<int>(code), s);
}

/// σ of the gimbal-lock family: at a lock only θ = α + σγ is determined
/// (the caller's first and third angles u1 + σ u3, for an extrinsic sequence
/// too, σ² being 1).  `upper` is the lock with β ≥ 0 (Tait–Bryan, β = π/2)
/// or cos β ≥ 0 (proper, β = 0); the other is β = −π/2 or β = π.  Exported
/// per sequence as EULER_LOCK_SIGMA (module.cpp).
constexpr int lock_sigma(const EulerSeq& s, bool upper) noexcept {
  const int base = s.proper ? 1 : s.parity;
  return upper ? base : -base;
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
/// sin d ≤ eps, d the distance of the middle angle from the lock (sin d is
/// the size h of the first and third angles' own pairs of entries, see
/// euler_entries), i.e. when the middle angle is within about an eps of it.
/// There the first/third split is not determined to working precision (those
/// pairs are all rounding), and the representative (third angle 0, the
/// middle angle fitted to that member) leaves a residual of at most about
/// d |sin γ| ≤ eps.  A larger threshold costs accuracy where the middle
/// angle must be clamped into its range; 1 eps leaves the locks as accurate
/// as the regular cases (the measurement: benchmarks/README.md, "Kernel
/// design measurements").
inline constexpr double kLockEps = 1.0;

/// Where the third angle is taken from the block sum instead of its own pair
/// (|sin β| or |cos β| above it, see the inverse problem below): the best
/// switch measured (benchmarks/README.md); exported as EULER_NEAR_LOCK.
inline constexpr double kNearLock = 0.5;

/// x rounded to the storage type S and back (lane by lane for a Vec).
template <class S>
RK_INLINE double to_storage(double x) noexcept {
  return static_cast<S>(x);
}
template <class S>
RK_INLINE Vec to_storage(Vec x) noexcept {
  if constexpr (sizeof(S) == sizeof(double)) {
    return x;
  } else {
    typedef float F4 __attribute__((vector_size(kLanes * sizeof(float))));  // kLanes floats
    return __builtin_convertvector(__builtin_convertvector(x, F4), Vec);
  }
}

/// An angle in (−π, π] (or (−180, 180]) as it will be stored in S: atan2
/// gives −π for y = −0, x < 0, and a double within half an S ulp of −π rounds
/// to −π in float32; both are returned as +π.  −0 becomes +0.
template <class S, bool Degrees, class T>
RK_INLINE T canonical_angle(T x) noexcept {
  constexpr double half = half_turn<double, Degrees>();
  return select(to_storage<S>(x) <= -double(static_cast<S>(half)), splat<T>(half), x + 0.0);
}

/// x + π wrapped into (−π, π], accurate to the rounding of the result: π is
/// taken in two parts (fl(π) + 1.22e-16), and x ∓ fl(π) is exact for
/// |x| ≥ π/2 (Sterbenz).  In degrees x ∓ 180, exact for |x| ≥ 90.
template <bool Degrees = false, class T>
inline T add_half_turn(T x) noexcept {
  constexpr T hi = Degrees ? T(180) : T(3.141592653589793116), lo = Degrees ? T(0) : T(1.2246467991473532e-16);
  return x > T(0) ? (x - hi) - lo : (x + hi) + lo;
}

/// (t + tl) − a wrapped into [−π, π] (degrees: [−180, 180]) for
/// |t + tl − a| ≤ 2π (2π plus a float32 ulp for angles stored in float32),
/// |tl| ≤ ulp(t)/2, rounded once: the difference is taken exactly as s + err
/// (Knuth's TwoSum), s ∓ 2π is exact (Sterbenz: π < |s| ≤ 2π + tiny), and 2π
/// is taken in two parts.  Pass the result through canonical_angle (−π → π).
template <bool Degrees, class T>
RK_INLINE T wrapped_difference(T t, T a, T tl = T{}) noexcept {
  const T s = t - a;
  const T bb = s - t;
  const T err = ((t - (s - bb)) + ((0.0 - a) - bb)) + tl;
  constexpr double half = half_turn<double, Degrees>();
  constexpr double hi = Degrees ? 360.0 : 6.283185307179586232;  // fl(2π)
  constexpr double lo = Degrees ? 0.0 : 2.4492935982947064e-16;  // 2π − fl(2π)
  const T r = select(s > half, (s - hi) + (err - lo), select(s <= -half, (s + hi) + (err + lo), s + err));
  return select(r > half, splat<T>(half), r);  // (π, π + ulp]: −π to rounding, returned as π
}

// -- the inverse problem ------------------------------------------------------
//
// Every Euler-angle answer of a rotation matrix is read off its entries: the
// matrix form of the inverse problem (Shuster & Markley 2006, atan2 for every
// angle; the half-angle pairs of Bernardes & Viollet 2022 become the 2×2
// block sums below).
//
// In the frame (e_i, e_j, ε e_m), right-handed, the product is
// R_x(α) R_y(β) R_x(γ) (proper) or R_x(α) R_y(β) R_z(εγ) (Tait–Bryan), an
// entry R_ab picking up a factor ε for each index equal to m.  Then, writing
// g = γ (proper) or εγ (Tait–Bryan):
//   proper:  cos β = R_ii,  sin β (sin g, cos g) = (R_ij, ε R_im),
//            sin β (sin α, −cos α) = (R_ji, ε R_mi),
//            (1 ± cos β) (sin, cos)(α ± g) = (ε (R_mj ∓ R_jm), R_jj ± R_mm);
//   T–B:     sin β = ε R_im,  cos β (sin g, cos g) = (−R_ij, R_ii),
//            cos β (sin α, cos α) = (−ε R_jm, R_mm),
//            (1 + sin β) (sin, cos)(α + g) = (R_ji + ε R_mj, R_jj − ε R_mi),
//            (1 − sin β) (sin, cos)(g − α) = (R_ji − ε R_mj, R_jj + ε R_mi).
// The middle angle is one atan2 of (sin β, cos β) with the one of size
// sin β (proper) or cos β (Tait–Bryan) the norm h of two entries: accurate
// to about an eps everywhere, the lock included.  The first and third angles
// come each from its own pair of size h (α from a column, γ from a row):
// away from the lock each is then a single rounding of the matrix entries
// it is read from, which for a matrix rounded entry by entry (the small
// entries small in absolute error) gives angles within about an ulp.  Near
// the lock (|sin β| > kNearLock for Tait–Bryan, |cos β| > kNearLock for
// proper; there ρ = 1 ± sin β or 1 ± cos β, the size of the block sum, is
// ≥ 3/2) the pairs of size h are as noisy as any error in the entries divided
// by h, but R depends on their noise only through the combination
// θ = α + σγ, which the block sum of size ρ gives to an eps: the third angle
// is taken as σ(θ − α) from the first one as it is stored (float32
// included), so that whatever the split, α + σγ is θ to one rounding
// (absorb, don't zero), and the rounding of α itself is absorbed into γ.
// (Away from the lock the direct γ is better: absorbing there moves R by the
// first angle's error times |e_i − σ e_k''| > 1.)
//
// Three paths, each a function below: the regular one (euler_regular: the
// canonical solution, the same source for a double and for the lanes of
// EulerFromMatrix in gu_euler.cpp, so a batch gives the bits of single
// calls), the lock (euler_at_lock: h ≤ kLockEps eps of S, both rows members
// of the one-parameter family) and the second branch (euler_second_branch).
// The lock and the second branch use libm.

/// What the inverse problem reads off R (the pairs above), for a double or a Vec.
template <class V>
struct EulerEntries {
  V h;                   // the size of the pairs of α and g: sin β (proper), cos β (Tait–Bryan)
  V sin_beta, cos_beta;  // (sin β, cos β) unnormalised: one of them is h
  V alpha_y, alpha_x;    // h (sin α, cos α)
  V third_y, third_x;    // h (sin g, cos g)
  V third_sign;          // γ = third_sign · g: 1 (proper) or ε (Tait–Bryan)
  V sum_y, sum_x;        // the block sum ρ (sin θ, cos θ) of θ = α + σγ
  V sigma;               // σ at this element's lock (lock_sigma)
  V lock_nearness;       // |cos β| (proper) or |sin β| (Tait–Bryan): near the lock above kNearLock
};

template <class V>
RK_INLINE EulerEntries<V> euler_entries(const V R[9], const EulerSeq& s) noexcept {
  const int i = s.i, j = s.j, m = 3 - s.i - s.j;
  const double e = double(s.parity);
  const V Rii = R[4 * i], Rij = R[3 * i + j], Rim = R[3 * i + m];
  const V Rji = R[3 * j + i], Rjj = R[4 * j], Rjm = R[3 * j + m];
  const V Rmi = R[3 * m + i], Rmj = R[3 * m + j], Rmm = R[4 * m];
  EulerEntries<V> p;
  if (s.proper) {
    p.h = vsqrt(Rij * Rij + Rim * Rim);
    p.sin_beta = p.h;
    p.cos_beta = Rii;
    p.alpha_y = Rji; p.alpha_x = 0.0 - e * Rmi;
    p.third_y = Rij; p.third_x = e * Rim;
    p.third_sign = splat<V>(1.0);
    const Mask<V> upper = Rii >= 0.0;  // β ≤ π/2: α + γ; else α − γ
    p.sum_y = select(upper, e * (Rmj - Rjm), e * (Rmj + Rjm));
    p.sum_x = select(upper, Rjj + Rmm, Rjj - Rmm);
    p.sigma = select(upper, splat<V>(lock_sigma(s, true)), splat<V>(lock_sigma(s, false)));
    p.lock_nearness = vabs(Rii);
  } else {
    p.h = vsqrt(Rii * Rii + Rij * Rij);
    p.sin_beta = e * Rim;
    p.cos_beta = p.h;
    p.alpha_y = 0.0 - e * Rjm; p.alpha_x = Rmm;
    p.third_y = 0.0 - Rij; p.third_x = Rii;
    p.third_sign = splat<V>(e);
    const Mask<V> upper = p.sin_beta >= 0.0;  // β ≥ 0: α + εγ; else α − εγ
    p.sum_y = select(upper, Rji + e * Rmj, e * Rmj - Rji);
    p.sum_x = select(upper, Rjj - e * Rmi, Rjj + e * Rmi);
    p.sigma = select(upper, splat<V>(lock_sigma(s, true)), splat<V>(lock_sigma(s, false)));
    p.lock_nearness = vabs(p.sin_beta);
  }
  return p;
}

/// The lock test: h ≤ kLockEps eps of S.
template <class S, class V>
RK_INLINE Mask<V> euler_locked(const EulerEntries<V>& p) noexcept {
  return p.h <= eps_of<S>(kLockEps);
}

/// atan2 of the inverse problem: vatan2 (within 0.58 ulp, the same bits
/// for a double and a Vec) in radians, atan2_deg in degrees (double only).
template <bool Degrees, class V>
RK_INLINE V euler_atan2(V y, V x) noexcept {
  if constexpr (Degrees) return atan2_deg(y, x);
  else return vatan2(y, x);
}

/// The canonical solution away from the lock, as the intrinsic (α, β, γ).
template <class V>
struct EulerRegular {
  V alpha_t;      // α before its rounding to S
  V alpha;        // α as stored in S
  V beta, gamma;  // as stored in S
  Mask<V> near;   // near the lock (kNearLock): γ absorbed α's rounding
};

/// The regular path: one atan2 for γ, of its own pair, or of the block sum
/// near the lock.
template <class S, bool Degrees, class V>
RK_INLINE EulerRegular<V> euler_regular(const EulerEntries<V>& p) noexcept {
  EulerRegular<V> r;
  r.beta = euler_atan2<Degrees>(p.sin_beta, p.cos_beta) + 0.0;
  r.near = p.lock_nearness > kNearLock;
  // α as it will be stored (S), so that near the lock γ absorbs its rounding.
  r.alpha_t = canonical_angle<S, Degrees>(euler_atan2<Degrees>(p.alpha_y, p.alpha_x));
  r.alpha = to_storage<S>(r.alpha_t);
  const V a = euler_atan2<Degrees>(select(r.near, p.sum_y, p.third_y), select(r.near, p.sum_x, p.third_x));
  const V g = select(r.near, p.sigma * wrapped_difference<Degrees>(a, r.alpha), p.third_sign * a);
  r.gamma = to_storage<S>(canonical_angle<S, Degrees>(g));
  return r;
}

/// The regular solution in the caller's order (an extrinsic sequence's
/// angles are (γ, β, α)).
template <class V>
RK_INLINE void euler_caller_order(const EulerRegular<V>& r, const EulerSeq& s, V out[3]) noexcept {
  out[0] = s.extrinsic ? r.gamma : r.alpha;
  out[1] = r.beta;
  out[2] = s.extrinsic ? r.alpha : r.gamma;
}

/// At the lock only θ = α + σγ is determined.  ang[0..2]: the member with
/// the caller's third angle 0, ang[3..5]: with the first angle 0 (intrinsic
/// γ = 0 is the caller's third for an intrinsic sequence, the first for an
/// extrinsic one), each with the β that best fits R for that member: from
/// row i for γ = 0 (R_i(α) R_j(β) has row i of R_j(β)), from column i for
/// α = 0, kept in range.
template <class S, bool Degrees, class T>
RK_INLINE void euler_at_lock(const T R[9], const EulerSeq& s, const EulerEntries<T>& p, T ang[6]) noexcept {
  const int i = s.i, m = 3 - s.i - s.j;
  const T e = T(s.parity);
  T row_y, row_x, col_y, col_x;
  if (s.proper) {
    row_y = std::fmax(e * R[3 * i + m], T(0)); row_x = R[4 * i];
    col_y = std::fmax(T(0) - e * R[3 * m + i], T(0)); col_x = R[4 * i];
  } else {
    row_y = p.sin_beta; row_x = std::fmax(R[4 * i], T(0));  // (row i, column m)
    col_y = p.sin_beta; col_x = std::fmax(R[4 * m], T(0));
  }
  const T th = atan2_in<Degrees>(p.sum_y, p.sum_x);
  const T cu = s.extrinsic ? p.sigma * th : th;
  const T beta_row = atan2_in<Degrees>(row_y, row_x), beta_col = atan2_in<Degrees>(col_y, col_x);
  ang[0] = canonical_angle<S, Degrees>(cu);
  ang[1] = canonical_angle<S, Degrees>(s.extrinsic ? beta_col : beta_row);
  ang[2] = T(0);
  ang[3] = T(0);
  ang[4] = canonical_angle<S, Degrees>(s.extrinsic ? beta_row : beta_col);
  ang[5] = canonical_angle<S, Degrees>(p.sigma * cu);
}

/// The second branch (α + π, −β, γ + π) (proper) or (α + π, π − β, γ + π),
/// wrapped into (−π, π], in the caller's order.  Near the lock γ + π absorbs
/// the rounding of α + π: α2 + σγ2 = α + σγ exactly (mod 2π) before γ2 is
/// rounded.  Away from the lock each angle is read off its pair negated, a
/// single rounding as in the first branch.
template <class S, bool Degrees, class T>
RK_INLINE void euler_second_branch(const EulerEntries<T>& p, const EulerRegular<T>& r, const EulerSeq& s,
                                   T out[3]) noexcept {
  T alpha2, gamma2;
  if (r.near) {
    alpha2 = static_cast<S>(canonical_angle<S, Degrees>(add_half_turn<Degrees>(r.alpha_t)));  // one rounding to S
    T ch, cl;
    two_sum(r.alpha, p.sigma * r.gamma, ch, cl);  // α + σγ = ch + cl exactly
    gamma2 = p.sigma * wrapped_difference<Degrees>(ch, alpha2, cl);
  } else {
    alpha2 = canonical_angle<S, Degrees>(atan2_in<Degrees>(T(0) - p.alpha_y, T(0) - p.alpha_x));
    gamma2 = p.third_sign * atan2_in<Degrees>(T(0) - p.third_y, T(0) - p.third_x);
  }
  out[s.extrinsic ? 2 : 0] = alpha2;
  out[s.extrinsic ? 0 : 2] = canonical_angle<S, Degrees>(gamma2);
  out[1] = s.proper ? T(0) - r.beta
                    : canonical_angle<S, Degrees>(atan2_in<Degrees>(p.sin_beta, T(0) - p.cos_beta));
}

/// The canonical Euler angles of R in the caller's order (at a lock, the
/// member with the third angle 0); true at a lock.
template <class S, bool Degrees, class T>
RK_INLINE bool euler_canonical(const T R[9], const EulerSeq& s, T out[3]) noexcept {
  const EulerEntries<T> p = euler_entries(R, s);
  if (euler_locked<S>(p)) {
    T ang[6];
    euler_at_lock<S, Degrees>(R, s, p, ang);
    for (int n = 0; n < 3; ++n) out[n] = ang[n];
    return true;
  }
  euler_caller_order(euler_regular<S, Degrees>(p), s, out);
  return false;
}

/// Both branches of R, ang[0..2] and ang[3..5] in the caller's order (at a
/// lock, the two members of euler_at_lock); true at a lock.
template <class S, bool Degrees, class T>
RK_INLINE bool euler_both(const T R[9], const EulerSeq& s, T ang[6]) noexcept {
  const EulerEntries<T> p = euler_entries(R, s);
  if (euler_locked<S>(p)) {
    euler_at_lock<S, Degrees>(R, s, p, ang);
    return true;
  }
  const EulerRegular<T> r = euler_regular<S, Degrees>(p);
  euler_caller_order(r, s, ang);
  euler_second_branch<S, Degrees>(p, r, s, ang + 3);
  return false;
}

namespace euler_detail {

// Double-double sums of numerics.hpp's error-free transformations (two_sum,
// two_prod; FMA-free, the build contracts nothing), for operands of unit
// scale; V is double or Vec (each lane alone: the same bits either way).
template <class V>
struct DD {
  V hi, lo;
};
template <class V>
RK_INLINE DD<V> exact_sum(V a, V b) noexcept {
  DD<V> r;
  two_sum(a, b, r.hi, r.lo);
  return r;
}
template <class V>
RK_INLINE DD<V> exact_prod(V a, V b) noexcept {
  DD<V> r;
  two_prod(a, b, r.hi, r.lo);
  return r;
}
template <class V>
RK_INLINE DD<V> dd_add(DD<V> a, DD<V> b) noexcept {
  const DD<V> s = exact_sum(a.hi, b.hi);
  const V lo = s.lo + (a.lo + b.lo), hi = s.hi + lo;
  return {hi, lo - (hi - s.hi)};
}
template <class V>
RK_INLINE DD<V> dd_sub(DD<V> a, DD<V> b) noexcept { return dd_add(a, DD<V>{-b.hi, -b.lo}); }  // −x, as before the lanes: the same zeros
}  // namespace euler_detail

/// R(q/|q|) for a finite non-zero q, each entry within about half an ulp of
/// the exact one: the homogeneous form (R_00 = (w² + x² − y² − z²)/|q|²,
/// R_01 = 2(xy − wz)/|q|², ...; orthogonal for any q) in double-double, on q
/// at unit scale (scaled_norm2: an exact power-of-two scaling, so still
/// exactly along q).  The division by |q|² = n is a product with r = fl(1/n)
/// and its correction: 1/n = r (1 + e + e² + ...), e = 1 − n r ≈ eps exactly
/// (TwoProd), to within e² ≈ 2⁻¹⁰⁴.  It gives the inverse problem a matrix as
/// good as a correctly rounded rotation; matrix_from_quat, single double, is
/// within about 3 eps and not orthogonal to better than that.  False for
/// non-finite or zero q (lanes: whatever such a lane's entries hold is
/// replaced by the caller's invalid rule).
template <class V>
RK_INLINE Mask<V> matrix_from_quat_exact(const V q_in[4], V R[9]) noexcept {
  using namespace euler_detail;
  Mask<V> ok = all_finite(q_in, 4);
  if constexpr (std::is_same_v<V, double>) {
    if (!ok) return false;
  }
  V q[4], scale;
  const Mask<V> nonzero = scaled_norm2(q_in, 4, q, scale) > 0.0;
  ok = mand(ok, nonzero);
  if constexpr (std::is_same_v<V, double>) {
    if (!ok) return false;
  } else {
    q[0] = select(ok, q[0], splat<V>(1.0));  // an invalid lane computes the identity, quietly
    for (int k = 1; k < 4; ++k) q[k] = select(ok, q[k], splat<V>(0.0));
  }
  const V w = q[0], x = q[1], y = q[2], z = q[3];
  const DD<V> ww = exact_prod(w, w), xx = exact_prod(x, x), yy = exact_prod(y, y), zz = exact_prod(z, z);
  const DD<V> wpx = dd_add(ww, xx), wmx = dd_sub(ww, xx), ypz = dd_add(yy, zz), ymz = dd_sub(yy, zz);
  const DD<V> n = dd_add(wpx, ypz);
  const V r = 1.0 / n.hi;
  const DD<V> nr = exact_prod(n.hi, r);
  const V e = ((1.0 - nr.hi) - nr.lo) - n.lo * r;  // 1 − n r (1 − nr.hi exact: Sterbenz)
  // f N / n rounded once, for N a double-double and f ∈ {1, 2}.
  const auto entry = [r, e](DD<V> num, double f) {
    const DD<V> p = exact_prod(num.hi, r);
    return f * p.hi + f * (p.lo + (num.lo * r + p.hi * e));
  };
  const DD<V> wx = exact_prod(w, x), wy = exact_prod(w, y), wz = exact_prod(w, z);
  const DD<V> xy = exact_prod(x, y), xz = exact_prod(x, z), yz = exact_prod(y, z);
  R[0] = entry(dd_sub(wpx, ypz), 1.0);
  R[4] = entry(dd_add(wmx, ymz), 1.0);
  R[8] = entry(dd_sub(wmx, ymz), 1.0);
  R[1] = entry(dd_sub(xy, wz), 2.0);
  R[3] = entry(dd_add(xy, wz), 2.0);
  R[2] = entry(dd_add(xz, wy), 2.0);
  R[6] = entry(dd_sub(xz, wy), 2.0);
  R[5] = entry(dd_sub(yz, wx), 2.0);
  R[7] = entry(dd_add(yz, wx), 2.0);
  return ok;
}

/// Canonical Euler angles of a quaternion (any finite non-zero norm, either
/// sign): those of its matrix, formed to about half an ulp
/// (matrix_from_quat_exact), so that the answer is euler_from_matrix's of the
/// correctly rounded matrix of q (float64; float32 gets the double matrix).
template <class S, bool Degrees, class T>
RK_INLINE bool euler_from_quat(const T q[4], T code, T out[3]) noexcept {
  EulerSeq s;
  T R[9];
  if (!decode_euler_seq(code, s)) return false;
  // For float32 data the plain double matrix (within about 3 double eps) is
  // already exact to the float32 result.
  if (!(sizeof(S) < sizeof(T) ? bool(matrix_from_quat(q, R)) : matrix_from_quat_exact(q, R))) return false;
  euler_canonical<S, Degrees>(R, s, out);
  return true;
}

/// Canonical Euler angles of a rotation matrix (is_rotation with tol).
template <class S, bool Degrees, class T>
RK_INLINE bool euler_from_matrix(const T R[9], T code, T tol, T out[3]) noexcept {
  EulerSeq s;
  if (!decode_euler_seq(code, s) || !is_rotation(R, tol)) return false;
  euler_canonical<S, Degrees>(R, s, out);
  return true;
}

/// Both branches (radians, or degrees with Degrees) and the status
/// (REGULAR or GIMBAL_LOCK).
template <class S, bool Degrees = false, class T>
inline bool euler_solutions(const T R[9], T code, T tol, T ang[6], T& status) noexcept {
  EulerSeq s;
  if (!decode_euler_seq(code, s) || !is_rotation(R, tol)) return false;
  const bool locked = euler_both<S, Degrees>(R, s, ang);
  status = status_code<T>(locked ? Status::gimbal_lock : Status::regular);
  return true;
}

}  // namespace rigidkit
