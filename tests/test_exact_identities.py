"""Identities of the Hamilton product that hold exactly in floating point
(issue 10, item 7): the terms of p ⊗ q that cancel for q* ⊗ q and q ⊗ q* are
summed in pairs, so they cancel to an exact zero, in the kernels (float64 and
float32) and in the Array API code."""

from __future__ import annotations

import numpy as np
import pytest

import rigidkit as rk
from rigidkit import _xp

N = 2000  # summed left to right, 635 of 1003 random unit q failed


def _unit_quats(dtype):
    q = np.random.default_rng(7).standard_normal((N, 4))
    return rk.quat_normalize(q.astype(dtype))


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
@pytest.mark.parametrize("order", ["conj(q) q", "q conj(q)"])
def test_conjugate_product_has_zero_vector_part(dtype, order):
    q = _unit_quats(dtype)
    c = rk.quat_conj(q)
    r = rk.quat_mul(c, q) if order == "conj(q) q" else rk.quat_mul(q, c)
    assert r.dtype == dtype
    assert np.count_nonzero(r[:, 1:]) == 0  # exactly zero, not merely small
    assert np.all(r[:, 0] == 1)


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_conjugate_product_exact_in_array_api_code(dtype):
    q = _unit_quats(dtype)
    c = rk.quat_conj(q)
    r = np.asarray(_xp.quaternions.quat_mul(c, q))
    assert np.count_nonzero(r[:, 1:]) == 0


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_angle_between_a_quaternion_and_itself_is_zero(dtype):
    # the vector part of q* ⊗ q is what an angle between q and itself reads
    q = _unit_quats(dtype)
    assert np.all(rk.rotvec_from_quat(rk.quat_mul(rk.quat_conj(q), q)) == 0)
