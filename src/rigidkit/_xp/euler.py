"""Euler angles on the Array API: the same functions, arguments and maths as
``_kernels/euler.hpp`` (Bernardes & Viollet's method on Shepperd's
quaternion, every angle one atan2).  The sequence code is a Python number
(one sequence per call), decoded here once; branches of the kernels become
``where`` selections."""

from __future__ import annotations

import math

from ._common import all_finite, common, nan_where
from .coordinates import _atan2_deg
from .matrices import _stack_matrix, sincos_deg
from .quaternions import canonicalize, hamilton, quat_from_matrix, quat_normalize

_REGULAR, _GIMBAL_LOCK = 0, 3
_LOCK_EPS = 1.0  # as kLockEps in euler.hpp
_SQRT2 = math.sqrt(2.0)


def _decode(code):
    """(i, j, k, proper, extrinsic, parity) of the intrinsic product, or None."""
    c = float(code)
    if not (0 <= c < 54) or c != math.floor(c):
        return None
    c = int(c)
    extrinsic, c = c >= 27, c % 27
    a0, a1, a2 = c // 9, (c // 3) % 3, c % 3
    if a0 == a1 or a1 == a2:
        return None
    i, k = (a2, a0) if extrinsic else (a0, a2)
    return i, a1, k, i == k, extrinsic, 1 if (a1 - i) % 3 == 1 else -1


def _sincos(xp, a, degrees):
    return sincos_deg(xp, a) if degrees else (xp.sin(a), xp.cos(a))


def _atan2(xp, y, x, degrees):
    return _atan2_deg(xp, y, x) if degrees else xp.atan2(y, x)


def _elementary(xp, axis, s, c):
    one, zero = xp.ones_like(s), xp.zeros_like(s)
    if axis == 0:
        rows = [one, zero, zero, zero, c, -s, zero, s, c]
    elif axis == 1:
        rows = [c, zero, s, zero, one, zero, -s, zero, c]
    else:
        rows = [c, -s, zero, s, c, zero, zero, zero, one]
    return _stack_matrix(xp, rows)


def _inputs(t, code):
    xp, (t,) = common(t)
    seq = _decode(code)
    ok = all_finite(xp, t, 1) & (seq is not None)
    t = xp.where(ok[..., None], t, xp.zeros_like(t))
    seq = seq or (0, 1, 2, False, False, 1)
    ext = seq[4]
    a, b, g = (t[..., 2], t[..., 1], t[..., 0]) if ext else (t[..., 0], t[..., 1], t[..., 2])
    return xp, seq, ok, a, b, g


def _matrix_from_euler(t, code, degrees):
    xp, (i, j, k, *_), ok, a, b, g = _inputs(t, code)
    A = _elementary(xp, i, *_sincos(xp, a, degrees))
    B = _elementary(xp, j, *_sincos(xp, b, degrees))
    C = _elementary(xp, k, *_sincos(xp, g, degrees))
    return nan_where(xp, ok, (A @ B) @ C, 2)


def _quat_from_euler(t, code, degrees):
    xp, (i, j, k, *_), ok, a, b, g = _inputs(t, code)

    def q(axis, angle):
        s, c = _sincos(xp, 0.5 * angle, degrees)
        zero = xp.zeros_like(s)
        comps = [c, zero, zero, zero]
        comps[1 + axis] = s
        return xp.stack(comps, axis=-1)

    p = hamilton(xp, hamilton(xp, q(i, a), q(j, b)), q(k, g))
    return nan_where(xp, ok, canonicalize(xp, p), 1)


def _canonical_angle(xp, x, degrees):
    half = 180.0 if degrees else math.pi
    return xp.where(x <= -xp.asarray(half, dtype=x.dtype), xp.full_like(x, half), x + 0.0)


def _add_half_turn(xp, x):
    return xp.where(x > 0, (x - math.pi) - 1.2246467991473532e-16, (x + math.pi) + 1.2246467991473532e-16)


