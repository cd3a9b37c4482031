"""rigidkit against mpmath at 50 digits, in every regime, for float64 and
float32, with the budgets of oracle.BUDGET, and the broad sweeps of the
quaternion family (kernels and rigidkit._xp) held to oracle.RATCHET, today's
measured worst plus a margin (mutation check: the comment above the sweeps,
and benchmarks/README.md)."""

from __future__ import annotations

import numpy as np
import pytest

import rigidkit as rk
from oracle import BUDGET, abs_err_eps, matrix_from_quat, quat_apply, quat_mul, quat_of_nearest_rotation, rel_err_eps
from strategies import regimes

DTYPES = [np.float64, np.float32]
REGIMES = regimes(np.random.default_rng(20261213), n=24)


def _cases(dtype, name):
    q = REGIMES[name].astype(dtype)
    return q


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("regime", list(REGIMES))
def test_matrix_from_quat(dtype, regime):
    q = _cases(dtype, regime)
    R = rk.matrix_from_quat(q)
    assert R.dtype == dtype
    worst = max(abs_err_eps(R[i], matrix_from_quat(q[i]), dtype) for i in range(len(q)))
    assert worst <= BUDGET["matrix_from_quat"], worst


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("regime", list(REGIMES))
def test_quat_from_matrix(dtype, regime):
    # Matrices rounded to the dtype from exact ones; the reference is the
    # quaternion of the rotation nearest to the rounded matrix.
    R = np.array([np.array(matrix_from_quat(q), dtype=np.float64) for q in REGIMES[regime]]).astype(dtype)
    q = rk.quat_from_matrix(R)
    assert q.dtype == dtype
    worst = max(abs_err_eps(q[i], quat_of_nearest_rotation(R[i]), dtype) for i in range(len(R)))
    assert worst <= BUDGET["quat_from_matrix"], worst


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("regime", list(REGIMES))
def test_quat_mul(dtype, regime):
    rng = np.random.default_rng(7)
    p = _cases(dtype, regime)
    # Each regime composed with uniform rotations and with itself (products
    # near the identity and near π).
    others = np.concatenate([REGIMES["uniform"][: len(p)], REGIMES[regime][rng.permutation(len(p))]]).astype(dtype)
    p = np.concatenate([p, p])[: len(others)]
    r = rk.quat_mul(p, others[: len(p)])
    assert r.dtype == dtype
    worst = max(abs_err_eps(r[i], quat_mul(p[i], others[i]), dtype) for i in range(len(p)))
    assert worst <= BUDGET["quat_mul"], worst


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("regime", list(REGIMES))
def test_quat_apply(dtype, regime):
    rng = np.random.default_rng(11)
    q = _cases(dtype, regime)
    v = (rng.standard_normal((len(q), 3)) * 10.0 ** rng.integers(-3, 4, (len(q), 1))).astype(dtype)
    out = rk.quat_apply(q, v)
    assert out.dtype == dtype
    worst = max(
        rel_err_eps(out[i], quat_apply(q[i], v[i]), np.linalg.norm(v[i].astype(np.float64)), dtype) for i in range(len(q))
    )
    assert worst <= BUDGET["quat_apply"], worst


@pytest.mark.parametrize("scale", [1e-300, 1e-150, 1e150, 1e300])
def test_huge_and_tiny_quaternions(scale):
    # Non-unit quaternions are normalised without overflow or underflow.
    q = REGIMES["uniform"][:16] * scale
    R = rk.matrix_from_quat(q)
    worst = max(abs_err_eps(R[i], matrix_from_quat(q[i]), np.float64) for i in range(len(q)))
    assert worst <= BUDGET["matrix_from_quat"], worst
    r = rk.quat_mul(q, q[::-1])
    worst = max(abs_err_eps(r[i], quat_mul(q[i], q[::-1][i]), np.float64) for i in range(len(q)))
    assert worst <= BUDGET["quat_mul"], worst


# -- poses: exp and log of SE(3) -----------------------------------------------

import math  # noqa: E402

