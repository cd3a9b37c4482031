"""Shapes, layouts and dtypes of every public gufunc-backed function.

One table (``CASES``) lists each function with the kinds of its positional
operands; every test is written once and parametrised over it.  The kernels
are deterministic and read each element through its strides, so a result
must not depend on batching, broadcasting or memory layout: those tests
compare bit for bit against the same values in a plain C-contiguous array.
"""

from __future__ import annotations

import functools
import itertools
import math
import re
from dataclasses import dataclass
from typing import Callable

import numpy as np
import pytest

import rigidkit as rk
from rigidkit import _registry
from rigidkit._kernels import _gufuncs as gu

# --------------------------------------------------------------------------
# Operand kinds: core shape and a factory of valid values.
# --------------------------------------------------------------------------

CORE = {
    "angle": (), "deg": (), "rot": (3, 3), "maybe_rot": (3, 3), "mat": (3, 3), "vec": (3,), "quat": (4,),
    "cyl": (3,), "sph": (3,),  # (r, θ, h) and (r, θ, φ): r ≥ 0
    "axis": (3,),  # never zero in int and bool samples (a zero axis needs θ = 0)
    "tf": (4, 4), "maybe_tf": (4, 4), "twist": (6,),  # transforms, transforms or not, twists (ω, v)
    "moved_quat": (4,),  # issue 14 (mrp): a quaternion that is not the identity (shadow_mrp_from_quat)
}  # fmt: skip


def _rotations(rng, batch):
    q = rng.normal(size=(*batch, 4))
    return rk.matrix_from_quat(q)


def _float_sample(kind, rng, batch):
    """Valid float64 values of one operand kind with batch shape ``batch``."""
    if kind == "angle":
        return rng.uniform(-4.0, 4.0, size=batch)
    if kind == "deg":
        # Mix exact multiples of 90 (the exact branch) with arbitrary angles.
        a = rng.uniform(-400.0, 400.0, size=batch)
        return np.where(rng.random(size=batch) < 0.3, 90.0 * np.round(a / 90.0), a)
    if kind == "rot":
        return _rotations(rng, batch)
    if kind == "maybe_rot":
        # Rotations and, per element at random, matrices scaled off SO(3), so
        # that is_rotation answers differently from element to element.
        R = _rotations(rng, batch)
        scale = np.where(rng.random(size=batch) < 0.5, 1.0, 1.01)
        return R * np.asarray(scale)[..., None, None]
    if kind in ("mat", "vec", "quat", "axis", "twist", "moved_quat"):
        return rng.normal(size=(*batch, *CORE[kind]))
    if kind in ("tf", "maybe_tf"):
        R = _float_sample("rot" if kind == "tf" else "maybe_rot", rng, batch)
        T = _homogeneous(R, rng.normal(size=(*batch, 3)))
        if kind == "maybe_tf":  # and, at random, a last row off (0, 0, 0, 1)
            T[..., 3, 0] = np.where(rng.random(size=batch) < 0.3, 0.01, 0.0)
        return T
    if kind in ("cyl", "sph"):
        c = rng.uniform(-4.0, 4.0, size=(*batch, 3))
        c[..., 0] = np.where(rng.random(size=batch) < 0.2, 0.0, np.abs(c[..., 0]))  # r = 0 too
        return c
    raise AssertionError(kind)


# The 24 rotations with integer entries (signed permutation matrices, det +1).
_PERMS = np.array(
    [
        np.eye(3, dtype=np.int64)[list(p)] * np.array(s)[:, None]
        for p in itertools.permutations(range(3))
        for s in itertools.product((1, -1), repeat=3)
    ]
)
_INT_ROT = _PERMS[np.round(np.linalg.det(_PERMS)) == 1]
# With non-negative entries: the identity and the two cyclic permutations.
_BOOL_ROT = _INT_ROT[(_INT_ROT >= 0).all(axis=(1, 2))]
_BOOL_PERMS = _PERMS[(_PERMS >= 0).all(axis=(1, 2))]


def _homogeneous(R, p):
    """[[R, p], [0 0 0 1]] in R's dtype (bool: the last row False, False, False, True)."""
    R, p = np.asarray(R), np.asarray(p)
    T = np.zeros((*R.shape[:-2], 4, 4), R.dtype)
    T[..., :3, :3], T[..., :3, 3], T[..., 3, 3] = R, p, 1
    return T


