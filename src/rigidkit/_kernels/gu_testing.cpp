// Test-only gufuncs: the hand-written lane functions of trig.hpp, each exactly
// one call on its inputs, so that tests/test_trig.py and
// benchmarks/measure_trig_ulp.py can score them against mpmath in ulps.  No
// public function uses them and rigidkit.__all__ does not list them; their
// names start with "_test_", and the tables of tests that list every gufunc
// (test_shapes CASES, test_backends PARITY, test_errors) leave them out by
// that prefix.  They are lane kernels like the real ones, so a batch runs the
// Vec code for its first n − n mod 4 elements and the scalar code for the
// rest: a test sees both.  Every element is valid (nonfinite_outputs): the
// functions' own behaviour on any input is what is measured, and float32
// input is computed in double and rounded like any other gufunc's.
#include "gufunc.hpp"
#include "trig.hpp"

namespace rigidkit {
namespace {

struct TestAtan2 {
  static constexpr int nin = 2, nout = 1;
  static constexpr Core core[3] = {{}, {}, {}};
  static constexpr bool lanes = true;
  static constexpr bool nonfinite_outputs = true;
  template <class V>
  RK_INLINE static Mask<V> run(const V* const* in, V* const* out) noexcept {
    out[0][0] = vatan2(in[0][0], in[1][0]);
    return all_lanes<V>();
  }
};

struct TestAtan2Q1 {
  static constexpr int nin = 2, nout = 1;
  static constexpr Core core[3] = {{}, {}, {}};
  static constexpr bool lanes = true;
  static constexpr bool nonfinite_outputs = true;
  template <class V>
  RK_INLINE static Mask<V> run(const V* const* in, V* const* out) noexcept {
    out[0][0] = vatan2_q1(in[0][0], in[1][0]);
    return all_lanes<V>();
  }
};

struct TestSincos {
  static constexpr int nin = 1, nout = 2;
  static constexpr Core core[3] = {{}, {}, {}};
  static constexpr bool lanes = true;
  static constexpr bool nonfinite_outputs = true;
  template <class V>
  RK_INLINE static Mask<V> run(const V* const* in, V* const* out) noexcept {
    vsincos(in[0][0], out[0][0], out[1][0]);
    return all_lanes<V>();
  }
};

const GufuncDef rows[] = {
    def<TestAtan2>("_test_atan2", "(),()->()", "Test only: trig.hpp's vatan2(y, x), one call per element."),
    def<TestAtan2Q1>("_test_atan2_q1", "(),()->()",
                     "Test only: trig.hpp's vatan2_q1(y, x) (y >= 0, x >= 0), one call per element."),
    def<TestSincos>("_test_sincos", "()->(),()", "Test only: trig.hpp's vsincos(x) as (sin x, cos x), one call per element."),
};

}  // namespace

extern const GufuncTable testing_table{rows, sizeof(rows) / sizeof(rows[0])};

}  // namespace rigidkit
