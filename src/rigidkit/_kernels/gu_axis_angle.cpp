// gufuncs of the axis-angle and rotation-vector family, in radians and in
// degrees (the `_deg` rows: exact at multiples of 90°, see axis_angle.hpp).
// The degree kernels are scalar (sincos_deg and atan2_deg have no lane
// versions); the radian ones run in lanes where they are templates on V.
// The inverse maps are templates on the storage type S (def<template> in
// gufunc.hpp): their half-turn threshold is in eps of the stored dtype.
#include "axis_angle.hpp"
#include "gufunc.hpp"

namespace rigidkit {
namespace {

template <bool Degrees>
struct MatrixFromAxisAngle {
  static constexpr int nin = 2, nout = 1;
  static constexpr Core core[3] = {{}, {3}, {3, 3}};
  static constexpr bool lanes = !Degrees;
  template <class V>
  RK_INLINE static Mask<V> run(const V* const* in, V* const* out) noexcept {
    return matrix_from_axis_angle<Degrees>(in[0][0], in[1], out[0]);
  }
};

template <bool Degrees>
struct AxisAngleApply {
  static constexpr int nin = 3, nout = 1;
  static constexpr Core core[4] = {{}, {3}, {3}, {3}};
  template <class T>
  static bool run(const T* const* in, T* const* out) noexcept {
    return axis_angle_apply<Degrees>(in[0][0], in[1], in[2], out[0]);
  }
};

template <class S, bool Degrees>
struct AxisAngleFromMatrixT {
  static constexpr int nin = 2, nout = 2;
  static constexpr Core core[4] = {{3, 3}, {}, {}, {3}};
  static constexpr bool lanes = !Degrees;
  template <class V>
  RK_INLINE static Mask<V> run(const V* const* in, V* const* out) noexcept {
    return axis_angle_from_matrix<S, Degrees>(in[0], in[1][0], out[0][0], out[1]);
  }
};

template <class S, bool Degrees>
struct AxisAngleSolutionsT {
  static constexpr int nin = 2, nout = 3;
  static constexpr Core core[5] = {{3, 3}, {}, {2}, {2, 3}, {0, 0, true}};
  template <class T>
  static bool run(const T* const* in, T* const* out) noexcept {
    return axis_angle_solutions<S, Degrees>(in[0], in[1][0], out[0], out[1], out[2][0]);
  }
};
template <class S> using AxisAngleSolutions = AxisAngleSolutionsT<S, false>;
template <class S> using AxisAngleSolutionsDeg = AxisAngleSolutionsT<S, true>;

template <class S, bool Degrees>
struct AxisAngleFromQuatT {
  static constexpr int nin = 1, nout = 2;
  static constexpr Core core[3] = {{4}, {}, {3}};
  static constexpr bool lanes = !Degrees;
  template <class V>
  RK_INLINE static Mask<V> run(const V* const* in, V* const* out) noexcept {
    return axis_angle_from_quat<S, Degrees>(in[0], out[0][0], out[1]);
  }
};

template <bool Degrees>
struct MatrixFromRotvec {
  static constexpr int nin = 1, nout = 1;
  static constexpr Core core[2] = {{3}, {3, 3}};
  static constexpr bool lanes = !Degrees;
  template <class V>
  RK_INLINE static Mask<V> run(const V* const* in, V* const* out) noexcept { return matrix_from_rotvec<Degrees>(in[0], out[0]); }
};

template <class S, bool Degrees>
struct RotvecFromMatrixT {
  static constexpr int nin = 2, nout = 1;
  static constexpr Core core[3] = {{3, 3}, {}, {3}};
  static constexpr bool lanes = !Degrees;
  template <class V>
  RK_INLINE static Mask<V> run(const V* const* in, V* const* out) noexcept {
    return rotvec_from_matrix<S, Degrees>(in[0], in[1][0], out[0]);
  }
};

template <bool Degrees>
struct QuatFromRotvec {
  static constexpr int nin = 1, nout = 1;
  static constexpr Core core[2] = {{3}, {4}};
  static constexpr bool lanes = !Degrees;
  template <class V>
  RK_INLINE static Mask<V> run(const V* const* in, V* const* out) noexcept { return quat_from_rotvec<Degrees>(in[0], out[0]); }
};

template <class S, bool Degrees>
struct RotvecFromQuatT {
  static constexpr int nin = 1, nout = 1;
  static constexpr Core core[2] = {{4}, {3}};
  static constexpr bool lanes = !Degrees;
  template <class V>
  RK_INLINE static Mask<V> run(const V* const* in, V* const* out) noexcept {
    return rotvec_from_quat<S, Degrees>(in[0], out[0]);
  }
};

template <class S> using AxisAngleFromMatrix = AxisAngleFromMatrixT<S, false>;
template <class S> using AxisAngleFromMatrixDeg = AxisAngleFromMatrixT<S, true>;
template <class S> using AxisAngleFromQuat = AxisAngleFromQuatT<S, false>;
template <class S> using AxisAngleFromQuatDeg = AxisAngleFromQuatT<S, true>;
template <class S> using RotvecFromMatrix = RotvecFromMatrixT<S, false>;
template <class S> using RotvecFromMatrixDeg = RotvecFromMatrixT<S, true>;
template <class S> using RotvecFromQuat = RotvecFromQuatT<S, false>;
template <class S> using RotvecFromQuatDeg = RotvecFromQuatT<S, true>;

const GufuncDef rows[] = {
    def<MatrixFromAxisAngle<false>>("matrix_from_axis_angle", "(),(3)->(3,3)", "R(theta, r) for r = axis/|axis|."),
    def<MatrixFromAxisAngle<true>>("matrix_from_axis_angle_deg", "(),(3)->(3,3)",
                                   "R(theta, r), theta in degrees (exact at multiples of 90)."),
    def<AxisAngleApply<false>>("axis_angle_apply", "(),(3),(3)->(3)", "Rotate v by theta about axis (Rodrigues)."),
    def<AxisAngleApply<true>>("axis_angle_apply_deg", "(),(3),(3)->(3)", "Rotate v by theta degrees about axis."),
    def<AxisAngleFromMatrix>("axis_angle_from_matrix", "(3,3),()->(),(3)", "Canonical (theta in [0, pi], axis) of a rotation matrix."),
    def<AxisAngleFromMatrixDeg>("axis_angle_from_matrix_deg", "(3,3),()->(),(3)",
                                "Canonical (theta in [0, 180] degrees, axis) of a rotation matrix."),
    def<AxisAngleSolutions>("axis_angle_solutions", "(3,3),()->(2),(2,3),()", "Both (theta, axis) solutions and the status."),
    def<AxisAngleSolutionsDeg>("axis_angle_solutions_deg", "(3,3),()->(2),(2,3),()",
                                  "Both (theta in degrees, axis) solutions and the status."),
    def<AxisAngleFromQuat>("axis_angle_from_quat", "(4)->(),(3)", "Canonical (theta in [0, pi], axis) of a quaternion."),
    def<AxisAngleFromQuatDeg>("axis_angle_from_quat_deg", "(4)->(),(3)", "Canonical (theta in [0, 180] degrees, axis) of a quaternion."),
    def<MatrixFromRotvec<false>>("matrix_from_rotvec", "(3)->(3,3)", "exp: the rotation matrix of a rotation vector."),
    def<MatrixFromRotvec<true>>("matrix_from_rotvec_deg", "(3)->(3,3)", "The rotation matrix of a rotation vector in degrees."),
    def<RotvecFromMatrix>("rotvec_from_matrix", "(3,3),()->(3)", "log: the canonical rotation vector (norm <= pi) of a matrix."),
    def<RotvecFromMatrixDeg>("rotvec_from_matrix_deg", "(3,3),()->(3)", "The canonical rotation vector in degrees (norm <= 180)."),
    def<QuatFromRotvec<false>>("quat_from_rotvec", "(3)->(4)", "Canonical quaternion of a rotation vector."),
    def<QuatFromRotvec<true>>("quat_from_rotvec_deg", "(3)->(4)", "Canonical quaternion of a rotation vector in degrees."),
    def<RotvecFromQuat>("rotvec_from_quat", "(4)->(3)", "Canonical rotation vector (norm <= pi) of a quaternion."),
    def<RotvecFromQuatDeg>("rotvec_from_quat_deg", "(4)->(3)", "Canonical rotation vector in degrees (norm <= 180) of a quaternion."),
};

}  // namespace

extern const GufuncTable axis_angle_table{rows, sizeof(rows) / sizeof(rows[0])};

}  // namespace rigidkit