def _int_sample(kind, rng, batch):
    """Valid int64 values of one operand kind."""
    if kind in ("tf", "maybe_tf"):
        return _homogeneous(_int_sample("rot" if kind == "tf" else "maybe_rot", rng, batch), rng.integers(-3, 4, (*batch, 3)))
    if kind == "rot":
        return _INT_ROT[rng.integers(0, len(_INT_ROT), size=batch)]
    if kind == "maybe_rot":  # rotations and reflections
        return _PERMS[rng.integers(0, len(_PERMS), size=batch)]
    if kind in ("quat", "axis", "moved_quat"):
        return rng.integers(1, 4, size=(*batch, *CORE[kind]))  # never the zero quaternion or axis (nor the identity)
    a = rng.integers(-3, 4, size=(*batch, *CORE[kind]))
    if kind in ("cyl", "sph"):
        a[..., 0] = np.abs(a[..., 0])  # r ≥ 0
    return a


def _bool_sample(kind, rng, batch):
    """Valid bool values of one operand kind."""
    if kind in ("tf", "maybe_tf"):
        return _homogeneous(_bool_sample("rot" if kind == "tf" else "maybe_rot", rng, batch), rng.integers(0, 2, (*batch, 3)).astype(bool))
    if kind == "rot":
        return _BOOL_ROT[rng.integers(0, len(_BOOL_ROT), size=batch)].astype(bool)
    if kind == "maybe_rot":  # the six permutation matrices: three are reflections
        return _BOOL_PERMS[rng.integers(0, len(_BOOL_PERMS), size=batch)].astype(bool)
    a = rng.integers(0, 2, size=(*batch, *CORE[kind])).astype(bool)
    if kind in ("quat", "axis"):
        a[..., 0] = True  # never the zero quaternion or axis
    if kind == "moved_quat":
        a[..., 1] = True  # never the identity (whose shadow MRP is at infinity)
    return a


@dataclass(frozen=True)
class Case:
    name: str
    func: Callable
    kinds: tuple  # kind of each positional operand
    out_core: tuple  # core shape of the result
    gufuncs: tuple  # names in rigidkit._kernels._gufuncs behind it
    out_bool: bool = False
    public: Callable = None  # the public call itself (func joins several outputs into one array)

    def sample(self, rng, batches, dtype=np.float64):
        """One valid operand per kind; ``batches`` is one batch shape per operand."""
        return tuple(_float_sample(k, rng, b).astype(dtype) for k, b in zip(self.kinds, batches))

    def __str__(self):
        return self.name


def _joined(func, ranks, **kw):
    """A function of several outputs as one array, for the tests of this
    file: the outputs (of core ranks ``ranks``) flattened along one core axis
    and concatenated (status codes cast to the real dtype).  Keeps
    ``func``'s docstring (its Signature line).  ``kw`` (e.g. degrees=True)
    is passed on."""

    def joined(*args, **kwargs):
        outs = [np.asarray(o) for o in func(*args, **kw, **kwargs)]
        batch = outs[0].shape[: outs[0].ndim - ranks[0]]
        flat = [
            np.reshape(o, (*batch, math.prod(o.shape[o.ndim - k :]) if k else 1)).astype(outs[0].dtype)
            for o, k in zip(outs, ranks)
        ]
        return np.concatenate(flat, axis=-1)

    joined.__doc__ = func.__doc__
    joined.__name__ = func.__name__
    return joined


def _stacked(func, fields):
    """A function returning a named tuple (``fields``, one per entry of the
    gufunc's last core axis) as the one array of the gufunc (keeps the
    docstring)."""

    def stacked(*args, **kwargs):
        out = func(*args, **kwargs)
        assert out._fields == fields
        return np.stack([np.asarray(o) for o in out], axis=-1)

    stacked.__doc__ = func.__doc__
    stacked.__name__ = func.__name__
    return stacked


def _seq(func, seq, **kw):
    """A public Euler function with its sequence fixed (keeps the docstring)."""

    def f(*args, **more):
        return func(*args, seq, **kw, **more)

    f.__doc__, f.__name__ = func.__doc__, func.__name__
    return f


