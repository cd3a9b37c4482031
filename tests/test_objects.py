"""Rotation and Pose: the group axioms written once and run over both
classes, batch shapes and dtypes; frame labels; array-like batch behaviour.

Tolerances are multiples of the dtype's eps.  A composition of k unit
quaternions (or k rigid transforms) is within about k·(a few) eps of the exact
product, and the distance measures used here (the rotation angle from
atan2(|ε|, |η|), the distance between origins) are themselves accurate to an
eps or two, so 16 eps covers every check below with room to spare while still
catching any real error (a wrong sign or order is off by O(1))."""

from __future__ import annotations

import copy
import math
import pickle

import numpy as np
import pytest

import rigidkit as rk
from rigidkit import FrameMismatchError, Point, Pose, Rotation, Vector

DTYPES = [np.float64, np.float32]
SHAPES = [(), (3,), (2, 3)]
K = 16  # eps multiple for the axioms (see the module docstring)


def _eps(dtype):
    return float(np.finfo(dtype).eps)


class RotationGroup:
    cls = Rotation

    @staticmethod
    def random(shape, rng, dtype):
        return Rotation.random(shape, rng, dtype=dtype)

    @staticmethod
    def identity(shape, dtype):
        return Rotation.identity(shape, dtype=dtype)

    @staticmethod
    def exp(tangent, dtype):
        return Rotation.from_rotvec(tangent[..., :3].astype(dtype))

    @staticmethod
    def log(x):
        return x.as_rotvec()

    @staticmethod
    def tangent_dim():
        return 3

    @staticmethod
    def interp(a, b, t):
        return a.slerp(b, t)

    @staticmethod
    def distance(a, b):
        """An error measure in units of 'one' (radians, or lengths relative to 1 + |p|)."""
        return np.asarray(a.angle_between(b), dtype=np.float64)


class PoseGroup:
    cls = Pose

    @staticmethod
    def random(shape, rng, dtype):
        return Pose.random(shape, rng, dtype=dtype)

    @staticmethod
    def identity(shape, dtype):
        return Pose.identity(shape, dtype=dtype)

    @staticmethod
    def exp(tangent, dtype):
        return Pose.exp(tangent.astype(dtype))

    @staticmethod
    def log(x):
        return x.log()

    @staticmethod
    def tangent_dim():
        return 6

    @staticmethod
    def interp(a, b, t):
        return a.interp(b, t)

    @staticmethod
    def distance(a, b):
        angle = np.asarray(a.rotation.angle_between(b.rotation), dtype=np.float64)
        pa, pb = a.translation.astype(np.float64), b.translation.astype(np.float64)
        scale = 1 + np.maximum(np.linalg.norm(pa, axis=-1), np.linalg.norm(pb, axis=-1))
        return np.maximum(angle, np.linalg.norm(pa - pb, axis=-1) / scale)


GROUPS = [RotationGroup, PoseGroup]


def _id(x):
    return getattr(x, "__name__", None) or str(x)


axioms = pytest.mark.parametrize(
    "G, shape, dtype",
    [(G, s, d) for G in GROUPS for s in SHAPES for d in DTYPES],
    ids=lambda x: x.cls.__name__ if hasattr(x, "cls") else (np.dtype(x).name if isinstance(x, type) else str(x)),
)


@axioms
def test_identity_is_neutral(G, shape, dtype):
    a = G.random(shape, 1, dtype)
    e = G.identity((), dtype)
    # Multiplying by exact 0s and 1s is exact: no tolerance needed.
    np.testing.assert_array_equal((e @ a).as_matrix(), a.as_matrix())
    np.testing.assert_array_equal((a @ e).as_matrix(), a.as_matrix())
    assert (e @ a).dtype == dtype


@axioms
def test_inverse(G, shape, dtype):
    a = G.random(shape, 2, dtype)
    e = G.identity(shape, dtype)
    assert G.distance(a @ a.inv(), e).max() <= K * _eps(dtype)
    assert G.distance(a.inv() @ a, e).max() <= K * _eps(dtype)
    assert G.distance(a.inv().inv(), a).max() <= K * _eps(dtype)


@axioms
def test_associativity(G, shape, dtype):
    a, b, c = (G.random(shape, s, dtype) for s in (3, 4, 5))
    assert G.distance((a @ b) @ c, a @ (b @ c)).max() <= K * _eps(dtype)


@axioms
def test_exp_log(G, shape, dtype):
    a = G.random(shape, 6, dtype)
    assert G.distance(G.exp(G.log(a), dtype), a).max() <= K * _eps(dtype)
    # log∘exp on tangents inside the injectivity radius (|ω| < π)
    rng = np.random.default_rng(7)
    xi = rng.uniform(-1.0, 1.0, (*shape, G.tangent_dim()))
    back = np.asarray(G.log(G.exp(xi, dtype)), dtype=np.float64)
    assert np.abs(back - xi.astype(dtype)).max() <= K * _eps(dtype) * 4


@axioms
def test_interpolation_end_points(G, shape, dtype):
    a, b = G.random(shape, 8, dtype), G.random(shape, 9, dtype)
    assert G.distance(G.interp(a, b, 0.0), a).max() <= K * _eps(dtype)
    assert G.distance(G.interp(a, b, 1.0), b).max() <= K * _eps(dtype)
    # the midpoint twice from a is b: (a⁻¹ m)² = a⁻¹ b for a one-parameter subgroup
    m = G.interp(a, b, 0.5)
    step = a.inv() @ m
    assert G.distance(a @ step @ step, b).max() <= K * _eps(dtype) * 4


