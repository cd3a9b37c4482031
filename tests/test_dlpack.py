"""torch CPU tensors and JAX CPU arrays through the compiled gufuncs.

A torch CPU tensor that needs no gradient and a concrete JAX CPU array run
the gufuncs on a zero-copy NumPy view of their memory, and come back as the
caller's type, dtype and device (rigidkit._dispatch's bridges).  So, for
every public gufunc-backed function: the bits are NumPy's, and an invalid
element raises NumPy's named ValueError (the _xp path would return NaN).
Tensors that require grad, torch.func and torch.compile tracing, JAX
tracers, GPU arrays and other dtypes take the _xp path, which
torch.compile(fullgraph=True) traces; the namespace lookup is done once
per array type.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest

import rigidkit as rk
from rigidkit import _dispatch, _policy, _registry
from test_shapes import SEQS, _float_sample, _sample_kind

torch = pytest.importorskip("torch")
jax = pytest.importorskip("jax")
jnp = pytest.importorskip("jax.numpy")

FLOATS = ["float32", "float64"]


@pytest.fixture(scope="module", autouse=True)
def _jax_x64():
    """float64 JAX arrays need x64 mode; restored after this module."""
    before = jax.config.jax_enable_x64
    jax.config.update("jax_enable_x64", True)
    yield
    jax.config.update("jax_enable_x64", before)


def _variants():
    """(id, public function, keyword arguments, operand kinds, extra positional) per gufunc variant and sequence."""
    for row in _registry.ROWS.values():
        f = getattr(rk, row.name)
        for uf, _, degrees in row.variants():
            kw = {"degrees": True} if degrees else {}
            kinds = tuple(_sample_kind(row, o.kind, degrees) for o in row.operands)
            seqs = SEQS[uf.__name__] if "seq" in row.filled else (None,)
            for seq in seqs:
                extra = () if seq is None else (seq,)
                name = row.name + ("_deg" if degrees else "") + ("" if seq is None else f"_{seq}")
                yield pytest.param(row, f, kw, kinds, extra, id=name)


VARIANTS = list(_variants())


def _to(lib, a, dtype):
    if lib == "torch":
        return torch.from_numpy(np.ascontiguousarray(a, dtype=dtype))
    return jnp.asarray(np.asarray(a, dtype=dtype))


def _fields(out):
    """The arrays of a result (a namedtuple's fields, in order)."""
    return list(out) if isinstance(out, tuple) else [out]


def _same_type(result, x):
    if isinstance(x, torch.Tensor):
        return type(result) is torch.Tensor and result.device == x.device
    return isinstance(result, jax.Array) and result.devices() == x.devices()


@pytest.mark.parametrize("lib", ["torch", "jax"])
@pytest.mark.parametrize("dtype", FLOATS)
@pytest.mark.parametrize(("row", "f", "kw", "kinds", "extra"), VARIANTS)
def test_bits_type_dtype_device(row, f, kw, kinds, extra, dtype, lib):
    rng = np.random.default_rng(len(row.name) * 7 + len(kinds))
    args = [_float_sample(k, rng, (4,)).astype(dtype) for k in kinds]
    expected = _fields(f(*args, *extra, **kw))
    xs = [_to(lib, a, dtype) for a in args]
    got = _fields(f(*xs, *extra, **kw))
    assert len(got) == len(expected)
    for g, e in zip(got, expected):
        if isinstance(e, np.ndarray) and e.ndim > 0 or not isinstance(e, np.generic | int):
            assert _same_type(g, xs[0]), (type(g), g)
        g, e = np.asarray(g), np.asarray(e)
        assert g.dtype == e.dtype and g.shape == e.shape
        assert g.tobytes() == e.tobytes(), "not the gufunc's bits"


def _invalid_args(row, kinds, dtype):
    rng = np.random.default_rng(3)
    args = [_float_sample(k, rng, (3,)).astype(dtype) for k in kinds]
    args[0][1] = np.nan  # one NaN element: the kernel flags it, the wrapper names it
    return args


@pytest.mark.parametrize("lib", ["torch", "jax"])
@pytest.mark.parametrize(("row", "f", "kw", "kinds", "extra"), [v for v in VARIANTS if not v.values[0].predicate])
def test_invalid_element_raises_numpys_error(row, f, kw, kinds, extra, lib):
    args = _invalid_args(row, kinds, np.float64)
    with pytest.raises(ValueError) as on_numpy:
        f(*args, *extra, **kw)
    with pytest.raises(ValueError) as on_lib:
        f(*(_to(lib, a, np.float64) for a in args), *extra, **kw)
    assert str(on_lib.value) == str(on_numpy.value)


def _layouts():
    base = np.random.default_rng(5).normal(size=(6, 8))
    t = torch.from_numpy(base.copy())
    yield "transposed", t.T[:, :4], base.T[:, :4]
    yield "strided", t[::2, 1::2], base[::2, 1::2]
    yield "expanded", t[0, :4].expand(5, 4), np.broadcast_to(base[0, :4], (5, 4))
    yield "negative bit", t[:, :4]._neg_view(), -base[:, :4]
    yield "0-d batch", t[0, :4], base[0, :4]
    yield "empty batch", t[:0, :4], base[:0, :4]
    with warnings.catch_warnings():  # torch warns that a read-only array gives a tensor it could write
        warnings.simplefilter("ignore", UserWarning)
        ro = base.copy()
        ro.flags.writeable = False
        yield "read-only", torch.from_numpy(ro)[:, :4], base[:, :4]


@pytest.mark.parametrize(("name", "q", "q_np"), [pytest.param(*c, id=c[0]) for c in _layouts()])
def test_torch_layouts(name, q, q_np):
    out = rk.matrix_from_quat(q)
    expected = rk.matrix_from_quat(np.ascontiguousarray(q_np))
    assert type(out) is torch.Tensor and out.dtype == q.dtype
    assert out.numpy().tobytes() == expected.tobytes()


def test_mixed_with_numpy_operands_of_any_layout():
    rng = np.random.default_rng(6)
    q, v = rng.normal(size=(5, 4)), rng.normal(size=(3, 5))
    out = rk.quat_apply(torch.from_numpy(q), v.T[::-1])  # a negative-stride NumPy view
    assert type(out) is torch.Tensor
    assert out.numpy().tobytes() == rk.quat_apply(q, np.ascontiguousarray(v.T[::-1])).tobytes()
    out = rk.quat_apply(jnp.asarray(q)[::-1], v.T)
    assert isinstance(out, jax.Array)
    assert np.asarray(out).tobytes() == rk.quat_apply(q[::-1].copy(), v.T.copy()).tobytes()


def test_shape_errors_name_the_argument():
    with pytest.raises(ValueError, match="quat_apply") as err:
        rk.quat_apply(torch.zeros(2, 4, dtype=torch.float64), torch.zeros(3, 3, dtype=torch.float64))
    with pytest.raises(ValueError) as on_numpy:
        rk.quat_apply(np.zeros((2, 4)), np.zeros((3, 3)))
    assert str(err.value) == str(on_numpy.value)


def test_jax_output_shares_the_gufuncs_buffer():
    """Zero-copy back: the JAX result is the gufunc's 64-byte aligned output."""
    q = jnp.asarray(np.random.default_rng(7).normal(size=(1000, 4)))
    seen = []
    real = _dispatch._aligned_empty

    def spy(shape, dtype):
        seen.append(real(shape, dtype))
        return seen[-1]

    _dispatch._aligned_empty, saved = spy, _dispatch._aligned_empty
    try:
        out = rk.matrix_from_quat(q)
    finally:
        _dispatch._aligned_empty = saved
    assert out.unsafe_buffer_pointer() == seen[0].ctypes.data


# --------------------------------------------------------------------------
# What takes the _xp path.
# --------------------------------------------------------------------------


def test_requires_grad_takes_xp_and_keeps_the_graph():
    q = torch.tensor([0.9, 0.1, -0.2, 0.3], dtype=torch.float64, requires_grad=True)
    R = rk.matrix_from_quat(q)
    assert R.requires_grad and R.grad_fn is not None
    R.sum().backward()
    assert torch.isfinite(q.grad).all()
    # The values agree with the gufunc's to within rounding: ≤ 4 eps per
    # entry of a rotation matrix (the _xp and kernel formulas differ in order).
    expected = rk.matrix_from_quat(q.detach().numpy())
    assert np.max(np.abs(R.detach().numpy() - expected)) <= 4 * np.finfo(np.float64).eps


def test_torch_func_and_jax_transforms_take_xp():
    q = torch.tensor([[0.9, 0.1, -0.2, 0.3], [0.5, 0.5, 0.5, 0.5]], dtype=torch.float64)
    batched = torch.func.vmap(rk.matrix_from_quat)(q)
    assert batched.shape == (2, 3, 3)
    g = torch.func.grad(lambda x: rk.matrix_from_quat(x).sum())(q[0])
    assert torch.isfinite(g).all()
    qj = jnp.asarray(q.numpy())
    assert jax.jit(rk.matrix_from_quat)(qj).shape == (2, 3, 3)
    assert jnp.isfinite(jax.grad(lambda x: rk.matrix_from_quat(x).sum())(qj[0])).all()


def test_other_dtypes_keep_the_xp_behaviour():
    """float16 is kept by the _xp path (not widened as NumPy does): unchanged."""
    out = rk.matrix_from_quat(torch.tensor([1.0, 0.0, 0.0, 0.0], dtype=torch.float16))
    assert out.dtype == torch.float16


@pytest.mark.skipif(not torch.cuda.is_available(), reason="needs a CUDA device")
def test_cuda_tensor_takes_xp():
    q = torch.tensor([0.9, 0.1, -0.2, 0.3], dtype=torch.float64, device="cuda")
    assert rk.matrix_from_quat(q).device == q.device


# --------------------------------------------------------------------------
# The namespace lookup, and torch.compile of the _xp path.
# --------------------------------------------------------------------------


def test_namespace_is_looked_up_once_per_type(monkeypatch):
    import array_api_compat

    calls = []
    real = array_api_compat.array_namespace
    monkeypatch.setattr(array_api_compat, "array_namespace", lambda *a, **k: calls.append(1) or real(*a, **k))
    monkeypatch.setattr(_policy, "_NAMESPACES", {})
    q = torch.tensor([0.9, 0.1, -0.2, 0.3], dtype=torch.float64, requires_grad=True)
    for _ in range(3):
        rk.quat_mul(q, q)
    assert len(calls) == 1


# torch.compile traces array-api-compat, whose helpers are lru_cache'd, and
# says so in a UserWarning (its own note about a third-party module).
@pytest.mark.filterwarnings("ignore:Dynamo detected a call to a `functools.lru_cache`-wrapped function:UserWarning")
@pytest.mark.parametrize(
    ("name", "shapes", "extra"),
    [
        ("matrix_from_quat", [(5, 4)], ()),
        ("quat_mul", [(5, 4), (5, 4)], ()),
        ("quat_apply", [(5, 4), (5, 3)], ()),
        ("matrix_from_rotvec", [(5, 3)], ()),
        ("euler_from_matrix", ["rot"], ("ZYX",)),
    ],
)
def test_torch_compile_fullgraph(name, shapes, extra):
    torch._dynamo.reset()
    rng = np.random.default_rng(8)
    args = [
        torch.from_numpy(rk.matrix_from_quat(rng.normal(size=(5, 4))) if s == "rot" else rng.normal(size=s)).requires_grad_()
        for s in shapes
    ]
    f = getattr(rk, name)
    # backend="eager": fullgraph=True is dynamo's check (one graph, no
    # break); the eager backend runs that graph without Inductor's C++ build.
    compiled = torch.compile(lambda *a: f(*a, *extra), fullgraph=True, backend="eager")
    out = compiled(*args)
    expected = f(*args, *extra)
    # The same _xp code runs in both: equal up to the rounding of a
    # reordered graph, 4 eps of unit-scale outputs.
    assert torch.max(torch.abs(out - expected)) <= 4 * torch.finfo(torch.float64).eps
    out.sum().backward()
    assert all(torch.isfinite(a.grad).all() for a in args)


def test_numpy_operand_not_real_is_named_beside_a_tensor():
    q = torch.tensor([0.9, 0.1, -0.2, 0.3], dtype=torch.float64)
    with pytest.raises(TypeError, match="quat_apply: v_B must be real numbers"):
        rk.quat_apply(q, np.zeros(3, complex))
