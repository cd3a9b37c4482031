"""rigidkit against mpmath at 50 digits, in every regime, for float64 and
float32, with the budgets of oracle.BUDGET, and the broad sweeps (thousands
of inputs per regime, vectorised double-word references checked against
mpmath on a sample) of the quaternion family, the Euler functions, the
position coordinates and the pose functions, on the kernels and on
rigidkit._xp, held to oracle.RATCHET, today's measured worst plus a margin
(mutation check: the comment above the quaternion sweeps, and
benchmarks/README.md)."""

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
from backends import BY_NAME, CPU_BACKENDS  # noqa: E402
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
    if path == "strict":
        xs = _xs()
        return np.asarray(getattr(rk, name)(*(xs.asarray(a) for a in args)))
    b = BY_NAME[path]  # a backend of the xp fixture at the sweep's precision
    if not b.available():
        pytest.skip(f"{b.library} is not installed")
    out = getattr(rk, name)(*(b.asarray(a) for a in args))
    assert b.check(out, args[0].dtype) is None
    return b.to_numpy(out)


# The kernels, _xp on NumPy arrays, and the public functions on every CPU
# backend of the xp fixture (tests/backends.py) at its own precision; the
# strict path in both (array_api_strict keeps a float32 input float32).
# torch and JAX run _xp with their own sqrt and divisions, Dask the kernels
# chunk by chunk: each is held to the oracle, not only to parity.
PATHS = [
    pytest.param(p, d, id=f"{p}-{np.dtype(d).name}")
    for p, d in [
        *((p, d) for p in ("kernel", "xp", "strict") for d in DTYPES),
        *((b.name, b.np_dtype.type) for b in CPU_BACKENDS if b.library not in ("numpy", "array_api_strict")),
    ]
]


def _qcheck(name, path, dtype, regime, errs):
    # the strict, torch and JAX paths run _xp's code: they are held to the xp
    # ratchet; Dask runs the kernels
    oracle.check(name, float(errs.max()), dtype, "kernel" if path in ("kernel", "dask") else "xp", regime)


@pytest.mark.parametrize(("path", "dtype"), PATHS)
@pytest.mark.parametrize("regime", QSWEEP_REGIMES)
def test_qsweep_matrix_from_quat(path, dtype, regime):
    p, _, _, ref = _qsweep(dtype, regime)
    R = _run(path, "matrix_from_quat", p)
    assert R.dtype == dtype
    _qcheck("matrix_from_quat", path, dtype, regime, oracle.sweep_err_eps(R, ref["Rp"], 1.0, dtype))


@pytest.mark.parametrize(("path", "dtype"), PATHS)
@pytest.mark.parametrize("regime", QSWEEP_REGIMES)
def test_qsweep_quat_mul(path, dtype, regime):
    p, q, _, ref = _qsweep(dtype, regime)
    r = _run(path, "quat_mul", p, q)
    assert r.dtype == dtype
    _qcheck("quat_mul", path, dtype, regime, oracle.sweep_err_eps(r, ref["pq"], 1.0, dtype))


@pytest.mark.parametrize(("path", "dtype"), PATHS)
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


@pytest.mark.parametrize(("path", "dtype"), PATHS)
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
    """The kernels' sequence code, from the compiled module's table (its one source)."""
    from rigidkit._kernels._gufuncs import EULER_SEQUENCE_CODES  # noqa: PLC0415

    return float(EULER_SEQUENCE_CODES[seq])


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


# -- broad sweeps of the position coordinates, kernels and _xp, with the ratchet
#
# 2000 points (or coordinate triples) per regime, radians and degrees,
# against double-word references at the inputs' own scale
# (oracle.coords_inverse_sweep, coords_direct_sweep), held to the budgets
# and ratchet rows of test_coordinates.py's grids: the radius relative, the
# angles absolute in radians (azimuths modulo 2π), the Cartesian points
# relative to r; the cylindrical h = z exactly.

CSWEEP_N = 2000
CSWEEP_INVERSE = ["uniform", "near z axis", "near xy plane", "near the cut", "on axes and planes", "tiny", "huge"]
CSWEEP_DIRECT = [
    "uniform", "angles near 0", "angles near quarter turns", "exact quarter turns", "large angles", "tiny r", "huge r"
]


def _scale_exponents(dtype):
    return (-300, -280, 280, 300) if dtype == np.float64 else (-35, -30, 30, 38)


