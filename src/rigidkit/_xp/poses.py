"""Poses (homogeneous transforms) on the Array API: the same functions and
maths as ``_kernels/pose.hpp`` (the rotation part of the logarithm through
Shepperd's quaternion, as rotvec_from_matrix)."""

from __future__ import annotations

from .._kernels._gufuncs import POSE_COT_SERIES, POSE_COT_SERIES_BELOW, POSE_SIN_SERIES, POSE_SIN_SERIES_BELOW
from ._common import COSC, LOGC, SERIES_BELOW, SINC3, accurate_norm3, all_finite, common, horner, nan_where, scaled_norm2
from .axis_angle import matrix_series, rotation_of_unit_axis, rotvec_parts_from_matrix
from .matrices import is_rotation, rotation_deviation

# Series of (θ − sin θ)/θ³ on θ < 2 and of (sin h − h cos h)/h³ on h < 1: the
# coefficients and thresholds of pose.hpp (pose_detail), exported by the kernels.
_SIN_SERIES, _COT_SERIES = POSE_SIN_SERIES, POSE_COT_SERIES


def _horner(coeffs, x):
    s = coeffs[-1] + 0.0 * x
    for c in reversed(coeffs[:-1]):
        s = s * x + c
    return s


def _cross(xp, a, b):
    a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    return xp.stack([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0], axis=-1)


def _join(xp, R, p):
    """[[R, p], [0 0 0 1]] from (..., 3, 3) and (..., 3), the last row exact."""
    R, p = _broadcast(xp, R, p)
    top = xp.concat([R, p[..., None]], axis=-1)
    last = xp.zeros((*top.shape[:-2], 1, 4), dtype=top.dtype) + xp.asarray([0.0, 0.0, 0.0, 1.0], dtype=top.dtype)
    return xp.concat([top, last], axis=-2)


def _broadcast(xp, R, p):
    batch = tuple(xp.broadcast_arrays(R[..., 0, 0], p[..., 0])[0].shape)
    return xp.broadcast_to(R, (*batch, 3, 3)), xp.broadcast_to(p, (*batch, 3))


def _finite_or_zero(xp, a, ok, core_ndim):
    for _ in range(core_ndim):
        ok = ok[..., None]
    return xp.where(ok, a, xp.zeros_like(a))


def _last_row_deviation(xp, T):
    row = T[..., 3, :] - xp.asarray([0.0, 0.0, 0.0, 1.0], dtype=T.dtype)
    return xp.max(xp.abs(row), axis=-1)


def transform_from(R, p, tol):
    xp, (R, p) = common(R, p)
    ok = is_rotation(R, tol) & all_finite(xp, p, 1)
    T = _join(xp, R, p)
    ok = xp.broadcast_to(ok, T.shape[:-2])
    return nan_where(xp, ok, T, 2)


def is_transform(T, tol):
    xp, (T,) = common(T)
    finite = all_finite(xp, T, 2)
    T0 = _finite_or_zero(xp, T, finite, 2)
    return finite & (_last_row_deviation(xp, T0) <= tol) & is_rotation(T0[..., :3, :3], tol)


def transform_parts(T, tol):
    xp, (T,) = common(T)
    ok = is_transform(T, tol)
    return nan_where(xp, ok, T[..., :3, :3], 2), nan_where(xp, ok, T[..., :3, 3], 1)


def transform_deviation(T):
    """(max |last row − (0, 0, 0, 1)|, max |RᵀR − I|, det R); NaN for non-finite T."""
    xp, (T,) = common(T)
    ok = all_finite(xp, T, 2)
    T0 = _finite_or_zero(xp, T, ok, 2)
    dev = rotation_deviation(T0[..., :3, :3])  # (inf, NaN) beyond the rotation test's entry bound, as the kernel
    out = xp.stack([_last_row_deviation(xp, T0), dev[..., 0], dev[..., 1]], axis=-1)
    return nan_where(xp, ok, out, 1)


def transform_mul(A, B):
    xp, (A, B) = common(A, B)
    okA, okB = all_finite(xp, A, 2), all_finite(xp, B, 2)
    A, B = _finite_or_zero(xp, A, okA, 2), _finite_or_zero(xp, B, okB, 2)
    R = xp.matmul(A[..., :3, :3], B[..., :3, :3])
    p = xp.matmul(A[..., :3, :3], B[..., :3, 3:])[..., 0] + A[..., :3, 3]
    return nan_where(xp, okA & okB, _join(xp, R, p), 2)


def transform_inv(T, tol):
    xp, (T,) = common(T)
    ok = is_transform(T, tol)
    T = _finite_or_zero(xp, T, ok, 2)
    Rt = xp.matrix_transpose(T[..., :3, :3])
    p = 0.0 - xp.matmul(Rt, T[..., :3, 3:])[..., 0]
    return nan_where(xp, ok, _join(xp, Rt, p), 2)


def transform_apply(T, p):
    xp, (T, p) = common(T, p)
    okT, okp = all_finite(xp, T, 2), all_finite(xp, p, 1)
    T, p = _finite_or_zero(xp, T, okT, 2), _finite_or_zero(xp, p, okp, 1)
    out = xp.matmul(T[..., :3, :3], p[..., None])[..., 0] + T[..., :3, 3]
    return nan_where(xp, okT & okp, out, 1)


