"""Davenport angles (rigidkit.davenport): the mpmath oracle in every regime
(random angles, near the lock, at the lock, both solutions, axes with a1 · a3
anywhere in [−1, 1]), agreement with the Euler functions on the coordinate
axes (12 sequences × 2 orders), with scipy away from the lock, the errors,
float32, and the objects.

The truth is computed in mpmath (50 digits) from the float inputs: the axes
normalised exactly, R(a, t) = cos t I + sin t [a]× + (1 − cos t) a aᵀ.
Budgets are in eps of the dtype, absolute (matrix entries, quaternion
components and angles are unit-scale).  The direct problem is three
elementary rotations (each within about an eps) and two products (each
entry a sum of three products of unit-scale terms, within 1.5 eps): 4 eps,
the budget of the Euler direct problem (tests/oracle.py).  Each inverse
function is an Euler function (its rebuild within 4 eps: tests/oracle.py's
budget, whose ratchet measures 1.2 to 2.4) applied to Cᵀ R M, two products
with constant matrices, each moving an entry by at most about an eps: 6
eps.  The measured maxima are printed by ``-s``.  For the coordinate axes
the frame change is exact and the Euler functions agree with these within 4
eps (two different roundings of the same formulas: the direct problem
through axis-angle matrices).
"""

from __future__ import annotations

import itertools
import math
import zlib

import mpmath as mp
import numpy as np
import pytest

import rigidkit as rk
from rigidkit import Rotation, Status

mp.mp.dps = 50

# Budgets in eps (see the module docstring).
BUDGET = {  # the largest measured (150 × 36 samples per regime): 2.7, 1.3, 5.0, 3.1
    "matrix": 4,  # entries of matrix_from_davenport against the exact R(angles)
    "quat": 4,  # components of quat_from_davenport against the exact canonical q(angles)
    "rebuild": 6,  # entries of the exact R(angles found) against the exact R the input was rounded from
    "middle": 6,  # the middle angle against the exact one of the input's rotation
}
EULER_AGREE = 4  # Davenport on the coordinate axes against the Euler functions

RNG = np.random.default_rng(20261217)


def _seed(key):
    """A seed of the test's parameters, the same in every process (hash() of a str is salted)."""
    return zlib.crc32(repr(key).encode())


# -- the mpmath truth -----------------------------------------------------------


def _mp_unit(v):
    v = [mp.mpf(float(x)) for x in v]
    n = mp.sqrt(sum(x * x for x in v))
    return [x / n for x in v]