def _points(rng, regime, dtype, n):
    d = random_axes(rng, n)
    sign = lambda: rng.choice([-1.0, 1.0], n)  # noqa: E731
    t0, t1, h0, h1 = _scale_exponents(dtype)
    if regime == "uniform":
        return d * 10.0 ** rng.uniform(-3, 3, (n, 1))
    if regime == "near z axis":
        xy = d[:, :2] / np.linalg.norm(d[:, :2], axis=-1, keepdims=True) * 10.0 ** rng.uniform(-17, -1, (n, 1))
        return np.concatenate([xy, sign()[:, None]], axis=-1)
    if regime == "near xy plane":
        xy = d[:, :2] / np.linalg.norm(d[:, :2], axis=-1, keepdims=True)
        return np.concatenate([xy, (sign() * 10.0 ** rng.uniform(-17, -1, n))[:, None]], axis=-1)
    if regime == "near the cut":  # the negative x axis: y = ±0 and tiny
        lo = -300 if dtype == np.float64 else -40
        y = np.where(rng.random(n) < 0.2, 0.0, 10.0 ** rng.uniform(lo, -1, n)) * sign()
        return np.stack([-(10.0 ** rng.uniform(-1, 1, n)), y, rng.standard_normal(n)], axis=-1)
    if regime == "on axes and planes":
        p = d * rng.choice([0.0, -0.0, 1.0], (n, 3), p=[0.3, 0.2, 0.5])
        p[~np.any(p != 0, axis=-1)] = [-1.0, 0.0, 0.0]
        return p
    if regime == "tiny":
        return d * 10.0 ** rng.uniform(t0, t1, (n, 1))
    if regime == "huge":
        return d * 10.0 ** rng.uniform(h0, h1, (n, 1))
    raise AssertionError(regime)


def _coord_triples(rng, regime, dtype, n, degrees):
    half = 180.0 if degrees else math.pi
    t0, t1, h0, h1 = _scale_exponents(dtype)
    r = 10.0 ** rng.uniform(-3, 3, n)
    a = rng.uniform(-half, half, (n, 2))
    sign = rng.choice([-1.0, 1.0], (n, 2))
    small = 10.0 ** rng.uniform(-17, -1, (n, 2)) * (half / math.pi)
    if regime == "angles near 0":
        a = sign * small
    elif regime == "angles near quarter turns":
        a = sign * (rng.choice([0.5, 1.0], (n, 2)) * half - small)
    elif regime == "exact quarter turns":
        a = np.where(rng.random((n, 2)) < 0.7, rng.choice([0.0, 0.5, -0.5, 1.0, -1.0, 1.5, 2.0], (n, 2)) * half, a)
    elif regime == "large angles":
        a = sign * 10.0 ** rng.uniform(2, 5, (n, 2)) * (half / math.pi)
    elif regime == "tiny r":
        r = 10.0 ** rng.uniform(t0, t1, n)
    elif regime == "huge r":
        r = 10.0 ** rng.uniform(h0, h1, n)
    r[rng.random(n) < 0.01] = 0.0
    return np.concatenate([r[:, None], a], axis=-1)


def _coord_run(path, name, x, degrees):
    if path == "kernel":
        return getattr(rk, name)(x, degrees=degrees)
    out = getattr(_xp.coordinates, name + ("_deg" if degrees else ""))(x)
    return out[0] if name.endswith("cartesian") else out


@pytest.mark.parametrize("degrees", [False, True], ids=["rad", "deg"])
@pytest.mark.parametrize("path", EPATHS)
@pytest.mark.parametrize("dtype", DTYPES)
def test_csweep_inverse(path, dtype, degrees):
    for k, regime in enumerate(CSWEEP_INVERSE):
        rng = np.random.default_rng([2613, k])
        p = _points(rng, regime, dtype, CSWEEP_N).astype(dtype)
        ref = oracle.coords_inverse_sweep(p.astype(np.float64))
        cyl = np.asarray(_coord_run(path, "cylindrical_from_cartesian", p, degrees))
        sph = np.asarray(_coord_run(path, "spherical_from_cartesian", p, degrees))
        assert cyl.dtype == sph.dtype == dtype
        assert cyl[:, 2].tobytes() == p[:, 2].tobytes()  # h = z, exactly
        r_err = np.maximum(
            oracle.radius_sweep_err_eps(cyl[:, 0], ref["r_cyl"], ref["k"], dtype),
            oracle.radius_sweep_err_eps(sph[:, 0], ref["r_sph"], ref["k"], dtype),
        )
        a_err = np.maximum.reduce([
            oracle.angle_sweep_err_eps(cyl[:, 1], ref["azimuth"], dtype, degrees, modulo_turn=True),
            oracle.angle_sweep_err_eps(sph[:, 2], ref["azimuth"], dtype, degrees, modulo_turn=True),
            oracle.angle_sweep_err_eps(sph[:, 1], ref["polar"], dtype, degrees),
        ])  # fmt: skip
        where = f"{regime} {'deg' if degrees else 'rad'}"
        oracle.check("coordinates_radius", float(r_err.max()), dtype, path, where)
        oracle.check("coordinates_angle", float(a_err.max()), dtype, path, where)


