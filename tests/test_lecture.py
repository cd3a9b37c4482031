"""The worked examples of the lecture "Position and orientation of rigid
bodies", with its numbers."""

from __future__ import annotations

import math

import numpy as np
import pytest

import rigidkit as rk

EPS = np.finfo(np.float64).eps

# The lecture's frames A, B, C (slide "Orientation of a rigid body").
R_AB = np.array([[0.0, -1, 0], [1, 0, 0], [0, 0, 1]])
R_BC = np.array([[0.0, 0, 1], [-1, 0, 0], [0, -1, 0]])
R_AC = np.array([[1.0, 0, 0], [0, 0, 1], [0, -1, 0]])
R_BA = np.array([[0.0, 1, 0], [-1, 0, 0], [0, 0, 1]])

S3, S6, S2 = math.sqrt(3), math.sqrt(6), math.sqrt(2)
R_01 = np.array([[1 / S3, 1 / S3, 1 / S3], [1 / S6, -2 / S6, 1 / S6], [1 / S2, 0, -1 / S2]])


def test_frames_a_b_c():
    # Products of matrices of 0 and ±1 are exact.
    np.testing.assert_array_equal(rk.matrix_mul(R_AB, R_BC), R_AC)
    np.testing.assert_array_equal(rk.matrix_mul(R_AB, R_BA), np.eye(3))  # ᴬR_A = ᴬR_B ᴮR_A = I
    np.testing.assert_array_equal(rk.matrix_inv(R_AB), R_BA)  # ᴮR_A = ᴬR_Bᵀ
    np.testing.assert_array_equal(rk.matrix_mul(R_BA, R_AC), R_BC)  # ᴮR_C = ᴮR_A ᴬR_C = ᴬR_Bᵀ ᴬR_C
    assert rk.is_rotation(np.stack([R_AB, R_BC, R_AC, R_BA])).all()


def test_direction_cosines():
    # ᴬR_B_ij = a_iᵀ b_j: with the axes of A and B given in a third frame W,
    # the entries are the cosines of the angles between the axes.
    R_WA = rk.matrix_mul(rk.rotz(0.4), rk.rotx(-1.1))
    R_WB = rk.matrix_mul(R_WA, R_AB)
    got = rk.direction_cosines(R_WA, R_WB)
    cosines = np.array([[R_WA[:, i] @ R_WB[:, j] for j in range(3)] for i in range(3)])
    np.testing.assert_allclose(got, cosines, rtol=0, atol=4 * EPS)
    np.testing.assert_allclose(got, R_AB, rtol=0, atol=8 * EPS)  # two rounded products of unit-scale terms
    # The x axis of B is A's y axis: the columns are B's axes in A.
    np.testing.assert_array_equal(rk.matrix_from_axes(R_AB[:, 0], R_AB[:, 1], R_AB[:, 2]), R_AB)


def test_matrix_from_axes_rejects_bad_triads():
    with pytest.raises(ValueError, match="det"):  # left-handed: z = −(x × y)
        rk.matrix_from_axes([1.0, 0, 0], [0, 1.0, 0], [0, 0, -1.0])
    with pytest.raises(ValueError, match="not a rotation"):
        rk.matrix_from_axes([1.0, 0, 0], [0.1, 1.0, 0], [0, 0, 1.0])


def test_change_of_coordinates():
    p_1 = np.array([1.0, 1.0, 1.0])
    p_0 = rk.matrix_apply(R_01, p_1)
    # Each entry is a sum of three terms of size ≤ 1/√2: a few eps.
    np.testing.assert_allclose(p_0, [S3, 0, 0], rtol=0, atol=4 * EPS)
    assert abs(np.linalg.norm(p_0) - S3) <= 4 * EPS
    assert abs(np.linalg.norm(p_1) - S3) <= EPS
    # "... and where is RF_0?": the rows of ⁰R₁ are RF_0's axes in RF_1.
    x0_in_1, z0_in_1 = R_01[0], R_01[2]
    np.testing.assert_allclose(x0_in_1, p_1 / S3, rtol=0, atol=EPS)  # x_0 along p
    assert z0_in_1 @ [0, 1, 0] == 0  # z_0 ⊥ y_1
    assert abs(z0_in_1 @ [1, 0, 0] - 1 / S2) <= EPS  # z_0ᵀ x_1 = 1/√2 > 0
    assert rk.is_rotation(R_01)  # right-handed: y_0 completes the frame


