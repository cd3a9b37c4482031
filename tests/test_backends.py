"""The three ways a call can run, checked against each other.

(a) Parity: ``rigidkit._xp`` on NumPy (an independent implementation of the
    same maths) against the compiled gufuncs, function by function, on random
    and hard inputs, with invalid elements NaN in both.
(b) array_api_strict: the public functions keep the array type and dtype and
    agree with the NumPy results; invalid elements come back as NaN.
(c) Dask: a Dask array stays lazy and computes the NumPy result chunk by chunk.
"""

from __future__ import annotations

import functools
import inspect
import math
import warnings
from dataclasses import dataclass
from typing import Callable

import numpy as np
import pytest

import rigidkit as rk
from rigidkit import _registry, _xp
from rigidkit._kernels import _gufuncs as gu
from strategies import point_regimes

xpm, xpq, xpc, xpa, xpe = _xp.matrices, _xp.quaternions, _xp.coordinates, _xp.axis_angle, _xp.euler
xpp = _xp.poses
FLOATS = [np.float32, np.float64]
CORE = {"angle": (), "deg": (), "rot": (3, 3), "mat": (3, 3), "vec": (3,), "quat": (4,), "cyl": (3,), "sph": (3,), "tf": (4, 4), "twist": (6,)}

# One budget for every comparison of two implementations: ≤ 4 eps of the
# dtype, relative to the 2-norm of each output element (Euclidean for a
# vector, spectral for a matrix): 1 for rotations and unit quaternions, which
# makes it DESIGN.md's budget for unit-scale outputs, and |v| for a rotated
# vector or 1/|q| for an inverse, whose rounding scales with them.  The two
# sides evaluate the same formulas in a different order and precision (the
# float32 kernels compute in double, _xp in the dtype; NumPy's matmul, sums
# and SIMD sin/cos against libm), each within about 2 eps of the exact value.
BUDGET_EPS = 4


def _seed(*parts):
    return sum(ord(ch) * (i + 1) for i, ch in enumerate("/".join(map(str, parts)))) % 2**32


def _gufuncs():
    """Every gufunc but the test-only ``_test_*`` ones (gu_testing.cpp), which
    no public function or _xp twin has."""
    return sorted(n for n in dir(gu) if isinstance(getattr(gu, n), np.ufunc) and not n.startswith("_test_"))


def assert_parity(actual, expected, dtype, core_ndim, budget=BUDGET_EPS):
    """Same shape and dtype, NaN at the same elements, and the finite values
    within ``budget`` eps of each element's scale."""
    a, b = np.asarray(actual), np.asarray(expected)
    assert a.shape == b.shape, (a.shape, b.shape)
    assert a.dtype == b.dtype == np.dtype(dtype), (a.dtype, b.dtype)
    nan_a, nan_b = np.isnan(a), np.isnan(b)
    bad = np.argwhere(nan_a != nan_b)
    assert bad.size == 0, f"NaN in one result only, at {bad[:5].tolist()}"
    if b.size == 0:
        return
    b0 = np.where(nan_b, 0, b).astype(np.float64)
    a0 = np.where(nan_a, 0, a).astype(np.float64)
    if core_ndim == 0:
        scale = np.abs(b0)
    else:
        # The norm of b0/m, times m (the largest |entry|): no overflow for huge outputs.
        axes = tuple(range(b0.ndim - core_ndim, b0.ndim))
        m = np.max(np.abs(b0), axis=axes, keepdims=True)
        unit = b0 / np.where(m > 0, m, 1.0)
        if core_ndim == 1:
            scale = m * np.linalg.norm(unit, axis=-1, keepdims=True)
        else:
            scale = m * np.linalg.norm(unit, ord=2, axis=(-2, -1), keepdims=True)
    err = np.abs(a0 - b0)
    eps = np.finfo(dtype).eps
    tol = np.broadcast_to(budget * eps * scale, err.shape)
    worst = np.unravel_index(np.argmax(err - tol), err.shape)
    assert np.all(err <= tol), (
        f"{err[worst]:.3g} > {tol[worst]:.3g} at {worst}: {a[worst]!r} vs {b[worst]!r} "
        f"({err[worst] / (eps * np.broadcast_to(scale, err.shape)[worst]):.2f} eps of the element's scale)"
    )


def assert_outputs_parity(actual, expected, dtype, core_ndim):
    """assert_parity for every output of a gufunc: a tuple of outputs (a real
    one, then int8 status outputs) is compared output by output, the real
    values within the budget and the statuses exactly."""
    if not isinstance(expected, tuple):
        return assert_parity(actual, expected, dtype, _first_rank(core_ndim))
    assert isinstance(actual, tuple) and len(actual) == len(expected)
    # core_ndim: the rank of the first output, or one rank per output.
    ranks = core_ndim if isinstance(core_ndim, tuple) else (core_ndim,) + (0,) * (len(expected) - 1)
    for a, e, k in zip(actual, expected, ranks):
        a, e = np.asarray(a), np.asarray(e)
        if e.dtype == np.int8 or a.dtype == np.int8:
            assert a.dtype == e.dtype == np.int8, (a.dtype, e.dtype)
            np.testing.assert_array_equal(a, e)
        else:
            assert_parity(a, e, dtype, k)


def _first_rank(core_ndim):
    return core_ndim[0] if isinstance(core_ndim, tuple) else core_ndim


def _values(out):
    """The real output of a gufunc result (the first, if it also has statuses)."""
    return out[0] if isinstance(out, tuple) else out


def _elements_nan(out, core_ndim):
    """Per batch element: all NaN (True), none NaN (False); fails if mixed."""
    core_ndim = _first_rank(core_ndim)
    nan = np.isnan(np.asarray(out))
    axes = tuple(range(nan.ndim - core_ndim, nan.ndim))
    all_nan, any_nan = nan.all(axis=axes), nan.any(axis=axes)
    np.testing.assert_array_equal(all_nan, any_nan)
    return all_nan


def _gufunc_quiet(uf, *args):
    """A gufunc called directly, invalid elements quietly NaN (as the kernels write them)."""
    with np.errstate(invalid="ignore"):
        return uf(*args)


# --------------------------------------------------------------------------
# Inputs: random plus the hard regimes of DESIGN.md, by operand kind.
# --------------------------------------------------------------------------

_PI = math.pi
_HARD_ANGLES = [0.0, -0.0, 1e-8, -1e-8, 1e-4, _PI / 2, _PI - 1e-8, _PI, -_PI, 2 * _PI - 1e-8, 2 * _PI, 40.0]
_HARD_DEGREES = [*range(-720, 721, 45), 1e-8, -1e-8, 89.99999, 180 - 1e-6, 359.9999, -359.9999, 1e6 + 0.5, -1e5 - 90]


def _unit(v):
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def _axis_angle_quats(theta, axes):
    theta = np.asarray(theta, np.float64)
    return np.concatenate([np.cos(theta / 2)[:, None], np.sin(theta / 2)[:, None] * axes], axis=-1)


def hard_quats(rng, dtype):
    thetas = [0.0, 1e-8, 1e-4, math.pi / 2, math.pi - 1e-4, math.pi - 1e-8, math.pi, 2 * math.pi - 1e-8]
    q = [_axis_angle_quats(thetas, _unit(rng.normal(size=(len(thetas), 3))))]
    q.append(np.eye(4))  # identity and the half turns about x, y, z (w = 0)
    q.append(-np.eye(4))
    q.append([[1e-8, 1.0, 0.0, 0.0], [-1e-8, 0.6, 0.8, 0.0], [0.0, 1.0, 1.0, 1.0], [-0.0, 0.0, -1.0, 0.0]])
    q = np.concatenate(q)
    tiny = 1e-200 if dtype == np.float64 else 1e-30  # squares underflow: the rescaled path
    q = np.concatenate([q, q[:6] * tiny, q[:6] * 3.0, q[:6] * 1e-3])
    return q.astype(dtype)


