"""mpmath references at 50 digits, and the one table of error budgets.

Errors are measured in units of the dtype's eps: absolute for unit-scale
outputs (matrix entries, quaternion components), relative to |v| for rotated
vectors.  Every reference is computed from the floating-point input itself
(not from the value it was meant to be), so the budgets measure only
rigidkit's own rounding."""

from __future__ import annotations

import os

import mpmath as mp
import numpy as np

mp.mp.dps = 50

# Error budgets in eps of the dtype, one row per function (DESIGN: ≤ 4 eps on
# unit-scale outputs, in every regime).
BUDGET = {
    "matrix_from_quat": 4,
    "quat_from_matrix": 4,
    "quat_mul": 4,
    "quat_apply": 4,
}


def _mpf(x):
    # an mpf stays as it is (an exact intermediate, e.g. the nearest
    # rotation's quaternion in transform_log, must not be rounded to float64)
    return x if isinstance(x, mp.mpf) else mp.mpf(float(x))


def quat_unit(q):
    q = [_mpf(c) for c in q]
    n = mp.sqrt(sum(c * c for c in q))
    return [c / n for c in q]


def matrix_from_quat(q):
    """Exact R(q/|q|), row-major 3x3 list."""
    w, x, y, z = quat_unit(q)
    return [
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ]


def canonical(q):
    """The canonical sign (w > 0, or at w = 0 the first non-zero of x, y, z)."""
    for c in q:
        if c != 0:
            return q if c > 0 else [-d for d in q]
    return q


def quat_of_nearest_rotation(R):
    """Canonical quaternion of the rotation nearest to the float matrix R.

    The nearest rotation in the Frobenius norm maximises tr(Qᵀ R) over
    rotations Q, and tr(Q(q)ᵀ R) = qᵀ K q for the symmetric 4x4 K below, so
    its quaternion is K's top eigenvector (Bar-Itzhack, "New method for
    extracting the quaternion from a rotation matrix", 2000).  For an exact
    rotation it is the exact quaternion."""
    M = [[_mpf(R[i][j]) for j in range(3)] for i in range(3)]
    K = mp.matrix(
        [
            [M[0][0] + M[1][1] + M[2][2], M[2][1] - M[1][2], M[0][2] - M[2][0], M[1][0] - M[0][1]],
            [M[2][1] - M[1][2], M[0][0] - M[1][1] - M[2][2], M[0][1] + M[1][0], M[0][2] + M[2][0]],
            [M[0][2] - M[2][0], M[0][1] + M[1][0], M[1][1] - M[0][0] - M[2][2], M[1][2] + M[2][1]],
            [M[1][0] - M[0][1], M[0][2] + M[2][0], M[1][2] + M[2][1], M[2][2] - M[0][0] - M[1][1]],
        ]
    )
    E, Q = mp.eigsy(K)
    k = max(range(4), key=lambda i: E[i])
    q = [Q[i, k] for i in range(4)]
    n = mp.sqrt(sum(c * c for c in q))
    return canonical([c / n for c in q])


def quat_mul(p, q):
    a, b = quat_unit(p), quat_unit(q)
    return [
        a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
        a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
        a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
        a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0],
    ]


def quat_apply(q, v):
    R = matrix_from_quat(q)
    vv = [_mpf(c) for c in v]
    return [sum(R[i][j] * vv[j] for j in range(3)) for i in range(3)]


def abs_err_eps(got, ref, dtype):
    """max |got − ref| in eps of ``dtype`` (for unit-scale outputs)."""
    got = np.asarray(got, dtype=np.float64).ravel()
    ref = [mp.mpf(r) for r in np.asarray(ref, dtype=object).ravel()]
    eps = mp.mpf(float(np.finfo(dtype).eps))
    return float(max(abs(_mpf(g) - r) for g, r in zip(got, ref)) / eps)


def rel_err_eps(got, ref, scale, dtype):
    """max |got − ref| / scale in eps of ``dtype``."""
    return abs_err_eps(got, ref, dtype) / float(scale)


# -- axis-angle and rotation vectors ------------------------------------------

BUDGET.update(
    {
        "matrix_from_axis_angle": 4,
        "axis_angle_angle": 4,  # relative error of θ (θ ≥ tiny), absolute near π
        "axis_angle_axis": 4,  # absolute error of the unit axis
        "rotvec": 4,  # |Δv| / |v|, relative, or in ulp of |v| for huge input norms
        "axis_angle_apply": 4,
        "quat_from_axis_angle": 4,  # absolute error of a component
        "quat_from_rotvec": 4,  # absolute error of a component
    }
)


def unit(v):
    v = [_mpf(c) for c in v]
    n = mp.sqrt(sum(c * c for c in v))
    return [c / n for c in v]


def matrix_from_axis_angle(theta, axis):
    """Exact R(θ, r) for r = axis/|axis|, and the magnitude of the terms of
    each entry (the scale its rounding error is measured against)."""
    t = _mpf(theta)
    x, y, z = unit(axis)
    c, s = mp.cos(t), mp.sin(t)
    C = 2 * mp.sin(t / 2) ** 2
    R = [
        [1 - (y * y + z * z) * C, x * y * C - z * s, x * z * C + y * s],
        [x * y * C + z * s, 1 - (x * x + z * z) * C, y * z * C - x * s],
        [x * z * C - y * s, y * z * C + x * s, 1 - (x * x + y * y) * C],
    ]
    scale = [
        [1, abs(x * y * C) + abs(z * s), abs(x * z * C) + abs(y * s)],
        [abs(x * y * C) + abs(z * s), 1, abs(y * z * C) + abs(x * s)],
        [abs(x * z * C) + abs(y * s), abs(y * z * C) + abs(x * s), 1],
    ]
    return R, scale


def axis_angle_of_quat(q):
    """(θ ∈ [0, π], r) of the canonical form of q, exactly."""
    w, x, y, z = canonical(quat_unit(q))
    n = mp.sqrt(x * x + y * y + z * z)
    if n == 0:
        return mp.mpf(0), [mp.mpf(0)] * 3
    return 2 * mp.atan2(n, w), [x / n, y / n, z / n]


def rel_err_entries_eps(got, ref, scale, dtype):
    """max over entries of |got − ref| / scale, in eps of ``dtype``."""
    eps = mp.mpf(float(np.finfo(dtype).eps))
    worst = mp.mpf(0)
    for g, r, s in zip(np.ravel(got), [v for row in ref for v in row], [v for row in scale for v in row]):
        d = abs(_mpf(g) - r)
        if d:
            worst = max(worst, d / (s * eps))
    return float(worst)


# -- position coordinates ----------------------------------------------------

BUDGET.update(
    {
        "coordinates_radius": 4,  # relative error of r (cylindrical and spherical)
        "coordinates_angle": 4,  # absolute error of θ, φ in radians (degrees converted), azimuths modulo 2π
        "cartesian_from_cylindrical": 4,  # |Δ(x, y)| / r; z = h exactly
        "cartesian_from_spherical": 4,  # |Δp| / r
    }
)


def _angle_mp(a, degrees):
    return _mpf(a) * mp.pi / 180 if degrees else _mpf(a)


def cylindrical_from_cartesian(p):
    """Exact (r, θ, h) in radians, θ ∈ (−π, π] (θ = 0 on the z axis)."""
    x, y, z = (_mpf(c) for c in p)
    theta = mp.atan2(y, x) if (x, y) != (0, 0) else mp.mpf(0)
    return [mp.sqrt(x * x + y * y), theta, z]


def spherical_from_cartesian(p):
    """Exact (r, θ, φ) in radians: polar θ ∈ [0, π], azimuth φ ∈ (−π, π]."""
    x, y, z = (_mpf(c) for c in p)
    rho = mp.sqrt(x * x + y * y)
    theta = mp.atan2(rho, z) if (x, y, z) != (0, 0, 0) else mp.mpf(0)
    phi = mp.atan2(y, x) if (x, y) != (0, 0) else mp.mpf(0)
    return [mp.sqrt(x * x + y * y + z * z), theta, phi]


