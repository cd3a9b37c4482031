// gufuncs of the Euler-angle family: one gufunc per function and angle unit,
// the sequence (all 24 conventions) a scalar code operand (see euler.hpp).
// The inverse maps are templates on the storage type (def<template> in
// gufunc.hpp): their lock threshold is in eps of the stored dtype, and their
// angles are made canonical as stored.
#include "euler.hpp"
#include "gufunc.hpp"

namespace rigidkit {
namespace {

template <bool Degrees>
struct MatrixFromEuler {
  static constexpr int nin = 2, nout = 1;
  static constexpr Core core[3] = {{3}, {}, {3, 3}};
  template <class T>
  static bool run(const T* const* in, T* const* out) noexcept { return matrix_from_euler<Degrees>(in[0], in[1][0], out[0]); }
};

template <bool Degrees>
struct QuatFromEuler {
  static constexpr int nin = 2, nout = 1;
  static constexpr Core core[3] = {{3}, {}, {4}};
  template <class T>
  static bool run(const T* const* in, T* const* out) noexcept { return quat_from_euler<Degrees>(in[0], in[1][0], out[0]); }
};

template <class S, bool Degrees>
struct EulerFromMatrix {
  static constexpr int nin = 3, nout = 1;
  static constexpr Core core[4] = {{3, 3}, {}, {}, {3}};
  template <class T>
  static bool run(const T* const* in, T* const* out) noexcept {
    return euler_from_matrix<S, Degrees>(in[0], in[1][0], in[2][0], out[0]);
  }
};

template <class S, bool Degrees>
struct EulerFromQuat {
  static constexpr int nin = 2, nout = 1;
  static constexpr Core core[3] = {{4}, {}, {3}};
  template <class T>
  static bool run(const T* const* in, T* const* out) noexcept { return euler_from_quat<S, Degrees>(in[0], in[1][0], out[0]); }
};

template <class S>
struct EulerSolutions {
  static constexpr int nin = 3, nout = 2;
  static constexpr Core core[5] = {{3, 3}, {}, {}, {2, 3}, {0, 0, true}};
  template <class T>
  static bool run(const T* const* in, T* const* out) noexcept {
    return euler_solutions<S>(in[0], in[1][0], in[2][0], out[0], out[1][0]);
  }
};

template <class S> using EulerFromMatrixRad = EulerFromMatrix<S, false>;
template <class S> using EulerFromMatrixDeg = EulerFromMatrix<S, true>;
template <class S> using EulerFromQuatRad = EulerFromQuat<S, false>;
template <class S> using EulerFromQuatDeg = EulerFromQuat<S, true>;

const GufuncDef rows[] = {
    def<MatrixFromEuler<false>>("matrix_from_euler", "(3),()->(3,3)",
                                "R of Euler angles (radians); the second operand is the sequence code."),
    def<MatrixFromEuler<true>>("matrix_from_euler_deg", "(3),()->(3,3)",
                               "R of Euler angles in degrees (exact at multiples of 90); sequence code."),
    def<QuatFromEuler<false>>("quat_from_euler", "(3),()->(4)", "Canonical quaternion of Euler angles (radians)."),
    def<QuatFromEuler<true>>("quat_from_euler_deg", "(3),()->(4)", "Canonical quaternion of Euler angles in degrees."),
    def<EulerFromMatrixRad>("euler_from_matrix", "(3,3),(),()->(3)", "Canonical Euler angles (radians) of a rotation matrix."),
    def<EulerFromMatrixDeg>("euler_from_matrix_deg", "(3,3),(),()->(3)", "Canonical Euler angles in degrees of a rotation matrix."),
    def<EulerFromQuatRad>("euler_from_quat", "(4),()->(3)", "Canonical Euler angles (radians) of a quaternion."),
    def<EulerFromQuatDeg>("euler_from_quat_deg", "(4),()->(3)", "Canonical Euler angles in degrees of a quaternion."),
    def<EulerSolutions>("euler_solutions", "(3,3),(),()->(2,3),()", "Both Euler branches (radians) and the status."),
};

}  // namespace

extern const GufuncTable euler_table{rows, sizeof(rows) / sizeof(rows[0])};

}  // namespace rigidkit
