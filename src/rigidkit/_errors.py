"""Every error a public function raises, in one place and one form:
``func: name must have shape (..., 4); got (3,)``, naming the public
function and its argument as documented.

- Operands: :func:`shape_error` and :func:`conversion_error` say which
  argument has the wrong core shape, whose batch shapes do not broadcast, or
  which one is not an array of real numbers, given the public name and the
  operands of the gufunc (:func:`rigidkit._registry.describe`).
  :mod:`rigidkit._dispatch` calls them only after NumPy refused a call (the
  fast path pays nothing), and before a Dask or Array API call (those
  backends would not say it, or not in these words).  Functions without a gufunc of their own call
  :func:`as_array` and :func:`require_operands` for the same messages.
- Options: one validator per kind, used by every function that takes it:
  :func:`rigidkit._policy.tolerance` (``tol``, with its default),
  :func:`flag` (``degrees``, ``return_status``, ...), :func:`count`
  (integers such as ``chain_cost``'s ``k``).
- Invalid elements: a kernel's "invalid element" signal becomes a
  ``ValueError`` that names the problem (:func:`raise_invalid` with the
  ``check_*`` reasons; :meth:`rigidkit._registry.Row.invalid` picks them
  from a function's operand kinds).  This runs only after a call failed, so it may be
  slow: it re-examines the inputs with NumPy to find the first bad element
  and why.

Every error is raised without the internal exception it replaces as its
context (no "During handling of the above exception" in the traceback).
"""

from __future__ import annotations

import numbers
import operator

import numpy as np

from . import _policy
from ._kernels import _gufuncs as _gu
from ._kernels._gufuncs import FLOAT32_OVERFLOW  # doubles at or above it round to inf in float32 (numerics.hpp)
from ._kernels._gufuncs import ROTATION_ENTRY_BOUND  # the rotation test's bound on |R_ij| (matrix.hpp)

# --------------------------------------------------------------------------
# Options.
# --------------------------------------------------------------------------


def flag(func, name, value):
    """``value`` as a bool, or a TypeError: a flag such as ``degrees`` is
    True or False (a NumPy bool included), never a string or a number that
    Python would read as true (``degrees="False"`` is a TypeError, not a
    turn in degrees)."""
    if isinstance(value, bool | np.bool_):
        return bool(value)
    raise TypeError(f"{func}: {name} must be True or False; got {value!r}")


def count(func, name, value, minimum):
    """``value`` as an int >= ``minimum``, or a named error: an integer (a
    NumPy integer included; not a bool, not a float such as 2.7)."""
    if isinstance(value, bool | np.bool_):
        raise TypeError(f"{func}: {name} must be an integer; got {value!r}")
    try:
        n = operator.index(value)
    except TypeError:
        raise TypeError(f"{func}: {name} must be an integer; got {value!r}") from None
    if n < minimum:
        raise ValueError(f"{func}: {name} must be >= {minimum}; got {n}")
    return n


# --------------------------------------------------------------------------
# Operands: core shapes, broadcasting, dtypes.
# --------------------------------------------------------------------------

def _want(core):
    return "(" + ", ".join(["...", *map(str, core)]) + ")"


def _shape(a):
    """The shape of an operand as a tuple (Dask's unknown lengths are NaN)."""
    shape = getattr(a, "shape", None)
    if shape is None:
        return () if type(a) in (float, int) else np.shape(a)
    return shape if type(shape) is tuple else tuple(shape)


def _known(d):
    return isinstance(d, numbers.Integral)


def _broadcast(s, t):
    """Whether two batch shapes broadcast (an unknown length fits any)."""
    return all(a == b or a == 1 or b == 1 or not _known(a) or not _known(b) for a, b in zip(reversed(s), reversed(t)))


def _hint(func, names, shapes, bad):
    """A hint for a common swap of arguments, or ""."""
    if names[bad] == "axis" and "angle" in names:
        angle = shapes[names.index("angle")]
        if angle and angle[-1] == 3:
            args = ", ".join(n for n in names if n is not None)
            return f" (the angle comes first, as in R(θ, r): {func}({args}))"
    return ""