@pytest.mark.parametrize("kind", ["cylindrical", "spherical"])
@pytest.mark.parametrize("degrees", [False, True], ids=["rad", "deg"])
@pytest.mark.parametrize("path", EPATHS)
@pytest.mark.parametrize("dtype", DTYPES)
def test_csweep_direct(path, dtype, degrees, kind):
    for k, regime in enumerate(CSWEEP_DIRECT):
        rng = np.random.default_rng([2614, k, kind == "spherical"])
        c = _coord_triples(rng, regime, dtype, CSWEEP_N, degrees).astype(dtype)
        if kind == "cylindrical":
            h = rng.standard_normal(CSWEEP_N) * 10.0 ** rng.uniform(-3, 3, CSWEEP_N)
            c[:, 2] = h.astype(dtype)  # h: any value
        ref, rs, e = oracle.coords_direct_sweep(c.astype(np.float64), kind, degrees)
        p = np.asarray(_coord_run(path, f"cartesian_from_{kind}", c, degrees))
        assert p.dtype == dtype
        n = 2 if kind == "cylindrical" else 3
        if kind == "cylindrical":
            assert p[:, 2].tobytes() == c[:, 2].tobytes()  # z = h, exactly
        got = np.ldexp(p[:, :n].astype(np.float64), -e[:, None])
        err = oracle.sweep_err_eps(got, ref, rs[:, None], dtype)
        oracle.check(f"cartesian_from_{kind}", float(err.max()), dtype, path, f"{regime} {'deg' if degrees else 'rad'}")


# -- broad sweeps of the pose functions, kernels and _xp, with the ratchet ----
#
# transform_apply, transform_mul and transform_inv on 2000 transforms per
# regime (blocks R(q) rounded to the dtype from the quaternion regimes of
# the sweeps above, translations and points of norm 10^-3..10^3, tiny and
# huge), against double-word references of the float inputs
# (oracle.pose_sweep): R entries absolute, translations and points relative
# to the size of their terms (|p_A| + |p_B|, |x| + |p_A|, |p_A|);
# transform_inv's block is the exact transpose, bit for bit.  transform_exp
# and transform_log on 2000 twists per regime (oracle.twist_sweep,
# log_sweep), measured as the mpf tests above measure them.  (transform_interp
# is T0 exp(t log(T0⁻¹ T1)) of these, within the budgets of its parts:
# test_poses.py.)

PSWEEP_N = 2000
PSWEEP_REGIMES = ["uniform", "near identity", "near pi", "half turns", "tiny translations", "huge translations"]


def _quats_of(rng, regime, n):
    axes = random_axes(rng, n)
    if regime in ("uniform", "tiny translations", "huge translations"):
        return uniform_quats(rng, n)
    if regime == "half turns":
        return np.concatenate([np.zeros((n, 1)), axes], axis=-1)
    u = rng.uniform(0.5, 1.0, n)
    return quats_from_angles(1e-8 * u if regime == "near identity" else math.pi - 1e-8 * u, axes)


def _transforms(rng, regime, dtype, n):
    q = _quats_of(rng, regime, n)
    qu, _ = oracle._dd_unit(q)
    R = oracle._dd_quat_rotation(qu).hi.reshape(n, 3, 3)
    t0, t1, h0, h1 = _scale_exponents(dtype)
    lo, hi = {"tiny translations": (t0, t1), "huge translations": (h0, h1)}.get(regime, (-3, 3))
    T = np.zeros((n, 4, 4))
    T[:, :3, :3], T[:, 3, 3] = R, 1.0
    T[:, :3, 3] = random_axes(rng, n) * 10.0 ** rng.uniform(lo, hi, (n, 1))
    return T.astype(dtype)


@functools.cache
def _psweep(dtype, regime):
    rng = np.random.default_rng([2615, PSWEEP_REGIMES.index(regime)])
    A, B = _transforms(rng, regime, dtype, PSWEEP_N), _transforms(rng, "uniform", dtype, PSWEEP_N)
    if regime in ("tiny translations", "huge translations"):
        B[:, :3, 3] = A[rng.permutation(PSWEEP_N), :3, 3]
    size = np.abs(A[:, :3, 3].astype(np.float64)).max(axis=-1, keepdims=True)  # (no squares: 1e300)
    x = (random_axes(rng, PSWEEP_N) * size * 10.0 ** rng.uniform(-2, 0, (PSWEEP_N, 1))).astype(dtype)
    return A, B, x, oracle.pose_sweep(A, B, x)


def _pose_run(path, name, *args):
    if path == "kernel":
        return getattr(rk, name)(*args)
    fn = getattr(_xp.poses, name)
    if name in ("transform_inv", "transform_log"):
        return fn(*args, rk.rotation_tolerance(args[0].dtype))
    return fn(*args)


def _at_scale(a, k):
    return np.ldexp(np.asarray(a, dtype=np.float64), -k[:, None])


