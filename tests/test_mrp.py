"""Modified Rodrigues parameters (mrp_from_quat, shadow_mrp_from_quat,
quat_from_mrp) and quaternion powers (quat_pow), issue 14: special cases,
the singularity of the shadow set, round trips and scipy's semantics, on the
kernels and on _xp.  The mpmath sweeps (every regime, 2000 inputs each, every
backend) are test_msweep_* in tests/test_oracle.py."""

from __future__ import annotations

import math

import numpy as np
import pytest

import rigidkit as rk
from rigidkit import _xp

DTYPES = [np.float32, np.float64]
EPS = {np.float32: float(np.finfo(np.float32).eps), np.float64: float(np.finfo(np.float64).eps)}
PATHS = ["kernel", "xp"]


def _fn(path, name):
    return getattr(rk, name) if path == "kernel" else getattr(_xp.quaternions, name)


# -- special cases and round trips ----------------------------------------------


@pytest.mark.parametrize("path", PATHS)
def test_identity_and_half_turns_exact(path):
    mrp, shadow, qfm = (_fn(path, n) for n in ("mrp_from_quat", "shadow_mrp_from_quat", "quat_from_mrp"))
    assert np.all(mrp(np.array([[1.0, 0, 0, 0], [-3.0, 0, 0, 0]])) == 0)
    assert np.array_equal(qfm(np.zeros((2, 3))), np.array([[1.0, 0, 0, 0]] * 2))
    # half turns: |p| = 1 along the canonical axis (first non-zero positive), p_s = −p
    q = np.array([[0.0, 0, 0, -2.0], [0.0, 0.0, -0.6, 0.8]])
    np.testing.assert_array_equal(mrp(q), [[0.0, 0.0, 1.0], [0.0, 0.6, -0.8]])
    np.testing.assert_array_equal(shadow(q), [[0.0, 0.0, -1.0], [0.0, -0.6, 0.8]])
    # |p| = 1 exactly gives w = 0 with the canonical axis, either sign of p
    np.testing.assert_array_equal(qfm(np.array([[0.0, 0, -1.0], [0.0, 0, 1.0]])), [[0.0, 0, 0, 1.0]] * 2)


@pytest.mark.parametrize("path", PATHS)
def test_shadow_at_the_identity_is_nan(path):
    from rigidkit._kernels import _gufuncs

    f = _gufuncs.shadow_mrp_from_quat if path == "kernel" else _xp.quaternions.shadow_mrp_from_quat
    with np.errstate(invalid="ignore"):  # the gufunc's invalid flag (the public function raises)
        ps = f(np.array([[1.0, 0, 0, 0], [0.5, 0.5, 0.5, 0.5]]))
    assert np.all(np.isnan(ps[0])) and np.all(np.isfinite(ps[1]))


def test_shadow_errors_name_the_singularity():
    with pytest.raises(ValueError, match=r"shadow_mrp_from_quat: q_AB at batch index \(1,\) is the identity.*infinity"):
        rk.shadow_mrp_from_quat([[0.5, 0.5, 0.5, 0.5], [-2.0, 0.0, 0.0, 0.0]])
    with pytest.raises(ValueError, match=r"shadow_mrp_from_quat: the shadow MRP of q_AB overflows float64"):
        rk.shadow_mrp_from_quat([1.0, 1e-320, 0.0, 0.0])  # |p_s| = 2e320
    with pytest.raises(ValueError, match=r"overflows float32"):
        rk.shadow_mrp_from_quat(np.array([1.0, 1e-39, 0.0, 0.0], np.float32))  # 2e39 > float32 max
    assert np.isfinite(rk.shadow_mrp_from_quat([1.0, 1e-300, 0.0, 0.0])).all()  # 2e300: fine


def test_quat_pow_errors():
    with pytest.raises(ValueError, match=r"quat_pow: t contains NaN or inf"):
        rk.quat_pow([1.0, 0.0, 0.0, 0.0], np.inf)
    with pytest.raises(ValueError, match=r"quat_pow: t·θ, the angle to turn through, overflows at batch index \(1,\)"):
        rk.quat_pow([0.0, 1.0, 0.0, 0.0], [1.0, 1.7e308])


@pytest.mark.parametrize("path", PATHS)
@pytest.mark.parametrize("dtype", DTYPES)
def test_round_trips(path, dtype):
    rng = np.random.default_rng(7)
    q = rk.quat_canonical(rng.standard_normal((2000, 4))).astype(dtype)
    mrp, shadow, qfm = (_fn(path, n) for n in ("mrp_from_quat", "shadow_mrp_from_quat", "quat_from_mrp"))
    tol = 8 * EPS[dtype]  # two conversions of ≤ 4 eps each (oracle.BUDGET)
    np.testing.assert_allclose(qfm(mrp(q)), q, rtol=0, atol=tol)
    np.testing.assert_allclose(qfm(shadow(q)), q, rtol=0, atol=tol)  # either set gives the same rotation
    p = mrp(q)
    n2 = np.sum(p.astype(np.float64) ** 2, axis=-1, keepdims=True)
    np.testing.assert_allclose(shadow(q), -p / n2, rtol=8 * EPS[dtype], atol=0)  # p_s = −p/|p|²
    np.testing.assert_allclose(mrp(qfm(shadow(q))), p, rtol=0, atol=tol)


