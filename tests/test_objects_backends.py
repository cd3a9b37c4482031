"""The objects on every backend: the group axioms of tests/test_objects.py
run through the ``xp`` fixture (tests/conftest.py: NumPy, array_api_strict,
torch float32/float64, JAX float32/float64, Dask, and CUDA torch, JAX on a
GPU and CuPy where a GPU is present), each result checked to be of the
backend's array type, dtype and device (no silent NumPy); the
methods that used to leak or fail (degrees, isclose, slerp, mean, interpolate,
norms, dtype arguments) against NumPy; and Rotation, Pose, Vector and Point
as JAX pytrees through jax.jit, jax.vmap and jax.grad, for every object
method the docs use (docs/tour-objects.md, README).

Tolerances are multiples of the dtype's eps, as in tests/test_objects.py: a
chain of k unit quaternions or rigid transforms is within about k·(a few)
eps, and the distance measures are accurate to an eps or two, so K = 16 eps
covers each check; against NumPy (the same maths through _xp), the parity
budget of tests/test_backends.py is 4 eps per operation, and a method here
composes at most four operations, hence 16 eps there too.
"""

from __future__ import annotations

import pickle

import numpy as np
import pytest

import rigidkit as rk
from rigidkit import Point, Pose, Rotation, Vector

K = 16  # eps multiple (see the module docstring)
SHAPES = [(), (3,), (2, 3)]


class ObjectBackend:
    """The shared backend description (tests/backends.py, the ``xp``
    fixture) with what the object tests use: the library's own float dtype
    object for ``dtype=`` arguments (JAX's scalar type, which names JAX;
    NumPy's for NumPy and Dask, whose arrays only ``like=`` can ask for),
    the eps, and ``check`` as an assertion."""

    def __init__(self, xp):
        self.xp = xp
        self.name = {"array_api_strict": "strict"}.get(xp.library, xp.library)
        self.np_dtype = xp.np_dtype
        self.eps = float(np.finfo(self.np_dtype).eps)
        if xp.library == "jax":
            import jax.numpy as jnp

            self.dtype = getattr(jnp, self.np_dtype.name)
        else:
            self.dtype = xp.dtype()
        # dtype= names the library for torch, array_api_strict and JAX; a
        # NumPy dtype names NumPy (so Dask's objects come from like=).
        self.dtype_names_library = xp.library not in ("dask", "cupy")
        self.asarray, self.to_numpy = xp.asarray, xp.to_numpy

    def __repr__(self):
        return self.xp.id

    def check(self, a):
        """``a`` is an array of this backend and dtype (no silent NumPy)."""
        why = self.xp.check(a, self.np_dtype)
        assert why is None, why
        return a


@pytest.fixture
def be(xp):
    """Every backend of the ``xp`` fixture (NumPy, array_api_strict, torch
    and JAX in float32 and float64, Dask; the GPU ones where present)."""
    return ObjectBackend(xp)


def _data(obj):
    return obj._data if hasattr(obj, "_data") else obj._coords


def _like(be):
    return be.asarray(np.zeros(1))


class RotationGroup:
    cls = Rotation

    @staticmethod
    def random(shape, seed, be):
        return Rotation.random(shape, seed, like=_like(be))

    @staticmethod
    def identity(shape, be):
        return Rotation.identity(shape, like=_like(be))

    @staticmethod
    def exp(tangent, be):
        return Rotation.from_rotvec(tangent[..., :3])

    @staticmethod
    def log(x):
        return x.as_rotvec()

    dim = 3

    @staticmethod
    def interp(a, b, t):
        return a.slerp(b, t)

    @staticmethod
    def distance(a, b, be):
        return be.to_numpy(a.angle_between(b)).astype(np.float64)


