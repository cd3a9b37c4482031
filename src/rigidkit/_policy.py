"""The policies every layer shares, each written once: the dtype rigidkit
computes in, the default tolerance of the rotation test, and which library
an array belongs to.

- **dtype**: float32 and float64 are kept; float16 is computed in float32;
  integers, booleans and longdouble in float64 (:func:`float_dtype_for`,
  :func:`compute_char`; :func:`cast_float` and :func:`asarray_float` apply
  it to arrays).  Anything else (complex, strings, objects) is a TypeError.
- **tolerance**: the default of every ``tol`` is sqrt(eps) of the dtype the
  call computes in (:func:`rotation_tolerance`, :func:`tolerance`); a
  ``tol`` given is one finite real number >= 0, for the whole call.
- **backend**: NumPy arrays (and what NumPy converts) go to the gufuncs,
  Dask arrays too (:func:`is_dask`), any other Array API array to ``_xp``
  (:func:`is_foreign`, :func:`namespace`); :func:`copy_array` and
  :func:`concat_arrays` work on all three.

This module imports nothing of rigidkit: every other module may import it.

Examples
--------
>>> import numpy as np
>>> from rigidkit import _policy
>>> _policy.float_dtype_for(np.dtype(np.int32)), _policy.float_dtype_for(np.dtype(np.float16))
(<class 'numpy.float64'>, <class 'numpy.float32'>)
>>> _policy.tolerance("f", np.zeros(3, np.float32), None) == _policy.rotation_tolerance(np.float32)
True
"""

from __future__ import annotations

import math
import numbers

import numpy as np

__all__ = [
    "float_dtype_for",
    "compute_char",
    "cast_float",
    "asarray_float",
    "rotation_tolerance",
    "tolerance",
    "check_tolerance",
    "default_tolerance",
    "is_dask",
    "is_dask_namespace",
    "whole_core",
    "dask_blocks",
    "compat_namespace",
    "is_foreign",
    "namespace",
    "copy_array",
    "concat_arrays",
    "dtype_namespace",
    "is_foreign_dtype",
    "is_traced",
    "concrete_all",
]

# --------------------------------------------------------------------------
# dtype.
# --------------------------------------------------------------------------


def float_dtype_for(dtype):
    """The dtype rigidkit computes in for input of ``dtype``."""
    if dtype.kind == "f":
        return np.float32 if dtype.itemsize <= 4 else np.float64
    if dtype.kind in "biu":
        return np.float64
    raise TypeError(
        f"rigidkit works on real floating-point numbers; got an array of dtype {dtype}"
    )


def compute_char(a):
    """"f" if ``a`` is computed as float32 (float32 or float16 data), else "d"
    (float64, integers, Python numbers and lists)."""
    dtype = getattr(a, "dtype", None)
    char = getattr(dtype, "char", None)
    if char is None and dtype is not None:  # Array API dtypes (torch, array_api_strict) have no char
        char = "f" if str(dtype).endswith(("float32", "float16")) else "d"
    return "f" if char in ("f", "e") else "d"


def cast_float(arr, where="rigidkit", name=None):
    """A NumPy array in the dtype rigidkit computes in (float16 to float32;
    integers, booleans and longdouble to float64), or a ValueError where a
    finite longdouble is beyond float64's range (rather than an inf and a
    RuntimeWarning)."""
    dtype = float_dtype_for(arr.dtype)
    if arr.dtype.kind != "f" or arr.dtype.itemsize <= np.dtype(dtype).itemsize:
        return arr.astype(dtype)
    with np.errstate(over="ignore"):
        out = arr.astype(dtype)
    if not (np.isfinite(out) | ~np.isfinite(arr)).all():
        what = f"{name} has" if name else "the input has"
        raise ValueError(f"{where}: {what} {arr.dtype} values beyond the range of {np.dtype(dtype)}, which rigidkit computes in")
    return out


