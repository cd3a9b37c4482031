"""The measures of an input that the CLI reports and the library computes (issue 12, item 5):
orthonormality, numerical_rank, quat_norm and EulerSolutions.sigma."""

from __future__ import annotations

import itertools
import math
from fractions import Fraction

import numpy as np
import pytest

import rigidkit as rk
from rigidkit._kernels import _gufuncs as gu

FLOATS = [np.float32, np.float64]
SEQS = ["".join(a) for a in itertools.product("xyz", repeat=3) if a[0] != a[1] and a[1] != a[2]]
SEQS = [s.upper() for s in SEQS] + SEQS


def exact_measures(M):
    """(max |MᵀM − I|, det M) in exact arithmetic."""
    M = [[Fraction(float(x)) for x in row] for row in np.asarray(M, dtype=np.float64)]
    cols = [[M[k][j] for k in range(3)] for j in range(3)]
    G = [[sum(a * b for a, b in zip(cols[i], cols[j])) for j in range(3)] for i in range(3)]
    err = max(abs(G[i][j] - (i == j)) for i in range(3) for j in range(3))
    det = (M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1]) - M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0])
           + M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0]))
    return err, det


def agrees(computed, exact, dtype, ulps):
    """``computed`` is the exact value to within ``ulps`` eps (relative), or ±inf exactly where the exact
    value is beyond the dtype's largest number; never NaN."""
    computed = float(computed)
    big = Fraction(float(np.finfo(dtype).max))
    if abs(exact) > big * (1 + Fraction(float(np.finfo(dtype).eps))):
        return math.isinf(computed) and (computed > 0) == (exact > 0)
    eps = Fraction(float(np.finfo(dtype).eps))
    tiny = Fraction(float(np.finfo(dtype).smallest_subnormal))
    return math.isfinite(computed) and abs(Fraction(computed) - exact) <= ulps * eps * abs(exact) + tiny


# Matrices beyond the rotation test's entry bound (2), at every scale, and within it.
SCALES = [1.0, 2.0, 2.5, 3.0, 1e10, 1e100, 1e154, 1e155, 1e200, 1e300, 1.7e308, 1e-10, 1e-160, 1e-300, 1e-320]


@pytest.mark.parametrize("scale", SCALES)
def test_orthonormality_is_the_matrix_own_at_every_scale(scale):
    rng = np.random.default_rng(int(math.log2(scale) + 2000))
    M = np.concatenate([scale * rk.matrix_from_quat(rng.normal(size=(20, 4))),
                        scale * rng.uniform(-1, 1, size=(20, 3, 3)),
                        scale * np.diag([1.0, -1.0, 0.5])[None]])
    out = rk.orthonormality(M)
    assert out.error.shape == out.det.shape == (41,)
    assert not np.isnan(out.error).any() and not np.isnan(out.det).any()
    for k in range(len(M)):
        err, det = exact_measures(M[k])
        # the kernel's sums of three products (a few roundings each) of the largest |column|²: 8 eps of the
        # larger of the value and that column sum, which the error of each entry is bounded by
        g = max(sum(Fraction(float(x)) ** 2 for x in M[k][:, j]) for j in range(3))
        e = float(out.error[k])
        if err > Fraction(float(np.finfo(np.float64).max)):
            assert e == math.inf, (scale, k)
        else:
            assert math.isfinite(e) and abs(Fraction(e) - err) <= 8 * Fraction(2.0 ** -52) * max(err, g), (scale, k)
        # det: a sum of products of three entries, its rounding a few eps of the largest such product
        h = Fraction(float(np.abs(M[k]).max())) ** 3
        d = float(out.det[k])
        if abs(det) > Fraction(float(np.finfo(np.float64).max)):
            assert d == (math.inf if det > 0 else -math.inf), (scale, k)
        else:
            assert math.isfinite(d) and abs(Fraction(d) - det) <= 16 * Fraction(2.0 ** -52) * h + Fraction(5e-324)


def test_orthonormality_within_the_entry_bound_is_the_rotation_test_bit_for_bit():
    rng = np.random.default_rng(5)
    for dtype in FLOATS:
        M = (rk.matrix_from_quat(rng.normal(size=(500, 4))) + 1e-3 * rng.normal(size=(500, 3, 3))).astype(dtype)
        M = np.clip(M, -2, 2)
        out, dev = rk.orthonormality(M), gu.rotation_deviation(M)
        assert out.error.dtype == out.det.dtype == dtype
        np.testing.assert_array_equal(out.error, dev[..., 0])
        np.testing.assert_array_equal(out.det, dev[..., 1])
        tol = rk.rotation_tolerance(dtype)
        np.testing.assert_array_equal((out.error <= tol) & (out.det > 0), rk.is_rotation(M))