class PoseGroup:
    cls = Pose

    @staticmethod
    def random(shape, seed, be):
        return Pose.random(shape, seed, like=_like(be))

    @staticmethod
    def identity(shape, be):
        return Pose.identity(shape, like=_like(be))

    @staticmethod
    def exp(tangent, be):
        return Pose.exp(tangent)

    @staticmethod
    def log(x):
        return x.log()

    dim = 6

    @staticmethod
    def interp(a, b, t):
        return a.interp(b, t)

    @staticmethod
    def distance(a, b, be):
        angle, dist = a.difference(b)
        pa, pb = (be.to_numpy(x.translation).astype(np.float64) for x in (a, b))
        scale = 1 + np.maximum(np.linalg.norm(pa, axis=-1), np.linalg.norm(pb, axis=-1))
        return np.maximum(be.to_numpy(angle).astype(np.float64), be.to_numpy(dist).astype(np.float64) / scale)


GROUPS = [RotationGroup, PoseGroup]
axioms = pytest.mark.parametrize(
    "G, shape", [(G, s) for G in GROUPS for s in SHAPES], ids=lambda x: x.cls.__name__ if hasattr(x, "cls") else str(x)
)


def _skip_shape(be, shape):
    # JAX compiles each small operation for each new shape in op-by-op mode
    # (seconds per test): one batch shape there keeps the file fast; the
    # other backends run them all.
    if be.name == "jax" and shape != (3,):
        pytest.skip("JAX: the batch shape (3,) only (compile time)")


@axioms
def test_identity_is_neutral(be, G, shape):
    _skip_shape(be, shape)
    a, e = G.random(shape, 1, be), G.identity((), be)
    for x in (e @ a, a @ e):
        be.check(_data(x))
        # the kernels keep a exactly (products with exact 0s and 1s); the _xp
        # path renormalises the product, an ulp or two in float32 (measured
        # 1.5 ulp): within the parity budget
        assert G.distance(x, a, be).max() <= K * be.eps


@axioms
def test_inverse_and_associativity(be, G, shape):
    _skip_shape(be, shape)
    a, b, c = (G.random(shape, s, be) for s in (2, 3, 4))
    e = G.identity(shape, be)
    for x, y in [(a @ a.inv(), e), (a.inv() @ a, e), (a.inv().inv(), a), ((a @ b) @ c, a @ (b @ c))]:
        be.check(_data(x))
        assert G.distance(x, y, be).max() <= K * be.eps


@axioms
def test_exp_log(be, G, shape):
    _skip_shape(be, shape)
    a = G.random(shape, 6, be)
    back = G.exp(be.check(G.log(a)), be)
    assert G.distance(back, a, be).max() <= K * be.eps
    xi = np.random.default_rng(7).uniform(-1.0, 1.0, (*shape, G.dim))
    out = be.check(G.log(G.exp(be.asarray(xi), be)))
    assert np.abs(be.to_numpy(out) - xi.astype(be.np_dtype)).max() <= 4 * K * be.eps


@axioms
def test_interpolation_end_points(be, G, shape):
    _skip_shape(be, shape)
    a, b = G.random(shape, 8, be), G.random(shape, 9, be)
    for t, end in ((0.0, a), (1.0, b), (be.asarray(np.ones(shape)), b)):
        x = G.interp(a, b, t)
        be.check(_data(x))
        assert G.distance(x, end, be).max() <= K * be.eps
    step = a.inv() @ G.interp(a, b, 0.5)
    assert G.distance(a @ step @ step, b, be).max() <= 4 * K * be.eps


@axioms
def test_batch_behaviour(be, G, shape):
    _skip_shape(be, shape)
    a = G.random(shape, 10, be)
    if be.name != "jax":  # jax arrays pickle through NumPy
        b = pickle.loads(pickle.dumps(a))
        np.testing.assert_array_equal(be.to_numpy(b.as_matrix()), be.to_numpy(a.as_matrix()))
    if shape:
        be.check(_data(a[0]))
        np.testing.assert_array_equal(be.to_numpy(a[0].as_matrix()), be.to_numpy(a.as_matrix())[0])
        assert [x.shape for x in a] == [shape[1:]] * shape[0]
        assert be.check(_data(G.cls.concatenate([a, a]))).shape[0] == 2 * shape[0]
        flat = a.reshape(-1)
        assert flat.shape == (int(np.prod(shape)),)
        be.check(_data(flat))
        assert a.allclose(flat.reshape(shape)) is True


