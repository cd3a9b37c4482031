"""Axis-angle and rotation vectors: the lecture's direct and inverse problems,
the properties of R(θ, r), the whole solution sets, and the mpmath oracle in
every regime (θ = 10⁻ᵏ and 0, θ = π − 10⁻ᵏ and π, about random axes,
coordinate axes and axes with zero components; rotation vectors of tiny and
huge norm)."""

from __future__ import annotations

import functools
import math

import mpmath as mp
import numpy as np
import pytest

import oracle
import rigidkit as rk
from rigidkit import Status
from strategies import COORD_AXES, ZERO_COMPONENT_AXES, random_axes

EPS = {np.float64: float(np.finfo(np.float64).eps), np.float32: float(np.finfo(np.float32).eps)}
K = np.arange(1, 16)
ANGLES = np.concatenate([[0.0], 10.0**-K, math.pi - 10.0**-K, [math.pi, 1.0, 2.0, 0.5]])
AXES = np.concatenate([random_axes(np.random.default_rng(3), 4), COORD_AXES, ZERO_COMPONENT_AXES])
GRID = [(t, a) for t in ANGLES for a in AXES]
DTYPES = [np.float64, np.float32]


def _exact_matrix(theta, axis):
    R, scale = oracle.matrix_from_axis_angle(theta, axis)
    return R, scale


@pytest.mark.parametrize("dtype", DTYPES)
def test_matrix_from_axis_angle_oracle(dtype):
    # Entry by entry, relative to the size of the entry's terms: near θ = 0
    # the off-diagonal entries ≈ ±r_k θ keep their full relative accuracy.
    theta = np.array([t for t, _ in GRID], dtype=dtype)
    axis = np.array([a for _, a in GRID], dtype=dtype)
    R = rk.matrix_from_axis_angle(theta, axis)
    assert R.dtype == dtype
    worst = max(
        oracle.rel_err_entries_eps(R[i], *_exact_matrix(theta[i], axis[i]), dtype) for i in range(len(GRID))
    )
    assert worst <= oracle.BUDGET["matrix_from_axis_angle"], worst


def _near_half_turn(theta_ref, dtype):
    return math.cos(float(theta_ref) / 2) < 8 * EPS[dtype]


@pytest.mark.parametrize("dtype", DTYPES)
def test_axis_angle_from_matrix_oracle(dtype):
    # Input: the exact R(θ, r) rounded to the dtype.  Reference: the angle
    # and axis of the rotation nearest to that rounded matrix.
    Rs = np.array([np.array(_exact_matrix(t, a)[0], dtype=np.float64) for t, a in GRID]).astype(dtype)
    angle, axis = rk.axis_angle_from_matrix(Rs)
    eps = EPS[dtype]
    worst_angle = worst_axis = 0.0
    for i in range(len(Rs)):
        t_ref, r_ref = oracle.axis_angle_of_quat(oracle.quat_of_nearest_rotation(Rs[i]))
        if t_ref == 0:
            assert angle[i] == 0 and not axis[i].any()
            continue
        # relative for small θ; near π this is the absolute error over π
        worst_angle = max(worst_angle, float(abs(mp.mpf(float(angle[i])) - t_ref) / (t_ref * eps)))
        err = oracle.abs_err_eps(axis[i], r_ref, dtype)
        if _near_half_turn(t_ref, dtype):  # at θ = π, r and −r are both the answer
            err = min(err, oracle.abs_err_eps(-axis[i], r_ref, dtype))
        worst_axis = max(worst_axis, err)
    assert worst_angle <= oracle.BUDGET["axis_angle_angle"], worst_angle
    assert worst_axis <= oracle.BUDGET["axis_angle_axis"], worst_axis
    assert ((angle >= 0) & (angle <= np.float32(math.pi) if dtype == np.float32 else angle <= math.pi)).all()