import oracle  # noqa: E402
from strategies import COORD_AXES, ZERO_COMPONENT_AXES, random_axes  # noqa: E402

_K = np.arange(1, 16)
# θ = 0, 10⁻ᵏ (1e-8 and 1e-4 among them), around the series threshold θ = 2,
# π − 10⁻ᵏ (π − 1e-8 among them), exactly fl(π), and beyond π for exp.
POSE_ANGLES = np.concatenate(
    [[0.0, 1e-300, 1e-20], 10.0**-_K, [0.5, 1.0, 1.999999, 2.0, 2.000001, 2.5, 3.0], math.pi - 10.0**-_K, [math.pi]]
)
EXP_ONLY_ANGLES = [3.5, 5.0, 2 * math.pi - 0.5, 10.0]
POSE_AXES = np.concatenate([random_axes(np.random.default_rng(5), 3), COORD_AXES[:3], ZERO_COMPONENT_AXES[:2]])


def _translations(rng, axis):
    """Unit-scale v, v along the axis and across it, and tiny v."""
    v = rng.standard_normal(3)
    across = np.cross(axis, v)
    return [v, 0.7 * axis, across / np.linalg.norm(across), 1e-300 * v, 1e-20 * v, 1e-8 * across]


def _twists(dtype, angles):
    rng = np.random.default_rng(99)
    xi = [np.concatenate([t * a, v]) for t in angles for a in POSE_AXES for v in _translations(rng, a)]
    # And random axes, uniform in θ and within 1e-16 .. 0.1 of π (where the
    # rounding of θ and u weighs most on R's entries).
    n = 200
    t = np.concatenate([rng.uniform(0.0, math.pi, n), math.pi - 10.0 ** rng.uniform(-16, -1, n)])
    a = random_axes(rng, 2 * n)
    xi += list(np.concatenate([t[:, None] * a, rng.standard_normal((2 * n, 3))], axis=-1))
    return np.array(xi).astype(dtype)


@pytest.mark.parametrize("dtype", DTYPES)
def test_transform_exp_oracle(dtype):
    xi = _twists(dtype, np.concatenate([POSE_ANGLES, EXP_ONLY_ANGLES]))
    T = rk.transform_exp(xi)
    assert T.dtype == dtype
    worst_R = worst_p = 0.0
    for i in range(len(xi)):
        (R_ref, scale), p_ref = oracle.transform_exp(xi[i])
        theta = _norm(xi[i, :3])
        if theta < 1:
            # Entry by entry relative to the size of its terms (off-diagonals ≈
            # ±θ r_k keep full relative accuracy); below the normal range (θ²
            # terms of θ = 1e-300) absolute steps.
            scale = [[max(s, oracle._mpf(np.finfo(dtype).tiny)) for s in row] for row in scale]
            err = oracle.rel_err_entries_eps(T[i, :3, :3], R_ref, scale, dtype)
        else:
            # Unit-scale entries: absolute, and beyond π in ulp of |ω| (the
            # rounding of θ = |ω| moves R by about eps·θ, as for matrix_from_rotvec).
            err = oracle.abs_err_eps(T[i, :3, :3], R_ref, dtype) / max(1.0, theta / math.pi)
        worst_R = max(worst_R, err)
        worst_p = max(worst_p, oracle.vec_err_eps(T[i, :3, 3], p_ref, _norm(xi[i, 3:]), dtype))
        assert T[i, 3].tolist() == [0.0, 0.0, 0.0, 1.0]
    oracle.check("transform_exp_R", worst_R, dtype)
    oracle.check("transform_exp_p", worst_p, dtype)


def _norm(v):
    """|v| without underflow (v of norm 1e-300)."""
    v = v.astype(np.float64)
    m = np.abs(v).max()
    return 0.0 if m == 0 else float(m * np.linalg.norm(v / m))


def _near_half_turn(theta, dtype):
    return math.cos(float(theta) / 2) < 8 * float(np.finfo(dtype).eps)


