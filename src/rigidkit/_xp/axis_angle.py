"""Axis-angle and rotation vectors on the Array API: the same functions and
maths as ``_kernels/axis_angle.hpp`` (the inverse problem goes through
Shepperd's quaternion, as there), in radians and, as the ``_deg`` functions,
in degrees (exact at multiples of 90°, as the kernels)."""

from __future__ import annotations

import math

from .._kernels._gufuncs import HALF_TURN_EPS, STATUS_CODES
from ._common import (
    ATANC,
    COSC,
    HALF_COS,
    HALF_SINC,
    SERIES_BELOW,
    SINC,
    all_finite,
    common,
    horner,
    nan_where,
    normalize,
    normalize3_accurate,
    scaled_norm2,
)
from .coordinates import atan2_deg
from .matrices import sincos_deg
from .quaternions import canonicalize, half_sincos, quat_canonical, quat_from_matrix

_REGULAR, _AXIS_UNDEFINED, _HALF_TURN = (STATUS_CODES[n] for n in ("REGULAR", "AXIS_UNDEFINED", "HALF_TURN"))


def _unit_axis(xp, angle, axis):
    """(r, ok) for r = axis/|axis| (normalize3_accurate); a zero axis is valid
    only with θ = 0 (r = 0)."""
    finite = all_finite(xp, axis, 1)
    r, _, _, nonzero = normalize3_accurate(xp, xp.where(finite[..., None], axis, xp.ones_like(axis)))
    ok = finite & (nonzero | (angle == 0))
    return xp.where(nonzero[..., None], r, xp.zeros_like(r)), ok


def _half_angle_terms(xp, angle, degrees=False):
    """(C, c, s) as half_angle_terms in axis_angle.hpp: C = 1 − cos θ =
    2 sin²(θ/2), c = 1 − C, s = 2 sin(θ/2) cos(θ/2); in degrees s and c of θ
    (sincos_deg) and C = s²/(1 + c) for c ≥ 0, 1 − c below."""
    if degrees:
        s, c = sincos_deg(xp, angle)
        pos = c >= 0
        C = xp.where(pos, (s * s) / xp.where(pos, 1.0 + c, xp.ones_like(c)), 1.0 - c)
        return C, c, s
    sh, ch = xp.sin(0.5 * angle), xp.cos(0.5 * angle)
    C = 2.0 * sh * sh
    return C, 1.0 - C, 2.0 * sh * ch


def _rotation_terms(xp, angle, a, i2, inv, exact_at_zero=False, degrees=False, n2=None, n=None):
    """R(θ, a/|a|) on a itself with i2 = 1/|a|², inv = 1/|a|, as
    matrix_from_axis_terms in axis_angle.hpp (see there for the error
    analysis): R_ij = a_i a_j (C i2) ∓ a_k (s inv), R_ii = (a_i² +
    (a_j² + a_k²) cos θ) i2, with ``exact_at_zero`` exactly 1 where C = 0.
    In degrees divided by n2 = |a|² and n = |a| instead (exact at multiples
    of 90° about a coordinate axis)."""
    C, c, s = _half_angle_terms(xp, angle, degrees)
    x, y, z = a[..., 0], a[..., 1], a[..., 2]
    xx, yy, zz = x * x, y * y, z * z
    if degrees:
        xyC, xzC, yzC = ((x * y) * C) / n2, ((x * z) * C) / n2, ((y * z) * C) / n2
        xs, ys, zs = (x * s) / n, (y * s) / n, (z * s) / n
        d = [(xx + (yy + zz) * c) / n2, (yy + (xx + zz) * c) / n2, (zz + (xx + yy) * c) / n2]
    else:
        Ci, si = C * i2, s * inv
        xyC, xzC, yzC = (x * y) * Ci, (x * z) * Ci, (y * z) * Ci
        xs, ys, zs = x * si, y * si, z * si
        d = [(xx + (yy + zz) * c) * i2, (yy + (xx + zz) * c) * i2, (zz + (xx + yy) * c) * i2]
    if exact_at_zero:
        d = [xp.where(C == 0, xp.ones_like(C), e) for e in d]
    rows = [
        d[0], xyC - zs, xzC + ys,
        xyC + zs, d[1], yzC - xs,
        xzC - ys, yzC + xs, d[2],
    ]  # fmt: skip
    return xp.stack([xp.stack(rows[3 * i : 3 * i + 3], axis=-1) for i in range(3)], axis=-2)