def cartesian_from_cylindrical(c, degrees=False):
    r, t = _mpf(c[0]), _angle_mp(c[1], degrees)
    return [r * mp.cos(t), r * mp.sin(t), _mpf(c[2])]


def cartesian_from_spherical(s, degrees=False):
    r, t, f = _mpf(s[0]), _angle_mp(s[1], degrees), _angle_mp(s[2], degrees)
    return [r * mp.sin(t) * mp.cos(f), r * mp.sin(t) * mp.sin(f), r * mp.cos(t)]


def radius_err_eps(got, ref, dtype):
    """|got − ref| / ref in eps of ``dtype``; below the normal range relative to
    the smallest normal number (subnormal results have absolute steps)."""
    eps = mp.mpf(float(np.finfo(dtype).eps))
    scale = max(ref, _mpf(np.finfo(dtype).tiny))
    return float(abs(_mpf(got) - ref) / scale / eps)


def angle_err_eps(got, ref, dtype, degrees=False, modulo_turn=False):
    """|got − ref| in radians (``got`` converted from degrees exactly), in eps of
    ``dtype``; with ``modulo_turn`` the difference is taken modulo 2π (an
    azimuth of +π and one of −π + tiny are one direction)."""
    d = _angle_mp(got, degrees) - ref
    if modulo_turn:
        d -= 2 * mp.pi * mp.nint(d / (2 * mp.pi))
    return float(abs(d) / mp.mpf(float(np.finfo(dtype).eps)))


def scaled_err_eps(got, ref, scale, dtype):
    """max |got − ref| / scale in eps of ``dtype``, in mpmath throughout (no
    overflow for huge scales); scales below the normal range count as the
    smallest normal number, as in radius_err_eps."""
    eps = mp.mpf(float(np.finfo(dtype).eps))
    scale = max(_mpf(scale), _mpf(np.finfo(dtype).tiny))
    return float(max(abs(_mpf(g) - r) for g, r in zip(np.ravel(got), ref)) / scale / eps)


# -- Euler angles -----------------------------------------------------------------

BUDGET.update(
    {
        "matrix_from_euler": 4,  # absolute error of the entries
        "euler_middle_angle": 4,  # absolute error of β, radians, against the nearest rotation's
        "quat_from_euler": 4,  # absolute error of a component
        "euler_rebuild": 4,  # entries of the exact R(angles found) against the input's rotation
    }
)


def _elementary(axis, t):
    c, s = mp.cos(t), mp.sin(t)
    M = mp.eye(3)
    i, j = [(1, 2), (2, 0), (0, 1)][axis]
    M[i, i] = c
    M[j, j] = c
    M[i, j] = -s
    M[j, i] = s
    return M


def matrix_from_euler(angles, seq, degrees=False):
    """Exact R of Euler angles (scipy's reading of ``seq``), row-major 3x3 list."""
    ax = ["xyz".index(ch) for ch in seq.lower()]
    t = [_angle_mp(a, degrees) for a in angles]
    if seq.islower():
        M = _elementary(ax[2], t[2]) * _elementary(ax[1], t[1]) * _elementary(ax[0], t[0])
    else:
        M = _elementary(ax[0], t[0]) * _elementary(ax[1], t[1]) * _elementary(ax[2], t[2])
    return [[M[i, j] for j in range(3)] for i in range(3)]


def euler_middle_angle(q, seq):
    """Exact middle angle of the rotation of the unit quaternion q: β ∈
    [−π/2, π/2] (Tait–Bryan, sin β = ε R_ik of the intrinsic product
    R_i R_j R_k) or [0, π] (proper, cos β = R_ii)."""
    R = matrix_from_quat(q)
    ax = ["xyz".index(ch) for ch in seq.lower()]
    if seq.islower():
        ax = ax[::-1]
    i, j, k = ax
    if i == k:
        m = 3 - i - j
        return mp.atan2(mp.sqrt(R[i][j] ** 2 + R[i][m] ** 2), R[i][i])
    eps = 1 if (j - i) % 3 == 1 else -1
    return mp.atan2(eps * R[i][k], mp.sqrt(R[i][i] ** 2 + R[i][j] ** 2))


# -- poses (homogeneous transforms) ------------------------------------------

BUDGET.update(
    {
        "transform_exp_R": 4,  # entries of R: relative to their terms for θ < 1, else absolute (in ulp of θ/π beyond π)
        "transform_exp_p": 4,  # |Δp| / |v|
        "transform_log_omega": 4,  # |Δω| / θ: relative for small θ, absolute (over π) near π
        "transform_log_v": 4,  # |Δv| / |p|
        "transform_mul_R": 4,  # entries of R_A R_B, absolute
        "transform_mul_p": 4,  # |Δp| / (|p_A| + |p_B|)
        "transform_apply": 4,  # |Δ(R x + p)| / (|x| + |p|)
        "transform_inv_p": 4,  # |Δ(−Rᵀp)| / |p|
    }
)


def _extra_digits(theta):
    """Digits (θ − sin θ) and 1 − (θ/2) cot(θ/2) lose to cancellation at small θ."""
    return 0 if theta == 0 else max(0, int(-2 * mp.log10(theta))) + 10


def _skew_apply(w, x):
    return [w[1] * x[2] - w[2] * x[1], w[2] * x[0] - w[0] * x[2], w[0] * x[1] - w[1] * x[0]]


def transform_exp(xi):
    """Exact exp([ξ]) for ξ = (ω, v): (R as matrix_from_axis_angle's (R, scale), p)."""
    w, v = [_mpf(c) for c in xi[:3]], [_mpf(c) for c in xi[3:]]
    theta = mp.sqrt(sum(c * c for c in w))
    with mp.workdps(mp.mp.dps + _extra_digits(theta)):
        if theta == 0:
            R, scale = matrix_from_axis_angle(0.0, [1.0, 0.0, 0.0])
            return (R, scale), v
        B = (1 - mp.cos(theta)) / theta**2
        C = (theta - mp.sin(theta)) / theta**3
        wv = _skew_apply(w, v)
        wwv = _skew_apply(w, wv)
        p = [v[i] + B * wv[i] + C * wwv[i] for i in range(3)]
        u = [c / theta for c in w]
        t, x, y, z = theta, u[0], u[1], u[2]
        c, s = mp.cos(t), mp.sin(t)
        Cc = 2 * mp.sin(t / 2) ** 2
        R = [
            [1 - (y * y + z * z) * Cc, x * y * Cc - z * s, x * z * Cc + y * s],
            [x * y * Cc + z * s, 1 - (x * x + z * z) * Cc, y * z * Cc - x * s],
            [x * z * Cc - y * s, y * z * Cc + x * s, 1 - (x * x + y * y) * Cc],
        ]
        scale = [
            [1, abs(x * y * Cc) + abs(z * s), abs(x * z * Cc) + abs(y * s)],
            [abs(x * y * Cc) + abs(z * s), 1, abs(y * z * Cc) + abs(x * s)],
            [abs(x * z * Cc) + abs(y * s), abs(y * z * Cc) + abs(x * s), 1],
        ]
        return (R, scale), p


def transform_log(T, sign=1):
    """Exact log of the float transform T: (θ, ω, v) with ω the rotation
    vector of the rotation nearest to T's block (canonical, θ ∈ [0, π]; with
    ``sign=-1`` the other half-turn answer −ω) and v = V(ω)⁻¹ p."""
    R = [[T[i][j] for j in range(3)] for i in range(3)]
    theta, r = axis_angle_of_quat(quat_of_nearest_rotation(R))
    p = [_mpf(T[i][3]) for i in range(3)]
    if theta == 0:
        return theta, [mp.mpf(0)] * 3, p
    w = [sign * theta * c for c in r]
    with mp.workdps(mp.mp.dps + _extra_digits(theta)):
        D = (1 - (theta / 2) * mp.cot(theta / 2)) / theta**2
        wp = _skew_apply(w, p)
        wwp = _skew_apply(w, wp)
        v = [p[i] - wp[i] / 2 + D * wwp[i] for i in range(3)]
    return theta, w, v