@axioms
def test_pickle_and_batch_behaviour(G, shape, dtype):
    a = G.random(shape, 10, dtype)
    b = pickle.loads(pickle.dumps(a))
    np.testing.assert_array_equal(b.as_matrix(), a.as_matrix())
    assert copy.deepcopy(a).shape == a.shape == shape
    if shape:
        assert len(a) == shape[0]
        np.testing.assert_array_equal(a[0].as_matrix(), a.as_matrix()[0])
        np.testing.assert_array_equal([x.as_matrix() for x in a], a.as_matrix())
        joined = G.cls.concatenate([a, a])
        assert joined.shape == (2 * shape[0], *shape[1:])
        with pytest.raises(IndexError):
            a[(0,) * (len(shape) + 1)]
    else:
        with pytest.raises(TypeError):
            len(a)


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("shape", SHAPES)
def test_mean_of_identical_rotations(shape, dtype):
    r = Rotation.random((), 11, dtype=dtype)
    batch = Rotation.from_quat_wxyz(np.broadcast_to(r.as_quat_wxyz(), (*shape, 4)).copy())
    assert float(batch.mean().angle_between(r)) <= K * _eps(dtype)


def test_mean_is_the_chordal_l2_mean():
    rng = np.random.default_rng(12)
    center = Rotation.random((), rng)
    batch = center @ Rotation.from_rotvec(rng.normal(scale=0.2, size=(50, 3)))
    w = rng.uniform(0.1, 1.0, 50)
    m = batch.mean(weights=w)
    # Stationarity of Σ wᵢ‖R − Rᵢ‖²_F on SO(3): Rᵀ M is symmetric, M = Σ wᵢ Rᵢ.
    M = np.einsum("n,nij->ij", w, batch.as_matrix())
    S = m.as_matrix().T @ M
    assert np.abs(S - S.T).max() <= 64 * _eps(np.float64) * w.sum()
    # and any small perturbation of the mean is no better
    cost = lambda R: np.einsum("n,nij->", w, (R - batch.as_matrix()) ** 2)  # noqa: E731
    base = cost(m.as_matrix())
    for dv in np.eye(3) * 1e-4:
        assert cost((m @ Rotation.from_rotvec(dv)).as_matrix()) > base


def test_mean_refuses_an_ambiguous_mean():
    half_turns = Rotation.from_rotvec([[0.0, 0.0, 0.0], [0.0, 0.0, np.pi]])
    with pytest.raises(ValueError, match="not unique"):
        half_turns.mean()


# -- frames -------------------------------------------------------------------


def _lecture_R01():
    s3, s6, s2 = np.sqrt(3.0), np.sqrt(6.0), np.sqrt(2.0)
    return np.array([[1 / s3, 1 / s3, 1 / s3], [1 / s6, -2 / s6, 1 / s6], [1 / s2, 0.0, -1 / s2]])


def test_lecture_change_of_coordinates_with_labels():
    R_01 = Rotation.from_matrix(_lecture_R01(), frames=("0", "1"))
    p_0 = R_01 @ Vector([1.0, 1.0, 1.0], frame="1")
    assert p_0.frame == "0"
    np.testing.assert_allclose(p_0.coords, [np.sqrt(3.0), 0.0, 0.0], rtol=0, atol=8 * _eps(np.float64))
    with pytest.raises(FrameMismatchError, match="'0'"):
        R_01 @ Vector([1.0, 1.0, 1.0], frame="0")


def test_lecture_chain_rule_with_labels():
    rng = np.random.default_rng(13)
    R_01, R_12, R_23 = (Rotation.random((), rng, frames=f) for f in [("0", "1"), ("1", "2"), ("2", "3")])
    R_03 = R_01 @ R_12 @ R_23
    assert R_03.frames == ("0", "3")
    direct = Rotation.from_matrix(R_01.as_matrix() @ R_12.as_matrix() @ R_23.as_matrix())
    assert R_03.allclose(direct, atol=K * _eps(np.float64))
    I = R_01 @ R_01.inv()
    assert I.frames == ("0", "0") and float(I.magnitude()) <= 4 * _eps(np.float64)
    with pytest.raises(FrameMismatchError) as err:
        R_01 @ R_23
    for label in ("'0'", "'1'", "'2'", "'3'"):
        assert label in str(err.value)


@pytest.mark.parametrize("G", GROUPS, ids=lambda G: G.cls.__name__)
def test_unlabelled_sides_compose_and_keep_what_is_known(G):
    a = G.random((), 14, np.float64)
    ab = G.cls.concatenate([a])[0]  # an unlabelled copy
    l = type(a)._new(a._data, ("A", None))
    r = type(a)._new(a._data, (None, "C"))
    assert (l @ r).frames == ("A", "C")
    assert (ab @ r).frames == (None, "C")
    assert (l @ ab).frames == ("A", None)
    assert (ab @ ab).frames == (None, None)


def test_labels_survive_where_meaning_is_kept():
    r = Rotation.random((4,), 15, frames=("A", "B"))
    s = Rotation.random((4,), 16, frames=("A", "B"))
    assert r[1:3].frames == ("A", "B")
    assert r.inv().frames == ("B", "A")
    assert r.slerp(s, 0.3).frames == ("A", "B")
    assert r.interpolate(np.arange(4.0), [0.5, 2.5]).frames == ("A", "B")
    assert Rotation.concatenate([r, s]).frames == ("A", "B")
    assert r.mean().frames == ("A", "B")
    other = Rotation.random((4,), 17, frames=("A", "C"))
    for refuse in (lambda: r.slerp(other, 0.5), lambda: Rotation.concatenate([r, other]), lambda: r.angle_between(other)):
        with pytest.raises(FrameMismatchError):
            refuse()


