"""Transforms as (p, q) 7-vectors and as unit dual quaternions (issue 14):
transform_from_pq, pq_from_transform, transform_from_dual_quat,
dual_quat_from_transform and the Pose methods over them, against mpmath,
scipy's RigidTransform and each other."""

from __future__ import annotations

import mpmath as mp
import numpy as np
import pytest

import rigidkit as rk
import oracle

mp.mp.dps = 50

FLOATS = [np.float64, np.float32]
XYZW = [1, 2, 3, 0]


def _quats(dtype):
    """Random quaternions and the hard regimes: the identity, half turns
    (w = 0), w ≈ 1e-8, and norms of 1e-30 and 1e30 (normalised)."""
    rng = np.random.default_rng(42)
    hard = np.array(
        [
            [1.0, 0.0, 0.0, 0.0],
            [0.0, 1.0, 0.0, 0.0],
            [0.0, 0.6, 0.0, -0.8],
            [1e-8, 0.0, 1.0, 0.0],
            [1e-30, 2e-30, -3e-30, 1e-30],
            [1e30, -2e30, 0.5e30, 3e30],
            [-0.5, 0.5, 0.5, -0.5],
        ]
    )
    return np.concatenate([hard, rng.normal(size=(20, 4))]).astype(dtype)


def _translations(n, dtype):
    rng = np.random.default_rng(7)
    p = rng.normal(size=(n, 3)) * 10.0 ** rng.integers(-6, 7, size=(n, 1))
    p[0] = 0.0
    return p.astype(dtype)


def _mp_cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


@pytest.mark.parametrize("scalar_first", [True, False])
@pytest.mark.parametrize("dtype", FLOATS)
def test_transform_from_pq_against_mpmath(dtype, scalar_first):
    """The rotation block within 4 eps of R(q/|q|) (matrix_from_quat's
    budget: the same function), the translation copied exactly, the last
    row exact."""
    q = _quats(dtype)
    p = _translations(len(q), dtype)
    stored = q if scalar_first else q[:, XYZW]
    T = rk.transform_from_pq(np.concatenate([p, stored], axis=-1), scalar_first=scalar_first)
    assert T.dtype == dtype and T.shape == (len(q), 4, 4)
    for k in range(len(q)):
        assert oracle.abs_err_eps(T[k, :3, :3], oracle.matrix_from_quat(q[k]), dtype) <= oracle.BUDGET["matrix_from_quat"]
    assert np.array_equal(T[:, :3, 3], p)
    assert (T[:, 3] == [0, 0, 0, 1]).all()


@pytest.mark.parametrize("scalar_first", [True, False])
@pytest.mark.parametrize("dtype", FLOATS)
def test_pq_from_transform_against_mpmath(dtype, scalar_first):
    """The quaternion within 4 eps of the canonical quaternion of the
    (float) rotation block, quat_from_matrix's budget; the translation
    exact; and transform_from_pq inverts it (R within 4 eps + 4 eps)."""
    q = _quats(dtype)
    p = _translations(len(q), dtype)
    T = rk.transform_from(rk.matrix_from_quat(q), p)
    pq = rk.pq_from_transform(T, scalar_first=scalar_first)
    assert pq.dtype == dtype and pq.shape == (len(q), 7)
    assert np.array_equal(pq[:, :3], p)
    got = pq[:, 3:] if scalar_first else pq[:, 3:][:, [3, 0, 1, 2]]
    for k in range(len(q)):
        ref = oracle.quat_of_nearest_rotation(T[k, :3, :3])
        assert oracle.abs_err_eps(got[k], ref, dtype) <= oracle.BUDGET["quat_from_matrix"]
    back = rk.transform_from_pq(pq, scalar_first=scalar_first)
    assert np.abs(back - T).max() <= 8 * np.finfo(dtype).eps * np.maximum(1, np.abs(T)).max()


def _mp_translation_of_dual(dq):
    """p = 2 vec(q_d ⊗ q_r*) / |q_r|² exactly (wxyz parts)."""
    r = [mp.mpf(float(c)) for c in dq[:4]]
    d = [mp.mpf(float(c)) for c in dq[4:]]
    n2 = sum(c * c for c in r)
    v = [r[0] * d[i + 1] - d[0] * r[i + 1] for i in range(3)]
    c = _mp_cross(r[1:], d[1:])
    return [2 * (v[i] + c[i]) / n2 for i in range(3)], 2 * mp.sqrt(sum(x * x for x in d) / n2)


