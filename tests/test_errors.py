"""Bad input to the public functions: clear exceptions, never a crash, a
warning, a leaked private exception or a changed NumPy error state; and the
policy for non-unit quaternions (any finite non-zero q means q/|q|).

Every failing call goes through :func:`raises_cleanly`, which checks that the
call raises the expected exception, emits no warning, leaves ``np.geterr()``
as it was, and that a valid call right after it still gives the same answer
as before.
"""

from __future__ import annotations

import functools
import inspect
import re
import warnings
from dataclasses import dataclass
from typing import Callable

import numpy as np
import pytest

import rigidkit as rk
from rigidkit import _dispatch, _registry

CORE = {"angle": (), "rot": (3, 3), "mat": (3, 3), "vec": (3,), "quat": (4,), "cyl": (3,), "sph": (3,), "tf": (4, 4), "twist": (6,)}


def _sample(kind, rng, batch, dtype=np.float64):
    """Valid values of one operand kind."""
    if kind == "angle":
        a = rng.uniform(0.5, 3.0, size=batch)  # non-zero: valid with any axis but a zero one
    elif kind == "rot":
        a = rk.matrix_from_quat(rng.normal(size=(*batch, 4)))
    elif kind in ("cyl", "sph"):  # (r, θ, h), (r, θ, φ): r > 0
        a = rng.uniform(0.5, 3.0, size=(*batch, 3))
    elif kind == "tf":  # [[R, p], [0 0 0 1]]
        a = np.zeros((*batch, 4, 4))
        a[..., :3, :3] = rk.matrix_from_quat(rng.normal(size=(*batch, 4)))
        a[..., :3, 3] = rng.normal(size=(*batch, 3))
        a[..., 3, 3] = 1.0
    else:
        a = rng.normal(size=(*batch, *CORE[kind]))
    return np.asarray(a, dtype=dtype)


@dataclass(frozen=True)
class Case:
    name: str
    func: Callable
    kinds: tuple

    @property
    def public(self):
        """The public function's name, as the messages must give it."""
        return self.name.removesuffix("_deg")

    @property
    def params(self):
        """Names of the positional operands, as the error messages must call them."""
        f = self.func.func if isinstance(self.func, functools.partial) else self.func
        return tuple(inspect.signature(f).parameters)[: len(self.kinds)]

    def sample(self, rng, batch=(), dtype=np.float64):
        return [_sample(k, rng, batch, dtype) for k in self.kinds]

    def __str__(self):
        return self.name


# Test data: the sequence each Euler gufunc is called with (``seq`` is an
# argument of the function, not an operand).
SEQS = {
    "matrix_from_euler": "ZYX", "matrix_from_euler_deg": "xzx", "quat_from_euler": "yzx", "quat_from_euler_deg": "ZYZ",
    "euler_from_matrix": "XYZ", "euler_from_matrix_deg": "zyz", "euler_from_quat": "zxy", "euler_from_quat_deg": "YXY",
    "euler_solutions": "ZYX", "euler_solutions_deg": "zxz",
}  # fmt: skip
# The sample kind of this file for an operand kind of the registry (an axis
# is sampled as a vector, slerp's t as an angle).
_KIND = {"axis": "vec", "scalar": "angle"}


def _one_array(row, uf, degrees):
    """The public function of ``row`` as a function of its operands alone,
    with the operands' names as its positional parameters: the sequence of
    SEQS filled in, ``degrees`` passed on, and of several outputs the one of
    the highest core rank (the first such: transform_parts's R, an axis)."""
    func = getattr(rk, row.name)
    kw = {"degrees": True} if degrees else {}
    extra = (SEQS[uf.__name__],) if "seq" in row.filled else ()
    outs = row.outputs[:1] if "return_status" in row.options or row.predicate else row.outputs
    pick = max(range(len(outs)), key=lambda k: (len(outs[k]), -k)) if len(outs) > 1 else None
    if not kw and not extra and pick is None:
        return func

    def one(*args):
        out = func(*args, *extra, **kw)
        return out if pick is None else out[pick]

    one.__signature__ = inspect.Signature([inspect.Parameter(o.name, inspect.Parameter.POSITIONAL_ONLY) for o in row.operands])
    one.__name__ = row.name
    return one


CASES = [
    Case(row.name + ("_deg" if degrees else ""), _one_array(row, uf, degrees), tuple(_KIND.get(o.kind, o.kind) for o in row.operands))
    for row in _registry.ROWS.values()
    for uf, _, degrees in row.variants()
] + [
    # a public function without a gufunc of its own that validates as those do
    Case("transform_interp", rk.transform_interp, ("tf", "tf", "angle")),
]
RAISING = [c for c in CASES if c.name not in ("is_rotation", "is_transform")]  # these answer False instead


def _operands(cases, kinds=None):
    """(case, operand index) pairs, optionally only operands of the given kinds."""
    return [
        pytest.param(c, i, id=f"{c}-{c.params[i]}")
        for c in cases
        for i, k in enumerate(c.kinds)
        if kinds is None or k in kinds
    ]


def _seed(*parts):
    return sum(ord(ch) * (i + 1) for i, ch in enumerate("/".join(map(str, parts)))) % 2**32


def raises_cleanly(exc, func, *args, match=None, recover=None):
    """``func(*args)`` raises ``exc`` (matching ``match``) without a warning and
    without changing NumPy's error state; then ``recover = (f, args)``, a valid
    call, still gives the answer it gave before.  Returns the message."""
    if recover is not None:
        expected = recover[0](*recover[1])
    before = np.geterr()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        with pytest.raises(exc, match=match) as info:
            func(*args)
    assert [str(w.message) for w in caught] == []
    assert np.geterr() == before
    assert not isinstance(info.value, _dispatch.InvalidInput)  # the private signal never leaks
    # Raised "from None": no "During handling of the above exception" with
    # an internal exception (InvalidInput, NumPy's gufunc error) in the traceback.
    assert info.value.__cause__ is None, repr(info.value.__cause__)
    assert info.value.__context__ is None or info.value.__suppress_context__, repr(info.value.__context__)
    # Never NumPy's gufunc wording, which names internal operands and signatures.
    assert not re.search(r"operand|gufunc|signature|->", str(info.value)), str(info.value)
    if recover is not None:
        again = recover[0](*recover[1])
        assert np.asarray(again).tobytes() == np.asarray(expected).tobytes()
    return str(info.value)


def _names(msg, name):
    return re.search(rf"(?<![\w]){re.escape(name)}(?![\w])", msg) is not None


# --------------------------------------------------------------------------
# Wrong core shapes.
# --------------------------------------------------------------------------

WRONG_CORES = {
    (3, 3): [(3, 4), (4, 3), (2, 2), (9,)], (3,): [(4,), (2,), ()], (4,): [(3,), (5,), ()],
    (4, 4): [(3, 3), (3, 4), (4, 3), (16,)], (6,): [(3,), (7,), ()],
}  # fmt: skip
SHAPE_PARAMS = [
    pytest.param(c, i, bad, id=f"{c}-{c.params[i]}-{bad}")
    for c in CASES
    for i, k in enumerate(c.kinds)
    for bad in WRONG_CORES.get(CORE[k], [])
]


def _want(core):
    return "(" + ", ".join(["...", *map(str, core)]) + ")"


