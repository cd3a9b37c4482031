// Unit quaternions, Hamilton convention, scalar first: q = (w, x, y, z) is the
// lecture's Q = {η, ε}.  Every function that reads a quaternion as a rotation
// accepts any finite non-zero q and uses q/|q|; a zero or non-finite q is
// invalid (the kernel returns false).
#pragma once

#include <cmath>

#include "matrix.hpp"
#include "numerics.hpp"

namespace rigidkit {

/// |q|² of a finite q scaled to unit scale (scaled_norm2): the scaled copy in
/// qs; zero for q = 0.
template <class T>
inline T quat_norm2(const T q[4], T qs[4]) noexcept {
  T scale;
  return scaled_norm2(q, 4, qs, scale);
}

/// R(η, ε) of the lecture for q/|q|, written as 1 − 2(y² + z²), ... with the
/// factor 2/|q|² folded in, which normalises without a square root.
template <class T>
inline bool matrix_from_quat(const T q_in[4], T R[9]) noexcept {
  if (!all_finite(q_in, 4)) return false;
  T q[4];
  const T n2 = quat_norm2(q_in, q);
  if (n2 == T(0)) return false;
  const T s = T(2) / n2;
  const T w = q[0], x = q[1], y = q[2], z = q[3];
  const T xs = x * s, ys = y * s, zs = z * s;
  const T wx = w * xs, wy = w * ys, wz = w * zs;
  const T xx = x * xs, xy = x * ys, xz = x * zs;
  const T yy = y * ys, yz = y * zs, zz = z * zs;
  R[0] = T(1) - (yy + zz); R[1] = xy - wz;           R[2] = xz + wy;
  R[3] = xy + wz;          R[4] = T(1) - (xx + zz);  R[5] = yz - wx;
  R[6] = xz - wy;          R[7] = yz + wx;           R[8] = T(1) - (xx + yy);
  return true;
}

/// Quaternion of a rotation matrix by Shepperd's largest-pivot method
/// (S. W. Shepperd, "Quaternion from rotation matrix", J. Guidance and Control
/// 1(3), 1978): of 4w², 4x², 4y², 4z² (= 1 + tr R, 1 + R00 − R11 − R22, ...)
/// pivot on the largest, which is ≥ 1, so the result is well conditioned for
/// every rotation, θ = π included.  The input must pass is_rotation(R, tol).  The result is
/// normalised and canonical (w ≥ 0).
template <class T>
inline bool quat_from_matrix(const T R[9], T tol, T q[4]) noexcept {
  if (!is_rotation(R, tol)) return false;
  // M = 4 q qᵀ (w, x, y, z order), every entry a sum or difference of
  // entries of R; its diagonal holds 4w², 4x², 4y², 4z².
  const T M[4][4] = {
      {T(1) + ((R[0] + R[4]) + R[8]), R[7] - R[5], R[2] - R[6], R[3] - R[1]},
      {R[7] - R[5], ((T(1) + R[0]) - R[4]) - R[8], R[1] + R[3], R[2] + R[6]},
      {R[2] - R[6], R[1] + R[3], ((T(1) + R[4]) - R[0]) - R[8], R[5] + R[7]},
      {R[3] - R[1], R[2] + R[6], R[5] + R[7], ((T(1) + R[8]) - R[0]) - R[4]},
  };
  // The pivot: the largest diagonal entry, chosen without branches (random
  // rotations make any branch unpredictable).  Row k of M is 4 q_k q, so q is
  // that row normalised; its norm is 4|q_k| ≥ 2, and normalising the row
  // directly makes the result unit to rounding even for input that is
  // orthonormal only to within tol, with one square root and one division.
  int k = 0;
  for (int i = 1; i < 4; ++i) k = M[i][i] > M[k][k] ? i : k;
  const T* row = M[k];
  const T inv = T(1) / std::sqrt(row[0] * row[0] + row[1] * row[1] + row[2] * row[2] + row[3] * row[3]);
  for (int j = 0; j < 4; ++j) q[j] = row[j] * inv;
  canonicalize_quat(q);
  return true;
}

/// Hamilton product p ⊗ q (the lecture's Q1 * Q2), normalised: for unit inputs
/// the normalisation only removes rounding; for others it is (p/|p|) ⊗ (q/|q|),
/// because |p ⊗ q| = |p| |q|.
template <class T>
inline void hamilton(const T p[4], const T q[4], T r[4]) noexcept {
  r[0] = p[0] * q[0] - p[1] * q[1] - p[2] * q[2] - p[3] * q[3];  // η1η2 − ε1ᵀε2
  r[1] = p[0] * q[1] + p[1] * q[0] + p[2] * q[3] - p[3] * q[2];  // η1ε2 + η2ε1 + ε1×ε2
  r[2] = p[0] * q[2] - p[1] * q[3] + p[2] * q[0] + p[3] * q[1];
  r[3] = p[0] * q[3] + p[1] * q[2] - p[2] * q[1] + p[3] * q[0];
}

template <class T>
inline bool quat_mul(const T p_in[4], const T q_in[4], T r[4]) noexcept {
  if (!all_finite(p_in, 4) || !all_finite(q_in, 4)) return false;
  T p[4], q[4], sp, sq;
  // Both operands at unit scale first, so that the product neither overflows
  // nor underflows; |p ⊗ q| = |p||q| is then in [1/4, 64].
  if (scaled_norm2(p_in, 4, p, sp) == T(0) || scaled_norm2(q_in, 4, q, sq) == T(0)) return false;
  hamilton(p, q, r);
  return normalize(r, 4, r);
}

/// q* = (w, −x, −y, −z), exact.
template <class T>
inline bool quat_conj(const T q[4], T c[4]) noexcept {
  if (!all_finite(q, 4)) return false;
  if (q[0] == T(0) && q[1] == T(0) && q[2] == T(0) && q[3] == T(0)) return false;
  c[0] = q[0]; c[1] = -q[1]; c[2] = -q[2]; c[3] = -q[3];
  return true;
}

/// q⁻¹ = q*/|q|² (q⁻¹ ⊗ q = 1); for a unit q this is q*.
template <class T>
inline bool quat_inv(const T q_in[4], T c[4]) noexcept {
  if (!all_finite(q_in, 4)) return false;
  T q[4], scale;
  const T n2 = scaled_norm2(q_in, 4, q, scale);
  if (n2 == T(0)) return false;
  const T f = T(1) / (n2 * scale);  // q_in = scale·q: q_in⁻¹ = q*/(scale |q|²)
  c[0] = q[0] * f; c[1] = -q[1] * f; c[2] = -q[2] * f; c[3] = -q[3] * f;
  return all_finite(c, 4);  // false only when 1/|q| overflows
}

/// q/|q| with the sign kept.
template <class T>
inline bool quat_normalize(const T q[4], T u[4]) noexcept {
  return all_finite(q, 4) && normalize(q, 4, u);
}

/// q/|q| with the canonical sign (w > 0; at w = 0 the first non-zero of x, y, z).
template <class T>
inline bool quat_canonical(const T q[4], T u[4]) noexcept {
  if (!quat_normalize(q, u)) return false;
  canonicalize_quat(u);
  return true;
}

/// v' = R(q) v without forming R: with t = (2/|q|²)(ε × v),
/// v' = v + η t + ε × t  (= v + 2η ε×v + 2 ε×(ε×v) for a unit q).
template <class T>
inline bool quat_apply(const T q_in[4], const T v[3], T out[3]) noexcept {
  if (!all_finite(q_in, 4) || !all_finite(v, 3)) return false;
  T q[4];
  const T n2 = quat_norm2(q_in, q);
  if (n2 == T(0)) return false;
  const T s = T(2) / n2;
  const T w = q[0], x = q[1], y = q[2], z = q[3];
  const T t0 = s * (y * v[2] - z * v[1]);
  const T t1 = s * (z * v[0] - x * v[2]);
  const T t2 = s * (x * v[1] - y * v[0]);
  out[0] = v[0] + (w * t0 + (y * t2 - z * t1));
  out[1] = v[1] + (w * t1 + (z * t0 - x * t2));
  out[2] = v[2] + (w * t2 + (x * t1 - y * t0));
  return true;
}

/// Q = {cos θ/2, sin θ/2 r} for the unit axis r = axis/|axis|, canonical
/// (w ≥ 0: θ and θ − 2π give the same rotation).  A zero axis is allowed only
/// with θ = 0 (the identity); with any other angle it is invalid.
template <class T>
inline bool quat_from_axis_angle(T theta, const T axis[3], T q[4]) noexcept {
  if (!std::isfinite(theta) || !all_finite(axis, 3)) return false;
  T r[3];
  if (!normalize(axis, 3, r)) {
    if (theta != T(0)) return false;
    q[0] = T(1); q[1] = q[2] = q[3] = T(0);
    return true;
  }
  const T h = T(0.5) * theta;  // exact
  const T s = std::sin(h);
  q[0] = std::cos(h);
  q[1] = s * r[0]; q[2] = s * r[1]; q[3] = s * r[2];
  canonicalize_quat(q);
  return true;
}

}  // namespace rigidkit
