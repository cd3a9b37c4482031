"""Axis-angle and rotation vectors on the Array API: the same functions and
maths as ``_kernels/axis_angle.hpp`` (the inverse problem goes through
Shepperd's quaternion, as there)."""

from __future__ import annotations

import math

from ._common import all_finite, common, nan_where, normalize, normalize3_accurate, scaled_norm2
from .quaternions import canonicalize, quat_canonical, quat_from_matrix

_REGULAR, _AXIS_UNDEFINED, _HALF_TURN = 0, 1, 2


def _unit_axis(xp, angle, axis):
    """(r, ok) for r = axis/|axis| (normalize3_accurate); a zero axis is valid
    only with θ = 0 (r = 0)."""
    finite = all_finite(xp, axis, 1)
    r, _, _, nonzero = normalize3_accurate(xp, xp.where(finite[..., None], axis, xp.ones_like(axis)))
    ok = finite & (nonzero | (angle == 0))
    return xp.where(nonzero[..., None], r, xp.zeros_like(r)), ok


def _half_angle_terms(xp, angle):
    """(C, c, s, big) as half_angle_terms in axis_angle.hpp: C = 1 − cos θ
    as 2 sin²(θ/2) up to C = 1 and 2 − 2 cos²(θ/2) beyond, c = 1 − C."""
    sh, ch = xp.sin(0.5 * angle), xp.cos(0.5 * angle)
    sh2 = sh * sh
    C = xp.where(sh2 <= 0.5, 2.0 * sh2, 2.0 - 2.0 * (ch * ch))
    return C, 1.0 - C, 2.0 * sh * ch, C > 1.0


def rotation_of_unit_axis(xp, angle, r):
    """R(θ, r) for a unit r, as matrix_from_unit_axis_angle in axis_angle.hpp
    (see there for the error analysis): R_ii = 1 − P_i C up to C = 1 and
    r_i² + P_i c beyond, P_i = r_j² + r_k²."""
    C, c, s, big = _half_angle_terms(xp, angle)
    x, y, z = r[..., 0], r[..., 1], r[..., 2]
    xx, yy, zz = x * x, y * y, z * z
    xyC, xzC, yzC = x * y * C, x * z * C, y * z * C
    P0, P1, P2 = yy + zz, xx + zz, xx + yy
    rows = [
        xp.where(big, xx + P0 * c, 1.0 - P0 * C), xyC - z * s, xzC + y * s,
        xyC + z * s, xp.where(big, yy + P1 * c, 1.0 - P1 * C), yzC - x * s,
        xzC - y * s, yzC + x * s, xp.where(big, zz + P2 * c, 1.0 - P2 * C),
    ]  # fmt: skip
    return xp.stack([xp.stack(rows[3 * i : 3 * i + 3], axis=-1) for i in range(3)], axis=-2)


def matrix_from_axis_angle(angle, axis):
    xp, (angle, axis) = common(angle, axis)
    okt = xp.isfinite(angle)
    angle = xp.where(okt, angle, xp.zeros_like(angle))
    r, ok = _unit_axis(xp, angle, axis)
    angle = xp.where(ok, angle, xp.zeros_like(angle))
    return nan_where(xp, okt & ok, rotation_of_unit_axis(xp, angle, r), 2)


def axis_angle_apply(angle, axis, v):
    """Rodrigues' formula up to C = 1, R(θ, r) v beyond, as the kernel."""
    xp, (angle, axis, v) = common(angle, axis, v)
    okt, okv = xp.isfinite(angle), all_finite(xp, v, 1)
    angle = xp.where(okt, angle, xp.zeros_like(angle))
    v = xp.where(okv[..., None], v, xp.zeros_like(v))
    r, ok = _unit_axis(xp, angle, axis)
    C, _, s, big = _half_angle_terms(xp, angle)
    C, s = C[..., None], s[..., None]
    rv = xp.sum(r * v, axis=-1)[..., None]
    cross = xp.linalg.cross(r, v) if hasattr(xp, "linalg") else _cross(xp, r, v)
    rodrigues = v + (cross * s + C * (r * rv - v))
    R = rotation_of_unit_axis(xp, angle, r)
    Rv = (R[..., 0] * v[..., 0:1] + R[..., 1] * v[..., 1:2]) + R[..., 2] * v[..., 2:3]
    out = xp.where(big[..., None], Rv, rodrigues)
    return nan_where(xp, okt & okv & ok, out, 1)