@pytest.mark.parametrize("dtype", DTYPES)
def test_transform_log_oracle(dtype):
    # Input: exp of the twists (the exact transform, rounded to the dtype),
    # and the exact half turns.  Reference: the log of the rotation nearest to
    # the rounded block, and V⁻¹ p of the rounded p.
    # (Not θ = 1e-300: the reference's 50-digit eigenvector of the 4x4 K
    # cannot resolve a rotation that small; 1e-20 it can.)
    T = np.array([np.array(_exact_transform(x), dtype=np.float64) for x in _twists(np.float64, POSE_ANGLES[POSE_ANGLES != 1e-300])])
    half = np.zeros((3, 4, 4))
    half[:, :3, :3] = [np.diag([1.0, -1.0, -1.0]), np.diag([-1.0, 1.0, -1.0]), [[0, 1, 0], [1, 0, 0], [0, 0, -1.0]]]
    half[:, :3, 3], half[:, 3, 3] = [[1.0, 2.0, 3.0], [0.0, 0.0, 1.0], [1e-300, 0.0, 2e-300]], 1.0
    T = np.concatenate([T, half]).astype(dtype)
    xi = rk.transform_log(T)
    assert xi.dtype == dtype
    worst_w = worst_v = 0.0
    for i in range(len(T)):
        Ti = T[i].astype(np.float64).tolist()
        theta, w_ref, v_ref = oracle.transform_log(Ti)
        if theta == 0:
            assert not xi[i, :3].any() and xi[i, 3:].tolist() == T[i, :3, 3].tolist()
            continue
        pnorm = _norm(T[i, :3, 3])
        errs = [(oracle.vec_err_eps(xi[i, :3], w_ref, theta, dtype), oracle.vec_err_eps(xi[i, 3:], v_ref, pnorm, dtype))]
        if _near_half_turn(theta, dtype):  # at θ = π, (ω, v) and (−ω, v') are both logarithms
            _, w2, v2 = oracle.transform_log(Ti, sign=-1)
            errs.append((oracle.vec_err_eps(xi[i, :3], w2, theta, dtype), oracle.vec_err_eps(xi[i, 3:], v2, pnorm, dtype)))
        ew, ev = min(errs, key=lambda e: max(e))
        worst_w, worst_v = max(worst_w, ew), max(worst_v, ev)
    oracle.check("transform_log_omega", worst_w, dtype)
    oracle.check("transform_log_v", worst_v, dtype)
    assert (np.linalg.norm(xi[:, :3].astype(np.float64), axis=-1) <= np.float64(dtype(math.pi)) * (1 + 2 * np.finfo(dtype).eps)).all()


def _exact_transform(xi):
    (R, _), p = oracle.transform_exp(xi)
    return [[*R[i], p[i]] for i in range(3)] + [[0, 0, 0, 1]]


# -- broad sweeps of the quaternion family, kernels and _xp, with the ratchet --
#
# The per-regime grids above have 24–100 inputs, too few to reach a formula's
# worst rounding.  Here 4000 inputs per regime (2000 unit quaternions, 2000
# scaled by 10^U(-3, 3)), against double-word references computed once per
# session (oracle.quat_sweep), and each function held to oracle.check: the
# budget and the per-(function, path, dtype) ratchet of today's worst.  The
# "xp" path is rigidkit._xp on NumPy arrays, the code torch, JAX and other
# Array API users run, held to the same oracle (not only to parity with the
# kernels); "strict" runs the public functions on array_api_strict arrays.
#
# Mutation check (run by hand, not committed): in src/rigidkit/_kernels/quat.hpp
# replace matrix_from_quat's diagonal R[0] = ((ww + xx) - (yy + zz)) / n by
# the valid but worse 1.0 - (yy + zz) / h (likewise R[4], R[8]), then
#   python -m pytest -q -p no:cacheprovider tests/test_oracle.py -k "qsweep and matrix_from_quat and kernel"
# fails with "worse than today's ... eps + 0.3 margin (oracle.RATCHET)" while
# the 4-eps budget alone would pass; revert with git checkout.