# Test data: the sequences each Euler gufunc is sampled with (``seq`` is an
# argument of the function, not an operand; several give several cases).
SEQS = {
    "matrix_from_euler": ("ZYX", "xyz", "zxz"), "matrix_from_euler_deg": ("ZYZ",),
    "quat_from_euler": ("yxz",), "quat_from_euler_deg": ("XZX",),
    "euler_from_matrix": ("ZYX",), "euler_from_matrix_deg": ("zxz",),
    "euler_from_quat": ("XYZ",), "euler_from_quat_deg": ("yzy",),
    "euler_solutions": ("ZXZ",), "euler_solutions_deg": ("xyx",),
}  # fmt: skip


def _sample_kind(row, kind, degrees):
    """The sample kind of this file for an operand kind of the registry."""
    if row.predicate:  # is_rotation, is_transform: rotations and non-rotations, element by element
        return {"rot": "maybe_rot", "tf": "maybe_tf"}[kind]
    if kind == "angle":
        return "deg" if degrees else "angle"
    if row.name == "shadow_mrp_from_quat":  # issue 14 (mrp): the identity is outside its domain
        return "moved_quat"
    return "angle" if kind == "scalar" else kind


def _cases(row):
    """The cases of one registry row: each gufunc variant (radian, degree),
    and for Euler functions each sequence of SEQS."""
    base = getattr(rk, row.name)
    for uf, _, degrees in row.variants():
        kw = {"degrees": True} if degrees else {}
        kinds = tuple(_sample_kind(row, o.kind, degrees) for o in row.operands)
        outs = row.outputs[:1] if "return_status" in row.options else row.outputs
        if row.predicate:
            out_core = ()
        elif len(outs) == 1:
            out_core = outs[0]
        else:
            out_core = (sum(math.prod(c) for c in outs),)
        seqs = SEQS[uf.__name__] if "seq" in row.filled else (None,)
        for seq in seqs:
            func = base if seq is None else _seq(base, seq)
            public = functools.partial(func, **kw)
            name = row.name + ("_deg" if degrees else "") + ("" if len(seqs) == 1 else f"_{seq}")
            if row.fields:
                func = _stacked(func, row.fields)
            if len(outs) > 1:
                func = _joined(func, [len(c) for c in outs], **kw)
            elif kw:
                func = functools.partial(func, **kw)
            yield Case(name, func, kinds, out_core, (uf.__name__,), out_bool=row.predicate, public=public)


# Every row of the registry, each gufunc behind it.
CASES = [c for row in _registry.ROWS.values() for c in _cases(row)]
BINARY = [c for c in CASES if len(c.kinds) == 2]
# The functions that require a rotation and take its tolerance as ``tol``.
TAKES_TOL = {c.name for row in _registry.ROWS.values() if "tol" in row.options and not row.predicate for c in _cases(row)}
FLOATS = [np.float32, np.float64]


def _seed(*parts):
    """A stable seed per test parametrisation (hash() of str is salted)."""
    return sum(ord(ch) * (i + 1) for i, ch in enumerate("/".join(map(str, parts)))) % 2**32


def assert_bitwise_equal(actual, expected):
    actual, expected = np.asarray(actual), np.asarray(expected)
    assert actual.shape == expected.shape
    assert actual.dtype == expected.dtype
    assert actual.tobytes() == expected.tobytes(), "results differ bit for bit"


def _out_dtype(case, dtype):
    return np.dtype(bool) if case.out_bool else np.dtype(dtype)


# --------------------------------------------------------------------------
# Batch shapes, broadcasting, empty batches.
# --------------------------------------------------------------------------


@pytest.mark.parametrize("dtype", FLOATS)
@pytest.mark.parametrize("batch", [(), (5,), (2, 3)], ids=str)
@pytest.mark.parametrize("case", CASES, ids=str)
def test_batch_shape_and_elementwise(case, batch, dtype):
    rng = np.random.default_rng(_seed(case, batch, dtype))
    args = case.sample(rng, [batch] * len(case.kinds), dtype)
    out = case.func(*args)
    # A 0-d bool comes back as a NumPy scalar, as from any ufunc.
    assert isinstance(out, np.ndarray | np.generic)
    assert out.shape == (*batch, *case.out_core)
    assert out.dtype == _out_dtype(case, dtype)
    # Each element of a batched call is the unbatched call on that element.
    for idx in np.ndindex(*batch):
        assert_bitwise_equal(out[idx], case.func(*(a[idx] for a in args)))