@pytest.mark.parametrize("theta", [0.3, -1.2, math.pi / 2, math.pi, 2.5])
def test_elementary_rotations(theta):
    c, s = math.cos(theta), math.sin(theta)
    np.testing.assert_array_equal(rk.rotz(theta), [[c, -s, 0], [s, c, 0], [0, 0, 1]])
    np.testing.assert_array_equal(rk.rotx(theta), [[1, 0, 0], [0, c, -s], [0, s, c]])
    np.testing.assert_array_equal(rk.roty(theta), [[c, 0, s], [0, 1, 0], [-s, 0, c]])
    for rot in (rk.rotx, rk.roty, rk.rotz):
        np.testing.assert_array_equal(rot(-theta), rk.matrix_inv(rot(theta)))  # R(−θ) = Rᵀ(θ)


def test_rotation_of_a_vector_around_z():
    # x' = x cos θ − y sin θ, y' = x sin θ + y cos θ, z' = z.
    theta, v = 0.7, np.array([2.0, -1.0, 3.0])
    x, y, z = v
    expected = [x * math.cos(theta) - y * math.sin(theta), x * math.sin(theta) + y * math.cos(theta), z]
    np.testing.assert_allclose(rk.matrix_apply(rk.rotz(theta), v), expected, rtol=0, atol=4 * EPS * np.linalg.norm(v))


def test_degrees_are_exact_at_quarter_turns():
    for k in range(-8, 9):
        R = rk.rotz(90.0 * k, degrees=True)
        np.testing.assert_array_equal(R, np.linalg.matrix_power(R_AB, k % 4))


def test_products_do_not_commute():
    A, B = rk.rotx(math.pi / 2), rk.rotz(math.pi / 2)
    assert np.abs(rk.matrix_mul(A, B) - rk.matrix_mul(B, A)).max() > 0.5


def test_chain_rule():
    rng = np.random.default_rng(3)
    q = rng.standard_normal((5, 4))
    R = rk.matrix_from_quat(q)
    # ᵏR_i ⁱR_j = ᵏR_j along a chain 0 → 1 → ... → 4: compose step by step and
    # compare with the product of the relative rotations R_ij = R_0iᵀ R_0j.
    R_0 = [rk.matrix_mul(R[0], R[i]) for i in range(5)]
    for i in range(5):
        for j in range(5):
            R_ij = rk.matrix_mul(rk.matrix_inv(R_0[i]), R_0[j])
            for k in range(5):
                R_ki = rk.matrix_mul(rk.matrix_inv(R_0[k]), R_0[i])
                R_kj = rk.matrix_mul(rk.matrix_inv(R_0[k]), R_0[j])
                # three products of rounded rotations: about 3·3 eps per entry
                np.testing.assert_allclose(rk.matrix_mul(R_ki, R_ij), R_kj, rtol=0, atol=16 * EPS)


def test_composition_cost():
    # ⁰p = (⁰R₁ ¹R₂ ²R₃) ³p: 63 products and 42 sums; ⁰R₁(¹R₂(²R₃ ³p)): 27 and 18.
    assert rk.chain_cost(3) == (63, 42, 27, 18)
    # With many vectors precomposing wins.
    c = rk.chain_cost(3, n_vectors=100)
    assert c.precompose_products < c.sequential_products


@pytest.mark.parametrize("n", [1, 1000])
def test_chain_apply_orders_agree(n):
    rng = np.random.default_rng(5)
    Rs = list(rk.matrix_from_quat(rng.standard_normal((3, 4))))
    p = rng.standard_normal((n, 3))
    a = rk.chain_apply(Rs, p, order="precompose")
    b = rk.chain_apply(Rs, p, order="sequential")
    auto = rk.chain_apply(Rs, p)
    # Three products of unit-scale rotations: a few eps of |p| per product.
    tol = 16 * EPS * np.linalg.norm(p, axis=-1, keepdims=True)
    assert (np.abs(a - b) <= tol).all()
    np.testing.assert_array_equal(auto, b if n == 1 else a)  # the cheaper order is the one used