import functools  # noqa: E402

from rigidkit import _xp  # noqa: E402
from strategies import quats_from_angles, uniform_quats  # noqa: E402

QSWEEP_N = 2000  # quaternions of each kind (unit, scaled) per regime: 4000 per regime
QSWEEP_REGIMES = ["uniform", "theta=1e-8", "pi-1e-4", "pi-1e-8", "w=0"]


@functools.cache
def _qsweep(dtype, regime):
    """(p, q, v, references) of one regime: p the regime's quaternions, q
    half uniform and half the regime's own (products near the identity and
    near π), v of norm 10^-3..10^3."""
    rng = np.random.default_rng([2611, QSWEEP_REGIMES.index(regime)])
    n = QSWEEP_N
    axes = random_axes(rng, 2 * n)
    u = rng.uniform(0.5, 2.0, 2 * n)
    if regime == "uniform":
        p = uniform_quats(rng, 2 * n)
    elif regime == "w=0":
        p = np.concatenate([np.zeros((2 * n, 1)), axes], axis=-1)
    else:
        theta = {"theta=1e-8": 1e-8 * u, "pi-1e-4": math.pi - 1e-4 * u, "pi-1e-8": math.pi - 1e-8 * u}[regime]
        p = quats_from_angles(theta, axes)
    scale = np.concatenate([np.ones((n, 1)), 10.0 ** rng.uniform(-3, 3, (n, 1))])
    p = (p * scale).astype(dtype)
    q = np.concatenate([uniform_quats(rng, n), p[rng.permutation(2 * n)[:n]].astype(np.float64)])
    q = (q * scale[rng.permutation(2 * n)]).astype(dtype)
    v = (rng.standard_normal((2 * n, 3)) * 10.0 ** rng.integers(-3, 4, (2 * n, 1))).astype(dtype)
    return p, q, v, oracle.quat_sweep(p, q, v, dtype)


def _xs():
    return pytest.importorskip("array_api_strict")


def _run(path, name, *args):
    """One function on one path, as a NumPy array."""
    if path == "kernel":
        return getattr(rk, name)(*args)
    if path == "xp":
        fn = getattr(_xp.quaternions, name)
        if name == "quat_from_matrix":
            return fn(args[0], rk.rotation_tolerance(args[0].dtype))
        return fn(*args)
    xs = _xs()
    return np.asarray(getattr(rk, name)(*(xs.asarray(a) for a in args)))


PATHS = ["kernel", "xp", "strict"]


def _qcheck(name, path, dtype, regime, errs):
    # the strict path runs _xp's code: it is held to the xp ratchet
    oracle.check(name, float(errs.max()), dtype, "kernel" if path == "kernel" else "xp", regime)


@pytest.mark.parametrize("path", PATHS)
@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("regime", QSWEEP_REGIMES)
def test_qsweep_matrix_from_quat(path, dtype, regime):
    p, _, _, ref = _qsweep(dtype, regime)
    R = _run(path, "matrix_from_quat", p)
    assert R.dtype == dtype
    _qcheck("matrix_from_quat", path, dtype, regime, oracle.sweep_err_eps(R, ref["Rp"], 1.0, dtype))


@pytest.mark.parametrize("path", PATHS)
@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("regime", QSWEEP_REGIMES)
def test_qsweep_quat_mul(path, dtype, regime):
    p, q, _, ref = _qsweep(dtype, regime)
    r = _run(path, "quat_mul", p, q)
    assert r.dtype == dtype
    _qcheck("quat_mul", path, dtype, regime, oracle.sweep_err_eps(r, ref["pq"], 1.0, dtype))


@pytest.mark.parametrize("path", PATHS)
@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("regime", QSWEEP_REGIMES)
def test_qsweep_quat_apply(path, dtype, regime):
    p, _, v, ref = _qsweep(dtype, regime)
    out = _run(path, "quat_apply", p, v)
    assert out.dtype == dtype
    nv = np.linalg.norm(v.astype(np.float64), axis=-1, keepdims=True)
    errs = oracle.sweep_err_eps(out, ref["Rv"], nv, dtype)
    # float64 is over the budget (test_qsweep_quat_apply_within_budget): the
    # ratchet still holds it to today's figure
    held = "kernel" if path == "kernel" else "xp"
    oracle.check("quat_apply", float(errs.max()), dtype, held, regime, budget=dtype != np.float64)