def _roll(x):
    """The batch shifted by one (torch refuses the negative steps of x[::-1])."""
    return type(x).concatenate([x[1:], x[:1]])


def test_methods_keep_the_backend_and_match_numpy(be):
    """Each method that used to leak NumPy or fail on another backend
    (issue 13's list) returns the backend's arrays and NumPy's values."""
    rng = np.random.default_rng(11)
    q = Rotation.random((4,), 12).as_quat_wxyz().astype(be.np_dtype)
    v = rng.normal(size=(4, 3)).astype(be.np_dtype)
    T = Pose.random((4,), 13).as_matrix().astype(be.np_dtype)
    w = np.arange(1.0, 5.0).astype(be.np_dtype)
    tol = K * be.eps
    R_np, R_x = Rotation.from_quat_wxyz(q), Rotation.from_quat_wxyz(be.asarray(q))
    P_np, P_x = Pose.from_matrix(T), Pose.from_matrix(be.asarray(T))
    cases = {
        "from_quat_xyzw": lambda R, a: Rotation.from_quat_xyzw(a(q[..., [1, 2, 3, 0]])).as_quat_wxyz(),
        "from_rotvec deg": lambda R, a: Rotation.from_rotvec(a(v * 50), degrees=True).as_quat_wxyz(),
        "from_axis_angle deg": lambda R, a: Rotation.from_axis_angle(a(v[:, 0] * 50), a(v), degrees=True).as_quat_wxyz(),
        "as_rotvec deg": lambda R, a: R.as_rotvec(degrees=True) / 180,
        "as_axis_angle deg": lambda R, a: R.as_axis_angle(degrees=True)[0] / 180,
        "slerp": lambda R, a: R.slerp(_roll(R), 0.25).as_quat_wxyz(),
        "slerp array t": lambda R, a: R.slerp(_roll(R), a(np.full(4, 0.25))).as_quat_wxyz(),
        "interpolate": lambda R, a: R.interpolate(a([0.0, 1.0, 2.0, 4.0]), a([0.5, 3.0, 4.0])).as_quat_wxyz(),
        "mean": lambda R, a: R.mean().as_quat_wxyz(),
        "mean weights": lambda R, a: R.mean(a(w)).as_quat_wxyz(),
        "isclose": lambda R, a: R.isclose(_roll(R)),
        "Vector": lambda R, a: Vector(a(v)).coords,
        "Vector.norm": lambda R, a: Vector(a(v)).norm(),
        "Vector * s": lambda R, a: (Vector(a(v)) * 2.0 / 4.0).coords,
        "Point - Point": lambda R, a: (Point(a(v)) - Point(a(v[::-1]))).coords,
        "R @ Vector": lambda R, a: (R @ Vector(a(v))).coords,
    }
    pose_cases = {
        "Pose.inv": lambda P, a: P.inv().as_matrix(),
        "Pose @ Pose": lambda P, a: (P @ _roll(P)).as_matrix(),
        "Pose @ Point": lambda P, a: (P @ Point(a(v))).coords,
        "Pose @ Vector": lambda P, a: (P @ Vector(a(v))).coords,
        "Pose.rotation": lambda P, a: P.rotation.as_quat_wxyz(),
        "Pose.translation": lambda P, a: P.translation,
        "Pose.log": lambda P, a: P.log(),
        "Pose.interp": lambda P, a: P.interp(_roll(P), 0.25).as_matrix(),
        "Pose.difference": lambda P, a: P.difference(_roll(P))[1],
        "Pose.isclose": lambda P, a: P.isclose(_roll(P)),
        "Pose(R, p)": lambda P, a: Pose(P.rotation, a(v)).as_matrix(),
    }
    checked = []
    for obj_np, obj_x, table in ((R_np, R_x, cases), (P_np, P_x, pose_cases)):
        for name, f in table.items():
            got = f(obj_x, be.asarray)
            be.check(got) if "isclose" not in name else None
            want = f(obj_np, lambda x: np.asarray(x, be.np_dtype))
            got = be.to_numpy(got)
            if want.dtype == bool:
                np.testing.assert_array_equal(got, want, err_msg=name)
            else:
                np.testing.assert_allclose(got, want, atol=tol, rtol=0, err_msg=name)
            checked.append(name)
    assert len(checked) == len(cases) + len(pose_cases)
    assert R_x.allclose(R_x) is True and P_x.allclose(P_x) is True