@pytest.mark.parametrize("dtype", DTYPES)
def test_rotvec_from_matrix_and_quat_oracle(dtype):
    qs = oracle_quats = [oracle.canonical(oracle.quat_unit(np.concatenate([[math.cos(t / 2)], math.sin(t / 2) * a]))) for t, a in GRID]
    q = np.array([[float(c) for c in x] for x in oracle_quats], dtype=dtype)
    Rs = np.array([np.array(oracle.matrix_from_quat(x), dtype=np.float64) for x in qs]).astype(dtype)
    eps = EPS[dtype]
    for name, got, refs in [
        ("from quat", rk.rotvec_from_quat(q), [oracle.axis_angle_of_quat(x) for x in q]),
        ("from matrix", rk.rotvec_from_matrix(Rs), [oracle.axis_angle_of_quat(oracle.quat_of_nearest_rotation(R)) for R in Rs]),
    ]:
        worst = 0.0
        for g, (t, r) in zip(got, refs):
            if t == 0:
                assert not g.any(), name
                continue
            ref = [t * c for c in r]
            d = [mp.mpf(float(a)) - b for a, b in zip(g, ref)]
            err = mp.sqrt(sum(x * x for x in d)) / (t * eps)
            if _near_half_turn(t, dtype):
                d = [mp.mpf(float(-a)) - b for a, b in zip(g, ref)]
                err = min(err, mp.sqrt(sum(x * x for x in d)) / (t * eps))
            worst = max(worst, float(err))
        assert worst <= oracle.BUDGET["rotvec"], (name, worst)


@pytest.mark.parametrize("exponent", [-300, -200, -100, -50, -20])
def test_tiny_rotation_vectors_keep_relative_accuracy(exponent):
    rng = np.random.default_rng(exponent + 400)
    v = random_axes(rng, 8) * 10.0**exponent
    R = rk.matrix_from_rotvec(v)
    q = rk.quat_from_rotvec(v)
    for i in range(len(v)):
        t = float(np.linalg.norm(v[i] / 10.0**exponent)) * 10.0**exponent
        # Off-diagonal entries ≈ ±v_k: relative to the size of their terms.
        ref, scale = oracle.matrix_from_axis_angle(mp.sqrt(sum(mp.mpf(float(c)) ** 2 for c in v[i])), v[i])
        assert oracle.rel_err_entries_eps(R[i], ref, scale, np.float64) <= oracle.BUDGET["rotvec"]
        # q ≈ (1, v/2): every component to 4 eps relative.
        for k in range(3):
            assert abs(q[i, k + 1] - v[i, k] / 2) <= 4 * EPS[np.float64] * abs(v[i, k] / 2) + 0.0
        assert t > 0
    back = rk.rotvec_from_quat(q)
    assert (np.abs(back - v) <= 4 * EPS[np.float64] * np.abs(v).max(axis=-1, keepdims=True)).all()
    back = rk.rotvec_from_matrix(R)
    assert (np.abs(back - v) <= 4 * EPS[np.float64] * np.abs(v).max(axis=-1, keepdims=True)).all()


