"""Route every public call to the compiled gufunc or to the Array API code.

- NumPy arrays, and whatever NumPy converts (scalars, lists), go to the
  gufuncs in :mod:`rigidkit._kernels._gufuncs`.  float32 and float64 keep their
  dtype; integers and booleans become float64, float16 becomes float32.
- Dask arrays go to the same gufuncs: Dask's ``__array_ufunc__`` applies a
  gufunc chunk by chunk, lazily (the core dimensions must be one chunk each).
- torch CPU tensors that need no gradient and concrete JAX CPU arrays go to
  the same gufuncs too, without a copy: the gufunc reads a NumPy view of
  their memory (``Tensor.numpy()``, JAX's ``__array__``: both zero-copy)
  and its outputs are handed back the same way (``torch.from_numpy``,
  ``jax.dlpack.from_dlpack`` of a 64-byte aligned buffer), so they come back
  as the caller's type, dtype and device, with the bits NumPy gives and the
  same ``ValueError`` for an invalid element (:class:`_Bridge`).
- Any other Array API array (torch tensors that require grad, or on a GPU,
  or under ``torch.compile``/``torch.func``; JAX tracers and GPU arrays;
  CuPy, array_api_strict; dtypes other than float32 and float64) goes to the
  :mod:`rigidkit._xp` implementation and comes back as the same array type.

The kernels mark an invalid element by writing NaN and raising the IEEE
invalid flag.  :func:`gufunc_call` runs a gufunc under an error state in which
that flag, and only that flag, calls :func:`_on_invalid`, which raises
:class:`InvalidInput`; the public function catches it and raises a
``ValueError`` that names the problem.  Overflow, underflow and division
flags are ignored: the kernels handle those ranges themselves.

Operands that do not fit are NumPy's to find: when it refuses a call (a
``ValueError``: a core shape, batch shapes that do not broadcast) or cannot
read an operand as real numbers, :mod:`rigidkit._errors` rebuilds the
message from the gufunc's signature and the public function's argument
names (:func:`rigidkit._registry.describe`), after the fact, so that the
fast path pays nothing for it.  Dask and
Array API input is checked before the call, for the same messages.

Per-call overhead matters (a single rotation should cost about a
microsecond), so the common case (one float64 or float32 ndarray, or Python
numbers) takes a short path, and the error state is installed by setting
NumPy's context variable directly rather than through ``np.errstate``, which
costs about as much as the gufunc call itself.
"""

from __future__ import annotations

import functools
import re

import numpy as np

from . import _errors, _policy, _registry

__all__ = ["InvalidInput", "gufunc_call", "call", "trap_invalid", "untrap"]


class InvalidInput(Exception):
    """Raised inside a gufunc call when a kernel flagged an invalid element."""


def _on_invalid(kind, flag):
    raise InvalidInput(kind)


_ERRSTATE = dict(call=_on_invalid, all="ignore", invalid="call")

try:  # NumPy >= 2.0 keeps its error state in a context variable.
    from numpy._core._ufunc_config import _extobj_contextvar as _ERR_VAR
    from numpy._core._ufunc_config import _make_extobj

    _EXTOBJ = _make_extobj(**_ERRSTATE)
    _set_err, _reset_err = _ERR_VAR.set, _ERR_VAR.reset

    def gufunc_call(uf, *args):
        """``uf(*args)`` with invalid elements raising :class:`InvalidInput`."""
        token = _ERR_VAR.set(_EXTOBJ)
        try:
            return uf(*args)
        finally:
            _ERR_VAR.reset(token)

except ImportError:  # pragma: no cover - a NumPy without the private names

    def gufunc_call(uf, *args):
        """``uf(*args)`` with invalid elements raising :class:`InvalidInput`."""
        with np.errstate(**_ERRSTATE):
            return uf(*args)

    class _Errstate:
        """np.errstate entered by hand, for the inlined path of :func:`call`."""

        def __call__(self, _extobj):
            state = np.errstate(**_ERRSTATE)
            state.__enter__()
            return state

    _set_err = _Errstate()
    _EXTOBJ = None

    def _reset_err(state):
        state.__exit__(None, None, None)


# gufunc_call in two halves, for a caller that inlines it on its hottest path
# (rigidkit.scipy's from_quat): ``token = trap_invalid()``, the gufunc call,
# then ``untrap(token)`` in a ``finally``.  C-level callables: no Python frame.
trap_invalid = functools.partial(_set_err, _EXTOBJ)
untrap = _reset_err

