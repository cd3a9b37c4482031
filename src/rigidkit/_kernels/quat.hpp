// Unit quaternions, Hamilton convention, scalar first: q = (w, x, y, z) is the
// lecture's Q = {η, ε}.  Every function that reads a quaternion as a rotation
// accepts any finite non-zero q and uses q/|q|; a zero or non-finite q is
// invalid (the kernel's mask is false).
//
// The hot kernels are templates on V, a double or a Vec of lanes (simd.hpp):
// branch-free, with select() where a scalar kernel would branch.
#pragma once

#include <cmath>

#include "coords.hpp"
#include "matrix.hpp"
#include "numerics.hpp"
#include "trig.hpp"

namespace rigidkit {

/// R(η, ε) of the lecture for q/|q|, in the homogeneous form that needs no
/// square root: R_00 = ((w² + x²) − (y² + z²))/|q|², R_01 = (xy − wz)/h,
/// ... with h = |q|²/2 (exact).  Each entry is its numerator (the products
/// and one sum, rounded as written) divided once: near θ = π (w ≈ 0) the
/// form 1 − 2(y² + z²)/|q|² would round a product of size up to 2 and then
/// its difference from 1, and a product by a rounded reciprocal 2/|q|²
/// would add its rounding to every entry.  Dividing also makes the
/// quaternions of multiples of 90° exact however they were rounded: their
/// non-zero components come in equal magnitudes (sincos_deg gives
/// sin 45° = cos 45°), so each numerator is 0, ±h or ±|q|² exactly (sums of
/// equal products are exact) and its quotient is 0 or ±1; with a reciprocal,
/// fl(2/|q|²)·h need not be 1.  Against long double on 20000 quaternions per
/// regime (unit, and scaled by 10^±3) the worst entry is 1.9 eps
/// (benchmarks/measure_axis_angle.py; 2.0 with the product by 2/|q|², 4.1
/// with 1 − (yy + zz)).  Nine divisions per element instead of one: for
/// N = 1e6 no drop is visible against the loop's memory traffic (timings in
/// the commit log).
template <class V>
RK_INLINE Mask<V> matrix_from_quat(const V q_in[4], V R[9]) noexcept {
  Mask<V> ok = all_finite(q_in, 4);
  V q[4], scale;
  const V n2 = scaled_norm2(q_in, 4, q, scale);
  ok = mand(ok, n2 > 0.0);
  const V n = select(ok, n2, splat<V>(1.0));
  const V h = 0.5 * n;
  const V w = q[0], x = q[1], y = q[2], z = q[3];
  const V wx = w * x, wy = w * y, wz = w * z;
  const V xy = x * y, xz = x * z, yz = y * z;
  const V ww = w * w, xx = x * x, yy = y * y, zz = z * z;
  R[0] = ((ww + xx) - (yy + zz)) / n; R[1] = (xy - wz) / h; R[2] = (xz + wy) / h;
  R[3] = (xy + wz) / h; R[4] = ((ww + yy) - (xx + zz)) / n; R[5] = (yz - wx) / h;
  R[6] = (xz - wy) / h; R[7] = (yz + wx) / h; R[8] = ((ww + zz) - (xx + yy)) / n;
  return ok;
}

/// Quaternion of a rotation matrix by Shepperd's largest-pivot method
/// (S. W. Shepperd, "Quaternion from rotation matrix", J. Guidance and Control
/// 1(3), 1978): of 4w², 4x², 4y², 4z² (= 1 + tr R, 1 + R00 − R11 − R22, ...)
/// pivot on the largest, which is ≥ 1, so the result is well conditioned for
/// every rotation, θ = π included.  The input must pass is_rotation(R, tol).
/// The result is normalised and canonical (w ≥ 0).
template <class V>
RK_INLINE Mask<V> quat_from_matrix(const V R[9], V tol, V q[4]) noexcept {
  const Mask<V> ok = is_rotation(R, tol);
  // M = 4 q qᵀ (w, x, y, z order), every entry a sum or difference of
  // entries of R; its diagonal holds 4w², 4x², 4y², 4z².
  const V d0 = 1.0 + ((R[0] + R[4]) + R[8]), d1 = ((1.0 + R[0]) - R[4]) - R[8];
  const V d2 = ((1.0 + R[4]) - R[0]) - R[8], d3 = ((1.0 + R[8]) - R[0]) - R[4];
  const V wx = R[7] - R[5], wy = R[2] - R[6], wz = R[3] - R[1];
  const V xy = R[1] + R[3], xz = R[2] + R[6], yz = R[5] + R[7];
  // The pivot row k (the first largest diagonal entry), by masks: row k of M
  // is 4 q_k q, so q is that row normalised; its norm 4|q_k| ≥ 2 leaves the
  // division well conditioned, and normalising the row directly makes the
  // result unit to rounding even for input orthonormal only to within tol.
  const Mask<V> k0 = mand(mand(d0 >= d1, d0 >= d2), d0 >= d3);
  const Mask<V> k1 = mand(mnot(k0), mand(d1 >= d2, d1 >= d3));
  const Mask<V> k2 = mand(mnot(mor(k0, k1)), d2 >= d3);
  const V row[4] = {
      select(k0, d0, select(k1, wx, select(k2, wy, wz))),
      select(k0, wx, select(k1, d1, select(k2, xy, xz))),
      select(k0, wy, select(k1, xy, select(k2, d2, yz))),
      select(k0, wz, select(k1, xz, select(k2, yz, d3))),
  };
  const V n2 = row[0] * row[0] + row[1] * row[1] + row[2] * row[2] + row[3] * row[3];
  const V inv = 1.0 / vsqrt(select(ok, n2, splat<V>(1.0)));
  for (int j = 0; j < 4; ++j) q[j] = row[j] * inv;
  canonicalize_quat(q);
  return ok;
}

/// Hamilton product p ⊗ q (the lecture's Q1 * Q2).  The vector part is
/// summed in pairs, (η1ε2 + η2ε1) + ε1×ε2 component by component, so that the
/// terms that cancel for q* ⊗ q and q ⊗ q* (p = (w, −ε) against q = (w, ε):
/// w x + (−x) w, and (−y) z − (−z) y) cancel exactly, each pair rounding to
/// exactly 0: the vector part of q* ⊗ q is exactly zero for every q (summed
/// left to right it was up to 5.6e-17 for unit q).
template <class V>
RK_INLINE void hamilton(const V p[4], const V q[4], V r[4]) noexcept {
  r[0] = p[0] * q[0] - p[1] * q[1] - p[2] * q[2] - p[3] * q[3];  // η1η2 − ε1ᵀε2
  r[1] = (p[0] * q[1] + p[1] * q[0]) + (p[2] * q[3] - p[3] * q[2]);  // (η1ε2 + η2ε1) + ε1×ε2
  r[2] = (p[0] * q[2] + p[2] * q[0]) + (p[3] * q[1] - p[1] * q[3]);
  r[3] = (p[0] * q[3] + p[3] * q[0]) + (p[1] * q[2] - p[2] * q[1]);
}

/// p ⊗ q normalised: for unit inputs the normalisation only removes rounding;
/// for others it is (p/|p|) ⊗ (q/|q|), because |p ⊗ q| = |p| |q|.
template <class V>
RK_INLINE Mask<V> quat_mul(const V p_in[4], const V q_in[4], V r[4]) noexcept {
  Mask<V> ok = mand(all_finite(p_in, 4), all_finite(q_in, 4));
  // Both operands at unit scale first, so that the product neither overflows
  // nor underflows; |p ⊗ q| = |p||q| is then in [1/4, 16].
  V p[4], q[4], sp, sq;
  const V np = scaled_norm2(p_in, 4, p, sp), nq = scaled_norm2(q_in, 4, q, sq);
  ok = mand(ok, mand(np > 0.0, nq > 0.0));
  hamilton(p, q, r);
  const V n2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2] + r[3] * r[3];
  const V inv = 1.0 / vsqrt(select(ok, n2, splat<V>(1.0)));
  for (int i = 0; i < 4; ++i) r[i] *= inv;
  return ok;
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
  // q_in = scale·q: q_in⁻¹ = q*/(scale |q|²), the power of two divided out
  // last (exact but where the result is subnormal): 1/(|q|² scale) itself
  // would overflow for |q| near 1e308, whose inverse is a fine subnormal.
  const T f = T(1) / n2;
  c[0] = (q[0] * f) / scale; c[1] = (-q[1] * f) / scale; c[2] = (-q[2] * f) / scale; c[3] = (-q[3] * f) / scale;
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

/// v' = R(q) v through the matrix: R(q/|q|) as matrix_from_quat forms it
/// (each entry's numerator divided once by |q|² or |q|²/2), then R v
/// (mat_apply_scaled: the plain product, and where it overflowed the
/// product of v brought to unit scale by a power of two, rescaled once, so
/// that |v| near the largest double gives its image, not inf − inf, and
/// inf only where the image overflows).  Through the matrix because the
/// form without it, v + η t + ε × t with t = (2/|q|²)(ε × v), rounds t and
/// then adds terms up to 2|t| to v, over the 4-eps budget near π
/// (benchmarks/README.md, "Kernel design measurements").
template <class V>
RK_INLINE Mask<V> quat_apply(const V q_in[4], const V v_in[3], V out[3]) noexcept {
  V R[9];
  const Mask<V> ok = mand(matrix_from_quat(q_in, R), all_finite(v_in, 3));
  return mand(ok, mat_apply_scaled(R, v_in, out));  // false where the image overflows
}

/// Q = {cos θ/2, sin θ/2 r} for the unit axis r = axis/|axis|, canonical
/// (w ≥ 0: θ and θ − 2π give the same rotation).  A zero axis is allowed only
/// with θ = 0 (the identity); with any other angle it is invalid.  In
/// degrees (Degrees) sincos_deg of θ/2: w = 0 exactly at 180°, w = |ε| at 90°.
/// In radians a lane kernel: sin and cos of θ/2 by the lane vsincos (within
/// 0.8 ulp; each lane's result its own, so a batch gives a single element's
/// bits); degrees run on one double (the scalar body).
template <bool Degrees = false, class V>
RK_INLINE Mask<V> quat_from_axis_angle(V theta, const V axis[3], V q[4]) noexcept {
  Mask<V> ok = mand(vfinite(theta), all_finite(axis, 3));
  V r[3];
  const Mask<V> nonzero = normalize(axis, 3, r);
  ok = mand(ok, mor(nonzero, theta == 0.0));  // a zero axis only with θ = 0: the identity
  const V half = 0.5 * select(mand(ok, nonzero), theta, splat<V>(0.0));  // θ/2 exact
  V s, c;
  if constexpr (Degrees) {
    sincos_deg(half, s, c);
  } else {
    vsincos(half, s, c);
  }
  q[0] = select(nonzero, c, splat<V>(1.0));
  for (int i = 0; i < 3; ++i) q[i + 1] = select(nonzero, s * r[i], splat<V>(0.0));
  canonicalize_quat(q);
  return ok;
}

}  // namespace rigidkit