BROADCAST_PAIRS = [((5, 1), (1, 3)), ((4,), ()), ((), (4,)), ((2, 1, 3), (4, 1)), ((1,), (6,))]


@pytest.mark.parametrize("dtype", FLOATS)
@pytest.mark.parametrize("batches", BROADCAST_PAIRS, ids=str)
@pytest.mark.parametrize("case", BINARY, ids=str)
def test_broadcasting(case, batches, dtype):
    rng = np.random.default_rng(_seed(case, batches, dtype))
    args = case.sample(rng, batches, dtype)
    out = case.func(*args)
    full = np.broadcast_shapes(*batches)
    assert out.shape == (*full, *case.out_core)
    assert out.dtype == _out_dtype(case, dtype)
    # The same values materialised at the full batch shape.
    expanded = [
        np.ascontiguousarray(np.broadcast_to(a, (*full, *CORE[k]))) for a, k in zip(args, case.kinds)
    ]
    assert_bitwise_equal(out, case.func(*expanded))


# On every backend of the ``xp`` fixture (tests/conftest.py), the shapes and
# dtypes of the kernels' NumPy results: a batch, a broadcast and an empty
# batch per function (a few shapes only: JAX compiles each op per shape).
XP_BATCHES = {"batch (2, 3)": lambda n: [(2, 3)] * n, "broadcast": lambda n: [(2, 1), (1, 3)], "empty": lambda n: [(0,)] * n}  # fmt: skip


XP_PARAMS = [
    pytest.param(c, b, id=f"{c}-{b}") for c in CASES for b in XP_BATCHES if b != "broadcast" or len(c.kinds) == 2
]


@pytest.mark.parametrize(("case", "batches"), XP_PARAMS)
def test_shapes_on_every_backend(case, batches, xp):
    rng = np.random.default_rng(_seed(case, batches, xp.precision))
    args = case.sample(rng, XP_BATCHES[batches](len(case.kinds)), xp.np_dtype)
    want = case.public(*args)
    got = case.public(*(xp.asarray(a) for a in args))
    if isinstance(want, tuple):  # several outputs, or a named tuple of one output's last axis
        assert type(got) is type(want) and len(got) == len(want)
    else:
        want, got = (want,), (got,)
    for w, g in zip(want, got):
        why = xp.check(g, np.asarray(w).dtype)
        assert why is None, why
        assert tuple(g.shape) == np.shape(w)


@pytest.mark.parametrize("case", BINARY, ids=str)
def test_broadcasting_incompatible_batches(case):
    rng = np.random.default_rng(_seed(case))
    args = case.sample(rng, [(2,), (3,)])
    with pytest.raises(ValueError):
        case.func(*args)


@pytest.mark.parametrize("dtype", FLOATS)
@pytest.mark.parametrize("batch", [(0,), (0, 3), (2, 0)], ids=str)
@pytest.mark.parametrize("case", CASES, ids=str)
def test_empty_batch(case, batch, dtype):
    args = tuple(np.zeros((*batch, *CORE[k]), dtype=dtype) for k in case.kinds)
    out = case.func(*args)
    assert out.shape == (*batch, *case.out_core)
    assert out.dtype == _out_dtype(case, dtype)


@pytest.mark.parametrize("case", BINARY, ids=str)
def test_empty_batch_broadcasts_with_single(case):
    rng = np.random.default_rng(_seed(case))
    a, b = case.sample(rng, [(1,), (1,)])
    empty = np.zeros((0, *CORE[case.kinds[1]]))
    assert case.func(a, empty).shape == (0, *case.out_core)
    empty = np.zeros((0, *CORE[case.kinds[0]]))
    assert case.func(empty, b).shape == (0, *case.out_core)


# --------------------------------------------------------------------------
# Memory layouts: each view holds the same values as its contiguous copy.
# --------------------------------------------------------------------------


def _batch_step(x, core):
    buf = np.zeros((2 * x.shape[0], *x.shape[1:]), x.dtype)
    buf[::2] = x
    return buf[::2]