_ndarray = np.ndarray
# Python numbers go straight to the gufunc (NumPy reads a float as float64, an
# int as int64, which its type resolution casts to float64).  Lists take the
# slow path: a list of bools would otherwise select the float32 loop.
_PY_NUMBERS = (float, int)
# NumPy's float64 and float32 scalars (what a gufunc returns for a 0-d
# result) also go straight to the gufunc, which reads them in their dtype.
_FAST_SCALARS = (float, int, np.float64, np.float32)


def _as_numpy(a):
    if isinstance(a, (np.ndarray, np.generic)):
        arr = a
    else:
        arr = np.asarray(a)
    if arr.dtype.char not in "fd":
        arr = arr.astype(_policy.float_dtype_for(arr.dtype))
    return arr


def call(uf, xpf, *args):
    """Evaluate one public function on ``args``: the gufunc ``uf`` for NumPy
    and Dask input, ``xpf`` (the :mod:`rigidkit._xp` version) for other Array
    API arrays.  Raises :class:`InvalidInput` for NumPy input that a kernel
    flagged."""
    for a in args:
        t = type(a)
        if t is _ndarray:
            if a.dtype.char not in "fd":
                break
        elif t not in _FAST_SCALARS:
            break
    else:
        # gufunc_call, inlined: this is the path of every single-rotation call.
        token = _set_err(_EXTOBJ)
        try:
            return uf(*args)
        except ValueError as err:  # NumPy refused the shapes: say which argument, in our words
            raise _shape_error(uf, xpf, args, err) from None
        finally:
            _reset_err(token)
    return _call_slow(uf, xpf, args)


def _shape_error(uf, xpf, args, err):
    return _errors.shape_error(_described(uf, xpf), args, err)


# (gufunc, _xp function) -> _registry.describe's answer, which is fixed.
_DESCRIBED = {}


def _described(uf, xpf):
    d = _DESCRIBED.get((uf, xpf))
    if d is None:
        d = _DESCRIBED[(uf, xpf)] = _registry.describe(uf, xpf)
    return d


def _check_before(uf, xpf, args):
    """For Dask and Array API input, which would fail with their own words
    or not at all: the shapes are checked before the call."""
    err = _errors.before_call_error(_described(uf, xpf), args)
    if err is not None:
        raise err


def _call_slow(uf, xpf, args):
    out = _bridge_call(uf, xpf, args)  # torch and JAX CPU arrays: the gufunc, no copies
    if out is not NotImplemented:
        return out
    foreign = None
    dask = False
    for a in args:
        if isinstance(a, (np.ndarray, np.generic, list, tuple)) or type(a) in _PY_NUMBERS:
            continue
        if _policy.is_dask(a):
            dask = True
        elif _policy.is_foreign(a):
            foreign = a
    if foreign is not None and not dask:
        _check_before(uf, xpf, args)
        return xpf(*args)
    if dask:
        # Lazy: the gufunc is applied chunk by chunk when the graph runs, where
        # NumPy's own error state applies; invalid elements come back as NaN.
        _check_before(uf, xpf, args)
        return _dask_call(uf, args)
    # Python numbers stay as they are: NumPy treats them as "weak" scalars that
    # take the dtype of the arrays (a tolerance must not make float32 float64).
    try:
        arrays = [a if type(a) in _PY_NUMBERS else _as_numpy(a) for a in args]
    except (TypeError, ValueError):  # not real numbers, or not an array: name the argument
        err = _errors.conversion_error(_described(uf, xpf), args)
        if err is None:
            raise
        raise err from None
    try:
        return gufunc_call(uf, *arrays)
    except ValueError as err:
        raise _shape_error(uf, xpf, arrays, err) from None


def _dask_call(uf, args):
    """Apply ``uf`` to Dask arrays chunk by chunk.  The output dtype is given
    explicitly (Dask would otherwise probe the gufunc with size-1 core
    dimensions, which a fixed core shape such as (4) rejects)."""
    import dask.array as da

    fixed = []
    for a in args:
        if _policy.is_dask(a):
            if a.dtype.char not in "fd":
                a = a.astype(_policy.float_dtype_for(a.dtype))
        elif not isinstance(a, (float, int)):
            a = _as_numpy(a)
        fixed.append(a)
    dtype = np.result_type(*fixed)
    # Dask turns Python numbers into 0-d float64 arrays, which would select
    # the float64 loop for float32 data: give them the data's dtype.
    fixed = [np.asarray(a, dtype=dtype) if isinstance(a, (float, int)) else a for a in fixed]
    signature, sizes = _named_signature(uf.signature)
    fixed = _align_chunks(da, uf.signature, fixed)
    return da.apply_gufunc(uf, signature, *fixed, output_dtypes=_output_dtypes(uf, dtype), output_sizes=sizes)


