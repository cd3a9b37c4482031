// Poses: homogeneous transforms T_AB = [[R_AB, p_AB], [0 0 0 1]] (row-major
// T[16], T[4*i + j] = T_ij, acting on column vectors), their products,
// inverse and action on points, and the exponential and logarithm of SE(3)
// in twist coordinates ξ = (ω, v), rotation first (Lynch & Park, "Modern
// Robotics" §3.3.3, exponential coordinates of rigid-body motion; Sophus
// se3.hpp, exp and log; Barfoot, "State Estimation for Robotics" §7.1, the
// same maps with the translation first).
#pragma once

#include <cmath>

#include "axis_angle.hpp"
#include "matrix.hpp"
#include "numerics.hpp"
#include "trig.hpp"

namespace rigidkit {

/// The rotation block and the translation column of T.
template <class V>
RK_INLINE void transform_split(const V T[16], V R[9], V p[3]) noexcept {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) R[3 * i + j] = T[4 * i + j];
    p[i] = T[4 * i + 3];
  }
}

/// T = [[R, p], [0 0 0 1]], the last row exact.
template <class V>
RK_INLINE void transform_join(const V R[9], const V p[3], V T[16]) noexcept {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) T[4 * i + j] = R[3 * i + j];
    T[4 * i + 3] = p[i];
  }
  T[12] = T[13] = T[14] = splat<V>(0.0);
  T[15] = splat<V>(1.0);
}

/// max |last row − (0, 0, 0, 1)|.
template <class V>
RK_INLINE V last_row_deviation(const V T[16]) noexcept {
  return vmax(vmax(vabs(T[12]), vabs(T[13])), vmax(vabs(T[14]), vabs(T[15] - 1.0)));
}

/// The library's test of "is a transform": every entry finite, the last row
/// (0, 0, 0, 1) to within tol, and the rotation block a rotation to within
/// tol (is_rotation, the same test and tolerance as for rotation matrices).
template <class V>
RK_INLINE Mask<V> is_transform(const V T[16], V tol) noexcept {
  V R[9], p[3];
  transform_split(T, R, p);
  const Mask<V> ok = mand(all_finite(T, 16), last_row_deviation(T) <= tol);
  return mand(ok, is_rotation(R, tol));
}

/// T_AC = T_AB T_BC from the top three rows of each (the last rows are taken
/// as (0, 0, 0, 1), not read): R_AC = R_AB R_BC, p_AC = R_AB p_BC + p_AB.
///
/// Correctly scaled for any finite operands, as mat_mul_scaled: the plain
/// formulas, kept where all of the result is finite (nothing overflowed);
/// else each block (R_AB, p_AB, R_BC, p_BC, each on its own) is brought to
/// unit scale by a power of two (pow2_scale, exact), the products formed
/// there and rescaled once (mul_pow2, mul_add_pow2), so that a partial
/// product or sum overflows only where the result does.  Each block has its
/// own scale: a rotation block stays at full precision next to a
/// translation of 1e308.
template <class V>
RK_INLINE Mask<V> transform_mul(const V A[16], const V B[16], V C[16]) noexcept {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) C[4 * i + j] = A[4 * i] * B[j] + A[4 * i + 1] * B[4 + j] + A[4 * i + 2] * B[8 + j];
    C[4 * i + 3] = (A[4 * i] * B[3] + A[4 * i + 1] * B[7] + A[4 * i + 2] * B[11]) + A[4 * i + 3];
  }
  C[12] = C[13] = C[14] = splat<V>(0.0);
  C[15] = splat<V>(1.0);
  const Mask<V> fin = all_finite(C, 12);
  if (all_of(fin)) return fin;
  V RA[9], pA[3], RB[9], pB[3], sRA, spA, sRB, spB;
  {
    V R[9], p[3];
    transform_split(A, R, p);
    pow2_scale(R, 9, RA, sRA);
    pow2_scale(p, 3, pA, spA);
    transform_split(B, R, p);
    pow2_scale(R, 9, RB, sRB);
    pow2_scale(p, 3, pB, spB);
  }
  V R[9], x[3];
  mat_mul(RA, RB, R);
  mat_apply(RA, pB, x);
  // The scaled result only in the lanes whose plain one overflowed (as
  // mat_mul_scaled): a lane keeps the bits it has alone.
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) C[4 * i + j] = select(fin, C[4 * i + j], mul_pow2(R[3 * i + j], sRA, sRB));
    C[4 * i + 3] = select(fin, C[4 * i + 3], mul_add_pow2(x[i], sRA, spB, pA[i], spA));
  }
  return all_finite(C, 12);  // false where the product overflows
}