@pytest.mark.parametrize(("case", "i", "bad_core"), SHAPE_PARAMS)
def test_wrong_core_shape(case, i, bad_core):
    """One form: the public function, the argument's documented name, the
    core shape it must end in, and the shape it has."""
    rng = np.random.default_rng(_seed(case, i, bad_core))
    good = case.sample(rng, (2,))
    args = list(good)
    args[i] = rng.normal(size=(2, *bad_core))
    msg = raises_cleanly(ValueError, case.func, *args, recover=(case.func, good))
    expected = f"{case.public}: {case.params[i]} must have shape {_want(CORE[case.kinds[i]])}; got {(2, *bad_core)}"
    assert msg.startswith(expected), msg


def test_every_gufunc_names_its_public_function():
    """Messages name the public function behind a gufunc: its registry row's
    name; its array arguments are the function's positional parameters (the
    inputs after them are scalars the function fills in)."""
    from rigidkit import _registry
    from rigidkit._kernels import _gufuncs as gu

    names = [n for n in dir(gu) if isinstance(getattr(gu, n), np.ufunc)]
    # the test-only gufuncs of gu_testing.cpp are behind no public function
    assert [n for n in names if n.startswith("_")] == ["_test_atan2", "_test_atan2_q1", "_test_sincos"]
    for name in (n for n in names if not n.startswith("_test_")):
        public, operands = _registry.describe(getattr(gu, name))
        assert callable(getattr(rk, public, None)), name
        assert all(core == () for arg, core in operands if arg is None), (name, operands)


BROADCAST_PARAMS = [
    pytest.param(c, i, j, id=f"{c}-{c.params[i]}-{c.params[j]}")
    for c in CASES
    for j in range(len(c.kinds))
    for i in range(j)
]


@pytest.mark.parametrize(("case", "i", "j"), BROADCAST_PARAMS)
def test_batches_that_do_not_broadcast(case, i, j):
    """``func: batch shapes (2,) and (3,) do not broadcast``, naming both arguments."""
    rng = np.random.default_rng(_seed(case, i, j))
    args = case.sample(rng, ())
    args[i] = case.sample(rng, (2,))[i]
    args[j] = case.sample(rng, (3,))[j]
    msg = raises_cleanly(ValueError, case.func, *args, recover=(case.func, case.sample(rng, ())))
    assert msg.startswith(f"{case.public}: batch shapes (2,) and (3,) do not broadcast"), msg
    assert _names(msg, case.params[i]) and _names(msg, case.params[j]), msg


COMPOSITE = {  # public functions without a gufunc of their own: (call, bad arguments, expected message)
    "matrix_from_axes": (rk.matrix_from_axes, ([1.0, 0, 0], [0, 1.0, 0], [0, 0, 1.0, 0]), "z_B must have shape (..., 3); got (4,)"),
    "matrix_from_axes_batch": (
        rk.matrix_from_axes, (np.ones((2, 3)), np.ones((3, 3)), [0, 0, 1.0]),
        "batch shapes (2,) and (3,) do not broadcast (x_B has shape (2, 3), y_B has shape (3, 3))",
    ),
    "direction_cosines": (rk.direction_cosines, (np.eye(3), np.eye(4)), "axes_B must have shape (..., 3, 3); got (4, 4)"),
    "direction_cosines_batch": (
        rk.direction_cosines, (np.stack([np.eye(3)] * 2), np.stack([np.eye(3)] * 3)),
        "batch shapes (2,) and (3,) do not broadcast (axes_A has shape (2, 3, 3), axes_B has shape (3, 3, 3))",
    ),
    "project_to_rotation": (rk.project_to_rotation, (np.eye(4),), "M must have shape (..., 3, 3); got (4, 4)"),
    "chain_apply": (lambda Rs, p: rk.chain_apply(Rs, p), ([np.eye(3), np.eye(2)], [1.0, 0, 0]), "rotations[1] must have shape (..., 3, 3); got (2, 2)"),
    "chain_apply_batch": (
        lambda Rs, p: rk.chain_apply(Rs, p), ([np.stack([np.eye(3)] * 2)], np.ones((3, 3))),
        "batch shapes (2,) and (3,) do not broadcast (rotations[0] has shape (2, 3, 3), p has shape (3, 3))",
    ),
    "transform_interp": (rk.transform_interp, (np.eye(3), np.eye(4), 0.5), "T0 must have shape (..., 4, 4); got (3, 3)"),
    "sym_skew": (rk.sym_skew, (np.ones((2, 3)),), "A must be square, with shape (..., n, n); got (2, 3)"),
}  # fmt: skip


@pytest.mark.parametrize("name", list(COMPOSITE))
def test_composite_functions_same_forms(name):
    func, args, expected = COMPOSITE[name]
    msg = raises_cleanly(ValueError, func, *args)
    assert msg == f"{name.removesuffix('_batch')}: {expected}", msg


@pytest.mark.parametrize("as_list", [False, True], ids=["array", "list"])
@pytest.mark.parametrize(("case", "i"), _operands(CASES, kinds=("quat", "vec", "rot", "tf", "twist", "cyl", "sph", "mat")))
def test_wrong_core_shape_of_a_single_element(case, i, as_list):
    """The fast path (one element, float64 arrays) and the slow one (lists)
    give the same message."""
    rng = np.random.default_rng(_seed(case, i, as_list))
    args = case.sample(rng, ())
    core = CORE[case.kinds[i]]
    args[i] = rng.normal(size=(*core[:-1], core[-1] + 1))
    if as_list:
        args = [a.tolist() for a in args]
    msg = raises_cleanly(ValueError, case.func, *args)
    assert msg == f"{case.public}: {case.params[i]} must have shape {_want(core)}; got {(*core[:-1], core[-1] + 1)}", msg


def test_wrong_core_shape_three_for_four():
    """The brief's example: a 3-vector given where a quaternion is expected."""
    msg = raises_cleanly(ValueError, rk.matrix_from_quat, [1.0, 0.0, 0.0])
    assert "4" in msg and "3" in msg


# --------------------------------------------------------------------------
# NaN and inf.
# --------------------------------------------------------------------------


@pytest.mark.parametrize("batched", [False, True], ids=["single", "batched"])
@pytest.mark.parametrize("value", [np.nan, np.inf, -np.inf], ids=["nan", "inf", "-inf"])
@pytest.mark.parametrize(("case", "i"), _operands(RAISING))
def test_nonfinite_names_argument_and_index(case, i, value, batched):
    rng = np.random.default_rng(_seed(case, i, batched))
    batch = (2, 3) if batched else ()
    good = case.sample(rng, batch)
    args = [a.copy() for a in good]
    where = ((1, 2) if batched else ()) + (-1,) * len(CORE[case.kinds[i]])  # last core entry
    args[i][where] = value
    msg = raises_cleanly(ValueError, case.func, *args, recover=(case.func, good))
    assert re.search(r"NaN|inf", msg), msg
    assert _names(msg, case.params[i]), msg
    if batched:
        assert "(1, 2)" in msg, msg
    else:
        assert "batch index" not in msg, msg


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
@pytest.mark.parametrize(("case", "i"), _operands(RAISING))
def test_nonfinite_float32_and_lists(case, i, dtype):
    """The same for float32 input and for nested lists."""
    rng = np.random.default_rng(_seed(case, i, dtype))
    args = case.sample(rng, (3,), dtype)
    args[i] = args[i].copy()
    args[i][(2,) + (0,) * len(CORE[case.kinds[i]])] = np.nan
    msg = raises_cleanly(ValueError, case.func, *args)
    assert "(2,)" in msg and _names(msg, case.params[i]), msg
    msg = raises_cleanly(ValueError, case.func, *(a.tolist() for a in args))
    assert "(2,)" in msg and _names(msg, case.params[i]), msg


