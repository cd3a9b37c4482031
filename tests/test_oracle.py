"""rigidkit against mpmath at 50 digits, in every regime, for float64 and
float32, with the budgets of oracle.BUDGET."""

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
    print(f"transform_exp {np.dtype(dtype).name}: R {worst_R:.2f} eps, p {worst_p:.2f} eps of |v|")
    assert worst_R <= BUDGET["transform_exp_R"], worst_R
    assert worst_p <= BUDGET["transform_exp_p"], worst_p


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
    print(f"transform_log {np.dtype(dtype).name}: omega {worst_w:.2f} eps of theta, v {worst_v:.2f} eps of |p|")
    assert worst_w <= BUDGET["transform_log_omega"], worst_w
    assert worst_v <= BUDGET["transform_log_v"], worst_v
    assert (np.linalg.norm(xi[:, :3].astype(np.float64), axis=-1) <= np.float64(dtype(math.pi)) * (1 + 2 * np.finfo(dtype).eps)).all()


def _exact_transform(xi):
    (R, _), p = oracle.transform_exp(xi)
    return [[*R[i], p[i]] for i in range(3)] + [[0, 0, 0, 1]]