def test_allclose_under_jit_is_refused_not_guessed():
    """allclose returns a Python bool: under jax.jit there is none, and
    answering True without looking would be a silent wrong answer."""
    jax = pytest.importorskip("jax")
    import jax.numpy as jnp

    R = Rotation.from_rotvec(jnp.asarray([0.0, 0.0, 1.0]))
    with pytest.raises(TypeError, match="Rotation.allclose returns a Python bool"):
        jax.jit(lambda r: r.allclose(r))(R)
    assert bool(jax.jit(lambda r: r.isclose(r.inv().inv()).all())(R))


def test_dtype_arguments_take_the_backend_dtypes(be):
    made = [Rotation.identity((2,), like=be.asarray([0.0])), Pose.identity(like=be.asarray([0.0]))]
    made.append(Rotation.random((2,), 1, like=be.asarray([0.0])))
    if be.dtype_names_library:
        made += [
            Rotation.identity((2,), dtype=be.dtype),
            Rotation.random((2,), 1, dtype=be.dtype),
            Pose.identity((2,), dtype=be.dtype),
            Pose.random((2,), 1, dtype=be.dtype),
        ]
        be.check(rk.quat_identity((3,), be.dtype))
    for obj in made:
        be.check(obj._data)
    be.check(rk.quat_identity(like=be.asarray([0.0])))
    # the same numbers as NumPy's: the draws are NumPy's
    np.testing.assert_allclose(  # normalised by _xp there, by the kernel here: the parity budget, 4 eps
        be.to_numpy(Rotation.random((3,), 5, like=be.asarray([0.0])).as_quat_wxyz()),
        Rotation.random((3,), 5, dtype=be.np_dtype).as_quat_wxyz(),
        atol=4 * be.eps,
        rtol=0,
    )
    assert rk.rotation_tolerance(be.dtype) == rk.rotation_tolerance(be.np_dtype)


def test_torch_tensors_that_require_grad_are_kept():
    """Torch tensors have no __array_namespace__: they used to go through
    np.asarray ("Can't call numpy() on Tensor that requires grad")."""
    pytest.importorskip("array_api_compat")
    torch = pytest.importorskip("torch")
    q = torch.tensor([[0.1, 0.2, 0.3, 0.9]], dtype=torch.float64, requires_grad=True)
    r = Rotation.from_quat_xyzw(q)
    assert r._data.requires_grad
    v = Vector(torch.tensor([1.0, 2.0, 3.0], dtype=torch.float64, requires_grad=True))
    (r @ v).coords.sum().backward()
    assert q.grad is not None and torch.isfinite(q.grad).all()
    assert "Rotation" in repr(r[0]) and "Vector" in repr(v)


# -- JAX: pytrees through jit, vmap and grad -----------------------------------


_ROTVECS = np.array([[0.0, 0.0, 0.0], [0.0, 0.5, 0.0], [0.3, 0.0, 0.0]])


def _other(R, v):
    """A second rotation with R's frames (those an interpolation needs)."""
    return Rotation.from_rotvec(v.coords, frames=R.frames)