def rotation_of_unit_axis(xp, angle, r, degrees=False):
    """R(θ, r) for a unit r (or r = 0 at θ = 0), as matrix_from_unit_axis_angle."""
    one = xp.ones_like(angle)
    return _rotation_terms(xp, angle, r, one, one, exact_at_zero=True, degrees=degrees, n2=one, n=one)


def matrix_from_axis_angle(angle, axis):
    return _matrix_from_axis_angle(angle, axis, False)


def matrix_from_axis_angle_deg(angle, axis):
    return _matrix_from_axis_angle(angle, axis, True)


def _matrix_from_axis_angle(angle, axis, degrees):
    xp, (angle, axis) = common(angle, axis)
    okt = xp.isfinite(angle)
    angle = xp.where(okt, angle, xp.zeros_like(angle))
    finite = all_finite(xp, axis, 1)
    a, n2, _ = scaled_norm2(xp, xp.where(finite[..., None], axis, xp.zeros_like(axis)))
    nonzero = n2 > 0
    ok = okt & finite & (nonzero | (angle == 0))
    angle = xp.where(ok, angle, xp.zeros_like(angle))
    d2 = xp.where(nonzero, n2, xp.ones_like(n2))
    i2 = 1.0 / d2
    a = _zero_to_ex(xp, a, nonzero)
    return nan_where(xp, ok, _rotation_terms(xp, angle, a, i2, xp.sqrt(i2), False, degrees, d2, xp.sqrt(d2)), 2)


def _zero_to_ex(xp, a, nonzero):
    """a, with a zero vector replaced by e_x (at θ = 0: R = I exactly), as the kernels."""
    ex = xp.zeros_like(a) + xp.asarray([1.0, 0.0, 0.0], dtype=a.dtype)
    return xp.where(nonzero[..., None], a, ex)


def axis_angle_apply(angle, axis, v):
    """Rodrigues' formula up to C = 1, R(θ, r) v beyond, as the kernel."""
    return _axis_angle_apply(angle, axis, v, False)


def axis_angle_apply_deg(angle, axis, v):
    return _axis_angle_apply(angle, axis, v, True)


def _axis_angle_apply(angle, axis, v, degrees):
    xp, (angle, axis, v) = common(angle, axis, v)
    okt, okv = xp.isfinite(angle), all_finite(xp, v, 1)
    angle = xp.where(okt, angle, xp.zeros_like(angle))
    v = xp.where(okv[..., None], v, xp.zeros_like(v))
    r, ok = _unit_axis(xp, angle, axis)
    C, _, s = _half_angle_terms(xp, angle, degrees)
    big = C > 1.0
    C, s = C[..., None], s[..., None]
    rv = xp.sum(r * v, axis=-1)[..., None]
    cross = xp.linalg.cross(r, v) if hasattr(xp, "linalg") else _cross(xp, r, v)
    rodrigues = v + (cross * s + C * (r * rv - v))
    R = rotation_of_unit_axis(xp, angle, r, degrees)
    Rv = (R[..., 0] * v[..., 0:1] + R[..., 1] * v[..., 1:2]) + R[..., 2] * v[..., 2:3]
    out = xp.where(big[..., None], Rv, rodrigues)
    return nan_where(xp, okt & okv & ok, out, 1)


def _cross(xp, a, b):
    a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    return xp.stack([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0], axis=-1)


