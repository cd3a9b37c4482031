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
    _qcheck("quat_apply", path, dtype, regime, oracle.sweep_err_eps(out, ref["Rv"], nv, dtype))


def test_qsweep_quat_apply_within_budget():
    # v + η t + ε × t (t = (2/|q|²) ε × v), quat_apply's form until issue 11,
    # measured 4.02 eps (uniform) and 4.31 eps (θ = π − 1e-4) of |v| in
    # float64 here, over DESIGN's 4-eps budget (and the 24-input grid above
    # never reached it); through the matrix it is 1.75.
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


# -- broad sweeps of the Euler family, kernels and _xp, with the ratchet -------
#
# 2000 inputs per regime, per sequence (Tait–Bryan and proper, intrinsic and
# extrinsic), against double-word references (oracle.euler_sweep: sines and
# cosines by oracle.dd_sincos, vectorised).  What is measured:
# - matrix_from_euler: the entries, absolute, against the exact R(angles);
# - quat_from_euler: the components, absolute, against the exact canonical
#   quaternion (at w ≈ 0 either sign);
# - euler_from_matrix, euler_from_quat, and both rows of euler_solutions:
#   the middle angle against the exact middle angle of the input's rotation
#   (for a matrix, of the rotation nearest to it), and how well the angles
#   rebuild that rotation: the entries of the exact R(result) against it
#   ("euler_rebuild"; the first and third angles alone are ill conditioned
#   near the lock, where only their combination is determined, and this is
#   what the docstrings promise: "the angles rebuild R to within 4 eps").
# The regimes: uniform; every angle near 0 (the identity); near ±π; exactly
# 0, ±π/2 and ±fl(π) mixed with uniform angles; the middle angle at the lock
# (±π/2 Tait–Bryan, 0 and π proper) and within 1e-17 .. 1e-4 of it; tiny
# (1e-300 .. 1e-20) and large (1e2 .. 1e5) magnitudes.

EULER_SEQS = ["ZYX", "xyz", "ZXZ", "yzy", "XZY", "zxz"]
EULER_REGIMES = ["uniform", "near identity", "near pi", "exact pi", "gimbal lock", "tiny", "huge"]
EULER_N = 2000


def _seq_code(seq):
    """The kernels' sequence code (_kernels/euler.hpp): 9·a0 + 3·a1 + a2 for
    the axes as written, plus 27 if extrinsic."""
    a = ["xyz".index(c) for c in seq.lower()]
    return float(9 * a[0] + 3 * a[1] + a[2] + (0 if seq.isupper() else 27))


def _euler_angles(rng, seq, regime, n):
    proper = seq[0].lower() == seq[2].lower()
    sign = lambda: rng.choice([-1.0, 1.0], n)  # noqa: E731
    if regime == "uniform":
        return rng.uniform(-math.pi, math.pi, (n, 3))
    if regime == "near identity":
        return rng.choice([-1.0, 1.0], (n, 3)) * 10.0 ** rng.uniform(-10, -1, (n, 3))
    if regime == "near pi":
        return rng.choice([-1.0, 1.0], (n, 3)) * (math.pi - 10.0 ** rng.uniform(-10, -1, (n, 3)))
    if regime == "exact pi":
        a = rng.uniform(-math.pi, math.pi, (n, 3))
        special = rng.choice([0.0, math.pi / 2, -math.pi / 2, math.pi, -math.pi], (n, 3))
        return np.where(rng.random((n, 3)) < 0.6, special, a)
    if regime == "gimbal lock":
        a = rng.uniform(-math.pi, math.pi, (n, 3))
        lock = rng.choice([0.0, math.pi], n) if proper else math.pi / 2 * sign()
        off = np.where(rng.random(n) < 0.25, 0.0, 10.0 ** rng.uniform(-17, -4, n) * sign())
        a[:, 1] = lock + off
        return a
    if regime == "tiny":
        return rng.choice([-1.0, 1.0], (n, 3)) * 10.0 ** rng.uniform(-300, -20, (n, 3))
    if regime == "huge":
        return rng.choice([-1.0, 1.0], (n, 3)) * 10.0 ** rng.uniform(2, 5, (n, 3))
    raise AssertionError(regime)


@functools.cache
def _esweep(dtype, seq):
    """Every regime of one sequence in one batch (the references are
    vectorised: one batch amortises NumPy's per-call cost): (regime of each
    row, angles, R(angles) rounded to dtype, q(angles) rounded and scaled by
    10^U(-3, 3), references): "R" and "q" the exact matrix and canonical
    quaternion of the angles, "Rn" the rotation nearest to the rounded
    matrix, "Rq" the exact R(q/|q|) of the rounded quaternion."""
    rng = np.random.default_rng([2612, EULER_SEQS.index(seq)])
    a = np.concatenate([_euler_angles(rng, seq, r, EULER_N) for r in EULER_REGIMES]).astype(dtype)
    regime = np.repeat(np.arange(len(EULER_REGIMES)), EULER_N)
    R, q = oracle.euler_sweep(a, seq)
    Rf = R.hi.astype(dtype).reshape(-1, 3, 3)
    qf = (q.hi * 10.0 ** rng.uniform(-3, 3, (len(a), 1))).astype(dtype)
    Rn, _ = oracle.dd_nearest_rotation(Rf, q)
    return regime, a, Rf, qf, {"R": R, "q": q, "Rn": Rn, "Rq": oracle.dd_matrix_of_quat(qf)}