def vec_err_eps(got, ref, scale, dtype):
    """|got − ref|₂ / scale in eps of ``dtype`` (scales below the normal range
    count as the smallest normal number)."""
    eps = mp.mpf(float(np.finfo(dtype).eps))
    scale = max(_mpf(scale), _mpf(np.finfo(dtype).tiny))
    d = [_mpf(g) - r for g, r in zip(np.ravel(got), ref)]
    return float(mp.sqrt(sum(x * x for x in d)) / scale / eps)


# -- broad sweeps of the axis-angle family's direct conversions ---------------
#
# Thousands of inputs per regime in well under a second: the sines and cosines
# come from mpmath (at 40 digits, one pair per input), and the algebra (norms,
# divisions, products and sums) runs vectorised in NumPy in double-word
# arithmetic, each value an unevaluated sum hi + lo of two float64 (Dekker,
# "A floating-point technique for extending the available precision", Numer.
# Math. 18, 1971; the QD library's dd_real, Hida, Li & Bailey 2001), good to
# about 2^-100 relative: 1e-14 of a float64 eps.  test_axis_angle.py checks
# these references against the mpf oracle above on a sample.  Inputs must be
# within about 2^±400 (no overflow or underflow of the splits and squares).

_SPLITTER = 134217729.0  # 2^27 + 1 (Veltkamp)


def _two_sum(a, b):
    s = a + b
    bb = s - a
    return s, (a - (s - bb)) + (b - bb)


def _fast_two_sum(a, b):  # |a| ≥ |b|
    s = a + b
    return s, b - (s - a)


def _two_prod(a, b):
    p = a * b
    ca, cb = _SPLITTER * a, _SPLITTER * b
    ah, bh = ca - (ca - a), cb - (cb - b)
    al, bl = a - ah, b - bh
    return p, ((ah * bh - p) + ah * bl + al * bh) + al * bl


class DD:
    """Arrays of double-word numbers hi + lo, with the four operations and sqrt."""

    __slots__ = ("hi", "lo")

    def __init__(self, hi, lo=None):
        self.hi = np.asarray(hi, dtype=np.float64)
        self.lo = np.zeros_like(self.hi) if lo is None else np.asarray(lo, dtype=np.float64)

    def __add__(self, o):
        o = o if isinstance(o, DD) else DD(o)
        s, e = _two_sum(self.hi, o.hi)
        t, f = _two_sum(self.lo, o.lo)
        s, e = _fast_two_sum(s, e + t)
        return DD(*_fast_two_sum(s, e + f))

    __radd__ = __add__

    def __neg__(self):
        return DD(-self.hi, -self.lo)

    def __sub__(self, o):
        return self + (-(o if isinstance(o, DD) else DD(o)))

    def __rsub__(self, o):
        return DD(o) - self

    def __mul__(self, o):
        o = o if isinstance(o, DD) else DD(o)
        p, e = _two_prod(self.hi, o.hi)
        return DD(*_fast_two_sum(p, e + (self.hi * o.lo + self.lo * o.hi)))

    __rmul__ = __mul__

    def __truediv__(self, o):
        o = o if isinstance(o, DD) else DD(o)
        q1 = self.hi / o.hi
        r = self - o * q1
        q2 = r.hi / o.hi
        r = r - o * q2
        q3 = r.hi / o.hi
        return DD(*_fast_two_sum(q1, q2)) + q3

    def sqrt(self):
        x = np.sqrt(self.hi)
        safe = np.where(x > 0, x, 1.0)
        return DD(x) + (self - DD(*_two_prod(x, x))) / DD(2.0 * safe) * (x > 0)

    def abs(self):
        return self * np.where(self.hi < 0, -1.0, 1.0)

    def __getitem__(self, k):
        return DD(self.hi[k], self.lo[k])


def _dd_stack(xs):
    return DD(np.stack([x.hi for x in xs], axis=-1), np.stack([x.lo for x in xs], axis=-1))


def _dd_unit(a):
    """a/|a| along the last axis (a float64 array)."""
    comps = [DD(a[..., i]) for i in range(a.shape[-1])]
    n2 = comps[0] * comps[0]
    for c in comps[1:]:
        n2 = n2 + c * c
    n = n2.sqrt()
    return [c / n for c in comps], n


def _mp_half_sincos(t):
    """sin(t/2) and cos(t/2) of double-word t, from mpmath at 40 digits."""
    sh, ch = np.empty((2, *t.hi.shape)), np.empty((2, *t.hi.shape))
    with mp.workdps(40):
        for i, (h, l) in enumerate(zip(t.hi.tolist(), t.lo.tolist())):
            x = (mp.mpf(h) + mp.mpf(l)) / 2
            s, c = mp.sin(x), mp.cos(x)
            sh[0, i] = float(s)
            sh[1, i] = float(s - sh[0, i])
            ch[0, i] = float(c)
            ch[1, i] = float(c - ch[0, i])
    return DD(*sh), DD(*ch)


def _dd_rotation(sh, ch, r):
    """R(θ, r) row-major (..., 9) from sin(θ/2), cos(θ/2) and a unit axis, and
    the size of each entry's terms (float64), as matrix_from_axis_angle above."""
    x, y, z = r
    C, s = 2.0 * (sh * sh), 2.0 * (sh * ch)
    xyC, xzC, yzC = x * y * C, x * z * C, y * z * C
    zs, ys, xs = z * s, y * s, x * s
    R = [1.0 - (y * y + z * z) * C, xyC - zs, xzC + ys,
         xyC + zs, 1.0 - (x * x + z * z) * C, yzC - xs,
         xzC - ys, yzC + xs, 1.0 - (x * x + y * y) * C]  # fmt: skip
    a = lambda u: np.abs(u.hi)  # noqa: E731
    one = np.ones_like(x.hi)
    scale = [one, a(xyC) + a(zs), a(xzC) + a(ys),
             a(xyC) + a(zs), one, a(yzC) + a(xs),
             a(xzC) + a(ys), a(yzC) + a(xs), one]  # fmt: skip
    return _dd_stack(R), np.stack(scale, axis=-1)


def _dd_canonical_quat(w, e):
    """(w, e) with the canonical sign (w > 0; w = 0 does not occur here)."""
    assert (w.hi != 0).all()
    sign = np.where(w.hi < 0, -1.0, 1.0)
    return _dd_stack([w * sign] + [c * sign for c in e])


def axis_angle_sweep(theta, axis, v, rotvec, quat):
    """Exact answers for arrays of float inputs (any float dtype, read
    exactly), row by row: R(θ, axis/|axis|) and the size of each entry's
    terms ("R", "R_scale"), R v ("Rv"), the canonical quaternion of (θ, axis)
    ("q"), R and the canonical quaternion of the rotation vector rotvec
    ("Rr", "Rr_scale", "qr"; "Rr_theta" = |rotvec|), and R(quat/|quat|)
    ("Rq").  Each reference a DD array, the scales and |rotvec| float64."""
    f = lambda a: np.asarray(a, dtype=np.float64)  # noqa: E731
    theta, axis, v, rotvec, quat = map(f, (theta, axis, v, rotvec, quat))
    out = {}
    r, _ = _dd_unit(axis)
    sh, ch = _mp_half_sincos(DD(theta))
    out["R"], out["R_scale"] = _dd_rotation(sh, ch, r)
    R, vv = out["R"], [DD(v[:, j]) for j in range(3)]
    out["Rv"] = _dd_stack([R[:, 3 * i] * vv[0] + R[:, 3 * i + 1] * vv[1] + R[:, 3 * i + 2] * vv[2] for i in range(3)])
    out["q"] = _dd_canonical_quat(ch, [sh * c for c in r])
    assert (np.abs(rotvec).max(axis=-1) > 0).all()
    u, th = _dd_unit(rotvec)
    sh, ch = _mp_half_sincos(th)
    out["Rr"], out["Rr_scale"] = _dd_rotation(sh, ch, u)
    out["Rr_theta"] = th.hi
    out["qr"] = _dd_canonical_quat(ch, [sh * c for c in u])
    qu, _ = _dd_unit(quat)
    w, x, y, z = qu
    out["Rq"] = _dd_stack(
        [1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y - w * z), 2.0 * (x * z + w * y),
         2.0 * (x * y + w * z), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z - w * x),
         2.0 * (x * z - w * y), 2.0 * (y * z + w * x), 1.0 - 2.0 * (x * x + y * y)]
    )  # fmt: skip
    return out


