// gufuncs of the axis-angle and rotation-vector family.
#include "axis_angle.hpp"
#include "gufunc.hpp"

namespace rigidkit {
namespace {

struct MatrixFromAxisAngle {
  static constexpr int nin = 2, nout = 1;
  static constexpr Core core[3] = {{}, {3}, {3, 3}};
  static constexpr bool lanes = true;
  template <class V>
  RK_INLINE static Mask<V> run(const V* const* in, V* const* out) noexcept { return matrix_from_axis_angle(in[0][0], in[1], out[0]); }
};

struct AxisAngleApply {
  static constexpr int nin = 3, nout = 1;
  static constexpr Core core[4] = {{}, {3}, {3}, {3}};
  template <class T>
  static bool run(const T* const* in, T* const* out) noexcept { return axis_angle_apply(in[0][0], in[1], in[2], out[0]); }
};

struct AxisAngleFromMatrix {
  static constexpr int nin = 2, nout = 2;
  static constexpr Core core[4] = {{3, 3}, {}, {}, {3}};
  static constexpr bool lanes = true;
  template <class V>
  RK_INLINE static Mask<V> run(const V* const* in, V* const* out) noexcept {
    return axis_angle_from_matrix(in[0], in[1][0], out[0][0], out[1]);
  }
};

struct AxisAngleSolutions {
  static constexpr int nin = 3, nout = 3;
  static constexpr Core core[6] = {{3, 3}, {}, {}, {2}, {2, 3}, {0, 0, true}};
  template <class T>
  static bool run(const T* const* in, T* const* out) noexcept {
    return axis_angle_solutions(in[0], in[1][0], in[2][0], out[0], out[1], out[2][0]);
  }
};

struct AxisAngleFromQuat {
  static constexpr int nin = 1, nout = 2;
  static constexpr Core core[3] = {{4}, {}, {3}};
  static constexpr bool lanes = true;
  template <class V>
  RK_INLINE static Mask<V> run(const V* const* in, V* const* out) noexcept {
    return axis_angle_from_quat(in[0], out[0][0], out[1]);
  }
};

struct MatrixFromRotvec {
  static constexpr int nin = 1, nout = 1;
  static constexpr Core core[2] = {{3}, {3, 3}};
  static constexpr bool lanes = true;
  template <class V>
  RK_INLINE static Mask<V> run(const V* const* in, V* const* out) noexcept { return matrix_from_rotvec(in[0], out[0]); }
};

struct RotvecFromMatrix {
  static constexpr int nin = 2, nout = 1;
  static constexpr Core core[3] = {{3, 3}, {}, {3}};
  static constexpr bool lanes = true;
  template <class V>
  RK_INLINE static Mask<V> run(const V* const* in, V* const* out) noexcept {
    return rotvec_from_matrix(in[0], in[1][0], out[0]);
  }
};

struct QuatFromRotvec {
  static constexpr int nin = 1, nout = 1;
  static constexpr Core core[2] = {{3}, {4}};
  template <class T>
  static bool run(const T* const* in, T* const* out) noexcept { return quat_from_rotvec(in[0], out[0]); }
};

struct RotvecFromQuat {
  static constexpr int nin = 1, nout = 1;
  static constexpr Core core[2] = {{4}, {3}};
  static constexpr bool lanes = true;
  template <class V>
  RK_INLINE static Mask<V> run(const V* const* in, V* const* out) noexcept {
    return rotvec_from_quat(in[0], out[0]);
  }
};

const GufuncDef rows[] = {
    def<MatrixFromAxisAngle>("matrix_from_axis_angle", "(),(3)->(3,3)", "R(theta, r) for r = axis/|axis|."),
    def<AxisAngleApply>("axis_angle_apply", "(),(3),(3)->(3)", "Rotate v by theta about axis (Rodrigues)."),
    def<AxisAngleFromMatrix>("axis_angle_from_matrix", "(3,3),()->(),(3)", "Canonical (theta in [0, pi], axis) of a rotation matrix."),
    def<AxisAngleSolutions>("axis_angle_solutions", "(3,3),(),()->(2),(2,3),()", "Both (theta, axis) solutions and the status."),
    def<AxisAngleFromQuat>("axis_angle_from_quat", "(4)->(),(3)", "Canonical (theta in [0, pi], axis) of a quaternion."),
    def<MatrixFromRotvec>("matrix_from_rotvec", "(3)->(3,3)", "exp: the rotation matrix of a rotation vector."),
    def<RotvecFromMatrix>("rotvec_from_matrix", "(3,3),()->(3)", "log: the canonical rotation vector (norm <= pi) of a matrix."),
    def<QuatFromRotvec>("quat_from_rotvec", "(3)->(4)", "Canonical quaternion of a rotation vector."),
    def<RotvecFromQuat>("rotvec_from_quat", "(4)->(3)", "Canonical rotation vector (norm <= pi) of a quaternion."),
};

}  // namespace

extern const GufuncTable axis_angle_table{rows, sizeof(rows) / sizeof(rows[0])};

}  // namespace rigidkit
