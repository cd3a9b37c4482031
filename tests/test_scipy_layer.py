"""rigidkit.scipy beside scipy itself, for what scipy's own suite
(tests/test_scipy_suite.py) does not pin down: the claims of
rigidkit.scipy.DIFFERENCES (exact Euler angles near the lock, where scipy's
are not; the quaternion sign; the same random draws) and the gimbal-lock
warning rule."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

sst = pytest.importorskip("scipy.spatial.transform")

import rigidkit as rk  # noqa: E402
from rigidkit.scipy import DIFFERENCES, Rotation  # noqa: E402

EPS = np.finfo(np.float64).eps


def test_random_draws_are_scipys():
    a = Rotation.random(50, rng=np.random.default_rng(7)).as_quat()
    b = sst.Rotation.random(50, rng=np.random.default_rng(7)).as_quat()
    # The same four normals per rotation, normalised by each library: the
    # quotient q/|q| is correctly rounded up to the norm's rounding (2 eps).
    np.testing.assert_allclose(a, b, rtol=0, atol=2 * EPS)


@pytest.mark.parametrize("seq", ["zyx", "XYZ", "zxz", "YXY"])
def test_euler_near_lock_rebuilds_where_scipys_does_not(seq):
    """1e-9 rad from the lock: rigidkit's angles rebuild R to a few eps
    (DESIGN's 4 eps on unit-scale outputs, plus the rebuild's own rounding:
    8 eps), scipy's (third angle set to 0 within 1e-7 of the lock) do not."""
    proper = seq[0].lower() == seq[2].lower()
    mid = 1e-9 if proper else np.pi / 2 - 1e-9
    R = Rotation.from_euler(seq, [0.3, mid, 0.2])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        ours = R.as_euler(seq)
        theirs = sst.Rotation.from_quat(R.as_quat()).as_euler(seq)
    M = R.as_matrix()
    err_ours = np.abs(Rotation.from_euler(seq, ours).as_matrix() - M).max()
    err_theirs = np.abs(Rotation.from_euler(seq, theirs).as_matrix() - M).max()
    assert err_ours <= 8 * EPS
    assert err_theirs > 1e3 * EPS  # the difference DIFFERENCES states is real
    assert "as_euler near gimbal lock" in DIFFERENCES


@pytest.mark.parametrize("degrees", [False, True])
def test_lock_warning_follows_scipys_rule(degrees):
    k = 180 / np.pi if degrees else 1.0
    at = Rotation.from_euler("zyx", [0.3, np.pi / 2 - 5e-8, 0.2])
    away = Rotation.from_euler("zyx", [0.3, np.pi / 2 - 5e-7, 0.2])
    with pytest.warns(UserWarning, match="Gimbal lock"):
        at.as_euler("zyx", degrees=degrees)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        a = away.as_euler("zyx", degrees=degrees)
        at.as_euler("zyx", degrees=degrees, suppress_warnings=True)
    assert abs(a[1] - k * (np.pi / 2 - 5e-7)) < 1e-9 * k


def test_quaternions_are_the_same_rotations_as_scipys():
    rng = np.random.default_rng(3)
    e = rng.uniform(-3, 3, (200, 3))
    v = rng.normal(size=(200, 3)) * 3
    pairs = [
        (Rotation.from_euler("xyz", e), sst.Rotation.from_euler("xyz", e)),
        (Rotation.from_rotvec(v), sst.Rotation.from_rotvec(v)),
        (Rotation.from_rotvec(v) ** 0.7, sst.Rotation.from_rotvec(v) ** 0.7),
    ]
    for ours, theirs in pairs:
        # canonical=True is one quaternion per rotation: the same to a few eps
        np.testing.assert_allclose(ours.as_quat(canonical=True), theirs.as_quat(canonical=True), rtol=0, atol=8 * EPS)
    q = rng.normal(size=(200, 4))
    # from_quat, from_matrix and products keep scipy's sign exactly as stored
    np.testing.assert_allclose(Rotation.from_quat(q).as_quat(), sst.Rotation.from_quat(q).as_quat(), rtol=0, atol=2 * EPS)
    M = sst.Rotation.from_quat(q).as_matrix()
    np.testing.assert_allclose(Rotation.from_matrix(M).as_quat(), sst.Rotation.from_matrix(M).as_quat(), rtol=0, atol=8 * EPS)
    a, b = Rotation.from_quat(q), Rotation.from_quat(q[::-1])
    sa, sb = sst.Rotation.from_quat(q), sst.Rotation.from_quat(q[::-1])
    np.testing.assert_allclose((a * b).as_quat(), (sa * sb).as_quat(), rtol=0, atol=8 * EPS)
    np.testing.assert_allclose(a.inv().as_quat(), sa.inv().as_quat(), rtol=0, atol=2 * EPS)


