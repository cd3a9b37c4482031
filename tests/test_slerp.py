"""slerp: end points, the shorter arc, constant angular velocity, nearby and
opposite rotations, and the mpmath oracle."""

from __future__ import annotations

import math

import mpmath as mp
import numpy as np
import pytest

import oracle
import rigidkit as rk
from strategies import regimes, uniform_quats

EPS = float(np.finfo(np.float64).eps)


def angle_between(p, q):
    """Geodesic distance of two unit quaternions, accurately (atan2 form)."""
    r = rk.quat_mul(rk.quat_conj(p), q)
    return 2 * np.arctan2(np.linalg.norm(r[..., 1:], axis=-1), np.abs(r[..., 0]))


def test_end_points():
    rng = np.random.default_rng(1)
    p, q = uniform_quats(rng, 200), uniform_quats(rng, 200)
    q = np.where((np.sum(p * q, axis=-1) < 0)[:, None], -q, q)  # so that ±q1 is q1
    # p ⊗ identity and p ⊗ (p* ⊗ q) are a couple of roundings from p and q.
    np.testing.assert_allclose(rk.slerp(p, q, 0.0), p, rtol=0, atol=4 * EPS)
    np.testing.assert_allclose(rk.slerp(p, q, 1.0), q, rtol=0, atol=8 * EPS)


def test_shorter_arc():
    p = rk.quat_identity()
    q = rk.quat_from_axis_angle(3.0, [0.0, 0.0, 1.0])
    # −q is the same rotation; the path is the shorter one either way.
    np.testing.assert_allclose(rk.slerp(p, -q, 0.5), rk.slerp(p, q, 0.5), rtol=0, atol=2 * EPS)
    assert abs(angle_between(p, rk.slerp(p, -q, 0.5)) - 1.5) <= 8 * EPS


@pytest.mark.parametrize("theta", [1e-12, 1e-6, 0.3, 2.0, math.pi - 1e-6])
def test_constant_angular_velocity(theta):
    axis = np.array([1.0, -2.0, 2.0]) / 3
    p = rk.quat_from_axis_angle(0.7, [0.0, 1.0, 0.0])
    q = rk.quat_mul(p, rk.quat_from_axis_angle(theta, axis))
    t = np.linspace(-0.5, 1.5, 21)
    t = t[np.abs(t) * theta < math.pi - 1e-3]  # beyond a half turn the canonical angle folds back
    path = rk.slerp(p, q, t)
    # The rotation from p grows linearly in t, about the one axis.
    rel = rk.quat_mul(rk.quat_conj(p), path)
    angles, axes = rk.axis_angle_from_quat(rel)
    want = np.abs(t) * theta
    assert np.all(np.abs(angles - want) <= 16 * EPS * np.maximum(want, 1.0) + 8 * EPS * theta)
    # The axis, read back through p* ⊗ path (a product rounded to eps of 1),
    # is known only to about eps / (angle): compare where that is small.
    moving = want > 0.1
    flip = np.where(t[moving, None] < 0, -1.0, 1.0)
    atol = 16 * EPS / want[moving, None]
    assert np.all(np.abs(axes[moving] * flip - axis) <= atol)


def test_tiny_steps_keep_relative_accuracy():
    # Between rotations 1e-300 apart the step is still resolved (no 1 − cos).
    p = rk.quat_identity()
    q = np.array([1.0, 1e-300, 0.0, 0.0])
    mid = rk.slerp(p, q, 0.25)
    assert abs(mid[1] - 0.25e-300) <= 4 * EPS * 0.25e-300


def test_opposite_rotations_take_the_given_sign():
    p = rk.quat_identity()
    q = np.array([0.0, 0.0, 0.0, 1.0])  # a half turn: p·q = 0
    mid = rk.slerp(p, q, 0.5)
    np.testing.assert_allclose(mid, [math.sqrt(0.5), 0, 0, math.sqrt(0.5)], rtol=0, atol=2 * EPS)


def test_oracle():
    rng = np.random.default_rng(7)
    rg = regimes(rng, n=12)
    p = np.concatenate([rg["uniform"], rg["theta=1e-8"], rg["near pi"], rg["exact pi"]])
    q = np.concatenate([uniform_quats(rng, len(rg["uniform"])), rg["theta=1e-k"][: len(rg["theta=1e-8"])],
                        rg["uniform"][: len(rg["near pi"])], rg["w ~ 0"][: len(rg["exact pi"])]])  # fmt: skip
    q = q[: len(p)]
    p = p[: len(q)]
    t = rng.uniform(-0.25, 1.25, len(p))
    got = rk.slerp(p, q, t)
    worst = 0.0
    for i in range(len(p)):
        a, b = oracle.quat_unit(p[i]), oracle.quat_unit(q[i])
        if sum(x * y for x, y in zip(a, b)) < 0:
            b = [-x for x in b]
        r = oracle.quat_mul([a[0], -a[1], -a[2], -a[3]], b)
        s = mp.sqrt(r[1] ** 2 + r[2] ** 2 + r[3] ** 2)
        phi = mp.atan2(s, r[0])
        tt = mp.mpf(float(t[i]))
        rt = [mp.cos(tt * phi)] + ([mp.sin(tt * phi) / s * c for c in r[1:]] if s else [mp.mpf(0)] * 3)
        ref = oracle.quat_mul(a, rt)
        worst = max(worst, oracle.abs_err_eps(got[i], ref, np.float64))
    assert worst <= 4, worst


def test_bad_input():
    with pytest.raises(ValueError, match="zero"):
        rk.slerp([0.0, 0.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0], 0.5)
    with pytest.raises(ValueError, match="NaN or inf"):
        rk.slerp([1.0, 0.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0], np.inf)