def _angle_axis_of_unit_quat(xp, q, degrees=False, half_eta=None):
    """(θ, r) of a unit q with w ≥ 0, with the half-turn rule of
    angle_axis_of_unit_quat in axis_angle.hpp: where w ≤ half_eta (default
    the eps of q's dtype: the HALF_TURN status) θ is π (180) and r the one of
    ±r whose first non-zero component is positive."""
    if half_eta is None:
        half_eta = HALF_TURN_EPS * float(xp.finfo(q.dtype).eps)
    e, n2, scale = scaled_norm2(xp, q[..., 1:])
    nonzero = n2 > 0
    n = xp.sqrt(xp.where(nonzero, n2, xp.ones_like(n2)))
    atan2 = atan2_deg if degrees else (lambda xp_, y, x: xp_.atan2(y, x))
    en = xp.where(nonzero, n * scale, xp.zeros_like(n2))
    theta = xp.where(nonzero, 2.0 * atan2(xp, en, q[..., 0]), xp.zeros_like(n2))
    r = xp.where(nonzero[..., None], e / n[..., None], xp.zeros_like(e))
    x, y, z = r[..., 0], r[..., 1], r[..., 2]
    half = nonzero & (q[..., 0] <= half_eta)
    flip = half & xp.where(x != 0, x < 0, xp.where(y != 0, y < 0, z < 0))
    r = xp.where(flip[..., None], 0.0 - r, r)  # 0 − x: zeros stay +0
    theta = xp.where(half, xp.full_like(theta, 180.0 if degrees else math.pi), theta)
    return theta, r


def axis_angle_from_matrix(R, tol):
    return _axis_angle_from_matrix(R, tol, False)


def axis_angle_from_matrix_deg(R, tol):
    return _axis_angle_from_matrix(R, tol, True)


def _axis_angle_from_matrix(R, tol, degrees):
    xp, (R,) = common(R)
    q = quat_from_matrix(R, tol)
    ok = xp.isfinite(q[..., 0])
    theta, r = _angle_axis_of_unit_quat(xp, xp.where(ok[..., None], q, xp.zeros_like(q) + 1.0), degrees)
    return nan_where(xp, ok, theta, 0), nan_where(xp, ok, r, 1)


def axis_angle_solutions(R, tol):
    return _axis_angle_solutions(R, tol, False)


def axis_angle_solutions_deg(R, tol):
    return _axis_angle_solutions(R, tol, True)


def _axis_angle_solutions(R, tol, degrees):
    xp, (R,) = common(R)
    eps = HALF_TURN_EPS * float(xp.finfo(R.dtype).eps)  # the kernels' half_turn_eta of the dtype
    q = quat_from_matrix(R, tol)
    ok = xp.isfinite(q[..., 0])
    q = xp.where(ok[..., None], q, xp.zeros_like(q) + 1.0)
    theta, r = _angle_axis_of_unit_quat(xp, q, degrees, eps)
    identity = theta == 0
    half = (q[..., 0] <= eps) & ~identity
    angle = xp.stack([theta, xp.where(half, theta, 0.0 - theta)], axis=-1)
    axis = xp.stack([r, 0.0 - r], axis=-2)
    zero = xp.zeros(theta.shape, dtype=xp.int8)
    code = xp.where(identity, zero + _AXIS_UNDEFINED, xp.where(half, zero + _HALF_TURN, zero + _REGULAR))
    status = xp.where(ok, code, zero)  # an invalid element's status is REGULAR, as in the kernels
    return nan_where(xp, ok, angle, 1), nan_where(xp, ok, axis, 2), status


def axis_angle_from_quat(q):
    return _axis_angle_from_quat(q, False)


def axis_angle_from_quat_deg(q):
    return _axis_angle_from_quat(q, True)


