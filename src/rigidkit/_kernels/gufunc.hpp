// The one strided loop every rigidkit gufunc runs, and the table row that
// registers it.  Modelled on numpy/linalg/umath_linalg.cpp: a declarative
// table of descriptors walked by one init function (module.cpp), loops
// templated on the dtype.
//
// A kernel is a struct with
//   static constexpr int nin, nout;
//   static constexpr Core core[nin + nout];          // core shape of each operand
//   template <class T> static bool run(const T* const* in, T* const* out);
// `run` does the maths on small fixed arrays (row-major, contiguous) and knows
// nothing of strides.  It returns false when its input is invalid (NaN, a zero
// quaternion, not a rotation...): the loop then writes NaN to every output of
// that element and, once the loop is done, raises the IEEE invalid flag, which
// NumPy reports through its error state.  Kernels never raise or print.
#pragma once

#include <cfenv>
#include <cmath>
#include <type_traits>
#include <cstddef>
#include <limits>

#include "numpy_api.hpp"

namespace rigidkit {

/// Core shape of one gufunc operand: rank 0, 1 or 2.
struct Core {
  int d0 = 0, d1 = 0;
  constexpr int rank() const noexcept { return d0 == 0 ? 0 : (d1 == 0 ? 1 : 2); }
  constexpr int size() const noexcept { return d0 == 0 ? 1 : (d1 == 0 ? d0 : d0 * d1); }
};

inline constexpr int kMaxCore = 16;  // largest operand: a 4x4 matrix
inline constexpr int kMaxArgs = 4;

template <class T, class C>
inline void gather(const char* base, Core c, const npy_intp* st, C* dst) noexcept {
  switch (c.rank()) {
    case 0: dst[0] = *reinterpret_cast<const T*>(base); break;
    case 1:
      for (int i = 0; i < c.d0; ++i) dst[i] = *reinterpret_cast<const T*>(base + i * st[0]);
      break;
    default:
      for (int i = 0; i < c.d0; ++i)
        for (int j = 0; j < c.d1; ++j)
          dst[i * c.d1 + j] = *reinterpret_cast<const T*>(base + i * st[0] + j * st[1]);
  }
}

template <class T, class C>
inline void scatter(const C* src, Core c, const npy_intp* st, char* base) noexcept {
  switch (c.rank()) {
    case 0: *reinterpret_cast<T*>(base) = static_cast<T>(src[0]); break;
    case 1:
      for (int i = 0; i < c.d0; ++i) *reinterpret_cast<T*>(base + i * st[0]) = static_cast<T>(src[i]);
      break;
    default:
      for (int i = 0; i < c.d0; ++i)
        for (int j = 0; j < c.d1; ++j)
          *reinterpret_cast<T*>(base + i * st[0] + j * st[1]) = static_cast<T>(src[i * c.d1 + j]);
  }
}

/// The type a kernel computes in for storage type T.  float32 data is computed
/// in double and rounded once on output: the result is within about half a
/// float32 ulp of the exact one, and for these memory-bound loops the wider
/// arithmetic costs nothing measurable.
template <class T> struct Compute { using type = T; };
template <> struct Compute<float> { using type = double; };

/// The strided loop: gather each element's operands into local arrays, run the
/// kernel, scatter the outputs.  Copying through locals keeps the maths free of
/// strides and makes in-place calls safe; for these sizes it costs a few loads.
template <class K, class T>
void loop(char** args, npy_intp const* dims, npy_intp const* steps, void*) noexcept {
  using C = typename Compute<T>::type;
  constexpr int nargs = K::nin + K::nout;
  static_assert(nargs <= kMaxArgs, "too many operands");
  const npy_intp n = dims[0];
  // Core strides follow the outer strides, one per core dimension, operand by operand.
  const npy_intp* core_steps[nargs];
  {
    const npy_intp* s = steps + nargs;
    for (int a = 0; a < nargs; ++a) {
      core_steps[a] = s;
      s += K::core[a].rank();
    }
  }
  C buf[nargs][kMaxCore];
  const C* in[K::nin > 0 ? K::nin : 1];
  C* out[K::nout];
  for (int a = 0; a < K::nin; ++a) in[a] = buf[a];
  for (int a = 0; a < K::nout; ++a) out[a] = buf[K::nin + a];

  bool any_invalid = false;
  for (npy_intp i = 0; i < n; ++i) {
    for (int a = 0; a < K::nin; ++a)
      gather<T>(args[a] + i * steps[a], K::core[a], core_steps[a], buf[a]);
    bool valid = K::template run<C>(in, out);
    if constexpr (!std::is_same_v<T, C>) {
      // A finite result too large for T (1/|q| of a tiny float32 q) is invalid
      // rather than a silent inf.
      for (int a = K::nin; a < nargs; ++a)
        for (int k = 0; k < K::core[a].size(); ++k)
          valid &= !(std::isfinite(buf[a][k]) && std::fabs(buf[a][k]) > C(std::numeric_limits<T>::max()));
    }
    if (!valid) {
      any_invalid = true;
      for (int a = K::nin; a < nargs; ++a)
        for (int k = 0; k < K::core[a].size(); ++k) buf[a][k] = std::numeric_limits<C>::quiet_NaN();
    }
    for (int a = K::nin; a < nargs; ++a)
      scatter<T>(buf[a], K::core[a], core_steps[a], args[a] + i * steps[a]);
  }
  if (any_invalid) std::feraiseexcept(FE_INVALID);
}

/// One row of a family's gufunc table.
struct GufuncDef {
  const char* name;
  const char* signature;
  const char* doc;
  int nin, nout;
  PyUFuncGenericFunction loops[2];  // float32, float64
  char types[2 * kMaxArgs];
};

/// Table row for kernel K: float32 and float64 loops.
template <class K>
constexpr GufuncDef def(const char* name, const char* signature, const char* doc) {
  GufuncDef d{name, signature, doc, K::nin, K::nout, {&loop<K, float>, &loop<K, double>}, {}};
  constexpr int nargs = K::nin + K::nout;
  for (int a = 0; a < nargs; ++a) {
    d.types[a] = NPY_FLOAT;
    d.types[nargs + a] = NPY_DOUBLE;
  }
  return d;
}

struct GufuncTable {
  const GufuncDef* rows;
  int count;
};

}  // namespace rigidkit