def test_align_vectors_undetermined_raises():
    a = np.array([[1.0, 0.0, 0.0], [2.0, 0.0, 0.0]])
    with pytest.raises(ValueError, match="not determined"):
        Rotation.align_vectors(a, a)


@pytest.mark.parametrize("scalar_first", [False, True])
@pytest.mark.parametrize("make", ["from_quat", "constructor"])
def test_construction_leaves_the_input_alone_and_normalises(make, scalar_first):
    """from_quat and Rotation(quat) normalise a reordered copy in place (the
    layer's fast path): the caller's array is untouched, the result is
    scipy's to the normalisation's rounding (2 eps), and an invalid element
    is named from the caller's data (zero norm: scipy's message)."""
    q = np.random.default_rng(11).normal(size=(7, 4)) * 3.0
    q0 = q.copy()
    build = Rotation.from_quat if make == "from_quat" else Rotation
    ours = build(q, scalar_first=scalar_first).as_quat(scalar_first=scalar_first)
    theirs = sst.Rotation.from_quat(q, scalar_first=scalar_first).as_quat(scalar_first=scalar_first)
    assert np.array_equal(q, q0)
    np.testing.assert_allclose(ours, theirs, rtol=0, atol=2 * EPS)
    q[3] = 0.0
    with pytest.raises(ValueError, match="Found zero norm quaternions in `quat`"):
        build(q, scalar_first=scalar_first)


@pytest.mark.parametrize("bad, message", [(np.nan, "non-finite"), (np.inf, "non-finite"), (0.0, "zero norm")])
def test_unnormalised_construction_refuses_what_the_conversions_cannot_read(bad, message):
    """``Rotation(q, normalize=False)`` keeps q as given, but the stored
    NumPy quaternions are read by the gufuncs without an error state
    (``_direct``): an invalid one must be refused here, with scipy's kind of
    message, rather than come back later as NaN and a RuntimeWarning."""
    q = np.random.default_rng(12).normal(size=(5, 4))
    q /= np.linalg.norm(q, axis=-1, keepdims=True)
    kept = Rotation(q, normalize=False)
    assert np.array_equal(kept.as_quat(), q)
    if bad == 0.0:
        q[2] = 0.0
    else:
        q[2, 1] = bad
    with pytest.raises(ValueError, match=f"Found {message} quaternions in `quat`"):
        Rotation(q, normalize=False)


def test_direct_conversions_of_stored_quaternions_equal_the_checked_calls():
    """The conversions that call the gufunc straight (``_direct``) give the
    bits of the public functions, which run under the error state."""
    q = np.random.default_rng(13).normal(size=(64, 4))
    r, s = Rotation.from_quat(q), Rotation.from_quat(q[::-1])
    w = r.as_quat(scalar_first=True)
    assert np.array_equal(r.as_matrix(), rk.matrix_from_quat(w))
    assert np.array_equal(r.as_rotvec(), rk.rotvec_from_quat(w))
    assert np.array_equal(r.magnitude(), rk.axis_angle_from_quat(w)[0])
    assert np.array_equal(r.inv().as_quat(scalar_first=True), rk.quat_conj(w))
    product = rk.quat_normalize(rk.quat_mul(w, s.as_quat(scalar_first=True)))
    assert np.array_equal((r * s).as_quat(scalar_first=True), product)
    with pytest.raises(ValueError, match="Cannot broadcast"):
        r * r[:3]


@pytest.mark.parametrize("n", [5, 4096, 5000])
def test_as_quat_reorders_exactly_on_both_sides_of_the_kernel_threshold(n):
    """as_quat copies the stored components into scalar-last order with
    np.take below 4096 quaternions and the quat_to_xyzw kernel from there:
    the same bits either way, and a new array."""
    q = np.random.default_rng(14).normal(size=(n, 4))
    r = Rotation.from_quat(q)
    w = r.as_quat(scalar_first=True)
    out = r.as_quat()
    assert np.array_equal(out, np.roll(w, -1, axis=-1))
    out[0] = 0.0
    assert np.array_equal(r.as_quat(scalar_first=True), w)  # not a view of the stored data
    assert np.array_equal(Rotation.from_quat(q).as_quat(scalar_first=True), rk.quat_normalize(np.roll(q, 1, axis=-1)))
