"""rigidkit.scipy.RigidTransform against scipy's RigidTransform, method by
method on the same random inputs (scipy's own tests run against it in
tests/test_scipy_suite.py), and its deliberate differences."""

from __future__ import annotations

import pickle

import numpy as np
import pytest

sst = pytest.importorskip("scipy.spatial.transform")

from rigidkit.scipy import Rotation  # noqa: E402
from rigidkit.scipy._rigid_transform import RigidTransform  # noqa: E402

SR, ST = sst.Rotation, sst.RigidTransform
# scipy and rigidkit each within a few eps of the exact transform; the
# exponential coordinates and powers go through a log and an exp (within
# 4 eps each of rigidkit's oracle budgets, scipy's similar), of quantities of
# size ≤ 3 here: 64 eps covers both sides with a margin.
TOL = 64 * np.finfo(float).eps


def _pair(shape, seed):
    rng = np.random.default_rng(seed)
    q, t = rng.normal(size=shape + (4,)), rng.normal(size=shape + (3,))
    ours = RigidTransform.from_components(t, Rotation.from_quat(q))
    theirs = ST.from_components(t, SR.from_quat(q))
    return ours, theirs


def _close(a, b, tol=TOL):
    a, b = np.asarray(a), np.asarray(b)
    assert a.shape == b.shape
    assert np.abs(a - b).max(initial=0.0) <= tol * max(1.0, np.abs(b).max(initial=0.0))


@pytest.mark.parametrize("shape", [(), (5,), (2, 3)])
def test_same_as_scipy(shape):
    ours, theirs = _pair(shape, 1)
    other_o, other_t = _pair(shape, 2)
    rng = np.random.default_rng(3)
    v = rng.normal(size=shape + (3,))
    _close(ours.as_matrix(), theirs.as_matrix())
    _close((ours * other_o).as_matrix(), (theirs * other_t).as_matrix())
    _close(ours.inv().as_matrix(), theirs.inv().as_matrix())
    _close(ours.apply(v), theirs.apply(v))
    _close(ours.apply(v, inverse=True), theirs.apply(v, inverse=True))
    _close(ours.as_exp_coords(), theirs.as_exp_coords())
    _close(RigidTransform.from_exp_coords(theirs.as_exp_coords()).as_matrix(), theirs.as_matrix())
    for n in (0, 1, -1, 2, 0.5, -1.5):
        _close((ours**n).as_matrix(), (theirs**n).as_matrix())
    _close(ours.translation, theirs.translation)
    _close(ours.rotation.as_matrix(), theirs.rotation.as_matrix())
    # dual quaternions: the same up to the sign of the whole 8-vector
    a, b = ours.as_dual_quat(), theirs.as_dual_quat()
    s = np.sign(np.sum(a[..., :4] * b[..., :4], axis=-1, keepdims=True))
    _close(a, s * b)
    _close(RigidTransform.from_dual_quat(b).as_matrix(), theirs.as_matrix())
    _close(RigidTransform.from_dual_quat(b * 1.7).as_matrix(), ST.from_dual_quat(b * 1.7).as_matrix())
    assert ours.single == theirs.single and ours.shape == theirs.shape
    if shape:
        _close(ours.mean().as_matrix(), theirs.mean().as_matrix())
        w = rng.uniform(0.5, 2.0, size=shape)
        _close(ours.mean(w).as_matrix(), theirs.mean(w).as_matrix())
        _close(ours[0].as_matrix(), theirs[0].as_matrix())
        cat = RigidTransform.concatenate([ours, other_o])
        _close(cat.as_matrix(), ST.concatenate([theirs, other_t]).as_matrix())


def test_from_matrix_normalises_as_scipy():
    M = np.eye(4)
    M[0, 1] = 1.0  # not orthogonal: the nearest rotation
    M[:3, 3] = [1.0, 2.0, 3.0]
    _close(RigidTransform.from_matrix(M).as_matrix(), ST.from_matrix(M).as_matrix(), 1e-12)
    E = np.eye(4)
    E[:3, :3] *= 2.0
    _close(RigidTransform.from_matrix(E).as_matrix(), np.eye(4))
    with pytest.raises(ValueError, match="last row of transformation matrix"):
        RigidTransform.from_matrix(np.diag([1.0, 1.0, 1.0, 2.0]))
    with pytest.raises(ValueError, match="Non-positive determinant"):
        RigidTransform.from_matrix(np.diag([-1.0, 1.0, 1.0, 1.0]))


def test_zero_real_part_is_rejected():
    """The deliberate difference: scipy takes the identity rotation for a
    dual quaternion whose real part is zero; rigidkit says it is not one."""
    assert np.allclose(ST.from_dual_quat(np.zeros(8)).as_matrix(), np.eye(4))
    with pytest.raises(ValueError, match="the real part"):
        RigidTransform.from_dual_quat(np.zeros(8))


def test_container_protocol():
    tf = RigidTransform.from_translation([[1.0, 2, 3], [4, 5, 6], [7, 8, 9]])
    tf[0] = RigidTransform.from_translation([1.0, 1, 1])
    assert np.array_equal(tf.translation[0], [1, 1, 1])
    assert len(tf) == 3 and len(list(tf)) == 3
    back = pickle.loads(pickle.dumps(tf))
    assert np.array_equal(back.as_matrix(), tf.as_matrix())
    single = RigidTransform.identity()
    with pytest.raises(TypeError, match="Single transform is not subscriptable"):
        single[0]
    with pytest.raises(TypeError, match="Single transform has no len"):
        len(single)
    with pytest.raises(ValueError, match="Cannot broadcast"):
        RigidTransform.identity(2) * RigidTransform.identity(3)
    with pytest.raises(ValueError, match="operands could not be broadcast"):
        RigidTransform.identity(2).apply(np.zeros((3, 3)))


def test_array_api_input_stays_in_its_library():
    """JAX arrays in, JAX arrays out (scipy's Array API support), the same
    numbers as NumPy's."""
    jnp = pytest.importorskip("jax.numpy")
    import jax

    jax.config.update("jax_enable_x64", True)
    ours, _ = _pair((3,), 4)
    M = ours.as_matrix()
    tf = RigidTransform.from_matrix(jnp.asarray(M))
    outs = [tf.as_matrix(), (tf * tf).as_matrix(), tf.inv().as_matrix(), tf.apply(jnp.ones(3)),
            tf.as_dual_quat(), tf.as_exp_coords(), (tf**0.5).as_matrix(), tf.translation]
    refs = [M, (ours * ours).as_matrix(), ours.inv().as_matrix(), ours.apply(np.ones(3)),
            ours.as_dual_quat(), ours.as_exp_coords(), (ours**0.5).as_matrix(), ours.translation]
    for a, b in zip(outs, refs):
        assert isinstance(a, jax.Array) and a.dtype == jnp.float64
        _close(np.asarray(a), b)
