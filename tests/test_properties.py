"""Properties of rotations on hypothesis strategies that always include the
hard regimes (identity, θ ≈ 1e-8, θ ≈ π, exact π, w ≈ 0, huge and tiny
quaternion norms).  Tolerances: every quantity compared is unit-scale (or
scaled by |v|), computed through at most a few rounded products, so a small
multiple of eps bounds each; the multiples are stated per check."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import example, given, settings
from hypothesis import strategies as st

import rigidkit as rk
from strategies import scaled_quats, unit_quats, vectors

EPS = np.finfo(np.float64).eps
settings.register_profile("rigidkit", max_examples=200, deadline=None)
settings.load_profile("rigidkit")


TINY = np.finfo(np.float64).smallest_subnormal


def vtol(v, k):
    """k eps of |v|, plus a few subnormal steps (below the normal range
    products lose relative precision, never absolute)."""
    return k * EPS * np.abs(v).max() * math.sqrt(3) + 8 * TINY


def close(a, b, k):
    """max |a − b| ≤ k eps."""
    err = np.abs(np.asarray(a) - np.asarray(b)).max()
    assert err <= k * EPS, f"{err / EPS:.2f} eps > {k} eps"


@given(unit_quats())
@example(np.array([0.0, 1.0, 0.0, 0.0]))  # exact π about x
@example(np.array([1.0, 0.0, 0.0, 0.0]))
def test_matrix_is_a_rotation(q):
    R = rk.matrix_from_quat(q)
    close(R @ R.T, np.eye(3), 8)  # R entries within 4 eps; RRᵀ sums three products
    assert abs(np.linalg.det(R) - 1) <= 16 * EPS
    assert rk.is_rotation(R)


@given(unit_quats())
def test_q_and_minus_q_give_the_same_matrix(q):
    np.testing.assert_array_equal(rk.matrix_from_quat(q), rk.matrix_from_quat(-q))  # the formula is even in q


@given(unit_quats())
@example(np.array([0.0, 0.0, 0.6, 0.8]))  # w = 0: the canonical sign needs the tie-break
def test_round_trip_matrix_quat(q):
    R = rk.matrix_from_quat(q)
    q2 = rk.quat_from_matrix(R)
    assert q2[0] >= 0
    close(q2, rk.quat_canonical(q), 8)  # two conversions of ≤ 4 eps each
    close(rk.matrix_from_quat(q2), R, 8)


@given(unit_quats(), unit_quats())
def test_quat_mul_matches_matrix_product(p, q):
    lhs = rk.matrix_from_quat(rk.quat_mul(p, q))
    rhs = rk.matrix_mul(rk.matrix_from_quat(p), rk.matrix_from_quat(q))
    close(lhs, rhs, 16)  # 4 (product) + 4 (conversion) vs 2·4 + 3 (matrix product)


@given(unit_quats(), unit_quats(), unit_quats())
def test_associativity(p, q, r):
    a = rk.quat_mul(rk.quat_mul(p, q), r)
    b = rk.quat_mul(p, rk.quat_mul(q, r))
    close(a, b, 8)  # same sign: the Hamilton product is associative, each side ≤ 2·4 eps
    A = rk.matrix_mul(rk.matrix_mul(*rk.matrix_from_quat(np.stack([p, q]))), rk.matrix_from_quat(r))
    B = rk.matrix_mul(rk.matrix_from_quat(p), rk.matrix_mul(*rk.matrix_from_quat(np.stack([q, r]))))
    close(A, B, 16)


@given(unit_quats())
def test_identity_and_inverse(q):
    e = rk.quat_identity()
    close(rk.quat_mul(q, e), rk.quat_normalize(q), 2)
    close(rk.quat_mul(e, q), rk.quat_normalize(q), 2)
    close(rk.quat_mul(q, rk.quat_inv(q)), e, 4)
    close(rk.quat_mul(rk.quat_conj(q), q), e, 4)
    R = rk.matrix_from_quat(q)
    close(rk.matrix_mul(R, rk.matrix_inv(R)), np.eye(3), 8)
    close(rk.matrix_from_quat(rk.quat_inv(q)), rk.matrix_inv(R), 8)


@given(unit_quats(), unit_quats())
def test_closure(p, q):
    R = rk.matrix_mul(rk.matrix_from_quat(p), rk.matrix_from_quat(q))
    assert rk.is_rotation(R)
    assert abs(np.linalg.norm(rk.quat_mul(p, q)) - 1) <= 2 * EPS


@given(unit_quats(), vectors())
def test_quat_apply_matches_matrix(q, v):
    a = rk.quat_apply(q, v)
    b = rk.matrix_apply(rk.matrix_from_quat(q), v)
    assert np.abs(a - b).max() <= vtol(v, 12)  # ≤ 4 eps of |v| for quat_apply, ≤ 8 for R (4 eps entries) times v
    n = np.abs(v).max()
    if n > 0:  # rotations keep lengths (norms taken of v/n, so nothing underflows)
        assert abs(np.linalg.norm(a / n) - np.linalg.norm(v / n)) <= 8 * EPS * math.sqrt(3) + 8 * TINY / n


@given(scaled_quats(), vectors())
def test_non_unit_quaternions_are_normalised(q, v):
    u = q / np.linalg.norm(q / np.abs(q).max()) / np.abs(q).max()  # careful unit version
    close(rk.matrix_from_quat(q), rk.matrix_from_quat(u), 8)
    close(rk.quat_normalize(q), u, 4)
    assert np.abs(rk.quat_apply(q, v) - rk.quat_apply(u, v)).max() <= vtol(v, 12)


@given(st.floats(-1e4, 1e4, allow_nan=False), st.sampled_from([rk.rotx, rk.roty, rk.rotz]))
@example(math.pi, rk.rotz)
def test_elementary_inverse_and_axis(theta, rot):
    R = rot(theta)
    np.testing.assert_array_equal(rot(-theta), R.T)  # sin is odd, cos even: exactly
    axis = {rk.rotx: 0, rk.roty: 1, rk.rotz: 2}[rot]
    e = np.eye(3)[axis]
    np.testing.assert_array_equal(R @ e, e)  # the axis is invariant


@given(st.floats(-720, 720, allow_nan=False))
def test_degrees_match_radians(deg):
    a = rk.rotz(deg, degrees=True)
    b = rk.rotz(math.radians(deg))
    # math.radians rounds θ; a relative error of eps in θ moves entries by ≤ |θ| eps.
    close(a, b, 4 + abs(math.radians(deg)))


@given(st.lists(st.floats(-10, 10, allow_nan=False), min_size=3, max_size=3))
def test_skew_vee(v):
    v = np.array(v)
    np.testing.assert_array_equal(rk.vee(rk.skew(v)), v)