def _cross(xp, a, b):
    a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    return xp.stack([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0], axis=-1)


def _angle_axis_of_unit_quat(xp, q):
    e, n2, scale = scaled_norm2(xp, q[..., 1:])
    nonzero = n2 > 0
    n = xp.sqrt(xp.where(nonzero, n2, xp.ones_like(n2)))
    theta = xp.where(nonzero, 2.0 * xp.atan2(n * scale, q[..., 0]), xp.zeros_like(n2))
    r = xp.where(nonzero[..., None], e / n[..., None], xp.zeros_like(e))
    return theta, r


def axis_angle_from_matrix(R, tol):
    xp, (R,) = common(R)
    q = quat_from_matrix(R, tol)
    ok = xp.isfinite(q[..., 0])
    theta, r = _angle_axis_of_unit_quat(xp, xp.where(ok[..., None], q, xp.zeros_like(q) + 1.0))
    return nan_where(xp, ok, theta, 0), nan_where(xp, ok, r, 1)


def axis_angle_solutions(R, tol, eps):
    xp, (R,) = common(R)
    q = quat_from_matrix(R, tol)
    ok = xp.isfinite(q[..., 0])
    q = xp.where(ok[..., None], q, xp.zeros_like(q) + 1.0)
    theta, r = _angle_axis_of_unit_quat(xp, q)
    identity = theta == 0
    half = (q[..., 0] <= 4.0 * eps) & ~identity
    pi = xp.full_like(theta, math.pi)
    angle = xp.stack([xp.where(half, pi, theta), xp.where(half, pi, -theta)], axis=-1)
    axis = xp.stack([r, 0.0 - r], axis=-2)
    zero = xp.zeros(theta.shape, dtype=xp.int8)
    code = xp.where(identity, zero + _AXIS_UNDEFINED, xp.where(half, zero + _HALF_TURN, zero + _REGULAR))
    status = xp.where(ok, code, zero)  # an invalid element's status is REGULAR, as in the kernels
    return nan_where(xp, ok, angle, 1), nan_where(xp, ok, axis, 2), status


def axis_angle_from_quat(q):
    xp, (q,) = common(q)
    u = quat_canonical(q)
    ok = xp.isfinite(u[..., 0])
    theta, r = _angle_axis_of_unit_quat(xp, xp.where(ok[..., None], u, xp.zeros_like(u) + 1.0))
    return nan_where(xp, ok, theta, 0), nan_where(xp, ok, r, 1)


def _rotvec_norm(xp, v):
    """(|v| without overflow or underflow, v finite and its norm finite)."""
    finite = all_finite(xp, v, 1)
    v = xp.where(finite[..., None], v, xp.zeros_like(v))
    _, n2, scale = scaled_norm2(xp, v)
    theta = xp.sqrt(n2) * scale
    return v, theta, finite & xp.isfinite(theta)


def matrix_from_rotvec(v):
    """R(θ, u) with θ = |v| accurate and u = v/θ by division, as the kernel."""
    xp, (v,) = common(v)
    finite = all_finite(xp, v, 1)
    v = xp.where(finite[..., None], v, xp.zeros_like(v))
    u, n, scale, nonzero = normalize3_accurate(xp, v)
    theta = xp.where(nonzero, n * scale, xp.zeros_like(n))
    ok = finite & xp.isfinite(theta)
    theta = xp.where(ok, theta, xp.zeros_like(theta))
    u = xp.where(nonzero[..., None], u, xp.zeros_like(u))
    return nan_where(xp, ok, rotation_of_unit_axis(xp, theta, u), 2)


def rotvec_from_matrix(R, tol):
    theta, r = axis_angle_from_matrix(R, tol)
    return theta[..., None] * r


def quat_from_rotvec(v):
    xp, (v,) = common(v)
    v, theta, ok = _rotvec_norm(xp, v)
    theta = xp.where(ok, theta, xp.zeros_like(theta))
    r, nonzero = normalize(xp, v)
    h = 0.5 * theta
    q = xp.concat([xp.cos(h)[..., None], xp.sin(h)[..., None] * r], axis=-1)
    q = canonicalize(xp, q)
    identity = xp.zeros_like(q) + xp.asarray([1.0, 0.0, 0.0, 0.0], dtype=q.dtype)
    q = xp.where(nonzero[..., None], q, identity)
    return nan_where(xp, ok, q, 1)


def rotvec_from_quat(q):
    theta, r = axis_angle_from_quat(q)
    return theta[..., None] * r