@pytest.mark.parametrize("scalar_first", [True, False])
@pytest.mark.parametrize("dtype", FLOATS)
def test_transform_from_dual_quat_against_mpmath(dtype, scalar_first):
    """Unit and non-unit dual quaternions, the dual part not orthogonal to
    the real part: R within 4 eps of R(q_r/|q_r|), and p within 8 eps of
    2|q_d|/|q_r| (the size of every term of p = 2(w_r d − w_d r + r × d):
    q_r/|q_r| and q_d/|q_r| are each within 1 eps, then four products and
    three sums of terms of that size, each rounded, and the doubling exact:
    at most about 7 eps of the scale)."""
    q = _quats(dtype)
    rng = np.random.default_rng(3)
    scale = np.abs(q).max(axis=1, keepdims=True) * 10.0 ** rng.integers(-3, 4, size=(len(q), 1))
    d = (rng.normal(size=q.shape) * scale).astype(dtype)
    dq = np.concatenate([q, d], axis=-1)
    stored = dq if scalar_first else np.concatenate([q[:, XYZW], d[:, XYZW]], axis=-1)
    T = rk.transform_from_dual_quat(stored, scalar_first=scalar_first)
    assert T.dtype == dtype
    eps = np.finfo(dtype).eps
    for k in range(len(q)):
        assert oracle.abs_err_eps(T[k, :3, :3], oracle.matrix_from_quat(q[k]), dtype) <= 4
        ref, size = _mp_translation_of_dual(dq[k])
        err = max(abs(mp.mpf(float(g)) - r) for g, r in zip(T[k, :3, 3], ref))
        assert float(err / size) <= 8 * eps, k


@pytest.mark.parametrize("scalar_first", [True, False])
@pytest.mark.parametrize("dtype", FLOATS)
def test_dual_quat_from_transform_against_mpmath(dtype, scalar_first):
    """The real part is quat_from_matrix's (4 eps); the dual part
    ½(0, p) ⊗ q_r within 4 eps of |p| against the exact product with the
    exact quaternion (q_r's 4 eps times |p|/2 per term, plus rounding)."""
    q = _quats(dtype)
    p = _translations(len(q), dtype)
    T = rk.transform_from(rk.matrix_from_quat(q), p)
    dq = rk.dual_quat_from_transform(T, scalar_first=scalar_first)
    assert dq.dtype == dtype and dq.shape == (len(q), 8)
    if not scalar_first:
        dq = np.concatenate([dq[:, :4][:, [3, 0, 1, 2]], dq[:, 4:][:, [3, 0, 1, 2]]], axis=-1)
    for k in range(len(q)):
        r = oracle.quat_of_nearest_rotation(T[k, :3, :3])
        assert oracle.abs_err_eps(dq[k, :4], r, dtype) <= 4
        pm = [mp.mpf(float(c)) for c in p[k]]
        w_d = -sum(a * b for a, b in zip(pm, r[1:])) / 2
        cr = _mp_cross(pm, r[1:])
        ref = [w_d] + [(r[0] * pm[i] + cr[i]) / 2 for i in range(3)]
        size = max(1.0, float(np.linalg.norm(p[k].astype(np.float64))))
        assert oracle.abs_err_eps(dq[k, 4:], ref, dtype) / size <= 4, k
    # Its inverse: the same transform back.
    back = rk.transform_from_dual_quat(rk.dual_quat_from_transform(T))
    tol = 16 * np.finfo(dtype).eps * np.maximum(1, np.abs(p).max(axis=1))
    assert (np.abs(back - T).max(axis=(1, 2)) <= tol).all()


def test_identity_and_examples():
    I = np.eye(4)
    assert np.array_equal(rk.dual_quat_from_transform(I), [1, 0, 0, 0, 0, 0, 0, 0])
    assert np.array_equal(rk.dual_quat_from_transform(I, scalar_first=False), [0, 0, 0, 1, 0, 0, 0, 0])
    assert np.array_equal(rk.pq_from_transform(I), [0, 0, 0, 1, 0, 0, 0])
    assert np.array_equal(rk.transform_from_dual_quat([1.0, 0, 0, 0, 0, 0, 0, 0]), I)
    # a pure translation (2, 0, 0): the dual part (0, 1, 0, 0), exactly
    assert np.array_equal(rk.dual_quat_from_transform(rk.transform_from(np.eye(3), [2.0, 0, 0]))[4:], [0, 1, 0, 0])


def test_against_scipy():
    """scipy's RigidTransform gives the same transforms from non-unit dual
    quaternions whose dual part is not orthogonal to the real part (scipy
    normalises and projects; rigidkit's formula ignores the parallel part),
    and the same dual quaternions up to their sign."""
    RT = pytest.importorskip("scipy.spatial.transform").RigidTransform
    rng = np.random.default_rng(9)
    dq = rng.normal(size=(30, 8)) * [3, 3, 3, 3, 1, 1, 1, 1]
    ours = rk.transform_from_dual_quat(dq, scalar_first=False)
    theirs = RT.from_dual_quat(dq).as_matrix()
    assert np.abs(ours - theirs).max() <= 64 * np.finfo(float).eps * np.abs(theirs).max()
    T = rk.transform_from(rk.matrix_from_quat(rng.normal(size=(30, 4))), rng.normal(size=(30, 3)))
    a, b = rk.dual_quat_from_transform(T, scalar_first=False), RT.from_matrix(T).as_dual_quat()
    sign = np.sign(np.sum(a[:, :4] * b[:, :4], axis=1, keepdims=True))
    assert np.abs(a - sign * b).max() <= 16 * np.finfo(float).eps