@pytest.mark.parametrize("path", EPATHS)
@pytest.mark.parametrize("dtype", DTYPES)
def test_psweep_transform_ops(path, dtype):
    for regime in PSWEEP_REGIMES:
        A, B, x, ref = _psweep(dtype, regime)
        k = ref["k"]
        C = np.asarray(_pose_run(path, "transform_mul", A, B))
        y = np.asarray(_pose_run(path, "transform_apply", A, x))
        Ti = np.asarray(_pose_run(path, "transform_inv", A))
        assert C.dtype == y.dtype == Ti.dtype == dtype
        assert (C[:, 3] == [0, 0, 0, 1]).all() and (Ti[:, 3] == [0, 0, 0, 1]).all()
        assert Ti[:, :3, :3].tobytes() == np.ascontiguousarray(A[:, :3, :3].transpose(0, 2, 1)).tobytes()
        checks = {
            "transform_mul_R": oracle.sweep_err_eps(C[:, :3, :3].reshape(-1, 9), ref["R_mul"], 1.0, dtype),
            "transform_mul_p": oracle.vec_sweep_err_eps(_at_scale(C[:, :3, 3], k), ref["p_mul"], ref["s_mul"], dtype),
            "transform_apply": oracle.vec_sweep_err_eps(_at_scale(y, k), ref["apply"], ref["s_apply"], dtype),
            "transform_inv_p": oracle.vec_sweep_err_eps(_at_scale(Ti[:, :3, 3], k), ref["p_inv"], ref["s_inv"], dtype),
        }
        for name, err in checks.items():
            oracle.check(name, float(err.max()), dtype, path, regime)


XSWEEP_REGIMES = ["uniform", "small angles", "near pi", "exact pi", "beyond pi"]