def test_nonfinite_reported_in_broadcast_operand():
    """A bad element in the operand that broadcasts is reported at its own index."""
    v = np.ones((4, 1, 3))
    v[3, 0, 1] = np.nan
    msg = raises_cleanly(ValueError, rk.matrix_apply, rk.rotz(np.linspace(0, 1, 5)), v)
    assert _names(msg, "v_B") and "(3, 0)" in msg, msg


# --------------------------------------------------------------------------
# Zero quaternions, reflections, non-rotations, zero axes, overflow.
# --------------------------------------------------------------------------


@pytest.mark.parametrize("batched", [False, True], ids=["single", "batched"])
@pytest.mark.parametrize(("case", "i"), _operands(RAISING, kinds=("quat",)))
def test_zero_quaternion(case, i, batched):
    rng = np.random.default_rng(_seed(case, i, batched))
    batch = (2, 3) if batched else ()
    good = case.sample(rng, batch)
    args = [a.copy() for a in good]
    args[i][(1, 2) if batched else ()] = 0.0
    msg = raises_cleanly(ValueError, case.func, *args, recover=(case.func, good))
    assert "zero" in msg and _names(msg, case.params[i]), msg
    assert ("(1, 2)" in msg) == batched, msg


@pytest.mark.parametrize("negative_zero", [False, True])
def test_negative_zero_quaternion(negative_zero):
    q = np.array([-0.0, -0.0, 0.0, -0.0]) if negative_zero else np.zeros(4)
    assert "zero" in raises_cleanly(ValueError, rk.quat_normalize, q)


REFLECTIONS = {
    "diag(1,1,-1)": np.diag([1.0, 1.0, -1.0]),
    "-I": -np.eye(3),
    "-R": -rk.matrix_from_quat([0.3, -0.2, 0.9, 0.1]),
    "R_swap_columns": rk.rotx(0.4)[:, [1, 0, 2]],
}


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
@pytest.mark.parametrize("name", list(REFLECTIONS))
def test_reflection_rejected(name, dtype):
    M = REFLECTIONS[name].astype(dtype)
    msg = raises_cleanly(ValueError, rk.quat_from_matrix, M)
    assert "det" in msg and "reflection" in msg, msg
    assert "batch index" not in msg
    R = np.broadcast_to(rk.rotx(np.float64(0.2)).astype(dtype), (2, 3, 3, 3)).copy()
    R[1, 2] = M
    msg = raises_cleanly(ValueError, rk.quat_from_matrix, R, recover=(rk.quat_from_matrix, (R[0],)))
    assert "reflection" in msg and "(1, 2)" in msg, msg


def _stretched(R, delta):
    """R with its first column scaled by 1 + delta: max |RᵀR − I| ≈ 2 delta."""
    R = np.array(R, copy=True)
    R[..., :, 0] *= 1 + delta
    return R


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_not_orthogonal_rejected_beyond_tolerance(dtype):
    tol = rk.rotation_tolerance(dtype)
    R = rk.matrix_from_quat(np.random.default_rng(5).normal(size=(2, 3, 4))).astype(dtype)
    # Stretching by tol gives an error of 2 tol: rejected.  By tol/4, an error
    # of tol/2, well above the rounding (a few eps) of R itself: accepted.
    bad = R.copy()
    bad[1, 2] = _stretched(R[1, 2], tol)
    msg = raises_cleanly(ValueError, rk.quat_from_matrix, bad, recover=(rk.quat_from_matrix, (R,)))
    assert "not a rotation" in msg and "(1, 2)" in msg, msg
    q = rk.quat_from_matrix(_stretched(R, tol / 4))
    assert q.dtype == dtype and np.isfinite(q).all()
    for M in (1.1 * np.eye(3), np.ones((3, 3)), np.zeros((3, 3)), np.triu(np.ones((3, 3)))):
        msg = raises_cleanly(ValueError, rk.quat_from_matrix, M.astype(dtype))
        assert "not a rotation" in msg, msg


def test_not_orthogonal_with_explicit_tolerance():
    M = _stretched(np.eye(3), 1e-3)
    assert "not a rotation" in raises_cleanly(ValueError, rk.quat_from_matrix, M)
    # max |MᵀM − I| = 2e-3 + 1e-6: accepted by a looser explicit tolerance.
    np.testing.assert_array_equal(rk.quat_from_matrix(M, tol=1e-2), [1.0, 0.0, 0.0, 0.0])


def test_huge_non_rotation_rejected_without_warning():
    msg = raises_cleanly(ValueError, rk.quat_from_matrix, np.full((3, 3), 1e200))
    assert "not a rotation" in msg


def test_zero_axis_with_non_zero_angle():
    msg = raises_cleanly(ValueError, rk.quat_from_axis_angle, 1.0, [0.0, 0.0, 0.0])
    assert "zero" in msg and "axis" in msg, msg
    # A zero axis with a zero angle is the identity, not an error.
    for zero in (0.0, -0.0, 0):
        np.testing.assert_array_equal(rk.quat_from_axis_angle(zero, [0.0, 0.0, 0.0]), [1.0, 0.0, 0.0, 0.0])


def test_zero_axis_error_names_batch_index():
    angle = np.ones((2, 3))
    axis = np.ones((2, 3, 3))
    axis[1, 2] = 0.0
    msg = raises_cleanly(ValueError, rk.quat_from_axis_angle, angle, axis)
    assert "(1, 2)" in msg, msg


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_quat_inv_overflow(dtype):
    tiny = np.finfo(dtype).smallest_subnormal * 4  # 1/|q| overflows
    msg = raises_cleanly(ValueError, rk.quat_inv, np.array([tiny, 0.0, 0.0, 0.0], dtype))
    assert "overflow" in msg, msg


def test_quat_inv_overflow_names_batch_index():
    q = np.tile([1.0, 0.0, 0.0, 0.0], (2, 3, 1))
    q[1, 2] = [1e-310, 0.0, 0.0, 0.0]
    assert "(1, 2)" in raises_cleanly(ValueError, rk.quat_inv, q)


DIRECT_COORDS = [c for c in CASES if c.kinds == ("cyl",) or c.kinds == ("sph",)]
INVERSE_COORDS = [c for c in CASES if c.name.startswith(("cylindrical_from", "spherical_from"))]


@pytest.mark.parametrize("batched", [False, True], ids=["single", "batched"])
@pytest.mark.parametrize("r", [-1.0, -1e-300, -np.inf], ids=["-1", "-1e-300", "-inf"])
@pytest.mark.parametrize("case", DIRECT_COORDS, ids=str)
def test_negative_radius(case, r, batched):
    rng = np.random.default_rng(_seed(case, r, batched))
    batch = (2, 3) if batched else ()
    good = case.sample(rng, batch)
    bad = good[0].copy()
    bad[(1, 2, 0) if batched else (0,)] = r
    msg = raises_cleanly(ValueError, case.func, bad, recover=(case.func, good))
    if np.isfinite(r):  # -inf is reported as non-finite first
        assert "r must be >= 0" in msg and _names(msg, case.params[0]), msg
    assert ("(1, 2)" in msg) == batched, msg


