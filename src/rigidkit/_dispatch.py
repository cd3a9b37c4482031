"""Route every public call to the compiled gufunc or to the Array API code.

- NumPy arrays, and whatever NumPy converts (scalars, lists), go to the
  gufuncs in :mod:`rigidkit._kernels._gufuncs`.  float32 and float64 keep their
  dtype; integers and booleans become float64, float16 becomes float32.
- Dask arrays go to the same gufuncs: Dask's ``__array_ufunc__`` applies a
  gufunc chunk by chunk, lazily (the core dimensions must be one chunk each).
- Any other Array API array (torch, JAX, CuPy, array_api_strict) goes to the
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

import re

import numpy as np

from . import _errors, _policy, _registry

__all__ = ["InvalidInput", "gufunc_call", "call"]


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


_ndarray = np.ndarray
# Python numbers go straight to the gufunc (NumPy reads a float as float64, an
# int as int64, which its type resolution casts to float64).  Lists take the
# slow path: a list of bools would otherwise select the float32 loop.
_PY_NUMBERS = (float, int)
# NumPy's float64 and float32 scalars (what a gufunc returns for a 0-d
# result) also go straight to the gufunc, which reads them in their dtype.
_FAST_SCALARS = (float, int, np.float64, np.float32)


def _as_numpy(a):
    if isinstance(a, np.ndarray | np.generic):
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
    return _errors.shape_error(_registry.describe(uf, xpf), args, err)


def _check_before(uf, xpf, args):
    """For Dask and Array API input, which would fail with their own words
    or not at all: the shapes are checked before the call."""
    err = _errors.before_call_error(_registry.describe(uf, xpf), args)
    if err is not None:
        raise err


def _call_slow(uf, xpf, args):
    foreign = None
    dask = False
    for a in args:
        if isinstance(a, np.ndarray | np.generic | list | tuple) or type(a) in _PY_NUMBERS:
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
        err = _errors.conversion_error(_registry.describe(uf, xpf), args)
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
        elif not isinstance(a, float | int):
            a = _as_numpy(a)
        fixed.append(a)
    dtype = np.result_type(*fixed)
    # Dask turns Python numbers into 0-d float64 arrays, which would select
    # the float64 loop for float32 data: give them the data's dtype.
    fixed = [np.asarray(a, dtype=dtype) if isinstance(a, float | int) else a for a in fixed]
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
    in all operands: apply_gufunc requires it, and NumPy operands (one chunk)
    or differently chunked Dask arrays would not have it."""
    core_ndims = [0 if not c else c.count(",") + 1 for c in re.findall(r"\(([^)]*)\)", signature.split("->")[0])]
    arrays, indices, letters = [], [], iter("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ")
    shared = {}
    for a, nc in zip(args, core_ndims):
        if isinstance(a, float | int) or np.ndim(a) == 0:
            arrays.append(None)
            continue
        a = da.asarray(a)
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
        return args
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