def asarray_float(a, xp=None, where="rigidkit", name=None):
    """``a`` as a floating-point array of its own namespace: float32 and
    float64 kept, integers and booleans to float64 (longdouble too: see
    cast_float)."""
    xp = namespace(a) if xp is None else xp
    if xp is np:
        arr = np.asarray(a)
        if arr.dtype.char not in "fd":
            arr = cast_float(arr, where, name)
        return arr
    # An array of xp already is one, and a torch tensor that requires grad
    # is kept as it is (torch.asarray warns about its requires_grad default):
    # only other input is converted.
    keep = _NAMESPACES.get(type(a)) is xp or getattr(a, "requires_grad", False)
    arr = a if keep else xp.asarray(a)
    if not xp.isdtype(arr.dtype, "real floating"):
        if xp.isdtype(arr.dtype, ("integral", "bool")):
            arr = xp.astype(arr, xp.float64)
        else:
            raise TypeError(f"rigidkit works on real floating-point numbers; got dtype {arr.dtype}")
    return arr


# --------------------------------------------------------------------------
# Tolerance.
# --------------------------------------------------------------------------


def rotation_tolerance(dtype=np.float64):
    """sqrt(eps) of ``dtype`` (float64 for a dtype that is not floating point):
    the rule behind :func:`rigidkit.rotation_tolerance`."""
    if is_foreign_dtype(dtype):  # torch, array_api_strict, ...: by name, as compute_char
        name = str(dtype)
        return _DEFAULT_TOL["f" if name.endswith(("float32", "float16")) else "d"]
    dtype = np.dtype(dtype)
    if dtype.kind != "f":
        dtype = np.dtype(np.float64)
    return math.sqrt(float(np.finfo(dtype).eps))


# By the dtype computed in (float16 input is computed in float32).
_DEFAULT_TOL = {"d": math.sqrt(float(np.finfo(np.float64).eps)), "f": math.sqrt(float(np.finfo(np.float32).eps))}


def default_tolerance(a):
    """The default tolerance for data ``a``: that of the dtype it is computed in."""
    # The common case first (a float64 or float32 ndarray): this is on the
    # path of every single-matrix call.
    t = _DEFAULT_TOL.get(getattr(getattr(a, "dtype", None), "char", None))
    return t if t is not None else _DEFAULT_TOL[compute_char(a)]


def tolerance(func, a, tol):
    """``tol`` validated (one finite real number >= 0), or the default
    tolerance of ``a``'s dtype (float64 for non-arrays).

    A tolerance is a scalar for the whole call, so that a batch's answer
    never depends on how it is split.  A Python float keeps the data's dtype
    (NumPy treats it as a "weak" scalar), so the kernels and
    :func:`rigidkit.is_rotation` compare with the same rounded value."""
    if tol is None:
        t = _DEFAULT_TOL.get(getattr(getattr(a, "dtype", None), "char", None))
        return t if t is not None else _DEFAULT_TOL[compute_char(a)]
    return check_tolerance(func, tol)


def check_tolerance(func, tol):
    """``tol`` as a Python float, or a named error: one real number, finite
    and >= 0 (see :func:`tolerance`)."""
    if type(tol) is float and 0.0 <= tol < math.inf:  # the common case, first
        return tol
    scalar = isinstance(tol, numbers.Real) or (isinstance(tol, np.ndarray | np.generic) and tol.ndim == 0)
    if not scalar or isinstance(tol, bool | np.bool_) or np.asarray(tol).dtype.kind not in "fiu":
        raise TypeError(f"{func}: tol must be one real number (a scalar, for the whole call); got {tol!r}")
    value = float(tol)
    if not (math.isfinite(value) and value >= 0):
        raise ValueError(f"{func}: tol must be finite and >= 0; got {value!r}")
    return value


# --------------------------------------------------------------------------
# Backend.
# --------------------------------------------------------------------------


def is_dask(a):
    """Whether ``a`` is a Dask array (without importing Dask)."""
    return type(a).__module__.partition(".")[0] == "dask"


