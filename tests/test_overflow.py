"""Extreme finite input (issue 10, item 5): every gufunc-backed function
gives the correctly scaled answer for finite input whose exact result is
finite, and says "the result overflows <dtype>" exactly when it is not.

The reference is exact scaling: each function below is homogeneous in some
of its inputs (quat_apply(q, 2^k v) = 2^k quat_apply(q, v), matrix_mul of
2^j A and 2^k B is 2^(j+k) A B, a transform's translations scale its
log's v, ...), or invariant (the normalising functions), and a power of two
is exact.  So the function at moderate scale, whose accuracy the oracle
tests hold to mpmath, scaled by 2^K afterwards (np.ldexp, exact until it
overflows or reaches the subnormals) is the exact answer at the extreme
scale, and its overflow is the exact result's overflow.  The kernels work
at unit scale by exact powers of two, so they agree with it to the last
bit where the result is normal; the budget allows a few roundings at the
result's scale and in the subnormal range.

A sweep over every public function in tests/test_errors.py's table then
checks that finite input at 0, ±0, subnormals and 1e-300...1.7e308 gives
a finite result or a ValueError with a named reason, never the old generic
"a kernel rejected an element" and never an internal error.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import rigidkit as rk
from test_errors import CASES, Case

# test_errors' table covers the matrix, quaternion, coordinate and pose
# families; the sweep adds the axis-angle, rotation-vector, Euler and slerp
# functions, so that it reaches every gufunc-backed public function.
SWEEP = CASES + [
    Case("matrix_from_axis_angle", rk.matrix_from_axis_angle, ("angle", "vec")),
    Case("axis_angle_apply", rk.axis_angle_apply, ("angle", "vec", "vec")),
    Case("axis_angle_from_matrix", rk.axis_angle_from_matrix, ("rot",)),
    Case("axis_angle_solutions", rk.axis_angle_solutions, ("rot",)),
    Case("axis_angle_from_quat", rk.axis_angle_from_quat, ("quat",)),
    Case("matrix_from_rotvec", rk.matrix_from_rotvec, ("vec",)),
    Case("rotvec_from_matrix", rk.rotvec_from_matrix, ("rot",)),
    Case("quat_from_rotvec", rk.quat_from_rotvec, ("vec",)),
    Case("rotvec_from_quat", rk.rotvec_from_quat, ("quat",)),
    Case("matrix_from_euler", lambda a: rk.matrix_from_euler(a, "ZYX"), ("vec",)),
    Case("matrix_from_euler_deg", lambda a: rk.matrix_from_euler(a, "zxz", degrees=True), ("vec",)),
    Case("quat_from_euler", lambda a: rk.quat_from_euler(a, "XYZ"), ("vec",)),
    Case("quat_from_euler_deg", lambda a: rk.quat_from_euler(a, "ZYZ", degrees=True), ("vec",)),
    Case("euler_from_matrix", lambda R: rk.euler_from_matrix(R, "ZYX"), ("rot",)),
    Case("euler_from_matrix_deg", lambda R: rk.euler_from_matrix(R, "zyz", degrees=True), ("rot",)),
    Case("euler_from_quat", lambda q: rk.euler_from_quat(q, "XYZ"), ("quat",)),
    Case("euler_from_quat_deg", lambda q: rk.euler_from_quat(q, "YXY", degrees=True), ("quat",)),
    Case("euler_solutions", lambda R: rk.euler_solutions(R, "ZYX"), ("rot",)),
    Case("slerp", lambda p, q: rk.slerp(p, q, 0.3), ("quat", "quat")),
]

# Budget: exact scaling agrees to the last bit for normal results; 2 eps of
# the result's largest component covers a rounding at its scale where
# components of very different size cancel, and 8 of the smallest subnormal
# the roundings into the subnormal range (the kernel's final rescaling and
# the reference's ldexp, each at most one unit there).
REL_EPS = 2
ABS_TINY = 8

SCALES = {
    np.float64: [-1074, -1070, -1040, -1000, -600, -300, 0, 300, 600, 1000, 1020, 1023],
    np.float32: [-149, -140, -126, -100, -60, 0, 60, 100, 120, 127],
}


def _tf(rng, n):
    T = np.zeros((n, 4, 4))
    T[:, :3, :3] = rk.matrix_from_quat(rng.normal(size=(n, 4)))
    T[:, :3, 3] = _vals(rng, n, 3)
    T[:, 3, 3] = 1
    return T


def _vals(rng, *shape):
    """Moderate values with |x| in [1/8, 1.8] (2^1023 x stays finite for
    most), multiples of 1/16 so that they keep every bit down to 2^-1070 (or
    float32's 2^-145) in the subnormals."""
    return np.round(rng.uniform(0.125, 1.8, size=shape) * 16) / 16 * rng.choice([-1.0, 1.0], size=shape)


def _rot(rng, n):
    return rk.matrix_from_quat(rng.normal(size=(n, 4)))


_INEXACT = []  # set by _ld when a scaling rounded (a subnormal lost bits)


def _ld(a, k):
    a = np.asarray(a, dtype=np.float64)
    with np.errstate(over="ignore"):
        out = np.ldexp(a, k)
    back = np.ldexp(out, -k)
    if not np.array_equal(back[np.isfinite(out)], a[np.isfinite(out)]):
        _INEXACT.append(k)
    return out


def _set_translation(T, p):
    T = T.copy()
    T[..., :3, 3] = p
    return T


def _top(T, j, k):
    """T with its rotation block times 2^j and its translation times 2^k."""
    T = np.asarray(T, dtype=np.float64).copy()
    T[..., :3, :3] = _ld(T[..., :3, :3], j)
    T[..., :3, 3] = _ld(T[..., :3, 3], k)
    return T


# name: (function, base operands(rng, n), scaled operands(ops, j, k), reference(out, j, k))
# The reference maps the function's output at the base operands to its exact
# output at the scaled ones (before rounding to the dtype).
FAMILIES = {
    "quat_apply": (
        rk.quat_apply,
        lambda rng, n: (rng.normal(size=(n, 4)), _vals(rng, n, 3)),
        lambda o, j, k: (_ld(o[0], j), _ld(o[1], k)),
        lambda out, j, k: _ld(out, k),
    ),
    "axis_angle_apply": (
        rk.axis_angle_apply,
        lambda rng, n: (rng.uniform(-4, 4, n), _vals(rng, n, 3), _vals(rng, n, 3)),
        lambda o, j, k: (o[0], _ld(o[1], j), _ld(o[2], k)),
        lambda out, j, k: _ld(out, k),
    ),
    "matrix_apply": (
        rk.matrix_apply,
        lambda rng, n: (_vals(rng, n, 3, 3), _vals(rng, n, 3)),
        lambda o, j, k: (_ld(o[0], j), _ld(o[1], k)),
        lambda out, j, k: _ld(out, j + k),
    ),
    "matrix_mul": (
        rk.matrix_mul,
        lambda rng, n: (_vals(rng, n, 3, 3), _vals(rng, n, 3, 3)),
        lambda o, j, k: (_ld(o[0], j), _ld(o[1], k)),
        lambda out, j, k: _ld(out, j + k),
    ),
    "vee": (
        rk.vee,
        lambda rng, n: (_vals(rng, n, 3, 3),),
        lambda o, j, k: (_ld(o[0], k),),
        lambda out, j, k: _ld(out, k),
    ),
    "skew": (
        rk.skew,
        lambda rng, n: (_vals(rng, n, 3),),
        lambda o, j, k: (_ld(o[0], k),),
        lambda out, j, k: _ld(out, k),
    ),
    "quat_conj": (
        rk.quat_conj,
        lambda rng, n: (_vals(rng, n, 4),),
        lambda o, j, k: (_ld(o[0], k),),
        lambda out, j, k: _ld(out, k),
    ),
    "quat_inv": (
        rk.quat_inv,
        lambda rng, n: (_vals(rng, n, 4),),
        lambda o, j, k: (_ld(o[0], k),),
        lambda out, j, k: _ld(out, -k),
    ),
    # R p + t with R times 2^j, p times 2^k and t times 2^(j+k): all times 2^(j+k)
    "transform_apply": (
        rk.transform_apply,
        lambda rng, n: (_tf(rng, n) * np.r_[[_vals(rng, 1, 4)[0]] * 3 + [[0, 0, 0, 1]]], _vals(rng, n, 3)),
        lambda o, j, k: (_top(o[0], j, j + k), _ld(o[1], k)),
        lambda out, j, k: _ld(out, j + k),
    ),
    # R_A times 2^j, p_A times 2^(j+k), p_B times 2^k: R_AC times 2^j, p_AC times 2^(j+k)
    "transform_mul": (
        rk.transform_mul,
        lambda rng, n: (_tf(rng, n), _tf(rng, n)),
        lambda o, j, k: (_top(o[0], j, j + k), _top(o[1], 0, k)),
        lambda out, j, k: _top(out, j, j + k),
    ),
    # p times 2^k: −Rᵀp times 2^k (R must stay a rotation: transform_inv
    # inverts transforms only, as matrix_inv inverts rotations only)
    "transform_inv": (
        rk.transform_inv,
        lambda rng, n: (_tf(rng, n),),
        lambda o, j, k: (_top(o[0], 0, k),),
        lambda out, j, k: _top(out, 0, k),
    ),
    # v times 2^k: p = V(ω) v times 2^k, R unchanged
    "transform_exp": (
        rk.transform_exp,
        lambda rng, n: (np.concatenate([rng.uniform(-2, 2, (n, 3)), _vals(rng, n, 3)], axis=-1),),
        lambda o, j, k: (np.concatenate([o[0][..., :3], _ld(o[0][..., 3:], k)], axis=-1),),
        lambda out, j, k: _top(out, 0, k),
    ),
    # p times 2^k: v = V⁻¹ p times 2^k, ω unchanged
    "transform_log": (
        rk.transform_log,
        lambda rng, n: (_tf(rng, n),),
        lambda o, j, k: (_top(o[0], 0, k),),
        lambda out, j, k: np.concatenate([out[..., :3], _ld(out[..., 3:], k)], axis=-1),
    ),
    # both translations times 2^k: the path's translation times 2^k
    "transform_interp": (
        lambda T0, T1: rk.transform_interp(T0, T1, 0.3),
        lambda rng, n: (_tf(rng, n), _tf(rng, n)),
        lambda o, j, k: (_top(o[0], 0, k), _top(o[1], 0, k)),
        lambda out, j, k: _top(out, 0, k),
    ),
    # invariant under the scale of their quaternion and axis operands
    "quat_mul": (
        rk.quat_mul,
        lambda rng, n: (_vals(rng, n, 4), _vals(rng, n, 4)),
        lambda o, j, k: (_ld(o[0], j), _ld(o[1], k)),
        lambda out, j, k: out,
    ),
    "slerp": (
        lambda p, q: rk.slerp(p, q, 0.3),
        lambda rng, n: (_vals(rng, n, 4), _vals(rng, n, 4)),
        lambda o, j, k: (_ld(o[0], j), _ld(o[1], k)),
        lambda out, j, k: out,
    ),
    "matrix_from_quat": (
        rk.matrix_from_quat,
        lambda rng, n: (_vals(rng, n, 4),),
        lambda o, j, k: (_ld(o[0], k),),
        lambda out, j, k: out,
    ),
    "quat_normalize": (
        rk.quat_normalize,
        lambda rng, n: (_vals(rng, n, 4),),
        lambda o, j, k: (_ld(o[0], k),),
        lambda out, j, k: out,
    ),
    "rotvec_from_quat": (
        rk.rotvec_from_quat,
        lambda rng, n: (_vals(rng, n, 4),),
        lambda o, j, k: (_ld(o[0], k),),
        lambda out, j, k: out,
    ),
    "euler_from_quat": (
        lambda q: rk.euler_from_quat(q, "ZYX"),
        lambda rng, n: (_vals(rng, n, 4),),
        lambda o, j, k: (_ld(o[0], k),),
        lambda out, j, k: out,
    ),
    "matrix_from_axis_angle": (
        rk.matrix_from_axis_angle,
        lambda rng, n: (rng.uniform(-4, 4, n), _vals(rng, n, 3)),
        lambda o, j, k: (o[0], _ld(o[1], k)),
        lambda out, j, k: out,
    ),
    "quat_from_axis_angle": (
        rk.quat_from_axis_angle,
        lambda rng, n: (rng.uniform(-4, 4, n), _vals(rng, n, 3)),
        lambda o, j, k: (o[0], _ld(o[1], k)),
        lambda out, j, k: out,
    ),
    # r and h scale with p, the angles do not
    "cylindrical_from_cartesian": (
        rk.cylindrical_from_cartesian,
        lambda rng, n: (_vals(rng, n, 3),),
        lambda o, j, k: (_ld(o[0], k),),
        lambda out, j, k: np.stack([_ld(out[..., 0], k), out[..., 1], _ld(out[..., 2], k)], axis=-1),
    ),
    "spherical_from_cartesian": (
        rk.spherical_from_cartesian,
        lambda rng, n: (_vals(rng, n, 3),),
        lambda o, j, k: (_ld(o[0], k),),
        lambda out, j, k: np.stack([_ld(out[..., 0], k), out[..., 1], out[..., 2]], axis=-1),
    ),
    "cartesian_from_cylindrical": (
        rk.cartesian_from_cylindrical,
        lambda rng, n: (np.abs(_vals(rng, n, 3)) * [1, 2, 1],),
        lambda o, j, k: (np.stack([_ld(o[0][..., 0], k), o[0][..., 1], _ld(o[0][..., 2], k)], axis=-1),),
        lambda out, j, k: _ld(out, k),
    ),
    "cartesian_from_spherical": (
        rk.cartesian_from_spherical,
        lambda rng, n: (np.abs(_vals(rng, n, 3)) * [1, 2, 2],),
        lambda o, j, k: (np.stack([_ld(o[0][..., 0], k), o[0][..., 1], o[0][..., 2]], axis=-1),),
        lambda out, j, k: _ld(out, k),
    ),
}


def _call_each(f, ops, dtype):
    """f on each element: (output or None, message or None) per element."""
    n = len(ops[0])
    results = []
    for i in range(n):
        args = [np.asarray(o[i], dtype=dtype) for o in ops]
        try:
            results.append((f(*args), None))
        except ValueError as e:
            results.append((None, str(e)))
    return results


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
@pytest.mark.parametrize("name", list(FAMILIES))
def test_extreme_scales_match_exact_scaling(name, dtype):
    f, base, scaled, reference = FAMILIES[name]
    rng = np.random.default_rng(sum(map(ord, name)))
    n = 3
    ops = [np.asarray(o, dtype=dtype) for o in base(rng, n)]
    base_out = np.asarray(f(*ops), dtype=np.float64)
    info = np.finfo(dtype)
    tiny = float(info.smallest_subnormal)
    top, eps = float(info.max), float(info.eps)  # Python floats: top·(1 + 4 eps) is inf, not a warning
    checked = overflowed = subnormal = 0
    for j in SCALES[dtype]:
        for k in SCALES[dtype]:
            _INEXACT.clear()
            sops = [np.asarray(o, dtype=np.float64) for o in scaled(ops, j, k)]
            exact = not _INEXACT
            ref = np.asarray(reference(base_out, j, k), dtype=np.float64)
            if not all(np.isfinite(o).all() and np.abs(o).max() <= info.max for o in sops):
                continue  # not a finite input of this dtype
            if not exact or any(not np.array_equal(o.astype(dtype).astype(np.float64), o) for o in sops):
                continue  # a subnormal input lost bits: it is not the base input scaled
            subnormal += any(np.any((o != 0) & (np.abs(o) < float(info.tiny))) for o in sops)
            for i, (out, msg) in enumerate(_call_each(f, [o.astype(dtype) for o in sops], dtype)):
                r = ref[i]
                big = np.abs(r).max()
                if msg is not None:
                    assert "overflows" in msg, (j, k, i, msg)  # "the result overflows float64", or a named part of it
                    assert big > top * (1 - 4 * eps), (j, k, i, big, msg)
                    overflowed += 1
                    continue
                out = np.asarray(out, dtype=np.float64)
                assert np.isfinite(out).all()
                assert big <= top * (1 + 4 * eps), (j, k, i, big)  # a result that overflows must raise
                err = np.abs(out - r).max()
                assert err <= REL_EPS * eps * big + ABS_TINY * tiny, (j, k, i, err, big)
                checked += 1
    assert checked > 0 and subnormal > 0
    if name in OVERFLOWING:
        assert overflowed > 0  # the overflow branch was reached and its claim checked


# Families whose results exceed their inputs' scale here (products of two
# scaled operands, a norm, an inverse), so that the sweep reaches results
# beyond the largest number; the rotations (quat_apply, transform_log, ...)
# overflow only for rare directions: test_rotated_image_that_overflows.
# (transform_inv, with its rotation block kept a rotation, overflows only
# for rare directions too: test_transform_inv_result_that_overflows.)
OVERFLOWING = {"matrix_apply", "matrix_mul", "quat_inv", "transform_apply", "transform_mul",
               "cylindrical_from_cartesian"}


def test_transform_inv_result_that_overflows():
    """−Rᵀp for a quarter turn about z and p = (a, a, 0) is (−√2 a, 0, 0):
    finite and exact to rounding at a = 1e307, beyond float64 at 1.7e308."""
    R = rk.rotz(np.pi / 4)
    out = rk.transform_inv(rk.transform_from(R, [1e307, 1e307, 0.0]))
    ref = -(R.T @ np.array([1e307 / 2**64, 1e307 / 2**64, 0.0])) * 2.0**64  # exact scaling, in range
    assert np.abs(out[:3, 3] - ref).max() <= REL_EPS * np.finfo(float).eps * np.abs(ref).max()
    np.testing.assert_array_equal(out[:3, :3], R.T)
    with pytest.raises(ValueError, match="^transform_inv: the result overflows float64$"):
        rk.transform_inv(rk.transform_from(R, [1.7e308, 1.7e308, 0.0]))


_H = np.sqrt(0.5)


@pytest.mark.parametrize(
    "name, call",
    [
        # a quarter turn about z takes (a, a, 0) to (0, √2 a, 0): beyond the largest double for a = 1.7e308
        ("quat_apply", lambda a: rk.quat_apply([np.cos(np.pi / 8), 0, 0, np.sin(np.pi / 8)], [a, a, 0.0])),
        ("axis_angle_apply", lambda a: rk.axis_angle_apply(np.pi / 4, [0, 0, 1.0], [a, a, 0.0])),
        ("transform_log", lambda a: rk.transform_log(rk.transform_from(rk.rotz(3.0), [a, a, a]))),
        # p = V v = (0, 1.27 a, 0) for a quarter turn about z and v = (a, a, 0)
        ("transform_exp", lambda a: rk.transform_exp([0, 0, np.pi / 2, a, a, 0.0])),
        ("transform_interp", lambda a: rk.transform_interp(np.eye(4), rk.transform_from(np.eye(3), [a, 0, 0]), 2.0)),
    ],
)
def test_rotated_image_that_overflows(name, call):
    # at a = 1e307 the image is finite, at a = 1.7e308 it is beyond the
    # largest double (by √2, 1.27, or 2 for the path at t = 2)
    out = call(1e307)
    assert np.isfinite(out).all()
    ref = np.asarray(call(1e307 / 2**64), dtype=np.float64) * 2.0**64  # exact scaling, in range
    assert np.abs(out - ref).max() <= REL_EPS * np.finfo(float).eps * np.abs(ref).max()
    with pytest.raises(ValueError, match=f"^{name}: the result overflows float64$"):
        call(1.7e308)


def _magnitudes(dtype):
    info = np.finfo(dtype)
    extreme = [1e-300, 1e-150, 1e150, 1e300, 1e308] if dtype == np.float64 else [1e-30, 1e30, 1e38]
    tiny = [float(info.smallest_subnormal), float(info.tiny) / 8, float(info.tiny)]  # subnormals, smallest normal
    return [0.0, -0.0, *tiny, *extreme, float(info.max)]


def _scaled_operand(a, kind, m):
    a = np.array(a)
    if kind == "tf":  # a transform's translation (scaling the whole of it is the "rot" case)
        a[..., :3, 3] *= m
        return a
    return a * m


def _outputs(out):
    if isinstance(out, tuple):
        return [np.asarray(o) for o in out]
    return [np.asarray(out)]


# A measure whose documented value beyond the dtype's range is ±inf (it is
# never refused for finite input), where every other function refuses an
# overflowing result by name.
INF_IS_THE_ANSWER = {"orthonormality"}


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
@pytest.mark.parametrize("case", SWEEP, ids=str)
def test_no_generic_error_on_finite_input(case, dtype):
    rng = np.random.default_rng(sum(map(ord, case.name)))
    raised = 0
    for i, kind in enumerate(case.kinds):
        for m in _magnitudes(dtype):
            for whole in (False, True) if kind == "tf" else (False,):
                ops = case.sample(rng, (4,), dtype)
                a = ops[i] / np.abs(ops[i]).max()  # largest entry ±1, so that m is the largest magnitude
                ops[i] = ((a * dtype(m)) if whole else _scaled_operand(a, kind, dtype(m))).astype(dtype)
                assert all(np.isfinite(o).all() for o in ops)
                try:
                    out = case.func(*ops)
                except ValueError as e:
                    msg = str(e)
                    assert "a kernel rejected an element" not in msg
                    assert "invalid input" not in msg
                    assert msg.split(":")[0] in case.name or case.name.startswith(msg.split(":")[0]), msg
                    raised += 1
                    continue
                for o in _outputs(out):
                    if o.dtype.kind == "f":
                        if case.name in INF_IS_THE_ANSWER and m > math.cbrt(float(np.finfo(dtype).max) / 6):
                            continue  # |det| ≤ (√3 m)³ < 6m³ and error ≤ 3m²: below this both are finite
                        assert np.isfinite(o).all(), (case.name, i, m)


_A = np.array([[2e200, 2e200, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])


@pytest.mark.parametrize(
    "name, big, other",
    [
        # big: an element whose plain result overflows (inf − inf) though its
        # exact result is finite, so that its lane block takes the rescaled
        # path; other: one outside 2^±500 whose plain result is finite, which
        # the rescaled path would round differently (the quat_apply pair was
        # found by benchmarks/fuzz_long.py, seed 3: a tiny component
        # underflows at the rescaled scale)
        ("quat_apply", ([1.0, 1.0, 1.0, 1.0], [1e308, -1e308, 1e308]),
         ([-6.25558478e-059, -0.0, 1.13931405e294, -1.26305449e281], [1.57038149e-253, -4.07063509e203, -5.15396001e-254])),
        ("matrix_apply", (_A, [1e108, -1e108, 0.0]), (np.eye(3), [1e-300, 1e300, 0.0])),
        ("matrix_mul", (_A, [[1e108, 0.0, 0.0], [-1e108, 1.0, 0.0], [0.0, 0.0, 1.0]]),
         (np.diag([1e-300, 1e300, 1.0]), np.diag([1e-20, 1.0, 1e-300]))),
        # R p = (0, 2.4e308, 0) overflows before the translation −1e308 brings it back
        ("transform_apply", (rk.transform_from(rk.rotz(np.pi / 4), [0.0, -1e308, 0.0]), [1.7e308, 1.7e308, 0.0]),
         (rk.transform_from(np.eye(3), [1e-253, 0.0, 0.0]), [1.57e-253, -4.07e203, 0.0])),
    ],
)
def test_lane_keeps_its_bits_next_to_a_rescaled_lane(name, big, other):
    """Four elements run as one lane block: an element's result must be the
    one it has alone, whether or not a neighbour sends the block down the
    rescaled path (only the lanes whose plain result overflowed take it)."""
    f = getattr(rk, name)
    bigs = [np.asarray(b, dtype=np.float64) for b in big]
    others = [np.asarray(o, dtype=np.float64) for o in other]
    assert np.isfinite(f(*bigs)).all()
    alone = np.asarray(f(*others))
    out = f(*[np.stack([b, o, o, o]) for b, o in zip(bigs, others)])
    for k in (1, 2, 3):
        assert out[k].tobytes() == alone.tobytes()


@pytest.mark.parametrize(
    "func, p",
    [
        # found by benchmarks/fuzz_long.py (seed 9): |p| in double is just
        # above float32's largest number, and rounds to it
        (rk.spherical_from_cartesian, [2.5750667e30, 1.0061044e-04, 3.4028235e38]),
        (rk.cylindrical_from_cartesian, [3.4028235e38, 1e30, 0.0]),
    ],
)
def test_float32_result_that_rounds_to_the_largest_float32_is_not_an_overflow(func, p):
    """A result above max(float32) but below the midpoint 2^128 − 2^103 is
    stored as max(float32) by round-to-nearest: it fits, and is no error
    (the kernels' and the error layer's one threshold, fits_storage)."""
    p = np.array(p, dtype=np.float32)
    out = func(p)
    assert out.dtype == np.float32 and out[0] == np.finfo(np.float32).max
    # twice as large is beyond float32 and is the named overflow
    with pytest.raises(ValueError, match="overflows"):
        func(np.array([3.4028235e38, 3.4028235e38, 0.0], dtype=np.float32))