def _batch_reversed(x, core):
    return x[::-1].copy()[::-1]


def _batch_swapped(x, core):
    return x.swapaxes(0, 1).copy().swapaxes(0, 1)


def _fortran(x, core):
    return np.asfortranarray(x)


def _all_reversed(x, core):
    rev = (slice(None, None, -1),) * x.ndim
    return x[rev].copy()[rev]


def _batch_stride0(x, core):
    # Zero batch strides: one element repeated along the first batch axis.
    return np.broadcast_to(x[:1], x.shape)


def _core_transposed(x, core):
    return x.swapaxes(-1, -2).copy().swapaxes(-1, -2)


def _core_reversed(x, core):
    return x[..., ::-1].copy()[..., ::-1]


def _core_step(x, core):
    buf = np.zeros((*x.shape[:-1], 2 * x.shape[-1] + 1), x.dtype)
    buf[..., 1::2] = x  # odd offset too
    return buf[..., 1::2]


def _core_column_step(x, core):
    # Rows of a (3,3) core strided: every other row of a (6,3) buffer.
    buf = np.zeros((*x.shape[:-2], 2 * x.shape[-2], x.shape[-1]), x.dtype)
    buf[..., ::2, :] = x
    return buf[..., ::2, :]


# layout name -> (function, minimum core rank it applies to)
LAYOUTS = {
    "batch_step": (_batch_step, 0),
    "batch_reversed": (_batch_reversed, 0),
    "batch_swapped": (_batch_swapped, 0),
    "fortran": (_fortran, 0),
    "all_reversed": (_all_reversed, 0),
    "batch_stride0": (_batch_stride0, 0),
    "core_transposed": (_core_transposed, 2),
    "core_reversed": (_core_reversed, 1),
    "core_step": (_core_step, 1),
    "core_row_step": (_core_column_step, 2),
}
LAYOUT_PARAMS = [
    pytest.param(case, layout, id=f"{case}-{layout}")
    for case in CASES
    for layout, (_, min_rank) in LAYOUTS.items()
    if any(len(CORE[k]) >= min_rank for k in case.kinds)
]


@pytest.mark.parametrize("dtype", FLOATS)
@pytest.mark.parametrize(("case", "layout"), LAYOUT_PARAMS)
def test_layout_matches_contiguous(case, layout, dtype):
    fn, min_rank = LAYOUTS[layout]
    rng = np.random.default_rng(_seed(case, layout, dtype))
    args = case.sample(rng, [(3, 4)] * len(case.kinds), dtype)
    views = tuple(fn(a, CORE[k]) if len(CORE[k]) >= min_rank else a for a, k in zip(args, case.kinds))
    assert any(not v.flags.c_contiguous for v in views)  # the test really exercises strides
    out = case.func(*views)
    assert_bitwise_equal(out, case.func(*(np.ascontiguousarray(v) for v in views)))


@pytest.mark.parametrize("case", BINARY, ids=str)
def test_layout_mixed_operands(case):
    """One operand strided, the other contiguous or reversed, and broadcast."""
    rng = np.random.default_rng(_seed(case))
    ka, kb = case.kinds
    a, b = case.sample(rng, [(6, 4), (4,)])
    a_view = _all_reversed(a, CORE[ka])[::2]  # (3, 4) batch, every stride unusual
    b_view = _batch_reversed(b, CORE[kb])
    assert_bitwise_equal(case.func(a_view, b), case.func(np.ascontiguousarray(a_view), b))
    assert_bitwise_equal(
        case.func(a_view, b_view), case.func(np.ascontiguousarray(a_view), np.ascontiguousarray(b_view))
    )
    a, b = case.sample(rng, [(4,), (6, 4)])
    b_view = _all_reversed(b, CORE[kb])[::2]
    assert_bitwise_equal(case.func(a, b_view), case.func(a, np.ascontiguousarray(b_view)))


# --------------------------------------------------------------------------
# dtypes: float32 and float64 kept, everything else to float.
# --------------------------------------------------------------------------


