"""Poses (homogeneous transforms): the group properties of transform_mul and
transform_inv, transform_apply against the 4×4 product on homogeneous
coordinates, exp and log of SE(3) as inverses of each other in every regime
of the rotation (θ ≈ 0, 1e-8, π − 1e-8, exactly π), screw interpolation, and
the frame bookkeeping T_AB T_BC = T_AC worked out by hand.

Tolerances are multiples of eps times the scale of what is compared: 1 for
rotation blocks, 1 + |p| for translations (a translation is a short sum of
products of unit-scale entries with the operands' translations)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

import rigidkit as rk
from strategies import unit_axes, unit_quats, vectors

EPS = np.finfo(np.float64).eps
settings.register_profile("rigidkit", max_examples=200, deadline=None)
settings.load_profile("rigidkit")


def transform(q, p):
    return rk.transform_from(rk.matrix_from_quat(q), p)


def assert_transforms_close(A, B, k, scale=1.0):
    """Rotation blocks within k eps, translations within k eps of scale, last rows exact."""
    A, B = np.asarray(A), np.asarray(B)
    err_R = np.abs(A[..., :3, :3] - B[..., :3, :3]).max()
    err_p = np.abs(A[..., :3, 3] - B[..., :3, 3]).max()
    assert err_R <= k * EPS, f"rotation {err_R / EPS:.2f} eps > {k}"
    assert err_p <= k * EPS * scale, f"translation {err_p / (EPS * scale):.2f} eps of {scale:.3g} > {k}"
    np.testing.assert_array_equal(A[..., 3, :], np.broadcast_to([0.0, 0.0, 0.0, 1.0], A[..., 3, :].shape))


def _scale(*ps):
    return 1.0 + sum(float(np.abs(p).max()) for p in ps)


HALF_TURN_X = np.array([0.0, 1.0, 0.0, 0.0])  # exactly π about x
IDENTITY = np.array([1.0, 0.0, 0.0, 0.0])
P0 = np.array([1.0, -2.0, 3.0])


# --------------------------------------------------------------------------
# The group: composition, inverse, action on points.
# --------------------------------------------------------------------------


@given(unit_quats(), unit_quats(), unit_quats(), vectors(), vectors(), vectors())
@example(HALF_TURN_X, IDENTITY, HALF_TURN_X, P0, P0, -P0)
def test_transform_mul_is_associative(qa, qb, qc, pa, pb, pc):
    A, B, C = transform(qa, pa), transform(qb, pb), transform(qc, pc)
    left = rk.transform_mul(rk.transform_mul(A, B), C)
    right = rk.transform_mul(A, rk.transform_mul(B, C))
    # Each side: a product of three rotations (a few eps), translations summed
    # through two products of unit-scale blocks.
    assert_transforms_close(left, right, 12, _scale(pa, pb, pc))


@given(unit_quats(), vectors())
@example(HALF_TURN_X, P0)
@example(IDENTITY, np.zeros(3))
def test_transform_inv_is_the_inverse(q, p):
    T = transform(q, p)
    Ti = rk.transform_inv(T)
    I = np.eye(4)
    assert_transforms_close(rk.transform_mul(T, Ti), I, 8, _scale(p))
    assert_transforms_close(rk.transform_mul(Ti, T), I, 8, _scale(p))
    # The inverse of the inverse is T again: transposing is exact, −Rᵀp then R(−Rᵀp) a few roundings.
    assert_transforms_close(rk.transform_inv(Ti), T, 8, _scale(p))
    np.testing.assert_array_equal(Ti[:3, :3], T[:3, :3].T)


@given(unit_quats(), vectors(), vectors())
def test_transform_apply_is_the_homogeneous_product(q, p, x):
    T = transform(q, p)
    expected = (T @ np.append(x, 1.0))[:3]
    got = rk.transform_apply(T, x)
    assert np.abs(got - expected).max() <= 4 * EPS * _scale(p, x)
    # Points go through a composition one transform at a time.
    T2 = transform(q[::-1], x)
    chained = rk.transform_apply(T, rk.transform_apply(T2, p))
    assert np.abs(rk.transform_apply(rk.transform_mul(T, T2), p) - chained).max() <= 12 * EPS * _scale(p, x, p)


def test_transform_mul_is_the_4x4_product():
    rng = np.random.default_rng(1)
    A = transform(rng.normal(size=(50, 4)), rng.normal(size=(50, 3)))
    B = transform(rng.normal(size=(50, 4)), rng.normal(size=(50, 3)))
    assert_transforms_close(rk.transform_mul(A, B), A @ B, 4, 4.0)


def test_vectors_rotate_with_the_rotation_block():
    """transform_apply moves points; free vectors use matrix_apply on the block."""
    T = rk.transform_from(rk.rotz(90, degrees=True), [5.0, 0.0, 0.0])
    np.testing.assert_array_equal(rk.transform_apply(T, [1.0, 0.0, 0.0]), [5.0, 1.0, 0.0])
    np.testing.assert_array_equal(rk.matrix_apply(T[:3, :3], [1.0, 0.0, 0.0]), [0.0, 1.0, 0.0])


def test_mul_apply_are_algebra_on_the_top_rows():
    """As matrix_mul: no transform check, the last rows are not read.
    (transform_inv's rigid formula is the inverse of a transform only: it
    checks its input, see test_errors.py.)"""
    M = np.arange(16.0).reshape(4, 4)
    out = rk.transform_mul(M, np.eye(4))
    np.testing.assert_array_equal(out[:3], M[:3])
    np.testing.assert_array_equal(out[3], [0.0, 0.0, 0.0, 1.0])
    np.testing.assert_array_equal(rk.transform_apply(M, [0.0, 0.0, 0.0]), M[:3, 3])


# --------------------------------------------------------------------------
# The lecture's bookkeeping: T_AB T_BC = T_AC, worked out from the frames.
# --------------------------------------------------------------------------


def test_chain_rule_from_the_frames():
    # B: A turned 90° about z_A, origin at (1, 0, 0) in A.  C: B turned 90°
    # about x_B, origin at (0, 2, 0) in B.  By hand: C's axes in A are
    # x_C = y_A, y_C = z_A, z_C = x_A (x_C = x_B = y_A; y_C = z_B = z_A;
    # z_C = −y_B = x_A), and C's origin is (1, 0, 0) + 2 y_B = (1, 0, 0) + 2(−x_A).
    T_AB = rk.transform_from(rk.rotz(90, degrees=True), [1.0, 0.0, 0.0])
    T_BC = rk.transform_from(rk.rotx(90, degrees=True), [0.0, 2.0, 0.0])
    T_AC = np.array([[0.0, 0.0, 1.0, -1.0], [1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 0.0, 1.0]])
    np.testing.assert_array_equal(rk.transform_mul(T_AB, T_BC), T_AC)
    # The inverse swaps the letters: T_BC = T_BA T_AC.
    np.testing.assert_array_equal(rk.transform_mul(rk.transform_inv(T_AB), T_AC), T_BC)
    # A point fixed in C (its x axis tip) in A, both ways.
    p_C = [1.0, 0.0, 0.0]
    np.testing.assert_array_equal(rk.transform_apply(T_AC, p_C), [-1.0, 1.0, 0.0])
    np.testing.assert_array_equal(rk.transform_apply(T_AB, rk.transform_apply(T_BC, p_C)), [-1.0, 1.0, 0.0])


def test_from_and_parts_round_trip():
    R, p = rk.rotx(0.3), np.array([1.0, 2.0, 3.0])
    T = rk.transform_from(R, p)
    R2, p2 = rk.transform_parts(T)
    assert R2.tobytes() == R.tobytes() and p2.tobytes() == p.tobytes()  # copied as given
    R2[0, 0] = 7.0  # a copy, not a view
    assert T[0, 0] == R[0, 0]
    # Broadcasting: one rotation, many positions.
    assert rk.transform_from(R, np.zeros((5, 3))).shape == (5, 4, 4)


def test_is_transform():
    T = rk.transform_from(rk.rotx(0.3), [1.0, 2.0, 3.0])
    tol = rk.rotation_tolerance(np.float64)
    bad_row, near_row, reflection = T.copy(), T.copy(), T.copy()
    bad_row[3, 1] = 2 * tol
    near_row[3, 3] += tol / 2
    reflection[:3, 2] *= -1
    nan = T.copy()
    nan[1, 3] = np.nan
    np.testing.assert_array_equal(rk.is_transform(np.stack([T, bad_row, near_row, reflection, nan, 2 * T])),
                                  [True, False, True, False, False, False])  # fmt: skip
    assert rk.is_transform(bad_row, tol=4 * tol)
    assert rk.is_transform(T.astype(np.float32)).dtype == bool


def test_transform_from_rejects_non_rotations():
    R = np.stack([rk.rotx(0.1), 1.01 * rk.rotx(0.2)])
    with pytest.raises(ValueError, match=r"R_AB is not a rotation matrix at batch index \(1,\)"):
        rk.transform_from(R, np.zeros(3))
    with pytest.raises(ValueError, match=r"reflection"):
        rk.transform_from(np.diag([1.0, 1.0, -1.0]), np.zeros(3))
    assert rk.transform_from(1.01 * rk.rotx(0.2), np.zeros(3), tol=0.1).shape == (4, 4)


def test_log_rejects_non_transforms():
    T = rk.transform_from(rk.rotx(0.3), [1.0, 2.0, 3.0])
    T[3, 0] = 0.5
    with pytest.raises(ValueError, match=r"T_AB is not a homogeneous transform: its last row"):
        rk.transform_log(T)
    with pytest.raises(ValueError, match=r"rotation block T_AB\[..., :3, :3\] is not a rotation"):
        rk.transform_parts(np.diag([1.0, 2.0, 1.0, 1.0]))


# --------------------------------------------------------------------------
# exp and log of SE(3).
# --------------------------------------------------------------------------


@given(unit_quats(), vectors())
@example(HALF_TURN_X, P0)
@example(np.array([0.0, 0.6, 0.0, -0.8]), np.zeros(3))  # exactly π about a zero-component axis
@example(IDENTITY, P0)
@example(np.array([math.cos(5e-9), math.sin(5e-9), 0.0, 0.0]), P0)  # θ = 1e-8
def test_exp_of_log_is_the_identity(q, p):
    T = transform(q, p)
    xi = rk.transform_log(T)
    assert np.linalg.norm(xi[:3]) <= math.pi * (1 + 2 * EPS)
    # log then exp: a rotation vector and back (a few eps, as
    # rotvec_from_matrix ∘ matrix_from_rotvec), V⁻¹ then V on p.
    assert_transforms_close(rk.transform_exp(xi), T, 16, _scale(p))


def _twists():
    """(ω, v) with |ω| < π: every regime of the angle except the half turn itself."""
    theta = st.one_of(
        st.sampled_from([0.0, 1e-300, 1e-8, 1e-4, 1.0, 2.0, math.pi - 1e-8]),
        st.floats(1e-12, 1e-4),
        st.floats(2.0 - 1e-6, 2.0 + 1e-6),  # the series threshold
        st.floats(0.0, math.pi - 1e-6),
    )
    return st.builds(lambda t, a, v: np.concatenate([t * a, v]), theta, unit_axes(), vectors())


@given(_twists())
@example(np.array([0.0, 0.0, math.pi - 1e-8, 1.0, 2.0, 3.0]))
@example(np.array([1e-8, 0.0, 0.0, 0.0, 1e-300, 0.0]))
def test_log_of_exp_is_the_identity(xi):
    back = rk.transform_log(rk.transform_exp(xi))
    theta = np.abs(xi[:3]).max()
    # ω: relative, as rotvec_from_matrix ∘ matrix_from_rotvec (a few eps each
    # way; near π an absolute few eps on θ, which is still ≤ 16 eps θ).  v:
    # V v rounded to a few eps of |v|, then V⁻¹ (norm ≤ 2.5 for θ ≤ π) with
    # the rounded ω.
    assert np.abs(back[:3] - xi[:3]).max() <= 16 * EPS * theta + 8 * np.finfo(float).smallest_subnormal
    assert np.abs(back[3:] - xi[3:]).max() <= 32 * EPS * (1.0 + np.abs(xi[3:]).max())


def test_exp_special_cases():
    v = np.array([1.0, -2.0, 0.5])
    T = rk.transform_exp(np.concatenate([np.zeros(3), v]))  # pure translation: exact
    np.testing.assert_array_equal(T, rk.transform_from(np.eye(3), v))
    w = np.array([0.3, -0.2, 0.9])
    T = rk.transform_exp(np.concatenate([w, np.zeros(3)]))  # pure rotation: matrix_from_rotvec's R
    np.testing.assert_array_equal(T[:3, 3], 0.0)
    np.testing.assert_allclose(T[:3, :3], rk.matrix_from_rotvec(w), rtol=0, atol=4 * EPS)
    # Along the axis the translation is v itself (a screw's pitch part).
    T = rk.transform_exp(np.concatenate([w, 2.0 * w]))
    np.testing.assert_allclose(T[:3, 3], 2.0 * w, rtol=0, atol=4 * EPS)
    # A tiny twist: p ≈ v + ω × v / 2 to full relative accuracy.
    xi = np.array([0.0, 0.0, 1e-8, 1.0, 0.0, 0.0])
    np.testing.assert_allclose(rk.transform_exp(xi)[:3, 3], [1.0, 5e-9, 0.0], rtol=2 * EPS, atol=0)


def test_log_at_a_half_turn_is_canonical():
    """At θ = π, ω = π r with r's first non-zero component positive (as
    rotvec_from_matrix), and the v that goes with that ω."""
    for R in (np.diag([1.0, -1.0, -1.0]), np.diag([-1.0, 1.0, -1.0]), rk.matrix_from_quat([0.0, 0.0, 0.6, -0.8])):
        T = rk.transform_from(R, [1.0, 2.0, 3.0])
        xi = rk.transform_log(T)
        np.testing.assert_array_equal(xi[:3], rk.rotvec_from_matrix(R))
        w = xi[:3][xi[:3] != 0]
        assert w[0] > 0 and abs(np.linalg.norm(xi[:3]) - math.pi) <= 2 * EPS
        assert_transforms_close(rk.transform_exp(xi), T, 8, 4.0)


def test_log_at_the_identity_is_the_translation():
    T = rk.transform_from(np.eye(3), [1e-300, 2.0, -3.0])
    xi = rk.transform_log(T)
    np.testing.assert_array_equal(xi, [0.0, 0.0, 0.0, 1e-300, 2.0, -3.0])


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_exp_log_keep_the_dtype(dtype):
    xi = np.array([[0.1, 0.2, 0.3, 1.0, 2.0, 3.0], [0.0, 0.0, 0.0, 1.0, 0.0, 0.0]], dtype)
    T = rk.transform_exp(xi)
    assert T.dtype == dtype and rk.transform_log(T).dtype == dtype
    assert rk.transform_exp(xi.astype(np.int64)).dtype == np.float64


# --------------------------------------------------------------------------
# Screw interpolation.
# --------------------------------------------------------------------------


@given(unit_quats(), unit_quats(), vectors(), vectors())
@example(IDENTITY, HALF_TURN_X, P0, -P0)  # a relative half turn
@example(IDENTITY, IDENTITY, P0, P0)  # T0 = T1
def test_interp_end_points_and_midpoint(q0, q1, p0, p1):
    T0, T1 = transform(q0, p0), transform(q1, p1)
    # t = 0 gives T0 exactly: exp(0) is the identity, and T0 · I is exact.
    np.testing.assert_array_equal(rk.transform_interp(T0, T1, 0.0), T0)
    scale = _scale(p0, p1)
    # t = 1: T0 (T0⁻¹T1) through one log and one exp, to rounding.
    assert_transforms_close(rk.transform_interp(T0, T1, 1.0), T1, 32, scale)
    # The midpoint composed twice from T0 reaches T1: constant twist.
    M = rk.transform_interp(T0, T1, 0.5)
    half = rk.transform_mul(rk.transform_inv(T0), M)
    assert_transforms_close(rk.transform_mul(M, half), T1, 48, scale)


def test_interp_is_a_constant_twist():
    T0 = rk.transform_from(rk.rotx(0.4), [1.0, 0.0, 2.0])
    T1 = rk.transform_from(rk.matrix_from_rotvec([0.3, 1.0, -0.5]), [-1.0, 3.0, 0.5])
    xi = rk.transform_log(rk.transform_mul(rk.transform_inv(T0), T1))
    t = np.linspace(-0.5, 1.5, 9)
    path = rk.transform_interp(T0, T1, t)
    assert path.shape == (9, 4, 4)
    body = rk.transform_log(rk.transform_mul(rk.transform_inv(T0), path))
    np.testing.assert_allclose(body, t[:, None] * xi, rtol=0, atol=32 * EPS)


def test_interp_pure_rotation_is_slerp():
    q0, q1 = np.array([0.9, 0.1, -0.3, 0.2]), np.array([0.2, 0.7, 0.1, -0.5])
    q0, q1 = q0 / np.linalg.norm(q0), q1 / np.linalg.norm(q1)
    if q0 @ q1 < 0:
        q1 = -q1
    T = rk.transform_interp(transform(q0, np.zeros(3)), transform(q1, np.zeros(3)), 0.3)
    np.testing.assert_allclose(T[:3, :3], rk.matrix_from_quat(rk.slerp(q0, q1, 0.3)), rtol=0, atol=16 * EPS)
    np.testing.assert_allclose(T[:3, 3], 0.0, atol=16 * EPS, rtol=0)


def test_interp_broadcasts_and_keeps_float32():
    rng = np.random.default_rng(3)
    T0 = transform(rng.normal(size=(3, 4)), rng.normal(size=(3, 3)))
    T1 = transform(rng.normal(size=(3, 4)), rng.normal(size=(3, 3)))
    t = np.linspace(0.0, 1.0, 5)
    out = rk.transform_interp(T0, T1, t[:, None])
    assert out.shape == (5, 3, 4, 4)
    np.testing.assert_array_equal(out[2, 1], rk.transform_interp(T0[1], T1[1], t[2]))
    out32 = rk.transform_interp(T0.astype(np.float32), T1.astype(np.float32), 0.25)
    assert out32.dtype == np.float32
    assert rk.transform_interp(T0.astype(np.float32), T1.astype(np.float32), t.astype(np.float32)[:, None]).dtype == np.float32
    # Each operand is checked at its own dtype's tolerance: a float32 transform
    # (orthonormal to float32 rounding) with a float64 one gives float64.
    assert rk.transform_interp(T0, T1.astype(np.float32), 0.5).dtype == np.float64
    assert rk.transform_interp(T0.astype(np.float32), T1, 0.5).dtype == np.float64


def test_interp_checks_its_operands():
    T = rk.transform_from(rk.rotx(0.3), [1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match=r"transform_interp: the rotation block T1\[..., :3, :3\] is not a rotation"):
        rk.transform_interp(T, np.diag([1.0, 2.0, 1.0, 1.0]), 0.5)
    with pytest.raises(ValueError, match=r"transform_interp: t contains NaN or inf at batch index \(1,\)"):
        rk.transform_interp(T, T, [0.0, np.nan])


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_interp_array_api_strict(dtype):
    """transform_interp on array_api_strict arrays: same type and dtype, the
    NumPy values within 16 eps (five operations composed, which _xp rounds to
    the dtype one by one, float32 included, where the kernels compute each in
    double), and NaN for an operand that is not a transform."""
    xs = pytest.importorskip("array_api_strict")
    rng = np.random.default_rng(4)
    T0 = transform(rng.normal(size=(7, 4)), rng.normal(size=(7, 3))).astype(dtype)
    T1 = transform(rng.normal(size=(7, 4)), rng.normal(size=(7, 3))).astype(dtype)
    t = rng.uniform(-0.5, 1.5, 7).astype(dtype)
    out = rk.transform_interp(xs.asarray(T0), xs.asarray(T1), xs.asarray(t))
    assert out.__array_namespace__() is xs
    assert out.dtype == {np.float32: xs.float32, np.float64: xs.float64}[dtype]
    expected = rk.transform_interp(T0, T1, t)
    eps = np.finfo(dtype).eps
    scale = 1.0 + np.abs(expected[..., :3, 3]).max(axis=-1)[..., None, None]
    assert (np.abs(np.asarray(out) - expected) <= 16 * eps * scale).all()
    T1[2, 0, 0] = 2.0
    out = np.asarray(rk.transform_interp(xs.asarray(T0), xs.asarray(T1), xs.asarray(t)))
    np.testing.assert_array_equal(np.isnan(out).all(axis=(-2, -1)), np.arange(7) == 2)


def test_float32_interp_far_beyond_float32_is_named_without_a_warning():
    """t = 1e300 is inf in float32: t·ξ is then inf or inf·0, which must be
    a named ValueError and no RuntimeWarning (pytest turns warnings into
    errors)."""
    T1 = rk.transform_from(rk.rotz(np.float32(0.5)), np.array([1, 0, 0], np.float32))
    with pytest.raises(ValueError, match=r"^transform_interp: t times the twist"):
        rk.transform_interp(np.eye(4, dtype=np.float32), T1, 1e300)