@pytest.mark.parametrize("case", DIRECT_COORDS, ids=str)
def test_negative_zero_radius_is_zero(case):
    c = np.array([-0.0, 0.7, 2.0])
    assert case.func(c).tobytes() == case.func(np.abs(c)).tobytes()  # r = −0 is read as +0, signs of zeros included


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
@pytest.mark.parametrize("case", INVERSE_COORDS, ids=str)
def test_radius_overflow(case, dtype):
    """A radius too large for the dtype is an error, not a silent inf; one
    that fits is computed at any scale."""
    big = np.finfo(dtype).max
    p = np.array([[1.0, 2.0, 3.0], [0.8 * big, 0.8 * big, 0.0]], dtype)  # |(x, y)| = 1.13 max
    msg = raises_cleanly(ValueError, case.func, p, recover=(case.func, (p[:1],)))
    assert "overflows" in msg and "(1,)" in msg and _names(msg, "p"), msg
    fits = np.array([0.7 * big, 0.7 * big, 0.0], dtype)  # |(x, y)| = 0.99 max
    assert np.isfinite(case.func(fits)).all()


def test_spherical_radius_overflow_from_z():
    """|p| overflows though |(x, y)| does not: only the spherical radius fails."""
    p = np.array([0.8, 0.0, 0.8]) * np.finfo(np.float64).max
    assert np.isfinite(rk.cylindrical_from_cartesian(p)).all()
    assert "r = |p| overflows" in raises_cleanly(ValueError, rk.spherical_from_cartesian, p)


def test_first_bad_element_is_reported():
    q = np.tile([1.0, 0.0, 0.0, 0.0], (6, 1))
    q[4] = 0.0
    q[2] = 0.0
    assert "(2,)" in raises_cleanly(ValueError, rk.matrix_from_quat, q)


# --------------------------------------------------------------------------
# Non-real dtypes.
# --------------------------------------------------------------------------

BAD_DTYPES = {
    "complex128": lambda a: a.astype(np.complex128),
    "complex64": lambda a: a.astype(np.complex64),
    "complex_list": lambda a: (a + 0j).tolist(),
    "str": lambda a: a.astype(str),
    "str_list": lambda a: a.astype(str).tolist(),
    "bytes": lambda a: a.astype(bytes),
    "object": lambda a: a.astype(object),
    "datetime": lambda a: a.astype(np.int64).astype("M8[s]"),
}


@pytest.mark.parametrize("conv", list(BAD_DTYPES))
@pytest.mark.parametrize(("case", "i"), _operands(CASES))
def test_non_real_dtype_is_type_error(case, i, conv):
    rng = np.random.default_rng(_seed(case, i, conv))
    good = case.sample(rng, (2,))
    args = list(good)
    args[i] = BAD_DTYPES[conv](good[i])
    msg = raises_cleanly(TypeError, case.func, *args, recover=(case.func, good))
    assert msg.startswith(f"{case.public}: {case.params[i]} must be real numbers"), msg


@pytest.mark.parametrize("value", [1j, "0.5", None, b"1"])
def test_non_real_python_scalar_angle(value):
    raises_cleanly(TypeError, rk.rotx, value, recover=(rk.rotx, (0.5,)))


# --------------------------------------------------------------------------
# NumPy's error state is the caller's, and is left alone.
# --------------------------------------------------------------------------


@pytest.mark.parametrize("state", ["raise", "warn", "ignore", "print"])
def test_errors_independent_of_caller_errstate(state):
    q_bad = np.array([[1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0]])
    with np.errstate(all=state):
        before = np.geterr()
        msg = raises_cleanly(ValueError, rk.matrix_from_quat, q_bad)
        assert "zero" in msg and "(1,)" in msg
        # Tiny and huge magnitudes underflow and overflow inside the kernels,
        # which handle them: no FloatingPointError, no warning, a clean result.
        q = np.array([0.5, 0.5, 0.5, 0.5])
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            for s in (1e-300, 1e300):
                # 2 eps: the one rounding of q·s, then of the normalisation.
                np.testing.assert_allclose(rk.quat_normalize(q * s), q, rtol=0, atol=2 * np.finfo(float).eps)
                rk.matrix_from_quat(q * s)
                rk.quat_apply(q * s, [1.0, 2.0, 3.0])
        assert caught == []
        assert np.geterr() == before


def test_errstate_restored_after_shape_error():
    before = np.geterr()
    for _ in range(3):
        raises_cleanly(ValueError, rk.quat_mul, np.ones((2, 4)), np.ones((3, 4)))
    assert np.geterr() == before


# --------------------------------------------------------------------------
# is_rotation answers instead of raising.
# --------------------------------------------------------------------------

NOT_ROTATIONS = {
    "nan": np.full((3, 3), np.nan),
    "inf_entry": np.where(np.eye(3) > 0, np.inf, 0.0),
    "reflection": np.diag([1.0, 1.0, -1.0]),
    "scaled": 2 * np.eye(3),
    "zero": np.zeros((3, 3)),
    "huge": np.full((3, 3), 1e200),  # RᵀR overflows: still a clean False
    "huge_mixed": np.array([[1e200, -1e200, 0.0], [1e200, 1e200, 0.0], [0.0, 0.0, 1.0]]),
}


@pytest.mark.parametrize("M", list(NOT_ROTATIONS.values()), ids=list(NOT_ROTATIONS))
def test_is_rotation_false_without_raising(M):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        batch = np.stack([np.eye(3), M])
        np.testing.assert_array_equal(rk.is_rotation(batch), [True, False])
        assert not rk.is_rotation(M)
    assert caught == []


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
@pytest.mark.parametrize("value", [2.0, 1e5, 1e10, 1e11, 1e20, 1e30, "max"])
def test_is_rotation_false_for_huge_finite_input(dtype, value):
    # Finite entries of any size up to the dtype's largest: a quiet False,
    # never the private InvalidInput (a float32 matrix of 1e30 raised it when
    # the kernel's cut-off for huge entries was beyond float32's range).
    v = np.finfo(dtype).max if value == "max" else value
    for M in (np.full((3, 3), v, dtype), np.diag([v, 1.0, 1.0]).astype(dtype), np.array([[v, -v, 0], [v, v, 0], [0, 0, 1]], dtype)):
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            assert not rk.is_rotation(M)
            np.testing.assert_array_equal(rk.is_rotation(np.stack([np.eye(3, dtype=dtype), M])), [True, False])
            if hasattr(rk, "is_transform"):
                T = np.eye(4, dtype=dtype)
                T[:3, :3] = M
                assert not rk.is_transform(T)
        assert caught == []
        assert "not a rotation" in raises_cleanly(ValueError, rk.quat_from_matrix, M)


# --------------------------------------------------------------------------
# Non-unit quaternions are normalised.
# --------------------------------------------------------------------------

SCALES = {
    np.float64: [1e-300, 1e-200, 1e-30, 3.7, 1e30, 1e200, 1e300, 2.0**-1000, 2.0**1000],
    np.float32: [1e-35, 1e-30, 1e-20, 3.7, 1e20, 1e30, 1e35, 2.0**-120, 2.0**120],
}
SCALE_PARAMS = [pytest.param(dt, s, id=f"{dt.__name__}-{s:g}") for dt, ss in SCALES.items() for s in ss]

