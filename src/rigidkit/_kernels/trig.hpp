// sin and cos for lanes: one algorithm for a double and for a Vec, so that a
// kernel gives bitwise the same result for an element whatever its position
// in a batch.  The method is fdlibm's (FreeBSD msun k_sin.c, k_cos.c and
// e_rem_pio2.c, Sun Microsystems 1993): Cody–Waite reduction by π/2 with a
// four-part constant, then minimax polynomials on [−π/4, π/4], each within
// 2^-58 of the function, on the reduced argument in double-double (r + y,
// as fdlibm), which gives results within 0.8 ulp (0.794 measured against
// mpmath over 1.2e7 inputs by benchmarks/measure_trig_ulp.py, checked by
// tests/test_trig.py; glibc's: 0.52; with r rounded to one double, 2.35).
// Lanes with |x| ≥ 2^19 (where q·π/2 would need more bits) or non-finite x
// take libm.
#pragma once

#include <cmath>
#include <cstring>
#include <type_traits>

#include "numerics.hpp"
#include "simd.hpp"

namespace rigidkit {

namespace trig_detail {
// π/2 = PIO2_1 + PIO2_2 + PIO2_3 + PIO2_3T to about 2^-150: the first three
// have 33 significant bits, so their products with |q| < 2^20 are exact, and
// each subtraction is exact or rounds once at the size of the result.  The
// tail matters: x = fl(π/2) leaves r ≈ 6.1e-17, of which 8.5e-32 is 6 ulp.
inline constexpr double kTwoOverPi = 6.36619772367581382433e-01;
inline constexpr double kPio2_1 = 1.57079632673412561417e+00;
inline constexpr double kPio2_2 = 6.07710050630396597660e-11;
inline constexpr double kPio2_3 = 2.02226624871116645580e-21;
inline constexpr double kPio2_3t = 8.47842766036889956997e-32;
inline constexpr double kRoundMagic = 0x1.8p52;  // x + magic − magic = rint(x) for |x| < 2^51
inline constexpr double kMaxReduced = 0x1p19;

inline constexpr double S1 = -1.66666666666666324348e-01, S2 = 8.33333333332248946124e-03,
                        S3 = -1.98412698298579493134e-04, S4 = 2.75573137070700676789e-06,
                        S5 = -2.50507602534068634195e-08, S6 = 1.58969099521155010221e-10;
inline constexpr double C1 = 4.16666666666666019037e-02, C2 = -1.38888888888741095749e-03,
                        C3 = 2.48015872894767294178e-05, C4 = -2.75573143513906633035e-07,
                        C5 = 2.08757232129817482790e-09, C6 = -1.13596475577881948265e-11;

/// sin and cos of r + y on |r| ≤ π/4, |y| ≤ ulp(r)/2 (k_sin.c and k_cos.c
/// with their tail y: sin(r + y) ≈ sin r + y·cos r, cos(r + y) ≈ cos r − y·r).
template <class V>
RK_INLINE void kernel_sincos(V r, V y, V& s, V& c) noexcept {
  const V z = r * r, w = z * z;
  const V ps = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
  const V v = z * r;
  s = r - ((z * (0.5 * y - v * ps) - y) - v * S1);
  const V pc = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
  const V hz = 0.5 * z;
  const V one_minus_hz = 1.0 - hz;
  c = one_minus_hz + (((1.0 - one_minus_hz) - hz) + (z * pc - r * y));  // 1 − z/2 rounded, its error added back
}

RK_INLINE double quadrant_bits(double t) noexcept {
  std::uint64_t b;
  std::memcpy(&b, &t, sizeof b);
  return double(b & 3u);
}
RK_INLINE Vec quadrant_bits(Vec t) noexcept {
  const VecMask three = {3, 3, 3, 3};
  const VecMask q = (VecMask)t & three;
  return Vec{double(q[0]), double(q[1]), double(q[2]), double(q[3])};
}
}  // namespace trig_detail

/// sin x and cos x.  Each lane's result depends on its own x only (a lane
/// that needs libm gets it without changing the others), so batching never
/// changes a result.
template <class V>
RK_INLINE void vsincos(V x, V& s, V& c) noexcept {
  using namespace trig_detail;
  const Mask<V> reducible = vabs(x) < kMaxReduced;  // false for NaN and ±inf too
  const V xr = select(reducible, x, splat<V>(0.0));
  const V t = xr * kTwoOverPi + kRoundMagic;
  const V q = t - kRoundMagic;  // the nearest multiple of π/2, as an integer-valued double
  // x − q·π/2 in double-double: q·P1, q·P2, q·P3 are exact (33-bit parts,
  // |q| < 2^20), xr − q·P1 is exact (Sterbenz: xr/(q·P1) ∈ [1/2, 3/2] for
  // q ≠ 0), and the two further subtractions are TwoSums whose errors go to
  // the tail with q·P3t.  A single rounded r (three roundings) cost 2.35 ulp.
  const V r1 = xr - q * kPio2_1;
  V r2, e2, r3, e3;
  two_sum(r1, 0.0 - q * kPio2_2, r2, e2);
  two_sum(r2, 0.0 - q * kPio2_3, r3, e3);
  const V tail = (e2 + e3) - q * kPio2_3t;
  const V r = r3 + tail;
  const V y = tail - (r - r3);  // r + y = r3 + tail exactly (|r3| ≥ |tail|)
  V sr, cr;
  kernel_sincos(r, y, sr, cr);
  const V n = quadrant_bits(t);  // q mod 4 (the low bits of t hold q + 2^51)
  const Mask<V> odd = mor(n == 1.0, n == 3.0);
  const Mask<V> neg_s = n >= 2.0, neg_c = mor(n == 1.0, n == 2.0);
  const V s0 = select(odd, cr, sr), c0 = select(odd, sr, cr);
  s = select(neg_s, 0.0 - s0, s0);
  c = select(neg_c, 0.0 - c0, c0);
  if (!all_of(reducible)) {  // rare: a huge or non-finite lane takes libm
    if constexpr (std::is_same_v<V, double>) {
      s = std::sin(x);
      c = std::cos(x);
    } else {
      for (int l = 0; l < kLanes; ++l)
        if (!reducible[l]) {
          s[l] = std::sin(x[l]);
          c[l] = std::cos(x[l]);
        }
    }
  }
}


namespace trig_detail {
// atan on [0, ∞) after fdlibm's s_atan.c: reduce t to |x| ≤ 7/16 around
// atan(0.5), atan(1), atan(1.5) or π/2 (hi + lo parts), then an odd minimax
// polynomial of degree 23.
inline constexpr double kAtanHi[4] = {4.63647609000806093515e-01, 7.85398163397448278999e-01,
                                      9.82793723247329054082e-01, 1.57079632679489655800e+00};
inline constexpr double kAtanLo[4] = {2.26987774529616870924e-17, 3.06161699786838301793e-17,
                                      1.39033110312309984516e-17, 6.12323399573676603587e-17};
inline constexpr double aT[11] = {3.33333333333329318027e-01,  -1.99999999998764832476e-01,
                                  1.42857142725034663711e-01,  -1.11111104054623557880e-01,
                                  9.09088713343650656196e-02,  -7.69187620504482999495e-02,
                                  6.66107313738753120669e-02,  -5.83357013379057348645e-02,
                                  4.97687799461593236017e-02,  -3.65315727442169155270e-02,
                                  1.62858201153657823623e-02};
}  // namespace trig_detail

/// atan2(y, x) for y ≥ 0, x ≥ 0 (not both 0), the first quadrant, which is all
/// the angle of a canonical quaternion needs: θ/2 = atan2(|ε|, η).  The ratio
/// t = y/x is reduced as in fdlibm's atan with a single division, within
/// 1.5 ulp (the division's rounding is not compensated; measured against
/// mpmath over 1.2e7 pairs by benchmarks/measure_trig_ulp.py); x = 0 gives
/// π/2 (through t = y/tiny, far beyond the last breakpoint).
template <class V>
RK_INLINE V vatan2_q1(V y, V x) noexcept {
  using namespace trig_detail;
  // Both below 2^-500 (subnormal ones included) are scaled up by 2^600,
  // exactly: the floor 2^-1000 that turns x = 0 into π/2 would otherwise
  // replace a tiny nonzero x too (atan2(1e-310, 3e-310) gave 1e-9).
  const V k = select(vmax(x, y) < 0x1p-500, splat<V>(0x1p600), splat<V>(1.0));
  const V t = (y * k) / vmax(x * k, splat<V>(0x1p-1000));
  const Mask<V> r0 = t < 0.4375, r1 = t < 0.6875, r2 = t < 1.1875, r3 = t < 2.4375;
  // id = −1 (none), 0, 1, 2, 3: xr = (2t − 1)/(2 + t), (t − 1)/(t + 1), (t − 1.5)/(1 + 1.5t), −1/t
  const V num = select(r0, t, select(r1, 2.0 * t - 1.0, select(r2, t - 1.0, select(r3, t - 1.5, splat<V>(-1.0)))));
  const V den = select(r0, splat<V>(1.0), select(r1, 2.0 + t, select(r2, t + 1.0, select(r3, 1.0 + 1.5 * t, t))));
  const V xr = num / den;
  const V z = xr * xr, w = z * z;
  const V s1 = z * (aT[0] + w * (aT[2] + w * (aT[4] + w * (aT[6] + w * (aT[8] + w * aT[10])))));
  const V s2 = w * (aT[1] + w * (aT[3] + w * (aT[5] + w * (aT[7] + w * aT[9]))));
  const V small = xr - xr * (s1 + s2);
  const V hi = select(r1, splat<V>(kAtanHi[0]), select(r2, splat<V>(kAtanHi[1]), select(r3, splat<V>(kAtanHi[2]), splat<V>(kAtanHi[3]))));
  const V lo = select(r1, splat<V>(kAtanLo[0]), select(r2, splat<V>(kAtanLo[1]), select(r3, splat<V>(kAtanLo[2]), splat<V>(kAtanLo[3]))));
  const V reduced = hi - ((xr * (s1 + s2) - lo) - xr);
  return select(r0, small, reduced);
}

namespace trig_detail {
// π/2 and π in two parts (fl(x) and fl(x − fl(x))).
inline constexpr double kPio2Hi = 1.57079632679489655800e+00, kPio2Lo = 6.12323399573676603587e-17;
inline constexpr double kPiHi = 3.14159265358979311600e+00, kPiLo = 1.22464679914735317720e-16;
// (two_prod and two_sum: numerics.hpp.)

}  // namespace trig_detail

/// atan2(y, x) for finite (y, x), within 0.58 ulp (glibc's: 0.52; 0.574
/// measured by benchmarks/measure_trig_ulp.py against long double atan2l and
/// mpmath on 1.2e7 pairs: uniform, on the unit circle, near the axes, near
/// the diagonals, near the breakpoints, over 2^±60, near the −π cut, tiny and
/// huge; tests/test_trig.py checks the same regimes at a few thousand): the
/// same algorithm for a double and for a Vec, so a lane gives the bits of the
/// scalar call.  t = min(|x|, |y|) / max(|x|, |y|) ∈ [0, 1] with its division
/// remainder (t + t_lo exact to ~2^-106), fdlibm's reduction of atan t (t for
/// t < 1/4, else (2t − 1)/(2 + t) below 11/16 and (t − 1)/(t + 1) above; the
/// polynomial's own error at fdlibm's first breakpoint 7/16 cost 0.67 ulp),
/// with the remainder of that division too, and the
/// quadrant placed as A + s·atan t (A ∈ {0, π/2, π}, s = ±1) in double-double
/// until one final rounding: A + s·hi_k and its sum with s·xr are exact
/// (TwoSum), the polynomial part and both remainders go into the tail.
/// (0, 0) gives 0 (x ≥ 0) or π (x < 0).  Signed zeros are not IEEE's: y = −0
/// reads as y ≥ 0 and x = −0 as x ≥ 0 (callers make −π and −0 canonical).
template <class V>
RK_INLINE V vatan2(V y, V x) noexcept {
  using namespace trig_detail;
  const V ay = vabs(y), ax = vabs(x);
  const Mask<V> swap = ay > ax;
  // two_prod is exact for factors within 2^±400 only (beyond 2^±500 it gave
  // NaN or ~1e15 ulp): num and den are scaled by the same power of two,
  // exactly, so that den ∈ [2^-374, 2^400] (or 0) and t is unchanged.
  const V den0 = select(swap, ay, ax);
  const V k = select(den0 > 0x1p300, splat<V>(0x1p-700), select(den0 < 0x1p-300, splat<V>(0x1p700), splat<V>(1.0)));
  const V num = select(swap, ax, ay) * k;  // subnormal only if t < 2^-622
  const V den = vmax(den0 * k, splat<V>(0x1p-1000));  // the floor: (0, 0) gives t = 0
  const V t = num / den;
  V p, pe;
  two_prod(t, den, p, pe);
  // num − p exact (Sterbenz).  For t < 2^-500 the product t·den may underflow
  // (and num may have lost bits): there atan t = t, correctly rounded by the
  // division, and the remainder is dropped.
  const V t_lo = select(t < 0x1p-500, splat<V>(0.0), ((num - p) - pe) / den);
  const Mask<V> r0 = t < 0.25, r1 = t < 0.6875;
  const V c = select(r1, splat<V>(2.0), splat<V>(1.0));
  const V num2 = select(r0, t, select(r1, 2.0 * t - 1.0, t - 1.0));  // exact (Sterbenz)
  const V dh = select(r0, splat<V>(1.0), c + t);
  const V dl = select(r0, splat<V>(0.0), t - (dh - c));  // c + t = dh + dl exactly (c ≥ t)
  const V xr = num2 / dh;
  V q, qe;
  two_prod(xr, dh, q, qe);
  const V xr_lo = (((num2 - q) - qe) - xr * dl) / dh;
  const V z = xr * xr, w = z * z;
  const V s1 = z * (aT[0] + w * (aT[2] + w * (aT[4] + w * (aT[6] + w * (aT[8] + w * aT[10])))));
  const V s2 = w * (aT[1] + w * (aT[3] + w * (aT[5] + w * (aT[7] + w * aT[9]))));
  // atan t = hk + lk + xr − xr (s1 + s2) + xr_lo/(1 + z) + t_lo/(1 + t²)
  const V tail = (xr_lo - xr_lo * z + t_lo / (1.0 + t * t)) - xr * (s1 + s2);
  const V hk = select(r0, splat<V>(0.0), select(r1, splat<V>(kAtanHi[0]), splat<V>(kAtanHi[1])));
  const V lk = select(r0, splat<V>(0.0), select(r1, splat<V>(kAtanLo[0]), splat<V>(kAtanLo[1])));
  const Mask<V> neg_x = x < 0.0;
  // A + s·atan t: (A, s) = (0, 1), (π/2, −1) swapped, (π, −1) for x < 0, (π/2, 1) both.
  const V ah = select(swap, splat<V>(kPio2Hi), select(neg_x, splat<V>(kPiHi), splat<V>(0.0)));
  const V al = select(swap, splat<V>(kPio2Lo), select(neg_x, splat<V>(kPiLo), splat<V>(0.0)));
  const Mask<V> minus = mselect(swap, mnot(neg_x), neg_x);
  const V sg = select(minus, splat<V>(-1.0), splat<V>(1.0));
  V ch, ce;
  two_sum(ah, sg * hk, ch, ce);
  V sh, se;
  two_sum(ch, sg * xr, sh, se);
  const V r = sh + (se + ((ce + (al + sg * lk)) + sg * tail));
  return select(y < 0.0, 0.0 - r, r);
}

}  // namespace rigidkit