def sweep_err_eps(got, ref, scale, dtype):
    """Per row, max over components of |got − ref| / scale in eps of
    ``dtype`` (scales below the normal range count as the smallest normal
    number); ``ref`` a DD array from axis_angle_sweep."""
    got = np.asarray(got, dtype=np.float64).reshape(ref.hi.shape)
    d = np.abs((got - ref.hi) - ref.lo)
    scale = np.maximum(np.broadcast_to(np.asarray(scale, dtype=np.float64), d.shape), np.finfo(dtype).tiny)
    return (d / scale).max(axis=-1) / np.finfo(dtype).eps


# -- broad sweeps of the quaternion family ------------------------------------


def _dd_quat_rotation(qu):
    """R(q) row-major (..., 9) of a unit double-word quaternion (w, x, y, z)."""
    w, x, y, z = qu
    return _dd_stack(
        [1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y - w * z), 2.0 * (x * z + w * y),
         2.0 * (x * y + w * z), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z - w * x),
         2.0 * (x * z - w * y), 2.0 * (y * z + w * x), 1.0 - 2.0 * (x * x + y * y)]
    )  # fmt: skip


def _dd_hamilton(a, b):
    return [
        a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
        a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
        a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
        a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0],
    ]


def _dd_nearest_quat(R, q0):
    """Quaternion of the rotation nearest to the float matrices R (..., 9),
    which are R(q0) rounded, q0 unit and double-word.

    As quat_of_nearest_rotation, the top eigenvector of Bar-Itzhack's K(R);
    here by first-order perturbation from the exact rotation: K(R(q0)) =
    4 q0 q0ᵀ − I (eigenvalues 3, −1, −1, −1), so for R = R(q0) + E the top
    eigenvector is q0 + (I − q0 q0ᵀ) K(R) q0 / 4 + O(|E|²), and |E| ≤ eps
    leaves an error of about eps² (1e-32 in float64, 1e-15 eps in float32:
    far below what is measured).  test_oracle.py checks it against the
    eigenvector of the mpf oracle on a sample."""
    M = [DD(R[..., k]) for k in range(9)]
    m = lambda i, j: M[3 * i + j]  # noqa: E731
    K = [
        [m(0, 0) + m(1, 1) + m(2, 2), m(2, 1) - m(1, 2), m(0, 2) - m(2, 0), m(1, 0) - m(0, 1)],
        [m(2, 1) - m(1, 2), m(0, 0) - m(1, 1) - m(2, 2), m(0, 1) + m(1, 0), m(0, 2) + m(2, 0)],
        [m(0, 2) - m(2, 0), m(0, 1) + m(1, 0), m(1, 1) - m(0, 0) - m(2, 2), m(1, 2) + m(2, 1)],
        [m(1, 0) - m(0, 1), m(0, 2) + m(2, 0), m(1, 2) + m(2, 1), m(2, 2) - m(0, 0) - m(1, 1)],
    ]
    Kq = [K[i][0] * q0[0] + K[i][1] * q0[1] + K[i][2] * q0[2] + K[i][3] * q0[3] for i in range(4)]
    lam = Kq[0] * q0[0] + Kq[1] * q0[1] + Kq[2] * q0[2] + Kq[3] * q0[3]
    q = [q0[i] + (Kq[i] - lam * q0[i]) * 0.25 for i in range(4)]
    n = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]).sqrt()
    q = [c / n for c in q]
    sign = np.where(q[0].hi < 0, -1.0, 1.0)  # canonical: w ≥ 0 (w = 0 is a cut, see the tests)
    return _dd_stack([c * sign for c in q])


def quat_sweep(p, q, v, dtype):
    """Exact answers for arrays of float quaternions p, q (..., 4) and
    vectors v (..., 3), read exactly: R(p/|p|) ("Rp"), the product
    p/|p| ⊗ q/|q| ("pq"), R(p/|p|) v ("Rv"), and for the matrices
    ``R = Rp rounded to dtype`` ("R", the float input) the canonical
    quaternion of the nearest rotation ("qR").  DD arrays, "R" float
    (..., 3, 3)."""
    f = lambda a: np.asarray(a, dtype=np.float64)  # noqa: E731
    p, q, v = map(f, (p, q, v))
    pu, _ = _dd_unit(p)
    qu, _ = _dd_unit(q)
    out = {"Rp": _dd_quat_rotation(pu), "pq": _dd_stack(_dd_hamilton(pu, qu))}
    Rp, vv = out["Rp"], [DD(v[:, j]) for j in range(3)]
    out["Rv"] = _dd_stack(
        [Rp[:, 3 * i] * vv[0] + Rp[:, 3 * i + 1] * vv[1] + Rp[:, 3 * i + 2] * vv[2] for i in range(3)]
    )
    R = Rp.hi.astype(dtype)
    out["R"] = R.reshape(*R.shape[:-1], 3, 3)
    out["qR"] = _dd_nearest_quat(R.astype(np.float64), pu)
    return out


# -- the ratchet: today's measured worst, per function, path and dtype ---------
#
# BUDGET is DESIGN's ceiling; it does not notice a formula getting worse within
# it (matrix_from_quat measures 1.62 eps over the sweeps: a formula that
# scores 3.8 eps passes 4).  RATCHET holds each function, on each path ("kernel": the compiled
# gufuncs; "xp": rigidkit._xp on NumPy, the code torch/JAX/array-api users
# run) and dtype, to the worst error today's code measures over the sweeps
# that report it, plus RATCHET_MARGIN.  A change that makes any of them worse
# by more than the margin fails; one that makes it better should lower the
# entry (the failure message and the printed worst give the new figure).
# The margin, 0.3 eps: the sweeps are seeded, so the worst is reproducible
# on one machine; 0.3 eps covers another platform's libm building the inputs
# (NumPy's sin/cos in the drivers), which moves maxima by a few hundredths to
# tenths of an eps, and is about a tenth of the 1.2 → 3.8 regression it must
# catch.  Measured on x86_64 Linux at issue 11: tests/test_oracle.py's sweeps
# (the quaternion family, 4000 inputs per regime; the Euler functions, the
# coordinates and the poses, 2000 per regime and sequence or mode), those of
# test_axis_angle.py (2000 per regime), and the grids of test_euler.py and
# test_coordinates.py; each row is the max over every test that checks it.
# Mutation check: benchmarks/README.md (a worse matrix_from_quat diagonal,
# 2.4–2.6 eps, fails the ratchet and passes the budget).
# To re-measure after a deliberate improvement:
#   RIGIDKIT_RATCHET_MEASURE=1 python -m pytest -q -s -p no:cacheprovider tests/test_oracle.py \
#       tests/test_axis_angle.py tests/test_euler.py tests/test_coordinates.py | grep -o 'ratchet .*'
# prints every sweep's worst (the ratchet is then not asserted, the budget is).
RATCHET_MARGIN = 0.3