@pytest.mark.parametrize("path", PATHS)
def test_quat_pow_semantics(path):
    """scipy's Rotation.__pow__: t = 0 the identity, integers the repeated
    product (negative: of the inverse), fractions along the shorter arc
    (from_rotvec(t·as_rotvec())), the identity to any power the identity."""
    pw = _fn(path, "quat_pow")
    rng = np.random.default_rng(3)
    q = rk.quat_canonical(rng.standard_normal((50, 4)))
    np.testing.assert_array_equal(pw(q, 0.0), np.broadcast_to([1.0, 0, 0, 0], q.shape))
    np.testing.assert_allclose(pw(q, 1.0), q, rtol=0, atol=4 * EPS[np.float64])
    for n in (-5, -2, -1, 2, 5):
        r = np.broadcast_to(rk.quat_identity(), q.shape)
        for _ in range(abs(n)):
            r = rk.quat_mul(r, q if n > 0 else rk.quat_inv(q))
        d = rk.quat_mul(pw(q, float(n)), rk.quat_inv(r))
        assert np.all(rk.rotvec_from_quat(d) == rk.rotvec_from_quat(d))  # finite
        assert np.max(np.linalg.norm(rk.rotvec_from_quat(d), axis=-1)) <= 16 * abs(n) * EPS[np.float64]  # n products
    for t in (-1.5, -0.5, 0.5, 1.5):
        want = rk.quat_from_rotvec(t * rk.rotvec_from_quat(q))
        got = pw(q, t)
        np.testing.assert_allclose(rk.quat_canonical(got), want, rtol=0, atol=8 * EPS[np.float64])
    # not canonicalised: continuous in t, w = cos(tθ/2) < 0 beyond tθ = π
    half = pw(np.array([0.0, 0.0, 0.0, 1.0]), np.array([1.5, 2.0]))
    np.testing.assert_allclose(half, [[-math.sqrt(0.5), 0, 0, math.sqrt(0.5)], [-1.0, 0, 0, 0]], rtol=0, atol=2 * EPS[np.float64])
    assert np.array_equal(pw(np.array([3.0, 0, 0, 0]), np.array([1e6, -2.5])), [[1.0, 0, 0, 0]] * 2)
    # t broadcasts against the batch
    assert pw(q[:1], np.linspace(0, 1, 7)).shape == (7, 4)
    # tiny rotations keep full relative accuracy: q = (1, ε) with ε = 1e-200
    small = pw(np.array([1.0, 1e-200, 0.0, 0.0]), 3.0)
    assert small[0] == 1.0 and abs(small[1] / 3e-200 - 1) <= 2 * EPS[np.float64]


# -- the errors on every backend (the xp fixture) ---------------------------------

BAD = [
    ("shadow_mrp_from_quat", ([[0.5, 0.5, 0.5, 0.5], [-2.0, 0.0, 0.0, 0.0]],), r"q_AB at batch index \(1,\) is the identity"),
    ("shadow_mrp_from_quat", ([[0.5, 0.5, 0.5, 0.5], [0.0, 0.0, 0.0, 0.0]],), r"q_AB is the zero quaternion at batch index \(1,\)"),
    ("mrp_from_quat", ([[1.0, 0.0, 0.0, 0.0], [np.nan, 0.0, 0.0, 1.0]],), r"q_AB contains NaN or inf at batch index \(1,\)"),
    ("mrp_from_quat", ([[1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0]],), r"q_AB is the zero quaternion at batch index \(1,\)"),
    ("quat_from_mrp", ([[0.0, 0.0, 0.0], [0.0, np.inf, 0.0]],), r"p contains NaN or inf at batch index \(1,\)"),
    ("quat_pow", ([[1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0]], [2.0, 2.0]), r"q is the zero quaternion at batch index \(1,\)"),
    ("quat_pow", ([[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0]], [2.0, np.nan]), r"t contains NaN or inf at batch index \(1,\)"),
]  # fmt: skip


@pytest.mark.parametrize(("name", "args", "match"), BAD, ids=[f"{b[0]}-{i}" for i, b in enumerate(BAD)])
def test_errors_on_every_backend(xp, name, args, match):
    """The same named ValueError on NumPy, torch and JAX (batch index
    included); on Dask, whose values exist only when computed, and on
    array_api_strict (the convention of test_backends.py's
    test_strict_invalid_elements_are_nan) element 1 is NaN and element 0 is
    right."""
    arrays = [xp.asarray(np.asarray(a, dtype=np.float64)) for a in args]
    f = getattr(rk, name)
    if xp.library not in ("dask", "array_api_strict"):
        with pytest.raises(ValueError, match=rf"^{name}: " + match):
            f(*arrays)
        return
    out = f(*arrays)
    if xp.library == "dask":  # the gufunc's invalid flag, raised in Dask's worker threads
        with pytest.warns(RuntimeWarning, match="invalid value"):
            got = xp.to_numpy(out)
    else:
        assert xp.check(out, xp.np_dtype) is None
        got = xp.to_numpy(out)
    assert np.isnan(got[1]).all() and np.isfinite(got[0]).all()
    np.testing.assert_array_equal(got[0], f(*(np.asarray(a)[0] for a in args)))