@pytest.mark.parametrize(
    "call, exc, match",
    [
        (lambda: rk.transform_from_pq(np.zeros(6)), ValueError, r"transform_from_pq: pq must have shape \(\.\.\., 7\)"),
        (lambda: rk.transform_from_pq([1.0, 2, 3, 0, 0, 0, 0]), ValueError, "transform_from_pq: "),
        (lambda: rk.transform_from_pq([np.nan, 2, 3, 1, 0, 0, 0]), ValueError, "transform_from_pq: "),
        (lambda: rk.transform_from_pq(np.zeros(7), scalar_first="yes"), TypeError, "scalar_first must be True or False"),
        (lambda: rk.pq_from_transform(2 * np.eye(4)), ValueError, "pq_from_transform: "),
        (lambda: rk.transform_from_dual_quat(np.zeros(7)), ValueError, r"dual_quat must have shape \(\.\.\., 8\)"),
        (lambda: rk.transform_from_dual_quat([0.0, 0, 0, 0, 1, 0, 0, 0]), ValueError, "transform_from_dual_quat: the real part"),
        (lambda: rk.transform_from_dual_quat([1.0, 0, 0, 0, 0, np.inf, 0, 0]), ValueError, "the dual part of dual_quat holds NaN or inf"),
        (lambda: rk.transform_from_dual_quat([1.0, 0, 0, 0, 0, 1e308, 1e308, 0]), ValueError, "transform_from_dual_quat: "),
        (lambda: rk.dual_quat_from_transform(np.diag([1.0, 1, -1, 1])), ValueError, "dual_quat_from_transform: "),
    ],
)
def test_errors(call, exc, match):
    with pytest.raises(exc, match=match):
        call()


def test_large_and_tiny_translations():
    """(0, p/2) ⊗ q_r is formed from p/2 (no intermediate beyond |p|/2): a
    translation of 1.7e308 has its dual part; subnormal ones keep their value."""
    T = rk.transform_from(rk.rotz(np.pi / 2), [1.7e308, 1.7e308, 0.0])
    dq = rk.dual_quat_from_transform(T)
    assert np.isfinite(dq).all()
    ref = 0.5 * np.sqrt(0.5) * 1.7e308  # x_d = ½(w p_x + p_y z) with w = z = √½: √½ · 1.7e308
    assert abs(dq[5] - 2 * ref) <= 4 * np.finfo(float).eps * 2 * ref
    t = 2.0**-1073  # subnormal, halved exactly
    dq = rk.dual_quat_from_transform(rk.transform_from(np.eye(3), [t, 0.0, 0.0]))
    assert dq[5] == t / 2


def test_batches_broadcast_and_float32():
    rng = np.random.default_rng(1)
    pq = np.concatenate([rng.normal(size=(2, 3, 3)), rng.normal(size=(2, 3, 4))], axis=-1).astype(np.float32)
    T = rk.transform_from_pq(pq)
    assert T.shape == (2, 3, 4, 4) and T.dtype == np.float32
    assert rk.pq_from_transform(T).shape == (2, 3, 7) and rk.dual_quat_from_transform(T).dtype == np.float32
    single = rk.transform_from_pq(pq[1, 2])
    assert np.array_equal(single, T[1, 2])


def test_pose_methods():
    rng = np.random.default_rng(2)
    P = rk.Pose.random(4, 3, frames=("A", "B"))
    pq, dq = P.as_pq(), P.as_dual_quat()
    assert np.array_equal(pq, rk.pq_from_transform(P.as_matrix()))
    assert np.array_equal(dq, rk.dual_quat_from_transform(P.as_matrix()))
    assert np.array_equal(P.as_pq(scalar_first=False)[:, 3:], pq[:, 3:][:, XYZW])
    Q = rk.Pose.from_pq(pq, frames=("A", "B"))
    assert Q.frames == ("A", "B") and Q.allclose(P)
    assert rk.Pose.from_dual_quat(P.as_dual_quat(scalar_first=False), scalar_first=False).allclose(
        rk.Pose.from_matrix(P.as_matrix())
    )
    R = rk.Rotation.random(4, 5, frames=("A", "B"))
    t = rng.normal(size=(4, 3))
    C = rk.Pose.from_components(t, R)
    assert C.frames == ("A", "B") and np.array_equal(C.as_matrix(), rk.Pose(R, t).as_matrix())
    with pytest.raises(ValueError, match="Pose.from_dual_quat: the real part"):
        rk.Pose.from_dual_quat(np.zeros(8))
    with pytest.raises(ValueError, match="Pose.from_pq: "):
        rk.Pose.from_pq(np.zeros(7))
    with pytest.raises(ValueError, match="Pose.from_components: "):
        rk.Pose.from_components([np.nan, 0, 0], R[0])