@pytest.mark.xfail(
    strict=True,
    reason="quat_apply in float64 measures 4.02 eps (uniform) and 4.31 eps (θ = π − 1e-4) of |v|, "
    "confirmed against the mpf oracle, over DESIGN's 4-eps budget (kernel and _xp alike); "
    "the grid of 24 inputs per regime above never reached it.  "
    "Left to the lead: no numerics change in issue 11's item 5.",
)
def test_qsweep_quat_apply_within_budget():
    worst = 0.0
    for regime in QSWEEP_REGIMES:
        p, _, v, ref = _qsweep(np.float64, regime)
        nv = np.linalg.norm(v, axis=-1, keepdims=True)
        worst = max(worst, float(oracle.sweep_err_eps(rk.quat_apply(p, v), ref["Rv"], nv, np.float64).max()))
    assert worst <= BUDGET["quat_apply"], worst


@pytest.mark.parametrize("path", PATHS)
@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("regime", QSWEEP_REGIMES)
def test_qsweep_quat_from_matrix(path, dtype, regime):
    # Input: R(p) rounded to the dtype; reference: the canonical quaternion of
    # the rotation nearest to the rounded matrix.
    _, _, _, ref = _qsweep(dtype, regime)
    q = _run(path, "quat_from_matrix", ref["R"])
    assert q.dtype == dtype
    errs = oracle.sweep_err_eps(q, ref["qR"], 1.0, dtype)
    # At w ≈ 0 (within rounding of a half turn) the canonical sign is set by
    # rounding noise: q and −q are then both right.
    cut = np.abs(ref["qR"].hi[:, 0]) <= 4 * np.finfo(dtype).eps
    flip = oracle.sweep_err_eps(-q, ref["qR"], 1.0, dtype)
    _qcheck("quat_from_matrix", path, dtype, regime, np.where(cut, np.minimum(errs, flip), errs))


def test_qsweep_reference_agrees_with_the_mpf_oracle():
    # The double-word references (first-order nearest rotation included)
    # against the 50-digit mpf oracle on a sample of each regime and dtype:
    # to far below an eps of float64 (1e-28 absolute ≈ 5e-13 eps), and the
    # nearest rotation's quaternion to its O(|E|²) = O(eps²) truncation, under
    # a millionth of an eps of the dtype.
    import mpmath as mp

    for dtype in DTYPES:
        for regime in QSWEEP_REGIMES:
            p, q, v, ref = _qsweep(dtype, regime)
            for i in range(0, 2 * QSWEEP_N, 211):
                exact = {
                    "Rp": [c for row in matrix_from_quat(p[i]) for c in row],
                    "pq": quat_mul(p[i], q[i]),
                    "Rv": quat_apply(p[i], v[i]),
                    "qR": quat_of_nearest_rotation(ref["R"][i].astype(np.float64).tolist()),
                }
                if abs(exact["qR"][0]) < 1e-20:  # a half turn: the sign is a cut
                    sgn = 1 if sum(float(a) * b for a, b in zip(exact["qR"], ref["qR"].hi[i])) > 0 else -1
                    exact["qR"] = [sgn * c for c in exact["qR"]]
                for key, want in exact.items():
                    got = ref[key]
                    tol = 1e-28 * (1 + float(np.abs(v[i].astype(np.float64)).max())) if key == "Rv" else 1e-28
                    if key == "qR":
                        tol = 1e-6 * float(np.finfo(dtype).eps)
                    for k, w in enumerate(want):
                        assert abs(mp.mpf(got.hi[i, k]) + mp.mpf(got.lo[i, k]) - w) < tol, (dtype, regime, key, i, k)