namespace rigidkit {

/// Spherical linear interpolation p ⊗ (p* ⊗ q)^t along the shorter arc
/// (q is replaced by −q when p·q < 0: the same rotation), for any real t
/// (t outside [0, 1] extrapolates).  With r = p* ⊗ q = (cos φ, sin φ u),
/// φ ∈ [0, π/2] from an atan2, r^t = (cos tφ, sin tφ u) is formed as
/// (cos tφ, (sin tφ / |vec r|) vec r), whose factor tends to t as φ → 0 (taken
/// exactly when vec r = 0), so nearby rotations lose nothing to cancellation
/// (Shoemake, "Animating rotation with quaternion curves", SIGGRAPH 1985).
/// The result is unit, its sign continuous in t (not canonicalised).
template <class T>
inline bool quat_slerp(const T p_in[4], const T q_in[4], T t, T out[4]) noexcept {
  if (!std::isfinite(t) || !all_finite(p_in, 4) || !all_finite(q_in, 4)) return false;
  T p[4], q[4];
  if (!normalize(p_in, 4, p) || !normalize(q_in, 4, q)) return false;
  const T d = p[0] * q[0] + p[1] * q[1] + p[2] * q[2] + p[3] * q[3];
  if (d < T(0))
    for (int i = 0; i < 4; ++i) q[i] = T(0) - q[i];
  const T pc[4] = {p[0], -p[1], -p[2], -p[3]};
  T r[4];
  hamilton(pc, q, r);
  T e[3], scale;
  const T n2 = safe_norm2(r + 1, 3, e, scale);
  T rt[4];
  if (n2 == T(0)) {
    rt[0] = T(1); rt[1] = rt[2] = rt[3] = T(0);
  } else {
    const T s = std::sqrt(n2) * scale;  // sin φ = |vec r|
    const T phi = std::atan2(s, r[0]);
    const T f = std::sin(t * phi) / s;
    rt[0] = std::cos(t * phi);
    for (int i = 0; i < 3; ++i) rt[i + 1] = f * r[i + 1];
  }
  hamilton(p, rt, out);
  return normalize(out, 4, out);
}

}  // namespace rigidkit