# (function, path, dtype): worst eps measured, the max over every sweep that
# checks it, rounded up to the hundredth.
RATCHET = {
    ("axis_angle_apply", "kernel", "float32"): 0.48,
    ("axis_angle_apply", "kernel", "float64"): 2.67,
    ("axis_angle_apply", "xp", "float32"): 2.46,
    ("axis_angle_apply", "xp", "float64"): 2.44,
    ("cartesian_from_cylindrical", "kernel", "float32"): 0.49,
    ("cartesian_from_cylindrical", "kernel", "float64"): 0.76,
    ("cartesian_from_cylindrical", "xp", "float32"): 0.79,
    ("cartesian_from_cylindrical", "xp", "float64"): 0.76,
    ("cartesian_from_spherical", "kernel", "float32"): 0.48,
    ("cartesian_from_spherical", "kernel", "float64"): 1.15,
    ("cartesian_from_spherical", "xp", "float32"): 1.10,
    ("cartesian_from_spherical", "xp", "float64"): 1.15,
    ("coordinates_angle", "kernel", "float32"): 1.12,
    ("coordinates_angle", "kernel", "float64"): 1.85,
    ("coordinates_angle", "xp", "float32"): 1.98,
    ("coordinates_angle", "xp", "float64"): 1.85,
    ("coordinates_radius", "kernel", "float32"): 0.50,
    ("coordinates_radius", "kernel", "float64"): 1.05,
    ("coordinates_radius", "xp", "float32"): 0.98,
    ("coordinates_radius", "xp", "float64"): 1.05,
    ("euler_middle_angle", "kernel", "float32"): 1.47,
    ("euler_middle_angle", "kernel", "float64"): 1.44,
    ("euler_middle_angle", "xp", "float32"): 2.13,
    ("euler_middle_angle", "xp", "float64"): 1.44,
    ("euler_rebuild", "kernel", "float32"): 1.79,
    ("euler_rebuild", "kernel", "float64"): 2.44,
    ("euler_rebuild", "xp", "float32"): 3.78,
    ("euler_rebuild", "xp", "float64"): 2.44,
    ("matrix_from_axis_angle", "kernel", "float32"): 0.50,
    ("matrix_from_axis_angle", "kernel", "float64"): 2.48,
    ("matrix_from_axis_angle", "xp", "float32"): 2.23,
    ("matrix_from_axis_angle", "xp", "float64"): 2.48,
    ("matrix_from_euler", "kernel", "float32"): 0.25,
    ("matrix_from_euler", "kernel", "float64"): 1.24,
    ("matrix_from_euler", "xp", "float32"): 1.21,
    ("matrix_from_euler", "xp", "float64"): 1.15,
    ("matrix_from_quat", "kernel", "float32"): 0.25,
    ("matrix_from_quat", "kernel", "float64"): 1.62,
    ("matrix_from_quat", "xp", "float32"): 1.67,
    ("matrix_from_quat", "xp", "float64"): 1.62,
    ("quat_apply", "kernel", "float32"): 0.50,
    ("quat_apply", "kernel", "float64"): 1.76,  # 4.31 (over BUDGET) until issue 11 rotated through the matrix
    ("quat_apply", "xp", "float32"): 1.83,
    ("quat_apply", "xp", "float64"): 1.76,
    ("quat_from_axis_angle", "kernel", "float32"): 0.25,
    ("quat_from_axis_angle", "kernel", "float64"): 1.49,
    ("quat_from_axis_angle", "xp", "float32"): 1.28,
    ("quat_from_axis_angle", "xp", "float64"): 1.49,
    ("quat_from_euler", "kernel", "float32"): 0.25,
    ("quat_from_euler", "kernel", "float64"): 1.22,
    ("quat_from_euler", "xp", "float32"): 1.32,
    ("quat_from_euler", "xp", "float64"): 1.22,
    ("quat_from_matrix", "kernel", "float32"): 0.37,
    ("quat_from_matrix", "kernel", "float64"): 1.18,
    ("quat_from_matrix", "xp", "float32"): 1.11,
    ("quat_from_matrix", "xp", "float64"): 1.06,
    ("quat_from_rotvec", "kernel", "float32"): 0.25,
    ("quat_from_rotvec", "kernel", "float64"): 1.31,
    ("quat_from_rotvec", "xp", "float32"): 1.34,
    ("quat_from_rotvec", "xp", "float64"): 1.31,
    ("quat_mul", "kernel", "float32"): 0.25,
    ("quat_mul", "kernel", "float64"): 1.29,
    ("quat_mul", "xp", "float32"): 1.35,
    ("quat_mul", "xp", "float64"): 1.29,
    ("rotvec", "kernel", "float32"): 0.50,
    ("rotvec", "kernel", "float64"): 2.49,
    ("rotvec", "xp", "float32"): 2.68,
    ("rotvec", "xp", "float64"): 2.49,
    ("transform_apply", "kernel", "float32"): 0.47,
    ("transform_apply", "kernel", "float64"): 0.65,
    ("transform_apply", "xp", "float32"): 0.73,
    ("transform_apply", "xp", "float64"): 0.58,
    ("transform_exp_R", "kernel", "float32"): 0.50,
    ("transform_exp_R", "kernel", "float64"): 2.66,
    ("transform_exp_R", "xp", "float32"): 2.53,
    ("transform_exp_R", "xp", "float64"): 2.66,
    ("transform_exp_p", "kernel", "float32"): 0.47,
    ("transform_exp_p", "kernel", "float64"): 2.72,
    ("transform_exp_p", "xp", "float32"): 2.56,
    ("transform_exp_p", "xp", "float64"): 2.72,
    ("transform_inv_p", "kernel", "float32"): 0.48,
    ("transform_inv_p", "kernel", "float64"): 1.11,
    ("transform_inv_p", "xp", "float32"): 1.09,
    ("transform_inv_p", "xp", "float64"): 1.11,
    ("transform_log_omega", "kernel", "float32"): 0.88,
    ("transform_log_omega", "kernel", "float64"): 2.21,
    ("transform_log_omega", "xp", "float32"): 2.59,
    ("transform_log_omega", "xp", "float64"): 3.31,
    ("transform_log_v", "kernel", "float32"): 1.49,
    ("transform_log_v", "kernel", "float64"): 4.41,  # over BUDGET near π: test_psweep_transform_log_v_within_budget
    ("transform_log_v", "xp", "float32"): 3.85,
    ("transform_log_v", "xp", "float64"): 3.51,
    ("transform_mul_R", "kernel", "float32"): 0.25,
    ("transform_mul_R", "kernel", "float64"): 0.86,
    ("transform_mul_R", "xp", "float32"): 0.73,
    ("transform_mul_R", "xp", "float64"): 0.71,
    ("transform_mul_p", "kernel", "float32"): 0.48,
    ("transform_mul_p", "kernel", "float64"): 1.20,
    ("transform_mul_p", "xp", "float32"): 1.20,
    ("transform_mul_p", "xp", "float64"): 1.12,
}


def check(name, worst, dtype, path="kernel", where="", budget=True):
    """Assert ``worst`` (eps) is within BUDGET[name] (unless ``budget`` is
    False: a known excess, tested on its own) and within the ratchet of
    (name, path, dtype)."""
    dt = np.dtype(dtype).name
    print(f"ratchet {name} {path} {dt} {where}: {worst:.3f} eps")
    assert not budget or worst <= BUDGET[name], (
        f"{name} ({path}, {dt}, {where}): {worst:.3f} eps over the budget {BUDGET[name]}"
    )
    if os.environ.get("RIGIDKIT_RATCHET_MEASURE"):  # re-measuring: budgets only
        return
    key = (name, path, dt)
    assert key in RATCHET, f"no RATCHET entry for {key} (measured {worst:.3f} eps)"
    limit = RATCHET[key] + RATCHET_MARGIN
    assert worst <= limit, (
        f"{name} ({path}, {dt}, {where}): {worst:.3f} eps, worse than today's {RATCHET[key]} eps "
        f"+ {RATCHET_MARGIN} margin (oracle.RATCHET)"
    )