def huge_quats(rng, dtype):
    q = hard_quats(rng, np.float64)[:12]
    big = [1e200, 1e300] if dtype == np.float64 else [1e20, 1e30]  # squares overflow
    return np.concatenate([q * s for s in big]).astype(dtype)


_EXACT_HALF_TURNS = [
    np.diag([1.0, -1.0, -1.0]),
    np.diag([-1.0, 1.0, -1.0]),
    np.diag([-1.0, -1.0, 1.0]),
    [[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]],  # π about (1, 1, 0)/√2
    [[-1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0]],  # π about (0, 1, 1)/√2
]


def rotations(rng, dtype, n=300):
    R = [rk.matrix_from_quat(rng.normal(size=(n, 4))), np.asarray(_EXACT_HALF_TURNS)]
    R.append(rk.matrix_from_quat(hard_quats(rng, np.float64)))
    R.append(rk.rotx(np.asarray(_HARD_ANGLES)))
    return np.concatenate(R).astype(dtype)


def _stretch(R, delta):
    R = np.array(R, copy=True)
    R[..., :, 0] *= 1 + delta  # max |RᵀR − I| ≈ 2 delta
    return R


def near_rotations(rng, dtype):
    """Valid and invalid matrices for quat_from_matrix and rotation_deviation,
    none within a factor 2 of the tolerance (where the two implementations'
    different rounding of max |RᵀR − I| could decide differently)."""
    tol = rk.rotation_tolerance(dtype)
    R = rotations(rng, np.float64, n=40)
    out = [R, _stretch(R[:20], tol / 4), _stretch(R[:20], 4 * tol), -R[:10], R[:10, :, [1, 0, 2]], 2 * R[:5]]
    return np.concatenate(out).astype(dtype)


def angles(rng, dtype, n=300):
    return np.concatenate([rng.uniform(-10, 10, n), _HARD_ANGLES, [1e4, -1e4 + 0.1]]).astype(dtype)


def degrees(rng, dtype, n=300):
    return np.concatenate([rng.uniform(-1000, 1000, n), _HARD_DEGREES]).astype(dtype)


def vectors(rng, dtype, n):
    v = rng.normal(size=(n, 3))
    v[:4] = [[0, 0, 0], [1, 0, 0], [0, 1e-9, 0], [0, 0, -1]]
    return v.astype(dtype)


def quats(rng, dtype, n=300):
    return np.concatenate([rng.normal(size=(n, 4)), hard_quats(rng, np.float64)]).astype(dtype)


