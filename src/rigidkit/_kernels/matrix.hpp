// Rotation matrices: elementary rotations, products, the skew map, and the
// orthonormality check.  Matrices are row-major T R[9], R[3*i + j] = R_ij,
// acting on column vectors.
#pragma once

#include <cmath>

#include "numerics.hpp"

namespace rigidkit {

/// Elementary rotation about coordinate axis `Axis` (0 = x, 1 = y, 2 = z) from
/// its sine and cosine: the lecture's R_x(θ), R_y(θ), R_z(θ).
template <int Axis, class T>
inline void elementary(T s, T c, T R[9]) noexcept {
  constexpr int i = (Axis + 1) % 3, j = (Axis + 2) % 3;  // the plane rotated: (y,z), (z,x), (x,y)
  for (int k = 0; k < 9; ++k) R[k] = T(0);
  R[4 * Axis] = T(1);
  R[3 * i + i] = c;
  R[3 * j + j] = c;
  R[3 * j + i] = s;   // e_i ↦ c e_i + s e_j
  R[3 * i + j] = -s;
}

/// C = A B.
template <class T>
RK_INLINE void mat_mul(const T A[9], const T B[9], T C[9]) noexcept {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      C[3 * i + j] = A[3 * i] * B[j] + A[3 * i + 1] * B[3 + j] + A[3 * i + 2] * B[6 + j];
}

/// w = A v.
template <class T>
RK_INLINE void mat_apply(const T A[9], const T v[3], T w[3]) noexcept {
  for (int i = 0; i < 3; ++i) w[i] = A[3 * i] * v[0] + A[3 * i + 1] * v[1] + A[3 * i + 2] * v[2];
}

/// C = A B for any finite A and B, correctly scaled.  The plain product
/// first: if every entry of it is finite (every lane: a branch per call), no
/// partial product or sum overflowed (an overflow leaves inf or NaN), and it
/// is the answer; for tiny operands the partial products that fall into the
/// subnormals lose only what the result's own subnormal storage would.
/// Otherwise A and B are brought to unit scale by powers of two (pow2_scale,
/// exact) and the product rescaled once, so that a partial product overflows
/// only where the result does: 1e200 I times 1e200 I overflows, a sum of
/// products of 1e308 that cancels does not.  (Checking the result rather
/// than the 18 inputs keeps the common path within a few percent.)
/// Returns the mask of the lanes whose C is finite (false where the exact
/// product overflows, or for non-finite input).
template <class V>
RK_INLINE Mask<V> mat_mul_scaled(const V A_in[9], const V B_in[9], V C[9]) noexcept {
  mat_mul(A_in, B_in, C);
  const Mask<V> fin = all_finite(C, 9);
  if (all_of(fin)) return fin;
  V A[9], B[9], S[9], sa, sb;
  pow2_scale(A_in, 9, A, sa);
  pow2_scale(B_in, 9, B, sb);
  mat_mul(A, B, S);
  // The scaled result only in the lanes whose plain one overflowed: a lane
  // keeps the bits it has alone, whatever its neighbours in the batch.
  for (int k = 0; k < 9; ++k) C[k] = select(fin, C[k], mul_pow2(S[k], sa, sb));
  return all_finite(C, 9);
}

/// w = A v for any finite A and v, correctly scaled (as mat_mul_scaled).
template <class V>
RK_INLINE Mask<V> mat_apply_scaled(const V A_in[9], const V v_in[3], V w[3]) noexcept {
  mat_apply(A_in, v_in, w);
  if (all_finite_all_lanes(w, 3)) return all_lanes<V>();
  const Mask<V> fin = all_finite(w, 3);
  V A[9], v[3], u[3], sa, sv;
  pow2_scale(A_in, 9, A, sa);
  pow2_scale(v_in, 3, v, sv);
  mat_apply(A, v, u);
  for (int k = 0; k < 3; ++k) w[k] = select(fin, w[k], mul_pow2(u[k], sa, sv));  // as mat_mul_scaled
  return all_finite(w, 3);
}

template <class T>
RK_INLINE void transpose(const T A[9], T B[9]) noexcept {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) B[3 * j + i] = A[3 * i + j];
}

/// S(v): the skew-symmetric matrix with S(v) w = v × w.
template <class T>
inline void skew(const T v[3], T S[9]) noexcept {
  S[0] = T(0);  S[1] = -v[2]; S[2] = v[1];
  S[3] = v[2];  S[4] = T(0);  S[5] = -v[0];
  S[6] = -v[1]; S[7] = v[0];  S[8] = T(0);
}

/// S^∨ of the skew part (S − Sᵀ)/2: for a skew-symmetric S the exact inverse
/// of skew(); for any other matrix its symmetric part is ignored.
/// Each component is (a − b)/2: the difference first (exact halving after
/// it, but where it is subnormal, where it rounds once) when |a|, |b| ≤ 2^1022,
/// so that it cannot overflow; the halves first otherwise (exact for
/// entries that large), so that 1e308 − (−1e308) halves to 1e308, not inf.
template <class T>
inline T half_difference(T a, T b) noexcept {
  const T big = T(0x1p1022);
  return (std::fabs(a) <= big && std::fabs(b) <= big) ? (a - b) * T(0.5) : a * T(0.5) - b * T(0.5);
}