def _mp_rot(a, t):
    c, s = mp.cos(t), mp.sin(t)
    K = mp.matrix([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    A = mp.matrix([[a[i] * a[j] for j in range(3)] for i in range(3)])
    return c * mp.eye(3) + s * K + (1 - c) * A


def _mp_angle(t, degrees):
    t = mp.mpf(float(t))
    return t * mp.pi / 180 if degrees else t


def mp_matrix(angles, axes, order, degrees=False):
    """Exact R of Davenport angles (one element), an mpmath matrix."""
    ax = [_mp_unit(a) for a in np.asarray(axes, dtype=np.float64)]
    Rs = [_mp_rot(ax[i], _mp_angle(angles[i], degrees)) for i in range(3)]
    return Rs[0] * Rs[1] * Rs[2] if order == "intrinsic" else Rs[2] * Rs[1] * Rs[0]


def mp_quat(angles, axes, order, degrees=False):
    """Exact canonical quaternion (w ≥ 0) of Davenport angles."""
    ax = [_mp_unit(a) for a in np.asarray(axes, dtype=np.float64)]

    def q(a, t):
        h = _mp_angle(t, degrees) / 2
        return [mp.cos(h)] + [mp.sin(h) * c for c in a]

    def mul(p, r):
        w1, x1, y1, z1 = p
        w2, x2, y2, z2 = r
        return [
            w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
            w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
            w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
            w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
        ]

    qs = [q(ax[i], angles[i]) for i in range(3)]
    out = mul(mul(qs[0], qs[1]), qs[2]) if order == "intrinsic" else mul(mul(qs[2], qs[1]), qs[0])
    return out if out[0] >= 0 else [-c for c in out]


def mp_frame(axes, order):
    """(C, λ, s) exactly: C = [b1 | b2 | b1 × b2] (b2 flipped where
    λ < 0), λ ≥ 0, s = ±1 (the module docstring of rigidkit.davenport)."""
    ax = [_mp_unit(a) for a in np.asarray(axes, dtype=np.float64)]
    b1, b2, b3 = (ax[2], ax[1], ax[0]) if order == "extrinsic" else ax
    c = [b1[1] * b2[2] - b1[2] * b2[1], b1[2] * b2[0] - b1[0] * b2[2], b1[0] * b2[1] - b1[1] * b2[0]]
    cl = sum(x * y for x, y in zip(b1, b3))
    sl = -sum(x * y for x, y in zip(c, b3))
    if abs(sl) <= 8 * 2.0**-52:  # a3 = ±a1 to rounding: λ = 0 or π (rigidkit.davenport._SNAP)
        cl, sl = mp.sign(cl), mp.mpf(0)
    s = 1
    if sl < 0:
        b2, c, sl, s = [-x for x in b2], [-x for x in c], -sl, -1
    C = mp.matrix([[b1[i], b2[i], c[i]] for i in range(3)])
    return C, mp.atan2(sl, cl), s


def mp_middle(R, axes, order):
    """The exact middle angle of the rotation R (mpmath matrix) in the
    canonical range: s (β − λ), β ∈ [0, π] the middle angle of Cᵀ R C R_y(λ) in "XYX"."""
    C, lam, s = mp_frame(axes, order)
    Ry = mp.matrix([[mp.cos(lam), 0, mp.sin(lam)], [0, 1, 0], [-mp.sin(lam), 0, mp.cos(lam)]])
    Rp = C.T * R * C * Ry
    beta = mp.atan2(mp.sqrt(Rp[0, 1] ** 2 + Rp[0, 2] ** 2), Rp[0, 0])
    return s * (beta - lam), lam, s


def _err(got, ref, dtype):
    eps = mp.mpf(float(np.finfo(dtype).eps))
    return float(max(abs(mp.mpf(float(g)) - r) for g, r in zip(np.ravel(got), ref)) / eps)


def _flat(M):
    return [M[i, j] for i in range(3) for j in range(3)]


def _round(M, dtype=np.float64):
    return np.array([[float(M[i, j]) for j in range(3)] for i in range(3)]).astype(dtype)


# -- axes ----------------------------------------------------------------------


def _orthonormal_pair(rng):
    a1 = rng.normal(size=3)
    a1 /= np.linalg.norm(a1)
    a2 = np.cross(a1, rng.normal(size=3))
    return a1, a2 / np.linalg.norm(a2)


def axes_with(lam, rng, scale=1.0):
    """Rows a1, a2, a3 with a1 ⟂ a2 (to rounding) and a3 = cos λ a1 + sin λ a1 × a2."""
    a1, a2 = _orthonormal_pair(rng)
    a3 = math.cos(lam) * a1 + math.sin(lam) * np.cross(a1, a2)
    return np.array([a1, a2, a3]) * scale


E = np.eye(3)
COORD = {"zyx": np.array([E[2], E[1], E[0]]), "zxz": np.array([E[2], E[0], E[2]]), "xyz": E.copy()}
AXES = {
    **{f"coord-{k}": v for k, v in COORD.items()},
    "lam0": axes_with(0.0, RNG),  # a3 = a1: a proper sequence about tilted axes
    "lam=pi/2": axes_with(math.pi / 2, RNG),
    "lam=-pi/2": axes_with(-math.pi / 2, RNG),
    "lam=pi": axes_with(math.pi, RNG),  # a3 = −a1
    "lam=1e-3": axes_with(1e-3, RNG),
    "lam=0.7": axes_with(0.7, RNG),
    "lam=-2.5": axes_with(-2.5, RNG),
    "lam=3.1": axes_with(3.1, RNG),
    "unnormalised": axes_with(1.2, RNG, scale=3.0),
    "a3=-a1 coord": np.array([E[0], E[1], -E[0]]),
}
ORDERS = ["intrinsic", "extrinsic"]
CASES = list(itertools.product(AXES, ORDERS))


def _ids(c):
    return f"{c[0]}-{c[1]}"


# -- the direct problem ---------------------------------------------------------


@pytest.mark.parametrize("case", CASES, ids=_ids)
@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_direct_against_mpmath(case, dtype):
    name, order = case
    axes = AXES[name]
    rng = np.random.default_rng(_seed((name, order)))
    angles = rng.uniform(-3.5, 3.5, (40, 3)).astype(dtype)
    R = rk.matrix_from_davenport(angles, axes, order)
    q = rk.quat_from_davenport(angles, axes, order)
    assert R.dtype == dtype and q.dtype == dtype and R.shape == (40, 3, 3) and q.shape == (40, 4)
    worst_R = worst_q = 0.0
    for t, Rn, qn in zip(angles, R, q):
        worst_R = max(worst_R, _err(Rn, _flat(mp_matrix(t, axes, order)), dtype))
        ref = mp_quat(t, axes, order)
        worst_q = max(worst_q, min(_err(qn, ref, dtype), _err(-qn, ref, dtype)))  # the sign at w = 0 is a cut
    print(f"\n{name} {order} {dtype.__name__}: matrix {worst_R:.2f} eps, quat {worst_q:.2f} eps")
    assert worst_R <= BUDGET["matrix"]
    assert worst_q <= BUDGET["quat"]


@pytest.mark.parametrize("order", ORDERS)
def test_degrees_exact_on_coordinate_axes(order):
    # Multiples of 90°: C, M and the Euler matrix are exact, so is R.
    for name, axes in COORD.items():
        for t in itertools.product([-180.0, -90.0, 0.0, 90.0, 270.0], repeat=3):
            R = rk.matrix_from_davenport(t, axes, order, degrees=True)
            ref = _round(mp_matrix(t, axes, order, degrees=True))
            np.testing.assert_allclose(R, ref, rtol=0, atol=1e-40, err_msg=f"{name} {order} {t}")


# -- the inverse problem ----------------------------------------------------------


def _lock_middles(axes, order):
    """The two middle angles at gimbal lock (floats)."""
    _, lam, s = mp_frame(axes, order)
    return float(-s * lam), float(s * (mp.pi - lam))


def _truth_angles(rng, axes, order, regime, n):
    t = rng.uniform(-math.pi, math.pi, (n, 3))
    lo, hi = _lock_middles(axes, order)
    if regime == "random":
        return t
    locks = np.where(rng.uniform(size=n) < 0.5, lo, hi)
    if regime == "at-lock":
        t[:, 1] = locks
    else:  # near the lock, from 1e-3 down to 1e-15, on both sides
        d = 10.0 ** rng.uniform(-15, -3, n) * np.where(rng.uniform(size=n) < 0.5, -1, 1)
        t[:, 1] = locks + d
    return t


REGIMES = ["random", "near-lock", "at-lock"]


@pytest.mark.parametrize("regime", REGIMES)
@pytest.mark.parametrize("case", CASES, ids=_ids)
def test_inverse_against_mpmath(case, regime):
    """Both rows of davenport_solutions rebuild the input's rotation; the
    canonical answer is davenport_from_matrix's and has the exact middle
    angle; the lock is declared exactly where the middle angle is within
    about an eps of it, with σ and the members as for Euler angles."""
    name, order = case
    axes = AXES[name]
    rng = np.random.default_rng(_seed((name, order, regime)))
    truth = _truth_angles(rng, axes, order, regime, 30)
    exact = [mp_matrix(t, axes, order) for t in truth]
    R = np.array([_round(M) for M in exact])
    sol = rk.davenport_solutions(R, axes, order)
    canon = rk.davenport_from_matrix(R, axes, order)
    np.testing.assert_array_equal(canon, sol.angles[:, 0])
    worst_rebuild = worst_mid = 0.0
    lo, hi = _lock_middles(axes, order)
    for k in range(len(R)):
        for row in range(2):
            got = sol.angles[k, row]
            worst_rebuild = max(worst_rebuild, _err(_flat(mp_matrix(got, axes, order)), _flat(exact[k]), np.float64))
        # Rebuilding R from the exact matrix of the float angles found: compare the float values of both.
        mid, lam, s = mp_middle(exact[k], axes, order)
        if sol.status[k] == Status.REGULAR:
            worst_mid = max(worst_mid, _err([canon[k, 1]], [mid], np.float64))
            assert sol.sigma[k] == 0
        else:
            # At the lock: the members with u3 = 0 and with u1 = 0, the
            # determined combination u1 + σ u3 of the truth.
            assert sol.angles[k, 0, 2] == 0 and sol.angles[k, 1, 0] == 0
            sigma = int(sol.sigma[k])
            beta = s * mid + lam  # the Euler middle angle: 0 (σ = +1) or π (σ = −1)
            assert sigma == (1 if beta < mp.pi / 2 else -1)
            comb = mp.mpf(truth[k, 0]) + sigma * mp.mpf(truth[k, 2])
            d = (mp.mpf(float(sol.angles[k, 0, 0])) - comb + mp.pi) % (2 * mp.pi) - mp.pi
            assert abs(d) <= 8 * 2.0**-52, (k, float(d))
            assert sol.angles[k, 1, 2] == pytest.approx(sigma * sol.angles[k, 0, 0], abs=1e-15) or abs(
                abs(sol.angles[k, 1, 2]) - math.pi
            ) < 1e-15
        # The lock is declared within about an eps of it, never farther than 4 eps.
        dist = min(abs(mp.mpf(truth[k, 1]) - lo), abs(mp.mpf(truth[k, 1]) - hi))
        if dist > 4 * 2.0**-52:
            assert sol.status[k] == Status.REGULAR, (k, float(dist))
        # The canonical middle angle is in scipy's range.
        m = canon[k, 1]
        assert (min(lo, hi) - 1e-15 <= m <= max(lo, hi) + 1e-15) or (
            abs(lo - hi) < 1e-9 and abs(m - lo) < 1e-12
        ), (m, lo, hi)
    if regime == "at-lock" and name.startswith("coord"):
        # The frame change is exact: the lock is declared as for Euler angles.
        # (For other axes the frame's rounding, a few eps, may leave an
        # element a few eps off the lock: regular, and just as accurate.)
        assert np.all(sol.status == Status.GIMBAL_LOCK)
    if regime == "random":
        assert np.all(sol.status == Status.REGULAR)
    print(f"\n{name} {order} {regime}: rebuild {worst_rebuild:.2f} eps, middle {worst_mid:.2f} eps")
    assert worst_rebuild <= BUDGET["rebuild"]
    assert worst_mid <= BUDGET["middle"]


@pytest.mark.parametrize("case", CASES, ids=_ids)
def test_from_quat_against_mpmath(case):
    """davenport_from_quat of a quaternion rounded from the exact one
    rebuilds it, in every regime."""
    name, order = case
    axes = AXES[name]
    worst = 0.0
    for regime in REGIMES:
        rng = np.random.default_rng(_seed((name, order, regime, "q")))
        truth = _truth_angles(rng, axes, order, regime, 20)
        for t in truth:
            exact = mp_matrix(t, axes, order)
            q = np.array([float(c) for c in mp_quat(t, axes, order)])
            got = rk.davenport_from_quat(q, axes, order)
            worst = max(worst, _err(_flat(mp_matrix(got, axes, order)), _flat(exact), np.float64))
            got_m = rk.davenport_from_matrix(rk.matrix_from_quat(q), axes, order)
            assert abs(got[1] - got_m[1]) < 1e-7  # the same branch
    print(f"\n{name} {order}: from_quat rebuild {worst:.2f} eps")
    assert worst <= BUDGET["rebuild"]


@pytest.mark.parametrize("order", ORDERS)
def test_float32(order):
    axes = AXES["lam=0.7"]
    truth = _truth_angles(np.random.default_rng(3), axes, order, "random", 30)
    R = np.array([_round(mp_matrix(t, axes, order), np.float32) for t in truth])
    sol = rk.davenport_solutions(R, axes, order)
    assert sol.angles.dtype == np.float32 and sol.status.dtype == np.int8
    worst = 0.0
    for k in range(len(R)):
        R64 = [mp.mpf(float(x)) for x in R[k].ravel()]  # the float32 input as it is
        for row in range(2):
            worst = max(worst, _err(_flat(mp_matrix(sol.angles[k, row], axes, order)), R64, np.float32))
    print(f"\nfloat32 {order}: rebuild {worst:.2f} eps")
    assert worst <= BUDGET["rebuild"]
    # At the lock, in float32: declared.
    t = np.array([0.4, _lock_middles(axes, order)[0], 0.3])
    R = _round(mp_matrix(t, axes, order), np.float32)
    assert rk.davenport_solutions(R, axes, order).status == Status.GIMBAL_LOCK


# -- the coordinate axes: the Euler functions -------------------------------------

SEQUENCES = ["xyz", "xzy", "yxz", "yzx", "zxy", "zyx", "xyx", "xzx", "yxy", "yzy", "zxz", "zyz"]


def _wrapdiff(a, b):
    return np.abs((a - b + np.pi) % (2 * np.pi) - np.pi)


@pytest.mark.parametrize("seq", SEQUENCES)
@pytest.mark.parametrize("order", ORDERS)
def test_coordinate_axes_are_euler(seq, order):
    euler_seq = seq.upper() if order == "intrinsic" else seq
    axes = np.array([E["xyz".index(c)] for c in seq])
    rng = np.random.default_rng(_seed((seq, order)))
    t = rng.uniform(-3, 3, (200, 3))
    eps = np.finfo(np.float64).eps
    assert np.abs(rk.matrix_from_davenport(t, axes, order) - rk.matrix_from_euler(t, euler_seq)).max() <= EULER_AGREE * eps
    dq = rk.quat_from_davenport(t, axes, order) - rk.quat_from_euler(t, euler_seq)
    assert np.abs(dq).max() <= EULER_AGREE * eps
    R = rk.matrix_from_euler(t, euler_seq)
    R = np.concatenate([R, rk.matrix_from_euler([[0.5, m, 0.2] for m in (0.0, np.pi / 2, -np.pi / 2, np.pi)], euler_seq)])
    sd, se = rk.davenport_solutions(R, axes, order), rk.euler_solutions(R, euler_seq)
    np.testing.assert_array_equal(sd.status, se.status)
    np.testing.assert_array_equal(sd.sigma, se.sigma)
    assert se.status[-4:].any()  # the locks are in the sample
    assert _wrapdiff(sd.angles, se.angles).max() <= EULER_AGREE * eps
    assert _wrapdiff(rk.davenport_from_matrix(R, axes, order), rk.euler_from_matrix(R, euler_seq)).max() <= EULER_AGREE * eps
    q = rk.quat_from_euler(t, euler_seq)
    assert _wrapdiff(rk.davenport_from_quat(q, axes, order), rk.euler_from_quat(q, euler_seq)).max() <= EULER_AGREE * eps
    # In degrees too.
    sd, se = rk.davenport_solutions(R, axes, order, degrees=True), rk.euler_solutions(R, euler_seq, degrees=True)
    d = np.abs((sd.angles - se.angles + 180) % 360 - 180)
    assert d.max() <= EULER_AGREE * eps * 180


# -- scipy ---------------------------------------------------------------------------


@pytest.mark.parametrize("case", CASES, ids=_ids)
def test_against_scipy(case):
    """scipy's from_davenport / as_davenport, away from the lock (there
    scipy's angles are within about 1e-7 / distance of the truth)."""
    Rot = pytest.importorskip("scipy.spatial.transform").Rotation
    name, order = case
    axes = AXES[name]
    rng = np.random.default_rng(_seed((name, order, "scipy")))
    t = rng.uniform(-3, 3, (200, 3))
    lo, hi = _lock_middles(axes, order)
    # Away from the lock, the middle angle in the canonical range.
    a, b = min(lo, hi), max(lo, hi)
    t = t[(t[:, 1] > a + 0.1) & (t[:, 1] < b - 0.1)]
    assert len(t) > 20
    ref = Rot.from_davenport(axes, order, t)
    np.testing.assert_allclose(rk.matrix_from_davenport(t, axes, order), ref.as_matrix(), atol=1e-14)
    R = ref.as_matrix()
    got = rk.davenport_from_matrix(R, axes, order)
    _, lam, _ = mp_frame(axes, order)
    if lam != mp.pi:
        assert _wrapdiff(got, ref.as_davenport(axes, order)).max() < 1e-12
    # else a3 = −a1 (to rounding): scipy's branch hangs on the sign of a rounding error
    # (λ = ±π); rigidkit takes λ = π, the middle angle in [−π, 0].
    assert _wrapdiff(got, t).max() < 1e-12  # the canonical branch is the one the angles came from (middle in range)


# -- errors ---------------------------------------------------------------------------


def test_errors():
    axes = COORD["zyx"]
    R = np.eye(3)
    with pytest.raises(ValueError, match="order must be 'intrinsic'"):
        rk.davenport_from_matrix(R, axes, "ZYX")
    with pytest.raises(ValueError, match="consecutive axes must be orthogonal: a1 and a2"):
        rk.matrix_from_davenport([0, 0, 0], [[1, 0, 0], [1, 1, 0], [0, 0, 1]], "intrinsic")
    with pytest.raises(ValueError, match="a2 and a3"):
        rk.davenport_solutions(R, [[1, 0, 0], [0, 1, 0], [0, 1e-6, 1]], "extrinsic")
    # Within scipy's tolerance: accepted.
    rk.davenport_solutions(R, [[1, 0, 0], [0, 1, 0], [0, 1e-8, 1]], "extrinsic")
    with pytest.raises(ValueError, match="axis a2 is zero"):
        rk.quat_from_davenport([0, 0, 0], [[1, 0, 0], [0, 0, 0], [0, 0, 1]], "intrinsic")
    with pytest.raises(ValueError, match="axes must be finite"):
        rk.quat_from_davenport([0, 0, 0], [[1, 0, 0], [0, np.nan, 0], [0, 0, 1]], "intrinsic")
    with pytest.raises(ValueError, match=r"axes must have shape \(3, 3\)"):
        rk.matrix_from_davenport([0, 0, 0], [[1, 0, 0], [0, 1, 0]], "intrinsic")
    with pytest.raises(TypeError, match="axes must be real"):
        rk.matrix_from_davenport([0, 0, 0], np.eye(3) * 1j, "intrinsic")
    with pytest.raises(ValueError, match=r"davenport_from_matrix: .*R_AB"):
        rk.davenport_from_matrix(np.ones((3, 3)), axes, "intrinsic")
    with pytest.raises(ValueError, match=r"davenport_solutions: .*R_AB"):
        rk.davenport_solutions(np.ones((2, 3, 3)), axes, "intrinsic")
    with pytest.raises(ValueError, match=r"R_AB must have shape \(\.\.\., 3, 3\)"):
        rk.davenport_from_matrix(np.eye(4), axes, "intrinsic")
    with pytest.raises(ValueError, match=r"matrix_from_davenport: .*angles"):
        rk.matrix_from_davenport([0, np.inf, 0], axes, "intrinsic")
    with pytest.raises(ValueError, match=r"angles must have shape \(\.\.\., 3\)"):
        rk.matrix_from_davenport([0, 0], axes, "intrinsic")
    with pytest.raises(ValueError, match=r"davenport_from_quat: .*q_AB"):
        rk.davenport_from_quat([0, 0, 0, 0], axes, "intrinsic")
    with pytest.raises(TypeError, match="degrees must be True or False"):
        rk.davenport_from_quat([1, 0, 0, 0], axes, "intrinsic", degrees="yes")


def test_shapes():
    axes = AXES["lam=0.7"]
    t = RNG.uniform(-1, 1, (2, 5, 3))
    R = rk.matrix_from_davenport(t, axes, "intrinsic")
    assert R.shape == (2, 5, 3, 3)
    assert rk.davenport_from_matrix(R, axes, "intrinsic").shape == (2, 5, 3)
    sol = rk.davenport_solutions(R, axes, "intrinsic")
    assert sol.angles.shape == (2, 5, 2, 3) and sol.status.shape == (2, 5) and sol.sigma.shape == (2, 5)
    assert rk.matrix_from_davenport(t[0, 0], axes, "intrinsic").shape == (3, 3)
    assert rk.davenport_from_quat(np.zeros((0, 4)), axes, "extrinsic").shape == (0, 3)
    # A batch gives the bits of single calls.
    single = np.array([rk.davenport_from_matrix(r, axes, "intrinsic") for r in R.reshape(-1, 3, 3)])
    np.testing.assert_array_equal(single.reshape(2, 5, 3), rk.davenport_from_matrix(R, axes, "intrinsic"))


def test_a_batch_gives_the_bits_of_single_calls():
    """The frame change runs per element (compiled 3×3 products), so the
    answer does not depend on the batch size (NumPy's matmul would: it may
    take BLAS for a large stack)."""
    for name in ("lam=0.7", "lam=-2.5"):
        axes = AXES[name]
        rng = np.random.default_rng(_seed(("batch", name)))
        for dtype in (np.float64, np.float32):
            t = rng.uniform(-3, 3, (20000, 3)).astype(dtype)
            R = rk.matrix_from_davenport(t, axes, "intrinsic")
            q = rk.quat_from_davenport(t, axes, "extrinsic")
            A = rk.davenport_from_matrix(R, axes, "intrinsic")
            B = rk.davenport_from_quat(q, axes, "extrinsic")
            S = rk.davenport_solutions(R, axes, "extrinsic")
            for i in rng.integers(0, len(t), 25):
                np.testing.assert_array_equal(R[i], rk.matrix_from_davenport(t[i], axes, "intrinsic"))
                np.testing.assert_array_equal(q[i], rk.quat_from_davenport(t[i], axes, "extrinsic"))
                np.testing.assert_array_equal(A[i], rk.davenport_from_matrix(R[i], axes, "intrinsic"))
                np.testing.assert_array_equal(B[i], rk.davenport_from_quat(q[i], axes, "extrinsic"))
                np.testing.assert_array_equal(S.angles[i], rk.davenport_solutions(R[i], axes, "extrinsic").angles)


# -- objects ---------------------------------------------------------------------------


def test_rotation_methods():
    axes = AXES["lam=-2.5"]
    t = RNG.uniform(-1, 1, (4, 3))
    r = Rotation.from_davenport(t, axes, "extrinsic", frames=("A", "B"))
    assert r.frames == ("A", "B")
    np.testing.assert_allclose(r.as_matrix(), rk.matrix_from_davenport(t, axes, "extrinsic"), atol=1e-15)
    back = Rotation.from_davenport(r.as_davenport(axes, "extrinsic"), axes, "extrinsic")
    np.testing.assert_allclose(back.as_matrix(), r.as_matrix(), rtol=0, atol=1e-15)
    r = Rotation.from_davenport(t * 57.0, axes, "intrinsic", degrees=True)
    d = r.as_davenport(axes, "intrinsic", degrees=True)
    assert r.allclose(Rotation.from_davenport(d, axes, "intrinsic", degrees=True))
    np.testing.assert_allclose(r.as_matrix(), rk.matrix_from_davenport(np.radians(t * 57.0), axes, "intrinsic"), atol=1e-14)
    with pytest.raises(ValueError, match="Rotation.from_davenport"):
        Rotation.from_davenport([0, np.nan, 0], axes, "extrinsic")
