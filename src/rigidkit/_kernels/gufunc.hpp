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
// quaternion, not a rotation...).
//
// The one rule for an invalid element, the same on every thread and for every
// dtype: `run` returned false, or a real (non-status) output of an element it
// called valid does not fit the storage type (inf, NaN, or a finite double
// beyond float32's range): every kernel computes the correctly scaled result
// of finite input whose exact result is finite, so a valid element with an
// unrepresentable output is one whose result overflows the dtype.  A kernel
// whose outputs may legitimately be inf or NaN (a deviation measure that
// answers "far from a rotation" with inf) opts out with
//   static constexpr bool nonfinite_outputs = true;
// and a kernel whose mask is already false wherever an output is not finite
// (it tests its result to choose its scaled path) says so with
//   static constexpr bool checks_finite_outputs = true;
// which spares the loop the same test for float64 (float32 storage is still
// tested against float32's range).
// The loop writes NaN to every output of an invalid element and, once all
// threads are done, raises the IEEE invalid flag on the calling thread if any
// element was invalid; NumPy reports it through its error state.  The flags
// the arithmetic itself raises (inf − inf in a rejected lane, an overflow in
// a cast) are held and discarded, so they never decide anything.  Kernels
// never raise or print.
#pragma once

#include <cfenv>
#include <cstdlib>
#include <thread>
#include <cmath>
#include <type_traits>
#include <utility>
#include <cstddef>
#include <limits>

#if defined(__x86_64__) || defined(_M_X64)
#include <immintrin.h>
#endif

#include "numpy_api.hpp"
#include "numerics.hpp"
#include "simd.hpp"