/// T_BA = T_AB⁻¹ = [[Rᵀ, −Rᵀp], [0 0 0 1]] (the rotation block taken as a
/// rotation, so that Rᵀ is its inverse).
/// Rᵀp correctly scaled for any finite block (as transform_mul).
template <class V>
RK_INLINE Mask<V> transform_inv(const V T[16], V Ti[16]) noexcept {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) Ti[4 * i + j] = T[4 * j + i];
    Ti[4 * i + 3] = 0.0 - ((T[i] * T[3] + T[4 + i] * T[7]) + T[8 + i] * T[11]);  // 0 − x: exact zeros stay +0
  }
  Ti[12] = Ti[13] = Ti[14] = splat<V>(0.0);
  Ti[15] = splat<V>(1.0);
  const V t[3] = {Ti[3], Ti[7], Ti[11]};
  if (all_finite_all_lanes(t, 3)) return all_lanes<V>();
  const Mask<V> fin = all_finite(t, 3);
  V R_in[9], p_in[3], R[9], p[3], sR, sp;
  transform_split(T, R_in, p_in);
  pow2_scale(R_in, 9, R, sR);
  pow2_scale(p_in, 3, p, sp);
  for (int i = 0; i < 3; ++i)  // scaled only where the plain result overflowed (as transform_mul)
    Ti[4 * i + 3] = select(fin, Ti[4 * i + 3], 0.0 - mul_pow2((R[i] * p[0] + R[3 + i] * p[1]) + R[6 + i] * p[2], sR, sp));
  const V u[3] = {Ti[3], Ti[7], Ti[11]};
  return all_finite(u, 3);  // false where −Rᵀp overflows
}

/// p_A = R_AB p_B + p_AB: the point p_B (homogeneous (p_B, 1)) in A.
/// Correctly scaled for any finite input (as transform_mul).
template <class V>
RK_INLINE Mask<V> transform_apply(const V T[16], const V p_in[3], V out[3]) noexcept {
  for (int i = 0; i < 3; ++i) out[i] = (T[4 * i] * p_in[0] + T[4 * i + 1] * p_in[1] + T[4 * i + 2] * p_in[2]) + T[4 * i + 3];
  if (all_finite_all_lanes(out, 3)) return all_lanes<V>();
  const Mask<V> fin = all_finite(out, 3);
  V R_in[9], t_in[3], R[9], t[3], p[3], sR, st, sp;
  transform_split(T, R_in, t_in);
  pow2_scale(R_in, 9, R, sR);
  pow2_scale(t_in, 3, t, st);
  pow2_scale(p_in, 3, p, sp);
  for (int i = 0; i < 3; ++i)  // scaled only where the plain result overflowed (as transform_mul)
    out[i] = select(fin, out[i], mul_add_pow2(R[3 * i] * p[0] + R[3 * i + 1] * p[1] + R[3 * i + 2] * p[2], sR, sp, t[i], st));
  return all_finite(out, 3);  // false where R p + t overflows
}

/// a × b.
template <class V>
RK_INLINE void cross3(const V a[3], const V b[3], V c[3]) noexcept {
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}

