// gufuncs of the rotation-matrix family.
#include "gufunc.hpp"
#include "matrix.hpp"

namespace rigidkit {
namespace {

template <int Axis, bool Degrees>
struct Elementary {
  static constexpr int nin = 1, nout = 1;
  static constexpr Core core[2] = {{}, {3, 3}};
  template <class T>
  static bool run(const T* const* in, T* const* out) noexcept {
    const T theta = in[0][0];
    if (!std::isfinite(theta)) return false;
    T s, c;
    if constexpr (Degrees) {
      sincos_deg(theta, s, c);
    } else {
      s = std::sin(theta);
      c = std::cos(theta);
    }
    elementary<Axis>(s, c, out[0]);
    return true;
  }
};

struct MatMul {
  static constexpr int nin = 2, nout = 1;
  static constexpr Core core[3] = {{3, 3}, {3, 3}, {3, 3}};
  static constexpr bool lanes = true;
  static constexpr bool checks_finite_outputs = true;
  template <class V>
  RK_INLINE static Mask<V> run(const V* const* in, V* const* out) noexcept {
    return mand(mat_mul_scaled(in[0], in[1], out[0]), mand(all_finite(in[0], 9), all_finite(in[1], 9)));
  }
};

struct MatApply {
  static constexpr int nin = 2, nout = 1;
  static constexpr Core core[3] = {{3, 3}, {3}, {3}};
  static constexpr bool lanes = true;
  static constexpr bool checks_finite_outputs = true;
  template <class V>
  RK_INLINE static Mask<V> run(const V* const* in, V* const* out) noexcept {
    return mand(mat_apply_scaled(in[0], in[1], out[0]), mand(all_finite(in[0], 9), all_finite(in[1], 3)));
  }
};

// R_BA = R_ABᵀ for a rotation R_AB (is_rotation with tol): the transpose is
// the inverse of a rotation only, so anything else is rejected as
// quat_from_matrix rejects it (matrix_inv(2 I) would otherwise be 2 I).
struct MatInv {
  static constexpr int nin = 2, nout = 1;
  static constexpr Core core[3] = {{3, 3}, {}, {3, 3}};
  static constexpr bool lanes = true;
  template <class V>
  RK_INLINE static Mask<V> run(const V* const* in, V* const* out) noexcept {
    transpose(in[0], out[0]);
    return is_rotation(in[0], in[1][0]);
  }
};

struct Skew {
  static constexpr int nin = 1, nout = 1;
  static constexpr Core core[2] = {{3}, {3, 3}};
  template <class T>
  static bool run(const T* const* in, T* const* out) noexcept {
    if (!all_finite(in[0], 3)) return false;
    skew(in[0], out[0]);
    return true;
  }
};

struct Vee {
  static constexpr int nin = 1, nout = 1;
  static constexpr Core core[2] = {{3, 3}, {3}};
  template <class T>
  static bool run(const T* const* in, T* const* out) noexcept {
    if (!all_finite(in[0], 9)) return false;
    vee(in[0], out[0]);
    return true;
  }
};

// Never invalid: a non-finite matrix gives (NaN, NaN), quietly, so that
// is_rotation can answer False for it (the kernels' own check, is_rotation in
// matrix.hpp, needs no such care: it only rejects).
struct RotationDeviation {
  static constexpr int nin = 1, nout = 1;
  static constexpr Core core[2] = {{3, 3}, {2}};
  static constexpr bool nonfinite_outputs = true;  // (inf, NaN) and (NaN, NaN) are answers here
  template <class T>
  static bool run(const T* const* in, T* const* out) noexcept {
    if (!all_finite(in[0], 9)) {
      out[0][0] = out[0][1] = std::numeric_limits<T>::quiet_NaN();
      return true;
    }
    // Entries beyond the rotation test's bound fail it whatever tol is:
    // (inf, NaN), so that Python's is_rotation (deviation <= tol, a finite
    // tol) answers as the kernels' is_rotation.  The bound also keeps RᵀR
    // and det R far from overflow (a huge finite float32 matrix must be a
    // quiet "no", never a deviation too large for float32, which the loop
    // would report as invalid).
    if (max_abs(in[0], 9) > kRotationEntryBound) {
      out[0][0] = std::numeric_limits<T>::infinity();
      out[0][1] = std::numeric_limits<T>::quiet_NaN();
      return true;
    }
    orthonormality(in[0], out[0][0], out[0][1]);
    return true;
  }
};

// The public orthonormality: the matrix's own (max |RᵀR − I|, det R) for
// any finite R; invalid (NaN, a named ValueError) only for NaN or inf input.
struct Orthonormality {
  static constexpr int nin = 1, nout = 1;
  static constexpr Core core[2] = {{3, 3}, {2}};
  static constexpr bool lanes = true;
  static constexpr bool nonfinite_outputs = true;  // ±inf is the answer beyond the dtype's range
  template <class V>
  RK_INLINE static Mask<V> run(const V* const* in, V* const* out) noexcept {
    orthonormality_of_any(in[0], out[0][0], out[0][1]);
    return all_finite(in[0], 9);
  }
};

const GufuncDef rows[] = {
    def<Elementary<0, false>>("rotx", "()->(3,3)", "R_x(theta), theta in radians."),
    def<Elementary<1, false>>("roty", "()->(3,3)", "R_y(theta), theta in radians."),
    def<Elementary<2, false>>("rotz", "()->(3,3)", "R_z(theta), theta in radians."),
    def<Elementary<0, true>>("rotx_deg", "()->(3,3)", "R_x(theta), theta in degrees (exact at multiples of 90)."),
    def<Elementary<1, true>>("roty_deg", "()->(3,3)", "R_y(theta), theta in degrees (exact at multiples of 90)."),
    def<Elementary<2, true>>("rotz_deg", "()->(3,3)", "R_z(theta), theta in degrees (exact at multiples of 90)."),
    def<MatMul>("matrix_mul", "(3,3),(3,3)->(3,3)", "A @ B for 3x3 matrices."),
    def<MatApply>("matrix_apply", "(3,3),(3)->(3)", "A @ v for a 3x3 matrix and a 3-vector."),
    def<MatInv>("matrix_inv", "(3,3),()->(3,3)", "R.T for a rotation R (within tol)."),
    def<Skew>("skew", "(3)->(3,3)", "S(v), the skew-symmetric matrix with S(v) w = v x w."),
    def<Vee>("vee", "(3,3)->(3)", "vee of the skew part (S - S.T)/2."),
    def<Orthonormality>("orthonormality", "(3,3)->(2)",
                        "(max |R.T R - I|, det R) of any finite R; +-inf only beyond the dtype's range."),
    def<RotationDeviation>("rotation_deviation", "(3,3)->(2)",
                           "(max |R.T R - I|, det R) as the rotation test sees it: (inf, NaN) beyond its entry bound."),
};

}  // namespace

extern const GufuncTable matrix_table{rows, sizeof(rows) / sizeof(rows[0])};

}  // namespace rigidkit
