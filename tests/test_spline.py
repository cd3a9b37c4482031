"""rigidkit.RotationSpline: through the keys, C² at the knots, scipy's
spline to a few eps, the derivatives against mpmath, float32, errors.

Tolerances are in eps of float64 and scaled by the spline's own size where
the output is not unit-scale: the rates by W = max |ω| over the knots, the
accelerations by A = max 6|rᵢ|/hᵢ² (the size of the terms of the equations
whose residual is the jump in acceleration)."""

from __future__ import annotations

import mpmath as mp
import numpy as np
import pytest

import rigidkit as rk
from rigidkit import spline as _spline

EPS = np.finfo(np.float64).eps


def _keys(seed, n=8, big=False, uneven=False):
    """Random times and keys; ``big`` makes increments of about 2.5–π rad,
    ``uneven`` makes intervals differing by a factor up to 100."""
    rng = np.random.default_rng(seed)
    h = rng.uniform(0.5, 2.0, n - 1)
    if uneven:
        h *= 10.0 ** rng.uniform(-1, 1, n - 1)
    times = rng.uniform(-3, 3) + np.concatenate([[0.0], np.cumsum(h)])
    if big:
        axis = rng.normal(size=(n - 1, 3))
        axis /= np.linalg.norm(axis, axis=-1, keepdims=True)
        inc = rk.quat_from_rotvec(axis * rng.uniform(2.5, np.pi, n - 1)[:, None])
        q = [rk.quat_from_rotvec(rng.normal(size=3))]
        for d in inc:
            q.append(rk.quat_mul(q[-1], d))
        q = np.array(q)
    else:
        q = rk.quat_from_rotvec(rng.normal(size=(n, 3)))
    return times, q


CASES = [
    pytest.param(dict(seed=0), id="random"),
    pytest.param(dict(seed=1, n=2), id="two-keys"),
    pytest.param(dict(seed=2, n=3), id="three-keys"),
    pytest.param(dict(seed=3, big=True), id="increments-near-pi"),
    pytest.param(dict(seed=4, uneven=True), id="uneven-intervals"),
    pytest.param(dict(seed=5, big=True, uneven=True, n=12), id="near-pi-uneven"),
]


def _scales(sp):
    h, r = sp._h, sp._r
    W = float(np.max(np.abs(sp.rates)))
    A = float(np.max(6 * np.linalg.norm(r, axis=-1) / h**2))
    return W, A


def _same_rotation(a, b):
    """b with the sign of a (q and −q are one rotation)."""
    return b * np.where(np.sum(a * b, axis=-1) < 0, -1.0, 1.0)[..., None]


# --------------------------------------------------------------------------
# Through the keys, and C² at the knots.


@pytest.mark.parametrize("case", CASES)
def test_passes_through_the_keys(case):
    times, q = _keys(**case)
    sp = rk.RotationSpline(times, q)
    out = sp(times)
    # At tᵢ (i < n − 1) the interval i is taken at s = 0: θ = 0 exactly, so
    # q_i ⊗ (1, 0, 0, 0), which quat_mul renormalises (the unit key moves by
    # at most the rounding of its own norm, 1 eps per component).  At the last
    # key θ(h) = c3h³ + c2h² + c1h = r up to the rounding of the cubic (terms
    # of size up to ~3|r|), then exp and one product: 16 eps covers ~6 roundings
    # of unit size with room.
    assert np.max(np.abs(out[:-1] - rk.quat_normalize(q)[:-1])) <= 2 * EPS
    assert np.max(np.abs(_same_rotation(q[-1], out[-1]) - rk.quat_normalize(q)[-1])) <= 16 * EPS