def _echeck(name, errs, regime, dtype, path, seq, note=""):
    """oracle.check of each regime's worst."""
    for k, r in enumerate(EULER_REGIMES):
        oracle.check(name, float(errs[regime == k].max()), dtype, path, f"{seq} {r}{note}")


def _euler_run(path, name, seq, x):
    code = _seq_code(seq)
    if path == "kernel":
        out = getattr(rk, name)(x, seq)
        return (out.angles, out.status) if name == "euler_solutions" else out
    fn = getattr(_xp.euler, name)
    if name in ("euler_from_matrix", "euler_solutions"):
        return fn(x, code, rk.rotation_tolerance(x.dtype))
    return fn(x, code)


def _rebuild_err(angles, seq, R_ref, dtype):
    """Per row, the entries of the exact R(angles) against R_ref (DD), in eps."""
    R = oracle.euler_matrix_sweep(angles, seq)
    return oracle.sweep_dd_err_eps(R, R_ref, 1.0, dtype)


def _middle_err(angles, seq, R_ref, dtype):
    beta = oracle.dd_euler_middle(R_ref, seq)
    return oracle.sweep_err_eps(angles[:, 1:2], oracle.DD(beta.hi[:, None], beta.lo[:, None]), 1.0, dtype)


EPATHS = ["kernel", "xp"]


@pytest.mark.parametrize("path", EPATHS)
@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("seq", EULER_SEQS)
def test_esweep_matrix_from_euler(path, dtype, seq):
    regime, a, _, _, ref = _esweep(dtype, seq)
    R = _euler_run(path, "matrix_from_euler", seq, a)
    assert R.dtype == dtype
    _echeck("matrix_from_euler", oracle.sweep_err_eps(R, ref["R"], 1.0, dtype), regime, dtype, path, seq)


@pytest.mark.parametrize("path", EPATHS)
@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("seq", EULER_SEQS)
def test_esweep_quat_from_euler(path, dtype, seq):
    regime, a, _, _, ref = _esweep(dtype, seq)
    q = _euler_run(path, "quat_from_euler", seq, a)
    assert q.dtype == dtype
    err = oracle.sweep_err_eps(q, ref["q"], 1.0, dtype)
    # w within rounding of 0 (a half turn): the canonical sign is set by
    # rounding noise there, and q and −q are both right.
    cut = np.abs(ref["q"].hi[:, 0]) <= 4 * np.finfo(dtype).eps
    err = np.where(cut, np.minimum(err, oracle.sweep_err_eps(-q, ref["q"], 1.0, dtype)), err)
    _echeck("quat_from_euler", err, regime, dtype, path, seq)


def _check_inverse(angles, seq, R_ref, regime, dtype, path):
    assert angles.dtype == dtype
    a = angles.astype(np.float64)
    _echeck("euler_middle_angle", _middle_err(a, seq, R_ref, dtype), regime, dtype, path, seq)
    _echeck("euler_rebuild", _rebuild_err(a, seq, R_ref, dtype), regime, dtype, path, seq)


@pytest.mark.parametrize("path", EPATHS)
@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("seq", EULER_SEQS)
def test_esweep_euler_from_matrix(path, dtype, seq):
    # Input: the exact R(angles) rounded to the dtype; reference: the
    # rotation nearest to the rounded matrix.
    regime, _, Rf, _, ref = _esweep(dtype, seq)
    _check_inverse(_euler_run(path, "euler_from_matrix", seq, Rf), seq, ref["Rn"], regime, dtype, path)


@pytest.mark.parametrize("path", EPATHS)
@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("seq", EULER_SEQS)
def test_esweep_euler_from_quat(path, dtype, seq):
    # Input: the canonical quaternion rounded and scaled; reference: its exact R(q/|q|).
    regime, _, _, qf, ref = _esweep(dtype, seq)
    _check_inverse(_euler_run(path, "euler_from_quat", seq, qf), seq, ref["Rq"], regime, dtype, path)


@pytest.mark.parametrize("path", EPATHS)
@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("seq", EULER_SEQS)
def test_esweep_euler_solutions(path, dtype, seq):
    # Both rows rebuild the rotation nearest to the input, regular or locked
    # (row 1's middle angle is the other branch's, π − β or −β, not the
    # canonical β); row 0 is euler_from_matrix's answer, bit for bit.
    regime, _, Rf, _, ref = _esweep(dtype, seq)
    angles, _ = _euler_run(path, "euler_solutions", seq, Rf)
    angles = np.asarray(angles)
    assert angles.dtype == dtype
    assert angles[:, 0].tobytes() == np.asarray(_euler_run(path, "euler_from_matrix", seq, Rf)).tobytes()
    err = np.maximum(*(_rebuild_err(angles[:, r].astype(np.float64), seq, ref["Rn"], dtype) for r in (0, 1)))
    _echeck("euler_rebuild", err, regime, dtype, path, seq, " (both rows)")