def check_operands(func, operands):
    """The ValueError for operands whose shapes do not fit, or None.

    ``operands`` are ``(name, array, core shape)``: each array must end in
    its core shape, ``name must have shape (..., 3); got (4,)``, and the
    batch shapes in front must broadcast, ``batch shapes (2,) and (3,) do
    not broadcast``."""
    shapes = [_shape(a) for _, a, _ in operands]
    batches = []
    for i, ((name, _, core), shape) in enumerate(zip(operands, shapes)):
        k = len(shape) - len(core)
        if k < 0 or shape[k:] != tuple(core):
            names = [n for n, _, _ in operands]
            hint = _hint(func, names, shapes, i)
            return ValueError(f"{func}: {name} must have shape {_want(core)}; got {shape}{hint}")
        if k:
            batches.append((i, shape[:k]))
    if len({b for _, b in batches}) <= 1:  # the common case: one batch shape (or none)
        return None
    names = [n for n, _, _ in operands]
    batches = [(names[i], shapes[i], b) for i, b in batches]
    for j in range(len(batches)):
        for i in range(j):
            (ni, si, bi), (nj, sj, bj) = batches[i], batches[j]
            if not _broadcast(bi, bj):
                return ValueError(
                    f"{func}: batch shapes {bi} and {bj} do not broadcast ({ni} has shape {si}, {nj} has shape {sj})"
                )
    return None


def shape_error(described, args, err=None):
    """The error for a call of a gufunc, ``described`` as ``(public name,
    operands)`` (:func:`rigidkit._registry.describe`), that NumPy refused
    with ``err`` (its own text names the gufunc and its signature): ours, if
    the shapes explain it, else ``err`` itself.  With ``err`` None (a check
    before a Dask or Array API call), None if the shapes fit."""
    func, operands = described
    named = [(name, a, core) for (name, core), a in zip(operands, args) if name is not None]
    found = check_operands(func, named)
    return found if found is not None else err


def before_call_error(described, args):
    """For Dask and Array API input, checked before the call (the backend
    would fail in its own words, or not at all): the error for an operand of
    the gufunc ``described`` that is not real numbers or whose shape does
    not fit, or None."""
    func, operands = described
    for (name, _), a in zip(operands, args):
        if name is not None and not _real_dtype(a):
            return _dtype_error(func, name, a.dtype)
    return shape_error(described, args)


def _real_dtype(a):
    """Whether ``a`` (a NumPy, Dask or Array API array, or a Python number)
    holds real numbers: floating point, integers or booleans."""
    dtype = getattr(a, "dtype", None)
    if dtype is None:
        return not isinstance(a, complex)
    if isinstance(dtype, np.dtype):  # NumPy, Dask, JAX
        return dtype.kind in "fbiu"
    if _policy.is_foreign(a):  # an Array API dtype (torch, array_api_strict): ask its namespace
        return _policy.namespace(a).isdtype(dtype, ("real floating", "integral", "bool"))
    try:
        return np.dtype(dtype).kind in "fbiu"
    except TypeError:
        return False


def _dtype_error(func, name, dtype):
    return TypeError(
        f"{func}: {name} must be real numbers (rigidkit works on real floating-point numbers); got dtype {dtype}"
    )


def conversion_error(described, args):
    """The error for an operand of the gufunc ``described`` that is not an
    array of real numbers (a TypeError, e.g. complex or strings) or not an
    array at all (a ValueError, e.g. a ragged list), naming the argument."""
    func, operands = described
    for (name, _), a in zip(operands, args):
        err = _conversion(func, name, a)
        if err is not None:
            return err
    return None


def _conversion(func, name, a):
    try:
        arr = np.asarray(a)
    except (TypeError, ValueError) as e:
        return ValueError(f"{func}: {name} must be an array of real numbers; NumPy cannot read it as one ({e})")
    if arr.dtype.kind not in "fbiu":
        return _dtype_error(func, name, arr.dtype)
    return None


