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
    """Raise the first reason found, or a generic error if none names it."""
    for r in reasons:
        if r is not None:
            raise r
    raise ValueError(f"{func}: invalid input (a kernel rejected an element)")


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
