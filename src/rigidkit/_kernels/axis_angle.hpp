// Axis-angle and rotation vectors: the lecture's direct problem R(θ, r), the
// Rodrigues vector formula, and (further below) the inverse problem.
#pragma once

#include <cmath>

#include "matrix.hpp"
#include "numerics.hpp"
#include "quat.hpp"
#include "status.hpp"
#include "coords.hpp"
#include "trig.hpp"

namespace rigidkit {

/// C = 1 − cos θ = 2 sin²(θ/2), c = cos θ = 1 − C and sin θ = 2 sin(θ/2)
/// cos(θ/2), from one sine-cosine pair of θ/2 (θ/2 is exact): no
/// cancellation in C near θ = 0, and near θ = π, sin θ keeps its relative
/// accuracy through cos(θ/2).  c = 1 − C is exact for C ≥ 1/2 (Sterbenz'
/// lemma) and within eps/4 below; near θ = π it carries C's error, up to
/// 1.7 eps (sin(θ/2) ≈ 1 off by 0.6 ulp, doubled by the square and by the
/// factor 2).  C = 2 − 2 cos²(θ/2) would halve that, but costs a select per
/// lane and moves the worst entry of R(θ, r) by less than 0.2 eps.
///
/// In degrees (Degrees = true, a double only) s and c come from sincos_deg
/// of θ itself, exact at multiples of 90, and C = s²/(1 + c) for c ≥ 0
/// (1 − cos θ = sin²θ/(1 + cos θ): no cancellation near θ = 0), 1 − c for
/// c < 0 (a sum of two positive terms): C, c and s are then exactly 0, 1, 2
/// and 0, ±1 at multiples of 90°, where the half-angle form would round
/// 2 sin²(45°) = 2 fl(√½)² to 1 + 2 eps.
template <bool Degrees = false, class V>
RK_INLINE void half_angle_terms(V theta, V& C, V& c, V& s) noexcept {
  if constexpr (Degrees) {
    sincos_deg(theta, s, c);
    C = c >= 0.0 ? (s * s) / (1.0 + c) : 1.0 - c;
  } else {
    V sh, ch;
    vsincos(0.5 * theta, sh, ch);
    C = 2.0 * sh * sh;
    c = 1.0 - C;
    s = 2.0 * sh * ch;
  }
}

/// R(θ, r) = r rᵀ + (I − r rᵀ) cos θ + S(r) sin θ for r = a/|a|, written on
/// a itself with i2 = 1/|a|² and in = 1/|a| (1 and 1 for a unit a, where
/// the products by them are exact and vanish), with C, c and s from
/// half_angle_terms:
///   R_ij = a_i a_j (C i2) ∓ a_k (s in)   (i ≠ j),
///   R_ii = (a_i² + (a_j² + a_k²) c) i2,
/// the diagonal read off r rᵀ + (I − r rᵀ) c with 1 − r_i² = r_j² + r_k²
/// (no cancellation).  Every term of R_ii has size ≤ |a|², where the
/// textbook 1 − (1 − r_i²)(1 − cos θ) rounds a product of size up to 2 near
/// θ = π (an ulp of 2 eps there) and then its difference from 1.  Not
/// normalising a first saves the square root's and the reciprocal's
/// roundings, and the rounding of |a|² itself moves R_ii by that relative
/// amount once (through r = a/|a| it counts twice, on r_i² and on P_i).
/// The worst entry is 2.5 eps near π (3.2 for axes of norm 1e-3..1e3),
/// against long double (benchmarks/measure_axis_angle.py, and the textbook
/// form's figure in benchmarks/README.md; tests/test_axis_angle.py's sweeps
/// hold it to 4).  Rounding model and Sterbenz' lemma: Higham, "Accuracy
/// and Stability of Numerical Algorithms" (2nd ed., SIAM 2002), §2.2, §2.4.  Near θ = 0 the diagonal is within
/// about 2 eps (absolute, as the budget: it is ≈ 1).  With ExactAtZero it is
/// 1 exactly where C = 0 (θ = 0, or so small that 2 sin²(θ/2) underflows),
/// so that R = I for a = 0 too; without, (a_i² + (a_j² + a_k²))/|a|² there,
/// within an ulp or two of 1, and a must be non-zero (the selects cost about
/// 8% of matrix_from_axis_angle's time, so its callers substitute a = e_x
/// for a zero axis instead, which gives I exactly).  a must be within
/// 2^±400, as safe_norm2 leaves it, so that nothing here overflows or
/// underflows.
///
/// In degrees θ is in degrees and the entries are divided by n2 = |a|² and
/// n = |a| instead of multiplied by i2 and in: for an axis along a
/// coordinate axis (any length) n2 = a_k² and n = |a_k| exactly (the square
/// root of a rounded square is exact), so at multiples of 90° every entry
/// is exactly 0 or ±1, where a product with a rounded reciprocal need not
/// give 1.  (Scalar only; the radian lanes keep the cheaper products.)
template <bool ExactAtZero, bool Degrees = false, class V>
RK_INLINE void matrix_from_axis_terms(V theta, const V a[3], V i2, V in, V R[9], V n2 = V{}, V n = V{}) noexcept {
  V C, c, s;
  half_angle_terms<Degrees>(theta, C, c, s);
  const V x = a[0], y = a[1], z = a[2];
  const V xx = x * x, yy = y * y, zz = z * z;
  V xyC, xzC, yzC, xs, ys, zs;
  if constexpr (Degrees) {
    xyC = ((x * y) * C) / n2; xzC = ((x * z) * C) / n2; yzC = ((y * z) * C) / n2;
    xs = (x * s) / n; ys = (y * s) / n; zs = (z * s) / n;
    R[0] = (xx + (yy + zz) * c) / n2;
    R[4] = (yy + (xx + zz) * c) / n2;
    R[8] = (zz + (xx + yy) * c) / n2;
  } else {
    const V Ci = C * i2, si = s * in;
    xyC = (x * y) * Ci; xzC = (x * z) * Ci; yzC = (y * z) * Ci;
    xs = x * si; ys = y * si; zs = z * si;
    R[0] = (xx + (yy + zz) * c) * i2;
    R[4] = (yy + (xx + zz) * c) * i2;
    R[8] = (zz + (xx + yy) * c) * i2;
  }
  if constexpr (ExactAtZero) {
    const Mask<V> id = C == 0.0;
    const V one = splat<V>(1.0);
    for (int k = 0; k < 9; k += 4) R[k] = select(id, one, R[k]);
  }
  R[1] = xyC - zs; R[3] = xyC + zs;
  R[2] = xzC + ys; R[6] = xzC - ys;
  R[5] = yzC - xs; R[7] = yzC + xs;
}

/// R(θ, r) for a unit axis r (or r = 0 with θ = 0): matrix_from_axis_terms
/// with i2 = in = 1, exact at θ = 0.
template <bool Degrees = false, class V>
RK_INLINE void matrix_from_unit_axis_angle(V theta, const V r[3], V R[9]) noexcept {
  const V one = splat<V>(1.0);
  matrix_from_axis_terms<true, Degrees>(theta, r, one, one, R, one, one);
}

/// R(θ, r) for r = axis/|axis|, on the axis brought to unit scale by a
/// power of two (scaled_norm2: exact, and unit axes are left as they are),
/// with i2 = 1/|a|² and in = sqrt(i2).  A zero axis is allowed only with
/// θ = 0 (the identity).  θ in radians, or in degrees with Degrees (a double
/// only; exact at multiples of 90° about a coordinate axis).
template <bool Degrees = false, class V>
RK_INLINE Mask<V> matrix_from_axis_angle(V theta, const V axis[3], V R[9]) noexcept {
  Mask<V> ok = mand(vfinite(theta), all_finite(axis, 3));
  V a[3], scale;
  const V n2 = scaled_norm2(axis, 3, a, scale);
  const Mask<V> nonzero = n2 > 0.0;
  ok = mand(ok, mor(nonzero, theta == 0.0));
  a[0] = select(nonzero, a[0], splat<V>(1.0));  // a zero axis (θ = 0): e_x, R = I
  const V d2 = select(nonzero, n2, splat<V>(1.0));
  const V i2 = 1.0 / d2;
  matrix_from_axis_terms<false, Degrees>(select(ok, theta, splat<V>(0.0)), a, i2, vsqrt(i2), R, d2, vsqrt(d2));
  return ok;
}

/// v' = R(θ, r) v for r = axis/|axis| (normalize3_accurate).  While C ≤ 1
/// (θ up to about π/2), Rodrigues' formula v' = v cos θ + (r × v) sin θ +
/// (1 − cos θ)(rᵀv) r, rewritten as v' = v + (r × v) sin θ + C (r (rᵀv) − v)
/// with C = 2 sin²(θ/2), so that small angles lose nothing to cancellation
/// (the correction to v is small and its rounding is relative to itself).
/// Beyond, v' is about 2 r (rᵀv) − v near θ = π, and Rodrigues' rounding of
/// rᵀv, r (rᵀv) − v and C (...) each counts twice (C ≈ 2): up to 4.1 eps of
/// |v| against long double on 20000 random axes; there R(θ, r) v with the
/// matrix of matrix_from_unit_axis_angle gives 2.8.
///
/// v is brought within 2^±500 first (pow2_scale, exact) and the result
/// rescaled once at the end, so that |v| near the largest double gives its
/// image rather than an overflowed intermediate.
template <bool Degrees = false, class T>
inline bool axis_angle_apply(T theta, const T axis[3], const T v_in[3], T out[3]) noexcept {
  if (!std::isfinite(theta) || !all_finite(axis, 3) || !all_finite(v_in, 3)) return false;
  T r[3], n, scale;
  if (!normalize3_accurate(axis, r, n, scale)) {
    if (theta != T(0)) return false;
    for (int i = 0; i < 3; ++i) out[i] = v_in[i];
    return true;
  }
  T v[3], sv;
  const bool plain = pow2_scale(v_in, 3, v, sv);
  T C, c, s;
  half_angle_terms<Degrees>(theta, C, c, s);
  if (C > T(1)) {
    T R[9];
    matrix_from_unit_axis_angle<Degrees>(theta, r, R);
    for (int i = 0; i < 3; ++i) out[i] = (R[3 * i] * v[0] + R[3 * i + 1] * v[1]) + R[3 * i + 2] * v[2];
  } else {
    const T rv = r[0] * v[0] + r[1] * v[1] + r[2] * v[2];
    const T cx = r[1] * v[2] - r[2] * v[1], cy = r[2] * v[0] - r[0] * v[2], cz = r[0] * v[1] - r[1] * v[0];
    out[0] = v[0] + (cx * s + C * (r[0] * rv - v[0]));
    out[1] = v[1] + (cy * s + C * (r[1] * rv - v[1]));
    out[2] = v[2] + (cz * s + C * (r[2] * rv - v[2]));
  }
  if (!plain)
    for (int i = 0; i < 3; ++i) out[i] *= sv;
  return true;
}

/// Norm of a finite 3-vector without overflow or underflow (1e-300 and
/// 1e300 included): sqrt of the scaled sum of squares times the scale.
template <class T>
inline T norm3(const T v[3], T u[3]) noexcept {
  T scale;
  const T n2 = safe_norm2(v, 3, u, scale);
  return std::sqrt(n2) * scale;
}

/// The half-turn threshold of the storage type S: a rotation is a half turn
/// (Status::HALF_TURN) when |η| = cos(θ/2) ≤ eps of S, i.e. θ ≥ π − 2 eps.
/// A matrix rounded from an exact half turn has |η| ≲ eps/2 (η comes from
/// the skew part R₂₁ − R₁₂, each entry off by ≤ eps/2, divided by
/// 4|q_k| ≥ 2), so every rounded half turn is caught with a factor of two
/// to spare.  No larger: the canonical answers take θ = π there
/// (angle_axis_of_unit_quat), so the rotation moves by up to the
/// threshold's 2 eps of angle, which transform_log's v budget must absorb
/// (benchmarks/README.md, "Kernel design measurements").
inline constexpr double kHalfTurnEps = 1.0;  // exported as HALF_TURN_EPS
template <class S>
constexpr double half_turn_eta() noexcept {
  return eps_of<S>(kHalfTurnEps);
}

/// Angle and axis of a unit quaternion (w, x, y, z) taken with w ≥ 0:
/// θ = 2 atan2(|ε|, w) ∈ [0, π], r = ε/|ε|.  |ε| is formed without underflow,
/// so θ keeps full relative accuracy however small it is; θ near π has the
/// absolute accuracy of w.  At ε = 0 (the identity) θ = 0 and r = 0: the axis
/// is undefined.
///
/// The half-turn rule, the one place it is applied (every canonical answer,
/// axis-angle or rotation vector, of a matrix or a quaternion, and the first
/// solution of axis_angle_solutions): where w ≤ half_eta (half_turn_eta, the
/// HALF_TURN status) θ is π exactly (180 in degrees) and r is the one of ±r
/// whose first non-zero component is positive.  Near π the sign of r is the
/// sign of the rounding that put θ just below or just above π (rotx(−fl(π))
/// reads as θ = π − 1e-16 about −x), which no reader of the answer can rely
/// on; the rule makes (π, r) and (π, −r), the two readings of one half turn,
/// give one answer.  The rotation moves by π − θ ≤ 2 eps, within the
/// threshold's own uncertainty.
///
/// In degrees (Degrees, a double only) θ = 2 atan2_deg(|ε|, w), exact where
/// |ε| = w (90°) or either is 0 (0°, 180°).
template <bool Degrees = false, class V>
RK_INLINE void angle_axis_of_unit_quat(const V q[4], V& theta, V r[3], double half_eta = -1.0) noexcept {
  V e[3], scale;
  const V n2 = safe_norm2(q + 1, 3, e, scale);  // |ε|² of ε/scale
  const Mask<V> nonzero = n2 > 0.0;
  const V n = vsqrt(select(nonzero, n2, splat<V>(1.0)));
  const V en = select(nonzero, n * scale, splat<V>(0.0));
  if constexpr (Degrees) theta = 2.0 * atan2_deg(en, q[0]);
  else theta = 2.0 * vatan2_q1(en, q[0]);
  const V inv = 1.0 / n;
  for (int i = 0; i < 3; ++i) r[i] = select(nonzero, e[i] * inv, splat<V>(0.0));
  const Mask<V> half = mand(nonzero, q[0] <= half_eta);
  Mask<V> flip = r[2] < 0.0;
  for (int i = 1; i >= 0; --i) flip = mselect(r[i] != 0.0, r[i] < 0.0, flip);
  flip = mand(half, flip);
  for (int i = 0; i < 3; ++i) r[i] = select(flip, 0.0 - r[i], r[i]);  // 0 − x: zeros stay +0
  theta = select(half, splat<V>(half_turn<double, Degrees>()), theta);
}

/// (θ, r) of a rotation matrix, canonical: θ ∈ [0, π].  This is the lecture's
/// inverse problem through Shepperd's pivoting (quat_from_matrix): when the
/// w pivot is taken (tr R largest), ε comes from the skew part R − Rᵀ, which
/// is 2 sin θ S(r); otherwise from a column of the symmetric part
/// R + Rᵀ − (tr R − 1) I = 2(1 − cos θ) r rᵀ, its largest, with the sign fixed
/// by the skew part; then θ = 2 atan2(|ε|, η), never arccos((tr R − 1)/2).
/// The half-turn rule of angle_axis_of_unit_quat applies, with the
/// threshold of the storage type S.
template <class S, bool Degrees = false, class V>
RK_INLINE Mask<V> axis_angle_from_matrix(const V R[9], V tol, V& theta, V r[3]) noexcept {
  V q[4];
  const Mask<V> ok = quat_from_matrix(R, tol, q);
  angle_axis_of_unit_quat<Degrees>(q, theta, r, half_turn_eta<S>());
  return ok;
}

/// Both solutions of the inverse problem, as the lecture derives them:
/// (θ, r) and (−θ, −r) in the regular case; at θ = π (HALF_TURN, see
/// half_turn_eta), (π, r) and (π, −r), the first the canonical answer of
/// angle_axis_of_unit_quat (r's first non-zero component positive); at
/// θ = 0 no solution for r (both axes 0, status AXIS_UNDEFINED).  The
/// identity is exact: any rotation with a non-zero skew part, however
/// small, has its axis to full relative accuracy.  The half-turn threshold
/// is half_turn_eta of the storage type S, as for the canonical answers.
template <class S, bool Degrees = false, class T>
inline bool axis_angle_solutions(const T R[9], T tol, T angle[2], T axis[6], T& status) noexcept {
  T q[4];
  if (!quat_from_matrix(R, tol, q)) return false;
  T theta, r[3];
  const T half_eta = half_turn_eta<S>();
  angle_axis_of_unit_quat<Degrees>(q, theta, r, double(half_eta));
  if (theta == T(0)) {
    angle[0] = angle[1] = T(0);
    for (int i = 0; i < 6; ++i) axis[i] = T(0);
    status = status_code<T>(Status::axis_undefined);
    return true;
  }
  const bool half = q[0] <= half_eta;
  angle[0] = theta;
  angle[1] = half ? theta : T(0) - theta;
  for (int i = 0; i < 3; ++i) {
    axis[i] = r[i];
    axis[3 + i] = T(0) - r[i];  // 0 − x: an exact zero component stays +0
  }
  status = status_code<T>(half ? Status::half_turn : Status::regular);
  return true;
}

/// (θ, r) ∈ [0, π] × S² of a quaternion (any finite non-zero norm).
/// The half-turn rule of angle_axis_of_unit_quat applies (threshold of S).
template <class S, bool Degrees = false, class V>
RK_INLINE Mask<V> axis_angle_from_quat(const V q_in[4], V& theta, V r[3]) noexcept {
  V q[4];
  const Mask<V> ok = mand(all_finite(q_in, 4), normalize(q_in, 4, q));
  canonicalize_quat(q);
  angle_axis_of_unit_quat<Degrees>(q, theta, r, half_turn_eta<S>());
  return ok;
}

/// exp of so(3): R(|v|, v/|v|).  The norm is formed without overflow or
/// underflow, so v of norm 1e-300 keeps full relative accuracy (the
/// off-diagonal entries are ≈ ±v_k) and a norm of 1e160 is a valid rotation.
/// The matrix is matrix_from_axis_terms on v itself (within 2^±400 by
/// safe_norm2), with i2 = 1/|v|² and in = |v|·i2, |v| = θ the plain square
/// root of the rounded sum of squares.  That θ is off by up to about 1.75
/// ulp, which near θ = π moves an entry by |dR/dθ| δθ ≈ |r_k| δθ; a
/// double-word θ (accurate_norm3) would take 0.3 eps off the worst entry
/// (2.9 → 2.6 eps over 20000 random axes near π, against long double) for
/// a third more time.
/// In degrees (a double only) |v| is θ in degrees, and the matrix exact at
/// multiples of 90° along a coordinate axis (matrix_from_axis_terms).
template <bool Degrees = false, class V>
RK_INLINE Mask<V> matrix_from_rotvec(const V v[3], V R[9]) noexcept {
  Mask<V> ok = all_finite(v, 3);
  V b[3], scale;
  const V n2 = safe_norm2(v, 3, b, scale);
  const Mask<V> nonzero = n2 > 0.0;
  const V n = vsqrt(select(nonzero, n2, splat<V>(1.0)));
  const V theta = select(nonzero, n * scale, splat<V>(0.0));
  ok = mand(ok, vfinite(theta));  // |v| beyond the largest float is invalid
  b[0] = select(nonzero, b[0], splat<V>(1.0));  // v = 0 (θ = 0): e_x, R = I
  const V d2 = select(nonzero, n2, splat<V>(1.0));
  const V i2 = 1.0 / d2;
  matrix_from_axis_terms<false, Degrees>(select(ok, theta, splat<V>(0.0)), b, i2, n * i2, R, d2, n);
  return ok;
}

/// log of SO(3), canonical: θ r with θ ∈ [0, π] (the zero vector at the identity).
template <class S, bool Degrees = false, class V>
RK_INLINE Mask<V> rotvec_from_matrix(const V R[9], V tol, V v[3]) noexcept {
  V theta, r[3];
  const Mask<V> ok = axis_angle_from_matrix<S, Degrees>(R, tol, theta, r);
  for (int i = 0; i < 3; ++i) v[i] = theta * r[i];
  return ok;
}

/// Canonical quaternion of the rotation vector v: {cos(θ/2), sin(θ/2) v/θ}.
/// The unit axis r comes from normalize3_accurate (within about an ulp, one
/// division for the three components), θ from the rounded sum of squares as
/// norm3, sin and cos of θ/2 from the
/// lane vsincos (within 0.8 ulp; benchmarks/measure_trig_ulp.py), so a batch
/// runs kLanes elements at a time; the zero vector gives the identity.  For
/// tiny θ, ε = sin(θ/2) r ≈ v/2 with full relative accuracy.  In degrees (a
/// double only, the scalar body) |v| is θ in degrees and sincos_deg of θ/2
/// gives w = 0 exactly at 180°.
template <bool Degrees = false, class V>
RK_INLINE Mask<V> quat_from_rotvec(const V v[3], V q[4]) noexcept {
  Mask<V> ok = all_finite(v, 3);
  V r[3], n, scale, b[3], scale2;
  const Mask<V> nonzero = normalize3_accurate(v, r, n, scale);
  // θ as the plain root of the rounded sum of squares (norm3), not the
  // double-word n: the _xp twin forms it so, and for |v| ≫ 1 (an ulp of θ
  // moves θ/2 by whole turns) the two must round θ alike.
  const V n2 = safe_norm2(v, 3, b, scale2);
  const V theta = select(nonzero, vsqrt(select(nonzero, n2, splat<V>(1.0))) * scale2, splat<V>(0.0));
  ok = mand(ok, vfinite(theta));  // |v| beyond the largest float is invalid
  const V half = 0.5 * select(ok, theta, splat<V>(0.0));
  V s, c;
  if constexpr (Degrees) {
    sincos_deg(half, s, c);
  } else {
    vsincos(half, s, c);
  }
  q[0] = c;
  for (int i = 0; i < 3; ++i) q[i + 1] = s * r[i];  // r = 0 for v = 0
  canonicalize_quat(q);
  return ok;
}

/// Canonical rotation vector (|v| ≤ π) of a quaternion: θ r from
/// axis_angle_from_quat.  For tiny θ, v ≈ 2ε with full relative accuracy.
template <class S, bool Degrees = false, class V>
RK_INLINE Mask<V> rotvec_from_quat(const V q[4], V v[3]) noexcept {
  V theta, r[3];
  const Mask<V> ok = axis_angle_from_quat<S, Degrees>(q, theta, r);
  for (int i = 0; i < 3; ++i) v[i] = theta * r[i];
  return ok;
}

}  // namespace rigidkit