@pytest.mark.parametrize("case", CASES)
def test_rate_and_acceleration_are_continuous_at_the_knots(case):
    times, q = _keys(**case)
    sp = rk.RotationSpline(times, q)
    W, A = _scales(sp)
    h = np.diff(times)
    k = np.arange(1, len(times) - 1)
    if k.size == 0:
        pytest.skip("no inner knot")
    left = [sp._eval(k - 1, h[k - 1], order) for order in (0, 1, 2)]
    right = [sp._eval(k, np.zeros(k.size), order) for order in (0, 1, 2)]
    # The rotation: the same bound as at the last key above.
    assert np.max(np.abs(_same_rotation(right[0], left[0]) - right[0])) <= 16 * EPS
    # The rate: from the left J(θ(h)) θ̇(h) with θ̇(h) = J(r)⁻¹ωₖ formed in the
    # coefficients; each of θ(h), θ̇(h), J and the products rounds at a few eps
    # of W, so 16 eps·W.
    assert np.max(np.abs(left[1] - right[1])) <= 16 * EPS * W
    # The acceleration: the jump α_left − α_right IS the residual of the rate
    # equation at that knot (see _solve_rates), which Newton drives to the
    # rounding of its terms (≤ 4 eps·A where it stops early, up to about
    # 1e3 eps·A if it stalls); evaluating both sides adds a few eps·A.  A
    # spline solved without the nonlinear term or stopped at scipy's 1e-9 fails.
    assert np.max(np.abs(left[2] - right[2])) <= 32 * EPS * A


def test_continuity_fails_for_a_spline_that_is_not_c2():
    """The continuity check can fail: with the rates of the plain C¹ guess
    (ωₖ = rₖ/hₖ, scipy's start) the acceleration jumps."""
    times, q = _keys(0)
    sp = rk.RotationSpline(times, q)
    W, A = _scales(sp)
    r, h = sp._r, sp._h
    J, Jinv = _spline._jacobian(np, r)
    guess = np.concatenate([r / h[:, None], (r / h[:, None])[-1:]])
    sp._w0 = guess[:-1]
    sp._w1 = np.einsum("kij,kj->ki", Jinv, guess[1:])
    k = np.arange(1, len(times) - 1)
    jump = sp._eval(k - 1, h[k - 1], 2) - sp._eval(k, np.zeros(k.size), 2)
    assert np.max(np.abs(jump)) > 1e6 * EPS * A


def test_two_keys_is_constant_rate():
    times, q = _keys(1, n=2)
    sp = rk.RotationSpline(times, q)
    r = rk.rotvec_from_quat(rk.quat_mul(rk.quat_conj(sp._q[0]), sp._q[1]))
    t = np.linspace(times[0] - 1, times[1] + 1, 11)
    rate = r / (times[1] - times[0])
    # θ(s) = r s/h up to rounding, and J(θ) θ̇ = θ̇ for θ ∥ θ̇.  θ̇ is a sum of
    # three Hermite terms of size up to |r|(1 + 6u²)/h that add up to r/h
    # (|u| ≤ 1.6 here: ~16 |r|/h); a few eps of that: 64 eps·|rate|.
    assert np.max(np.abs(sp(t, 1) - rate)) <= 64 * EPS * np.max(np.abs(rate))
    # θ̈ = (6 c3 u + 2 c2)/h² with c3, c2 formed once from terms of size 6|r|
    # that cancel: 8 eps of 6|r|(1 + |u|)/h².
    h = times[1] - times[0]
    assert np.max(np.abs(sp(t, 2))) <= 8 * EPS * 6 * 2.6 * np.max(np.abs(r)) / h**2


def test_constant_attitude():
    q = np.tile(rk.quat_from_rotvec([0.3, -0.2, 1.0]), (5, 1))
    sp = rk.RotationSpline(np.arange(5.0), q)
    t = np.linspace(-1, 5, 31)
    assert np.max(np.abs(_same_rotation(q[0], sp(t)) - q[0])) <= 2 * EPS
    assert np.array_equal(sp(t, 1), np.zeros((31, 3)))
    assert np.array_equal(sp(t, 2), np.zeros((31, 3)))


# --------------------------------------------------------------------------
# scipy's RotationSpline.