namespace rigidkit {

/// Core shape of one gufunc operand: rank 0, 1 or 2.  A `status` operand is
/// an output of int8 per-element codes (rigidkit.Status) instead of reals.
struct Core {
  int d0 = 0, d1 = 0;
  bool status = false;
  constexpr int rank() const noexcept { return d0 == 0 ? 0 : (d1 == 0 ? 1 : 2); }
  constexpr int size() const noexcept { return d0 == 0 ? 1 : (d1 == 0 ? d0 : d0 * d1); }
};

inline constexpr int kMaxCore = 16;  // largest operand: a 4x4 matrix
inline constexpr int kMaxArgs = 6;

/// Copy one operand's core (a D0 x D1 block, D0 = 0 for a scalar, D1 = 0 for
/// a vector) between strided storage of type T and a local row-major array of
/// the compute type C.  With Contig the core is known to be contiguous, so
/// the offsets are compile-time constants.
template <class T, int D0, int D1, bool Contig, class C>
RK_INLINE void gather(const char* base, const npy_intp* st, C* dst) noexcept {
  constexpr int n0 = D0 == 0 ? 1 : D0, n1 = D1 == 0 ? 1 : D1;
  for (int i = 0; i < n0; ++i)
    for (int j = 0; j < n1; ++j) {
      const npy_intp off = Contig ? npy_intp((i * n1 + j) * sizeof(T))
                                  : (D0 == 0 ? 0 : i * st[0]) + (D1 == 0 ? 0 : j * st[1]);
      dst[i * n1 + j] = static_cast<C>(*reinterpret_cast<const T*>(base + off));
    }
}

template <class T, int D0, int D1, bool Contig, class C>
RK_INLINE void scatter(const C* src, const npy_intp* st, char* base) noexcept {
  constexpr int n0 = D0 == 0 ? 1 : D0, n1 = D1 == 0 ? 1 : D1;
  for (int i = 0; i < n0; ++i)
    for (int j = 0; j < n1; ++j) {
      const npy_intp off = Contig ? npy_intp((i * n1 + j) * sizeof(T))
                                  : (D0 == 0 ? 0 : i * st[0]) + (D1 == 0 ? 0 : j * st[1]);
      *reinterpret_cast<T*>(base + off) = static_cast<T>(src[i * n1 + j]);
    }
}

/// Status outputs hold small integer codes, computed as reals by the kernel.
template <int D0, bool Contig, class C>
RK_INLINE void scatter_status(const C* src, const npy_intp* st, char* base) noexcept {
  constexpr int n0 = D0 == 0 ? 1 : D0;
  for (int i = 0; i < n0; ++i)
    *reinterpret_cast<npy_int8*>(base + (D0 == 0 ? 0 : (Contig ? i : i * st[0]))) = static_cast<npy_int8>(src[i]);
}

/// Whether an operand's core strides are those of a contiguous block.
template <class T>
inline bool core_contiguous(Core c, const npy_intp* st) noexcept {
  const npy_intp t = sizeof(T);
  if (c.status) return c.rank() == 0 || st[0] == npy_intp(sizeof(npy_int8));
  switch (c.rank()) {
    case 0: return true;
    case 1: return st[0] == t;
    default: return st[1] == t && st[0] == c.d1 * t;
  }
}

/// The type a kernel computes in for storage type T.  float32 data is computed
/// in double and rounded once on output: the result is within about half a
/// float32 ulp of the exact one, and for these memory-bound loops the wider
/// arithmetic costs nothing measurable.
template <class T> struct Compute { using type = T; };
template <> struct Compute<float> { using type = double; };

template <class K, class = void>
struct NonfiniteOutputs : std::false_type {};
template <class K>
struct NonfiniteOutputs<K, std::void_t<decltype(K::nonfinite_outputs)>> : std::bool_constant<K::nonfinite_outputs> {};

template <class K, class = void>
struct ChecksFiniteOutputs : std::false_type {};
template <class K>
struct ChecksFiniteOutputs<K, std::void_t<decltype(K::checks_finite_outputs)>>
    : std::bool_constant<K::checks_finite_outputs> {};

/// The overflow half of the invalid rule (see the top of this file): `valid`
/// and, unless K opts out, every real output of the element (every lane) fits
/// the storage type T (fits_storage: not inf or NaN, and for float32 storage not a
/// double result that rounds to inf, such as 1/|q| of a tiny float32 q).
template <class K, class T, class V>
RK_INLINE Mask<V> outputs_fit(V (*buf)[kMaxCore], Mask<V> valid) noexcept {
  constexpr bool checked = ChecksFiniteOutputs<K>::value && std::is_same_v<T, double>;
  if constexpr (!NonfiniteOutputs<K>::value && !checked) {
    for (int a = K::nin; a < K::nin + K::nout; ++a)
      if (!K::core[a].status)
        for (int k = 0; k < K::core[a].size(); ++k) valid = mand(valid, fits_storage<T>(buf[a][k]));
  }
  return valid;
}

/// The loop body over n elements, with every operand copied through locals:
/// the maths stays free of strides, and in-place calls (out aliasing an
/// input) are safe because all inputs are read before any output is written.
/// The invalid rule (see the top of this file) for one element (V = double,
/// masks bool) or kLanes elements (V = Vec): `valid` narrowed by outputs_fit,
/// then every output of an invalid element replaced, values by NaN and
/// statuses by REGULAR (0).  True if any element is invalid.  The outputs of
/// a single element that `run` rejected are never read (they may never have
/// been written); lane kernels write every output of every lane.
template <class K, class T, class V>
RK_INLINE bool apply_invalid_rule(V (*buf)[kMaxCore], Mask<V> valid) noexcept {
  constexpr int nargs = K::nin + K::nout;
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  if constexpr (std::is_same_v<V, double>) {
    if (valid && outputs_fit<K, T>(buf, true)) return false;
    for (int a = K::nin; a < nargs; ++a)
      for (int k = 0; k < K::core[a].size(); ++k) buf[a][k] = K::core[a].status ? 0.0 : nan;
    return true;
  } else {
    valid = outputs_fit<K, T>(buf, valid);
    if (all_of(valid)) return false;
    for (int a = K::nin; a < nargs; ++a)
      for (int k = 0; k < K::core[a].size(); ++k) buf[a][k] = select(valid, buf[a][k], splat<V>(nan));
    return true;
  }
}

/// kLanes elements' component k of one operand as a Vec, lane l from p[l].
template <class T, std::size_t... L>
RK_INLINE Vec lanes_of(const T* const (&p)[kLanes], int k, std::index_sequence<L...>) noexcept {
  static_assert(sizeof...(L) * sizeof(double) == sizeof(Vec), "one lane per element");
  return Vec{double(p[L][k])...};
}

template <class K, class T, bool Contig, std::size_t... A>
RK_INLINE bool run_loop(char** args, npy_intp n, npy_intp const* steps, const npy_intp* const* core_steps,
                     std::index_sequence<A...>) noexcept {
  using C = typename Compute<T>::type;
  constexpr int nargs = K::nin + K::nout;
  C buf[nargs][kMaxCore];
  const C* in[K::nin > 0 ? K::nin : 1];
  C* out[K::nout];
  for (int a = 0; a < K::nin; ++a) in[a] = buf[a];
  for (int a = 0; a < K::nout; ++a) out[a] = buf[K::nin + a];

  bool any_invalid = false;
  for (npy_intp i = 0; i < n; ++i) {
    ((A < std::size_t(K::nin)
          ? gather<T, K::core[A].d0, K::core[A].d1, Contig>(args[A] + i * steps[A], core_steps[A], buf[A])
          : void()),
     ...);
    any_invalid |= apply_invalid_rule<K, T>(buf, K::template run<C>(in, out));
    ((A >= std::size_t(K::nin)
          ? (K::core[A].status
                 ? scatter_status<K::core[A].d0, Contig>(buf[A], core_steps[A], args[A] + i * steps[A])
                 : scatter<T, K::core[A].d0, K::core[A].d1, Contig>(buf[A], core_steps[A], args[A] + i * steps[A]))
          : void()),
     ...);
  }
  return any_invalid;
}

template <class K, class = void>
struct HasLanes : std::false_type {};
template <class K>
struct HasLanes<K, std::void_t<decltype(K::lanes)>> : std::bool_constant<K::lanes> {};

/// The loop body for lane kernels with contiguous cores: kLanes elements at a
/// time, transposed into Vec operands (lane l holds element i + l), run once,
/// transposed back; the last n mod kLanes elements take the scalar body.
template <class K, class T, std::size_t... A>
RK_INLINE bool run_lanes(char** args, npy_intp n, npy_intp const* steps, const npy_intp* const* core_steps,
                         std::index_sequence<A...> seq) noexcept {
  constexpr int nargs = K::nin + K::nout;
  static_assert(((!K::core[A].status) && ...), "lane kernels have no status outputs");
  Vec buf[nargs][kMaxCore];
  const Vec* in[K::nin];
  Vec* out[K::nout];
  for (int a = 0; a < K::nin; ++a) in[a] = buf[a];
  for (int a = 0; a < K::nout; ++a) out[a] = buf[K::nin + a];

  bool any_invalid = false;
  npy_intp i = 0;
  for (; i + kLanes <= n; i += kLanes) {
    for (int a = 0; a < K::nin; ++a) {
      const T* p[kLanes];
      for (int l = 0; l < kLanes; ++l) p[l] = reinterpret_cast<const T*>(args[a] + (i + l) * steps[a]);
      // Whole vectors built in registers: lane-by-lane stores into memory that
      // is then read as a vector would stall store forwarding.
      for (int k = 0; k < K::core[a].size(); ++k) buf[a][k] = lanes_of(p, k, std::make_index_sequence<kLanes>{});
    }
    any_invalid |= apply_invalid_rule<K, T>(buf, K::template run<Vec>(in, out));
    for (int a = K::nin; a < nargs; ++a)
      for (int l = 0; l < kLanes; ++l) {
        T* p = reinterpret_cast<T*>(args[a] + (i + l) * steps[a]);
        for (int k = 0; k < K::core[a].size(); ++k) p[k] = static_cast<T>(buf[a][k][l]);
      }
  }
  if (i < n) {
    char* rest[nargs];
    for (int a = 0; a < nargs; ++a) rest[a] = args[a] + i * steps[a];
    any_invalid |= run_loop<K, T, true>(rest, n - i, steps, core_steps, seq);
  }
  return any_invalid;
}

#if defined(__GNUC__) && defined(__x86_64__)
#define RK_HAVE_AVX2_CLONE 1
/// The same lanes body compiled for AVX2 (chosen at run time).  Every kernel
/// function, the kernels' `run` included, must be always_inline: the whole
/// body is then built for this target, and no Vec is ever passed by value
/// between code built for different targets (their calling conventions for
/// 32-byte vectors differ, which GCC's -Wpsabi warns of).
template <class K, class T, std::size_t... A>
__attribute__((target("avx2"))) bool run_lanes_avx2(char** args, npy_intp n, npy_intp const* steps,
                                                    const npy_intp* const* core_steps,
                                                    std::index_sequence<A...> seq) noexcept {
  return run_lanes<K, T>(args, n, steps, core_steps, seq);
}

inline bool cpu_has_avx2() noexcept {
  static const bool has = __builtin_cpu_supports("avx2");
  return has;
}
#endif

/// The calling thread's IEEE status flags, saved on construction and put
/// back on destruction: whatever the arithmetic in between raised is dropped.
/// On x86-64 the kernels' arithmetic is SSE2 (doubles never go through the
/// x87 unit there, and libm's sin, cos, atan2 are SSE2 too), so saving and
/// restoring MXCSR is enough, and much cheaper than feholdexcept/fesetenv,
/// which also store and reload the x87 environment (benchmarks/README.md).
/// Elsewhere the portable pair.
class HeldFlags {
 public:
#if defined(__x86_64__) || defined(_M_X64)
  HeldFlags() noexcept : csr_(_mm_getcsr()) {}
  ~HeldFlags() { _mm_setcsr(csr_); }