@pytest.mark.parametrize("dtype", FLOATS)
@pytest.mark.parametrize("case", CASES, ids=str)
def test_float_dtype_kept(case, dtype):
    rng = np.random.default_rng(_seed(case, dtype))
    args = case.sample(rng, [(4,)] * len(case.kinds), dtype)
    out = case.func(*args)
    assert out.dtype == _out_dtype(case, dtype)
    if dtype == np.float32 and not case.out_bool:
        # The same (exactly widened) inputs evaluated in float64.  float32
        # rotations are orthonormal only to float32 rounding, so the float64
        # reference needs float32's tolerance.
        func64 = case.func
        if case.name in TAKES_TOL:
            func64 = functools.partial(case.func, tol=rk.rotation_tolerance(np.float32))
        ref = func64(*(a.astype(np.float64) for a in args))
        # 8 float32 eps of the largest output: each output is a short sum of
        # products (or a sin/cos) of unit-scale numbers, a few roundings each.
        atol = 8 * np.finfo(np.float32).eps * np.max(np.abs(ref))
        np.testing.assert_allclose(out, ref, rtol=0, atol=atol)


@pytest.mark.parametrize("case", CASES, ids=str)
def test_float16_becomes_float32(case):
    rng = np.random.default_rng(_seed(case))
    args = case.sample(rng, [(3,)] * len(case.kinds))
    args16 = tuple(a.astype(np.float16) for a in args)
    func = case.func
    if case.name in TAKES_TOL:
        # float16 rounding (~5e-4) is above the default tolerance, float32's
        # sqrt(eps) = 3.5e-4: here the dtype is tested, with float16's own
        # tolerance (as a float32 scalar; a Python float: see the next test).
        func = functools.partial(case.func, tol=np.float32(rk.rotation_tolerance(np.float16)))
    out = func(*args16)
    assert out.dtype == _out_dtype(case, np.float32)
    assert_bitwise_equal(out, func(*(a.astype(np.float32) for a in args16)))


def test_python_float_does_not_promote_on_slow_path():
    """A Python float operand is weak (NEP 50) on every path, also when another
    operand needs converting (float16 here): quat_from_matrix's default tol is
    a Python float and must not make the result float64."""
    R16 = np.eye(3, dtype=np.float16)[[1, 2, 0]]  # an exact rotation
    assert rk.quat_from_matrix(R16).dtype == np.float32
    assert rk.quat_from_axis_angle(0.5, np.array([0.0, 0.0, 1.0], np.float16)).dtype == np.float32


@pytest.mark.parametrize("maker", [_int_sample, _bool_sample], ids=["int", "bool"])
@pytest.mark.parametrize("case", CASES, ids=str)
def test_int_and_bool_arrays_become_float64(case, maker):
    rng = np.random.default_rng(_seed(case, maker.__name__))
    args = tuple(maker(k, rng, (3,)) for k in case.kinds)
    out = case.func(*args)
    assert out.dtype == _out_dtype(case, np.float64)
    assert_bitwise_equal(out, case.func(*(a.astype(np.float64) for a in args)))


@pytest.mark.parametrize("case", CASES, ids=str)
def test_int_lists_become_float64(case):
    rng = np.random.default_rng(_seed(case))
    args = tuple(_int_sample(k, rng, (3,)) for k in case.kinds)
    out = case.func(*(a.tolist() for a in args))
    assert out.dtype == _out_dtype(case, np.float64)
    assert_bitwise_equal(out, case.func(*(a.astype(np.float64) for a in args)))


@pytest.mark.parametrize("case", CASES, ids=str)
def test_bool_lists_become_float64(case):
    rng = np.random.default_rng(_seed(case))
    args = tuple(_bool_sample(k, rng, (3,)) for k in case.kinds)
    out = case.func(*(a.tolist() for a in args))
    assert out.dtype == _out_dtype(case, np.float64)
    assert_bitwise_equal(out, case.func(*(a.astype(np.float64) for a in args)))


@pytest.mark.parametrize("batch", [(), (3,)], ids=str)
@pytest.mark.parametrize("case", CASES, ids=str)
def test_lists_and_python_scalars(case, batch):
    rng = np.random.default_rng(_seed(case, batch))
    args = case.sample(rng, [batch] * len(case.kinds))
    # .tolist() of a 0-d array is a Python float: scalars and nested lists.
    plain = tuple(a.tolist() for a in args)
    assert any(isinstance(p, float | list) for p in plain)
    out = case.func(*plain)
    assert isinstance(out, np.ndarray | np.generic)
    assert_bitwise_equal(out, case.func(*args))
    assert_bitwise_equal(case.func(*(_as_tuples(p) for p in plain)), out)