def _scipy(times, q):
    from scipy.spatial.transform import Rotation, RotationSpline

    return RotationSpline(times, Rotation.from_quat(q[:, [1, 2, 3, 0]]))


@pytest.mark.parametrize("case", CASES[:5])
def test_agrees_with_scipy_iterated_to_convergence(case, monkeypatch):
    """scipy's method with its fixed-point iteration run to rounding
    (TOL = 0: all 200 steps are taken): the same spline to a few eps.  (The
    last case, near-pi-uneven, is left out: there scipy's iteration contracts
    by only ~0.7 % a step and needs ~5000 steps, 10 s, to reach rounding; it
    agrees then, and is shown below not to as shipped.)"""
    from scipy.spatial.transform import RotationSpline

    monkeypatch.setattr(RotationSpline, "TOL", 0.0)
    monkeypatch.setattr(RotationSpline, "MAX_ITER", 200)
    times, q = _keys(**case)
    sp, ref = rk.RotationSpline(times, q), _scipy(times, q)
    W, A = _scales(sp)
    # The size of θ's terms, |r| + h|ω₀| + h|ω₁| (largest interval).
    m = float(np.max(np.linalg.norm(sp._r, axis=-1) + sp._h * (np.linalg.norm(sp._w0, axis=-1) + np.linalg.norm(sp._w1, axis=-1))))
    rng = np.random.default_rng(7)
    h = np.diff(times)
    # Points with θ ≥ ~0.1 of the interval's increment: scipy's closed forms
    # (1 − cos θ)/θ² and (θ − sin θ)/θ³ lose eps/θ and eps/θ² near θ = 0
    # (its series is used only below 1e-4), which is scipy's error, not ours;
    # the regime near the knots is checked against mpmath below.
    i = rng.integers(0, len(h), 64)
    t = np.concatenate([times[i] + h[i] * rng.uniform(0.2, 0.95, 64), [times[0] - 0.7, times[-1] + 0.6]])
    qs = ref(t).as_quat()[:, [3, 0, 1, 2]]
    # Both compute θ (a cubic: a few roundings of its terms, of size up to m)
    # and q_i ⊗ exp(θ) (a few eps on unit-scale components): 4 eps·(1 + m).
    assert np.max(np.abs(_same_rotation(qs, sp(t)) - qs)) <= 4 * EPS * (1 + m)
    # Rates: J(θ)θ̇ in both, with scipy's closed form losing up to eps/θ (θ ≥ 0.1
    # here: 10 eps); 32 eps·W.
    assert np.max(np.abs(sp(t, 1) - ref(t, 1))) <= 32 * EPS * W
    assert np.max(np.abs(sp(t, 2) - ref(t, 2))) <= 32 * EPS * A


def test_agrees_with_scipy_to_its_stopping_tolerance():
    """scipy as shipped stops at a relative 1e-9 on the knot rates; our
    converged rates agree with its to that (and not much better, which is
    why the test above iterates scipy to rounding)."""
    times, q = _keys(0)
    sp, ref = rk.RotationSpline(times, q), _scipy(times, q)
    W, _ = _scales(sp)
    assert np.max(np.abs(sp(times, 1) - ref(times, 1))) <= 1e-8 * (1 + W)


def test_scipy_as_shipped_is_not_c2_where_ours_is():
    """With increments near π and intervals from 0.08 to 11, scipy's 10
    fixed-point steps leave the knot rates far from the solution (0.6 rad/s
    off) and the acceleration jumps by ~3 rad/s² at the knots; Newton
    solves the same equations to rounding (see the continuity test)."""
    times, q = _keys(5, big=True, uneven=True, n=12)
    sp, ref = rk.RotationSpline(times, q), _scipy(times, q)
    d = 1e-7  # the jump of ref's acceleration is O(1), its change over 2d is ~1e-4
    jump = ref(times[1:-1] - d, 2) - ref(times[1:-1] + d, 2)
    assert np.max(np.abs(jump)) > 0.1
    assert np.max(np.abs(sp(times, 1) - ref(times, 1))) > 0.1