 private:
  unsigned csr_;
#else
  HeldFlags() noexcept { std::feholdexcept(&env_); }
  ~HeldFlags() { std::fesetenv(&env_); }

 private:
  std::fenv_t env_;
#endif
};

/// Threads for one large call: RIGIDKIT_NUM_THREADS if set (1 turns threading
/// off), else the number of processors, at most kMaxThreads.  Read once.
inline constexpr int kMaxThreads = 8;
inline int num_threads() noexcept {
  static const int n = [] {
    if (const char* env = std::getenv("RIGIDKIT_NUM_THREADS")) {
      const int v = std::atoi(env);
      return v < 1 ? 1 : (v > kMaxThreads ? kMaxThreads : v);
    }
    const unsigned hw = std::thread::hardware_concurrency();
    return hw == 0 ? 1 : (hw > unsigned(kMaxThreads) ? kMaxThreads : int(hw));
  }();
  return n;
}

/// Elements per thread below which a call stays on one thread: starting a
/// thread costs tens of microseconds, a chunk this size at least a millisecond.
inline constexpr npy_intp kMinChunk = npy_intp(1) << 16;

/// body(first, count) over [0, n) split into contiguous chunks, one per
/// thread (the calling thread takes the last); true if any chunk saw an
/// invalid element.  Elements are independent, so the split changes no
/// result.  The IEEE flags are per thread and are never read: chunks report
/// invalid elements through their return value, and the caller raises the
/// flag.  If a thread cannot be started, its chunk runs on the calling thread.
template <class Body>
bool parallel_chunks(npy_intp n, const Body& body) noexcept {
  npy_intp chunks = n / kMinChunk;
  if (chunks > num_threads()) chunks = num_threads();
  if (chunks <= 1) return body(0, n);
  std::thread threads[kMaxThreads];
  bool invalid[kMaxThreads] = {};
  bool started[kMaxThreads] = {};
  const auto first = [&](npy_intp c) { return n * c / chunks; };
  for (npy_intp c = 0; c + 1 < chunks; ++c) {
    try {
      threads[c] = std::thread([&, c] { invalid[c] = body(first(c), first(c + 1) - first(c)); });
      started[c] = true;
    } catch (...) {
    }
  }
  bool any = body(first(chunks - 1), n - first(chunks - 1));
  for (npy_intp c = 0; c + 1 < chunks; ++c) {
    if (started[c]) {
      threads[c].join();
    } else {
      invalid[c] = body(first(c), first(c + 1) - first(c));
    }
    any |= invalid[c];
  }
  return any;
}

/// The gufunc loop NumPy calls: picks the body (lanes, contiguous scalar or
/// strided scalar), runs it on one or more threads, and raises the IEEE
/// invalid flag once at the end if any element was invalid.  The calling
/// thread's status flags are held during the loop and restored after it
/// (HeldFlags): whatever flags the arithmetic raised on this thread are
/// dropped, as those of the worker threads are, so that only the per-element
/// rule decides, whatever the number of threads.
template <class K, class T>
void loop(char** args, npy_intp const* dims, npy_intp const* steps, void*) noexcept {
  constexpr int nargs = K::nin + K::nout;
  static_assert(nargs <= kMaxArgs, "too many operands");
  // Core strides follow the outer strides, one per core dimension, operand by operand.
  const npy_intp* core_steps[nargs];
  bool contiguous = true;
  {
    const npy_intp* s = steps + nargs;
    for (int a = 0; a < nargs; ++a) {
      core_steps[a] = s;
      contiguous &= core_contiguous<T>(K::core[a], s);
      s += K::core[a].rank();
    }
  }
  const auto body = [&](npy_intp first, npy_intp count) noexcept {
    char* part[nargs];
    for (int a = 0; a < nargs; ++a) part[a] = args[a] + first * steps[a];
    const auto seq = std::make_index_sequence<nargs>{};
    if (!contiguous) return run_loop<K, T, false>(part, count, steps, core_steps, seq);
    if constexpr (HasLanes<K>::value) {
#ifdef RK_HAVE_AVX2_CLONE
      return cpu_has_avx2() ? run_lanes_avx2<K, T>(part, count, steps, core_steps, seq)
                            : run_lanes<K, T>(part, count, steps, core_steps, seq);
#else
      return run_lanes<K, T>(part, count, steps, core_steps, seq);
#endif
    } else {
      return run_loop<K, T, true>(part, count, steps, core_steps, seq);
    }
  };
  bool any_invalid;
  {
    const HeldFlags held;
    any_invalid = parallel_chunks(dims[0], body);
  }
  if (any_invalid) std::feraiseexcept(FE_INVALID);
}

/// One row of a family's gufunc table.  `signature` is written out in the
/// row for the reader; `core` is what the loop strides by.  module.cpp checks
/// the two against each other when it registers the row (check_signature) and
/// refuses to import on a mismatch, which would otherwise mis-stride memory.
struct GufuncDef {
  const char* name;
  const char* signature;
  const char* doc;
  int nin, nout;
  PyUFuncGenericFunction loops[2];  // float32, float64
  char types[2 * kMaxArgs];
  const Core* core;  // nin + nout entries: K::core
};

/// Table row for kernel K: float32 and float64 loops.
template <class K>
constexpr GufuncDef def(const char* name, const char* signature, const char* doc) {
  GufuncDef d{name, signature, doc, K::nin, K::nout, {&loop<K, float>, &loop<K, double>}, {}, K::core};
  constexpr int nargs = K::nin + K::nout;
  for (int a = 0; a < nargs; ++a) {
    d.types[a] = K::core[a].status ? NPY_INT8 : NPY_FLOAT;
    d.types[nargs + a] = K::core[a].status ? NPY_INT8 : NPY_DOUBLE;
  }
  return d;
}

/// Table row for a kernel that depends on the storage type S (K<float> for
/// float32, K<double> for float64), though it computes in Compute<S> like any
/// other: for a decision on a result as it will be stored, e.g. an azimuth
/// that float32 rounds to −π, which must then be given as +π.
template <template <class> class K>
constexpr GufuncDef def(const char* name, const char* signature, const char* doc) {
  GufuncDef d = def<K<double>>(name, signature, doc);
  d.loops[0] = &loop<K<float>, float>;
  return d;
}

struct GufuncTable {
  const GufuncDef* rows;
  int count;
};

}  // namespace rigidkit