namespace pose_detail {
// The series below are used for θ < kSinSeriesBelow and h < kCotSeriesBelow
// (exported, with the coefficients, for _xp/poses.py).
inline constexpr double kSinSeriesBelow = 2.0;
inline constexpr double kCotSeriesBelow = 1.0;
// (θ − sin θ)/θ³ = Σ_{k≥0} (−1)^k θ^{2k}/(2k + 3)!, k = 0..11: on θ < 2 the
// first omitted term is 4¹²/27! = 1.5e-21 (relative 1e-20 of the sum, which
// is ≥ 0.136 there), and the alternating terms fall from the start, so
// Horner's rule in θ² adds about one rounding and no cancellation.
inline constexpr double kSinSeries[12] = {
    0.16666666666666666,     -0.008333333333333333,  0.0001984126984126984,   -2.7557319223985893e-06,
    2.505210838544172e-08,   -1.6059043836821613e-10, 7.647163731819816e-13,  -2.8114572543455206e-15,
    8.22063524662433e-18,    -1.9572941063391263e-20, 3.868170170630684e-23,  -6.446950284384474e-26};
// (sin h − h cos h)/h³ = Σ_{k≥1} (−1)^{k+1} 2k h^{2k−2}/(2k + 1)!, k = 1..10:
// on h < 1 the first omitted term is 22/23! = 8.5e-22 (the sum is ≥ 0.30).
inline constexpr double kCotSeries[10] = {
    0.3333333333333333,      -0.03333333333333333,   0.0011904761904761906,  -2.2045855379188714e-05,
    2.505210838544172e-07,   -1.9270852604185937e-09, 1.0706029224547743e-11, -4.498331606952833e-14,
    1.4797143443923793e-16,  -3.9145882126782523e-19};

template <int N, class V>
RK_INLINE V horner(const double (&c)[N], V x) noexcept {
  V s = splat<V>(c[N - 1]);
  for (int k = N - 2; k >= 0; --k) s = s * x + c[k];
  return s;
}
}  // namespace pose_detail

/// exp of se(3): T = exp([ξ]) for the twist ξ = (ω, v), [ξ] = [[S(ω), v], [0, 0]]
/// (Lynch & Park §3.3.3, the exponential of a twist).  With θ = |ω| and the unit axis
/// u = ω/θ, R = R(θ, u) (matrix_from_unit_axis_angle, as matrix_from_rotvec) and
///   p = V v = v + b (u × v) + c u × (u × v),
///   b = (1 − cos θ)/θ = θ·(1 − cos θ)/θ²,   c = (θ − sin θ)/θ = θ²·(θ − sin θ)/θ³.
/// Written on the unit axis, V's coefficients stay bounded for any θ (a
/// norm of 1e160 included) and nothing is squared that could underflow.
/// b = sin(θ/2)·sin(θ/2)/(θ/2) has no cancellation anywhere (2 sin²(θ/2) for
/// 1 − cos θ); at θ = 0, b = 0 and the sinc is 1.  c cancels as θ → 0: below
/// θ = 2 it is θ² times the series of (θ − sin θ)/θ³; from θ = 2 up the direct
/// 1 − sin θ/θ loses at most (1 + |sin θ/θ|)/(1 − sin θ/θ) ≤ 2.7 half-ulps
/// (at θ = 2, falling beyond).  All of this is in double, float32 included.
template <class V>
RK_INLINE Mask<V> transform_exp(const V xi_in[6], V T[16]) noexcept {
  Mask<V> ok = all_finite(xi_in, 6);
  V xi[6];
  for (int i = 0; i < 6; ++i) xi[i] = select(ok, xi_in[i], splat<V>(0.0));
  V u[3], scale;
  const V n2 = safe_norm2(xi, 3, u, scale);
  const Mask<V> nonzero = n2 > 0.0;
  const V n = select(nonzero, accurate_norm3(u), splat<V>(1.0));
  V theta = select(nonzero, n * scale, splat<V>(0.0));
  ok = mand(ok, vfinite(theta));  // |ω| beyond the largest double is invalid
  theta = select(ok, theta, splat<V>(0.0));
  // A correctly rounded θ, and u by division rather than by the reciprocal
  // (one rounding per component, not two): near θ = π the entries
  // u_i u_j (1 − cos θ) carry u's relative error twice with 1 − cos θ ≈ 2
  // (against mpmath, random axes, θ up to 1e-16 from π, tests/test_oracle.py:
  // 3.8 eps this way, 4.8 with the plain norm and reciprocal, with the
  // textbook diagonal of R(θ, u); matrix_from_rotvec now works on the
  // unnormalised ω instead, matrix_from_axis_terms in axis_angle.hpp).
  for (int i = 0; i < 3; ++i) u[i] /= n;  // the zero vector at θ = 0: R = I, p = v
  V R[9];
  matrix_from_unit_axis_angle(theta, u, R);

  const V h = 0.5 * theta;
  V sh, ch;
  vsincos(h, sh, ch);
  const Mask<V> hpos = h > 0.0;
  const V sinc = select(hpos, sh / select(hpos, h, splat<V>(1.0)), splat<V>(1.0));
  const V b = sh * sinc;
  const Mask<V> small = theta < pose_detail::kSinSeriesBelow;
  const V ts = select(small, theta, splat<V>(0.0));
  const V t2 = ts * ts;
  const V c_series = t2 * pose_detail::horner(pose_detail::kSinSeries, t2);
  const V c_direct = 1.0 - (2.0 * sh * ch) / select(small, splat<V>(2.0), theta);  // sin θ = 2 sin(θ/2) cos(θ/2)
  const V c = select(small, c_series, c_direct);

  // v within 2^±500 (pow2_scale, exact; the result rescaled once), so that
  // |v| near the largest double does not overflow u × v or the sums.
  V v[3], sv;
  const bool plain = pow2_scale(xi + 3, 3, v, sv);
  V uv[3], uuv[3];
  cross3(u, v, uv);
  cross3(u, uv, uuv);
  V p[3];
  for (int i = 0; i < 3; ++i) p[i] = v[i] + (b * uv[i] + c * uuv[i]);
  if (!plain)
    for (int i = 0; i < 3; ++i) p[i] *= sv;
  transform_join(R, p, T);
  return ok;
}