def _output_dtypes(uf, dtype):
    """The dtype of each output of ``uf`` for inputs of ``dtype``: the data's
    dtype, but int8 for status outputs (read off the gufunc's loop types)."""
    if uf.nout == 1:
        return dtype
    char = np.dtype(dtype).char
    loop = next(t for t in uf.types if t.startswith(char))
    return [np.dtype(c) for c in loop.partition("->")[2]]


def _align_chunks(da, signature, args):
    """Give every batch dimension of the same (non-1) length the same chunks
    in all operands, and every core dimension one chunk: apply_gufunc
    requires both, and NumPy operands (one chunk), differently chunked Dask
    arrays, or a core axis split by an earlier operation (a stack of
    columns) would not have them."""
    core_ndims = [0 if not c else c.count(",") + 1 for c in re.findall(r"\(([^)]*)\)", signature.split("->")[0])]
    arrays, indices, letters = [], [], iter("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ")
    shared = {}
    for a, nc in zip(args, core_ndims):
        if isinstance(a, (float, int)) or np.ndim(a) == 0:
            arrays.append(None)
            continue
        a = _policy.whole_core(da.asarray(a), nc)
        nloop = a.ndim - nc
        index = ""
        for j in range(a.ndim):
            from_right = nloop - j
            if j < nloop and a.shape[j] != 1:
                if from_right not in shared:
                    shared[from_right] = next(letters)
                index += shared[from_right]
            else:
                index += next(letters)  # a core or broadcast dimension: left alone
        arrays.append(a)
        indices.append((a, index))
    if len(indices) < 2:
        return [a if arr is None else arr for a, arr in zip(args, arrays)]
    pairs = [x for a, index in indices for x in (a, index)]
    _, unified = da.core.unify_chunks(*pairs)
    it = iter(unified)
    return [a if arr is None else next(it) for a, arr in zip(args, arrays)]


def _named_signature(signature):
    """Dask's apply_gufunc takes only named core dimensions: "(4)->(3,3)"
    becomes "(_4)->(_3,_3)" with the sizes {"_3": 3, "_4": 4}."""
    sizes = {}

    def name(m):
        sizes["_" + m.group(0)] = int(m.group(0))
        return "_" + m.group(0)

    return re.sub(r"\d+", name, signature), sizes


# --------------------------------------------------------------------------
# CPU tensors through the gufuncs (torch, JAX), without copies.
# --------------------------------------------------------------------------


class _Bridge:
    """How the arrays of one type reach the gufuncs and come back.

    ``to_numpy(a)`` is a NumPy array on ``a``'s memory, or None where ``a``
    must take the ``_xp`` path (it needs a gradient, lives on another
    device, is traced, or is not float32/float64); ``back(out, like)`` turns
    a gufunc output into ``like``'s type on ``like``'s device.  ``aligned``:
    the outputs must be allocated 64-byte aligned for ``back`` to share
    them (XLA copies a buffer that is not)."""

    aligned = False

    def to_numpy(self, a):  # pragma: no cover - overridden
        raise NotImplementedError

    def back(self, out, like):  # pragma: no cover - overridden
        raise NotImplementedError


class _TorchBridge(_Bridge):
    def __init__(self, torch):
        self.torch = torch
        self.dtypes = (torch.float32, torch.float64)
        self.is_compiling = torch.compiler.is_compiling
        self.wrapped = torch._C._functorch.is_functorch_wrapped_tensor

    def to_numpy(self, a):
        # requires_grad: the result must join the autograd graph; not is_cpu:
        # the kernels run on the host; compiling: dynamo traces the _xp code.
        if a.requires_grad or not a.is_cpu or a.dtype not in self.dtypes or self.is_compiling():
            return None
        try:
            return a.numpy()  # a view: any strides, no copy
        except (RuntimeError, TypeError):
            # torch.func's wrappers (vmap, grad) have no storage of their own:
            # the _xp path.  A tensor with its negative bit set (a lazy
            # negation) has one DLPack cannot express: resolved, a copy.
            if self.wrapped(a):
                return None
            try:
                return a.resolve_neg().resolve_conj().numpy()
            except (RuntimeError, TypeError):
                return None

    def back(self, out, like):
        return self.torch.from_numpy(out if type(out) is _ndarray else np.asarray(out))