@functools.cache
def _xsweep(dtype, regime):
    """Twists of one regime, rounded to dtype, and their exact exponentials."""
    rng = np.random.default_rng([2616, XSWEEP_REGIMES.index(regime)])
    n = 2 * PSWEEP_N if regime == "small angles" else PSWEEP_N  # half of them for the log (θ ≥ 1e-8)
    axes = random_axes(rng, n)
    axes[: n // 10] = COORD_AXES[rng.integers(0, len(COORD_AXES), n // 10)]
    theta = {
        "uniform": lambda: rng.uniform(0.0, math.pi, n),
        "small angles": lambda: 10.0 ** np.concatenate([rng.uniform(-8, -1, n // 2), rng.uniform(-300, -8, n // 2)]),
        "near pi": lambda: math.pi - 10.0 ** rng.uniform(-16, -1, n),
        "exact pi": lambda: np.full(n, math.pi),
        "beyond pi": lambda: rng.uniform(math.pi, 10.0, n),
    }[regime]()
    v = random_axes(rng, n) * 10.0 ** rng.uniform(-3, 3, (n, 1))
    xi = np.concatenate([theta[:, None] * axes, v], axis=-1).astype(dtype)
    xi = xi[np.any(xi[:, :3] != 0, axis=-1)]  # (θ below float32's range rounds to 0: the identity, tested apart)
    return xi, oracle.twist_sweep(xi)


@pytest.mark.parametrize("path", EPATHS)
@pytest.mark.parametrize("dtype", DTYPES)
def test_psweep_transform_exp(path, dtype):
    for regime in XSWEEP_REGIMES:
        xi, (R_ref, scale, p_ref, theta, _) = _xsweep(dtype, regime)
        T = np.asarray(_pose_run(path, "transform_exp", xi))
        assert T.dtype == dtype and (T[:, 3] == [0, 0, 0, 1]).all()
        # R: for θ < 1 entry by entry relative to the size of its terms (the
        # off-diagonals ≈ ±θ r_k keep full relative accuracy), else absolute,
        # beyond π in ulp of θ/π (the rounding of θ = |ω| moves R by eps·θ).
        rel = theta < 1
        err_R = np.where(
            rel,
            oracle.sweep_err_eps(T[:, :3, :3].reshape(-1, 9), R_ref, np.maximum(scale, np.finfo(dtype).tiny), dtype),
            oracle.sweep_err_eps(T[:, :3, :3].reshape(-1, 9), R_ref, 1.0, dtype) / np.maximum(1.0, theta / math.pi),
        )
        vnorm = np.linalg.norm(xi[:, 3:].astype(np.float64), axis=-1)
        err_p = oracle.vec_sweep_err_eps(T[:, :3, 3], p_ref, vnorm, dtype)
        oracle.check("transform_exp_R", float(err_R.max()), dtype, path, regime)
        oracle.check("transform_exp_p", float(err_p.max()), dtype, path, regime)


@pytest.mark.parametrize("path", EPATHS)
@pytest.mark.parametrize("dtype", DTYPES)
def test_psweep_transform_log(path, dtype):
    # Input: the exact exp of the twists (θ ≤ π), rounded; reference: the log
    # of the rotation nearest to the rounded block, and V⁻¹ p of the rounded
    # p; at a half turn (ω, v) and (−ω, v') are both logarithms.
    for regime in XSWEEP_REGIMES[:4]:
        xi, (R_ref, _, p_ref, theta, q0) = _xsweep(np.float64, regime)
        if regime == "small angles":
            keep = theta >= 1e-8  # oracle.log_sweep's domain
            R_ref, p_ref, q0 = R_ref[keep], p_ref[keep], q0[keep]
        T = np.zeros((len(R_ref.hi), 4, 4))
        T[:, :3, :3], T[:, :3, 3], T[:, 3, 3] = R_ref.hi.reshape(-1, 3, 3), p_ref.hi, 1.0
        T = T.astype(dtype)
        Tq = T.astype(np.float64)
        out = np.asarray(_pose_run(path, "transform_log", T))
        assert out.dtype == dtype
        pnorm = np.linalg.norm(Tq[:, :3, 3], axis=-1)
        errs = []
        for sign in (1.0, -1.0):
            th, w_ref, v_ref = oracle.log_sweep(Tq, q0, sign)
            ew = oracle.vec_sweep_err_eps(out[:, :3], w_ref, th, dtype)
            errs.append((ew, oracle.vec_sweep_err_eps(out[:, 3:], v_ref, pnorm, dtype)))
        half = np.cos(th / 2) < 8 * np.finfo(dtype).eps
        first = np.maximum(*errs[0]) <= np.maximum(*errs[1])
        pick = first | ~half
        err_w = np.where(pick, errs[0][0], errs[1][0])
        err_v = np.where(pick, errs[0][1], errs[1][1])
        oracle.check("transform_log_omega", float(err_w.max()), dtype, path, regime)
        # float64 is over the budget near π (test_psweep_transform_log_v_within_budget):
        # the ratchet still holds it to today's figure
        oracle.check("transform_log_v", float(err_v.max()), dtype, path, regime, budget=dtype != np.float64)


def _log_v_worst(regime):
    """The kernel's worst v error (float64) over one regime of the log sweep,
    choosing at half turns the logarithm (±ω) the result is nearer to."""
    xi, (R_ref, _, p_ref, _, q0) = _xsweep(np.float64, regime)
    T = np.zeros((len(R_ref.hi), 4, 4))
    T[:, :3, :3], T[:, :3, 3], T[:, 3, 3] = R_ref.hi.reshape(-1, 3, 3), p_ref.hi, 1.0
    out = rk.transform_log(T)
    pnorm = np.linalg.norm(T[:, :3, 3], axis=-1)
    errs = []
    for sign in (1.0, -1.0):
        th, w, v = oracle.log_sweep(T, q0, sign)
        ew = oracle.vec_sweep_err_eps(out[:, :3], w, th, np.float64)
        errs.append((np.maximum(ew, oracle.vec_sweep_err_eps(out[:, 3:], v, pnorm, np.float64)),
                     oracle.vec_sweep_err_eps(out[:, 3:], v, pnorm, np.float64)))  # fmt: skip
    pick = (errs[0][0] <= errs[1][0]) | (np.cos(th / 2) >= 8 * np.finfo(np.float64).eps)
    return float(np.where(pick, errs[0][1], errs[1][1]).max())


@pytest.mark.xfail(
    strict=True,
    reason="transform_log's v in float64 (kernel) measures 4.41 eps of |p| at θ = π − 1e-11 (4.48 against "
    "the mpf oracle on that input), over DESIGN's 4-eps budget (_xp: 3.51); the grid of "
    "test_transform_log_oracle reached 3.70.  Left to the owner of pose.hpp (found by issue 11's sweeps).",
)
def test_psweep_transform_log_v_within_budget():
    assert _log_v_worst("near pi") <= BUDGET["transform_log_v"]


def test_sweep_references_agree_with_the_mpf_oracle():
    # The vectorised double-word references of the Euler, coordinate and
    # pose sweeps (oracle.dd_sincos, dd_atan2 and what is built on them)
    # against the 50-digit mpf oracle on a sample of every regime: to 1e-28
    # absolute (unit-scale values) or relative (scaled ones), some 5e-13 of
    # a float64 eps; the nearest rotation to its O(eps²) truncation.
    import mpmath as mp

    def close(dd, i, want, tol):
        for k, w in enumerate(want):
            got = mp.mpf(float(dd.hi[i, k])) + mp.mpf(float(dd.lo[i, k]))
            assert abs(got - w) <= tol, (i, k, got, w)

    x = np.concatenate([np.linspace(-20.0, 20.0, 41), [1e-300, 2.0**20, -1e5, math.pi, -math.pi / 2]])
    s, c = oracle.dd_sincos(x)
    y = np.concatenate([x[::-1], [-0.0]])[: len(x)]
    a = oracle.dd_atan2(y, x)
    for i in range(len(x)):
        want = [mp.sin(mp.mpf(x[i])), mp.cos(mp.mpf(x[i])), mp.atan2(mp.mpf(y[i]), mp.mpf(x[i]))]
        close(oracle._dd_stack([s, c, a]), i, want, 1e-28)
    for seq in EULER_SEQS:
        regime, ang, Rf, qf, ref = _esweep(np.float64, seq)
        for i in range(0, len(ang), 401):
            close(ref["R"], i, [e for row in oracle.matrix_from_euler(ang[i], seq) for e in row], 1e-28)
            close(ref["Rq"], i, [e for row in matrix_from_quat(qf[i]) for e in row], 1e-28)
            nearest = quat_of_nearest_rotation(Rf[i].tolist())
            tiny = 1e-6 * np.finfo(np.float64).eps
            close(ref["Rn"], i, [e for row in oracle.matrix_from_quat(nearest) for e in row], tiny)
            beta = oracle.dd_euler_middle(ref["Rn"][i : i + 1], seq)
            assert abs(mp.mpf(beta.hi[0]) + mp.mpf(beta.lo[0]) - oracle.euler_middle_angle(nearest, seq)) <= tiny
    for k, regime in enumerate(CSWEEP_INVERSE):
        p = _points(np.random.default_rng([2613, k]), regime, np.float64, 40)
        ref = oracle.coords_inverse_sweep(p)
        for i in range(len(p)):
            cyl, sph = oracle.cylindrical_from_cartesian(p[i]), oracle.spherical_from_cartesian(p[i])
            scale = mp.ldexp(1, -int(ref["k"][i]))
            radii = oracle._dd_stack([ref["r_cyl"], ref["r_sph"]])
            close(radii, i, [cyl[0] * scale, sph[0] * scale], 1e-28 * sph[0] * scale)
            if p[i, 1] != 0 or p[i, 0] > 0:  # (mpf has no −0: the sign of an azimuth of ±π is IEEE's)
                close(oracle._dd_stack([ref["azimuth"], ref["polar"]]), i, [cyl[1], sph[1]], 1e-28)
    xi, (R_ref, _, p_ref, theta, q0) = _xsweep(np.float64, "uniform")
    for i in range(0, len(xi), 397):
        (R, _), p = oracle.transform_exp(xi[i])
        close(R_ref, i, [e for row in R for e in row], 1e-28)
        close(p_ref, i, p, 1e-28 * float(np.abs(xi[i, 3:]).max()))
        T = np.eye(4)
        T[:3, :3], T[:3, 3] = R_ref.hi[i].reshape(3, 3), p_ref.hi[i]
        th, w, v = oracle.log_sweep(T[None], q0[i : i + 1])
        _, w_m, v_m = oracle.transform_log(T.tolist())
        close(w, 0, w_m, 1e-6 * np.finfo(np.float64).eps)
        close(v, 0, v_m, 1e-6 * np.finfo(np.float64).eps * float(np.abs(T[:3, 3]).max()))
    A, B, x, ref = _psweep(np.float64, "uniform")
    for i in range(0, PSWEEP_N, 397):
        scale = mp.ldexp(1, -int(ref["k"][i]))
        RA, RB = mp.matrix(A[i, :3, :3].tolist()), mp.matrix(B[i, :3, :3].tolist())
        pA, pB, xx = (mp.matrix(a.tolist()) for a in (A[i, :3, 3], B[i, :3, 3], x[i]))
        close(ref["R_mul"], i, list(RA * RB), 1e-28)
        for key, want in (("p_mul", RA * pB + pA), ("apply", RA * xx + pA), ("p_inv", -(RA.T * pA))):
            close(ref[key], i, [w * scale for w in want], 1e-28 * float(ref["s_mul"][i]))
    for kind in ("cylindrical", "spherical"):
        c = _coord_triples(np.random.default_rng(5), "uniform", np.float64, 30, True)
        ref, _, e = oracle.coords_direct_sweep(c, kind, degrees=True)
        for i in range(len(c)):
            want = getattr(oracle, f"cartesian_from_{kind}")(c[i], degrees=True)[: 2 if kind == "cylindrical" else 3]
            close(ref, i, [w * mp.ldexp(1, -int(e[i])) for w in want], 1e-28)


# -- issue 14 (mrp): modified Rodrigues parameters and quat_pow, swept --------
#
# 2000 inputs per regime (four quarters of 500: unit, scaled by 10^U(-3, 3),
# extreme norms, negated so that w < 0 and the canonical flip is taken), on
# every path of PATHS (the kernels, _xp on NumPy, array_api_strict, torch,
# JAX, Dask), each held to oracle.BUDGET and to its ratchet row.  References
# in mpmath at 50 digits from the rounded input itself (oracle.mrp_from_quat
# etc.), computed once per regime.
#
# The regimes of a rotation's angle θ (quaternion inputs):
#   uniform        θ ∈ [0, π]
#   theta=1e-8     θ near 0: p = ε/2 (relative accuracy), and the shadow set
#                  |p_s| = 4/θ, the MRP of the same rotation as θ − 2π → −2π
#   theta=tiny     θ = 10^-U(9, 150) (float32: 10^-U(5, 18)): |p_s| up to 4e150
#   pi-1e-8        |p| = tan(θ/4) → 1: the switch between the set and its shadow
#   fl(pi), w=0    |p| = 1 (within rounding, and exactly w = 0): the canonical
#                  axis decides the sign
# shadow_mrp_from_quat at θ = 0 exactly is not a regime: p_s is at infinity,
# a named ValueError (tests/test_mrp.py, tests/test_errors.py).
#
# Mutation check (run by hand, not committed): in _xp/quaternions.py's
# mrp_from_quat replace p = ε/(1 + η) by the algebraically equal ε(1 − η)/|ε|²:
#   python -m pytest -q -p no:cacheprovider tests/test_oracle.py -k "msweep_mrp_from_quat and xp-float64"
# fails theta=1e-8 by 1e17 eps (the cancellation of 1 − η), uniform by 8e4
# and pi-1e-8 on the ratchet (1.85 eps against 1.47 + 0.3).

MSWEEP_N = 500
MQ_REGIMES = ["uniform", "theta=1e-8", "theta=tiny", "pi-1e-8", "fl(pi)", "w=0"]


def _mq_thetas(regime, rng, n, dtype):
    u = rng.uniform(0.5, 2.0, n)
    if regime == "theta=tiny":
        lo, hi = (9, 150) if dtype == np.float64 else (5, 18)
        return 10.0 ** -rng.uniform(lo, hi, n)
    return {
        "uniform": rng.uniform(0.0, math.pi, n),
        "theta=1e-8": 1e-8 * u,
        "pi-1e-8": math.pi - 1e-8 * u,
        "fl(pi)": np.full(n, math.pi),
        "w=0": np.full(n, math.pi),
    }[regime]


@functools.cache
def _mq(dtype, regime):
    """2000 quaternions of the regime (see above).  The extreme quarter is
    scaled by 10^±U(200, 300) (float32: 10^±U(25, 35)), by 10^+U only for
    theta=tiny (10^-300 × 1e-150 would underflow ε to 0: the identity)."""
    rng = np.random.default_rng([1401, MQ_REGIMES.index(regime), np.dtype(dtype).itemsize])
    n = MSWEEP_N
    q = quats_from_angles(_mq_thetas(regime, rng, 4 * n, dtype), random_axes(rng, 4 * n))
    if regime == "w=0":
        q[:, 0] = 0.0
    lo, hi = (200, 300) if dtype == np.float64 else (25, 35)
    sign = np.ones(n) if regime == "theta=tiny" else rng.choice([-1.0, 1.0], n)
    scale = np.concatenate([np.ones(n), 10.0 ** rng.uniform(-3, 3, n), np.ones(n), -np.ones(n)])
    q = (q * scale[:, None]).astype(dtype)
    ext = 10.0 ** (sign * rng.uniform(lo, hi, n))
    q[2 * n : 3 * n] = (q[2 * n : 3 * n].astype(np.float64) * ext[:, None]).astype(dtype)
    return q


@functools.cache
def _mq_ref(name, dtype, regime):
    rows = [getattr(oracle, name)(r) for r in _mq(dtype, regime)]
    return oracle.mp_rows(rows), oracle.mp_norms(rows)


def _mcheck(name, path, dtype, regime, errs):
    worst = float(np.max(errs))
    oracle.check(name, worst, dtype, "kernel" if path in ("kernel", "dask") else "xp", f"{regime}, worst at {int(np.argmax(errs))}")


@pytest.mark.parametrize(("path", "dtype"), PATHS)
@pytest.mark.parametrize("regime", MQ_REGIMES)
def test_msweep_mrp_from_quat(path, dtype, regime):
    q = _mq(dtype, regime)
    p = _run(path, "mrp_from_quat", q)
    assert p.dtype == dtype
    ref, size = _mq_ref("mrp_from_quat", dtype, regime)
    # the set with |p| ≤ 1 (tan(θ/4), θ ≤ π), within the rounding of |p|
    assert np.all(np.linalg.norm(p.astype(np.float64), axis=-1) <= 1 + 4 * np.finfo(dtype).eps)
    _mcheck("mrp_from_quat", path, dtype, regime, oracle.comp_err_eps(p, ref, size, dtype))


@pytest.mark.parametrize(("path", "dtype"), PATHS)
@pytest.mark.parametrize("regime", MQ_REGIMES)
def test_msweep_shadow_mrp_from_quat(path, dtype, regime):
    q = _mq(dtype, regime)
    ps = _run(path, "shadow_mrp_from_quat", q)
    assert ps.dtype == dtype
    ref, size = _mq_ref("shadow_mrp_from_quat", dtype, regime)
    assert np.all(np.linalg.norm(ps.astype(np.float64), axis=-1) >= 1 - 4 * np.finfo(dtype).eps)  # |p_s| ≥ 1
    _mcheck("shadow_mrp_from_quat", path, dtype, regime, oracle.comp_err_eps(ps, ref, size, dtype))


# quat_pow: the angle regimes where the exponent matters (θ near 0: the
# series of _xp; near π: the shorter arc, tθ measured from the canonical q's
# θ ≤ π; w = 0: the canonical axis), times the kinds of t.
QP_REGIMES = ["uniform", "theta=1e-8", "theta=tiny", "pi-1e-8", "w=0"]
T_KINDS = ["t=0", "t=1", "t=-1", "fractional", "integer", "huge"]


def _t_values(kind, rng, n, dtype):
    if kind in ("t=0", "t=1", "t=-1"):
        return np.full(n, float(kind[2:]))
    if kind == "fractional":
        return rng.uniform(-3.0, 3.0, n)
    if kind == "integer":
        return rng.integers(-6, 7, n).astype(np.float64)
    hi = 12 if dtype == np.float64 else 7  # |t|θ up to ~1e12 (float32: 1e7)
    return rng.choice([-1.0, 1.0], n) * 10.0 ** rng.uniform(3, hi, n)


@functools.cache
def _qp(dtype, regime, kind):
    q = _mq(dtype, regime)
    rng = np.random.default_rng([1402, QP_REGIMES.index(regime), T_KINDS.index(kind)])
    t = _t_values(kind, rng, len(q), dtype).astype(dtype)
    rows = [oracle.quat_pow(a, b) for a, b in zip(q, t)]
    scale = np.array([1.0 + abs(float(b)) * float(oracle.half_angle(a)) for a, b in zip(q, t)])
    return t, oracle.mp_rows(rows), scale


# every path for the kinds of t with arithmetic of their own (fractional,
# huge); the exact kinds (0, ±1, integers) on the kernels and _xp only
QP_CASES = [
    pytest.param(k, *p.values, id=f"{k}-{p.id}")
    for k in T_KINDS
    for p in PATHS
    if k in ("fractional", "huge") or p.values[0] in ("kernel", "xp")
]


@pytest.mark.parametrize(("kind", "path", "dtype"), QP_CASES)
@pytest.mark.parametrize("regime", QP_REGIMES)
def test_msweep_quat_pow(path, dtype, regime, kind):
    q = _mq(dtype, regime)
    t, ref, scale = _qp(dtype, regime, kind)
    out = _run(path, "quat_pow", q, t)
    assert out.dtype == dtype
    if kind == "t=0":  # exactly the identity, whatever q
        assert np.array_equal(out, np.broadcast_to(np.array([1, 0, 0, 0], dtype), out.shape))
    _mcheck("quat_pow", path, dtype, f"{regime}, {kind}", oracle.comp_err_eps(out, ref, scale, dtype))


# quat_from_mrp: the norms of p, |p| = tan(θ/4) for θ ∈ [0, 2π) (|p| > 1 is the
# shadow set, θ > π; |p| → ∞ as θ → 2π, the singularity of the set).
MP_REGIMES = ["uniform", "tiny", "|p|=1+-1e-8", "|p|=1", "huge"]


@functools.cache
def _mp(dtype, regime):
    rng = np.random.default_rng([1403, MP_REGIMES.index(regime), np.dtype(dtype).itemsize])
    n = 4 * MSWEEP_N
    u = rng.uniform(0.5, 2.0, n)
    lo, hi = (200, 300) if dtype == np.float64 else (25, 35)
    norm = {
        "uniform": np.tan(rng.uniform(0.0, 2 * math.pi * (1 - 1e-6), n) / 4),  # both sets
        "tiny": np.concatenate([1e-8 * u[: n // 2], 10.0 ** -rng.uniform(lo, hi, n - n // 2)]),  # θ near 0
        "|p|=1+-1e-8": 1.0 + 1e-8 * u * rng.choice([-1.0, 1.0], n),  # the switch to the shadow set
        "|p|=1": np.ones(n),  # half turns: w = 0 within rounding
        "huge": np.concatenate([1e8 * u[: n // 2], 10.0 ** rng.uniform(lo, hi, n - n // 2)]),  # θ near 2π
    }[regime]
    p = (norm[:, None] * random_axes(rng, n)).astype(dtype)
    ref = [oracle.quat_from_mrp(r) for r in p]
    # Where |w| is within rounding of 0 (|p| within rounding of 1) the
    # canonical sign is a cut: q and −q are both within rounding of canonical.
    cut = np.array([abs(float(r[0])) <= 4 * np.finfo(dtype).eps for r in ref])
    return p, oracle.mp_rows(ref), cut


@pytest.mark.parametrize(("path", "dtype"), PATHS)
@pytest.mark.parametrize("regime", MP_REGIMES)
def test_msweep_quat_from_mrp(path, dtype, regime):
    p, ref, cut = _mp(dtype, regime)
    q = _run(path, "quat_from_mrp", p)
    assert q.dtype == dtype
    errs = oracle.comp_err_eps(q, ref, 1.0, dtype)
    flip = oracle.comp_err_eps(-q.astype(np.float64), ref, 1.0, dtype)
    _mcheck("quat_from_mrp", path, dtype, regime, np.where(cut, np.minimum(errs, flip), errs))


def test_msweep_reference_agrees_with_the_mpf_oracle():
    """The sweeps' double-word rows against the mpf values they came from
    (the conversion, not the maths): hi + lo within 2^-100 relative."""
    q = _mq(np.float64, "uniform")[:20]
    rows = [oracle.mrp_from_quat(r) for r in q]
    dd = oracle.mp_rows(rows)
    for i, r in enumerate(rows):
        for j, c in enumerate(r):
            assert abs(oracle.mp.mpf(dd.hi[i, j]) + oracle.mp.mpf(dd.lo[i, j]) - c) <= abs(c) * 2.0**-100