def is_dask_namespace(xp):
    """Whether ``xp`` is Dask's Array API namespace (array-api-compat's)."""
    return getattr(xp, "__name__", "").startswith(("dask.", "array_api_compat.dask"))


def whole_core(a, core_ndim):
    """The Dask array ``a`` with its last ``core_ndim`` axes in one chunk
    each.  A core axis of rigidkit is at most 6 long (a twist), so this
    costs at most a factor 6 in a chunk's size, and an operation that
    splits one (a stack of columns, a reordering of a quaternion) does not
    make the next call fail."""
    if core_ndim == 0:
        return a
    axes = range(a.ndim - core_ndim, a.ndim)
    if all(len(a.chunks[i]) == 1 for i in axes):
        return a
    return a.rechunk({i: -1 for i in axes})


def dask_blocks(func, signature, *arrays, output_dtypes, output_sizes=None):
    """``func`` applied to Dask arrays lazily, block by block, each block a
    NumPy array with whole core axes (``signature`` in NumPy's gufunc
    notation with named dimensions, e.g. ``"(i,j)->(i,j)"``).  For the
    functions whose NumPy form needs a whole core block at once (an SVD, a
    search in the key times) and for which Dask has no lazy form; NumPy
    operands join as one block, and errors are raised when the graph runs."""
    import re

    import dask.array as da

    cores = [0 if not c else c.count(",") + 1 for c in re.findall(r"\(([^)]*)\)", signature.split("->")[0])]
    fixed = [whole_core(da.asarray(a), nc) for a, nc in zip(arrays, cores)]
    return da.apply_gufunc(func, signature, *fixed, output_dtypes=output_dtypes, output_sizes=output_sizes)


# The namespace of an array is a property of its type: it is looked up once
# per type (array-api-compat's lookup costs tens of microseconds a call, and
# cannot run inside torch.compile), then read from this dict.  None marks a
# type that is no Array API array (NumPy's own types are never stored: they
# are recognised before the lookup).
_NAMESPACES = {}
_NOT_ARRAY = object()


def _lookup_namespace(t, a):
    ns = getattr(a, "__array_namespace__", None)
    if ns is not None:
        found = ns()
    else:
        try:
            import array_api_compat
        except ImportError:
            found = None
        else:
            try:
                found = array_api_compat.array_namespace(a)
            except TypeError:
                found = None
    _NAMESPACES[t] = _NOT_ARRAY if found is None else found
    return found


def compat_namespace(a):
    """The Array API namespace of ``a``'s type (through array-api-compat for
    torch tensors, which have no ``__array_namespace__``), or None; cached
    per type."""
    t = type(a)
    found = _NAMESPACES.get(t)
    if found is None:
        return _lookup_namespace(t, a)
    return None if found is _NOT_ARRAY else found


def is_foreign(a):
    """Whether ``a`` is an array of another Array API library (torch, JAX,
    CuPy, array_api_strict, ...): neither NumPy, nor what NumPy converts,
    nor Dask."""
    if isinstance(a, (np.ndarray, np.generic, list, tuple, numbers.Number, str, bytes)) or is_dask(a):
        return False
    return compat_namespace(a) is not None


def namespace(*arrays):
    """The Array API namespace of ``arrays`` (NumPy for NumPy input): that of
    the first array that is not NumPy's, looked up once per type."""
    for a in arrays:
        if isinstance(a, (np.ndarray, np.generic, int, float, list, tuple)):
            continue
        found = _NAMESPACES.get(type(a))
        if found is not None and found is not _NOT_ARRAY:
            return found
        ns = compat_namespace(a)
        if ns is not None:
            return ns
        if not hasattr(a, "__array_namespace__"):
            try:
                import array_api_compat  # noqa: F401
            except ImportError:  # pragma: no cover - depends on what is installed
                raise TypeError(
                    f"rigidkit: arrays of type {type(a).__name__} need the array-api-compat "
                    "package (pip install 'rigidkit[array-api]')"
                ) from None
        # Not an array at all: array-api-compat's own error names the type.
        import array_api_compat

        return array_api_compat.array_namespace(a)
    return np