# gufunc name -> (the _xp function with the gufunc's positional arguments,
#                 inputs(rng, dtype) -> tuple of operands, core rank of the output)
def _quat_pair(rng, dtype):
    q = quats(rng, dtype)
    return q, np.concatenate([q[len(q) // 2 :], q[: len(q) // 2]])


def _axis_angle(rng, dtype):
    a = angles(rng, dtype)
    ax = vectors(rng, dtype, len(a))
    ax[0] = 0.0  # a zero axis with a random (non-zero) angle: invalid in both
    ax[1] = 0.0
    a[1] = 0.0  # ... and with a zero angle: the identity in both
    tiny = 1e-200 if dtype == np.float64 else 1e-30
    ax[2:10] *= tiny
    return a, ax


def points(rng, dtype, n=300):
    """Random points and every hard regime of strategies.point_regimes."""
    hard = np.concatenate(list(point_regimes(rng, dtype).values()))
    return np.concatenate([rng.normal(size=(n, 3)).astype(dtype), hard])


def cylindricals(rng, dtype, n=300):
    """(r, θ, h) with r ≥ 0 (0, tiny, huge), hard angles and random ones."""
    tiny, huge = (1e-200, 1e200) if dtype == np.float64 else (1e-30, 1e30)
    theta = angles(rng, np.float64, n)
    r = np.abs(rng.normal(size=len(theta))) * 10.0 ** rng.integers(-3, 4, len(theta))
    r[:6] = [0.0, -0.0, tiny, huge, 1.0, 1.0]
    return np.stack([r, theta, rng.normal(size=len(theta))], axis=-1).astype(dtype)


def cylindricals_deg(rng, dtype):
    c = cylindricals(rng, dtype).astype(np.float64)
    d = degrees(rng, np.float64, n=len(c))
    c[:, 1] = d[: len(c)]
    return c.astype(dtype)


def sphericals(rng, dtype, deg=False):
    s = (cylindricals_deg(rng, dtype) if deg else cylindricals(rng, dtype)).astype(np.float64)
    s[:, 2] = rng.permutation(s[:, 1])
    return s.astype(dtype)


def rotvecs(rng, dtype, n=300):
    """Rotation vectors: random norms up to about 2π, the zero vector, tiny
    norms; for float64 also huge norms and half turns.  (Not for float32: the
    kernels compute in double, _xp in float32, and |v| rounded to float32
    moves the angle by ulp(|v|), which is many eps of the output for a huge
    |v|, and flips the canonical sign of q at a half turn.)"""
    v = vectors(rng, dtype, n).astype(np.float64) * rng.uniform(0, 1, (n, 1))
    v[4:8] *= 1e-300 if dtype == np.float64 else 1e-35
    if dtype == np.float64:
        v[8:12] *= 1e150
        v[12:16] *= np.pi / np.linalg.norm(v[12:16], axis=-1, keepdims=True)  # half turns
    return v.astype(dtype)


def _axis_angle_vec(rng, dtype):
    a, ax = _axis_angle(rng, dtype)
    return a, ax, vectors(rng, dtype, len(a))


def _axis_angle_deg(rng, dtype):
    """Angles in degrees (random, and the multiples of 45 of _HARD_DEGREES)
    with _axis_angle's axes (zero, tiny)."""
    _, ax = _axis_angle(rng, dtype)
    a = degrees(rng, dtype, n=len(ax))[: len(ax)]
    a[1] = 0.0  # a zero axis with a zero angle: the identity in both
    return a, ax


def _axis_angle_deg_vec(rng, dtype):
    a, ax = _axis_angle_deg(rng, dtype)
    return a, ax, vectors(rng, dtype, len(a))


def rotvecs_deg(rng, dtype, n=300):
    """rotvecs scaled to degrees, and multiples of 90° along the coordinate axes."""
    v = rotvecs(rng, dtype, n).astype(np.float64) * (180.0 / np.pi)
    v[16:40] = np.repeat(np.eye(3), 8, axis=0) * (90.0 * (np.arange(24) % 8 - 4))[:, None]
    return v.astype(dtype)


def euler_angles(rng, dtype, n=300):
    """Random angles, the locks (±π/2 and 0, π) and, in float64, multiples of
    π/2 for every angle.  Not near (but off) a lock: there the first/third
    split is conditioned as 1/(distance from the lock), and two correct
    implementations differ by that much (the rebuilt matrices agree; see
    test_euler.py).  Not multiples of π/2 in float32: their angles sit on the
    ±π cut, which rounding decides differently in the two."""
    a = rng.uniform(-4, 4, (n, 3))
    a[:40, 1] = np.repeat([_PI / 2, -_PI / 2, 0.0, _PI, 3 * _PI / 4], 8)
    if dtype == np.float64:
        a[40:60] = rng.integers(-4, 5, (20, 3)) * (_PI / 2)
    return a.astype(dtype)


def euler_degrees(rng, dtype, n=300):
    a = rng.uniform(-400, 400, (n, 3))
    if dtype == np.float64:  # (in float32 exact half turns sit on the canonical-sign cut w = 0)
        a[:60] = rng.integers(-8, 9, (60, 3)) * 45.0
    return a.astype(dtype)


def euler_rotations(rng, dtype, code):
    """Rotations of Euler angles for sequence ``code``, as the kernels build
    them: exact locks and well-conditioned ones (the middle angle at least
    0.4 from a lock: the angles' condition number, 1/(distance), is then at
    most 2.6, so the two implementations' few-eps quaternions give angles
    within the budget)."""
    a = euler_angles(rng, np.float64)
    proper = int(code) % 27 // 9 == int(code) % 3
    mid = rng.uniform(0.4, _PI - 0.4, len(a)) - (0.0 if proper else _PI / 2)
    a[60:, 1] = mid[60:]
    return gu.matrix_from_euler(a, code).astype(dtype)


def _homogeneous(R, p):
    """[[R, p], [0 0 0 1]] in float64."""
    R = np.asarray(R, np.float64)
    T = np.zeros((*R.shape[:-2], 4, 4))
    T[..., :3, :3], T[..., :3, 3], T[..., 3, 3] = R, p, 1.0
    return T


def transforms(rng, dtype, n=300):
    """Transforms of the rotations above, with translations of norms 1e-3 to 1e3 and zero."""
    R = rotations(rng, np.float64, n)
    p = vectors(rng, np.float64, len(R)) * 10.0 ** rng.integers(-3, 4, (len(R), 1))
    return _homogeneous(R, p).astype(dtype)


def near_transforms(rng, dtype):
    """Valid and invalid transforms: near_rotations's blocks, and last rows off
    (0, 0, 0, 1) by tol/4 (valid) and 4 tol (invalid)."""
    tol = rk.rotation_tolerance(dtype)
    R = near_rotations(rng, np.float64)
    T = _homogeneous(R, vectors(rng, np.float64, len(R)) * 10.0 ** rng.integers(-2, 3, (len(R), 1)))
    T[:20, 3, 0] += tol / 4
    T[20:30, 3, 3] += 4 * tol
    return T.astype(dtype)


def twists(rng, dtype, n=300):
    """(ω, v): the rotation vectors of rotvecs (tiny, huge, half turns), v of
    norms 1e-3 to 1e3.  With a huge |ω| the translation is V v ≈ u(uᵀv),
    whose rounding is a few eps of |v|, not of the (possibly much smaller)
    output, which is the scale of the parity budget: there v = 0 and only the
    rotation is compared."""
    w = rotvecs(rng, dtype, n).astype(np.float64)
    v = vectors(rng, np.float64, len(w)) * 10.0 ** rng.integers(-3, 4, (len(w), 1))
    v[np.linalg.norm(w, axis=-1) > 1e3] = 0.0
    return np.concatenate([w, v], axis=-1).astype(dtype)


# The kernels' sequence codes (one source: the compiled module's table).
_ZYX, _xyz, _ZXZ, _yzy = (float(gu.EULER_SEQUENCE_CODES[s]) for s in ("ZYX", "xyz", "ZXZ", "yzy"))


# Test data: the inputs of each gufunc's parity test, inputs(rng, dtype) ->
# the gufunc's positional arguments (random values and the hard regimes of
# the operands, tuned per function: see the factories above).
INPUTS = {
    "rotx": lambda r, d: (angles(r, d),),
    "roty": lambda r, d: (angles(r, d),),
    "rotz": lambda r, d: (angles(r, d),),
    "rotx_deg": lambda r, d: (degrees(r, d),),
    "roty_deg": lambda r, d: (degrees(r, d),),
    "rotz_deg": lambda r, d: (degrees(r, d),),
    "matrix_mul": lambda r, d: (rotations(r, d), rotations(r, d)[::-1]),
    "matrix_apply": lambda r, d: (rotations(r, d), vectors(r, d, len(rotations(r, d)))),
    "matrix_inv": lambda r, d: (near_rotations(r, d), rk.rotation_tolerance(d)),
    "skew": lambda r, d: (vectors(r, d, 100),),
    "vee": lambda r, d: (np.concatenate([rotations(r, d), r.normal(size=(50, 3, 3)).astype(d)]),),
    "rotation_deviation": lambda r, d: (near_rotations(r, d),),
    "matrix_from_quat": lambda r, d: (quats(r, d),),
    "quat_from_matrix": lambda r, d: (near_rotations(r, d), rk.rotation_tolerance(d)),
    "quat_mul": _quat_pair,
    "quat_apply": lambda r, d: (quats(r, d), vectors(r, d, len(quats(r, d)))),
    "quat_conj": lambda r, d: (quats(r, d),),
    "quat_inv": lambda r, d: (quats(r, d),),
    "quat_normalize": lambda r, d: (quats(r, d),),
    "quat_canonical": lambda r, d: (quats(r, d),),
    "quat_from_axis_angle": _axis_angle,
    "quat_from_axis_angle_deg": _axis_angle_deg,
    "cylindrical_from_cartesian": lambda r, d: (points(r, d),),
    "cylindrical_from_cartesian_deg": lambda r, d: (points(r, d),),
    "spherical_from_cartesian": lambda r, d: (points(r, d),),
    "spherical_from_cartesian_deg": lambda r, d: (points(r, d),),
    "cartesian_from_cylindrical": lambda r, d: (cylindricals(r, d),),
    "cartesian_from_cylindrical_deg": lambda r, d: (cylindricals_deg(r, d),),
    "cartesian_from_spherical": lambda r, d: (sphericals(r, d),),
    "cartesian_from_spherical_deg": lambda r, d: (sphericals(r, d, True),),
    "slerp": lambda r, d: (*_quat_pair(r, d), r.uniform(-0.5, 1.5, len(quats(r, d))).astype(d)),
    "matrix_from_axis_angle": _axis_angle,
    "matrix_from_axis_angle_deg": _axis_angle_deg,
    "axis_angle_apply": _axis_angle_vec,
    "axis_angle_apply_deg": _axis_angle_deg_vec,
    "axis_angle_from_matrix": lambda r, d: (near_rotations(r, d), rk.rotation_tolerance(d)),
    "axis_angle_from_matrix_deg": lambda r, d: (near_rotations(r, d), rk.rotation_tolerance(d)),
    "axis_angle_solutions": lambda r, d: (near_rotations(r, d), rk.rotation_tolerance(d)),
    "axis_angle_solutions_deg": lambda r, d: (near_rotations(r, d), rk.rotation_tolerance(d)),
    "axis_angle_from_quat": lambda r, d: (quats(r, d),),
    "axis_angle_from_quat_deg": lambda r, d: (quats(r, d),),
    "matrix_from_rotvec": lambda r, d: (rotvecs(r, d),),
    "matrix_from_rotvec_deg": lambda r, d: (rotvecs_deg(r, d),),
    "rotvec_from_matrix": lambda r, d: (near_rotations(r, d), rk.rotation_tolerance(d)),
    "rotvec_from_matrix_deg": lambda r, d: (near_rotations(r, d), rk.rotation_tolerance(d)),
    "quat_from_rotvec": lambda r, d: (rotvecs(r, d),),
    "quat_from_rotvec_deg": lambda r, d: (rotvecs_deg(r, d),),
    "rotvec_from_quat": lambda r, d: (quats(r, d),),
    "rotvec_from_quat_deg": lambda r, d: (quats(r, d),),
    "matrix_from_euler": lambda r, d: (euler_angles(r, d), _xyz),
    "matrix_from_euler_deg": lambda r, d: (euler_degrees(r, d), _ZXZ),
    "quat_from_euler": lambda r, d: (euler_angles(r, d), _ZYX),
    "quat_from_euler_deg": lambda r, d: (euler_degrees(r, d), _yzy),
    "euler_from_matrix": lambda r, d: (euler_rotations(r, d, _ZYX), _ZYX, rk.rotation_tolerance(d)),
    "euler_from_matrix_deg": lambda r, d: (euler_rotations(r, d, _yzy), _yzy, rk.rotation_tolerance(d)),
    "euler_from_quat": lambda r, d: (quats(r, d), _xyz),
    "euler_from_quat_deg": lambda r, d: (quats(r, d), _ZXZ),
    "euler_solutions": lambda r, d: (euler_rotations(r, d, _ZXZ), _ZXZ, rk.rotation_tolerance(d)),
    "euler_solutions_deg": lambda r, d: (euler_rotations(r, d, _yzy), _yzy, rk.rotation_tolerance(d)),
    "transform_from": lambda r, d: (near_rotations(r, d), vectors(r, d, len(near_rotations(r, d))), rk.rotation_tolerance(d)),
    "transform_parts": lambda r, d: (near_transforms(r, d), rk.rotation_tolerance(d)),
    "transform_deviation": lambda r, d: (near_transforms(r, d),),
    "transform_mul": lambda r, d: (transforms(r, d), transforms(r, d)[::-1]),
    "transform_inv": lambda r, d: (near_transforms(r, d), rk.rotation_tolerance(d)),
    "transform_apply": lambda r, d: (transforms(r, d), vectors(r, d, len(transforms(r, d)))),
    "transform_exp": lambda r, d: (twists(r, d),),
    "transform_log": lambda r, d: (near_transforms(r, d), rk.rotation_tolerance(d)),
}


# The inputs of a gufunc without an INPUTS entry: one factory per operand
# kind of the registry (a rotation or transform that the function checks, at
# a tol, gets valid and invalid ones), truncated to a common length, and the
# dtype's tolerance and eps for the scalars the function fills in.
_KIND_INPUTS = {
    "angle": angles, "deg": degrees, "scalar": lambda r, d: r.uniform(-0.5, 1.5, 300).astype(d),
    "quat": quats, "rot": rotations, "checked_rot": near_rotations, "tf": transforms, "checked_tf": near_transforms,
    "mat": lambda r, d: np.concatenate([rotations(r, d), r.normal(size=(50, 3, 3)).astype(d)]),
    "vec": lambda r, d: vectors(r, d, 300), "axis": lambda r, d: vectors(r, d, 300),
    "cyl": cylindricals, "sph": sphericals, "twist": twists,
}  # fmt: skip
_FILLED_INPUTS = {"tol": lambda d: rk.rotation_tolerance(d)}


def _kind_inputs(row, degrees):
    checked = "tol" in row.filled or row.predicate

    def inputs(rng, dtype):
        kinds = [("checked_" + o.kind if checked and o.kind in ("rot", "tf") else o.kind) for o in row.operands]
        kinds = ["deg" if degrees and k == "angle" else k for k in kinds]
        ops = [_KIND_INPUTS[k](rng, dtype) for k in kinds]
        n = min(len(a) for a in ops)
        return (*(a[:n] for a in ops), *(_FILLED_INPUTS[f](dtype) for f in row.filled))

    return inputs


def _parity_entry(row, uf, xpf, degrees):
    """(the _xp function of the registry, the inputs, the core rank of each output)."""
    ranks = tuple(len(c) for c in row.outputs)
    inputs = INPUTS.get(uf.__name__) or _kind_inputs(row, degrees)  # a sequence code: INPUTS needs a row
    return xpf, inputs, ranks[0] if len(ranks) == 1 else ranks


# gufunc name -> (the _xp function with the gufunc's positional arguments,
#                 inputs(rng, dtype) -> tuple of operands, core rank of the output),
# for every gufunc of the registry.
# (A gufunc behind two public functions is tested once, with its first row's _xp function.)
PARITY = {}
for _row in _registry.ROWS.values():
    for _uf, _xpf, _deg in _row.variants():
        PARITY.setdefault(_uf.__name__, _parity_entry(_row, _uf, _xpf, _deg))


def test_parity_table_covers_every_gufunc():
    assert sorted(PARITY) == _gufuncs()
    assert set(INPUTS) <= set(PARITY)  # no inputs for a gufunc the registry does not have


@pytest.mark.parametrize("dtype", FLOATS)
def test_kind_inputs_give_parity_where_tuned_inputs_exist(dtype):
    """The per-kind inputs (for a gufunc without tuned INPUTS) are valid
    parity inputs: on a few rows whose tuned inputs exist they agree too."""
    for name in ("quat_mul", "matrix_apply", "quat_from_matrix", "transform_log", "cartesian_from_spherical"):
        row = _registry.ROWS[name]
        uf, xpf, _ = row.variants()[0]
        args = _kind_inputs(row, False)(np.random.default_rng(_seed(name, dtype, "kind")), dtype)
        expected = _gufunc_quiet(uf, *args)
        assert_outputs_parity(xpf(*args), expected, dtype, PARITY[name][2])


@pytest.mark.parametrize("name", [n for n in _gufuncs() if not n.startswith("rot")])
def test_xp_has_the_gufunc_names_and_arguments(name):
    """Same function name in _xp, taking the gufunc's inputs positionally.
    (The elementary rotations are one _xp function, ``elementary(angle, axis, degrees)``.)"""
    uf = getattr(gu, name)
    fn = next(getattr(m, name) for m in (xpm, xpq, xpc, xpa, xpe, xpp) if hasattr(m, name))
    assert fn is PARITY[name][0]
    params = [
        p for p in inspect.signature(fn).parameters.values() if p.kind in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD)
    ]
    assert len(params) == uf.nin


@pytest.mark.parametrize("dtype", FLOATS)
@pytest.mark.parametrize("name", sorted(PARITY))
def test_parity_xp_numpy_vs_gufunc(name, dtype):
    xpf, inputs, core_ndim = PARITY[name]
    args = inputs(np.random.default_rng(_seed(name, dtype)), dtype)
    expected = _gufunc_quiet(getattr(gu, name), *args)
    actual = xpf(*args)
    assert_outputs_parity(actual, expected, dtype, core_ndim)
    _elements_nan(_values(expected), core_ndim)
    _elements_nan(_values(actual), core_ndim)


@pytest.mark.parametrize("dtype", FLOATS)
def test_parity_inputs_contain_invalid_and_valid(dtype):
    """The parity inputs above do reach the invalid branches (else NaN parity
    would be vacuous): reflections, stretched matrices and zero axes."""
    rng = np.random.default_rng(0)
    q = _gufunc_quiet(gu.quat_from_matrix, near_rotations(rng, dtype), rk.rotation_tolerance(dtype))
    nan = _elements_nan(q, 1)
    assert nan.any() and not nan.all()
    q = _gufunc_quiet(gu.quat_from_axis_angle, *_axis_angle(rng, dtype))
    assert _elements_nan(q, 1)[0] and not _elements_nan(q, 1)[1]


# Invalid values, by operand kind, to put into otherwise valid batches.
INVALID = {
    "angle": [np.nan, np.inf, -np.inf],
    "quat": [[np.nan, 0, 0, 0], [0, np.inf, 0, 0], [0, 0, 0, 0], [1, 0, -np.inf, 1], [np.inf, -np.inf, np.inf, np.inf]],
    "vec": [[np.nan, 0, 0], [0, 0, np.inf], [np.inf, -np.inf, np.inf]],
    "mat": [np.full((3, 3), np.nan), np.where(np.eye(3) > 0, np.inf, 0.0), np.full((3, 3), np.inf)],
}
INVALID["rot"] = INVALID["mat"]
INVALID["tf"] = [np.full((4, 4), np.nan), np.where(np.eye(4) > 0, np.inf, 0.0), np.full((4, 4), -np.inf)]
INVALID["twist"] = [[np.nan, 0, 0, 0, 0, 0], [0, 0, 0, 0, 0, np.inf], [np.inf, -np.inf, np.inf, 0, 1, 0]]
INVALID["deg"] = INVALID["angle"]
# (r, θ, h) and (r, θ, φ): non-finite, or a negative radius.
INVALID["cyl"] = INVALID["sph"] = [[np.nan, 0, 0], [1, np.inf, 0], [-1, 0, 0], [-1e-300, 0, 0], [1, 0, -np.inf]]


def _parity_kinds(row, degrees):
    """The INVALID kind of each input of a gufunc of ``row`` (None: a scalar
    the function fills in, a tolerance or a code, left valid)."""
    kinds = {"angle": "deg" if degrees else "angle", "axis": "vec", "scalar": "angle"}
    return tuple(kinds.get(o.kind, o.kind) for o in row.operands) + (None,) * len(row.filled)


_PARITY_KINDS = {}
for _row in _registry.ROWS.values():
    for _uf, _, _deg in _row.variants():
        _PARITY_KINDS.setdefault(_uf.__name__, _parity_kinds(_row, _deg))


def _with_invalid(name, dtype, seed):
    """The parity inputs with invalid values written into every operand in turn."""
    xpf, inputs, core_ndim = PARITY[name]
    rng = np.random.default_rng(seed)
    args = [np.array(a, copy=True) if isinstance(a, np.ndarray) else a for a in inputs(rng, dtype)]
    for i, kind in enumerate(_PARITY_KINDS[name]):
        if kind is None:
            continue
        for j, bad in enumerate(INVALID[kind]):
            args[i][10 + 7 * i + 3 * j] = bad
    return args


@pytest.mark.parametrize("dtype", FLOATS)
@pytest.mark.parametrize("name", sorted(PARITY))
def test_parity_invalid_elements_nan_in_both(name, dtype):
    xpf, _, core_ndim = PARITY[name]
    args = _with_invalid(name, dtype, _seed(name, dtype, "bad"))
    expected = _gufunc_quiet(getattr(gu, name), *args)
    actual = xpf(*args)  # no warning: pytest turns one into an error (test_xp_no_warnings_on_invalid_input)
    assert _elements_nan(_values(expected), core_ndim).sum() >= 2  # the invalid values did land
    assert_outputs_parity(actual, expected, dtype, core_ndim)




@pytest.mark.parametrize(
    "name",
    sorted(PARITY),
)
def test_xp_no_warnings_on_invalid_input(name):
    """The _xp module promises NaN without warnings on NumPy."""
    xpf = PARITY[name][0]
    args = _with_invalid(name, np.float64, 1)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        xpf(*args)


HUGE = {
    "matrix_from_quat": lambda q: (q,),
    "quat_mul": lambda q: (q, q[::-1]),
    "quat_apply": lambda q: (q, np.ones((len(q), 3), q.dtype)),
    "quat_conj": lambda q: (q,),
    "quat_inv": lambda q: (q,),
    "quat_normalize": lambda q: (q,),
    "quat_canonical": lambda q: (q,),
    "quat_from_axis_angle": lambda q: (np.full(len(q), 0.7, q.dtype), q[:, 1:] + q[:, :1]),
}


@pytest.mark.parametrize("dtype", FLOATS)
@pytest.mark.parametrize("name", sorted(HUGE))
def test_parity_huge_quaternions(name, dtype):
    """|q|² would overflow: both implementations rescale first."""
    args = HUGE[name](huge_quats(np.random.default_rng(0), dtype))
    expected = _gufunc_quiet(getattr(gu, name), *args)
    actual = PARITY[name][0](*args)
    assert not np.isnan(expected).any()
    assert_parity(actual, expected, dtype, PARITY[name][2])


@pytest.mark.parametrize("name", sorted(HUGE))
def test_xp_no_warnings_on_huge_quaternions(name):
    args = HUGE[name](huge_quats(np.random.default_rng(0), np.float64))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        PARITY[name][0](*args)


# --------------------------------------------------------------------------
# (b) array_api_strict through the public functions.
# --------------------------------------------------------------------------


def _public_sample(kind, rng, batch, dtype):
    if kind == "rot":
        a = rk.matrix_from_quat(rng.normal(size=(*batch, 4)))
    elif kind == "angle":
        a = rng.uniform(-4, 4, size=batch)
    elif kind == "deg":
        a = 45.0 * rng.integers(-9, 9, size=batch) + np.where(rng.random(size=batch) < 0.5, 0.0, 10.0)
    elif kind in ("cyl", "sph"):
        a = rng.uniform(-4, 4, size=(*batch, 3))
        a[..., 0] = np.abs(a[..., 0])  # r ≥ 0
    elif kind == "tf":
        a = _homogeneous(rk.matrix_from_quat(rng.normal(size=(*batch, 4))), rng.normal(size=(*batch, 3)))
    else:
        a = rng.normal(size=(*batch, *CORE[kind]))
    return np.asarray(a).astype(dtype)


@dataclass(frozen=True)
class Public:
    name: str
    func: Callable
    kinds: tuple
    out_core: int  # core rank of the result
    is_bool: bool = False

    def __str__(self):
        return self.name


def _deg(func):
    return functools.partial(func, degrees=True)


# Test data: the sequence each Euler gufunc is called with.
SEQS = {
    "matrix_from_euler": "ZYX", "matrix_from_euler_deg": "xzx", "quat_from_euler": "yzx", "quat_from_euler_deg": "ZYZ",
    "euler_from_matrix": "XYZ", "euler_from_matrix_deg": "zyz", "euler_from_quat": "zxy", "euler_from_quat_deg": "YXY",
    "euler_solutions": "ZYX", "euler_solutions_deg": "zxz",
}  # fmt: skip


def _bound(func, extra, kw):
    """``func`` with the arguments after its operands (a sequence) and keywords filled in."""
    if not extra and not kw:
        return func
    return lambda *args: func(*args, *extra, **kw)


def _field(func, k):
    return lambda *args: func(*args)[k]


def _publics(row):
    """The entries of one registry row: each gufunc variant, and of a
    function of several outputs each real output (not the int8 statuses)."""
    base = getattr(rk, row.name)
    for uf, _, degrees in row.variants():
        kinds = tuple({"angle": "deg" if degrees else "angle", "axis": "vec", "scalar": "angle"}.get(o.kind, o.kind) for o in row.operands)
        extra = (SEQS[uf.__name__],) if "seq" in row.filled else ()
        kw = {"degrees": True} if degrees else {}
        func = _bound(base, extra, kw)
        name = row.name + ("_deg" if degrees else "")
        if row.predicate:
            yield Public(name, func, kinds, 0, is_bool=True)
            continue
        if row.fields:  # a named tuple of the entries of the output's last axis
            for k, field in enumerate(row.fields):
                yield Public(f"{name}.{field}", _field(func, k), kinds, len(row.outputs[0]) - 1)
            continue
        outs = row.outputs[:1] if "return_status" in row.options else row.outputs
        if len(outs) == 1:
            yield Public(name, func, kinds, len(outs[0]))
            continue
        loop = next(t for t in uf.types if t.startswith("d")).partition("->")[2]
        for k, core in enumerate(outs):
            if loop[k] == "d":  # (the int8 statuses are compared in test_parity_*)
                yield Public(f"{name}[{k}]", _field(func, k), kinds, len(core))


PUBLIC_GUFUNC = [p for row in _registry.ROWS.values() for p in _publics(row)]
PUBLIC_OTHER = [  # public functions without a kernel of their own (transform_interp: test_poses.py)
    Public("project_to_rotation", rk.project_to_rotation, ("mat",), 2),
    Public("sym_skew.skew", lambda A: rk.sym_skew(A).skew, ("mat",), 2),
    Public("matrix_from_axes", lambda R: rk.matrix_from_axes(R[..., 0], R[..., 1], R[..., 2]), ("rot",), 2),
    Public("direction_cosines", rk.direction_cosines, ("rot", "rot"), 2),
    Public("chain_apply", lambda R1, R2, v: rk.chain_apply([R1, R2], v), ("rot", "rot", "vec"), 1),
]
PUBLIC = PUBLIC_GUFUNC + PUBLIC_OTHER

def _strict_params():
    for c in PUBLIC:
        for dt in FLOATS:
            marks = ()
            yield pytest.param(c, dt, id=f"{c}-{dt.__name__}", marks=marks)


def _xs():
    return pytest.importorskip("array_api_strict")


def _to_strict(xs, a):
    return xs.asarray(a)


def _from_strict(a):
    return np.asarray(a)


@pytest.mark.parametrize(("case", "dtype"), list(_strict_params()))
def test_strict_type_dtype_values(case, dtype):
    xs = _xs()
    rng = np.random.default_rng(_seed(case, dtype))
    args = [_public_sample(k, rng, (7,), dtype) for k in case.kinds]
    if case.name == "project_to_rotation":
        args[0] = args[0] + 3 * np.eye(3, dtype=dtype)  # well away from rank-deficient
    expected = case.func(*args)
    out = case.func(*(_to_strict(xs, a) for a in args))
    assert type(out) is type(xs.asarray(0.0))
    assert out.__array_namespace__() is xs
    want = xs.bool if case.is_bool else {np.float32: xs.float32, np.float64: xs.float64}[dtype]
    assert out.dtype == want
    if case.is_bool:
        np.testing.assert_array_equal(_from_strict(out), expected)
    else:
        # Same shape; values within the parity budget (the SVD of
        # project_to_rotation is LAPACK in both, called the same way).
        assert_parity(_from_strict(out), expected, dtype, case.out_core)


@pytest.mark.parametrize("dtype", FLOATS)
def test_strict_broadcasting(dtype):
    xs = _xs()
    rng = np.random.default_rng(11)
    p = _public_sample("quat", rng, (5, 1), dtype)
    q = _public_sample("quat", rng, (1, 3), dtype)
    out = rk.quat_mul(xs.asarray(p), xs.asarray(q))
    assert out.shape == (5, 3, 4)
    assert_parity(_from_strict(out), rk.quat_mul(p, q), dtype, 1)
    R = _public_sample("rot", rng, (4, 1), dtype)
    v = _public_sample("vec", rng, (6,), dtype)
    out = rk.matrix_apply(xs.asarray(R), xs.asarray(v))
    assert out.shape == (4, 6, 3)
    assert_parity(_from_strict(out), rk.matrix_apply(R, v), dtype, 1)


def test_strict_python_scalar_keeps_float32():
    xs = _xs()
    axis = xs.asarray(np.array([0.0, 0.6, 0.8], np.float32))
    assert rk.quat_from_axis_angle(0.3, axis).dtype == xs.float32


def _invalid_public(case, rng):
    """float64 operands of batch (16,) with invalid elements at known places;
    returns (args, expected NaN mask)."""
    n = 16
    args = [_public_sample(k, rng, (n,), np.float64) for k in case.kinds]
    bad = np.zeros(n, bool)
    for i, kind in enumerate(case.kinds):
        for j, value in enumerate(INVALID[kind]):
            args[i][1 + 6 * i + j] = value
            bad[1 + 6 * i + j] = True
    if case.name == "quat_from_matrix":
        args[0][13] = np.diag([1.0, 1.0, -1.0])  # a reflection
        args[0][14] = 2 * np.eye(3)  # not orthonormal
        bad[13:15] = True
    if case.name == "quat_from_axis_angle":
        args[1][15] = 0.0  # zero axis, non-zero angle
        bad[15] = True
    assert not bad.all()
    return args, bad


@pytest.mark.parametrize("case", [c for c in PUBLIC_GUFUNC if not c.is_bool], ids=str)
def test_strict_invalid_elements_are_nan(case):
    xs = _xs()
    args, bad = _invalid_public(case, np.random.default_rng(_seed(case)))
    out = _from_strict(case.func(*(xs.asarray(a) for a in args)))  # no warning (the next test)
    np.testing.assert_array_equal(_elements_nan(out, case.out_core), bad)
    # The valid elements are the NumPy results.
    ok = ~bad
    expected = case.func(*(a[ok] for a in args))
    assert_parity(out[ok], expected, np.float64, case.out_core)


@pytest.mark.parametrize(
    "case",
    [pytest.param(c, id=str(c)) for c in PUBLIC_GUFUNC],
)
def test_strict_invalid_input_no_warnings(case):
    xs = _xs()
    args, _ = _invalid_public(case, np.random.default_rng(_seed(case)))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        case.func(*(xs.asarray(a) for a in args))


def test_strict_is_rotation_false_for_invalid():
    xs = _xs()
    out = rk.is_rotation(xs.asarray(np.stack([np.eye(3), np.full((3, 3), np.nan), -np.eye(3), 2 * np.eye(3)])))
    assert out.dtype == xs.bool
    np.testing.assert_array_equal(_from_strict(out), [True, False, False, False])


@pytest.mark.parametrize("maker", [lambda a: a.astype(np.int32), lambda a: a.astype(bool)], ids=["int", "bool"])
def test_strict_integer_input_becomes_float64(maker):
    xs = _xs()
    q = maker(np.array([[1, 0, 0, 0], [1, 1, 0, 1]]))
    out = rk.matrix_from_quat(xs.asarray(q))
    assert out.dtype == xs.float64
    assert_parity(_from_strict(out), rk.matrix_from_quat(q.astype(np.float64)), np.float64, 2)


def test_strict_complex_is_type_error():
    xs = _xs()
    with pytest.raises(TypeError):
        rk.quat_normalize(xs.asarray(np.ones(4, np.complex128)))


# --------------------------------------------------------------------------
# (c) Dask.
# --------------------------------------------------------------------------


def _da():
    return pytest.importorskip("dask.array")


def counted_dask(x, chunks):
    """A Dask array of ``x`` whose blocks count how often they are computed."""
    da = _da()
    calls = []

    def block(b):
        calls.append(b.shape)
        return b

    d = da.from_array(x, chunks=chunks).map_blocks(block, dtype=x.dtype, meta=np.empty((0,) * x.ndim, x.dtype))
    return d, calls


def _assert_lazy_then_equal(out, expected, calls, nblocks):
    da = _da()
    assert isinstance(out, da.Array)
    assert calls == [], "a block was computed before .compute()"
    assert out.shape == expected.shape and out.dtype == expected.dtype
    got = out.compute()
    assert len(calls) == nblocks
    # Same kernels on the same elements, chunk by chunk: bit for bit.
    assert got.dtype == expected.dtype and got.tobytes() == expected.tobytes()


def _rng_rot(rng, batch, dtype=np.float64):
    return rk.matrix_from_quat(rng.normal(size=(*batch, 4))).astype(dtype)


DASK_UNARY = {
    "rotx": (rk.rotx, lambda r: r.uniform(-4, 4, 10), (3,)),
    "rotz_deg": (functools.partial(rk.rotz, degrees=True), lambda r: 45.0 * r.integers(-8, 8, 10), (4,)),
    "matrix_inv": (rk.matrix_inv, lambda r: _rng_rot(r, (10,)), (3, 3, 3)),
    "quat_from_matrix": (rk.quat_from_matrix, lambda r: _rng_rot(r, (10,)), (4, 3, 3)),
    "is_rotation": (rk.is_rotation, lambda r: _rng_rot(r, (10,)) * r.choice([1.0, 1.01], (10, 1, 1)), (3, 3, 3)),
    "matrix_from_quat": (rk.matrix_from_quat, lambda r: r.normal(size=(4, 5, 4)), (2, 3, 4)),
    "quat_canonical": (rk.quat_canonical, lambda r: r.normal(size=(10, 4)), (3, 4)),
    "vee": (rk.vee, lambda r: r.normal(size=(10, 3, 3)), (5, 3, 3)),
    "cylindrical_from_cartesian": (rk.cylindrical_from_cartesian, lambda r: r.normal(size=(10, 3)), (4, 3)),
    "transform_log": (rk.transform_log, lambda r: transforms(r, np.float64, n=10), (4, 4, 4)),
    # The int8 status output of a two-output gufunc, lazily too.
    "spherical_from_cartesian.status": (
        lambda p: rk.spherical_from_cartesian(p, return_status=True).status,
        lambda r: np.where(r.random((10, 1)) < 0.5, 0.0, r.normal(size=(10, 3))),
        (4, 3),
    ),
}


@pytest.mark.parametrize("name", sorted(DASK_UNARY))
def test_dask_unary_lazy(name):
    func, make, chunks = DASK_UNARY[name]
    x = make(np.random.default_rng(_seed(name)))
    d, calls = counted_dask(x, chunks)
    _assert_lazy_then_equal(func(d), func(x), calls, d.npartitions)


def _normal(*shape):
    return lambda r: r.normal(size=shape)


DASK_BINARY = {
    # name: (func, dask operand, its chunks, NumPy operand, dask operand first?)
    "matrix_apply_vec": (rk.matrix_apply, lambda r: _rng_rot(r, (10,)), (3, 3, 3), _normal(3), True),
    "matrix_mul_single": (rk.matrix_mul, lambda r: _rng_rot(r, (10,)), (4, 3, 3), lambda r: _rng_rot(r, ()), False),
    "quat_mul_outer": (rk.quat_mul, _normal(5, 1, 4), (2, 1, 4), _normal(1, 3, 4), True),
    "quat_mul_outer_rev": (rk.quat_mul, _normal(5, 1, 4), (2, 1, 4), _normal(1, 3, 4), False),
    "quat_apply": (rk.quat_apply, _normal(10, 4), (3, 4), _normal(1, 3), True),
    "transform_mul": (rk.transform_mul, lambda r: transforms(r, np.float64, n=10), (4, 4, 4), lambda r: transforms(r, np.float64, n=1)[0], False),
    "transform_apply": (rk.transform_apply, lambda r: transforms(r, np.float64, n=10), (4, 4, 4), _normal(3), True),
    "axis_angle_angle": (rk.quat_from_axis_angle, lambda r: r.uniform(-4, 4, 10), (3,), _normal(3), True),
    "axis_angle_axis": (rk.quat_from_axis_angle, _normal(10, 3), (4, 3), lambda r: np.float64(0.7), False),
}


@pytest.mark.parametrize("name", sorted(DASK_BINARY))
def test_dask_binary_with_numpy_operand_lazy(name):
    func, make_d, chunks, make_n, dask_first = DASK_BINARY[name]
    rng = np.random.default_rng(_seed(name))
    x, y = make_d(rng), make_n(rng)
    d, calls = counted_dask(x, chunks)
    out = func(d, y) if dask_first else func(y, d)
    expected = func(x, y) if dask_first else func(y, x)
    _assert_lazy_then_equal(out, expected, calls, d.npartitions)


def test_dask_two_dask_operands_same_chunks():
    rng = np.random.default_rng(21)
    p, q = rng.normal(size=(12, 4)), rng.normal(size=(12, 4))
    dp, calls_p = counted_dask(p, (5, 4))
    dq, calls_q = counted_dask(q, (5, 4))
    out = rk.quat_mul(dp, dq)
    _assert_lazy_then_equal(out, rk.quat_mul(p, q), calls_p, 3)
    assert len(calls_q) == 3




def test_dask_with_full_size_numpy_operand():
    rng = np.random.default_rng(22)
    q, v = rng.normal(size=(10, 4)), rng.normal(size=(10, 3))
    d, calls = counted_dask(q, (3, 4))
    _assert_lazy_then_equal(rk.quat_apply(d, v), rk.quat_apply(q, v), calls, d.npartitions)


def test_dask_operands_with_different_chunks():
    da = _da()
    rng = np.random.default_rng(23)
    p, q = rng.normal(size=(12, 4)), rng.normal(size=(12, 4))
    out = rk.quat_mul(da.from_array(p, chunks=(5, 4)), da.from_array(q, chunks=(4, 4)))
    assert out.compute().tobytes() == rk.quat_mul(p, q).tobytes()


def test_dask_dtypes():
    da = _da()
    rng = np.random.default_rng(24)
    q = rng.normal(size=(9, 4))
    out = rk.quat_normalize(da.from_array(q.astype(np.float32), chunks=(4, 4)))
    assert out.dtype == np.float32 and out.compute().dtype == np.float32
    qi = rng.integers(1, 4, size=(9, 4))
    out = rk.quat_normalize(da.from_array(qi, chunks=(4, 4)))
    assert out.dtype == np.float64
    assert out.compute().tobytes() == rk.quat_normalize(qi).tobytes()
    # float32 Dask with a float64 NumPy operand: float64, lazily and computed.
    out = rk.quat_mul(da.from_array(q.astype(np.float32), chunks=(4, 4)), q[0])
    assert out.dtype == np.float64 and out.compute().dtype == np.float64


def test_dask_float32_quat_from_matrix_stays_float32():
    da = _da()
    R = _rng_rot(np.random.default_rng(25), (10,), np.float32)
    out = rk.quat_from_matrix(da.from_array(R, chunks=(4, 3, 3)))
    got = out.compute()
    assert got.dtype == out.dtype == np.float32
    assert got.tobytes() == rk.quat_from_matrix(R).tobytes()


def test_dask_invalid_elements_are_nan():
    """Dask evaluates under NumPy's own error state: invalid elements come back NaN."""
    da = _da()
    q = np.tile([1.0, 0.0, 0.0, 0.0], (9, 1))
    q[[2, 7]] = [[0.0, 0.0, 0.0, 0.0], [np.nan, 0.0, 0.0, 0.0]]
    out = rk.matrix_from_quat(da.from_array(q, chunks=(4, 4)))
    with np.errstate(invalid="ignore"):
        got = out.compute()
    np.testing.assert_array_equal(_elements_nan(got, 2), np.isin(np.arange(9), [2, 7]))


# --------------------------------------------------------------------------
# Issue 10: the invalid-element policy of the functions without a kernel,
# broadcasting, and scaling near the largest float, on array_api_strict.
# --------------------------------------------------------------------------

_NOT_ROTATIONS = [
    2 * np.eye(3),  # not orthonormal
    np.diag([1.0, 1.0, -1.0]),  # a reflection
    np.full((3, 3), np.nan),
    np.where(np.eye(3) > 0, np.inf, 0.0),
]


def _with_non_rotations(rng, n=10):
    R = rk.matrix_from_quat(rng.normal(size=(n, 4)))
    bad = np.zeros(n, bool)
    for j, M in enumerate(_NOT_ROTATIONS):
        R[1 + 2 * j] = M
        bad[1 + 2 * j] = True
    return R, bad


STRICT_NO_KERNEL = {
    "matrix_from_axes": lambda R, I: rk.matrix_from_axes(R[..., 0], R[..., 1], R[..., 2]),
    "direction_cosines(axes_A)": lambda R, I: rk.direction_cosines(R, I),
    "direction_cosines(axes_B)": lambda R, I: rk.direction_cosines(I, R),
}


@pytest.mark.parametrize("name", sorted(STRICT_NO_KERNEL))
def test_strict_non_rotations_are_nan(name):
    """matrix_from_axes and direction_cosines returned non-rotations
    unchanged on other libraries (issue 10): each is NaN, with no warning,
    and the rotations are NumPy's results."""
    xs = _xs()
    R, bad = _with_non_rotations(np.random.default_rng(_seed(name)))
    I = np.broadcast_to(np.eye(3), R.shape)
    f = STRICT_NO_KERNEL[name]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        out = _from_strict(f(xs.asarray(R), xs.asarray(np.array(I))))
    np.testing.assert_array_equal(_elements_nan(out, 2), bad)
    assert_parity(out[~bad], f(R[~bad], I[~bad]), np.float64, 2)
    with pytest.raises(ValueError, match=name.partition("(")[0]):
        f(R, I)  # NumPy: a named error


def test_strict_project_to_rotation_of_nan_is_nan():
    """LAPACK's SVD does not converge on NaN (LinAlgError before issue 10):
    a non-finite matrix is a NaN rotation and a NaN distance."""
    xs = _xs()
    M = np.stack([np.full((3, 3), np.nan), 2 * np.eye(3), np.where(np.eye(3) > 0, np.inf, 0.0)])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        R, d = rk.project_to_rotation(xs.asarray(M), return_distance=True)
    R, d = _from_strict(R), _from_strict(d)
    np.testing.assert_array_equal(_elements_nan(R, 2), [True, False, True])
    np.testing.assert_array_equal(np.isnan(d), [True, False, True])
    np.testing.assert_array_equal(R[1], np.eye(3))
    assert d[1] == np.sqrt(3.0)  # ‖2I − I‖_F = √3, correctly rounded here


def test_strict_sym_skew_of_non_finite_is_nan():
    xs = _xs()
    A = np.stack([np.full((3, 3), np.inf), np.arange(9.0).reshape(3, 3)])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        sym, skew = rk.sym_skew(xs.asarray(A))
    for part in (sym, skew):
        np.testing.assert_array_equal(_elements_nan(_from_strict(part), 2), [True, False])
    np.testing.assert_array_equal(_from_strict(sym)[1], rk.sym_skew(A[1]).sym)
    with pytest.raises(ValueError, match=r"sym_skew: A contains NaN or inf"):
        rk.sym_skew(A)


@pytest.mark.parametrize("backend", ["numpy", "array_api_strict"])
def test_sym_skew_of_entries_near_the_largest_float(backend):
    """(A + Aᵀ)/2 with entries of 1.7e308: formed from halves (exact)."""
    A = np.array([[1.7e308, 1.7e308, 0.0], [1e-320, -1.7e308, 3.0], [2e-323, 1.0, 1.7e308]])
    wrap = (lambda a: a) if backend == "numpy" else _xs().asarray
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        sym, skew = (_from_strict(x) for x in rk.sym_skew(wrap(A)))
    # Each entry is (a + b)/2 of two floats: exact here (the halves are
    # exact, or the sum is exact and then halved).
    np.testing.assert_array_equal(sym, [[1.7e308, 8.5e307, 1e-323], [8.5e307, -1.7e308, 2.0], [1e-323, 2.0, 1.7e308]])
    np.testing.assert_array_equal(skew, [[0.0, 8.5e307, -1e-323], [-8.5e307, 0.0, 1.0], [1e-323, -1.0, 0.0]])


@pytest.mark.parametrize("backend", ["numpy", "array_api_strict"])
def test_project_to_rotation_distance_of_huge_matrices(backend):
    wrap = (lambda a: a) if backend == "numpy" else _xs().asarray
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        R, d = rk.project_to_rotation(wrap(1e300 * np.eye(3)), return_distance=True)
    np.testing.assert_array_equal(_from_strict(R), np.eye(3))
    # ‖(1e300 − 1)I‖_F = √3·1e300: the scaled norm of nine entries is within
    # 2 eps (the sum of squares at unit scale, one sqrt).
    assert abs(float(_from_strict(d)) - np.sqrt(3.0) * 1e300) <= 2 * np.finfo(np.float64).eps * np.sqrt(3.0) * 1e300
    if backend == "numpy":
        with pytest.raises(ValueError, match=r"project_to_rotation: the distance ‖M − R‖_F overflows float64"):
            rk.project_to_rotation(1.7e308 * np.eye(3), return_distance=True)


@pytest.mark.parametrize("dtype", FLOATS)
def test_strict_quat_from_axis_angle_broadcasts_a_0d_angle(dtype):
    xs = _xs()
    axis = np.random.default_rng(61).normal(size=(2, 3)).astype(dtype)
    angle = np.asarray(0.7, dtype)
    out = rk.quat_from_axis_angle(xs.asarray(angle), xs.asarray(axis))
    assert out.shape == (2, 4)
    assert_parity(_from_strict(out), rk.quat_from_axis_angle(angle, axis), dtype, 1)


@pytest.mark.parametrize("dtype", FLOATS)
@pytest.mark.parametrize("name", ["quat_normalize", "quat_canonical", "matrix_from_quat"])
def test_xp_scaling_at_the_largest_float(name, dtype):
    """⌊log2 m⌋ rounded up to the exponent past the largest power of two at
    m = 1.797e308 (float32: 3.4e38), and the scaled quaternion became NaN
    on every non-NumPy backend (issue 10); NumPy's kernels gave the answer."""
    xs = _xs()
    big = float(np.finfo(dtype).max)
    q = np.array([[big, 0.0, 0.0, 0.0], [0.0, big, -big, 0.0], [big * 0.75, 0.0, 0.0, big]], dtype)
    func = getattr(rk, name)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        out = _from_strict(func(xs.asarray(q)))
    expected = func(q)
    assert np.isfinite(out).all()
    assert_parity(out, expected, dtype, out.ndim - 1)
    # Both the kernel and _xp split off the same power of two: also via _xp directly on NumPy.
    assert_parity(getattr(_xp.quaternions, name)(q), expected, dtype, out.ndim - 1)