# -- vectorised double-word sin, cos and atan2 (the sweeps of issue 11) --------
#
# The Euler, coordinate and pose sweeps need sines, cosines and arctangents of
# thousands of inputs per regime: mpmath one element at a time would take
# seconds per regime.  Here they are evaluated in double-word arithmetic (DD
# above), vectorised: sin and cos by Cody–Waite reduction modulo π/2 against
# a three-part π/2 (fl(π/2) + two corrections, 159 bits; the reduced
# argument keeps about 2^-100 relative accuracy for |x| ≤ 2^20) and the
# Taylor series to x^27 / 27! (< 2^-110 for |r| ≤ π/4); atan2 by one exact
# correction of NumPy's arctan2: θ = a0 + atan(d), d = (y cos a0 − x sin a0)
# / (x cos a0 + y sin a0) = tan(θ − a0), |d| ≲ 1e-16 so atan d = d to
# 1e-48.  test_oracle.py checks both against mpmath at 50 digits on a sample.

with mp.workdps(60):
    _PIO2 = []
    _rest = mp.pi / 2
    for _ in range(3):
        _PIO2.append(float(_rest))
        _rest -= mp.mpf(_PIO2[-1])
    _INV_FACT = []
    for _n in range(30):
        _f = 1 / mp.factorial(_n)
        _INV_FACT.append((float(_f), float(_f - mp.mpf(float(_f)))))
    _DEG = float(mp.pi / 180), float(mp.pi / 180 - mp.mpf(float(mp.pi / 180)))
    _PI_DD = float(mp.pi), float(mp.pi - mp.mpf(float(mp.pi)))
    del _rest, _n, _f


def _dd(x):
    return x if isinstance(x, DD) else DD(x)


def dd_radians(a):
    """Degrees (float64) → radians, double-word: a reduced modulo 360 first
    (fmod is exact), then times π/180 to 106 bits."""
    a = np.fmod(np.asarray(a, dtype=np.float64), 360.0)
    return DD(a) * DD(np.full_like(a, _DEG[0]), np.full_like(a, _DEG[1]))


def dd_sincos(x):
    """(sin x, cos x) of double-word or float64 x, |x| ≤ 2^20, as DD arrays."""
    x = _dd(x)
    assert (np.abs(x.hi) <= 2.0**20).all(), "dd_sincos: argument beyond 2^20"
    k = np.rint(x.hi / _PIO2[0])
    r = x - DD(*_two_prod(k, np.full_like(k, _PIO2[0])))
    r = r - DD(*_two_prod(k, np.full_like(k, _PIO2[1])))
    r = r - DD(k * _PIO2[2])
    r2 = r * r

    # sin r = r Σ (−1)^m r^2m / (2m+1)!, cos r = Σ (−1)^m r^2m / (2m)!, by Horner in r².
    def horner(first):
        terms = list(range(first, 28, 2))
        acc = DD(np.zeros_like(k))
        for n in reversed(terms):
            m = (n - first) // 2
            c = _INV_FACT[n]
            sgn = -1.0 if m % 2 else 1.0
            acc = acc * r2 + DD(np.full_like(k, sgn * c[0]), np.full_like(k, sgn * c[1]))
        return acc

    s, c = r * horner(1), horner(0)
    q = np.mod(k, 4)
    sin = DD(np.select([q == 0, q == 1, q == 2], [s.hi, c.hi, -s.hi], -c.hi),
             np.select([q == 0, q == 1, q == 2], [s.lo, c.lo, -s.lo], -c.lo))  # fmt: skip
    cos = DD(np.select([q == 0, q == 1, q == 2], [c.hi, -s.hi, -c.hi], s.hi),
             np.select([q == 0, q == 1, q == 2], [c.lo, -s.lo, -c.lo], s.lo))  # fmt: skip
    return sin, cos


def dd_atan2(y, x):
    """atan2(y, x) ∈ [−π, π] of double-word or float64 arrays (0 at the origin), as DD."""
    y, x = _dd(y), _dd(x)
    a0 = np.arctan2(y.hi, x.hi)
    s, c = dd_sincos(a0)
    num, den = y * c - x * s, x * c + y * s
    origin = (x.hi == 0) & (y.hi == 0)
    d = num / DD(np.where(origin, 1.0, den.hi), np.where(origin, 0.0, den.lo))
    return DD(np.where(origin, 0.0, a0)) + d * (~origin)


# -- broad sweeps of the Euler family ------------------------------------------


def _dd_const(c, like):
    return DD(np.full(np.shape(like.hi), float(c)))


def _dd_elementary(axis, s, c):
    """R_axis(θ) row-major, a list of 9 DD, from sin θ and cos θ."""
    one, zero = _dd_const(1.0, s), _dd_const(0.0, s)
    M = [one if k in (0, 4, 8) else zero for k in range(9)]
    i, j = [(1, 2), (2, 0), (0, 1)][axis]
    M[3 * i + i] = M[3 * j + j] = c
    M[3 * i + j], M[3 * j + i] = -s, s
    M[3 * axis + axis] = one
    return M


def _dd_matmul(A, B):
    return [A[3 * i] * B[j] + A[3 * i + 1] * B[3 + j] + A[3 * i + 2] * B[6 + j] for i in range(3) for j in range(3)]


def _euler_axes(seq):
    """(axes in the order of the product, angle index of each factor)."""
    ax = ["xyz".index(ch) for ch in seq.lower()]
    return (ax, [0, 1, 2]) if seq.isupper() else (ax[::-1], [2, 1, 0])


def euler_matrix_sweep(angles, seq, degrees=False):
    """Exact R(angles) row-major (..., 9), DD (euler_sweep's matrix alone)."""
    a = np.asarray(angles, dtype=np.float64)
    ax, idx = _euler_axes(seq)
    R = None
    for axis, k in zip(ax, idx):
        E = _dd_elementary(axis, *dd_sincos(dd_radians(a[..., k]) if degrees else DD(a[..., k])))
        R = E if R is None else _dd_matmul(R, E)
    return _dd_stack(R)


def euler_sweep(angles, seq, degrees=False):
    """Exact R(angles) row-major (..., 9) and the canonical quaternion of
    the same rotation (..., 4), as DD arrays, for float angles (..., 3) read
    exactly (scipy's reading of ``seq``, as matrix_from_euler above)."""
    a = np.asarray(angles, dtype=np.float64)
    ax, idx = _euler_axes(seq)
    R = q = None
    for axis, k in zip(ax, idx):
        t = dd_radians(a[..., k]) if degrees else DD(a[..., k])
        s, c = dd_sincos(t)
        E = _dd_elementary(axis, s, c)
        R = E if R is None else _dd_matmul(R, E)
        sh, ch = dd_sincos(t * 0.5)
        zero = _dd_const(0.0, sh)
        f = [ch, zero, zero, zero]
        f[1 + axis] = sh
        q = f if q is None else _dd_hamilton(q, f)
    return _dd_stack(R), _dd_canonical_sign(q)


def _dd_canonical_sign(q):
    """(..., 4) DD with w ≥ 0 (the sign at w = 0 is a cut: callers allow both)."""
    sign = np.where(q[0].hi < 0, -1.0, 1.0)
    return _dd_stack([c * sign for c in q])


def dd_euler_middle(R, seq):
    """The exact middle angle (DD) of the rotations R (DD, ..., 9), as
    euler_middle_angle above: β ∈ [−π/2, π/2] (Tait–Bryan) or [0, π] (proper)."""
    ax, _ = _euler_axes(seq)
    i, j, k = ax
    e = lambda r, c: R[..., 3 * r + c]  # noqa: E731
    if i == k:
        m = 3 - i - j
        return dd_atan2((e(i, j) * e(i, j) + e(i, m) * e(i, m)).sqrt(), e(i, i))
    sgn = 1.0 if (j - i) % 3 == 1 else -1.0
    return dd_atan2(e(i, k) * sgn, (e(i, i) * e(i, i) + e(i, j) * e(i, j)).sqrt())