# Budgets in eps of the dtype for |f(s q) − f(q)|, relative to the output's
# scale.  Scaling rounds each component once (½ ulp), which moves the
# rotation by about one eps; each of the two evaluations adds its own few
# roundings, one of them on the rescaled path of the kernel.
SCALE_BUDGET = {
    "matrix_from_quat": 6,  # entries 1 − 2(y² + z²), 2(xy − wz): products, then 2/|q|²
    "quat_normalize": 4,
    "quat_canonical": 4,
    "quat_mul": 4,
    "quat_apply": 8,  # v + ηt + ε×t: three terms of size up to 2|v|
    "quat_inv": 4,
    "quat_from_axis_angle": 4,
}


def _unit_quats(rng, n, dtype):
    q = rng.normal(size=(n, 4))
    q /= np.linalg.norm(q, axis=-1, keepdims=True)
    return np.concatenate([q, np.eye(4), [[1e-9, 1.0, 0.0, 0.0]]]).astype(dtype)


def _scaled(q, s):
    return (q.astype(np.float64) * s).astype(q.dtype)


@pytest.mark.parametrize(("dtype", "s"), SCALE_PARAMS)
def test_non_unit_quaternions_are_normalised(dtype, s):
    eps = np.finfo(dtype).eps
    rng = np.random.default_rng(_seed(dtype.__name__, s))
    q = _unit_quats(rng, 64, dtype)
    qs = _scaled(q, s)
    v = rng.normal(size=(len(q), 3)).astype(dtype)
    p = _unit_quats(rng, 64, dtype)[::-1]

    def close(name, a, b, scale=1.0):
        err = np.max(np.abs(np.asarray(a, np.float64) - np.asarray(b, np.float64)) / scale)
        assert err <= SCALE_BUDGET[name] * eps, f"{name}: {err / eps:.2f} eps at scale {s:g}"

    close("matrix_from_quat", rk.matrix_from_quat(qs), rk.matrix_from_quat(q))
    close("quat_normalize", rk.quat_normalize(qs), rk.quat_normalize(q))
    close("quat_canonical", rk.quat_canonical(qs), rk.quat_canonical(q))
    close("quat_mul", rk.quat_mul(qs, p), rk.quat_mul(q, p))
    close("quat_mul", rk.quat_mul(p, qs), rk.quat_mul(p, q))
    close("quat_mul", rk.quat_mul(qs, _scaled(p, s)), rk.quat_mul(q, p))
    vnorm = np.linalg.norm(v.astype(np.float64), axis=-1, keepdims=True)
    close("quat_apply", rk.quat_apply(qs, v), rk.quat_apply(q, v), vnorm)
    # The inverse scales as 1/s: s·inv(s q) = inv(q) (in float64, where s·inv cannot overflow).
    close("quat_inv", rk.quat_inv(qs).astype(np.float64) * s, rk.quat_inv(q))
    # The axis of quat_from_axis_angle is normalised the same way.
    angle = rng.uniform(-3, 3, size=len(q)).astype(dtype)
    axis = v / vnorm.astype(dtype)
    expected = rk.quat_from_axis_angle(angle, axis)
    close("quat_from_axis_angle", rk.quat_from_axis_angle(angle, _scaled(axis, s)), expected)
    # The conjugate is exact and keeps the scale.
    np.testing.assert_array_equal(rk.quat_conj(qs), qs * np.array([1, -1, -1, -1], dtype))
    # The results are unit and finite.
    for out in (rk.quat_normalize(qs), rk.quat_mul(qs, qs)):
        assert np.isfinite(out).all()
        assert np.max(np.abs(np.linalg.norm(out.astype(np.float64), axis=-1) - 1)) <= 4 * eps


def test_negative_scale_is_the_same_rotation():
    q = np.array([0.3, -0.5, 0.1, 0.8])
    q /= np.linalg.norm(q)
    eps = np.finfo(np.float64).eps
    # 4 eps: as for positive scales (the sign flip itself is exact).
    np.testing.assert_allclose(rk.matrix_from_quat(-7.0 * q), rk.matrix_from_quat(q), rtol=0, atol=4 * eps)
    np.testing.assert_allclose(rk.quat_canonical(-7.0 * q), rk.quat_canonical(q), rtol=0, atol=4 * eps)
    np.testing.assert_allclose(rk.quat_normalize(-7.0 * q), -q, rtol=0, atol=4 * eps)


# --------------------------------------------------------------------------
# The same messages on every backend.
# --------------------------------------------------------------------------


def _on_backend(backend, a):
    if backend == "array_api_strict":
        return pytest.importorskip("array_api_strict").asarray(a)
    return pytest.importorskip("dask.array").from_array(np.asarray(a))


def _message(func, *args):
    with pytest.raises(ValueError) as info:
        func(*args)
    assert info.value.__context__ is None or info.value.__suppress_context__
    return str(info.value)


@pytest.mark.parametrize("backend", ["array_api_strict", "dask"])
@pytest.mark.parametrize(("case", "i", "bad_core"), [p for p in SHAPE_PARAMS if p.values[2] == WRONG_CORES[CORE[p.values[0].kinds[p.values[1]]]][0]])
def test_wrong_core_shape_same_message_on_every_backend(case, i, bad_core, backend):
    """Dask and the Array API backends are checked before the call: the
    message is NumPy's, not the backend's own (or a silent wrong answer from
    an array too long in its last axis)."""
    rng = np.random.default_rng(_seed(case, i, bad_core, backend))
    args = case.sample(rng, (2,))
    args[i] = rng.normal(size=(2, *bad_core))
    expected = _message(case.func, *args)
    assert _message(case.func, *(_on_backend(backend, a) for a in args)) == expected


@pytest.mark.parametrize("backend", ["array_api_strict", "dask"])
@pytest.mark.parametrize("case", [c for c in CASES if len(c.kinds) > 1], ids=str)
def test_batches_that_do_not_broadcast_same_message_on_every_backend(case, backend):
    rng = np.random.default_rng(_seed(case, backend))
    args = case.sample(rng, ())
    args[0], args[1] = case.sample(rng, (2,))[0], case.sample(rng, (3,))[1]
    expected = _message(case.func, *args)
    assert expected.startswith(f"{case.public}: batch shapes (2,) and (3,) do not broadcast"), expected
    assert _message(case.func, *(_on_backend(backend, a) for a in args)) == expected


@pytest.mark.parametrize("backend", ["array_api_strict", "dask"])
@pytest.mark.parametrize(("case", "i"), _operands(CASES))
def test_non_real_dtype_same_message_on_every_backend(case, i, backend):
    rng = np.random.default_rng(_seed(case, i, backend))
    args = [_on_backend(backend, a) for a in case.sample(rng, (2,))]
    args[i] = _on_backend(backend, case.sample(rng, (2,))[i].astype(np.complex128))
    msg = raises_cleanly(TypeError, case.func, *args)
    assert msg.startswith(f"{case.public}: {case.params[i]} must be real numbers"), msg


# --------------------------------------------------------------------------
# Messages name the public function, never an internal gufunc (issue 10, 19).
# --------------------------------------------------------------------------

INTERNAL_NAMES = {
    "matrix_inv": (rk.matrix_inv, (np.ones(3),)),  # was "matrix_transpose:"
    "is_rotation": (rk.is_rotation, (np.ones(3),)),  # was "orthonormality:" (the gufunc now named rotation_deviation)
    "is_transform": (rk.is_transform, (np.ones(3),)),  # was "transform_deviation:"
    "transform_interp": (rk.transform_interp, (np.eye(4), np.ones(3), 0.5)),  # was "transform_deviation:"
    "euler_from_matrix": (functools.partial(rk.euler_from_matrix, degrees=True), (np.ones(3), "ZYX")),  # was "euler_from_matrix_deg:"
    "quat_from_matrix": (rk.quat_from_matrix, (np.ones(3),)),  # showed the hidden tol operand, "(3,3),()->(4)"
}