def test_orthonormality_of_the_cases_the_rotation_test_stops_at():
    # 3·I: the test's gufunc gives (inf, NaN) beyond its entry bound; the matrix's own numbers are (8, 27)
    assert rk.orthonormality(3 * np.eye(3)) == (8.0, 27.0)
    assert rk.orthonormality(np.float32(3) * np.eye(3, dtype=np.float32)) == (8.0, 27.0)
    # a rank-deficient matrix of 1e200s: det 0 exactly, not inf − inf = NaN
    M = np.array([[1e200, 1e200, 0.0], [1e200, 1e200, 0.0], [0.0, 0.0, 1.0]])
    assert rk.orthonormality(M).det == 0.0 and rk.orthonormality(M).error == math.inf
    # float32: 1e30 squared is beyond float32's range, its det too; the sign of det is kept
    M = np.diag([1e30, 1e30, -1e30]).astype(np.float32)
    assert rk.orthonormality(M) == (np.float32(np.inf), np.float32(-np.inf))
    assert isinstance(rk.orthonormality(np.eye(3)).error, np.float64)  # one matrix: scalars, as the gufuncs


def test_orthonormality_and_numerical_rank_refuse_nan_and_inf_by_name():
    bad = np.eye(3)[None].repeat(3, axis=0)
    bad[2, 1, 1] = np.nan
    with pytest.raises(ValueError, match=r"^orthonormality: R contains NaN or inf at batch index \(2,\)$"):
        rk.orthonormality(bad)
    with pytest.raises(ValueError, match=r"^numerical_rank: M contains NaN or inf at batch index \(2,\)$"):
        rk.numerical_rank(bad)
    with pytest.raises(ValueError, match=r"^quat_norm: q contains NaN or inf$"):
        rk.quat_norm([np.inf, 0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match=r"^orthonormality: R"):
        rk.orthonormality(np.eye(4))


def test_numerical_rank():
    d = np.diag
    cases = [(np.zeros((3, 3)), 0), (np.ones((3, 3)), 1), (d([1.0, 1.0, 0.0]), 2), (d([1.0, 0.0, 0.0]), 1),
             (d([1.0, 1.0, 1e-17]), 2), (d([1.0, 1.0, 1e-15]), 3), (rk.rotz(0.3), 3), (d([1.0, 1.0, -1.0]), 3)]
    M = np.stack([m for m, _ in cases])
    want = [r for _, r in cases]
    for scale in (1.0, 2.0 ** 1000, 2.0 ** -1000, 3.0):  # scale-free, at any scale a float64 holds
        ranks = rk.numerical_rank(scale * M)
        assert ranks.dtype == np.int8 and ranks.tolist() == want, scale
    assert rk.numerical_rank(1.7e308 * np.ones((3, 3))) == 1  # the SVD of the scaled matrix: no overflow


def test_numerical_rank_counts_a_sign_disagreement_as_rank_2():
    # det from the entries and from the SVD disagree in sign only where the matrix is singular to within
    # rounding; such a matrix is reported as rank 2 (as near a reflection as a rotation), never as 3
    rng = np.random.default_rng(3)
    u, v = rng.normal(size=(2000, 3)), rng.normal(size=(2000, 3))
    M = np.stack([u, v, u + v + 1e-16 * rng.normal(size=(2000, 3))], axis=-2)  # singular to within rounding
    ranks = rk.numerical_rank(M)
    U, S, Vt = np.linalg.svd(M)
    sign_svd = np.sign(np.linalg.det(U) * np.linalg.det(Vt))
    sign_entries = np.sign(rk.orthonormality(M / np.abs(M).max(axis=(1, 2), keepdims=True)).det)
    disagree = sign_svd != sign_entries
    assert disagree.any()  # the case happens
    assert (ranks[disagree] == 2).all() and (ranks <= 3).all()


@pytest.mark.parametrize("dtype", FLOATS)
def test_quat_norm_is_the_quaternion_own_at_every_scale(dtype):
    rng = np.random.default_rng(8)
    info = np.finfo(dtype)
    for scale in (1.0, 1e-3, 1e30, float(info.max) / 2, float(info.max), float(info.smallest_subnormal) * 64):
        q = (scale * rng.uniform(-1, 1, size=(50, 4))).astype(dtype)
        n = rk.quat_norm(q)
        assert n.dtype == dtype and not np.isnan(n).any()
        for k in range(50):
            n2 = sum(Fraction(float(x)) ** 2 for x in q[k])
            # √ of a sum of four squares at unit scale: within 4 eps (relative) of |q|, or inf beyond the range
            exact = Fraction(math.sqrt(float(n2))) if 1e-300 < n2 < 1e300 else None
            if exact is None:  # beyond float64 too: compare squares in fractions
                c = float(n[k])
                if math.isinf(c):
                    assert n2 > Fraction(float(info.max)) ** 2
                else:
                    assert abs(Fraction(c) ** 2 - n2) <= 8 * Fraction(float(info.eps)) * n2 + Fraction(
                        float(info.smallest_subnormal)) * 4 * Fraction(c)
            else:
                assert agrees(n[k], exact, dtype, 4)
    assert rk.quat_norm([0.0, 0.0, 0.0, 0.0]) == 0.0
    assert rk.quat_norm([1e308, 1e308, 1e308, 1e308]) == math.inf  # 2e308: beyond float64
    assert rk.quat_norm([5e-324, 0.0, 0.0, 0.0]) == 5e-324


@pytest.mark.parametrize("seq", SEQS)
def test_sigma_is_the_sign_of_the_determined_combination(seq):
    proper = seq[0].lower() == seq[2].lower()
    for degrees in (False, True):
        quarter = 90.0 if degrees else math.pi / 2
        locks = (0.0, 2 * quarter) if proper else (quarter, -quarter)
        for beta in locks:
            R = rk.matrix_from_euler([0.4, beta, 0.1], seq, degrees=degrees)
            for dtype in FLOATS:
                sol = rk.euler_solutions(R.astype(dtype), seq, degrees=degrees)
                assert rk.Status(sol.status) == rk.Status.GIMBAL_LOCK
                sigma = int(sol.sigma)
                assert sigma in (-1, 1) and np.asarray(sol.sigma).dtype == np.int8
                # u1 + σ·u3 kept: the same rotation; the other sign turns it by 0.6 (entries move by ≥ 0.1);
                # each matrix within 4 eps of the exact one (test_euler): the same rotation agrees to 8 eps
                t = 0.3 * (quarter / (math.pi / 2))
                same = rk.matrix_from_euler([0.4 + t, beta, 0.1 - sigma * t], seq, degrees=degrees)
                other = rk.matrix_from_euler([0.4 + t, beta, 0.1 + sigma * t], seq, degrees=degrees)
                assert np.abs(same - R).max() <= 8 * np.finfo(np.float64).eps
                assert np.abs(other - R).max() > 0.1
    regular = rk.euler_solutions(rk.matrix_from_euler(np.random.default_rng(1).uniform(-1, 1, (10, 3)), seq), seq)
    assert (regular.status == rk.Status.REGULAR).all() and regular.sigma.tolist() == [0] * 10


def test_array_api_strict_gives_the_same_measures():
    xs = pytest.importorskip("array_api_strict")
    rng = np.random.default_rng(2)
    for dtype in FLOATS:
        M = np.concatenate([rng.normal(size=(6, 3, 3)), 1e20 * rng.normal(size=(3, 3, 3))]).astype(dtype)
        M[0] = rk.rotz(0.3)
        out, want = rk.orthonormality(xs.asarray(M)), rk.orthonormality(M)
        assert type(out.error) is type(xs.asarray(0.0)) and out.error.dtype == xs.asarray(M).dtype
        # the same maths (the _xp kernel within the bound, the same scaled formulas beyond it), in a different
        # order of the sums: 8 eps of the value
        eps = float(np.finfo(dtype).eps)
        np.testing.assert_allclose(np.asarray(out.error), want.error, rtol=8 * eps, atol=8 * eps)
        np.testing.assert_allclose(np.asarray(out.det), want.det, rtol=8 * eps, atol=8 * eps)
        q = rng.normal(size=(9, 4)).astype(dtype)
        np.testing.assert_allclose(np.asarray(rk.quat_norm(xs.asarray(q))), rk.quat_norm(q), rtol=4 * eps)
        R = rk.matrix_from_euler([[0.4, np.pi / 2, 0.1], [0.1, 0.2, 0.3]], "ZYX").astype(dtype)
        sol = rk.euler_solutions(xs.asarray(R), "ZYX")
        assert np.asarray(sol.sigma).tolist() == rk.euler_solutions(R, "ZYX").sigma.tolist() == [-1, 0]
        np.testing.assert_array_equal(np.asarray(rk.numerical_rank(xs.asarray(M))), rk.numerical_rank(M))