def test_vectors_and_points():
    T_AB = Pose(Rotation.from_euler([90.0, 0.0, 0.0], "ZYX", degrees=True), [1.0, 2.0, 3.0], frames=("A", "B"))
    R_AB = T_AB.rotation
    assert R_AB.frames == ("A", "B")
    v = Vector([1.0, 0.0, 0.0], frame="B")
    p = Point([1.0, 0.0, 0.0], frame="B")
    tol = 4 * _eps(np.float64)
    np.testing.assert_allclose((T_AB @ v).coords, [0.0, 1.0, 0.0], atol=tol, rtol=0)  # vectors only rotate
    np.testing.assert_allclose((R_AB @ v).coords, [0.0, 1.0, 0.0], atol=tol, rtol=0)
    np.testing.assert_allclose((T_AB @ p).coords, [1.0, 3.0, 3.0], atol=tol, rtol=0)  # points also translate
    assert (T_AB @ p).frame == "A" and (T_AB @ v).frame == "A"
    with pytest.raises(TypeError, match="Pose"):
        R_AB @ p
    with pytest.raises(FrameMismatchError):
        T_AB @ Point([0.0, 0.0, 0.0], frame="A")
    # the difference of two moved points is the rotated difference
    q = Point([0.0, 5.0, -1.0], frame="B")
    d = (T_AB @ p) - (T_AB @ q)
    assert type(d) is Vector
    np.testing.assert_allclose(d.coords, (R_AB @ (p - q)).coords, atol=8 * tol, rtol=0)
    with pytest.raises(TypeError):
        p + q
    with pytest.raises(FrameMismatchError):
        v + Vector([0.0, 0.0, 1.0], frame="A")
    # plain arrays keep working, unlabelled, as vectors for a Rotation and points for a Pose
    np.testing.assert_allclose(R_AB @ np.array([1.0, 0.0, 0.0]), [0.0, 1.0, 0.0], atol=tol, rtol=0)
    np.testing.assert_allclose(T_AB @ np.array([1.0, 0.0, 0.0]), [1.0, 3.0, 3.0], atol=tol, rtol=0)


def test_products_broadcast_like_arrays():
    a = Rotation.random((5, 1), 18)
    b = Rotation.random((4,), 19)
    assert (a @ b).shape == (5, 4)
    v = np.random.default_rng(20).normal(size=(5, 4, 3))
    w = (a @ b) @ v
    np.testing.assert_allclose(w, np.einsum("...ij,...j->...i", (a @ b).as_matrix(), v), atol=16 * _eps(np.float64) * 4, rtol=0)


# -- construction and reading -------------------------------------------------


@pytest.mark.parametrize("dtype", DTYPES)
def test_constructors_agree(dtype):
    rng = np.random.default_rng(21)
    r = Rotation.random((6,), rng, dtype=dtype)
    tol = K * _eps(dtype)
    q = r.as_quat_wxyz()
    assert q.dtype == dtype and (q[..., 0] >= 0).all()
    np.testing.assert_array_equal(r.as_quat_xyzw(), q[..., [1, 2, 3, 0]])
    for other in (
        Rotation.from_quat_xyzw(r.as_quat_xyzw()),
        Rotation.from_matrix(r.as_matrix()),
        Rotation.from_axis_angle(*r.as_axis_angle()),
        Rotation.from_rotvec(r.as_rotvec()),
        Rotation.from_rotvec(r.as_rotvec(degrees=True), degrees=True),
        Rotation.from_axis_angle(*r.as_axis_angle(degrees=True), degrees=True),
        Rotation.from_euler(r.as_euler("zxz"), "zxz"),
        Rotation.from_euler(r.as_euler("XYZ", degrees=True), "XYZ", degrees=True),
        Rotation.from_mrp(r.as_mrp()),
        Rotation.from_mrp(rk.shadow_mrp_from_quat(r.as_quat_wxyz())),
    ):
        assert other.dtype == dtype
        assert r.allclose(other, atol=tol)


def test_random_is_uniform():
    # For the Haar measure the rotation angle θ has density (1 − cos θ)/π on
    # [0, π], so E[cos θ] = −1/2 and E[θ] = π/2 + 2/π; the quaternion
    # components each have mean 0 and E[w²] = 1/4.  With n = 20000 draws the
    # sample means are within ~4 standard errors (≈0.01) of these.
    r = Rotation.random(20000, 22)
    theta = r.magnitude()
    assert abs(np.cos(theta).mean() + 0.5) < 0.015
    assert abs(theta.mean() - (np.pi / 2 + 2 / np.pi)) < 0.03
    q = Rotation.random(20000, 23).as_matrix()
    assert np.abs(q.mean(axis=0)).max() < 0.02  # E[R] = 0 for the Haar measure


def test_identity_and_repr():
    e = Rotation.identity((2,), frames=("A", "A"))
    assert (e.magnitude() == 0).all() and e.frames == ("A", "A")
    text = repr(Rotation.identity(frames=("world", "camera")))
    assert "world" in text and "camera" in text and "1." in text
    assert "shape=(2,)" in repr(e)