def as_array(func, name, a):
    """``a`` as a floating-point array of its own namespace (as
    :func:`rigidkit._policy.asarray_float`), or the named error."""
    if type(a) is np.ndarray and a.dtype.char in "fd":  # the common case, first
        return a
    dask = _policy.is_dask(a)
    if dask or _policy.is_foreign(a):
        if not _real_dtype(a):
            raise _dtype_error(func, name, a.dtype)
        return a if dask else _policy.asarray_float(a)  # Dask stays lazy, as the gufuncs take it
    err = _conversion(func, name, a)
    if err is not None:
        raise err
    return _policy.asarray_float(a, np, func, name)  # longdouble beyond float64: a named error


def require_operands(func, *operands):
    """Raise :func:`check_operands`'s error, if any."""
    err = check_operands(func, operands)
    if err is not None:
        raise err


# --------------------------------------------------------------------------
# Invalid elements.
# --------------------------------------------------------------------------


def _first(mask):
    """Batch index of the first True in ``mask``, as a tuple (``()`` for 0-d)."""
    mask = np.asarray(mask)
    if mask.ndim == 0:
        return () if mask else None
    idx = np.argwhere(mask)
    return tuple(int(i) for i in idx[0]) if idx.size else None


def _at(index):
    return "" if index == () else f" at batch index {index}"


def _nonfinite(func, name, a, core_ndim):
    a = np.asarray(a)
    if a.dtype.kind not in "fc":
        return None
    axes = tuple(range(a.ndim - core_ndim, a.ndim))
    bad = ~np.isfinite(a).all(axis=axes) if core_ndim else ~np.isfinite(a)
    index = _first(bad)
    if index is None:
        return None
    return ValueError(f"{func}: {name} contains NaN or inf{_at(index)}")


def _zero(func, name, a, what):
    a = np.asarray(a)
    index = _first((a == 0).all(axis=-1))
    if index is None:
        return None
    return ValueError(f"{func}: {name} is the zero {what}{_at(index)}, which has no direction")


def check_quat(func, name, q):
    return _nonfinite(func, name, q, 1) or _zero(func, name, q, "quaternion")


def check_finite(func, name, a, core_ndim):
    return _nonfinite(func, name, a, core_ndim)


def check_rotation(func, name, R, tol):
    """The reason ``R`` fails the library's rotation test (is_rotation in
    _kernels/matrix.hpp: entries within the bound, orthonormal to within
    ``tol``, det > 0), or None."""
    err = _nonfinite(func, name, R, 2)
    if err is not None:
        return err
    R = np.asarray(R)
    with np.errstate(all="ignore"):  # RᵀR of a huge matrix overflows: no warning for that
        dev = _gu.rotation_deviation(R.astype(_policy.float_dtype_for(R.dtype), copy=False))
    orth, det = dev[..., 0], dev[..., 1]
    index = _first(~(orth <= tol))
    if index is not None and np.isinf(orth[index]):  # the deviation gufunc's mark for entries beyond the bound
        big = float(np.abs(R[index]).max())
        return ValueError(
            f"{func}: {name} is not a rotation matrix{_at(index)}: it has an entry of magnitude {big:.3g}, "
            f"more than {ROTATION_ENTRY_BOUND:g} (a rotation's entries are at most 1; project_to_rotation "
            "gives the nearest rotation)"
        )
    if index is not None:
        return ValueError(
            f"{func}: {name} is not a rotation matrix{_at(index)}: max |RᵀR − I| = "
            f"{float(orth[index]):.3g} exceeds the tolerance {float(tol):.3g} "
            "(project_to_rotation gives the nearest rotation)"
        )
    index = _first(~(det > 0))
    if index is not None:
        return ValueError(
            f"{func}: {name} is not a rotation matrix{_at(index)}: det = {float(det[index]):.6g} "
            "(a reflection: rotations have det = +1)"
        )
    return None


def zero_axis(func, angle, axis):
    """The reason for a zero-length axis with a non-zero angle, or None."""
    angle, axis = np.broadcast_arrays(np.asarray(angle)[..., None], np.asarray(axis))
    index = _first((axis == 0).all(axis=-1) & (angle[..., 0] != 0))
    if index is None:
        return None
    return ValueError(f"{func}: the axis has zero length but the angle is not zero{_at(index)}")


