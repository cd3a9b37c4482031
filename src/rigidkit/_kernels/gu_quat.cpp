// gufuncs of the unit-quaternion family.
#include <type_traits>

#include "gufunc.hpp"
#include "quat.hpp"

namespace rigidkit {
namespace {

struct MatrixFromQuat {
  static constexpr int nin = 1, nout = 1;
  static constexpr Core core[2] = {{4}, {3, 3}};
  static constexpr bool lanes = true;
  template <class V>
  RK_INLINE static Mask<V> run(const V* const* in, V* const* out) noexcept { return matrix_from_quat(in[0], out[0]); }
};

struct QuatFromMatrix {
  static constexpr int nin = 2, nout = 1;
  static constexpr Core core[3] = {{3, 3}, {}, {4}};
  static constexpr bool lanes = true;
  template <class V>
  RK_INLINE static Mask<V> run(const V* const* in, V* const* out) noexcept { return quat_from_matrix(in[0], in[1][0], out[0]); }
};

struct QuatMul {
  static constexpr int nin = 2, nout = 1;
  static constexpr Core core[3] = {{4}, {4}, {4}};
  static constexpr bool lanes = true;
  template <class V>
  RK_INLINE static Mask<V> run(const V* const* in, V* const* out) noexcept { return quat_mul(in[0], in[1], out[0]); }
};

struct QuatApply {
  static constexpr int nin = 2, nout = 1;
  static constexpr Core core[3] = {{4}, {3}, {3}};
  static constexpr bool lanes = true;
  static constexpr bool checks_finite_outputs = true;
  template <class V>
  RK_INLINE static Mask<V> run(const V* const* in, V* const* out) noexcept { return quat_apply(in[0], in[1], out[0]); }
};

/// (x, y, z, w) -> (w, x, y, z)/|q|: a scalar-last quaternion (scipy's, ROS's,
/// Eigen's coefficient order) read as rigidkit's, normalised as
/// quat_normalize does (the same template: the same bits as quat_normalize of
/// the reordered components), its sign kept; one pass over the data.
struct QuatFromXyzw {
  static constexpr int nin = 1, nout = 1;
  static constexpr Core core[2] = {{4}, {4}};
  static constexpr bool lanes = true;
  template <class V>
  RK_INLINE static Mask<V> run(const V* const* in, V* const* out) noexcept {
    const V q[4] = {in[0][3], in[0][0], in[0][1], in[0][2]};
    const Mask<V> ok = all_finite(q, 4);
    return mand(ok, normalize(q, 4, out[0]));
  }
};

/// (w, x, y, z) -> (x, y, z, w), the components unchanged (exact): a
/// quaternion in scalar-last order.  Invalid as every quaternion operand is:
/// a NaN or infinite component, or all four zero.
struct QuatToXyzw {
  static constexpr int nin = 1, nout = 1;
  static constexpr Core core[2] = {{4}, {4}};
  static constexpr bool lanes = true;
  template <class V>
  RK_INLINE static Mask<V> run(const V* const* in, V* const* out) noexcept {
    const V* q = in[0];
    for (int k = 0; k < 3; ++k) out[0][k] = q[k + 1];
    out[0][3] = q[0];
    const Mask<V> nonzero = mor(mor(q[0] != 0.0, q[1] != 0.0), mor(q[2] != 0.0, q[3] != 0.0));
    return mand(all_finite(q, 4), nonzero);
  }
};

/// A quaternion in, a quaternion out: F computes in double, as every kernel
/// does (Compute in gufunc.hpp: float32 data too).
template <bool (*F)(const double*, double*)>
struct Unary4 {
  static constexpr int nin = 1, nout = 1;
  static constexpr Core core[2] = {{4}, {4}};
  template <class T>
  static bool run(const T* const* in, T* const* out) noexcept {
    static_assert(std::is_same_v<T, double>, "kernels compute in double");
    return F(in[0], out[0]);
  }
};

template <bool Degrees>
struct QuatFromAxisAngle {
  static constexpr int nin = 2, nout = 1;
  static constexpr Core core[3] = {{}, {3}, {4}};
  static constexpr bool lanes = !Degrees;
  template <class V>
  RK_INLINE static Mask<V> run(const V* const* in, V* const* out) noexcept {
    return quat_from_axis_angle<Degrees>(in[0][0], in[1], out[0]);
  }
};

struct QuatSlerp {
  static constexpr int nin = 3, nout = 1;
  static constexpr Core core[4] = {{4}, {4}, {}, {4}};
  template <class T>
  static bool run(const T* const* in, T* const* out) noexcept { return quat_slerp(in[0], in[1], in[2][0], out[0]); }
};

struct MrpFromQuat {
  static constexpr int nin = 1, nout = 1;
  static constexpr Core core[2] = {{4}, {3}};
  static constexpr bool lanes = true;
  template <class V>
  RK_INLINE static Mask<V> run(const V* const* in, V* const* out) noexcept { return mrp_from_quat(in[0], out[0]); }
};

struct ShadowMrpFromQuat {
  static constexpr int nin = 1, nout = 1;
  static constexpr Core core[2] = {{4}, {3}};
  static constexpr bool lanes = true;
  template <class V>
  RK_INLINE static Mask<V> run(const V* const* in, V* const* out) noexcept { return shadow_mrp_from_quat(in[0], out[0]); }
};

struct QuatFromMrp {
  static constexpr int nin = 1, nout = 1;
  static constexpr Core core[2] = {{3}, {4}};
  static constexpr bool lanes = true;
  template <class V>
  RK_INLINE static Mask<V> run(const V* const* in, V* const* out) noexcept { return quat_from_mrp(in[0], out[0]); }
};

struct QuatPow {
  static constexpr int nin = 2, nout = 1;
  static constexpr Core core[3] = {{4}, {}, {4}};
  template <class T>
  static bool run(const T* const* in, T* const* out) noexcept { return quat_pow(in[0], in[1][0], out[0]); }
};

const GufuncDef rows[] = {
    def<MatrixFromQuat>("matrix_from_quat", "(4)->(3,3)", "R of the quaternion q/|q| (w, x, y, z)."),
    def<QuatFromMatrix>("quat_from_matrix", "(3,3),()->(4)", "Canonical unit quaternion (w, x, y, z) of a rotation matrix."),
    def<QuatMul>("quat_mul", "(4),(4)->(4)", "Normalised Hamilton product p (x) q."),
    def<QuatApply>("quat_apply", "(4),(3)->(3)", "Rotate v by the quaternion q/|q|."),
    def<Unary4<quat_conj<double>>>("quat_conj", "(4)->(4)", "Conjugate (w, -x, -y, -z)."),
    def<Unary4<quat_inv<double>>>("quat_inv", "(4)->(4)", "Inverse q*/|q|^2."),
    def<Unary4<quat_normalize<double>>>("quat_normalize", "(4)->(4)", "q/|q|, sign kept."),
    def<Unary4<quat_canonical<double>>>("quat_canonical", "(4)->(4)", "q/|q| with the canonical sign."),
    def<QuatFromXyzw>("quat_from_xyzw", "(4)->(4)", "(x, y, z, w) -> (w, x, y, z)/|q|, sign kept."),
    def<QuatToXyzw>("quat_to_xyzw", "(4)->(4)", "(w, x, y, z) -> (x, y, z, w), unchanged."),
    def<QuatFromAxisAngle<false>>("quat_from_axis_angle", "(),(3)->(4)", "Canonical quaternion of the rotation by theta about axis."),
    def<QuatFromAxisAngle<true>>("quat_from_axis_angle_deg", "(),(3)->(4)", "The same with theta in degrees (w = 0 exactly at 180)."),
    def<QuatSlerp>("slerp", "(4),(4),()->(4)", "Spherical linear interpolation from p to q at t (shorter arc)."),
    // issue 14 (mrp): modified Rodrigues parameters and powers
    def<MrpFromQuat>("mrp_from_quat", "(4)->(3)", "Modified Rodrigues parameters (|p| <= 1) of the canonical quaternion."),
    def<ShadowMrpFromQuat>("shadow_mrp_from_quat", "(4)->(3)", "The shadow set -p/|p|^2 (|p| >= 1) of the MRP."),
    def<QuatFromMrp>("quat_from_mrp", "(3)->(4)", "Canonical quaternion of modified Rodrigues parameters (either set)."),
    def<QuatPow>("quat_pow", "(4),()->(4)", "q^t: the rotation by t*theta about the canonical axis (shorter arc)."),
};

}  // namespace

extern const GufuncTable quat_table{rows, sizeof(rows) / sizeof(rows[0])};

}  // namespace rigidkit