namespace rigidkit {

/// Modified Rodrigues parameters p = ε/(1 + η) = tan(θ/4) r of the
/// canonical unit quaternion (η ≥ 0, so |p| ≤ 1: the rotation by θ ∈ [0, π],
/// scipy's as_mrp).  q is normalised first (safe_norm2: any finite non-zero
/// norm); then 1 + η ∈ [1, 2] rounds once and each component is one
/// division, so p is within about 2 eps of |p| per component in every regime
/// (identity: p = ε/2 to full relative accuracy; half turn: |p| = 1, the axis
/// of canonicalize_quat).
template <class V>
RK_INLINE Mask<V> mrp_from_quat(const V q_in[4], V p[3]) noexcept {
  V q[4];
  const Mask<V> ok = mand(all_finite(q_in, 4), normalize(q_in, 4, q));
  canonicalize_quat(q);
  const V d = 1.0 / (1.0 + q[0]);
  for (int i = 0; i < 3; ++i) p[i] = q[i + 1] * d;
  return ok;
}

/// The shadow set p_s = −p/|p|² = −ε/(1 − η) = −ε (1 + η)/|ε|² (|p_s| ≥ 1)
/// of the canonical unit quaternion: −(1 + η)/|ε| times the unit axis, the
/// form without the cancellation of 1 − η near the identity.  |ε| is taken
/// at unit scale (safe_norm2, an exact power of two divided out last), so a
/// rotation of 1e-200 rad has its shadow set of norm 4e200 to full accuracy.
/// Invalid (NaN and the flag) at the identity, whose shadow set is at
/// infinity (a rotation of 2π), and where |p_s| overflows.
template <class V>
RK_INLINE Mask<V> shadow_mrp_from_quat(const V q_in[4], V p[3]) noexcept {
  V q[4];
  Mask<V> ok = mand(all_finite(q_in, 4), normalize(q_in, 4, q));
  canonicalize_quat(q);
  V b[3], scale;
  const V n2 = safe_norm2(q + 1, 3, b, scale);  // |ε|² = n2·scale²
  ok = mand(ok, n2 > 0.0);
  const V f = (0.0 - (1.0 + q[0])) / select(n2 > 0.0, n2, splat<V>(1.0));
  for (int i = 0; i < 3; ++i) p[i] = (f * b[i]) / scale;  // scale a power of two: one rounding (or inf)
  return mand(ok, all_finite(p, 3));
}

/// Canonical unit quaternion of modified Rodrigues parameters p (any finite
/// p, either set): q = (1 − |p|², 2p)/(1 + |p|²).  Where |p| > 1 the shadow
/// p' = −p/|p|² (|p'| < 1, the same rotation, q(p') = −q(p)) is used
/// instead, which gives η ≥ 0 directly and never forms |p|² of a huge p:
/// p' = −(b/n2)/scale on p's unit-scaled b (safe_norm2).  Each component is
/// within a few eps absolute (η = (1 − |p|²)/(1 + |p|²) loses relative, not
/// absolute, accuracy near |p| = 1, where η → 0); at |p| = 1 exactly η = 0
/// and canonicalize_quat fixes the sign of the axis.
template <class V>
RK_INLINE Mask<V> quat_from_mrp(const V p_in[3], V q[4]) noexcept {
  const Mask<V> ok = all_finite(p_in, 3);
  V b[3], scale;
  const V n2 = safe_norm2(p_in, 3, b, scale);
  const V m2 = (n2 * scale) * scale;  // |p|²: inf or 0 only far from 1, where that is what is needed
  const Mask<V> big = m2 > 1.0;
  const V ib = 1.0 / select(big, n2, splat<V>(1.0));
  V s[3];
  for (int i = 0; i < 3; ++i) s[i] = select(big, (0.0 - b[i] * ib) / scale, p_in[i]);
  const V s2 = select(big, 1.0 / m2, m2);  // |p'|² = 1/|p|²
  const V d = 1.0 / (1.0 + s2);
  q[0] = (1.0 - s2) * d;
  for (int i = 0; i < 3; ++i) q[i + 1] = (2.0 * s[i]) * d;
  canonicalize_quat(q);
  return ok;
}

/// q^t: the rotation about the canonical axis of q by t·θ, θ ∈ [0, π] the
/// angle of the canonical q (η ≥ 0), i.e. (cos tφ, sin tφ r) with φ = θ/2
/// (scipy's Rotation.__pow__, from_rotvec(t·as_rotvec())).  As slerp's r^t:
/// φ = atan2(|ε|, η), and sin(tφ)/|ε| times ε (→ t ε as ε → 0, exactly
/// (1, 0, 0, 0) at the identity), so small rotations lose nothing to
/// cancellation.  Not canonicalised: continuous in t (w < 0 where tθ > π).
/// The error is about eps·(1 + |t|θ): t·φ rounds once, and an error of the
/// input's angle is multiplied by t (the condition of the problem).
template <class T>
inline bool quat_pow(const T q_in[4], T t, T out[4]) noexcept {
  if (!std::isfinite(t) || !all_finite(q_in, 4)) return false;
  T q[4];
  if (!normalize(q_in, 4, q)) return false;
  canonicalize_quat(q);
  T e[3], scale;
  const T n2 = safe_norm2(q + 1, 3, e, scale);
  if (n2 == T(0)) {
    out[0] = T(1); out[1] = out[2] = out[3] = T(0);
    return true;
  }
  const T s = std::sqrt(n2) * scale;  // sin φ = |ε|
  const T tphi = t * std::atan2(s, q[0]);
  if (!std::isfinite(tphi)) return false;  // |t| beyond the largest double / φ
  const T f = std::sin(tphi) / s;
  out[0] = std::cos(tphi);
  for (int i = 0; i < 3; ++i) out[i + 1] = f * q[i + 1] + T(0);  // + 0: −0 → +0 (t = 0 gives the identity)
  return true;
}

}  // namespace rigidkit