@pytest.mark.parametrize("public", list(INTERNAL_NAMES))
def test_messages_name_the_public_function(public):
    func, args = INTERNAL_NAMES[public]
    msg = raises_cleanly(ValueError, func, *args)
    assert msg.startswith(f"{public}: "), msg
    assert "()" not in msg, msg


# --------------------------------------------------------------------------
# Hints for the common swaps of arguments (issue 10, 6).
# --------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("func", "args", "call"),
    [
        (rk.matrix_from_axis_angle, ([0.0, 0.0, 1.0], 0.5), "matrix_from_axis_angle(angle, axis)"),
        (rk.quat_from_axis_angle, ([0.0, 0.0, 1.0], 0.5), "quat_from_axis_angle(angle, axis)"),
        (rk.axis_angle_apply, ([0.0, 0.0, 1.0], 0.5, [1.0, 0.0, 0.0]), "axis_angle_apply(angle, axis, v)"),
        (rk.matrix_from_axis_angle, (np.ones((5, 3)), np.full(5, 0.5)), "matrix_from_axis_angle(angle, axis)"),
    ],
    ids=["matrix", "quat", "apply", "batch"],
)
def test_hint_axis_before_angle(func, args, call):
    msg = raises_cleanly(ValueError, func, *args)
    assert msg.startswith(f"{func.__name__}: axis must have shape (..., 3)"), msg
    assert "the angle comes first" in msg and call in msg, msg


def test_no_hint_without_a_swap():
    msg = raises_cleanly(ValueError, rk.matrix_from_axis_angle, 0.5, [0.0, 1.0])
    assert "comes first" not in msg, msg


@pytest.mark.parametrize(
    ("func", "data"),
    [
        (rk.matrix_from_euler, "angles"), (rk.quat_from_euler, "angles"), (rk.euler_from_matrix, "R_AB"),
        (rk.euler_from_quat, "q_AB"), (rk.euler_solutions, "R_AB"),
    ],
    ids=lambda v: getattr(v, "__name__", v),
)  # fmt: skip
def test_hint_sequence_first_as_in_scipy(func, data):
    msg = raises_cleanly(ValueError, func, "ZYX", [0.1, 0.2, 0.3])
    assert msg.startswith(f"{func.__name__}: seq must be"), msg
    assert f"the data come first: {func.__name__}({data}, seq)" in msg and "scipy" in msg, msg
    assert "come first" not in raises_cleanly(ValueError, func, [0.1, 0.2, 0.3], "ZYW")


def _objects():
    R = rk.Rotation.from_quat_wxyz([0.9, 0.1, 0.2, 0.3])
    return {"Rotation": R, "Pose": rk.Pose(R, [1.0, 2.0, 3.0])}


@pytest.mark.parametrize("kind", ["Rotation", "Pose"])
@pytest.mark.parametrize("other", ["same", 2.0, "array", "vector"])
@pytest.mark.parametrize("side", ["left", "right"])
def test_star_on_objects_says_use_matmul(kind, other, side):
    """scipy composes with ``r1 * r2``; here that is ``@``, and ``*`` is a
    TypeError that says so (on either side, whatever the other operand)."""
    obj = _objects()[kind]
    other = {"same": obj, "array": np.ones(3), "vector": rk.Vector([1.0, 0.0, 0.0])}.get(other, other)
    if side == "left":
        msg = raises_cleanly(TypeError, lambda: obj * other)
    else:
        msg = raises_cleanly(TypeError, lambda: other * obj)
    assert kind in msg and "@" in msg, msg


# --------------------------------------------------------------------------
# The inverses check their input (issue 10, 8).
# --------------------------------------------------------------------------


def _renamed(msg, func):
    return msg.replace(func, "FUNC", 1)


@pytest.mark.parametrize(
    "M",
    [2 * np.eye(3), np.diag([1.0, 1.0, -1.0]), np.full((3, 3), 1e200), _stretched(np.eye(3), 1e-3)],
    ids=["2I", "reflection", "huge", "stretched"],
)
def test_matrix_inv_requires_a_rotation(M):
    """matrix_inv(2 I) was 2 I: the transpose is the inverse of a rotation
    only.  The same test, tolerance and message as quat_from_matrix."""
    msg = raises_cleanly(ValueError, rk.matrix_inv, M, recover=(rk.matrix_inv, (rk.rotx(0.3),)))
    assert _renamed(msg, "matrix_inv") == _renamed(raises_cleanly(ValueError, rk.quat_from_matrix, M), "quat_from_matrix")
    batch = np.stack([np.eye(3), M])
    assert "batch index (1,)" in raises_cleanly(ValueError, rk.matrix_inv, batch)


def test_matrix_inv_honours_tol():
    M = _stretched(rk.rotz(0.4), 1e-3)  # max |MᵀM − I| ≈ 2e-3
    np.testing.assert_array_equal(rk.matrix_inv(M, tol=1e-2), M.T)
    raises_cleanly(ValueError, rk.matrix_inv, M, match="not a rotation")
    M32 = _stretched(rk.rotz(0.4), 1e-5).astype(np.float32)  # within float32's default, sqrt(eps) = 3.5e-4
    out = rk.matrix_inv(M32)
    assert out.dtype == np.float32 and out.tobytes() == M32.T.copy().tobytes()


@pytest.mark.parametrize(
    "T",
    [np.diag([2.0, 1.0, 1.0, 1.0]), np.diag([1.0, 1.0, -1.0, 1.0]), np.diag([1.0, 1.0, 1.0, 2.0]), np.arange(16.0).reshape(4, 4)],
    ids=["scaled", "reflection", "last_row", "arange"],
)
def test_transform_inv_requires_a_transform(T):
    """transform_inv(diag(2, 1, 1, 1)) applied the rigid formula to a
    non-rigid matrix: the same test and message as transform_log."""
    msg = raises_cleanly(ValueError, rk.transform_inv, T, recover=(rk.transform_inv, (np.eye(4),)))
    assert _renamed(msg, "transform_inv") == _renamed(raises_cleanly(ValueError, rk.transform_log, T), "transform_log")


def test_transform_inv_honours_tol():
    T = np.eye(4)
    T[:3, :3] = _stretched(rk.rotx(0.2), 1e-3)
    T[:3, 3] = [1.0, 2.0, 3.0]
    raises_cleanly(ValueError, rk.transform_inv, T, match="not a rotation")
    np.testing.assert_array_equal(rk.transform_inv(T, tol=1e-2)[:3, :3], T[:3, :3].T)


@pytest.mark.parametrize("backend", ["array_api_strict", "dask"])
def test_inverses_of_non_rotations_are_nan_on_other_backends(backend):
    """The documented policy of the backends that cannot raise per element."""
    R = np.stack([rk.rotx(0.3), 2 * np.eye(3)])
    T = np.stack([np.eye(4), np.diag([2.0, 1.0, 1.0, 1.0])])
    for func, a in ((rk.matrix_inv, R), (rk.transform_inv, T)):
        with np.errstate(invalid="ignore"):  # Dask computes under NumPy's own error state
            out = np.asarray(func(_on_backend(backend, a)))
        np.testing.assert_array_equal(out[0], func(a[0]))
        assert np.isnan(out[1]).all()


