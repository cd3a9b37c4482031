"""Turn a kernel's "invalid element" signal into a ``ValueError`` that names
the problem.  This runs only after a call failed, so it may be slow: it
re-examines the inputs with NumPy to find the first bad element and why."""

from __future__ import annotations

import numpy as np

from . import _dispatch
from ._kernels import _gufuncs as _gu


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
    """The reason ``R`` fails the library's rotation test, or None."""
    err = _nonfinite(func, name, R, 2)
    if err is not None:
        return err
    R = np.asarray(R)
    with np.errstate(all="ignore"):  # RᵀR of a huge matrix overflows: no warning for that
        dev = _gu.orthonormality(R.astype(_dispatch._float_dtype_for(R.dtype), copy=False))
    orth, det = dev[..., 0], dev[..., 1]
    index = _first(~(orth <= tol))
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
    q = q.astype(_dispatch._float_dtype_for(q.dtype), copy=False)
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
            raise r
    raise RuntimeError(
        f"{func}: internal error: an element was found invalid for a reason {func} does not name "
        "(a bug in rigidkit: please report this input)"
    )


def _result_dtype(args):
    """The dtype a call on ``args`` computes and returns in (Python numbers weak)."""
    arrays = [a if type(a) in (float, int) else np.asarray(a) for a in args]
    return np.dtype(_dispatch._float_dtype_for(np.result_type(*arrays)))


def _wide(a):
    return np.float64(a) if type(a) in (float, int) else np.asarray(a).astype(np.float64)


def _unit(x, core_ndim):
    """x = y·2^e element by element (exact): max|y| ∈ [1/2, 1) over the core,
    e an integer array of the batch shape (0 for a zero element)."""
    m = np.abs(x).max(axis=tuple(range(x.ndim - core_ndim, x.ndim))) if core_ndim else np.abs(x)
    _, e = np.frexp(m)
    return np.ldexp(x, e.reshape(e.shape + (1,) * core_ndim) * -1), e


def _beyond(y, e, big, core_ndim):
    """Whether y·2^e exceeds ``big`` somewhere in an element's core (exact:
    ldexp rounds nothing until it overflows to inf)."""
    m = np.abs(y).max(axis=tuple(range(y.ndim - core_ndim, y.ndim))) if core_ndim else np.abs(y)
    with np.errstate(over="ignore"):
        return np.ldexp(m, e) > big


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
    return _overflow_error(func, dtype, _beyond(Y, eM + eX, np.finfo(dtype).max, 1 if vector else 2))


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
    return _overflow_error(func, dtype, _beyond(out, e, np.finfo(dtype).max, out_ndim))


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
    a = a.astype(_dispatch._float_dtype_for(a.dtype), copy=False)
    big = np.finfo(a.dtype).max
    with np.errstate(all="ignore"):  # the norm overflows float64 itself: inf, no warning
        norm = np.hypot.reduce(a[..., :n].astype(np.float64), axis=-1)
    index = _first(norm > big)
    if index is None:
        return None
    return ValueError(f"{func}: {name} is so large that {label} overflows{_at(index)}")


def check_transform(func, name, T, tol):
    """The reason ``T`` fails the library's transform test (finite, last row
    (0, 0, 0, 1) within ``tol``, rotation block a rotation within ``tol``),
    or None."""
    err = _nonfinite(func, name, T, 2)
    if err is not None:
        return err
    T = np.asarray(T)
    T = T.astype(_dispatch._float_dtype_for(T.dtype), copy=False)
    row = np.abs(T[..., 3, :] - np.array([0.0, 0.0, 0.0, 1.0], T.dtype)).max(axis=-1)
    index = _first(~(row <= tol))
    if index is not None:
        return ValueError(
            f"{func}: {name} is not a homogeneous transform{_at(index)}: its last row "
            f"{T[index + (3,)].tolist()} differs from (0, 0, 0, 1) by {float(row[index]):.3g}, "
            f"more than the tolerance {float(tol):.3g}"
        )
    return check_rotation(func, f"the rotation block {name}[..., :3, :3]", T[..., :3, :3], tol)
