"""Euler angles on the Array API: the same functions, arguments and maths as
``_kernels/euler.hpp`` (the angles read off the matrix entries, Shuster &
Markley's form with atan2 everywhere, the determined combination near the
lock from the 2×2 block sums; a quaternion through its matrix formed in
double-double).  The sequence code is a Python number (one sequence per
call), decoded here once; branches of the kernels become ``where``
selections.  Computed in the input's dtype (the kernels compute float32 in
double)."""

from __future__ import annotations

import math

from .._kernels._gufuncs import (
    EULER_DECODED,
    EULER_LOCK_SIGMA,
    EULER_NEAR_LOCK,
    EULER_SEQUENCE_CODES,
    LOCK_EPS,
    STATUS_CODES,
)
from ._common import all_finite, common, nan_where, scaled_norm2, split_constant, two_prod, two_sum
from .coordinates import atan2_deg
from .matrices import is_rotation, sincos_deg, stack_matrix
from .quaternions import canonicalize, hamilton

_REGULAR, _GIMBAL_LOCK = STATUS_CODES["REGULAR"], STATUS_CODES["GIMBAL_LOCK"]
# σ of the lock family per code (the kernels' lock_sigma): (at β = π/2 or 0, at β = −π/2 or π).
_LOCK_SIGMA = {EULER_DECODED[EULER_SEQUENCE_CODES[name]]: sigma for name, sigma in EULER_LOCK_SIGMA.items()}
_TWO_PI_LO = 2.4492935982947064e-16  # 2π − fl(2π)


def _decode(code):
    """(i, j, k, proper, extrinsic, parity) of the intrinsic product, or None
    (the kernels' decoding, decode_euler_code in euler.hpp, exported)."""
    return EULER_DECODED.get(float(code))


def _sincos(xp, a, degrees):
    return sincos_deg(xp, a) if degrees else (xp.sin(a), xp.cos(a))


def _atan2(xp, y, x, degrees):
    return atan2_deg(xp, y, x) if degrees else xp.atan2(y, x)


def _elementary(xp, axis, s, c):
    one, zero = xp.ones_like(s), xp.zeros_like(s)
    if axis == 0:
        rows = [one, zero, zero, zero, c, -s, zero, s, c]
    elif axis == 1:
        rows = [c, zero, s, zero, one, zero, -s, zero, c]
    else:
        rows = [c, -s, zero, s, c, zero, zero, zero, one]
    return stack_matrix(xp, rows)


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


def _add_half_turn(xp, x, degrees=False):
    hi, lo = (180.0, 0.0) if degrees else (math.pi, 1.2246467991473532e-16)
    return xp.where(x > 0, (x - hi) - lo, (x + hi) + lo)


def _wrapped_difference(xp, t, a, degrees, tl=0.0):
    """(t + tl) − a wrapped into [−π, π], rounded once (wrapped_difference in euler.hpp)."""
    s, err = two_sum(t, 0.0 - a)
    err = err + tl
    half = 180.0 if degrees else math.pi
    hi, lo = (360.0, 0.0) if degrees else (2 * math.pi, _TWO_PI_LO)
    r = xp.where(s > half, (s - hi) + (err - lo), xp.where(s <= -half, (s + hi) + (err + lo), s + err))
    return xp.where(r > half, xp.full_like(r, half), r)