def _doc_cases(keys):
    """Every object method docs/tour-objects.md and the README use, as a
    function of (rotations, poses, vectors) batches of shape (4,)."""
    return {
        "Rotation.from_matrix": lambda R, T, v: Rotation.from_matrix(R.as_matrix(), frames=("A", "B")),
        "Rotation.from_quat_wxyz": lambda R, T, v: Rotation.from_quat_wxyz(R.as_quat_wxyz()),
        "Rotation.from_quat_xyzw": lambda R, T, v: Rotation.from_quat_xyzw(R.as_quat_xyzw()),
        "Rotation.from_axis_angle": lambda R, T, v: Rotation.from_axis_angle(v.coords[..., 0], v.coords, degrees=True),
        "Rotation.from_rotvec": lambda R, T, v: Rotation.from_rotvec(v.coords),
        "Rotation.from_euler": lambda R, T, v: Rotation.from_euler(v.coords, "ZYX", degrees=True),
        "Rotation.identity": lambda R, T, v: Rotation.identity(like=v.coords) @ R,
        "Rotation.as_axis_angle": lambda R, T, v: R.as_axis_angle()[1],
        "Rotation.as_euler": lambda R, T, v: R.as_euler("ZYX"),
        "Rotation.as_rotvec": lambda R, T, v: R.as_rotvec(),
        "Rotation.magnitude": lambda R, T, v: R.magnitude(degrees=True),
        "Rotation.inv @": lambda R, T, v: R.inv() @ R,
        "Rotation @ Vector": lambda R, T, v: R @ v,
        "Rotation.angle_between": lambda R, T, v: R.angle_between(_other(R, v)),
        "Rotation.isclose": lambda R, T, v: R.isclose(_other(R, v)),
        "Rotation.slerp": lambda R, T, v: R.slerp(_other(R, v), 0.25),
        "Rotation.mean": lambda R, T, v: R.mean(),
        "Rotation.mean weights": lambda R, T, v: R.mean(v.coords[..., 0] ** 2 + 0.5),
        "Rotation.interpolate": lambda R, T, v: keys.interpolate([0.0, 1.0, 2.0], v.coords[..., 0] ** 2 / (1.0 + v.coords[..., 0] ** 2)),
        "Rotation.as_quat_wxyz": lambda R, T, v: R.as_quat_wxyz(),
        "Pose()": lambda R, T, v: Pose(R, v.coords, frames=("A", "B")),
        "Pose.from_matrix": lambda R, T, v: Pose.from_matrix(T.as_matrix()),
        "Pose.exp": lambda R, T, v: Pose.exp(T.log()),
        "Pose.log": lambda R, T, v: T.log(),
        "Pose.inv @": lambda R, T, v: T.inv() @ T,
        "Pose @ Point": lambda R, T, v: T @ Point(v.coords),
        "Pose @ Vector": lambda R, T, v: T @ v,
        "Pose.rotation": lambda R, T, v: T.rotation,
        "Pose.translation": lambda R, T, v: T.translation,
        "Pose.interp": lambda R, T, v: T.interp(Pose(_other(T.rotation, v), v.coords), 0.5),
        "Pose.isclose": lambda R, T, v: T.isclose(Pose(_other(T.rotation, v), v.coords)),
        "Vector.norm": lambda R, T, v: v.norm(),
        "Point - Point": lambda R, T, v: Point(v.coords) - Point(v.coords * 2.0),
    }


def _leaves(x):
    import jax

    return [np.asarray(a) for a in jax.tree_util.tree_leaves(x)]


def _labels(x):
    return getattr(x, "frames", getattr(x, "frame", None))