# --------------------------------------------------------------------------
# The derivatives against mpmath: ω = vee(RᵀṘ) and α = dω/dt of the exact
# rotation R(t) = R_i exp([θ(t)]×), θ the cubic of the (float) coefficients.

mp.mp.dps = 40


def _mp_rotation(q, theta):
    w, x, y, z = [mp.mpf(float(c)) for c in q]
    n = mp.sqrt(w * w + x * x + y * y + z * z)
    w, x, y, z = w / n, x / n, y / n, z / n
    Ri = mp.matrix(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )
    a, b, c = theta
    th = mp.sqrt(a * a + b * b + c * c)
    K = mp.matrix([[0, -c, b], [c, 0, -a], [-b, a, 0]])
    if th == 0:
        E = mp.eye(3)
    else:
        E = mp.eye(3) + (mp.sin(th) / th) * K + ((1 - mp.cos(th)) / th**2) * (K * K)
    return Ri * E


def _mp_derivatives(sp, i, s):
    """(ω, α) at offset s of interval i, from derivatives of R(s) in mpmath."""
    h = mp.mpf(float(sp._h[i]))
    r, w0, w1 = ([mp.mpf(float(v)) * hh for v in a[i]] for a, hh in ((sp._r, 1), (sp._w0, h), (sp._w1, h)))

    def R(s):
        u = s / h
        theta = [r[j] * u**2 * (3 - 2 * u) + w0[j] * u * (1 - u) ** 2 + w1[j] * u**2 * (u - 1) for j in range(3)]
        return _mp_rotation(sp._q[i], theta)

    s = mp.mpf(float(s))
    R0 = R(s)
    d1 = mp.matrix(3, 3)
    d2 = mp.matrix(3, 3)
    for a in range(3):
        for b in range(3):
            d1[a, b] = mp.diff(lambda u: R(u)[a, b], s, 1)
            d2[a, b] = mp.diff(lambda u: R(u)[a, b], s, 2)
    W = R0.T * d1  # [ω]×
    Wdot = d1.T * d1 + R0.T * d2  # d/dt (RᵀṘ) = [α]×
    vee = lambda M: [float(M[2, 1]), float(M[0, 2]), float(M[1, 0])]  # noqa: E731
    return np.array(vee(W)), np.array(vee(Wdot))


@pytest.mark.parametrize("case", [CASES[0], CASES[3], CASES[5]])
def test_derivatives_against_mpmath(case):
    times, q = _keys(**case)
    sp = rk.RotationSpline(times, q)
    W, A = _scales(sp)
    h = np.diff(times)
    rng = np.random.default_rng(11)
    # Offsets in every regime of θ(s): 1e-9 and 1e-4 of the interval (the
    # series), the middle, the end, and far beyond both ends (θ > 3: the
    # closed forms).
    pts = [(0, -2.5 * h[0]), (len(h) - 1, 3.0 * h[-1])]
    for frac in (1e-9, 1e-4, 0.3, 0.77, 1.0):
        i = int(rng.integers(0, len(h)))
        pts.append((i, frac * h[i]))
    for i, s in pts:
        w_ref, a_ref = _mp_derivatives(sp, i, s)
        w = sp._eval(np.array([i]), np.array([s]), 1)[0]
        a = sp._eval(np.array([i]), np.array([s]), 2)[0]
        big = max(1.0, float(np.linalg.norm(_spline_theta(sp, i, s))))
        # J(θ)θ̇: a few roundings of terms of size |θ̇| ≤ W·(1 + |θ|);
        # 8 eps·W·max(1, |θ|) (θ grows when extrapolating far).
        assert np.max(np.abs(w - w_ref)) <= 8 * EPS * W * big, (i, s)
        # Jθ̈ + N(θ, θ̇): terms up to A·|θ| and W²|θ|: 8 eps of those.
        assert np.max(np.abs(a - a_ref)) <= 8 * EPS * (A + W * W) * big, (i, s)