@pytest.mark.parametrize("norm", [10.0, 1e3, 1e5, 1e8, 1e160])
def test_huge_rotation_vectors(norm):
    # The angle |v| of a double vector is a double only to within an ulp of
    # itself (eps·|v|, far more than 2π at 1e160), so what can be asked is
    # that R be the exact R(θ̂, v/|v|) for a double θ̂ within one ulp of the
    # exact |v|, with the budget's absolute error on its entries (≤ 1), as at
    # unit norm: nothing scaled by |v|.  No overflow at 1e160.
    v = random_axes(np.random.default_rng(int(math.log10(norm))), 6) * norm
    R = rk.matrix_from_rotvec(v)
    assert rk.is_rotation(R).all()
    q = rk.quat_from_rotvec(v)
    for i in range(len(v)):
        theta = float(mp.sqrt(sum(mp.mpf(float(c)) ** 2 for c in v[i])))
        errs = []
        for t in (np.nextafter(theta, 0.0), theta, np.nextafter(theta, np.inf)):
            with mp.workdps(mp.mp.dps + 170):  # cos and sin of t to 50 digits after its ~160 integer digits
                ref, _ = oracle.matrix_from_axis_angle(mp.mpf(float(t)), v[i])
                errs.append(max(abs(mp.mpf(float(R[i].flat[k])) - ref[k // 3][k % 3]) for k in range(9)))
        assert min(errs) <= oracle.BUDGET["rotvec"] * EPS[np.float64], [float(e / EPS[np.float64]) for e in errs]
        assert abs(np.linalg.norm(q[i]) - 1) <= 2 * EPS[np.float64]
    assert (q[:, 0] >= 0).all()


# -- the lecture's homework and the solution sets ---------------------------------


def test_homework_half_turn():
    s = 1 / math.sqrt(2)
    R = np.array([[-1.0, 0, 0], [0, -s, -s], [0, -s, s]])
    sol = rk.axis_angle_solutions(R)
    assert sol.status == Status.HALF_TURN
    np.testing.assert_array_equal(sol.angle, [math.pi, math.pi])
    r = np.array([0.0, math.sin(math.pi / 8), -math.cos(math.pi / 8)])
    # r is ±(0, sin π/8, −cos π/8); its zero component is exactly zero.
    assert sol.axis[0, 0] == 0 and sol.axis[1, 0] == 0
    np.testing.assert_allclose(sol.axis[0], r, rtol=0, atol=4 * EPS[np.float64])
    np.testing.assert_array_equal(sol.axis[1], 0.0 - sol.axis[0])
    for i in range(2):  # both solutions rebuild R
        np.testing.assert_allclose(rk.matrix_from_axis_angle(sol.angle[i], sol.axis[i]), R, rtol=0, atol=4 * EPS[np.float64])
    # The relative signs follow r_x r_y = R₁₂/2, r_x r_z = R₁₃/2, r_y r_z = R₂₃/2.
    ry, rz = sol.axis[0, 1], sol.axis[0, 2]
    assert math.isclose(ry * rz, R[1, 2] / 2, rel_tol=4 * EPS[np.float64])


@pytest.mark.parametrize("theta", [1e-12, 0.3, 2.0, math.pi - 1e-6])
def test_regular_solutions_rebuild_the_matrix(theta):
    axes = AXES
    R = rk.matrix_from_axis_angle(theta, axes)
    sol = rk.axis_angle_solutions(R)
    assert (sol.status == Status.REGULAR).all()
    np.testing.assert_array_equal(sol.angle[:, 1], -sol.angle[:, 0])  # (θ, r) and (−θ, −r)
    np.testing.assert_array_equal(sol.axis[:, 1], 0.0 - sol.axis[:, 0])
    for i in range(2):
        back = rk.matrix_from_axis_angle(sol.angle[:, i], sol.axis[:, i])
        assert np.abs(back - R).max() <= 8 * EPS[np.float64]  # two conversions of ≤ 4 eps each


def test_identity_has_no_axis():
    sol = rk.axis_angle_solutions(np.eye(3))
    assert sol.status == Status.AXIS_UNDEFINED
    assert not sol.angle.any() and not sol.axis.any()
    angle, axis = rk.axis_angle_from_matrix(np.eye(3))
    assert angle == 0 and not axis.any()
    np.testing.assert_array_equal(rk.matrix_from_axis_angle(angle, axis), np.eye(3))  # the round trip works
    np.testing.assert_array_equal(rk.rotvec_from_matrix(np.eye(3)), 0)


def test_statuses_in_a_batch():
    R = np.stack([np.eye(3), rk.rotx(math.pi), rk.rotx(0.5), rk.roty(math.pi - 1e-3)])
    np.testing.assert_array_equal(
        rk.axis_angle_solutions(R).status, [Status.AXIS_UNDEFINED, Status.HALF_TURN, Status.REGULAR, Status.REGULAR]
    )
    assert rk.axis_angle_solutions(R.astype(np.float32)).status.dtype == np.int8


def test_half_turn_threshold_scales_with_dtype():
    # A half turn is declared where cos(θ/2) ≤ eps of the dtype (θ ≥ π − 2 eps):
    # one float32 eps from π is a half turn in float32, not in float64.
    theta = math.pi - EPS[np.float32]
    R = rk.matrix_from_axis_angle(theta, [0.0, 0.6, 0.8])
    assert rk.axis_angle_solutions(R).status == Status.REGULAR
    assert rk.axis_angle_solutions(R.astype(np.float32)).status == Status.HALF_TURN


# -- properties of R(θ, r) ----------------------------------------------------------


@pytest.mark.parametrize("theta", [0.0, 1e-8, 0.4, 2.5, math.pi - 1e-8, math.pi])
def test_properties_of_R(theta):
    eps = EPS[np.float64]
    for r in AXES:
        R = rk.matrix_from_axis_angle(theta, r)
        np.testing.assert_allclose(R @ r, r, rtol=0, atol=4 * eps)  # r is the invariant axis
        assert abs(np.trace(R) - (1 + 2 * math.cos(theta))) <= 8 * eps  # tr R = 1 + 2 cos θ
        np.testing.assert_array_equal(rk.matrix_from_axis_angle(-theta, -r), R)  # R(θ, r) = R(−θ, −r)
        np.testing.assert_allclose(rk.matrix_from_axis_angle(-theta, r).T, R, rtol=0, atol=4 * eps)  # = Rᵀ(−θ, r)
        lam = np.linalg.eigvals(R)  # eigenvalues 1 and e^{±iθ}
        want = np.array([1, np.exp(1j * theta), np.exp(-1j * theta)])
        # R is orthogonal to a few eps, so normal: its eigenvalues move by about
        # ‖R − R_exact‖₂ (Bauer–Fike, unitary eigenvectors), even the repeated
        # ones at θ = 0, plus LAPACK's own backward error (measured: 9 eps)
        assert all(np.abs(lam - w).min() <= 16 * eps for w in want)
        assert abs(np.linalg.det(R) - 1) <= 8 * eps
        v = np.array([0.3, -2.0, 1.5])
        np.testing.assert_allclose(rk.axis_angle_apply(theta, r, v), R @ v, rtol=0, atol=8 * eps * np.linalg.norm(v))
    np.testing.assert_allclose(rk.matrix_from_axis_angle(theta, [0, 0, 1.0]), rk.rotz(theta), rtol=0, atol=2 * eps)


def test_construction_through_a_frame():
    # R(θ, r) = C R_z(θ) Cᵀ with C = [n s r], n × s = r.
    r = np.array([1.0, 2.0, 2.0]) / 3
    n = np.array([2.0, -1.0, 0.0]) / math.sqrt(5)
    s = np.cross(r, n)
    C = np.stack([n, s, r], axis=-1)
    assert rk.is_rotation(C)
    for theta in [0.1, 1.7, -2.9]:
        np.testing.assert_allclose(C @ rk.rotz(theta) @ C.T, rk.matrix_from_axis_angle(theta, r), rtol=0, atol=8 * EPS[np.float64])


def test_quaternion_and_axis_angle_agree():
    for theta, axis in GRID[::7]:
        q = rk.quat_from_axis_angle(theta, axis)
        angle, r = rk.axis_angle_from_quat(q)
        R = rk.matrix_from_axis_angle(angle, r)
        np.testing.assert_allclose(R, rk.matrix_from_quat(q), rtol=0, atol=8 * EPS[np.float64])
        np.testing.assert_allclose(rk.quat_from_rotvec(rk.rotvec_from_quat(q)), rk.quat_canonical(q), rtol=0, atol=8 * EPS[np.float64])


def test_bad_input():
    with pytest.raises(ValueError, match="zero length"):
        rk.matrix_from_axis_angle(0.5, [0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="NaN or inf"):
        rk.matrix_from_rotvec([np.nan, 0.0, 0.0])
    with pytest.raises(ValueError, match="not a rotation"):
        rk.axis_angle_from_matrix(np.full((3, 3), 0.5))
    with pytest.raises(ValueError, match="det"):
        rk.axis_angle_solutions(np.diag([1.0, 1.0, -1.0]))
    with pytest.raises(ValueError, match="zero"):
        rk.rotvec_from_quat([0.0, 0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="overflow"):
        rk.matrix_from_rotvec([1.5e308, 1.5e308, 0.0])


@pytest.mark.parametrize("dtype", DTYPES)
def test_axis_angle_apply_oracle(dtype):
    # Rodrigues' formula against the exact R(θ, r) v, relative to |v|.
    rng = np.random.default_rng(17)
    theta = np.array([t for t, _ in GRID], dtype=dtype)
    axis = np.array([a for _, a in GRID], dtype=dtype)
    v = (rng.standard_normal((len(GRID), 3)) * 10.0 ** rng.integers(-3, 4, (len(GRID), 1))).astype(dtype)
    out = rk.axis_angle_apply(theta, axis, v)
    eps = mp.mpf(EPS[dtype])
    worst = 0.0
    for i in range(len(GRID)):
        R, _ = oracle.matrix_from_axis_angle(theta[i], axis[i])
        vv = [mp.mpf(float(c)) for c in v[i]]
        ref = [sum(R[j][k] * vv[k] for k in range(3)) for j in range(3)]
        n = mp.sqrt(sum(c * c for c in vv))
        worst = max(worst, float(max(abs(mp.mpf(float(out[i, j])) - ref[j]) for j in range(3)) / (n * eps)))
    assert worst <= oracle.BUDGET["axis_angle_apply"], worst


# -- broad sweeps: thousands of random axes per regime -------------------------
#
# The grid above has 4 random axes, too few to reach the worst roundings: the
# entries of R(θ, r) near θ = π were 6.6 eps off with a formula that passed it.
# Here 2000 inputs per regime (1000 unit axes, 1000 of norm 10^U(-3, 3)),
# against references computed once per session (oracle.axis_angle_sweep:
# mpmath's sines and cosines, double-word algebra).

SWEEP_N = 1000  # axes of each kind per regime
SWEEP_REGIMES = ["uniform", "theta=1e-8", "pi-1e-4", "pi-1e-8", "fl(pi)"]


def _sweep_angles(regime, rng, n):
    u = rng.uniform(0.5, 2.0, n)
    return {
        "uniform": rng.uniform(0.0, math.pi, n),
        "theta=1e-8": 1e-8 * u,
        "pi-1e-4": math.pi - 1e-4 * u,
        "pi-1e-8": math.pi - 1e-8 * u,
        "fl(pi)": np.full(n, math.pi),
    }[regime]


@functools.cache
def _sweep(dtype, regime):
    """(inputs, references) of one regime, for dtype (a NumPy type)."""
    rng = np.random.default_rng([2026, SWEEP_REGIMES.index(regime)])
    n = SWEEP_N
    theta = np.concatenate([_sweep_angles(regime, rng, n)] * 2).astype(dtype)
    u = random_axes(rng, 2 * n)
    axis = np.concatenate([u[:n], u[n:] * 10.0 ** rng.uniform(-3, 3, (n, 1))]).astype(dtype)
    v = (rng.standard_normal((2 * n, 3)) * 10.0 ** rng.integers(-3, 4, (2 * n, 1))).astype(dtype)
    rotvec = (theta.astype(np.float64)[:, None] * u).astype(dtype)
    # quaternions of (θ, u), unit and scaled by 10^U(-3, 3)
    h = 0.5 * theta.astype(np.float64)
    quat = np.concatenate([np.cos(h)[:, None], np.sin(h)[:, None] * u], axis=-1)
    quat = (quat * np.concatenate([np.ones((n, 1)), 10.0 ** rng.uniform(-3, 3, (n, 1))])).astype(dtype)
    inputs = dict(theta=theta, axis=axis, v=v, rotvec=rotvec, quat=quat)
    return inputs, oracle.axis_angle_sweep(theta, axis, v, rotvec, quat)


def _sweep_check(name, dtype, regime, errs, path="kernel"):
    # the budget and the ratchet of today's worst (oracle.check, oracle.RATCHET)
    oracle.check(name, float(errs.max()), dtype, path, f"{regime}, worst at input {int(errs.argmax())}")


# Each sweep on the compiled kernels and on rigidkit._xp on NumPy arrays (the
# code torch, JAX and Array API users run), each held to the oracle and to
# its own ratchet.
SWEEP_PATHS = ["kernel", "xp"]


def _fn(path, name):
    if path == "kernel":
        return getattr(rk, name)
    from rigidkit import _xp

    in_quaternions = name.startswith("quat_from_axis") or name == "matrix_from_quat"
    return getattr(_xp.quaternions if in_quaternions else _xp.axis_angle, name)


@pytest.mark.parametrize("path", SWEEP_PATHS)
@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("regime", SWEEP_REGIMES)
def test_sweep_matrix_from_axis_angle(path, dtype, regime):
    inp, ref = _sweep(dtype, regime)
    R = _fn(path, "matrix_from_axis_angle")(inp["theta"], inp["axis"])
    assert R.dtype == dtype
    # entry by entry relative to the size of its terms (as the grid test)
    errs = oracle.sweep_err_eps(R, ref["R"], ref["R_scale"], dtype)
    _sweep_check("matrix_from_axis_angle", dtype, regime, errs, path)


@pytest.mark.parametrize("path", SWEEP_PATHS)
@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("regime", SWEEP_REGIMES)
def test_sweep_axis_angle_apply(path, dtype, regime):
    inp, ref = _sweep(dtype, regime)
    out = _fn(path, "axis_angle_apply")(inp["theta"], inp["axis"], inp["v"])
    assert out.dtype == dtype
    nv = np.linalg.norm(inp["v"].astype(np.float64), axis=-1, keepdims=True)
    _sweep_check("axis_angle_apply", dtype, regime, oracle.sweep_err_eps(out, ref["Rv"], nv, dtype), path)


@pytest.mark.parametrize("path", SWEEP_PATHS)
@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("regime", SWEEP_REGIMES)
def test_sweep_quat_from_axis_angle(path, dtype, regime):
    inp, ref = _sweep(dtype, regime)
    q = _fn(path, "quat_from_axis_angle")(inp["theta"], inp["axis"])
    assert q.dtype == dtype
    _sweep_check("quat_from_axis_angle", dtype, regime, oracle.sweep_err_eps(q, ref["q"], 1.0, dtype), path)


@pytest.mark.parametrize("path", SWEEP_PATHS)
@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("regime", SWEEP_REGIMES)
def test_sweep_matrix_from_rotvec(path, dtype, regime):
    inp, ref = _sweep(dtype, regime)
    R = _fn(path, "matrix_from_rotvec")(inp["rotvec"])
    assert R.dtype == dtype
    # Relative to the size of the terms below θ = 1; beyond absolute: the
    # rounding of θ = |v| (half an ulp, correctly rounded) moves an entry by
    # up to |dR/dθ| · ulp(θ)/2 ≈ eps whatever the size of its terms.
    scale = np.where(ref["Rr_theta"][:, None] < 1, ref["Rr_scale"], 1.0)
    _sweep_check("rotvec", dtype, regime, oracle.sweep_err_eps(R, ref["Rr"], scale, dtype), path)


@pytest.mark.parametrize("path", SWEEP_PATHS)
@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("regime", SWEEP_REGIMES)
def test_sweep_quat_from_rotvec(path, dtype, regime):
    inp, ref = _sweep(dtype, regime)
    q = _fn(path, "quat_from_rotvec")(inp["rotvec"])
    assert q.dtype == dtype
    errs = oracle.sweep_err_eps(q, ref["qr"], 1.0, dtype)
    # |v| rounded beyond π (θ = fl(π) in float32) is a canonical-sign cut: q
    # and −q are then both within rounding of canonical.
    flip = oracle.sweep_err_eps(-q, ref["qr"], 1.0, dtype)
    cut = np.abs(ref["qr"].hi[:, 0]) <= 4 * np.finfo(dtype).eps
    _sweep_check("quat_from_rotvec", dtype, regime, np.where(cut, np.minimum(errs, flip), errs), path)


@pytest.mark.parametrize("path", SWEEP_PATHS)
@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("regime", SWEEP_REGIMES)
def test_sweep_matrix_from_quat(path, dtype, regime):
    inp, ref = _sweep(dtype, regime)
    R = _fn(path, "matrix_from_quat")(inp["quat"])
    assert R.dtype == dtype
    _sweep_check("matrix_from_quat", dtype, regime, oracle.sweep_err_eps(R, ref["Rq"], 1.0, dtype), path)


def test_sweep_reference_agrees_with_the_mpf_oracle():
    # The double-word references against the 50-digit mpf oracle, on a sample
    # of each regime: to far below an eps.
    for regime in SWEEP_REGIMES:
        inp, ref = _sweep(np.float64, regime)
        for i in range(0, 2 * SWEEP_N, 97):
            R, _ = oracle.matrix_from_axis_angle(inp["theta"][i], inp["axis"][i])
            Rq = oracle.matrix_from_quat(inp["quat"][i])
            for k in range(9):
                for dd, exact in ((ref["R"], R[k // 3][k % 3]), (ref["Rq"], Rq[k // 3][k % 3])):
                    assert abs(mp.mpf(dd.hi[i, k]) + mp.mpf(dd.lo[i, k]) - exact) < 1e-28, (regime, i, k)