def transform_exp(xi):
    xp, (xi,) = common(xi)
    ok = all_finite(xp, xi, 1)
    xi = _finite_or_zero(xp, xi, ok, 1)
    w, v = xi[..., :3], xi[..., 3:]
    u, n2, scale = scaled_norm2(xp, w)
    theta = xp.sqrt(n2) * scale
    ok = ok & xp.isfinite(theta)
    # Below SERIES_BELOW the series branch (as matrix_from_rotvec's): R of
    # the rotation vector, p = v + B ω×v + D ω×(ω×v) with B = (1 − cos θ)/θ²,
    # D = (θ − sin θ)/θ³ in x = θ²; the regular branch is given ω = e_x there
    # (the double where: no NaN from the backward pass of |ω| at ω = 0).
    small = theta < SERIES_BELOW  # also the invalid elements (zeroed), not an overflowing |ω|
    ws = xp.where(small[..., None], w, xp.zeros_like(w))
    x = xp.sum(ws * ws, axis=-1)
    wv = _cross(xp, ws, v)
    p_series = v + (horner(COSC, x)[..., None] * wv + horner(SINC3, x)[..., None] * _cross(xp, ws, wv))
    ex = xp.zeros_like(u) + xp.asarray([1.0, 0.0, 0.0], dtype=u.dtype)
    u = xp.where(small[..., None], ex, u)
    one = xp.ones_like(n2)
    n2, scale = xp.where(small, one, n2), xp.where(small, one, scale)
    n = accurate_norm3(xp, u)
    theta = xp.where(ok, n * scale, xp.zeros_like(n2))
    u = u / n[..., None]  # by division, as the kernel (see there)
    R = xp.where(small[..., None, None], matrix_series(xp, ws, x), rotation_of_unit_axis(xp, theta, u))
    h = 0.5 * theta
    sh, ch = xp.sin(h), xp.cos(h)
    hpos = h > 0
    sinc = xp.where(hpos, sh / xp.where(hpos, h, xp.ones_like(h)), xp.ones_like(h))
    b = sh * sinc
    below = theta < POSE_SIN_SERIES_BELOW
    ts = xp.where(below, theta, xp.zeros_like(theta))
    t2 = ts * ts
    c_series = t2 * _horner(_SIN_SERIES, t2)
    c_direct = 1.0 - (2.0 * sh * ch) / xp.where(below, xp.full_like(theta, 2.0), theta)
    c = xp.where(below, c_series, c_direct)
    uv = _cross(xp, u, v)
    uuv = _cross(xp, u, uv)
    p = v + (b[..., None] * uv + c[..., None] * uuv)
    p = xp.where(small[..., None], p_series, p)
    return nan_where(xp, ok, _join(xp, R, p), 2)


def transform_log(T, tol):
    xp, (T,) = common(T)
    finite = all_finite(xp, T, 2)
    T0 = _finite_or_zero(xp, T, finite, 2)
    omega, theta, r, okR = rotvec_parts_from_matrix(T0[..., :3, :3], tol)
    ok = finite & (_last_row_deviation(xp, T0) <= tol) & okR
    theta = xp.where(ok, theta, xp.zeros_like(theta))
    r = _finite_or_zero(xp, r, ok, 1)
    omega = _finite_or_zero(xp, omega, ok, 1)
    p = _finite_or_zero(xp, T0[..., :3, 3], ok, 1)
    h = 0.5 * theta
    sh, ch = xp.sin(h), xp.cos(h)
    below = h < POSE_COT_SERIES_BELOW
    hs = xp.where(below, h, xp.zeros_like(h))
    hpos = h > 0
    h_over_sin = xp.where(hpos, h / xp.where(hpos, sh, xp.ones_like(sh)), xp.ones_like(h))
    d_series = (hs * hs) * _horner(_COT_SERIES, hs * hs) * h_over_sin
    d_direct = 1.0 - (h * ch) / xp.where(below, xp.ones_like(sh), sh)
    d = xp.where(below, d_series, d_direct)
    rp = _cross(xp, r, p)
    rrp = _cross(xp, r, rp)
    v = p + (d[..., None] * rrp - h[..., None] * rp)
    # Below SERIES_BELOW, in ω itself: v = p − ω×p/2 + E ω×(ω×p), E = (1 −
    # h cot h)/θ² a series in θ² (smooth at the identity, where θ and r have
    # no derivative; the regular branch is NaN-free there, its where guards).
    small = theta < SERIES_BELOW
    ws = xp.where(small[..., None], omega, xp.zeros_like(omega))
    wp = _cross(xp, ws, p)
    v_series = p + (horner(LOGC, xp.sum(ws * ws, axis=-1))[..., None] * _cross(xp, ws, wp) - 0.5 * wp)
    v = xp.where(small[..., None], v_series, v)
    xi = xp.concat([omega, v], axis=-1)
    return nan_where(xp, ok, xi, 1)
