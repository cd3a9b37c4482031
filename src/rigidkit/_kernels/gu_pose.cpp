// gufuncs of the pose (homogeneous transform) family.
#include "gufunc.hpp"
#include "pose.hpp"

namespace rigidkit {
namespace {

struct TransformFrom {
  static constexpr int nin = 3, nout = 1;
  static constexpr Core core[4] = {{3, 3}, {3}, {}, {4, 4}};
  static constexpr bool lanes = true;
  template <class V>
  RK_INLINE static Mask<V> run(const V* const* in, V* const* out) noexcept {
    transform_join(in[0], in[1], out[0]);  // R copied as given
    return mand(is_rotation(in[0], in[2][0]), all_finite(in[1], 3));
  }
};

struct TransformParts {
  static constexpr int nin = 2, nout = 2;
  static constexpr Core core[4] = {{4, 4}, {}, {3, 3}, {3}};
  static constexpr bool lanes = true;
  template <class V>
  RK_INLINE static Mask<V> run(const V* const* in, V* const* out) noexcept {
    transform_split(in[0], out[0], out[1]);
    return is_transform(in[0], in[1][0]);
  }
};

// Never invalid: a non-finite T gives (NaN, NaN, NaN), quietly, so that
// is_transform can answer False for it (as the rotation_deviation gufunc does).
struct TransformDeviation {
  static constexpr int nin = 1, nout = 1;
  static constexpr Core core[2] = {{4, 4}, {3}};
  static constexpr bool nonfinite_outputs = true;  // inf and NaN deviations are answers here
  template <class T>
  static bool run(const T* const* in, T* const* out) noexcept {
    const T* M = in[0];
    if (!all_finite(M, 16)) {
      out[0][0] = out[0][1] = out[0][2] = std::numeric_limits<T>::quiet_NaN();
      return true;
    }
    out[0][0] = last_row_deviation(M);
    T R[9], p[3];
    transform_split(M, R, p);
    // Beyond the rotation test's bound: (inf, NaN), as the rotation_deviation
    // gufunc (gu_matrix.cpp), so that is_transform answers as the kernels.
    if (max_abs(R, 9) > kRotationEntryBound) {
      out[0][1] = std::numeric_limits<T>::infinity();
      out[0][2] = std::numeric_limits<T>::quiet_NaN();
      return true;
    }
    orthonormality(R, out[0][1], out[0][2]);
    return true;
  }
};

struct TransformMul {
  static constexpr int nin = 2, nout = 1;
  static constexpr Core core[3] = {{4, 4}, {4, 4}, {4, 4}};
  static constexpr bool lanes = true;
  static constexpr bool checks_finite_outputs = true;
  template <class V>
  RK_INLINE static Mask<V> run(const V* const* in, V* const* out) noexcept {
    return mand(transform_mul(in[0], in[1], out[0]), mand(all_finite(in[0], 16), all_finite(in[1], 16)));
  }
};

// The rigid inverse [[Rᵀ, −Rᵀp], [0, 1]] is the inverse of a transform only
// (is_transform with tol): anything else is rejected, as transform_log
// rejects it.
struct TransformInv {
  static constexpr int nin = 2, nout = 1;
  static constexpr Core core[3] = {{4, 4}, {}, {4, 4}};
  static constexpr bool lanes = true;
  static constexpr bool checks_finite_outputs = true;
  template <class V>
  RK_INLINE static Mask<V> run(const V* const* in, V* const* out) noexcept {
    return mand(transform_inv(in[0], out[0]), is_transform(in[0], in[1][0]));
  }
};

struct TransformApply {
  static constexpr int nin = 2, nout = 1;
  static constexpr Core core[3] = {{4, 4}, {3}, {3}};
  static constexpr bool lanes = true;
  static constexpr bool checks_finite_outputs = true;
  template <class V>
  RK_INLINE static Mask<V> run(const V* const* in, V* const* out) noexcept {
    return mand(transform_apply(in[0], in[1], out[0]), mand(all_finite(in[0], 16), all_finite(in[1], 3)));
  }
};

struct TransformExp {
  static constexpr int nin = 1, nout = 1;
  static constexpr Core core[2] = {{6}, {4, 4}};
  static constexpr bool lanes = true;
  template <class V>
  RK_INLINE static Mask<V> run(const V* const* in, V* const* out) noexcept { return transform_exp(in[0], out[0]); }
};

template <class S>  // the storage type: the half-turn threshold of rotvec_from_matrix
struct TransformLog {
  static constexpr int nin = 2, nout = 1;
  static constexpr Core core[3] = {{4, 4}, {}, {6}};
  static constexpr bool lanes = true;
  template <class V>
  RK_INLINE static Mask<V> run(const V* const* in, V* const* out) noexcept {
    return transform_log<S>(in[0], in[1][0], out[0]);
  }
};

const GufuncDef rows[] = {
    def<TransformFrom>("transform_from", "(3,3),(3),()->(4,4)", "T = [[R, p], [0, 1]] for a rotation R (within tol)."),
    def<TransformParts>("transform_parts", "(4,4),()->(3,3),(3)", "(R, p) of a transform (checked within tol)."),
    def<TransformDeviation>("transform_deviation", "(4,4)->(3)",
                            "(max |last row - (0,0,0,1)|, max |R.T R - I|, det R); NaN for non-finite T."),
    def<TransformMul>("transform_mul", "(4,4),(4,4)->(4,4)", "T_AB @ T_BC from the top three rows; exact last row."),
    def<TransformInv>("transform_inv", "(4,4),()->(4,4)", "[[R.T, -R.T p], [0, 1]] for a transform (within tol)."),
    def<TransformApply>("transform_apply", "(4,4),(3)->(3)", "R p + t: a point mapped by a transform."),
    def<TransformExp>("transform_exp", "(6)->(4,4)", "exp of se(3): the transform of the twist (omega, v)."),
    def<TransformLog>("transform_log", "(4,4),()->(6)", "log of SE(3): the canonical twist (omega, v), |omega| <= pi."),
};

}  // namespace

extern const GufuncTable pose_table{rows, sizeof(rows) / sizeof(rows[0])};

}  // namespace rigidkit