def _euler_of_matrix(xp, R, seq, degrees):
    """(first branch (..., 3), second branch (..., 3), locked (...)), as
    euler_of_matrix in euler.hpp."""
    i, j, k, proper, extrinsic, e = seq
    s_upper, s_lower = _LOCK_SIGMA[seq]
    m = 3 - i - j
    eps = float(xp.finfo(R.dtype).eps)

    def E(r, c):
        return R[..., r, c]

    Rii, Rij, Rim, Rji, Rjj, Rjm, Rmi, Rmj, Rmm = (E(i, i), E(i, j), E(i, m), E(j, i), E(j, j), E(j, m), E(m, i), E(m, j), E(m, m))  # fmt: skip
    zero = xp.zeros_like(Rii)
    if proper:
        h = _sqrt0(xp, Rij * Rij + Rim * Rim)
        sb, cb = h, Rii
        ya, xa, yg, xg, gsign = Rji, 0.0 - e * Rmi, Rij, e * Rim, 1.0
        pos = Rii >= 0
        ty = xp.where(pos, e * (Rmj - Rjm), e * (Rmj + Rjm))
        tx = xp.where(pos, Rjj + Rmm, Rjj - Rmm)
        sigma = xp.where(pos, s_upper + zero, s_lower + zero)
        frac = xp.abs(Rii)
        beta_row = _atan2(xp, xp.maximum(e * Rim, zero), Rii, degrees)
        beta_col = _atan2(xp, xp.maximum(0.0 - e * Rmi, zero), Rii, degrees)
    else:
        h = _sqrt0(xp, Rii * Rii + Rij * Rij)
        sb, cb = e * Rim, h
        ya, xa, yg, xg, gsign = 0.0 - e * Rjm, Rmm, 0.0 - Rij, Rii, e
        pos = sb >= 0
        ty = xp.where(pos, Rji + e * Rmj, e * Rmj - Rji)
        tx = xp.where(pos, Rjj - e * Rmi, Rjj + e * Rmi)
        sigma = xp.where(pos, s_upper + zero, s_lower + zero)
        frac = xp.abs(sb)
        beta_row = _atan2(xp, sb, xp.maximum(Rii, zero), degrees)
        beta_col = _atan2(xp, sb, xp.maximum(Rmm, zero), degrees)
    locked = h <= LOCK_EPS * eps
    # At the lock the first and third angles are not differentiable (only
    # their combination is): the values there are the locked member's, and so
    # is the gradient, the derivative of (combination, β, 0).  The separate
    # angles' atan2 arguments (both 0 at β = 0) are given (0, 1) there (the
    # double where), so that their backward pass produces no NaN.
    ya, yg = xp.where(locked, zero, ya), xp.where(locked, zero, yg)
    xa, xg = xp.where(locked, zero + 1.0, xa), xp.where(locked, zero + 1.0, xg)
    beta = _atan2(xp, sb, cb, degrees) + 0.0
    near = frac > EULER_NEAR_LOCK
    th = _atan2(xp, ty, tx, degrees)
    alpha = _canonical_angle(xp, _atan2(xp, ya, xa, degrees), degrees)
    gamma = xp.where(near, sigma * _wrapped_difference(xp, th, alpha, degrees), gsign * _atan2(xp, yg, xg, degrees))
    gamma = _canonical_angle(xp, gamma, degrees)
    # At the lock: row 0 the member with the caller's third angle 0, row 1 with the first 0.
    cu = _canonical_angle(xp, sigma * th if extrinsic else th, degrees)
    cu3 = _canonical_angle(xp, sigma * cu, degrees)
    b_first = _canonical_angle(xp, beta_col if extrinsic else beta_row, degrees)
    b_second = _canonical_angle(xp, beta_row if extrinsic else beta_col, degrees)
    u1, u3 = (gamma, alpha) if extrinsic else (alpha, gamma)
    first = xp.stack([xp.where(locked, cu, u1), xp.where(locked, b_first, beta), xp.where(locked, zero, u3)], axis=-1)
    alpha2_near = _canonical_angle(xp, _add_half_turn(xp, alpha, degrees), degrees)
    ch, cl = two_sum(alpha, sigma * gamma)
    gamma2_near = sigma * _wrapped_difference(xp, ch, alpha2_near, degrees, cl)
    alpha2 = xp.where(near, alpha2_near, _canonical_angle(xp, _atan2(xp, 0.0 - ya, 0.0 - xa, degrees), degrees))
    gamma2 = _canonical_angle(xp, xp.where(near, gamma2_near, gsign * _atan2(xp, 0.0 - yg, 0.0 - xg, degrees)), degrees)
    beta2 = 0.0 - beta if proper else _canonical_angle(xp, _atan2(xp, sb, 0.0 - cb, degrees), degrees)
    v1, v3 = (gamma2, alpha2) if extrinsic else (alpha2, gamma2)
    second = xp.stack([xp.where(locked, zero, v1), xp.where(locked, b_second, beta2), xp.where(locked, cu3, v3)], axis=-1)
    return first, second, locked