def _spline_theta(sp, i, s):
    u = s / sp._h[i]
    h = sp._h[i]
    return sp._r[i] * u**2 * (3 - 2 * u) + h * sp._w0[i] * u * (1 - u) ** 2 + h * sp._w1[i] * u**2 * (u - 1)


def test_body_rate_convention():
    """ω is the body rate: q(t + δ) ≈ q(t) ⊗ exp(ω δ) (and not exp(ω δ) ⊗ q(t))."""
    times, q = _keys(0)
    sp = rk.RotationSpline(times, q)
    t, d = 0.5 * (times[2] + times[3]), 1e-6
    w = sp(t, 1)
    body = rk.quat_mul(sp(t), rk.quat_from_rotvec(w * d))
    space = rk.quat_mul(rk.quat_from_rotvec(w * d), sp(t))
    ahead = sp(t + d)
    # O(δ²) ≈ 1e-12 for the right convention, O(δ |ω|) ≈ 1e-6 for the other.
    assert np.max(np.abs(_same_rotation(ahead, body) - ahead)) < 1e-10
    assert np.max(np.abs(_same_rotation(ahead, space) - ahead)) > 1e-8


# --------------------------------------------------------------------------
# The coefficient functions against mpmath, across the series/closed-form cut.


def test_coefficient_functions_against_mpmath():
    th = np.concatenate([[0.0, 1e-300, 1e-8, 1e-4, 0.1, 1.0, 2.999, 3.0, 3.001, np.pi, 6.0, 40.0], np.linspace(0.01, 10, 97)])
    f1, f2, g1, g2 = _spline._coefficients(np, th)
    for k, x in enumerate(th):
        t = mp.mpf(float(x))
        if t < mp.mpf("1e-30"):
            ref = [mp.mpf(1) / 2, mp.mpf(1) / 6, mp.mpf(1) / 12, -mp.mpf(1) / 60]
        else:
            with mp.workdps(150):  # the numerators cancel to θ⁵: 40 digits more at θ = 1e-8
                ref = [
                (1 - mp.cos(t)) / t**2,
                (t - mp.sin(t)) / t**3,
                (2 * (1 - mp.cos(t)) - t * mp.sin(t)) / t**4,
                (3 * mp.sin(t) - t * mp.cos(t) - 2 * t) / t**5,
                ]
        for name, got, want in zip(("f1", "f2", "g1", "g2"), (f1[k], f2[k], g1[k], g2[k]), ref):
            # Relative error: the series (alternating, |terms| summing to ≤ 3×
            # the value at θ = 3) and the closed forms (numerators ≥ 1/2 of
            # their largest term above θ = 3) round to ≤ ~4 eps; 8 eps.
            err = abs(mp.mpf(float(got)) - want) / abs(want)
            assert err <= 8 * EPS, (name, x, float(err / EPS))


# --------------------------------------------------------------------------
# Inputs: Rotation objects, float32, shapes, extrapolation, errors.


def test_rotation_object_and_shapes():
    times, q = _keys(0)
    sp = rk.RotationSpline(times, q)
    sr = rk.RotationSpline(times, rk.Rotation.from_quat_wxyz(q))
    t = np.linspace(times[0], times[-1], 12).reshape(3, 4)
    assert np.array_equal(sp(t), sr(t))
    assert sp(t).shape == (3, 4, 4) and sp(t, 1).shape == (3, 4, 3) and sp(t, 2).shape == (3, 4, 3)
    assert sp(1.0).shape == (4,) and sp(1.0, 2).shape == (3,)
    assert sp(np.empty(0)).shape == (0, 4)
    assert np.array_equal(sp(t)[1, 2], sp(t[1, 2]))  # the same per element whatever the batch
    assert sp.times.dtype == np.float64 and sp.quats.shape == (len(times), 4)