@pytest.mark.parametrize("x64", [False, True], ids=["float32", "float64"])
def test_jax_jit_vmap_of_the_documented_methods(x64):
    """Every documented method under jax.jit and under jax.vmap (jitted, so
    that all of them compile once: JAX's op-by-op mode compiles each small
    operation, minutes for this table) against the same objects on NumPy."""
    jax = pytest.importorskip("jax")
    import jax.numpy as jnp

    with jax.enable_x64(x64):
        dt = np.float64 if x64 else np.float32
        eps = float(np.finfo(dt).eps)
        cases = _doc_cases(Rotation.from_rotvec(_ROTVECS.astype(dt)))

        def run_all(R, T, v):
            return {name: f(R, T, v) for name, f in cases.items()}

        R = Rotation.random((4,), 1, dtype=dt, frames=("A", "B"))
        T = Pose.random((4,), 2, dtype=dt, frames=("A", "B"))
        v = Vector(np.random.default_rng(3).normal(size=(4, 3)).astype(dt), frame="B")
        want = run_all(R, T, v)
        Rj, Tj, vj = (jax.tree_util.tree_map(jnp.asarray, x) for x in (R, T, v))
        assert isinstance(Rj._data, jax.Array) and Rj.frames == ("A", "B")
        jitted = jax.jit(run_all)(Rj, Tj, vj)
        mapped = jax.jit(jax.vmap(run_all))(Rj, Tj, vj)
        for name, eager in want.items():
            # a mean reduces the batch: under vmap each element is its own
            # batch, so only jit is compared with the eager whole-batch mean
            for x in (jitted[name],) if name.startswith("Rotation.mean") else (jitted[name], mapped[name]):
                is_object = hasattr(eager, "frames") or hasattr(eager, "frame")
                assert (type(x) is type(eager)) if is_object else isinstance(x, jax.Array), name
                assert _labels(x) == _labels(eager), name
                for a, b in zip(jax.tree_util.tree_leaves(x), jax.tree_util.tree_leaves(eager), strict=True):
                    assert isinstance(a, jax.Array), name
                    a, b = np.asarray(a), np.asarray(b)
                    assert a.shape == b.shape and a.dtype == b.dtype, name
                    if a.dtype == bool:
                        np.testing.assert_array_equal(a, b, err_msg=name)
                    else:  # the same maths, traced or not: a few eps (see the module docstring)
                        scale = max(1.0, float(np.abs(b).max()))  # degrees, translations
                        np.testing.assert_allclose(a, b, atol=K * eps * scale, rtol=0, err_msg=name)


def test_jax_pytrees_keep_frames_and_take_gradients():
    jax = pytest.importorskip("jax")
    import jax.numpy as jnp

    with jax.enable_x64(True):
        R = Rotation.from_rotvec(jnp.asarray([[0.1, 0.2, 0.3], [0.3, -0.2, 0.1]]), frames=("A", "B"))
        leaves, tree = jax.tree_util.tree_flatten(R)
        assert len(leaves) == 1 and jax.tree_util.tree_unflatten(tree, leaves).frames == ("A", "B")
        for obj in (Pose(R, jnp.ones((2, 3))), Vector(jnp.ones(3), frame="A"), Point(jnp.ones(3), frame="B")):
            back = jax.tree_util.tree_map(lambda a: a * 1.0, obj)
            assert type(back) is type(obj) and jax.tree_util.tree_structure(back) == jax.tree_util.tree_structure(obj)
        # grad through an object: d/dv of the rotated vector's first component
        v = jnp.asarray([0.0, 0.0, 0.3])
        g = jax.grad(lambda v: (Rotation.from_rotvec(v) @ Vector(jnp.asarray([1.0, 0.0, 0.0]))).coords[1])(v)
        # R_z(θ)·e₁ = (cos θ, sin θ, 0): ∂ sin θ/∂v_z = cos θ, exact to a few eps
        np.testing.assert_allclose(np.asarray(g), [0.0, 0.0, np.cos(0.3)], atol=K * float(np.finfo(np.float64).eps))
        # a gradient with respect to an object is an object (jaxlie's convention)
        gR = jax.grad(lambda r: r.as_rotvec().sum())(R[0])
        assert type(gR) is Rotation and gR.frames == ("A", "B")
        # iteration and indexing of a batch inside vmap (one axis mapped away)
        out = jax.vmap(lambda r: [x.magnitude() for x in r][1] + r[0].magnitude())(R.reshape(1, 2))
        np.testing.assert_allclose(np.asarray(out), np.asarray(R.magnitude().sum())[None], atol=K * 2.2e-16)