def test_skew_symmetric_matrices():
    rng = np.random.default_rng(8)
    v, w = rng.standard_normal((2, 3))
    S = rk.skew(v)
    np.testing.assert_array_equal(S.T, -S)
    np.testing.assert_array_equal(np.diag(S), 0)
    np.testing.assert_array_equal(rk.vee(S), v)
    # n × s = S(n) s, and v1 × v2 = S(v1) v2 = −S(v2) v1 = Sᵀ(v2) v1.
    cross = np.cross(v, w)
    tol = 4 * EPS * np.linalg.norm(v) * np.linalg.norm(w)
    assert np.abs(rk.matrix_apply(S, w) - cross).max() <= tol
    assert np.abs(-rk.matrix_apply(rk.skew(w), v) - cross).max() <= tol
    assert np.abs(rk.matrix_apply(rk.skew(w).T, v) - cross).max() <= tol


def test_symmetric_skew_split():
    rng = np.random.default_rng(9)
    A = rng.standard_normal((4, 3, 3))
    sym, sk = rk.sym_skew(A)
    np.testing.assert_allclose(sym + sk, A, rtol=0, atol=2 * EPS * np.abs(A).max())
    np.testing.assert_array_equal(np.swapaxes(sym, -1, -2), sym)
    np.testing.assert_array_equal(np.swapaxes(sk, -1, -2), -sk)
    # In a quadratic form only the symmetric part counts.
    x = rng.standard_normal(3)
    quad = np.einsum("i,nij,j->n", x, A, x)
    quad_sym = np.einsum("i,nij,j->n", x, sym, x)
    assert np.abs(quad - quad_sym).max() <= 16 * EPS * np.abs(A).max() * (x @ x)
    # vee ignores the symmetric part.
    np.testing.assert_array_equal(rk.vee(A), rk.vee(sk))
    # any size n
    assert rk.sym_skew(np.ones((5, 5))).skew.shape == (5, 5)


def test_unit_quaternion():
    theta, r = 1.1, np.array([2.0, -1.0, 2.0]) / 3
    Q = rk.quat_from_axis_angle(theta, r)
    np.testing.assert_allclose(Q, [math.cos(theta / 2), *(math.sin(theta / 2) * r)], rtol=0, atol=EPS)
    assert abs(Q @ Q - 1) <= 2 * EPS  # η² + ‖ε‖² = 1
    # (θ, r) and (−θ, −r) give the same quaternion.
    np.testing.assert_array_equal(rk.quat_from_axis_angle(-theta, -r), Q)
    # R(η, ε) of the lecture, written out.
    eta, (ex, ey, ez) = Q[0], Q[1:]
    R_lecture = 2 * np.array(
        [
            [eta**2 + ex**2 - 0.5, ex * ey - eta * ez, ex * ez + eta * ey],
            [ex * ey + eta * ez, eta**2 + ey**2 - 0.5, ey * ez - eta * ex],
            [ex * ez - eta * ey, ey * ez + eta * ex, eta**2 + ez**2 - 0.5],
        ]
    )
    np.testing.assert_allclose(rk.matrix_from_quat(Q), R_lecture, rtol=0, atol=4 * EPS)
    # No rotation is {1, 0}; the inverse rotation is {η, −ε}.
    np.testing.assert_array_equal(rk.matrix_from_quat(rk.quat_identity()), np.eye(3))
    np.testing.assert_array_equal(rk.quat_conj(Q), [eta, -ex, -ey, -ez])
    np.testing.assert_allclose(rk.matrix_from_quat(rk.quat_inv(Q)), rk.matrix_from_quat(Q).T, rtol=0, atol=4 * EPS)


def test_quaternion_composition_rule():
    # Q1 * Q2 = {η1η2 − ε1ᵀε2, η1ε2 + η2ε1 + ε1 × ε2}.
    rng = np.random.default_rng(10)
    Q1, Q2 = rk.quat_normalize(rng.standard_normal((2, 4)))
    e1, e2 = Q1[1:], Q2[1:]
    rule = np.concatenate([[Q1[0] * Q2[0] - e1 @ e2], Q1[0] * e2 + Q2[0] * e1 + np.cross(e1, e2)])
    np.testing.assert_allclose(rk.quat_mul(Q1, Q2), rule, rtol=0, atol=4 * EPS)
    R12 = rk.matrix_mul(rk.matrix_from_quat(Q1), rk.matrix_from_quat(Q2))
    np.testing.assert_allclose(rk.matrix_from_quat(rk.quat_mul(Q1, Q2)), R12, rtol=0, atol=8 * EPS)