# --------------------------------------------------------------------------
# Options are validated before use, with named errors (issue 10, 16).
# --------------------------------------------------------------------------

_I3, _I4 = np.eye(3), np.eye(4)


def _tf(M):
    """The 4×4 matrix [[M, 0], [0, 1]], whatever M is."""
    T = np.eye(4, dtype=M.dtype)
    T[:3, :3] = M
    return T

TOL_FUNCS = {
    "matrix_inv": lambda M, tol: rk.matrix_inv(M, tol=tol),
    "is_rotation": lambda M, tol: rk.is_rotation(M, tol=tol),
    "quat_from_matrix": lambda M, tol: rk.quat_from_matrix(M, tol=tol),
    "axis_angle_from_matrix": lambda M, tol: rk.axis_angle_from_matrix(M, tol=tol),
    "axis_angle_solutions": lambda M, tol: rk.axis_angle_solutions(M, tol=tol),
    "rotvec_from_matrix": lambda M, tol: rk.rotvec_from_matrix(M, tol=tol),
    "euler_from_matrix": lambda M, tol: rk.euler_from_matrix(M, "ZYX", tol=tol),
    "euler_solutions": lambda M, tol: rk.euler_solutions(M, "zxz", tol=tol),
    "matrix_from_axes": lambda M, tol: rk.matrix_from_axes(M[:, 0], M[:, 1], M[:, 2], tol=tol),
    "direction_cosines": lambda M, tol: rk.direction_cosines(M, _I3, tol=tol),
    "transform_from": lambda M, tol: rk.transform_from(M, [1.0, 2.0, 3.0], tol=tol),
    "transform_parts": lambda M, tol: rk.transform_parts(_tf(M), tol=tol),
    "is_transform": lambda M, tol: rk.is_transform(_tf(M), tol=tol),
    "transform_inv": lambda M, tol: rk.transform_inv(_tf(M), tol=tol),
    "transform_log": lambda M, tol: rk.transform_log(_tf(M), tol=tol),
    "transform_interp": lambda M, tol: rk.transform_interp(_I4, _tf(M), 0.5, tol=tol),
}
BAD_TOLS = {
    "array(1)": (np.array([1e-6]), TypeError),
    "[[x]]": ([[1e-6]], TypeError),
    "[x, x]": ([1e-6, 1e-6], TypeError),
    "str": ("1e-6", TypeError),
    "bool": (True, TypeError),
    "complex": (1e-6j, TypeError),
    "nan": (np.nan, ValueError),
    "inf": (np.inf, ValueError),
    "negative": (-1e-6, ValueError),
}


@pytest.mark.parametrize("data", ["rotation", "not_a_rotation"])
@pytest.mark.parametrize("bad", list(BAD_TOLS))
@pytest.mark.parametrize("func", list(TOL_FUNCS))
def test_bad_tol_is_a_named_error(func, bad, data):
    """IndexError, "truth value ... ambiguous", "only 0-dimensional arrays"
    and wrong answers before: tol is one finite real number >= 0, checked
    before the data are looked at."""
    tol, exc = BAD_TOLS[bad]
    M = rk.rotx(0.3) if data == "rotation" else 2 * _I3
    msg = raises_cleanly(exc, TOL_FUNCS[func], M, tol)
    assert msg.startswith(f"{func}: tol must"), msg


@pytest.mark.parametrize("tol", [1e-3, np.float32(1e-3), np.float64(1e-3), np.array(1e-3), 0, np.int64(1)], ids=repr)
@pytest.mark.parametrize("func", list(TOL_FUNCS))
def test_scalar_tol_forms_are_accepted(func, tol):
    out = TOL_FUNCS[func](rk.rotz(90, degrees=True), tol)  # exact: passes with tol = 0
    expected = TOL_FUNCS[func](rk.rotz(90, degrees=True), None)
    out, expected = (x if isinstance(x, tuple) else (x,) for x in (out, expected))
    assert [np.asarray(a).tobytes() for a in out] == [np.asarray(b).tobytes() for b in expected]


def test_issue_reproductions_for_tol():
    two = 2 * _I3
    raises_cleanly(TypeError, lambda: rk.quat_from_matrix(two, tol=np.array([1e-6])), match="quat_from_matrix: tol")
    raises_cleanly(TypeError, lambda: rk.direction_cosines(two, _I3, tol=[[1e-6]]), match="direction_cosines: tol")
    raises_cleanly(TypeError, lambda: rk.Pose.from_matrix(2 * _I4, tol=[1e-6, 1e-6]), match="tol must")
    raises_cleanly(TypeError, lambda: rk.transform_interp(2 * _I4, _I4, 0.5, tol=np.ones(2)), match="transform_interp: tol")


@pytest.mark.parametrize(
    ("T1", "got"), [(np.zeros((1, 16)), "(1, 16)"), (np.zeros(16), "(16,)")], ids=["(1,16)", "(16,)"]
)
def test_transform_interp_shapes_checked_first(T1, got):
    """IndexError and "duplicate value in 'axis'" before."""
    msg = raises_cleanly(ValueError, rk.transform_interp, 2 * _I4, T1, 0.5)
    assert msg == f"transform_interp: T1 must have shape (..., 4, 4); got {got}", msg


def test_transform_interp_t_validated():
    T = np.stack([_I4, _I4])
    msg = raises_cleanly(ValueError, rk.transform_interp, T, _I4, np.ones(3))
    assert msg.startswith("transform_interp: batch shapes (2,) and (3,) do not broadcast") and _names(msg, "t"), msg
    assert raises_cleanly(TypeError, rk.transform_interp, _I4, _I4, 0.5j).startswith("transform_interp: t must be real numbers")
    assert raises_cleanly(ValueError, rk.transform_interp, _I4, _I4, np.nan).startswith("transform_interp: t contains NaN")


def _d(f, *args):
    return lambda degrees: f(*args, degrees=degrees)


DEGREES_FUNCS = {
    "rotx": _d(rk.rotx, 90.0), "roty": _d(rk.roty, 90.0), "rotz": _d(rk.rotz, 90.0),
    "matrix_from_euler": _d(rk.matrix_from_euler, [90.0, 0.0, 0.0], "ZYX"),
    "quat_from_euler": _d(rk.quat_from_euler, [90.0, 0.0, 0.0], "ZYX"),
    "euler_from_matrix": _d(rk.euler_from_matrix, rk.rotz(0.5), "ZYX"),
    "euler_from_quat": _d(rk.euler_from_quat, [0.9, 0.0, 0.0, 0.3], "ZYX"),
    "cylindrical_from_cartesian": _d(rk.cylindrical_from_cartesian, [1.0, 1.0, 1.0]),
    "spherical_from_cartesian": _d(rk.spherical_from_cartesian, [1.0, 1.0, 1.0]),
    "cartesian_from_cylindrical": _d(rk.cartesian_from_cylindrical, [1.0, 90.0, 1.0]),
    "cartesian_from_spherical": _d(rk.cartesian_from_spherical, [1.0, 90.0, 90.0]),
}  # fmt: skip


@pytest.mark.parametrize("value", ["False", "True", "", 0, 1, 1.0, None, np.array([True])], ids=repr)
@pytest.mark.parametrize("func", list(DEGREES_FUNCS))
def test_degrees_must_be_a_bool(func, value):
    """``rotx(90, degrees="False")`` turned by 90°: a truthy string read as True."""
    msg = raises_cleanly(TypeError, DEGREES_FUNCS[func], value)
    assert msg.startswith(f"{func}: degrees must be True or False"), msg


