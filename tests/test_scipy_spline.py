"""rigidkit.scipy's RotationSpline against scipy's: the same results, types
and errors.  (scipy's own test_rotation_spline.py runs against it through
tests/scipy_suite.py once rigidkit.scipy exports it.)"""

from __future__ import annotations

import numpy as np
import pytest

from rigidkit.scipy import Rotation
from rigidkit.scipy._spline import RotationSpline

sst = pytest.importorskip("scipy.spatial.transform")

EPS = np.finfo(np.float64).eps


def _data(seed=0, n=6):
    rng = np.random.default_rng(seed)
    times = np.cumsum(rng.uniform(0.5, 2.0, n))
    xyzw = sst.Rotation.random(n, rng=rng).as_quat()
    return times, xyzw


def _pair(times, xyzw):
    return RotationSpline(times, Rotation.from_quat(xyzw)), sst.RotationSpline(times, sst.Rotation.from_quat(xyzw))


def test_types_and_shapes():
    times, xyzw = _data()
    ours, _ = _pair(times, xyzw)
    one = ours(times[1] + 0.1)
    assert isinstance(one, Rotation) and one.single
    many = ours(times)
    assert isinstance(many, Rotation) and len(many) == len(times)
    for order in (1, 2):
        assert isinstance(ours(times, order), np.ndarray) and ours(times, order).shape == (len(times), 3)
        assert ours(times[0], order).shape == (3,)
    assert ours.times is not None and ours.rotations is not None


def test_agrees_with_scipy(monkeypatch):
    """scipy iterated to rounding (TOL = 0): the same spline to a few eps
    (the bounds of tests/test_spline.py's scipy comparison)."""
    monkeypatch.setattr(sst.RotationSpline, "TOL", 0.0)
    monkeypatch.setattr(sst.RotationSpline, "MAX_ITER", 200)
    times, xyzw = _data(1)
    ours, ref = _pair(times, xyzw)
    h = np.diff(times)
    rng = np.random.default_rng(2)
    i = rng.integers(0, len(h), 40)
    t = np.concatenate([times[i] + h[i] * rng.uniform(0.2, 0.95, 40), [times[0] - 0.5, times[-1] + 0.5]])
    a, b = ours(t).as_matrix(), ref(t).as_matrix()
    assert np.max(np.abs(a - b)) <= 32 * EPS
    W = np.max(np.abs(ref(times, 1)))
    A = np.max(np.abs(ref(t, 2)))
    assert np.max(np.abs(ours(t, 1) - ref(t, 1))) <= 32 * EPS * W
    assert np.max(np.abs(ours(t, 2) - ref(t, 2))) <= 64 * EPS * A


def test_agrees_with_scipy_as_shipped():
    """scipy stops its fixed-point iteration when a step is under a relative
    1e-9 (or after 10 steps); its error is then the step over (1 − the
    contraction), which for random keys (increments up to π) is ~1e-8: agreement
    to 1e-6, a sanity bound, not an accuracy claim (see test_agrees_with_scipy)."""
    times, xyzw = _data(3)
    ours, ref = _pair(times, xyzw)
    t = np.linspace(times[0], times[-1], 50)
    assert np.max(np.abs(ours(t).as_matrix() - ref(t).as_matrix())) <= 1e-6
    assert np.max(np.abs(ours(t, 1) - ref(t, 1))) <= 1e-6 * (1 + np.max(np.abs(ref(t, 1))))


def _error(f):
    try:
        f()
    except Exception as e:  # noqa: BLE001 - the type and message are compared
        return type(e), str(e)
    return None


@pytest.mark.parametrize(
    "case",
    [
        "one rotation",
        "single rotation",
        "times 2-D",
        "too few times",
        "not increasing",
        "order -1",
        "order 3",
        "t 2-D",
        "2-D rotations",
    ],
)
def test_errors_as_scipy(case):
    times, xyzw = _data(0, n=10)
    t = np.arange(10.0)

    def make(mod, R):
        if case == "one rotation":
            return lambda: mod.RotationSpline([1.0], R.from_quat(xyzw[:1]))
        if case == "single rotation":
            return lambda: mod.RotationSpline([1.0], R.from_quat(xyzw[0]))
        if case == "times 2-D":
            return lambda: mod.RotationSpline(t.reshape(5, 2), R.from_quat(xyzw))
        if case == "too few times":
            return lambda: mod.RotationSpline(t[:9], R.from_quat(xyzw))
        if case == "not increasing":
            bad = t.copy()
            bad[5] = 0
            return lambda: mod.RotationSpline(bad, R.from_quat(xyzw))
        if case == "2-D rotations":
            return lambda: mod.RotationSpline(np.arange(2), R.from_quat(np.array([[[0.0, 0, 0, 1], [1, 0, 0, 0]]])))
        s = mod.RotationSpline(t, R.from_quat(xyzw))
        if case == "order -1":
            return lambda: s(1.0, -1)
        if case == "order 3":
            return lambda: s(1.0, 3)
        if case == "t 2-D":
            return lambda: s(t.reshape(5, 2))
        raise AssertionError(case)

    ours = _error(make(__import__("rigidkit.scipy._spline", fromlist=["x"]), Rotation))
    theirs = _error(make(sst, sst.Rotation))
    assert theirs is not None and ours == theirs


def test_array_api_inputs_become_numpy():
    """scipy's RotationSpline converts any array to NumPy and returns NumPy
    (its test_xp_errors); so does this one."""
    torch = pytest.importorskip("torch")
    times, xyzw = _data(0, n=2)
    s = RotationSpline(torch.asarray([0.0, 10.0]), Rotation.from_quat(torch.asarray(xyzw)))
    out = s(torch.asarray([0.5, 1.5]))
    assert isinstance(out.as_quat(), np.ndarray)
    assert isinstance(s(torch.asarray([0.5]), 1), np.ndarray)