def test_bad_input_is_named():
    with pytest.raises(ValueError, match="Rotation.from_matrix: .*not a rotation"):
        Rotation.from_matrix(2 * np.eye(3))
    with pytest.raises(ValueError, match="Rotation.from_quat_wxyz: .*zero quaternion"):
        Rotation.from_quat_wxyz([0.0, 0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="Rotation.from_quat_xyzw: .*shape"):
        Rotation.from_quat_xyzw([0.0, 0.0, 1.0])
    with pytest.raises(ValueError, match="NaN"):
        Rotation.from_rotvec([np.nan, 0.0, 0.0])
    with pytest.raises(TypeError, match="frames"):
        Rotation.identity(frames="AB")
    with pytest.raises(TypeError, match="from_matrix"):
        Rotation([1.0, 0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="last row|not a rotation|homogeneous"):
        Pose.from_matrix(np.ones((4, 4)))
    with pytest.raises(TypeError):
        np.eye(3) @ Rotation.identity()
    with pytest.raises(ValueError, match="increasing"):
        Rotation.random(3, 1).interpolate([0.0, 2.0, 1.0], 0.5)
    with pytest.raises(ValueError, match="within"):
        Rotation.random(3, 1).interpolate([0.0, 1.0, 2.0], 2.5)


def test_interpolate_along_a_batch():
    keys = Rotation.from_rotvec([[0.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 0.0, 1.5]])
    times = np.array([0.0, 1.0, 3.0])
    out = keys.interpolate(times, [0.0, 0.5, 1.0, 2.0, 3.0])
    expected = Rotation.from_rotvec([[0, 0, 0.0], [0, 0, 0.5], [0, 0, 1.0], [0, 0, 1.25], [0, 0, 1.5]])
    assert out.allclose(expected, atol=K * _eps(np.float64))
    assert out.shape == (5,)


@pytest.mark.parametrize("backend", ["array_api_strict", "dask"])
def test_objects_keep_the_backend(backend):
    """A Rotation built from another array type stays one: its maths runs
    through the functional API's dispatch (the _xp code or Dask's gufunc
    application), and results match the NumPy ones."""
    q = Rotation.random((5,), 24).as_quat_wxyz()
    v = np.random.default_rng(25).normal(size=(5, 3))
    if backend == "dask":
        da = pytest.importorskip("dask.array")
        wrap, unwrap = (lambda a: da.from_array(a, chunks=(2,) + a.shape[1:])), (lambda a: a.compute())
        kind = da.Array
    else:
        xp = pytest.importorskip("array_api_strict")
        wrap, unwrap = xp.asarray, np.asarray
        kind = xp.Array if hasattr(xp, "Array") else type(xp.asarray(0.0))
    r_np = Rotation.from_quat_wxyz(q, frames=("A", "B"))
    r = Rotation.from_quat_wxyz(wrap(q), frames=("A", "B"))
    composed = r @ r[::-1].inv()
    assert composed.frames == ("A", "A")
    assert isinstance(composed.as_matrix(), kind)
    tol = K * _eps(np.float64)
    np.testing.assert_allclose(unwrap(composed.as_matrix()), (r_np @ r_np[::-1].inv()).as_matrix(), atol=tol, rtol=0)
    np.testing.assert_allclose(unwrap(r @ wrap(v)), r_np @ v, atol=tol, rtol=0)
    # the _xp path (array_api_strict, dask) against the kernels: the parity budget
    # of tests/test_backends.py, 4 eps (measured: 1 ulp); atol=0 with the default
    # rtol allowed 1e-7
    np.testing.assert_allclose(unwrap(r.as_quat_xyzw()), r_np.as_quat_xyzw(), atol=4 * _eps(np.float64), rtol=0)
    np.testing.assert_allclose(unwrap(Rotation.concatenate([r, r]).as_quat_wxyz()), np.concatenate([q, q]), atol=4 * _eps(np.float64), rtol=0)


@pytest.mark.parametrize("G", GROUPS, ids=lambda G: G.cls.__name__)
def test_equality_needs_a_tolerance(G):
    a = G.random((), 26, np.float64)
    with pytest.raises(TypeError, match="allclose"):
        a == a  # noqa: B015
    assert a.allclose(a) and len({a}) == 1


def test_vector_and_point_input_is_checked():
    with pytest.raises(ValueError, match="NaN"):
        Vector([np.nan, 0.0, 0.0], frame="A")
    with pytest.raises(ValueError, match=r"\(\.\.\., 3\)"):
        Point([1.0, 2.0], frame="A")
    with pytest.raises(TypeError, match="frame label"):
        Vector([1.0, 2.0, 3.0], frame=3)
    v = Vector([[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]], frame="A")
    assert v.shape == (2,) and v[1].frame == "A" and np.asarray(v).shape == (2, 3)
    np.testing.assert_array_equal((2 * v - v).coords, v.coords)  # exact: 2x − x = x in floating point
    with pytest.raises(TypeError, match="tolerance"):
        v == v  # noqa: B015


# --------------------------------------------------------------------------
# Issue 10: tolerances honoured, the canonical invariant, truthiness.
# --------------------------------------------------------------------------


def test_pose_from_matrix_honours_tol():
    """A pose written with 4 decimals is orthonormal only to about 1e-4: it
    passes with tol=1e-3 (one validation, at that tol) and is refused at the
    default, with the default named."""
    T = np.round(Pose.from_matrix(rk.transform_from(rk.rotz(0.3) @ rk.rotx(0.2), [1.0, 2.0, 3.0])).as_matrix(), 4)
    P = Pose.from_matrix(T, tol=1e-3)
    # A Pose holds a rigid transform: the rotation block is that of the
    # block's quaternion (as Rotation.from_matrix reads it), within the
    # input's own error of it, and the translation is the input's.
    S = P.as_matrix()
    assert rk.is_rotation(S[:3, :3])
    # T's entries are within half a unit of the 4th decimal of a rotation, and
    # the rotation read from them moves each entry by about that again, so
    # 2 × 3 half-units (three terms per entry) bound it (measured: 4.4e-5)
    half_unit = 0.5 * 10.0**-4
    assert np.abs(S[:3, :3] - T[:3, :3]).max() <= 6 * half_unit
    np.testing.assert_array_equal(S[:3, 3], T[:3, 3])
    np.testing.assert_array_equal(S[3], [0.0, 0.0, 0.0, 1.0])
    # ... so that what is done with it later does not re-refuse it.
    np.testing.assert_allclose((P @ P.inv()).as_matrix(), np.eye(4), rtol=0, atol=8 * np.finfo(float).eps)
    assert P.rotation.magnitude() > 0 and np.isfinite(P.log()).all()
    exact = Pose.from_matrix(rk.transform_from(rk.rotz(0.3), [1.0, 2.0, 3.0]), tol=1e-3).as_matrix()
    np.testing.assert_array_equal(exact, rk.transform_from(rk.rotz(0.3), [1.0, 2.0, 3.0]))  # within the default: kept bit for bit
    with pytest.raises(ValueError, match=r"Pose\.from_matrix: .*1\.49e-08"):
        Pose.from_matrix(T)
    T_row = T.copy()
    T_row[3, 0] = 5e-4  # the last row is checked with the same tol, and stored exact
    np.testing.assert_array_equal(Pose.from_matrix(T_row, tol=1e-3).as_matrix()[3], [0.0, 0.0, 0.0, 1.0])
    with pytest.raises(ValueError, match="Pose.from_matrix"):
        Pose.from_matrix(T_row, tol=1e-4)


def test_float32_rotation_in_a_float64_pose():
    """A float32 Rotation with a float64 translation makes a float64 pose
    whose rotation block is the float64 matrix of the quaternion: a
    rotation to float64's tolerance, so inv, rotation and log accept it."""
    r = Rotation.from_axis_angle(np.float32(0.7), np.array([1.0, 2.0, 3.0], np.float32))
    P = Pose(r, [1.0, 2.0, 3.0])
    assert P.dtype == np.float64
    assert rk.is_rotation(P.as_matrix()[:3, :3])
    np.testing.assert_array_equal(P.as_matrix()[:3, :3], rk.matrix_from_quat(r.as_quat_wxyz().astype(np.float64)))
    assert P.inv().dtype == np.float64 and P.rotation.dtype == np.float64 and np.isfinite(P.log()).all()
    # the same with the translation given as a Vector
    Q = Pose(r, Vector(np.array([1.0, 2.0, 3.0])))
    np.testing.assert_array_equal(Q.as_matrix(), P.as_matrix())


def _assert_canonical(r):
    """The invariant of docs/conventions.md: unit, w ≥ 0 (+0, not −0) and,
    at w = 0, the first non-zero of x, y, z positive."""
    q = np.asarray(r.as_quat_wxyz(), dtype=np.float64).reshape(-1, 4)
    w = q[:, 0]
    assert (w >= 0).all() and not np.signbit(w).any(), q
    for row in q[w == 0]:
        nz = row[1:][row[1:] != 0]
        assert nz.size and nz[0] > 0, row


# Unit quaternions (w, x, y, z) with the hard cases of the invariant: half
# turns (w = 0) whose first non-zero vector component is negative, at every
# position, next to a generic rotation and the identity.
_CANON_Q = np.array(
    [
        [1.0, 0.0, 0.0, 0.0],
        [0.0, 1.0, 0.0, 0.0],
        [0.0, -1.0, 0.0, 0.0],
        [0.0, 0.0, -1.0, 0.0],
        [0.0, 0.0, 0.0, -1.0],
        [0.0, 0.0, -0.6, 0.8],
        [0.0, -0.48, 0.6, 0.64],
        [0.5, -0.5, 0.5, -0.5],
        [0.8, -0.6, 0.0, 0.0],
    ]
)


_DAV_AXES = np.array([[0.0, 0.6, 0.8], [1.0, 0.0, 0.0], [0.0, 0.8, -0.6]])  # a1 ⟂ a2 ⟂ a3 (Tait–Bryan-like, tilted)


def _rotation_methods():
    """Every way to get a Rotation: (name, function of a canonical batch r)."""
    q = _CANON_Q
    return {
        "from_quat_wxyz": lambda r: Rotation.from_quat_wxyz(-q),
        "from_quat_xyzw": lambda r: Rotation.from_quat_xyzw(-q[:, [1, 2, 3, 0]]),
        "from_matrix": lambda r: Rotation.from_matrix(r.as_matrix()),
        "from_axis_angle": lambda r: Rotation.from_axis_angle(np.pi, -np.eye(3)),
        "from_rotvec": lambda r: Rotation.from_rotvec(r.as_rotvec()),
        "from_euler": lambda r: Rotation.from_euler(r.as_euler("ZYX"), "ZYX"),
        "from_mrp": lambda r: Rotation.from_mrp(r.as_mrp()),
        "from_mrp(shadow)": lambda r: Rotation.from_mrp(rk.shadow_mrp_from_quat(r.as_quat_wxyz()[1:])),
        "pow": lambda r: r ** np.array([[1.0], [-1.0], [3.0]]),
        "from_davenport": lambda r: Rotation.from_davenport(r.as_davenport(_DAV_AXES, "intrinsic"), _DAV_AXES, "intrinsic"),
        "identity": lambda r: Rotation.identity((3,)),
        "random": lambda r: Rotation.random((50,), 7),
        "inv": lambda r: r.inv(),
        "inv.inv": lambda r: r.inv().inv(),
        "matmul": lambda r: r @ Rotation.identity(),
        "matmul_inv": lambda r: r.inv() @ Rotation.identity(),
        "slerp": lambda r: r.slerp(r.inv(), np.array([[0.0], [1.0]])),
        "interpolate": lambda r: Rotation.concatenate([r[1], r[1].inv(), r[2]]).interpolate([0, 1, 2], [0, 1, 2]),
        "mean": lambda r: r[2:3].inv().mean(),
        "getitem": lambda r: r.inv()[1:5],
        "reshape": lambda r: r.inv().reshape(3, 3),
        "concatenate": lambda r: Rotation.concatenate([r.inv(), r]),
        "pose.rotation": lambda r: Pose(r, np.zeros(3, r.dtype)).rotation,
        "pose.inv.rotation": lambda r: Pose(r, np.zeros(3, r.dtype)).inv().rotation,
    }


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("name", sorted(_rotation_methods()))
def test_every_rotation_method_keeps_the_canonical_invariant(name, dtype):
    r = Rotation.from_quat_wxyz(_CANON_Q.astype(dtype))
    _assert_canonical(r)
    out = _rotation_methods()[name](r)
    assert type(out) is Rotation
    _assert_canonical(out)


def test_inverse_of_a_half_turn_is_itself():
    """At w = 0 the inverse (conjugate, −q) is the same quaternion once
    canonical: the half turn is its own inverse."""
    r = Rotation.from_quat_wxyz([0.0, 1.0, 0.0, 0.0])
    np.testing.assert_array_equal(r.inv().as_quat_wxyz(), [0.0, 1.0, 0.0, 0.0])
    assert not np.signbit(r.inv().as_quat_wxyz()).any()


@pytest.mark.parametrize(
    "make",
    [
        lambda: Rotation.identity(),
        lambda: Pose.identity(),
        lambda: Vector([0.0, 0.0, 0.0]),
        lambda: Point([0.0, 0.0, 0.0]),
        lambda: Rotation.identity((0,)),
        lambda: Pose.identity((2,)),
        lambda: Vector(np.zeros((0, 3))),
        lambda: Point(np.zeros((2, 3))),
    ],
    ids=["Rotation", "Pose", "Vector", "Point", "Rotation[0]", "Pose[2]", "Vector[0]", "Point[2]"],
)
def test_objects_are_truthy(make):
    """Every Rotation, Pose, Vector and Point is truthy (as in scipy), a
    single one and a batch alike, an empty batch included: truth never tests
    the size (len() and .shape do); a zero vector is still a Vector."""
    x = make()
    assert bool(x) is True
    assert (x or None) is x


def test_distance_to_itself_is_exactly_zero():
    """The vector part of conj(q) ⊗ q is exactly zero, so a rotation is at
    angle 0 from itself and isclose with atol=0 (an exact identity: no
    tolerance)."""
    r = Rotation.random((1003,), 41)
    np.testing.assert_array_equal(r.angle_between(r), 0.0)
    assert r.isclose(r, atol=0).all()


# --------------------------------------------------------------------------
# Issue 10: finite data near the largest float gives a finite answer or a
# named ValueError, never inf with a RuntimeWarning (pytest turns warnings
# into errors, so each call below also checks that none is emitted).
# --------------------------------------------------------------------------

BIG = 1e308
HUGE = 1.7e308  # 2·HUGE is beyond float64's range


def test_vector_norm_of_huge_and_tiny_coordinates():
    # |(1e308, 1e308, 0)| = √2·1e308 exactly; the scaled norm is within an
    # ulp of it (the reference is exact: √2 rounded, times a power-of-ten
    # float, two roundings of half an ulp each: 2 eps relative).
    got = Vector([BIG, BIG, 0.0]).norm()
    assert abs(got - np.sqrt(2.0) * BIG) <= 2 * _eps(np.float64) * got
    tiny = Vector([3e-320, 4e-320, 0.0]).norm()  # subnormals: 5e-320 to their resolution
    assert abs(tiny - 5e-320) <= 2 * 5e-324
    np.testing.assert_array_equal(Vector([[3.0, 4.0, 0.0], [0.0, 0.0, -2.0]]).norm(), [5.0, 2.0])
    with pytest.raises(ValueError, match=r"Vector\.norm: the result overflows float64"):
        Vector([HUGE, HUGE, 0.0]).norm()


def test_point_and_vector_arithmetic_overflow_is_named():
    d = Point([BIG, 0.0, 0.0], frame="A") - Point([-0.5 * BIG, 0.0, 0.0], frame="A")
    assert type(d) is Vector and d.frame == "A"
    np.testing.assert_array_equal(d.coords, [1.5 * BIG, 0.0, 0.0])  # exact
    cases = [
        (lambda: Point([HUGE, 0.0, 0.0]) - Point([-HUGE, 0.0, 0.0]), r"Point - Point"),
        (lambda: Point([HUGE, 0.0, 0.0]) + Vector([HUGE, 0.0, 0.0]), r"Point \+ Vector"),
        (lambda: Point([HUGE, 0.0, 0.0]) - Vector([-HUGE, 0.0, 0.0]), r"Point - Vector"),
        (lambda: Vector([HUGE, 0.0, 0.0]) + Vector([HUGE, 0.0, 0.0]), r"Vector \+ Vector"),
        (lambda: Vector([HUGE, 0.0, 0.0]) - Vector([-HUGE, 0.0, 0.0]), r"Vector - Vector"),
        (lambda: Vector([BIG, 0.0, 0.0]) * 10, r"Vector \* s"),
        (lambda: 10.0 * Vector([BIG, 0.0, 0.0]), r"Vector \* s"),
        (lambda: Vector([BIG, 0.0, 0.0]) / 1e-10, r"Vector / s"),
    ]
    for make, where in cases:
        with pytest.raises(ValueError, match=where + r": the result overflows float64"):
            make()


def test_vector_scale_factor_is_checked():
    v = Vector([1.0, 0.0, 0.0])
    for s in [np.inf, -np.inf, np.nan, [1.0, np.inf]]:
        with pytest.raises(ValueError, match=r"Vector \* s: the scale factor must be finite"):
            v * s
    with pytest.raises(ValueError, match=r"Vector / s: division by zero"):
        v / 0
    with pytest.raises(TypeError, match=r"Vector \* s: the scale factor must be a real number"):
        v * 1j
    np.testing.assert_array_equal((v * [2, 3]).coords, [[2.0, 0.0, 0.0], [3.0, 0.0, 0.0]])
    with pytest.raises(ValueError, match=r"Vector / s: the scale factor is beyond the range of float64"):
        v / 10**400


def test_float32_vector_times_a_python_number():
    """A Python number is a weak scalar (float32 stays float32), and the
    product is rounded once to float32: not after rounding the number to
    float32 first (1e-50 would become 0, 1e40 inf)."""
    v = Vector(np.array([1e30, -3.0, 0.5], np.float32), "A")
    c = v.coords.astype(np.float64)  # exact
    for out, exact in [(v * 1e-50, c * 1e-50), (v / 1e40, c / 1e40), (2 * v, c * 2), (v / 3, c / 3)]:
        assert out.dtype == np.float32 and out.frame == "A"
        np.testing.assert_array_equal(out.coords, exact.astype(np.float32))
    with pytest.raises(ValueError, match=r"Vector \* s: the result overflows float32"):
        v * 1e10
    # An array factor is NumPy's promotion: float64 with float32.
    assert (v * np.array([2.0])).dtype == np.float64


def test_longdouble_beyond_float64_is_named():
    big = np.array([np.longdouble("1e400"), 0, 0])
    if not np.isfinite(big).all():
        pytest.skip("longdouble is float64 on this platform")
    with pytest.raises(ValueError, match=r"Vector: coords has \w+ values beyond the range of float64"):
        Vector(big)
    assert Vector(np.array([1, 2, 3], dtype=np.longdouble)).dtype == np.float64
    # The functions that convert their input themselves say the same.
    M = np.eye(3, dtype=np.longdouble) * np.longdouble("1e400")
    for call, where in [
        (lambda: rk.sym_skew(M), r"sym_skew: A has"),
        (lambda: rk.project_to_rotation(M), r"project_to_rotation: M has"),
        (lambda: rk.matrix_from_axes(M[0], M[1], M[2]), r"matrix_from_axes: x_B has"),
        (lambda: rk.direction_cosines(np.eye(3), M), r"direction_cosines: axes_B has"),
    ]:
        with pytest.raises(ValueError, match=where + r" \w+ values beyond the range of float64"):
            call()


def test_pose_difference_and_isclose_with_huge_translations():
    R = Rotation.identity()
    a, b = Pose(R, [BIG, BIG, 0.0]), Pose(R, [0.0, BIG, 0.0])
    angle, dist = a.difference(b)
    assert angle == 0 and dist == BIG  # exact: the difference is (1e308, 0, 0)
    assert not a.isclose(b) and a.isclose(a)
    far = Pose(R, [-HUGE, 0.0, 0.0]), Pose(R, [HUGE, 0.0, 0.0])
    with pytest.raises(ValueError, match=r"Pose\.difference: the distance between the origins overflows float64"):
        far[0].difference(far[1])
    assert not far[0].isclose(far[1])  # too far apart to measure is not close


def test_mean_with_huge_tiny_integer_and_complex_weights():
    r = Rotation.random((3,), 51)
    ref = r.mean([1.0, 2.0, 3.0])
    # The mean is invariant under scaling the weights; the weights are
    # scaled by a power of two (exact), so these agree to the projection's
    # rounding: a few eps.
    for w in ([0.5e308, 1e308, 1.5e308], [2.0**-1070, 2.0**-1069, 3 * 2.0**-1070], [1, 2, 3]):
        assert r.mean(w).allclose(ref, atol=K * _eps(np.float64)), w
    assert r.mean([5e-324, 0.0, 0.0]).allclose(r[0], atol=K * _eps(np.float64))
    with pytest.raises(TypeError, match=r"Rotation\.mean: weights must be real numbers"):
        r.mean(np.array([1 + 1j, 1.0, 1.0]))
    with pytest.raises(ValueError, match="finite, non-negative"):
        r.mean([np.inf, 1.0, 1.0])


def test_mean_of_a_sum_that_cancels_is_not_unique():
    """I + Rx(π) + Ry(π) + Rz(π) = 0: the sum is rounding noise, whose
    singular values look well separated; the mean is not unique."""
    r = Rotation.from_rotvec([[0.0, 0.0, 0.0], [np.pi, 0.0, 0.0], [0.0, np.pi, 0.0], [0.0, 0.0, np.pi]])
    for w in (None, [2.0, 2.0, 2.0, 2.0]):
        with pytest.raises(ValueError, match="not unique"):
            r.mean(w)
    with pytest.raises(ValueError, match="not unique"):  # an exactly singular sum, diag(2, 0, 0)
        Rotation.from_quat_wxyz([[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0]]).mean()


def test_interpolate_with_times_near_the_largest_float():
    r = Rotation.random((2,), 52)
    # u = (t − t0)/(t1 − t0) formed from halves: the same u as for times ±1
    # (exact: the halving and the ratio are exact or one rounding, 1 eps).
    out = r.interpolate([-HUGE, HUGE], [-HUGE, 0.0, 0.5 * HUGE, HUGE])
    ref = r.interpolate([-1.0, 1.0], [-1.0, 0.0, 0.5, 1.0])
    assert out.allclose(ref, atol=K * _eps(np.float64))
    with pytest.raises(TypeError, match=r"Rotation\.interpolate: t must be real"):
        r.interpolate([0.0, 1.0], [0.5j])


def test_float32_interpolation_parameter_beyond_float32():
    r = Rotation.random((), 53, dtype=np.float32)
    p = Pose.random((), 53, dtype=np.float32)
    with pytest.raises(ValueError, match=r"Rotation\.slerp: t has values beyond the range of float32"):
        r.slerp(r, 1e300)
    with pytest.raises(ValueError, match=r"Pose\.interp: t has values beyond the range of float32"):
        p.interp(p, 1e300)
    assert r.slerp(r, [0.25, 2.0]).dtype == np.float32 and p.interp(p, 0.5).dtype == np.float32


@pytest.mark.parametrize("t", [1e10, -1e10, 1e300])
def test_pose_interp_far_outside_raises_no_warning(t):
    """transform_interp(I, T, 1e10) warned (issue 10): a unit rotation
    comes back for any finite t (the log is bounded, exp(t ξ) of a huge
    twist is still a rigid transform)."""
    a, b = Pose.identity(), Pose.random((), 54)
    out = a.interp(b, t)
    assert rk.is_transform(out.as_matrix())


# -- issue 14 (mrp): from_mrp, as_mrp and powers ---------------------------------


@pytest.mark.parametrize("dtype", DTYPES)
def test_mrp_round_trip_and_sets(dtype):
    r = Rotation.random((40,), 141, dtype=dtype, frames=("A", "B"))
    p = r.as_mrp()
    assert p.dtype == dtype and p.shape == (40, 3)
    assert (np.linalg.norm(p.astype(np.float64), axis=-1) <= 1 + 4 * _eps(dtype)).all()  # |p| = tan(θ/4) ≤ 1
    back = Rotation.from_mrp(p, frames=("A", "B"))
    assert back.frames == ("A", "B") and back.dtype == dtype
    # two conversions of ≤ 4 eps each (oracle.BUDGET): 8 eps on the quaternion
    np.testing.assert_allclose(back.as_quat_wxyz(), r.as_quat_wxyz(), rtol=0, atol=8 * _eps(dtype))
    # the shadow set −p/|p|² is the same rotation
    shadow = -p / np.sum(p * p, axis=-1, keepdims=True)
    assert Rotation.from_mrp(shadow, frames=("A", "B")).allclose(r, atol=K * _eps(dtype))
    # scipy's values: a quarter turn about z is tan(π/8) z
    np.testing.assert_allclose(Rotation.from_axis_angle(np.pi / 2, [0.0, 0.0, 1.0]).as_mrp(), [0, 0, math.tan(math.pi / 8)], atol=2e-16)


def test_mrp_bad_input_is_named():
    with pytest.raises(ValueError, match=r"^Rotation.from_mrp: p contains NaN or inf"):
        Rotation.from_mrp([0.0, np.inf, 0.0])
    with pytest.raises(ValueError, match=r"^Rotation.from_mrp: p must have shape \(\.\.\., 3\)"):
        Rotation.from_mrp([0.0, 1.0])
    with pytest.raises(TypeError, match="frames"):
        Rotation.from_mrp([0.0, 0.0, 0.0], frames="AB")


@pytest.mark.parametrize("dtype", DTYPES)
def test_pow_semantics(dtype):
    """scipy's ``r ** t``: 0 the identity, 1 itself, −1 the inverse, n the
    n-fold product, fractions along the shorter arc; canonical storage."""
    r = Rotation.random((30,), 142, dtype=dtype, frames=("A", "A"))
    tol = K * _eps(dtype)
    assert (r**0).allclose(Rotation.identity((30,), dtype=dtype), atol=0.0)
    assert (r**1).allclose(r, atol=tol) and (r**-1).allclose(r.inv(), atol=tol)
    assert (r**3).allclose(r @ r @ r, atol=tol) and (r**-2).allclose(r.inv() @ r.inv(), atol=tol)
    half = r**0.5
    assert half.dtype == dtype and half.frames == ("A", "A")
    assert (half @ half).allclose(r, atol=tol)
    assert (half.as_quat_wxyz()[..., 0] >= 0).all()
    # the shorter arc: the angle of r^t is |t|θ for |t|θ ≤ π
    np.testing.assert_allclose(half.magnitude(), 0.5 * r.magnitude(), rtol=0, atol=tol)
    # an array t broadcasts against the batch
    ts = np.linspace(0.0, 1.0, 5, dtype=dtype)[:, None]
    assert (r**ts).shape == (5, 30)
    # frames follow R @ R
    assert (Rotation.random((), 1) ** 2.5).frames == (None, None)
    assert (Rotation.random((), 1, frames=("A", None)) ** 2).frames == ("A", None)


def test_pow_bad_input_is_named():
    r = Rotation.random((2,), 143)
    with pytest.raises(rk.FrameMismatchError, match=r"Rotation \*\* t: .*\('A', 'B'\)"):
        Rotation.random((), 1, frames=("A", "B")) ** 2
    with pytest.raises(ValueError, match=r"^Rotation \*\* t: t contains NaN or inf"):
        r ** np.nan
    with pytest.raises(ValueError, match=r"^Rotation \*\* t: t·θ, the angle to turn through, overflows"):
        Rotation.from_rotvec([0.0, 0.0, np.pi]) ** 1.7e308  # t·θ/2 = 2.7e308
    with pytest.raises(ValueError, match=r"^Rotation \*\* t: t has values beyond the range of float32"):
        Rotation.random((), 1, dtype=np.float32) ** 1e300
    with pytest.raises(TypeError, match="real numbers"):
        r ** "2"
    with pytest.raises(TypeError):
        pow(r, 2, 5)