@pytest.mark.parametrize("func", list(DEGREES_FUNCS))
def test_numpy_bools_are_bools(func):
    for np_value, value in ((np.True_, True), (np.False_, False)):
        assert np.asarray(DEGREES_FUNCS[func](np_value)).tobytes() == np.asarray(DEGREES_FUNCS[func](value)).tobytes()


def test_other_flags_must_be_bools():
    for f in (rk.cylindrical_from_cartesian, rk.spherical_from_cartesian):
        msg = raises_cleanly(TypeError, lambda: f([1.0, 2.0, 3.0], return_status="no"))
        assert msg.startswith(f"{f.__name__}: return_status must be True or False"), msg
    msg = raises_cleanly(TypeError, lambda: rk.project_to_rotation(_I3, return_distance="no"))
    assert msg.startswith("project_to_rotation: return_distance must be True or False"), msg


@pytest.mark.parametrize(
    ("args", "exc", "text"),
    [
        ((2.7,), TypeError, "k must be an integer"),
        (("3",), TypeError, "k must be an integer"),
        ((True,), TypeError, "k must be an integer"),
        ((0,), ValueError, "k must be >= 1"),
        ((3, 1.5), TypeError, "n_vectors must be an integer"),
        ((3, -1), ValueError, "n_vectors must be >= 0"),
    ],
    ids=repr,
)
def test_chain_cost_counts_are_integers(args, exc, text):
    """``chain_cost(2.7)`` counted 2 rotations."""
    assert raises_cleanly(exc, rk.chain_cost, *args).startswith(f"chain_cost: {text}")
    assert rk.chain_cost(np.int64(3)) == rk.chain_cost(3)


# --------------------------------------------------------------------------
# One rotation test: is_rotation says True exactly where the functions that
# require a rotation accept it, at every tol (issue 10, 19).
# --------------------------------------------------------------------------

RULE_MATRICES = {
    "rotation": rk.rotx(0.3),
    "2I": 2 * _I3,  # entries at the bound, orthonormality error 3
    "2.0000001I": 2.0000001 * _I3,
    "3I": 3 * _I3,
    "1.5R": 1.5 * rk.rotz(0.7),
    "diag(1,1,2.5)": np.diag([1.0, 1.0, 2.5]),
    "1e5 I": 1e5 * _I3,
    "reflection": np.diag([1.0, -1.0, 1.0]),
    "shear": np.array([[1.0, 2.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]),
    "shear_2.1": np.array([[1.0, 2.1, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]),
}
RULE_TOLS = [None, 0.5, 3.0, 3.5, 10.0, 1e12]
REQUIRE_ROTATION = {
    "quat_from_matrix": lambda M, tol: rk.quat_from_matrix(M, tol=tol),
    "matrix_inv": lambda M, tol: rk.matrix_inv(M, tol=tol),
    "rotvec_from_matrix": lambda M, tol: rk.rotvec_from_matrix(M, tol=tol),
    "axis_angle_from_matrix": lambda M, tol: rk.axis_angle_from_matrix(M, tol=tol),
    "euler_from_matrix": lambda M, tol: rk.euler_from_matrix(M, "xyz", tol=tol),
    "transform_from": lambda M, tol: rk.transform_from(M, np.zeros(3), tol=tol),
    "matrix_from_axes": lambda M, tol: rk.matrix_from_axes(M[..., 0], M[..., 1], M[..., 2], tol=tol),
}


def _accepts(f, *args):
    try:
        f(*args)
    except ValueError as e:
        assert "a kernel rejected" not in str(e) and "not a rotation" in str(e), str(e)
        return False
    return True


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
@pytest.mark.parametrize("tol", RULE_TOLS, ids=repr)
@pytest.mark.parametrize("name", list(RULE_MATRICES))
def test_one_rotation_test(name, tol, dtype):
    """``is_rotation(3 I, tol=10)`` was True while quat_from_matrix rejected
    it (the kernels bound the entries by 2): every function that requires a
    rotation, is_rotation and is_transform agree, on NumPy and _xp."""
    M = RULE_MATRICES[name].astype(dtype)
    expected = bool(rk.is_rotation(M, tol=tol))
    for func, f in REQUIRE_ROTATION.items():
        assert _accepts(f, M, tol) == expected, func
    T = np.eye(4, dtype=dtype)
    T[:3, :3] = M
    assert bool(rk.is_transform(T, tol=tol)) == expected
    assert _accepts(lambda: rk.transform_log(T, tol=tol)) == expected
    assert _accepts(lambda: rk.transform_inv(T, tol=tol)) == expected
    t = rk.rotation_tolerance(dtype) if tol is None else tol
    assert bool(rk._xp.matrices.is_rotation(M, t)) == expected
    assert bool(np.isfinite(rk._xp.quaternions.quat_from_matrix(M, t)).all()) == expected


# --------------------------------------------------------------------------
# Issue 14 (mrp): the reasons of their own (NaN, zero quaternions and shapes
# are the registry's rows above): the shadow set's singularity at the
# identity (a rotation by 0 or 2π, |p_s| = ∞), its overflow, and q^t's angle.
# --------------------------------------------------------------------------


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
@pytest.mark.parametrize("batched", [False, True], ids=["single", "batched"])
def test_shadow_mrp_at_the_identity(dtype, batched):
    q = np.array([[0.5, 0.5, 0.5, 0.5], [-3.0, 0.0, 0.0, 0.0]], dtype)  # −3: the identity, not normalised
    q = q if batched else q[1]
    at = r" at batch index \(1,\)" if batched else ""
    raises_cleanly(
        ValueError, rk.shadow_mrp_from_quat, q,
        match=rf"^shadow_mrp_from_quat: q_AB{at} is the identity: the shadow set of a rotation by 0 \(or 2π\) is at infinity",
        recover=(rk.shadow_mrp_from_quat, (np.array([0.0, 0.0, 0.0, 1.0], dtype),)),
    )  # fmt: skip


@pytest.mark.parametrize(("dtype", "tiny"), [(np.float32, 1e-39), (np.float64, 1e-320)])
def test_shadow_mrp_overflow(dtype, tiny):
    """|p_s| = (1 + η)/|ε| ≈ 2/|ε| beyond the dtype: named, not inf."""
    q = np.array([1.0, tiny, 0.0, 0.0], dtype)
    raises_cleanly(ValueError, rk.shadow_mrp_from_quat, q, match=rf"shadow MRP of q_AB overflows {np.dtype(dtype).name}")
    # 2/|ε| within range: finite, −2/ε along x
    ok = rk.shadow_mrp_from_quat(np.array([1.0, 4.0 / float(np.finfo(dtype).max), 0.0, 0.0], dtype))
    assert np.isfinite(ok).all() and ok[0] < 0


def test_quat_pow_angle_overflow():
    raises_cleanly(
        ValueError, rk.quat_pow, np.array([[1.0, 0, 0, 0], [0.0, 1.0, 0, 0]]), np.array([1e308, 1.7e308]),
        match=r"^quat_pow: t·θ, the angle to turn through, overflows at batch index \(1,\)",
    )  # fmt: skip
    # at the identity θ = 0: any finite t gives the identity
    assert np.array_equal(rk.quat_pow(np.array([2.0, 0, 0, 0]), 1.7e308), [1.0, 0, 0, 0])