def _axis_angle_from_quat(q, degrees):
    xp, (q,) = common(q)
    u = quat_canonical(q)
    ok = xp.isfinite(u[..., 0])
    theta, r = _angle_axis_of_unit_quat(xp, xp.where(ok[..., None], u, xp.zeros_like(u) + 1.0), degrees)
    return nan_where(xp, ok, theta, 0), nan_where(xp, ok, r, 1)


def _rotvec_norm(xp, v):
    """(|v| without overflow or underflow, v finite and its norm finite)."""
    finite = all_finite(xp, v, 1)
    v = xp.where(finite[..., None], v, xp.zeros_like(v))
    _, n2, scale = scaled_norm2(xp, v)
    theta = xp.sqrt(n2) * scale
    return v, theta, finite & xp.isfinite(theta)


def matrix_from_rotvec(v):
    """R(θ, v/θ) on v itself, θ = |v|, as the kernel."""
    return _matrix_from_rotvec(v, False)


def matrix_from_rotvec_deg(v):
    return _matrix_from_rotvec(v, True)


def _matrix_from_rotvec(v, degrees):
    xp, (v,) = common(v)
    finite = all_finite(xp, v, 1)
    v = xp.where(finite[..., None], v, xp.zeros_like(v))
    b, n2, scale = scaled_norm2(xp, v)
    theta = xp.sqrt(n2) * scale
    ok = finite & xp.isfinite(theta)
    small, w, x = _small_rotvec(xp, v, theta, degrees)
    # The regular formula on a safe substitute where the series is taken,
    # v = e_x (b = e_x, |b|² = 1, scale 1): the double where, so that
    # neither branch's backward pass produces NaN.
    one = xp.ones_like(n2)
    b = _zero_to_ex(xp, b, ~small)
    n2, scale = xp.where(small, one, n2), xp.where(small, one, scale)
    theta = xp.where(ok, xp.sqrt(n2) * scale, xp.zeros_like(theta))
    n = xp.sqrt(n2)
    i2 = 1.0 / n2
    regular = _rotation_terms(xp, theta, b, i2, n * i2, False, degrees, n2, n)
    return nan_where(xp, ok, xp.where(small[..., None, None], matrix_series(xp, w, x), regular), 2)


def _small_rotvec(xp, v, theta, degrees):
    """(small, w, x) for the series branch of a rotation vector v of norm
    θ: small where θ < SERIES_BELOW radians, w = v in radians there (0
    elsewhere), x = w·w."""
    below = SERIES_BELOW * (180.0 / math.pi) if degrees else SERIES_BELOW
    small = theta < below
    w = xp.where(small[..., None], v, xp.zeros_like(v))
    if degrees:
        w = w * (math.pi / 180.0)
    return small, w, xp.sum(w * w, axis=-1)


def matrix_series(xp, w, x):
    """R = I + A [w]× + B [w]×² with A = sin θ/θ, B = (1 − cos θ)/θ² as
    series in x = θ² = w·w (θ < SERIES_BELOW): smooth at w = 0, where R = I
    exactly and the derivative is the skew matrix."""
    A, B = horner(SINC, x), horner(COSC, x)
    a, b, c = w[..., 0], w[..., 1], w[..., 2]
    ab, ac, bc = (a * b) * B, (a * c) * B, (b * c) * B
    aA, bA, cA = a * A, b * A, c * A
    aa, bb, cc = a * a, b * b, c * c
    rows = [
        1.0 - (bb + cc) * B, ab - cA, ac + bA,
        ab + cA, 1.0 - (aa + cc) * B, bc - aA,
        ac - bA, bc + aA, 1.0 - (aa + bb) * B,
    ]  # fmt: skip
    return xp.stack([xp.stack(rows[3 * i : 3 * i + 3], axis=-1) for i in range(3)], axis=-2)


def rotvec_from_matrix(R, tol):
    return rotvec_parts_from_matrix(R, tol)[0]


def rotvec_from_matrix_deg(R, tol):
    return rotvec_parts_from_matrix(R, tol, True)[0]