def _euler_of_unit_quat(xp, q, seq, degrees):
    """(first branch (..., 3), second branch (..., 3), locked (...)), as
    euler_of_unit_quat in euler.hpp."""
    i, j, k, proper, extrinsic, eps = seq
    m = 3 - i - j if proper else k
    w, qi, qj, qk = q[..., 0], q[..., 1 + i], q[..., 1 + j], q[..., 1 + m]
    if proper:
        a, b, c, d, n = w, qi, qj, eps * qk, 1.0
    else:
        a, b, c, d, n = w - qj, qi - eps * qk, w + qj, qi + eps * qk, _SQRT2
    hab = xp.sqrt(a * a + b * b)
    hcd = xp.sqrt(c * c + d * d)
    if proper:
        beta = 2.0 * _atan2(xp, hcd, hab, degrees)
    else:
        beta = _atan2(xp, 2.0 * (w * qj + eps * (qi * qk)), hab * hcd, degrees)
    lock = _LOCK_EPS * float(xp.finfo(q.dtype).eps) * n
    lock0, lock_pi = hcd <= lock, hab <= lock
    locked = lock0 | lock_pi
    alpha_lock = xp.where(lock0, _atan2(xp, 2.0 * a * b, (a - b) * (a + b), degrees),
                          _atan2(xp, 2.0 * c * d, (c - d) * (c + d), degrees))  # fmt: skip
    sgp = xp.where(lock0, xp.ones_like(a), -xp.ones_like(a))
    sigma = sgp if proper else -eps * sgp
    alpha = _atan2(xp, a * d + b * c, a * c - b * d, degrees)
    gp = _atan2(xp, b * c - a * d, a * c + b * d, degrees)
    gamma = gp if proper else -eps * gp
    alpha, gamma = _canonical_angle(xp, alpha, degrees), _canonical_angle(xp, gamma, degrees)
    u1, u3 = (gamma, alpha) if extrinsic else (alpha, gamma)
    beta = beta + 0.0
    cu = _canonical_angle(xp, sigma * alpha_lock if extrinsic else alpha_lock, degrees)
    zero = xp.zeros_like(beta)
    first = xp.stack([xp.where(locked, cu, u1), beta, xp.where(locked, zero, u3)], axis=-1)
    if degrees:
        return first, None, locked
    b2 = 0.0 - beta if proper else _canonical_angle(xp, 0.0 - _add_half_turn(xp, beta), False)
    second = xp.stack(
        [
            xp.where(locked, zero, _canonical_angle(xp, _add_half_turn(xp, u1), False)),
            xp.where(locked, beta, b2),
            xp.where(locked, _canonical_angle(xp, sigma * cu, False), _canonical_angle(xp, _add_half_turn(xp, u3), False)),
        ],
        axis=-1,
    )
    return first, second, locked


def _from_quat(q, code, degrees):
    xp, (q,) = common(q)
    seq = _decode(code)
    u = quat_normalize(q)
    ok = xp.isfinite(u[..., 0]) & (seq is not None)
    u = xp.where(ok[..., None], u, xp.zeros_like(u) + xp.asarray([1.0, 0.0, 0.0, 0.0], dtype=u.dtype))
    first, _, _ = _euler_of_unit_quat(xp, u, seq or (0, 1, 2, False, False, 1), degrees)
    return nan_where(xp, ok, first, 1)


def _of_matrix(R, code, tol):
    xp, (R,) = common(R)
    seq = _decode(code)
    q = quat_from_matrix(R, tol)
    ok = xp.isfinite(q[..., 0]) & (seq is not None)
    q = xp.where(ok[..., None], q, xp.zeros_like(q) + xp.asarray([1.0, 0.0, 0.0, 0.0], dtype=q.dtype))
    return xp, q, ok, seq or (0, 1, 2, False, False, 1)


def _from_matrix(R, code, tol, degrees):
    xp, q, ok, seq = _of_matrix(R, code, tol)
    first, _, _ = _euler_of_unit_quat(xp, q, seq, degrees)
    return nan_where(xp, ok, first, 1)


def matrix_from_euler(angles, code):
    return _matrix_from_euler(angles, code, False)


def matrix_from_euler_deg(angles, code):
    return _matrix_from_euler(angles, code, True)


def quat_from_euler(angles, code):
    return _quat_from_euler(angles, code, False)


def quat_from_euler_deg(angles, code):
    return _quat_from_euler(angles, code, True)


def euler_from_matrix(R, code, tol):
    return _from_matrix(R, code, tol, False)


def euler_from_matrix_deg(R, code, tol):
    return _from_matrix(R, code, tol, True)


def euler_from_quat(q, code):
    return _from_quat(q, code, False)


def euler_from_quat_deg(q, code):
    return _from_quat(q, code, True)


def euler_solutions(R, code, tol):
    xp, q, ok, seq = _of_matrix(R, code, tol)
    first, second, locked = _euler_of_unit_quat(xp, q, seq, False)
    angles = xp.stack([first, second], axis=-2)
    zero = xp.zeros(locked.shape, dtype=xp.int8)
    status = xp.where(ok & locked, zero + _GIMBAL_LOCK, zero + _REGULAR)
    return nan_where(xp, ok, angles, 2), status
