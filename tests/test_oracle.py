"""rigidkit against mpmath at 50 digits, in every regime, for float64 and
float32, with the budgets of oracle.BUDGET."""

from __future__ import annotations

import numpy as np
import pytest

import rigidkit as rk
from oracle import BUDGET, abs_err_eps, matrix_from_quat, quat_apply, quat_mul, quat_of_nearest_rotation, rel_err_eps
from strategies import regimes

DTYPES = [np.float64, np.float32]
REGIMES = regimes(np.random.default_rng(20261213), n=24)


def _cases(dtype, name):
    q = REGIMES[name].astype(dtype)
    return q


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("regime", list(REGIMES))
def test_matrix_from_quat(dtype, regime):
    q = _cases(dtype, regime)
    R = rk.matrix_from_quat(q)
    assert R.dtype == dtype
    worst = max(abs_err_eps(R[i], matrix_from_quat(q[i]), dtype) for i in range(len(q)))
    assert worst <= BUDGET["matrix_from_quat"], worst


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("regime", list(REGIMES))
def test_quat_from_matrix(dtype, regime):
    # Matrices rounded to the dtype from exact ones; the reference is the
    # quaternion of the rotation nearest to the rounded matrix.
    R = np.array([np.array(matrix_from_quat(q), dtype=np.float64) for q in REGIMES[regime]]).astype(dtype)
    q = rk.quat_from_matrix(R)
    assert q.dtype == dtype
    worst = max(abs_err_eps(q[i], quat_of_nearest_rotation(R[i]), dtype) for i in range(len(R)))
    assert worst <= BUDGET["quat_from_matrix"], worst


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("regime", list(REGIMES))
def test_quat_mul(dtype, regime):
    rng = np.random.default_rng(7)
    p = _cases(dtype, regime)
    # Each regime composed with uniform rotations and with itself (products
    # near the identity and near π).
    others = np.concatenate([REGIMES["uniform"][: len(p)], REGIMES[regime][rng.permutation(len(p))]]).astype(dtype)
    p = np.concatenate([p, p])[: len(others)]
    r = rk.quat_mul(p, others[: len(p)])
    assert r.dtype == dtype
    worst = max(abs_err_eps(r[i], quat_mul(p[i], others[i]), dtype) for i in range(len(p)))
    assert worst <= BUDGET["quat_mul"], worst


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("regime", list(REGIMES))
def test_quat_apply(dtype, regime):
    rng = np.random.default_rng(11)
    q = _cases(dtype, regime)
    v = (rng.standard_normal((len(q), 3)) * 10.0 ** rng.integers(-3, 4, (len(q), 1))).astype(dtype)
    out = rk.quat_apply(q, v)
    assert out.dtype == dtype
    worst = max(
        rel_err_eps(out[i], quat_apply(q[i], v[i]), np.linalg.norm(v[i].astype(np.float64)), dtype) for i in range(len(q))
    )
    assert worst <= BUDGET["quat_apply"], worst


@pytest.mark.parametrize("scale", [1e-300, 1e-150, 1e150, 1e300])
def test_huge_and_tiny_quaternions(scale):
    # Non-unit quaternions are normalised without overflow or underflow.
    q = REGIMES["uniform"][:16] * scale
    R = rk.matrix_from_quat(q)
    worst = max(abs_err_eps(R[i], matrix_from_quat(q[i]), np.float64) for i in range(len(q)))
    assert worst <= BUDGET["matrix_from_quat"], worst
    r = rk.quat_mul(q, q[::-1])
    worst = max(abs_err_eps(r[i], quat_mul(q[i], q[::-1][i]), np.float64) for i in range(len(q)))
    assert worst <= BUDGET["quat_mul"], worst