def inverse_overflows(func, name, q):
    """The reason 1/|q| overflows for a tiny q, or None."""
    q = np.asarray(q)
    q = q.astype(_policy.float_dtype_for(q.dtype), copy=False)
    m = np.abs(q).max(axis=-1)
    index = _first((m > 0) & (m < 1 / np.finfo(q.dtype).max))
    if index is None:
        return None
    return ValueError(f"{func}: {name} is so small that its inverse overflows{_at(index)}")


def raise_invalid(func, *reasons):
    """Raise the first reason found.  Every element a kernel rejects has a
    reason among those its public function passes here; none found is a bug
    in rigidkit, reported as such rather than as a statement about the input.
    A reason may be a callable returning one (evaluated only if no earlier
    reason was found: the costlier checks, such as the overflow checks)."""
    for r in reasons:
        if callable(r):
            r = r()
        if r is not None:
            raise r from None  # the private InvalidInput is not the user's concern
    raise RuntimeError(
        f"{func}: internal error: an element was found invalid for a reason {func} does not name "
        "(a bug in rigidkit: please report this input)"
    )


def _result_dtype(args):
    """The dtype a call on ``args`` computes and returns in (Python numbers weak)."""
    arrays = [a if type(a) in (float, int) else np.asarray(a) for a in args]
    return np.dtype(_policy.float_dtype_for(np.result_type(*arrays)))


def _wide(a):
    return np.float64(a) if type(a) in (float, int) else np.asarray(a).astype(np.float64)


def _unit(x, core_ndim):
    """x = y·2^e element by element (exact): max|y| ∈ [1/2, 1) over the core,
    e an integer array of the batch shape (0 for a zero element)."""
    m = np.abs(x).max(axis=tuple(range(x.ndim - core_ndim, x.ndim))) if core_ndim else np.abs(x)
    _, e = np.frexp(m)
    return np.ldexp(x, e.reshape(e.shape + (1,) * core_ndim) * -1), e


def beyond_dtype(x, dtype):
    """Whether the non-negative float64 ``x`` is not finite once stored in
    ``dtype``: above float64's largest number, or for float32 at or above
    2^128 − 2^103, from which round-to-nearest gives inf (the kernels' one
    threshold, kFloat32Overflow in numerics.hpp, exported as FLOAT32_OVERFLOW)."""
    if np.dtype(dtype) == np.float32:
        return x >= FLOAT32_OVERFLOW
    return x > np.finfo(np.float64).max


def _beyond(y, e, dtype, core_ndim):
    """Whether y·2^e exceeds ``big`` somewhere in an element's core (exact:
    ldexp rounds nothing until it overflows to inf)."""
    m = np.abs(y).max(axis=tuple(range(y.ndim - core_ndim, y.ndim))) if core_ndim else np.abs(y)
    with np.errstate(over="ignore"):
        return beyond_dtype(np.ldexp(m, e), dtype)


def slerp_angle_overflows(func, q0, q1, t):
    """The reason slerp's angle t·θ (θ the angle between q0 and q1 along the
    shorter arc) is beyond the dtype of the call, or None.  θ is computed in
    float64 from the unit-scaled quaternions, where nothing overflows, and
    t·θ is compared with the dtype's largest number."""
    dtype = _result_dtype((q0, q1, t))
    with np.errstate(all="ignore"):  # rejected elements (NaN, zero) are other reasons
        a, _ = _unit(_wide(q0), 1)
        b, _ = _unit(_wide(q1), 1)
        a = a / np.sqrt((a * a).sum(axis=-1, keepdims=True))
        b = b / np.sqrt((b * b).sum(axis=-1, keepdims=True))
        dot = np.abs((a * b).sum(axis=-1))
        sin_half = np.sqrt(np.maximum(1 - dot * dot, 0.0))
        theta = 2 * np.arctan2(sin_half, dot)  # in [0, π]
        big = beyond_dtype(np.abs(_wide(t)) * theta, dtype)
    index = _first(big)
    if index is None:
        return None
    return ValueError(
        f"{func}: t·θ, the angle to turn through, overflows {dtype.name}{_at(index)} "
        "(|t| times the angle between q0 and q1 is beyond the largest finite number)"
    )