def rotvec_parts_from_matrix(R, tol, degrees=False):
    """(θ r, θ, r, ok) of R through Shepperd's quaternion, as the kernels
    (θ r with the series branch of rotvec_of_unit_quat; NaN where not ok)."""
    xp, (R,) = common(R)
    q = quat_from_matrix(R, tol)
    ok = xp.isfinite(q[..., 0])
    q = xp.where(ok[..., None], q, xp.zeros_like(q) + 1.0)
    theta, r = _angle_axis_of_unit_quat(xp, q, degrees)
    v = rotvec_of_unit_quat(xp, q, degrees, (theta, r))
    return nan_where(xp, ok, v, 1), nan_where(xp, ok, theta, 0), nan_where(xp, ok, r, 1), ok


_SAFE_QUAT = [0.5, 0.5, 0.5, 0.5]  # unit, θ = 120°: far from the identity and from the half turn


def rotvec_of_unit_quat(xp, u, degrees=False, angle_axis=None):
    """θ r of a unit u with w ≥ 0 (θ, r as _angle_axis_of_unit_quat, or
    ``angle_axis`` where the caller has them).  Where t = |e|/w = tan(θ/2)
    is below SERIES_BELOW/2, 2 e/w · atan(t)/t as a series in t² instead:
    smooth at the identity, where θ r has derivative 2 de/w (and θ and r
    have none); the regular branch is given a safe quaternion there (the
    double where)."""
    e, w = u[..., 1:], u[..., 0]
    small = xp.sum(e * e, axis=-1) < (0.25 * SERIES_BELOW * SERIES_BELOW) * (w * w)
    ws = xp.where(small, w, xp.ones_like(w))
    es = xp.where(small[..., None], e, xp.zeros_like(e))
    f = (360.0 / math.pi if degrees else 2.0) / ws * horner(ATANC, xp.sum(es * es, axis=-1) / (ws * ws))
    if angle_axis is None:
        safe = xp.where(small[..., None], xp.zeros_like(u) + xp.asarray(_SAFE_QUAT, dtype=u.dtype), u)
        angle_axis = _angle_axis_of_unit_quat(xp, safe, degrees)
    theta, r = angle_axis
    return xp.where(small[..., None], f[..., None] * es, theta[..., None] * r)


def quat_from_rotvec(v):
    return _quat_from_rotvec(v, False)


def quat_from_rotvec_deg(v):
    return _quat_from_rotvec(v, True)


def _quat_from_rotvec(v, degrees):
    xp, (v,) = common(v)
    v, theta, ok = _rotvec_norm(xp, v)
    small, w, x = _small_rotvec(xp, v, theta, degrees)
    series = xp.concat([horner(HALF_COS, x)[..., None], horner(HALF_SINC, x)[..., None] * w], axis=-1)
    v = _zero_to_ex(xp, v, ~small)  # the double where: e_x (1 rad or 1°) where the series is taken
    _, theta, _ = _rotvec_norm(xp, v)
    theta = xp.where(ok, theta, xp.zeros_like(theta))
    r, _ = normalize(xp, v)
    s, c = half_sincos(xp, theta, degrees)
    q = canonicalize(xp, xp.concat([c[..., None], s[..., None] * r], axis=-1))
    return nan_where(xp, ok, xp.where(small[..., None], series, q), 1)


def rotvec_from_quat(q):
    return _rotvec_from_quat(q, False)


def rotvec_from_quat_deg(q):
    return _rotvec_from_quat(q, True)


def _rotvec_from_quat(q, degrees):
    xp, (q,) = common(q)
    u = quat_canonical(q)
    ok = xp.isfinite(u[..., 0])
    u = xp.where(ok[..., None], u, xp.zeros_like(u) + 1.0)
    return nan_where(xp, ok, rotvec_of_unit_quat(xp, u, degrees), 1)