class _JaxBridge(_Bridge):
    aligned = True

    def __init__(self, jax):
        self.from_dlpack = jax.dlpack.from_dlpack

    def to_numpy(self, a):
        # Only concrete arrays reach here (a tracer is another type), on one
        # CPU device.
        if a.dtype.char not in "fd":
            return None
        devices = a.devices()
        if len(devices) != 1:
            return None
        (device,) = devices
        if device.platform != "cpu":
            return None
        try:
            return np.asarray(a)  # read-only view of the buffer, no copy
        except (RuntimeError, TypeError, ValueError):  # a deleted (donated) array: let _xp report it
            return None

    def back(self, out, like):
        if type(out) is not _ndarray:
            out = np.asarray(out)
        (device,) = like.devices()
        return self.from_dlpack(out, device=device)


# type -> its _Bridge; _NUMPY for the types NumPy reads itself; None for a
# type that has no bridge (Dask, CuPy, array_api_strict, JAX tracers, ...).
_NUMPY = object()
_BRIDGES = {t: _NUMPY for t in (np.ndarray, float, int, list, tuple)}


def _bridge_for(t):
    b = None
    top = t.__module__.partition(".")[0]
    if issubclass(t, (np.ndarray, np.generic, list, tuple, float, int)):
        b = _NUMPY
    elif top == "torch":
        import torch

        # Exactly torch's own tensor types: a subclass (with its own
        # __torch_function__) must keep its type, through _xp.
        if t is torch.Tensor or t is torch.nn.Parameter:
            b = _TorchBridge(torch)
    elif top in ("jax", "jaxlib") and t.__name__ == "ArrayImpl":
        import jax

        b = _JaxBridge(jax)
    _BRIDGES[t] = b
    return b


def _bridge_call(uf, xpf, args):
    """``uf`` on ``args`` through NumPy views of their CPU memory, the outputs
    returned as the (one) foreign array type of the call; NotImplemented
    where there is no such array or one must take the ``_xp`` path.  Raises
    :class:`InvalidInput` as the NumPy path does."""
    bridge = like = None
    arrays = []
    for a in args:
        t = type(a)
        b = _BRIDGES.get(t, False)
        if b is False:
            b = _bridge_for(t)
        if b is _NUMPY:
            arrays.append(a)  # converted below, once the call is known to be bridged
            continue
        if b is None or (bridge is not None and b is not bridge):
            return NotImplemented
        view = b.to_numpy(a)
        if view is None or (like is not None and like.device != a.device):  # two devices: _xp's error
            return NotImplemented
        bridge, like = b, a
        arrays.append(view)
    if bridge is None:
        return NotImplemented
    try:
        arrays = [a if type(a) in _PY_NUMBERS or (type(a) is _ndarray and a.dtype.char in "fd") else _as_numpy(a) for a in arrays]
    except (TypeError, ValueError):  # not real numbers, or not an array: name the argument
        err = _errors.conversion_error(_described(uf, xpf), args)
        if err is None:
            raise
        raise err from None
    try:
        out = _aligned_call(uf, arrays) if bridge.aligned else gufunc_call(uf, *arrays)
    except ValueError as err:
        raise _shape_error(uf, xpf, arrays, err) from None
    if type(out) is tuple:
        return tuple(bridge.back(o, like) for o in out)
    return bridge.back(out, like)


# (gufunc, input dtypes) -> (input cores, output cores, output dtypes)
_LAYOUTS = {}


def _aligned_call(uf, arrays):
    """``uf(*arrays)`` into outputs allocated on a 64-byte boundary (the
    dtypes NumPy's own loop selection gives, Python numbers being weak)."""
    key = (uf, *(type(a) if type(a) in _PY_NUMBERS else a.dtype for a in arrays))
    layout = _LAYOUTS.get(key)
    if layout is None:
        ins, outs = _registry.core_shapes(uf.signature)
        dtypes = uf.resolve_dtypes(key[1:] + (None,) * uf.nout)[uf.nin :]
        layout = _LAYOUTS[key] = (ins, outs, dtypes)
    ins, outs, dtypes = layout
    batch = np.broadcast_shapes(
        *(np.shape(a)[: np.ndim(a) - len(core)] for a, core in zip(arrays, ins) if type(a) not in _PY_NUMBERS)
    )
    buffers = tuple(_aligned_empty((*batch, *core), dt) for core, dt in zip(outs, dtypes))
    token = _set_err(_EXTOBJ)
    try:
        uf(*arrays, out=buffers)
    finally:
        _reset_err(token)
    return buffers if uf.nout > 1 else buffers[0]


def _aligned_empty(shape, dtype):
    dtype = np.dtype(dtype)
    n = int(np.prod(shape, dtype=np.int64)) * dtype.itemsize
    raw = np.empty(n + 64, np.uint8)
    start = (-raw.ctypes.data) % 64
    return raw[start : start + n].view(dtype).reshape(shape)