/// log of SE(3), canonical: ξ = (ω, v) with ω = θ r the canonical rotation
/// vector of the rotation block (rotvec_from_matrix: θ ∈ [0, π] from an
/// atan2 on Shepperd's quaternion, exact at π, where r is the one of ±r whose
/// first non-zero component is positive), and v = V⁻¹ p with
///   V⁻¹ = I − ½ S(ω) + (1 − (θ/2) cot(θ/2))/θ² S(ω)²
/// (Lynch & Park §3.3.3, the matrix logarithm's G⁻¹; Sophus se3.hpp's log,
/// through SO(3)'s inverse left Jacobian),
/// applied on the unit axis: v = p − h (r × p) + d r × (r × p), h = θ/2,
/// d = 1 − h cot h = (sin h − h cos h)/sin h.  d → 0 as θ → 0 and
/// d = 1 − (π/2) cot(π/2) = 1 at θ = π: no 0/0 and well defined at π.  For
/// h < 1 (θ < 2) the numerator cancels, and d = h² · ((sin h − h cos h)/h³) ·
/// (h / sin h) with the series of the middle factor; from h = 1 up the direct
/// 1 − h cos h / sin h loses at most (1 + h|cot h|)/d ≤ 4.6 half-ulps (at
/// h = 1, falling to 1 at π/2), and there |d| < 1 multiplies |r × (r × p)| ≤ |p|.
template <class S, class V>
RK_INLINE Mask<V> transform_log(const V T[16], V tol, V xi[6]) noexcept {
  V R[9], p_in[3];
  transform_split(T, R, p_in);
  Mask<V> ok = mand(all_finite(T, 16), last_row_deviation(T) <= tol);
  V theta, r[3];
  ok = mand(ok, axis_angle_from_matrix<S>(R, tol, theta, r));  // is_rotation(R, tol) inside; the half-turn rule
  V p_ok[3], p[3], sp;
  for (int i = 0; i < 3; ++i) p_ok[i] = select(ok, p_in[i], splat<V>(0.0));
  // p within 2^±500 (pow2_scale, exact; v rescaled once at the end), so that
  // |p| near the largest double does not overflow r × p or the sums.
  const bool plain = pow2_scale(p_ok, 3, p, sp);
  theta = select(ok, theta, splat<V>(0.0));

  const V h = 0.5 * theta;
  V sh, ch;
  vsincos(h, sh, ch);
  const Mask<V> small = h < pose_detail::kCotSeriesBelow;
  const V hs = select(small, h, splat<V>(0.0));
  const Mask<V> hpos = h > 0.0;
  const V h_over_sin = select(hpos, h / select(hpos, sh, splat<V>(1.0)), splat<V>(1.0));
  const V d_series = (hs * hs) * pose_detail::horner(pose_detail::kCotSeries, hs * hs) * h_over_sin;
  const V d_direct = 1.0 - (h * ch) / select(small, splat<V>(1.0), sh);  // sin h ≥ sin 1 here
  const V d = select(small, d_series, d_direct);

  V rp[3], rrp[3];
  cross3(r, p, rp);
  cross3(r, rp, rrp);
  for (int i = 0; i < 3; ++i) {
    xi[i] = theta * r[i];
    xi[3 + i] = p[i] + (d * rrp[i] - h * rp[i]);
  }
  if (!plain)
    for (int i = 0; i < 3; ++i) xi[3 + i] *= sp;
  return ok;
}

}  // namespace rigidkit