def test_integer_times_and_non_unit_keys():
    times, q = _keys(2, n=4)
    sp = rk.RotationSpline(np.arange(4), 3.0 * q)
    ref = rk.RotationSpline(np.arange(4.0), q)
    t = np.linspace(0, 3, 9)
    for order in (0, 1, 2):
        assert np.max(np.abs(sp(t, order) - ref(t, order))) <= 4 * EPS * max(1.0, np.max(np.abs(ref(t, order))))


def test_float32():
    times, q = _keys(3, big=True)
    q32 = q.astype(np.float32)
    sp32 = rk.RotationSpline(times, q32)
    sp64 = rk.RotationSpline(times, q32.astype(np.float64))
    t = np.linspace(times[0] - 0.5, times[-1] + 0.5, 41)
    e32 = np.finfo(np.float32).eps
    for order in (0, 1, 2):
        a, b = sp32(t, order), sp64(t, order)
        assert a.dtype == np.float32
        # float32 keys are computed in float64 and rounded once at the end.
        assert np.max(np.abs(a - b)) <= 0.5 * e32 * np.max(np.abs(b)) * (1 + 1e-6)


def test_extrapolation_continues_the_end_cubics():
    times, q = _keys(0)
    sp = rk.RotationSpline(times, q)
    h = np.diff(times)
    for t, i in ((times[0] - 1.3, 0), (times[-1] + 0.9, len(h) - 1)):
        for order in (0, 1, 2):
            assert np.array_equal(sp(t, order), sp._eval(np.array([i]), np.array([t - times[i]]), order)[0])


def test_errors():
    times, q = _keys(0, n=5)
    with pytest.raises(ValueError, match="at least 2"):
        rk.RotationSpline([0.0], q[:1])
    with pytest.raises(ValueError, match="shape"):
        rk.RotationSpline(times, q[:, :3])
    with pytest.raises(ValueError, match="shape"):
        rk.RotationSpline(times, q[None])
    with pytest.raises(ValueError, match="one entry per key"):
        rk.RotationSpline(times[:-1], q)
    with pytest.raises(ValueError, match="1-dimensional"):
        rk.RotationSpline(times.reshape(5, 1), q)
    with pytest.raises(ValueError, match="strictly increasing"):
        rk.RotationSpline(times[[0, 2, 1, 3, 4]], q)
    with pytest.raises(ValueError, match="strictly increasing"):
        rk.RotationSpline(times[[0, 1, 1, 3, 4]], q)
    bad = times.copy()
    bad[2] = np.nan
    with pytest.raises(ValueError, match="finite"):
        rk.RotationSpline(bad, q)
    badq = q.copy()
    badq[3, 1] = np.nan
    with pytest.raises(ValueError, match="finite"):
        rk.RotationSpline(times, badq)
    badq = q.copy()
    badq[3] = 0.0
    with pytest.raises(ValueError):
        rk.RotationSpline(times, badq)
    with pytest.raises(TypeError):
        rk.RotationSpline(times, q.astype(complex))
    with pytest.raises(TypeError):
        rk.RotationSpline(times.astype(str), q)
    sp = rk.RotationSpline(times, q)
    for order in (-1, 3, 1.5, True, "1"):
        with pytest.raises(ValueError, match="order"):
            sp(times[1], order)
    with pytest.raises(ValueError, match="finite"):
        sp([times[1], np.nan])
    with pytest.raises(ValueError, match="finite"):
        sp(np.inf, 1)


def test_numpy_spline_refuses_foreign_t():
    torch = pytest.importorskip("torch")
    times, q = _keys(0, n=3)
    sp = rk.RotationSpline(times, q)
    with pytest.raises(TypeError, match="NumPy"):
        sp(torch.asarray(times))


# --------------------------------------------------------------------------
# Every backend: the same spline as NumPy's, in the caller's library, dtype
# and device.