def _as_tuples(x):
    return tuple(_as_tuples(e) for e in x) if isinstance(x, list) else x


@pytest.mark.parametrize("case", [c for c in CASES if c.kinds[0] in ("angle", "deg")], ids=str)
def test_python_int_and_bool_angles(case):
    rest = tuple(np.array([0.0, 0.6, 0.8]) for _ in case.kinds[1:])  # an axis, a vector
    for angle in (1, True, np.int32(2), np.float64(1.0)):
        out = case.func(angle, *rest)
        assert out.dtype == np.float64, type(angle)
        assert_bitwise_equal(out, case.func(float(angle), *rest))


@pytest.mark.parametrize("case", BINARY, ids=str)
def test_mixed_float32_float64_gives_float64(case):
    rng = np.random.default_rng(_seed(case))
    a, b = case.sample(rng, [(3,), (3,)])
    # A rotation rounded to float32 is checked at float32's tolerance (that of
    # its own dtype), also when the other operand makes the result float64.
    func64 = functools.partial(case.func, tol=rk.rotation_tolerance(np.float32)) if case.name in TAKES_TOL else case.func
    ref = func64(a.astype(np.float32).astype(np.float64), b)
    out = case.func(a.astype(np.float32), b)
    assert out.dtype == np.float64
    assert_bitwise_equal(out, ref)
    out = case.func(a, b.astype(np.float32))
    assert out.dtype == np.float64
    assert_bitwise_equal(out, case.func(a, b.astype(np.float32).astype(np.float64)))


@pytest.mark.parametrize("case", BINARY, ids=str)
def test_float32_with_python_scalar_or_list(case):
    """A float32 array mixed with a Python float list follows NumPy: a list is
    a float64 array, so the result is float64; a Python float scalar is weak
    (NEP 50) and keeps float32."""
    rng = np.random.default_rng(_seed(case))
    a, b = case.sample(rng, [(3,), (3,)], np.float32)
    assert case.func(a, b.astype(np.float64).tolist()).dtype == np.float64
    if case.kinds[0] == "angle":
        assert case.func(0.5, b).dtype == np.float32


def test_quat_from_matrix_float32_uses_float32_tolerance():
    """float32 rotations carry float32 rounding (far above float64's sqrt(eps))
    and must still be accepted, in float32."""
    R = rk.matrix_from_quat(np.random.default_rng(3).normal(size=(50, 4)).astype(np.float32))
    assert R.dtype == np.float32
    assert rk.is_rotation(R).all()
    q = rk.quat_from_matrix(R)
    assert q.dtype == np.float32 and np.isfinite(q).all()


# --------------------------------------------------------------------------
# Docstring signatures.
# --------------------------------------------------------------------------

SIGNATURE_CASES = [
    c for c in CASES if not c.out_bool  # is_rotation: bool (...) output, not its gufunc's (3,3)->(2)
]


def _doc_signatures(func):
    doc = getattr(func, "__doc__", None) or ""
    return re.findall(r"^\s*Signature:\s*(\S+)\s*$", doc, flags=re.MULTILINE)


@pytest.mark.parametrize("case", SIGNATURE_CASES, ids=str)
def test_docstring_signature_matches_gufunc(case):
    func = case.func.func if isinstance(case.func, functools.partial) else case.func
    sigs = _doc_signatures(func)
    assert len(sigs) == 1, f"{case.name}: expected one 'Signature:' line, found {sigs}"
    for name in case.gufuncs:
        assert sigs[0] == getattr(gu, name).signature, name


def test_every_gufunc_is_behind_a_public_function():
    """Each compiled gufunc is reached by some function of the table above."""
    # (but the test-only _test_* ones of gu_testing.cpp, for tests/test_trig.py)
    gufuncs = {n for n in dir(gu) if isinstance(getattr(gu, n), np.ufunc) and not n.startswith("_test_")}
    covered = {g for c in CASES for g in c.gufuncs}
    assert gufuncs - covered == set()
    assert covered - gufuncs == set()