def _overflow_error(func, dtype, over):
    index = _first(over)
    if index is None:
        return None
    return ValueError(f"{func}: the result overflows {dtype.name}{_at(index)}")


def product_overflows(func, args, M, X):
    """The reason M X (M of shape (..., m, k), X of shape (..., k) or
    (..., k, n)) overflows the dtype of a call on ``args``, or None.

    The kernels compute the correctly scaled result of every finite input
    (issue 10), so a valid element whose result does not fit the dtype is
    one whose exact result is beyond its largest finite number; this checks
    that before saying so.  M and X are brought to unit scale by powers of
    two (exact), multiplied in float64, where nothing can overflow, and the
    product compared with the largest number of the dtype at the exponent
    2^(e_M + e_X) (exact).  The callers' M and X are the operation as a
    product: e.g. T_top · (p, 1) for transform_apply, R(q) v for quat_apply."""
    dtype = _result_dtype(args)
    M, X = _wide(M), _wide(X)
    vector = X.ndim == M.ndim - 1
    yM, eM = _unit(M, 2)
    yX, eX = _unit(X, 1 if vector else 2)
    with np.errstate(all="ignore"):  # a rejected element's NaN: no warning for it
        Y = np.matmul(yM, yX[..., None])[..., 0] if vector else np.matmul(yM, yX)
    return _overflow_error(func, dtype, _beyond(Y, eM + eX, dtype, 1 if vector else 2))


def linear_overflows(func, uf, args, i, core_ndim, part=None, out_ndim=1):
    """The reason ``uf(*args)`` overflows its dtype, or None, for a result
    (or the ``part`` of it) linear in ``args[i]`` (with ``core_ndim`` core
    dimensions) whose other factors are bounded (a unit quaternion's
    rotation, V⁻¹ of transform_log): as product_overflows, by evaluating
    ``uf`` in float64 on ``args[i]`` brought to unit scale, where nothing
    overflows, and comparing its result with the dtype's largest number at
    ``args[i]``'s exponent."""
    dtype = _result_dtype(args)
    wide = [_wide(a) for a in args]
    wide[i], e = _unit(wide[i], core_ndim)
    try:
        with np.errstate(all="ignore"):
            out = uf(*wide)
    except ValueError:  # rejected for another reason even at unit scale: not an overflow
        return None
    out = np.asarray(out if part is None else part(out))
    return _overflow_error(func, dtype, _beyond(out, e, dtype, out_ndim))


def negative_component(func, name, a, k, label):
    """The reason ``a[..., k]`` (called ``label``) is negative, or None."""
    a = np.asarray(a)
    index = _first(a[..., k] < 0)
    if index is None:
        return None
    return ValueError(f"{func}: {label} must be >= 0; {name}[..., {k}] = {float(a[index + (k,)]):.6g}{_at(index)}")


def norm_overflows(func, name, a, n, label):
    """The reason the norm of ``a[..., :n]`` (called ``label``) is too large
    for the dtype of the result, or None."""
    a = np.asarray(a)
    a = a.astype(_policy.float_dtype_for(a.dtype), copy=False)
    with np.errstate(all="ignore"):  # the norm overflows float64 itself: inf, no warning
        norm = np.hypot.reduce(a[..., :n].astype(np.float64), axis=-1)
    index = _first(beyond_dtype(norm, a.dtype))
    if index is None:
        return None
    return ValueError(f"{func}: {name} is so large that {label} overflows{_at(index)}")


# Pieces of transforms for the overflow reasons (error path only).
def top_rows(T):
    return np.asarray(T)[..., :3, :]


def rotation_block(T):
    return np.asarray(T)[..., :3, :3]


def translation(T):
    return np.asarray(T)[..., :3, 3]


def homogeneous(T):
    """T with its last row (0, 0, 0, 1), as the kernels read it."""
    T = np.array(T, dtype=np.float64)
    T[..., 3, :] = (0.0, 0.0, 0.0, 1.0)
    return T


def homogeneous_point(p):
    p = np.asarray(p, dtype=np.float64)
    return np.concatenate([p, np.ones((*p.shape[:-1], 1))], axis=-1)