template <class T>
inline void vee(const T S[9], T v[3]) noexcept {
  v[0] = half_difference(S[7], S[5]);
  v[1] = half_difference(S[2], S[6]);
  v[2] = half_difference(S[3], S[1]);
}

/// How far R is from a rotation: e = max_ij |(RᵀR − I)_ij| (columns orthonormal
/// to within e) and det R = c0 · (c1 × c2).
/// With `one` in place of 1 on the diagonal of I (orthonormality_of_any's
/// scaled form).
template <class V>
RK_INLINE void deviation_from(const V R[9], V one, V& err, V& det) noexcept {
  const V c[3][3] = {{R[0], R[3], R[6]}, {R[1], R[4], R[7]}, {R[2], R[5], R[8]}};
  err = splat<V>(0.0);
  for (int i = 0; i < 3; ++i)
    for (int j = i; j < 3; ++j) {
      const V d = c[i][0] * c[j][0] + c[i][1] * c[j][1] + c[i][2] * c[j][2];
      err = vmax(err, vabs(i == j ? d - one : d));
    }
  det = c[0][0] * (c[1][1] * c[2][2] - c[1][2] * c[2][1]) +
        c[0][1] * (c[1][2] * c[2][0] - c[1][0] * c[2][2]) +
        c[0][2] * (c[1][0] * c[2][1] - c[1][1] * c[2][0]);
}

template <class V>
RK_INLINE void orthonormality(const V R[9], V& err, V& det) noexcept {
  deviation_from(R, splat<V>(1.0), err, det);
}

/// The bound on the entries of the rotation test: a rotation's entries are
/// at most 1 in magnitude, and the test admits up to 2 (with tol < 3 the
/// bound never decides: |R_ij| > 2 makes (RᵀR)_jj − 1 > 3).  Entries within
/// it keep RᵀR (≤ 12) and det R (≤ 48) far from overflow in every dtype.
/// The deviation gufuncs (orthonormality, transform_deviation) report
/// (inf, NaN) beyond it, so that Python's is_rotation, which compares their
/// output with tol, answers exactly as is_rotation below.
constexpr double kRotationEntryBound = 2.0;

/// The library's one test of "is a rotation": entries of magnitude at most
/// kRotationEntryBound (this also rejects NaN and inf), orthonormal to
/// within tol, and right-handed (det > 0; with orthonormal columns det is ±1).
template <class V>
RK_INLINE Mask<V> is_rotation(const V R[9], V tol) noexcept {
  Mask<V> ok = vabs(R[0]) <= kRotationEntryBound;
  for (int i = 1; i < 9; ++i) ok = mand(ok, vabs(R[i]) <= kRotationEntryBound);
  V err, det;
  orthonormality(R, err, det);
  return mand(ok, mand(err <= tol, det > 0.0));
}

/// (max |RᵀR − I|, det R) of any finite matrix, each the matrix's own value
/// (the public orthonormality): within the rotation test's entry bound
/// orthonormality() itself, bit for bit; beyond it from R = p·Rs with
/// p = 2^⌊log2 max|R_ij|⌋ (exact), RᵀR − I = p²(RsᵀRs − I/p²) and
/// det R = p³ det Rs, multiplied back without a spurious overflow
/// (mul_pow2), so that a value beyond the range is ±inf and every other one
/// is rounded as the unscaled computation would round it (power-of-two
/// factors commute with rounding; only scaled terms below the normal range,
/// negligible at the result's scale, can differ).  Where p² overflows,
/// I/p² is 0: it is then below 2^-1000, far under half an ulp of the
/// largest diagonal entry of RsᵀRs (≥ 1, the column holding max |Rs_ij|),
/// which is the maximum.  Below the bound nothing overflows (entries ≤ 2),
/// and for tiny entries det rounds in the subnormal range, as it must.
template <class V>
RK_INLINE void orthonormality_of_any(const V R[9], V& err, V& det) noexcept {
  orthonormality(R, err, det);
  const V m = max_abs(R, 9);
  const Mask<V> within = m <= kRotationEntryBound;
  if (all_of(within)) return;  // every lane on the common path: one branch per call
  const V one = splat<V>(1.0);
  const V p = select(within, one, pow2_floor(m));
  V Rs[9];
  for (int i = 0; i < 9; ++i) Rs[i] = R[i] / p;
  V es, ds;
  deviation_from(Rs, one / (p * p), es, ds);
  err = select(within, err, mul_pow2(es, p, p));
  det = select(within, det, mul_pow2(mul_pow2(ds, p, p), p, one));
}

}  // namespace rigidkit