def dd_matrix_of_quat(q):
    """R(q/|q|) row-major (..., 9), DD, of float quaternions (..., 4)."""
    qu, _ = _dd_unit(np.asarray(q, dtype=np.float64))
    return _dd_quat_rotation(qu)


def dd_nearest_rotation(R, q0):
    """The rotation nearest to the float matrices R (..., 3, 3), rounded from
    R(q0) (q0 a DD (..., 4) unit quaternion): its matrix (..., 9) and its
    canonical quaternion, DD (_dd_nearest_quat)."""
    R = np.asarray(R, dtype=np.float64).reshape(*np.shape(R)[:-2], 9)
    qR = _dd_nearest_quat(R, [q0[..., i] for i in range(4)])
    return _dd_quat_rotation([qR[..., i] for i in range(4)]), qR



def sweep_dd_err_eps(got, ref, scale, dtype):
    """sweep_err_eps for a double-word ``got`` (an exact function of a
    result, e.g. the exact matrix of the Euler angles found)."""
    d = np.abs((got - ref).hi)
    scale = np.maximum(np.broadcast_to(np.asarray(scale, dtype=np.float64), d.shape), np.finfo(dtype).tiny)
    return (d / scale).max(axis=-1) / np.finfo(dtype).eps


# -- broad sweeps of the position coordinates ----------------------------------


def pow2_unit(a):
    """(a · 2^-k, k) per row of a float64 array (..., n): the largest
    component brought into [1/2, 1) by a power of two (exact, for rows whose
    components are all within the normal range of the scaled row), so that
    the DD references never overflow or underflow; k = 0 for a zero row."""
    a = np.asarray(a, dtype=np.float64)
    m = np.abs(a).max(axis=-1)
    _, k = np.frexp(np.where(m > 0, m, 1.0))
    return np.ldexp(a, -k[..., None]), k


def _wrap_turn(d):
    """A DD angle difference taken modulo 2π into [−π, π]."""
    two_pi = DD(np.full_like(d.hi, 2 * _PI_DD[0]), np.full_like(d.hi, 2 * _PI_DD[1]))
    return d - two_pi * np.where(d.hi > _PI_DD[0], 1.0, 0.0) + two_pi * np.where(d.hi < -_PI_DD[0], 1.0, 0.0)


def coords_inverse_sweep(p):
    """Exact cylindrical and spherical coordinates of float points (..., 3),
    the radii at the points' scale 2^-k (pow2_unit): a dict of DD arrays
    "r_cyl", "azimuth", "r_sph", "polar" and the scaling "k".  Angles in
    radians, 0 where undefined (on the z axis) as rigidkit's convention."""
    ps, k = pow2_unit(p)
    x, y, z = (DD(ps[..., i]) for i in range(3))
    rho = (x * x + y * y).sqrt()
    return {"k": k, "r_cyl": rho, "azimuth": dd_atan2(y, x), "r_sph": (x * x + y * y + z * z).sqrt(),
            "polar": dd_atan2(rho, z)}  # fmt: skip


def radius_sweep_err_eps(got, ref, k, dtype):
    """Per row |got − ref| / ref in eps, got brought to ref's scale 2^-k."""
    g = np.ldexp(np.asarray(got, dtype=np.float64), -k)
    d = np.abs(((DD(g) - ref)).hi)
    return d / np.maximum(ref.hi, np.finfo(dtype).tiny) / np.finfo(dtype).eps


def angle_sweep_err_eps(got, ref, dtype, degrees=False, modulo_turn=False):
    """Per row |got − ref| in radians (got converted from degrees in DD), in
    eps; modulo 2π with ``modulo_turn`` (an azimuth of π and one of −π + tiny
    are one direction)."""
    g = dd_radians(got) if degrees else DD(np.asarray(got, dtype=np.float64))
    d = g - ref
    if modulo_turn:
        d = _wrap_turn(d)
    return np.abs(d.hi) / np.finfo(dtype).eps


def coords_direct_sweep(c, kind, degrees=False):
    """Exact Cartesian points of float cylindrical (r, θ, h) or spherical
    (r, θ, φ) coordinates (..., 3), at the radius' scale 2^-k: (DD (..., n)
    with n = 2 for cylindrical (x, y; z = h exactly) and 3 for spherical,
    the scaled radius rs, k)."""
    c = np.asarray(c, dtype=np.float64)
    rs, k = pow2_unit(c[..., :1])
    rs, r = rs[..., 0], DD(rs[..., 0])
    ang = (lambda a: dd_radians(a)) if degrees else DD
    s1, c1 = dd_sincos(ang(c[..., 1]))
    if kind == "cylindrical":
        return _dd_stack([r * c1, r * s1]), rs, k
    s2, c2 = dd_sincos(ang(c[..., 2]))
    rho = r * s1
    return _dd_stack([rho * c2, rho * s2, r * c1]), rs, k


# -- broad sweeps of the pose functions ----------------------------------------