def with_translation(T, p):
    """T (float64) with the translation p (batch shapes broadcast)."""
    T = np.asarray(T, dtype=np.float64)
    shape = np.broadcast_shapes(T.shape[:-2], p.shape[:-1])
    T = np.broadcast_to(T, (*shape, 4, 4)).copy()
    T[..., :3, 3] = p
    return T


def with_twist_omega(xi):
    """v ↦ transform_exp((ω, v)) for the ω of xi, in float64."""
    omega = np.asarray(xi, dtype=np.float64)[..., :3]
    return lambda v: _gu.transform_exp(np.concatenate(np.broadcast_arrays(omega, v), axis=-1))


def check_transform(func, name, T, tol):
    """The reason ``T`` fails the library's transform test (finite, last row
    (0, 0, 0, 1) within ``tol``, rotation block a rotation within ``tol``),
    or None."""
    err = _nonfinite(func, name, T, 2)
    if err is not None:
        return err
    T = np.asarray(T)
    T = T.astype(_policy.float_dtype_for(T.dtype), copy=False)
    row = np.abs(T[..., 3, :] - np.array([0.0, 0.0, 0.0, 1.0], T.dtype)).max(axis=-1)
    index = _first(~(row <= tol))
    if index is not None:
        return ValueError(
            f"{func}: {name} is not a homogeneous transform{_at(index)}: its last row "
            f"{T[index + (3,)].tolist()} differs from (0, 0, 0, 1) by {float(row[index]):.3g}, "
            f"more than the tolerance {float(tol):.3g}"
        )
    return check_rotation(func, f"the rotation block {name}[..., :3, :3]", T[..., :3, :3], tol)


# issue 14 (mrp): the reasons of shadow_mrp_from_quat and quat_pow


def shadow_mrp_unbounded(func, q):
    """The reason the shadow MRP −(1 + η) ε/|ε|² of the canonical unit q is
    not finite in the call's dtype, or None: at the identity (ε = 0, the
    shadow set of a rotation by 0 or 2π is at infinity), or where its norm
    (1 + η)/|ε| is beyond the dtype (computed in float64 on q scaled to unit
    size by a power of two, where nothing else overflows)."""
    dtype = _result_dtype((q,))
    with np.errstate(all="ignore"):  # rejected elements (NaN, zero) are other reasons
        y, _ = _unit(_wide(q), 1)
        y = y / np.sqrt((y * y).sum(axis=-1, keepdims=True))
        e, _ = _unit(y[..., 1:], 1)  # |ε| at unit scale: a subnormal ε has no square
        m = np.abs(y[..., 1:]).max(axis=-1)
        eps = m * (np.sqrt((e * e).sum(axis=-1)) / np.where(m > 0, np.abs(e).max(axis=-1), 1.0))
        zero = m == 0
        over = beyond_dtype((1.0 + np.abs(y[..., 0])) / eps, dtype) & ~zero
    index = _first(zero)
    if index is not None:
        return ValueError(
            f"{func}: q_AB{_at(index)} is the identity: the shadow set of a rotation by 0 (or 2π) is at infinity "
            "(use mrp_from_quat, whose set is 0 there)"
        )
    index = _first(over)
    if index is None:
        return None
    return ValueError(
        f"{func}: the shadow MRP of q_AB{_at(index)} overflows {dtype.name} "
        "(its norm (1 + w)/|(x, y, z)| of the unit quaternion is beyond the largest finite number)"
    )


def pow_angle_overflows(func, q, t):
    """The reason quat_pow's half angle t·θ/2 is beyond float64, or None."""
    with np.errstate(all="ignore"):
        y, _ = _unit(_wide(q), 1)
        y = y / np.sqrt((y * y).sum(axis=-1, keepdims=True))
        half = np.arctan2(np.sqrt((y[..., 1:] ** 2).sum(axis=-1)), np.abs(y[..., 0]))  # θ/2 ∈ [0, π/2]
        big = ~np.isfinite(np.abs(_wide(t)) * half) & np.isfinite(_wide(t))
    index = _first(big)
    if index is None:
        return None
    return ValueError(
        f"{func}: t·θ, the angle to turn through, overflows{_at(index)} "
        "(|t| times the angle of q is beyond the largest finite number)"
    )