def test_backends_agree_with_numpy(xp):
    if xp.library == "dask":
        times, q = _keys(0)
        with pytest.raises(TypeError, match="Dask"):
            rk.RotationSpline(times, xp.asarray(q))
        return
    times, q = _keys(3, big=True, n=4)  # JAX compiles each new shape: few keys
    keys = xp.asarray(q)
    sp = rk.RotationSpline(xp.asarray(times), keys)
    ref = rk.RotationSpline(times, q)
    W, A = _scales(ref)
    t = np.linspace(times[0] - 0.5, times[-1] + 0.5, 23)
    eps = np.finfo(xp.np_dtype).eps
    for order, size in ((0, 1.0), (1, W), (2, A)):
        out = sp(xp.asarray(t), order)
        xp.check(out, xp.np_dtype)
        got, want = xp.to_numpy(out), ref(t, order)
        if order == 0:
            got = _same_rotation(want, got)
        # The same formulas in the backend's dtype: its rounding (64 eps of the
        # output's scale covers the knot-rate solve and the evaluation; in
        # float32 the rates carry ~eps32 errors of the increments, of size
        # up to pi, amplified by the near-pi Jacobians).
        err = float(np.max(np.abs(got - want)))
        assert err <= 64 * eps * size, (order, err / eps / size)
    assert tuple(sp(1.0 + times[0]).shape) == (4,)


def test_torch_gradient_through_the_spline():
    """Construction and evaluation are differentiable (torch autograd):
    d(rate)/d(key) against a central difference."""
    torch = pytest.importorskip("torch")
    times, q = _keys(0, n=5)
    t = torch.asarray([0.3 * times[1] + 0.7 * times[2]], dtype=torch.float64)

    def f(qq):
        return rk.RotationSpline(torch.asarray(times), qq)(t, 1)[0, 2]

    qt = torch.asarray(q, dtype=torch.float64, requires_grad=True)
    (g,) = torch.autograd.grad(f(qt), qt)
    d = 1e-6
    fd = np.zeros_like(q)
    for a in range(q.shape[0]):
        for b in range(4):
            e = np.zeros_like(q)
            e[a, b] = d
            fd[a, b] = (float(f(torch.asarray(q + e))) - float(f(torch.asarray(q - e)))) / (2 * d)
    # Central difference: error O(d^2) from the third derivative plus
    # rounding eps*|f|/d, about 1e-9 here; 1e-6 relative leaves room.
    assert np.all(np.isfinite(g.numpy()))
    assert np.max(np.abs(g.numpy() - fd)) <= 1e-6 * (1 + np.max(np.abs(fd)))


def test_jax_jit_evaluation_and_time_derivative():
    """The evaluation runs under jax.jit, and jax.grad of the rate in t is
    the acceleration (α = dω_B/dt, see the class notes)."""
    import backends

    jax = backends._module("jax")  # with float64 switched on, as for the xp fixture
    if jax is None:
        pytest.skip("jax is not installed")
    jnp = jax.numpy
    times, q = _keys(0, n=4)
    sp = rk.RotationSpline(jnp.asarray(times), jnp.asarray(q))
    W, A = _scales(rk.RotationSpline(times, q))
    t = jnp.asarray(np.linspace(times[0] - 0.3, times[-1] + 0.3, 7))
    for order, size in ((0, 1.0), (2, A)):  # each compilation costs seconds: order 2 holds order 1's code
        jitted = jax.jit(lambda tt, o=order: sp(tt, o))(t)
        # The same operations compiled: XLA may fuse and reorder, a few eps.
        assert float(jnp.max(jnp.abs(jitted - sp(t, order)))) <= 16 * EPS * size
    dw = jax.jacfwd(lambda tt: sp(tt, 1))(t[2])
    # Automatic differentiation of the same formulas: rounding only.
    assert float(jnp.max(jnp.abs(dw - sp(t[2], 2)))) <= 16 * EPS * A