def _dd_mat(R):
    """Float matrices (..., 3, 3) as a list of 9 DD (row-major)."""
    R = np.asarray(R, dtype=np.float64)
    return [DD(R[..., i // 3, i % 3]) for i in range(9)]


def _dd_matvec(M, v):
    return [M[3 * i] * v[0] + M[3 * i + 1] * v[1] + M[3 * i + 2] * v[2] for i in range(3)]


def pose_sweep(A, B, x):
    """Exact results for float transforms A, B (..., 4, 4) and points x
    (..., 3), the translations and points scaled by one power of two per row
    (pow2_unit, exact) so that nothing overflows: R_A R_B ("R_mul", DD
    (..., 9)), R_A p_B + p_A ("p_mul"), R_A x + p_A ("apply"), −R_Aᵀ p_A
    ("p_inv"), all at the scale 2^-k ("k"), and the sizes the errors are
    measured against: |p_A| + |p_B| ("s_mul"), |x| + |p_A| ("s_apply"), |p_A|
    ("s_inv"), float64 at the same scale."""
    A, B, x = (np.asarray(a, dtype=np.float64) for a in (A, B, x))
    pA, pB = A[..., :3, 3], B[..., :3, 3]
    s, k = pow2_unit(np.concatenate([pA, pB, x], axis=-1))
    pA, pB, x = ([DD(s[..., 3 * j + i]) for i in range(3)] for j in range(3))
    RA, RB = _dd_mat(A[..., :3, :3]), _dd_mat(B[..., :3, :3])
    RtA = [RA[3 * (i % 3) + i // 3] for i in range(9)]
    n = lambda v: np.linalg.norm(np.stack([c.hi for c in v], axis=-1), axis=-1)  # noqa: E731
    return {
        "k": k,
        "R_mul": _dd_stack(_dd_matmul(RA, RB)),
        "p_mul": _dd_stack([a + b for a, b in zip(_dd_matvec(RA, pB), pA)]),
        "apply": _dd_stack([a + b for a, b in zip(_dd_matvec(RA, x), pA)]),
        "p_inv": _dd_stack([-c for c in _dd_matvec(RtA, pA)]),
        "s_mul": n(pA) + n(pB),
        "s_apply": n(x) + n(pA),
        "s_inv": n(pA),
    }


def twist_sweep(xi):
    """Exact exp of float twists ξ = (ω, v) (..., 6), θ = |ω| > 0: R (DD
    (..., 9)) and the size of each entry's terms (float64, as
    matrix_from_axis_angle), p (DD (..., 3)), θ (float64), and the exact
    quaternion of R (DD (..., 4), w = cos θ/2).  ω's norm and direction at
    ω's own scale (pow2_unit: no underflow for θ = 1e-300); p = v +
    (B θ) u×v + (C θ²) u×(u×v) with B θ = 2 sin²(θ/2)/θ and
    C θ² = 1 − sin θ/θ, the cancellation in the latter costing at most
    1e-32 of |v| (far below an eps)."""
    xi = np.asarray(xi, dtype=np.float64)
    ws, k = pow2_unit(xi[..., :3])
    u, n = _dd_unit(ws)
    theta = n * np.ldexp(1.0, k)
    sh, ch = dd_sincos(theta * 0.5)
    R, scale = _dd_rotation(sh, ch, u)
    v = [DD(xi[..., 3 + i]) for i in range(3)]
    b = sh * (sh / theta) * 2.0
    c = 1.0 - sh * ch * 2.0 / theta
    uv = _skew_apply(u, v)
    uuv = _skew_apply(u, uv)
    p = [v[i] + b * uv[i] + c * uuv[i] for i in range(3)]
    q = _dd_stack([ch] + [sh * c_ for c_ in u])
    return R, scale, _dd_stack(p), theta.hi, q


def log_sweep(T, q0, sign=1.0):
    """Exact log of float transforms T (..., 4, 4) whose block is R(q0)
    rounded (q0 DD (..., 4), unit): (θ, ω, v) of the rotation nearest to the
    block (θ ∈ [0, π], ω = ±θ r, ``sign`` choosing the other logarithm of a
    half turn) and v = V(ω)⁻¹ p, with V⁻¹ p = p − (θ/2) r×p +
    (1 − (θ/2) cot(θ/2)) r×(r×p).  θ ≥ 1e-8 (the first-order nearest
    rotation, _dd_nearest_quat, is good to about eps² absolute, 1e-16 of
    θ = 1e-16 relative)."""
    T = np.asarray(T, dtype=np.float64)
    R = T[..., :3, :3].reshape(*T.shape[:-2], 9)
    q = _dd_nearest_quat(R, [q0[..., i] for i in range(4)])
    w, e = q[..., 0], [q[..., i] * sign for i in range(1, 4)]
    ne = (e[0] * e[0] + e[1] * e[1] + e[2] * e[2]).sqrt()
    half = dd_atan2(ne, w)
    r = [c / ne for c in e]
    theta = half * 2.0
    p = [DD(T[..., i, 3]) for i in range(3)]
    d = 1.0 - half * w / ne  # 1 − (θ/2) cot(θ/2), cot(θ/2) = w/|e|
    rp = _skew_apply(r, p)
    rrp = _skew_apply(r, rp)
    v = [p[i] - half * rp[i] + d * rrp[i] for i in range(3)]
    return theta.hi, _dd_stack([theta * c for c in r]), _dd_stack(v)


def vec_sweep_err_eps(got, ref, scale, dtype):
    """Per row |got − ref|₂ / scale in eps (scales below the normal range
    count as the smallest normal number), ``ref`` DD."""
    got = np.asarray(got, dtype=np.float64).reshape(ref.hi.shape)
    d = np.linalg.norm((got - ref.hi) - ref.lo, axis=-1)
    return d / np.maximum(np.asarray(scale, dtype=np.float64), np.finfo(dtype).tiny) / np.finfo(dtype).eps


# -- issue 14 (mrp): modified Rodrigues parameters and powers ------------------
#
# References one element at a time in mpmath at 50 digits (the sweeps of
# tests/test_oracle.py cache them per regime and keep each as a double-word
# pair, hi + lo, so every path's error is one vectorised subtraction).

BUDGET.update(
    {
        # |Δp| component-wise relative to |p| (p → ε/2 at the identity: full
        # relative accuracy is the claim; |p| ≤ 1, so this bounds the
        # absolute error too)
        "mrp_from_quat": 4,
        # component-wise relative to |p_s| ≥ 1 (|p_s| → ∞ near θ = 0: the
        # shadow set of a rotation near 2π)
        "shadow_mrp_from_quat": 4,
        "quat_from_mrp": 4,  # absolute error of a component (unit output)
        # absolute error of a component over (1 + |t|θ/2): an input angle
        # rounded by δ moves tθ/2 by tδ, the condition of the problem
        "quat_pow": 4,
    }
)


# Today's worst of the sweeps test_msweep_* of tests/test_oracle.py (every
# path of PATHS: torch, JAX and array_api_strict on the xp rows, Dask on the
# kernel rows), measured on x86_64 Linux at issue 14 as the RATCHET above.
RATCHET.update(
    {
        ("mrp_from_quat", "kernel", "float32"): 0.45,
        ("mrp_from_quat", "kernel", "float64"): 1.47,
        ("mrp_from_quat", "xp", "float32"): 1.50,
        ("mrp_from_quat", "xp", "float64"): 1.47,
        ("quat_from_mrp", "kernel", "float32"): 0.25,
        ("quat_from_mrp", "kernel", "float64"): 1.12,
        ("quat_from_mrp", "xp", "float32"): 1.30,
        ("quat_from_mrp", "xp", "float64"): 1.12,
        ("quat_pow", "kernel", "float32"): 0.25,
        ("quat_pow", "kernel", "float64"): 1.31,
        ("quat_pow", "xp", "float32"): 1.33,
        ("quat_pow", "xp", "float64"): 1.31,
        ("shadow_mrp_from_quat", "kernel", "float32"): 0.48,
        ("shadow_mrp_from_quat", "kernel", "float64"): 2.08,
        ("shadow_mrp_from_quat", "xp", "float32"): 1.75,
        ("shadow_mrp_from_quat", "xp", "float64"): 2.08,
    }
)


def _canonical_unit(q):
    return canonical(quat_unit(q))


def mrp_from_quat(q):
    """ε/(1 + η) of the canonical unit quaternion."""
    u = _canonical_unit(q)
    return [c / (1 + u[0]) for c in u[1:]]


def shadow_mrp_from_quat(q):
    """−ε/(1 − η) = −(1 + η) ε/|ε|² of the canonical unit quaternion (ε ≠ 0)."""
    u = _canonical_unit(q)
    e2 = sum(c * c for c in u[1:])
    return [-(1 + u[0]) * c / e2 for c in u[1:]]


def quat_from_mrp(p):
    """Canonical (1 − |p|², 2p)/(1 + |p|²), either set."""
    p = [_mpf(c) for c in p]
    m2 = sum(c * c for c in p)
    return canonical([(1 - m2) / (1 + m2)] + [2 * c / (1 + m2) for c in p])


def quat_pow(q, t):
    """(cos tφ, sin tφ ε/|ε|) of the canonical unit q, φ = atan2(|ε|, η)
    (not canonicalised: continuous in t)."""
    u = _canonical_unit(q)
    s = mp.sqrt(sum(c * c for c in u[1:]))
    if s == 0:
        return [mp.mpf(1), mp.mpf(0), mp.mpf(0), mp.mpf(0)]
    tp = _mpf(t) * mp.atan2(s, u[0])
    return [mp.cos(tp)] + [mp.sin(tp) * c / s for c in u[1:]]


def half_angle(q):
    """θ/2 ∈ [0, π/2] of the canonical unit quaternion."""
    u = _canonical_unit(q)
    return mp.atan2(mp.sqrt(sum(c * c for c in u[1:])), u[0])


def mp_rows(rows):
    """Rows of mpf values as a double-word DD (hi + lo exact to ~2^-106)."""
    hi = np.array([[float(c) for c in r] for r in rows], dtype=np.float64)
    lo = np.array([[float(c - mp.mpf(float(c))) for c in r] for r in rows], dtype=np.float64)
    return DD(hi, lo)


def mp_norms(rows):
    """The Euclidean norm of each row of mpf values, as float64."""
    return np.array([float(mp.sqrt(sum(c * c for c in r))) for r in rows], dtype=np.float64)


def comp_err_eps(got, ref, scale, dtype):
    """max |got − ref| over each row's components, over ``scale`` (per row),
    in eps of ``dtype``; ref a DD of rows (mp_rows)."""
    got = np.asarray(got, dtype=np.float64).reshape(ref.hi.shape)
    d = np.max(np.abs((got - ref.hi) - ref.lo), axis=-1)
    return d / np.maximum(np.asarray(scale, dtype=np.float64), np.finfo(np.float64).tiny) / np.finfo(dtype).eps