def copy_array(a):
    """A copy of ``a``, for NumPy, Dask and any Array API array."""
    if isinstance(a, np.ndarray):
        return a.copy()
    if type(a).__module__.partition(".")[0] == "torch":
        # clone keeps the autograd graph; asarray(copy=True) warns on
        # requires_grad in torch 2.13
        return a.clone()
    if hasattr(a, "__array_namespace__"):
        return a.__array_namespace__().asarray(a, copy=True)
    if hasattr(a, "copy"):  # Dask (which needs no array-api-compat for this)
        return a.copy()
    return namespace(a).asarray(a, copy=True)


def concat_arrays(arrays, axis):
    """``arrays`` joined along ``axis``, in their own library."""
    a = arrays[0]
    if isinstance(a, np.ndarray):
        return np.concatenate(arrays, axis=axis)
    if is_dask(a):
        import dask.array as da

        return da.concatenate(arrays, axis=axis)
    return namespace(a).concat(arrays, axis=axis)


def is_foreign_dtype(dtype):
    """Whether ``dtype`` is a dtype object of another array library (a
    ``torch.dtype``, an array_api_strict dtype), one NumPy cannot read."""
    if isinstance(dtype, np.dtype | type) or dtype is None:  # NumPy's, Python's, JAX's scalar types
        return False
    try:
        np.dtype(dtype)
    except TypeError:
        return True
    return False


def dtype_namespace(dtype=None, like=None, where="rigidkit", default=np.float64):
    """``(xp, dtype)`` for a function that makes an array from nothing
    (``quat_identity``, ``Rotation.identity``, ``random``): the namespace of
    ``like`` when given (and its dtype when ``dtype`` is None), else the
    library ``dtype`` belongs to: NumPy for NumPy dtypes (and what NumPy reads,
    JAX's ``jnp.float32`` included), ``array_api_compat.torch`` for a
    ``torch.dtype``, the library's own namespace for other Array API dtypes
    (array_api_strict's).  A dtype nobody reads is a TypeError naming ``where``."""
    if like is not None:
        xp = namespace(like) if is_foreign(like) or is_dask(like) else np
        return xp, (like.dtype if dtype is None else dtype)
    if dtype is None:
        dtype = default
    if not is_foreign_dtype(dtype):
        if type(dtype).__module__.partition(".")[0] == "jax":
            import jax.numpy as jnp  # a JAX scalar type: JAX arrays

            return jnp, dtype
        try:
            return np, np.dtype(dtype)
        except TypeError:
            raise TypeError(f"{where}: dtype must be a dtype (NumPy's or an array library's); got {dtype!r}") from None
    mod = type(dtype).__module__.partition(".")[0]
    if mod == "torch":
        try:
            import array_api_compat.torch as xp
        except ImportError:  # pragma: no cover - depends on what is installed
            raise TypeError(
                f"{where}: torch dtypes need the array-api-compat package (pip install 'rigidkit[array-api]')"
            ) from None
        return xp, dtype
    import sys

    xp = sys.modules.get(mod)
    if xp is None or not hasattr(xp, "__array_api_version__"):
        raise TypeError(f"{where}: dtype {dtype!r} belongs to no Array API library rigidkit knows; pass like=an_array")
    return xp, dtype


def is_traced(a):
    """Whether ``a`` is a JAX tracer (inside jit, vmap or grad), whose values
    cannot be read (without importing JAX)."""
    import sys

    jax = sys.modules.get("jax")
    return jax is not None and isinstance(a, jax.core.Tracer)


def concrete_all(xp, cond):
    """``all(cond)`` as a Python bool, or True where ``cond`` is traced (its
    values are unknown while JAX traces; the traced computation then yields
    NaN where the check would have failed, JAX's own policy)."""
    if xp is np:
        return bool(np.all(cond))
    if is_traced(cond):
        return True
    return bool(xp.all(cond))
