// gufuncs of the Euler-angle family: one gufunc per function and angle unit,
// the sequence (all 24 conventions) a scalar code operand (see euler.hpp).
// The inverse maps are templates on the storage type (def<template> in
// gufunc.hpp): their lock threshold is in eps of the stored dtype, and their
// angles are made canonical as stored.
#include <type_traits>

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

/// Radians, in lanes: a block of kLanes elements with one sequence and no
/// element at a lock takes euler_entries + euler_regular on Vec operands, the
/// source euler_from_matrix runs on one double (so the bits are the same);
/// any other block takes euler_from_matrix element by element.
template <class S>
struct EulerFromMatrixLanes {
  static constexpr int nin = 3, nout = 1;
  static constexpr Core core[4] = {{3, 3}, {}, {}, {3}};
  static constexpr bool lanes = true;
  template <class V>
  RK_INLINE static Mask<V> run(const V* const* in, V* const* out) noexcept {
    if constexpr (std::is_same_v<V, double>) {
      return euler_from_matrix<S, false>(in[0], in[1][0], in[2][0], out[0]);
    } else {
      const V code = in[1][0];
      EulerSeq s;
      bool one_sequence = true;
      for (int l = 1; l < kLanes; ++l) one_sequence = one_sequence && code[l] == code[0];
      if (one_sequence && decode_euler_seq(code[0], s)) {
        const EulerEntries<V> p = euler_entries(in[0], s);
        if (all_of(mnot(euler_locked<S>(p)))) {
          euler_caller_order(euler_regular<S, false>(p), s, out[0]);
          return is_rotation(in[0], in[2][0]);
        }
      }
      Mask<V> valid;
      for (int l = 0; l < kLanes; ++l) {
        double R[9], o[3] = {0.0, 0.0, 0.0};
        for (int k = 0; k < 9; ++k) R[k] = in[0][k][l];
        const bool ok = euler_from_matrix<S, false>(R, code[l], in[2][0][l], o);
        valid[l] = ok ? -1 : 0;
        for (int k = 0; k < 3; ++k) out[0][k][l] = o[k];
      }
      return valid;
    }
  }
};

template <class S, bool Degrees>
struct EulerFromQuat {
  static constexpr int nin = 2, nout = 1;
  static constexpr Core core[3] = {{4}, {}, {3}};
  template <class T>
  static bool run(const T* const* in, T* const* out) noexcept { return euler_from_quat<S, Degrees>(in[0], in[1][0], out[0]); }
};

/// Radians, in lanes, as EulerFromMatrixLanes: a block of kLanes elements
/// with one sequence, all valid and none at a lock, takes the matrix
/// (matrix_from_quat_exact, or for float32 data matrix_from_quat, as the
/// scalar source) and euler_entries + euler_regular on Vec operands; any
/// other block takes euler_from_quat element by element.  The scalar source
/// runs the same templates on one double, so the bits are the same.
template <class S>
struct EulerFromQuatLanes {
  static constexpr int nin = 2, nout = 1;
  static constexpr Core core[3] = {{4}, {}, {3}};
  static constexpr bool lanes = true;
  template <class V>
  RK_INLINE static Mask<V> run(const V* const* in, V* const* out) noexcept {
    if constexpr (std::is_same_v<V, double>) {
      return euler_from_quat<S, false>(in[0], in[1][0], out[0]);
    } else {
      const V code = in[1][0];
      EulerSeq s;
      bool one_sequence = true;
      for (int l = 1; l < kLanes; ++l) one_sequence = one_sequence && code[l] == code[0];
      if (one_sequence && decode_euler_seq(code[0], s)) {
        V R[9];
        const Mask<V> ok = sizeof(S) < sizeof(double) ? matrix_from_quat(in[0], R) : matrix_from_quat_exact(in[0], R);
        if (all_of(ok)) {
          const EulerEntries<V> p = euler_entries(R, s);
          if (all_of(mnot(euler_locked<S>(p)))) {
            euler_caller_order(euler_regular<S, false>(p), s, out[0]);
            return ok;
          }
        }
      }
      Mask<V> valid;
      for (int l = 0; l < kLanes; ++l) {
        double q[4], o[3] = {0.0, 0.0, 0.0};
        for (int k = 0; k < 4; ++k) q[k] = in[0][k][l];
        const bool ok = euler_from_quat<S, false>(q, code[l], o);
        valid[l] = ok ? -1 : 0;
        for (int k = 0; k < 3; ++k) out[0][k][l] = o[k];
      }
      return valid;
    }
  }
};

template <class S, bool Degrees>
struct EulerSolutionsT {
  static constexpr int nin = 3, nout = 2;
  static constexpr Core core[5] = {{3, 3}, {}, {}, {2, 3}, {0, 0, true}};
  template <class T>
  static bool run(const T* const* in, T* const* out) noexcept {
    return euler_solutions<S, Degrees>(in[0], in[1][0], in[2][0], out[0], out[1][0]);
  }
};
template <class S> using EulerSolutions = EulerSolutionsT<S, false>;
template <class S> using EulerSolutionsDeg = EulerSolutionsT<S, true>;

template <class S> using EulerFromMatrixRad = EulerFromMatrixLanes<S>;
template <class S> using EulerFromMatrixDeg = EulerFromMatrix<S, true>;
template <class S> using EulerFromQuatRad = EulerFromQuatLanes<S>;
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
    def<EulerSolutionsDeg>("euler_solutions_deg", "(3,3),(),()->(2,3),()", "Both Euler branches in degrees and the status."),
};

}  // namespace

extern const GufuncTable euler_table{rows, sizeof(rows) / sizeof(rows[0])};

}  // namespace rigidkit
