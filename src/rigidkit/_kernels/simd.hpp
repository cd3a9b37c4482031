// Lanes: the same kernel source runs on one double or on a vector of four.
//
// Kernels that declare `static constexpr bool lanes = true` are written once
// as a template on a number type V, with the operations below in place of
// branches: `select(m, a, b)` instead of `if`, masks instead of bools.  The
// scalar instantiation (V = double, masks = bool) serves single elements and
// loop tails; the vector instantiation (V = Vec, four doubles in a GCC vector
// extension type, masks = four 64-bit integers) lets the compiler emit SIMD
// instructions for four elements at once.  This is the "write once, lanes"
// idea of Eigen's packet math and Google's Highway, in the few operations
// these kernels need.
//
// Invalid lanes: a kernel returns a mask of the lanes whose input was valid.
// The operations on an invalid lane may raise IEEE flags (NaN compared,
// inf − inf), and so may a kernel's first, unscaled attempt on extreme
// input; the loop holds and discards those flags (gufunc.hpp): only the
// masks and the outputs decide which elements are invalid.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#define RK_INLINE inline __attribute__((always_inline))

namespace rigidkit {

typedef double Vec __attribute__((vector_size(32)));
typedef std::int64_t VecMask __attribute__((vector_size(32)));
inline constexpr int kLanes = 4;

// -- masks -------------------------------------------------------------------
RK_INLINE bool mand(bool a, bool b) noexcept { return a && b; }
RK_INLINE bool mor(bool a, bool b) noexcept { return a || b; }
RK_INLINE bool mnot(bool a) noexcept { return !a; }
RK_INLINE VecMask mand(VecMask a, VecMask b) noexcept { return a & b; }
RK_INLINE VecMask mor(VecMask a, VecMask b) noexcept { return a | b; }
RK_INLINE VecMask mnot(VecMask a) noexcept { return ~a; }

RK_INLINE bool all_of(bool m) noexcept { return m; }
RK_INLINE bool all_of(VecMask m) noexcept {
  return (m[0] & m[1] & m[2] & m[3]) != 0;
}

/// Whether every a[0..n) is finite, in every lane, as one branch condition
/// for a short vector (n ≤ 4): x − x is 0 for finite x and NaN for inf and
/// NaN, so the sum of those over the components and lanes is 0 exactly when
/// all are finite; two additions per component and one comparison, cheaper
/// than a mask per component and its reduction for short vectors.  (For 9 or
/// 12 components the chain of dependent additions is slower than the masks:
/// all_of(all_finite(...)); benchmarks/README.md.)
RK_INLINE bool all_finite_all_lanes(const double* a, int n) noexcept {
  double acc = a[0] - a[0];
  for (int i = 1; i < n; ++i) acc += a[i] - a[i];
  return acc == 0.0;
}
RK_INLINE bool all_finite_all_lanes(const Vec* a, int n) noexcept {
  Vec acc = a[0] - a[0];
  for (int i = 1; i < n; ++i) acc += a[i] - a[i];
  return (acc[0] + acc[1]) + (acc[2] + acc[3]) == 0.0;
}

template <class V> struct MaskOf { using type = bool; };
template <> struct MaskOf<Vec> { using type = VecMask; };
template <class V> using Mask = typename MaskOf<V>::type;

/// The mask with every lane true.
template <class V>
RK_INLINE Mask<V> all_lanes() noexcept {
  if constexpr (sizeof(V) == sizeof(double)) return true;
  else return VecMask{} - 1;
}

RK_INLINE bool mselect(bool m, bool a, bool b) noexcept { return m ? a : b; }
RK_INLINE VecMask mselect(VecMask m, VecMask a, VecMask b) noexcept { return m ? a : b; }

// -- arithmetic the vector type lacks -----------------------------------------
RK_INLINE double select(bool m, double a, double b) noexcept { return m ? a : b; }
RK_INLINE Vec select(VecMask m, Vec a, Vec b) noexcept { return m ? a : b; }

RK_INLINE double vsqrt(double x) noexcept { return std::sqrt(x); }
RK_INLINE Vec vsqrt(Vec x) noexcept {
  Vec r;
  for (int l = 0; l < kLanes; ++l) r[l] = __builtin_sqrt(x[l]);
  return r;
}

RK_INLINE double vabs(double x) noexcept { return std::fabs(x); }
RK_INLINE Vec vabs(Vec x) noexcept {
  const VecMask magnitude = {INT64_MAX, INT64_MAX, INT64_MAX, INT64_MAX};
  return (Vec)((VecMask)x & magnitude);
}

/// Larger of two numbers (no NaN rules: std::fmax would call libm).
RK_INLINE double vmax(double a, double b) noexcept { return a > b ? a : b; }
RK_INLINE Vec vmax(Vec a, Vec b) noexcept { return a > b ? a : b; }

/// Finite: |x| ≤ max (false for NaN and ±inf).
RK_INLINE bool vfinite(double x) noexcept { return std::isfinite(x); }
RK_INLINE VecMask vfinite(Vec x) noexcept { return vabs(x) <= std::numeric_limits<double>::max(); }

/// The power of two 2^⌊log2 m⌋ of a positive normal m, from its exponent bits.
RK_INLINE double pow2_floor(double m) noexcept {
  std::uint64_t b;
  std::memcpy(&b, &m, sizeof b);
  b &= 0x7FF0000000000000ull;
  double r;
  std::memcpy(&r, &b, sizeof r);
  return r;
}
RK_INLINE Vec pow2_floor(Vec m) noexcept {
  const VecMask exponent = {0x7FF0000000000000ll, 0x7FF0000000000000ll, 0x7FF0000000000000ll,
                            0x7FF0000000000000ll};
  return (Vec)((VecMask)m & exponent);
}

template <class V>
RK_INLINE V splat(double x) noexcept {
  return V{} + x;
}

}  // namespace rigidkit