def _sqrt0(xp, x):
    """√x for x ≥ 0 whose derivative at x = 0 is 0, not inf (a backward pass
    through √ at 0 gives 0 · inf = NaN even where the value is discarded)."""
    pos = x > 0
    return xp.where(pos, xp.sqrt(xp.where(pos, x, xp.ones_like(x))), xp.zeros_like(x))


def _dd_add(a, b):
    s, e = two_sum(a[0], b[0])
    lo = e + (a[1] + b[1])
    hi = s + lo
    return hi, lo - (hi - s)


def _dd_sub(a, b):
    return _dd_add(a, (-b[0], -b[1]))


def _matrix_from_quat_exact(xp, q):
    """R(q/|q|) in double-double (matrix_from_quat_exact in euler.hpp), for
    finite non-zero q (others give garbage, masked by the caller)."""
    qs, _, _ = scaled_norm2(xp, q)
    c = split_constant(xp, q.dtype)
    w, x, y, z = qs[..., 0], qs[..., 1], qs[..., 2], qs[..., 3]
    ww, xx, yy, zz = (two_prod(v, v, c) for v in (w, x, y, z))
    wpx, wmx, ypz, ymz = _dd_add(ww, xx), _dd_sub(ww, xx), _dd_add(yy, zz), _dd_sub(yy, zz)
    n = _dd_add(wpx, ypz)
    n_hi = xp.where(n[0] > 0, n[0], xp.ones_like(n[0]))
    r = 1.0 / n_hi
    p, pe = two_prod(n_hi, r, c)
    e = ((1.0 - p) - pe) - n[1] * r  # 1 − n r

    def entry(num, f):
        ph, pl = two_prod(num[0], r, c)
        return f * ph + f * (pl + (num[1] * r + ph * e))

    wx, wy, wz = two_prod(w, x, c), two_prod(w, y, c), two_prod(w, z, c)
    xy, xz, yz = two_prod(x, y, c), two_prod(x, z, c), two_prod(y, z, c)
    rows = [
        entry(_dd_sub(wpx, ypz), 1.0), entry(_dd_sub(xy, wz), 2.0), entry(_dd_add(xz, wy), 2.0),
        entry(_dd_add(xy, wz), 2.0), entry(_dd_add(wmx, ymz), 1.0), entry(_dd_sub(yz, wx), 2.0),
        entry(_dd_sub(xz, wy), 2.0), entry(_dd_add(yz, wx), 2.0), entry(_dd_sub(wmx, ymz), 1.0),
    ]  # fmt: skip
    return stack_matrix(xp, rows)


_SEQ0 = (0, 1, 2, False, False, 1)


def _from_quat(q, code, degrees):
    xp, (q,) = common(q)
    seq = _decode(code)
    ok = all_finite(xp, q, 1) & xp.any(q != 0, axis=-1) & (seq is not None)
    q = xp.where(ok[..., None], q, xp.zeros_like(q) + xp.asarray([1.0, 0.0, 0.0, 0.0], dtype=q.dtype))
    first, _, _ = _euler_of_matrix(xp, _matrix_from_quat_exact(xp, q), seq or _SEQ0, degrees)
    return nan_where(xp, ok, first, 1)


def _of_matrix(R, code, tol):
    xp, (R,) = common(R)
    seq = _decode(code)
    ok = is_rotation(R, tol) & (seq is not None)
    R = xp.where(ok[..., None, None], R, xp.eye(3, dtype=R.dtype))
    return xp, R, ok, seq or _SEQ0


def _from_matrix(R, code, tol, degrees):
    xp, R, ok, seq = _of_matrix(R, code, tol)
    first, _, _ = _euler_of_matrix(xp, R, seq, degrees)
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
    return _solutions(R, code, tol, False)


def euler_solutions_deg(R, code, tol):
    return _solutions(R, code, tol, True)


def _solutions(R, code, tol, degrees):
    xp, R, ok, seq = _of_matrix(R, code, tol)
    first, second, locked = _euler_of_matrix(xp, R, seq, degrees)
    angles = xp.stack([first, second], axis=-2)
    zero = xp.zeros(locked.shape, dtype=xp.int8)
    status = xp.where(ok & locked, zero + _GIMBAL_LOCK, zero + _REGULAR)
    return nan_where(xp, ok, angles, 2), status
