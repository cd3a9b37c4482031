"""Poses as homogeneous transforms: building and splitting them, the
transform test, composition, inverse, the action on points, and the
exponential and logarithm of SE(3) in twist coordinates, with screw
interpolation on top.

Conventions: ``T_AB`` is the 4×4 matrix ``[[R_AB, p_AB], [0, 0, 0, 1]]``,
with ``R_AB`` the orientation of B in A and ``p_AB`` the origin of B
expressed in A; it acts on column vectors, so points change frames as
``p_A = T_AB · (p_B, 1)`` and the inner letters cancel in a product,
``T_AC = T_AB T_BC``.  Twists (exponential coordinates) are 6-vectors ordered
rotation first, ``ξ = (ω, v)``, as in GTSAM, pytransform3d and Lynch & Park's
"Modern Robotics", with ``T = exp([ξ])``, ``[ξ] = [[skew(ω), v], [0, 0]]``.
Arrays have shape ``(..., 4, 4)`` and ``(..., 6)``; every function broadcasts.

Validation follows the rotation matrices': functions that need a transform
(:func:`transform_from` for its rotation, :func:`transform_parts`,
:func:`transform_inv`, :func:`transform_log`, :func:`transform_interp`)
check it with :func:`is_transform` at :func:`rotation_tolerance` (or the
``tol`` given); products and applications (:func:`transform_mul`,
:func:`transform_apply`) are plain algebra and only check that their
operands are finite, as :func:`matrix_mul` does.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from . import _dispatch, _errors, _policy, _registry, _xp

__all__ = [
    "TransformParts",
    "transform_from",
    "transform_parts",
    "is_transform",
    "transform_mul",
    "transform_inv",
    "transform_apply",
    "transform_exp",
    "transform_log",
    "transform_interp",
    "transform_from_pq",
    "pq_from_transform",
    "transform_from_dual_quat",
    "dual_quat_from_transform",
]

_call = _dispatch.call
_Invalid = _dispatch.InvalidInput
_ROWS = _registry.ROWS
_tol = _policy.tolerance


class TransformParts(NamedTuple):
    """The rotation ``R`` (..., 3, 3) and translation ``p`` (..., 3) of a transform.

    Examples
    --------
    >>> import rigidkit as rk
    >>> R, p = rk.transform_parts(rk.transform_from(rk.rotz(90, degrees=True), [1.0, 2.0, 3.0]))
    >>> p
    array([1., 2., 3.])
    """

    R: object
    p: object


@_registry.checked
def transform_from(R_AB, p_AB, /, *, tol=None):
    """The homogeneous transform ``T_AB = [[R_AB, p_AB], [0, 0, 0, 1]]``.

    Signature: (3,3),(3),()->(4,4)

    Parameters
    ----------
    R_AB : array_like, shape (..., 3, 3)
        Orientation of B in A: a rotation (:func:`is_rotation` with ``tol``,
        the test of :func:`quat_from_matrix`), copied as given (not
        re-orthonormalised).
    p_AB : array_like, shape (..., 3)
        The origin of B expressed in A; batch shapes broadcast with ``R_AB``'s.
    tol : float, optional
        Orthonormality tolerance, default :func:`rotation_tolerance`.

    Returns
    -------
    ndarray, shape (..., 4, 4)
        The last row exactly (0, 0, 0, 1).

    Raises
    ------
    ValueError
        If ``R_AB`` is not a rotation (naming how far it is and the batch
        index) or either operand holds NaN or inf.

    Examples
    --------
    >>> import rigidkit as rk
    >>> rk.transform_from(rk.rotz(90, degrees=True), [1.0, 2.0, 3.0])
    array([[ 0., -1.,  0.,  1.],
           [ 1.,  0.,  0.,  2.],
           [ 0.,  0.,  1.,  3.],
           [ 0.,  0.,  0.,  1.]])
    """
    r = _ROWS["transform_from"]
    tol = _tol("transform_from", R_AB, tol)
    try:
        return _call(r.uf, r.xp, R_AB, p_AB, tol)
    except _Invalid:
        r.invalid(r.uf, (R_AB, p_AB), tol)


@_registry.checked
def transform_parts(T_AB, /, *, tol=None):
    """Split a transform into its rotation and translation.

    Signature: (4,4),()->(3,3),(3)

    Parameters
    ----------
    T_AB : array_like, shape (..., 4, 4)
        A transform (:func:`is_transform` with ``tol``).
    tol : float, optional
        Default :func:`rotation_tolerance`.

    Returns
    -------
    TransformParts
        ``R`` (..., 3, 3), the orientation of B in A, and ``p`` (..., 3), the
        origin of B in A: new arrays (copies, not views of ``T_AB``).

    Raises
    ------
    ValueError
        If ``T_AB`` is not a transform.

    Examples
    --------
    >>> import rigidkit as rk
    >>> R, p = rk.transform_parts(rk.transform_from(rk.rotx(0.3), [1.0, 2.0, 3.0]))
    >>> p
    array([1., 2., 3.])
    """
    r = _ROWS["transform_parts"]
    tol = _tol("transform_parts", T_AB, tol)
    try:
        return TransformParts(*_call(r.uf, r.xp, T_AB, tol))
    except _Invalid:
        r.invalid(r.uf, (T_AB,), tol)


@_registry.checked
def is_transform(T, /, *, tol=None):
    """Whether each matrix is a homogeneous transform: finite, its last row
    (0, 0, 0, 1) to within ``tol`` (max |Δ| ≤ tol), and its rotation block a
    rotation to within ``tol`` (the meaning of ``tol`` in :func:`is_rotation`).

    Parameters
    ----------
    T : array_like, shape (..., 4, 4)
    tol : float, optional
        Default :func:`rotation_tolerance` of T's dtype.

    Returns
    -------
    ndarray of bool, shape (...)
        Never raises for bad values: NaN, inf, a reflection or a wrong last
        row give False.

    Examples
    --------
    >>> import numpy as np, rigidkit as rk
    >>> bool(rk.is_transform(np.eye(4))), bool(rk.is_transform(2 * np.eye(4)))
    (True, False)
    """
    r = _ROWS["is_transform"]
    dev = _call(r.uf, r.xp, T)
    tol = _tol("is_transform", dev, tol)
    return (dev[..., 0] <= tol) & (dev[..., 1] <= tol) & (dev[..., 2] > 0)


@_registry.checked
def transform_mul(T_AB, T_BC, /):
    """Compose transforms: ``T_AC = T_AB T_BC`` (inner letters cancel).

    Signature: (4,4),(4,4)->(4,4)

    ``R_AC = R_AB R_BC`` and ``p_AC = R_AB p_BC + p_AB``, from the top three
    rows of each operand; the last row of the result is written exactly as
    (0, 0, 0, 1).  Like :func:`matrix_mul` this is plain algebra: the
    operands are checked to be finite, not to be transforms (use
    :func:`is_transform`), and their last rows are not read.

    Parameters
    ----------
    T_AB, T_BC : array_like, shape (..., 4, 4)
        Batch shapes broadcast.

    Returns
    -------
    ndarray, shape (..., 4, 4)
        ``T_AC``.

    Examples
    --------
    >>> import rigidkit as rk
    >>> T_AB = rk.transform_from(rk.rotz(90, degrees=True), [1.0, 0.0, 0.0])
    >>> T_BC = rk.transform_from(rk.rotz(0.0), [0.0, 2.0, 0.0])
    >>> rk.transform_mul(T_AB, T_BC)[:3, 3]     # C's origin: 2 along B's y = A's −x
    array([-1.,  0.,  0.])
    """
    r = _ROWS["transform_mul"]
    try:
        return _call(r.uf, r.xp, T_AB, T_BC)
    except _Invalid:
        r.invalid(r.uf, (T_AB, T_BC))


@_registry.checked
def transform_inv(T_AB, /, *, tol=None):
    """Inverse transform ``T_BA = [[R_ABᵀ, −R_ABᵀ p_AB], [0, 0, 0, 1]]``.

    Signature: (4,4),()->(4,4)

    This rigid formula is the inverse of a transform only (the rotation
    block's inverse is its transpose, as in :func:`matrix_inv`), so
    ``T_AB`` is checked as :func:`transform_log` checks it (for the inverse
    of any 4×4 matrix, use ``numpy.linalg.inv``).

    Parameters
    ----------
    T_AB : array_like, shape (..., 4, 4)
        A transform (:func:`is_transform` with ``tol``).
    tol : float, optional
        Default :func:`rotation_tolerance`.

    Returns
    -------
    ndarray, shape (..., 4, 4)
        ``T_BA``, with the exact last row (0, 0, 0, 1).

    Raises
    ------
    ValueError
        If ``T_AB`` is not a transform.

    Examples
    --------
    >>> import numpy as np, rigidkit as rk
    >>> T = rk.transform_from(rk.rotx(0.4), [1.0, -2.0, 0.5])
    >>> bool(np.allclose(rk.transform_mul(rk.transform_inv(T), T), np.eye(4)))
    True
    """
    r = _ROWS["transform_inv"]
    tol = _tol("transform_inv", T_AB, tol)
    try:
        return _call(r.uf, r.xp, T_AB, tol)
    except _Invalid:
        r.invalid(r.uf, (T_AB,), tol)


@_registry.checked
def transform_apply(T_AB, p_B, /):
    """Change the frame of points: ``p_A = R_AB p_B + p_AB``, the top three
    entries of ``T_AB · (p_B, 1)``.

    Signature: (4,4),(3)->(3)

    This is for **points** (positions), which the translation moves.  Free
    vectors (directions, velocities, forces) change frame by the rotation
    alone: ``matrix_apply(T_AB[..., :3, :3], v_B)``.  The last row of
    ``T_AB`` is not read; only finiteness is checked.

    Parameters
    ----------
    T_AB : array_like, shape (..., 4, 4)
    p_B : array_like, shape (..., 3)
        Points expressed in B; batch shapes broadcast.

    Returns
    -------
    ndarray, shape (..., 3)
        The same points expressed in A.

    Examples
    --------
    >>> import rigidkit as rk
    >>> T_AB = rk.transform_from(rk.rotz(90, degrees=True), [1.0, 0.0, 0.0])
    >>> rk.transform_apply(T_AB, [1.0, 0.0, 0.0])
    array([1., 1., 0.])
    """
    r = _ROWS["transform_apply"]
    try:
        return _call(r.uf, r.xp, T_AB, p_B)
    except _Invalid:
        r.invalid(r.uf, (T_AB, p_B))


@_registry.checked
def transform_exp(xi, /):
    """The exponential map of SE(3): the transform ``exp([ξ])`` of the twist
    ``ξ = (ω, v)``, rotation first.

    Signature: (6)->(4,4)

    ``R = exp(S(ω))``, the rotation of :func:`matrix_from_rotvec` (by the
    same formula, with θ = |ω| correctly rounded), and ``p = V v`` with
    ``V = I + (1 − cos θ)/θ² S(ω) + (θ − sin θ)/θ³ S(ω)²`` (Lynch & Park,
    "Modern Robotics" §3.3.3).  The coefficients are evaluated without
    cancellation (a half-angle form and, for θ < 2, a series), so small
    twists keep their full relative accuracy; any finite ξ is accepted.

    Parameters
    ----------
    xi : array_like, shape (..., 6)
        ``(ω, v)``: the rotation vector ω and the translational part v.

    Returns
    -------
    ndarray, shape (..., 4, 4)

    Examples
    --------
    A quarter turn about the vertical line through (0, 1, 0) (a screw of zero pitch):

    >>> import numpy as np, rigidkit as rk
    >>> T = rk.transform_exp([0.0, 0.0, np.pi / 2, np.pi / 2, 0.0, 0.0])
    >>> np.round(T, 12) + 0.0
    array([[ 0., -1.,  0.,  1.],
           [ 1.,  0.,  0.,  1.],
           [ 0.,  0.,  1.,  0.],
           [ 0.,  0.,  0.,  1.]])
    """
    r = _ROWS["transform_exp"]
    try:
        return _call(r.uf, r.xp, xi)
    except _Invalid:
        r.invalid(r.uf, (xi,))


@_registry.checked
def transform_log(T_AB, /, *, tol=None):
    """The logarithm of SE(3): the canonical twist ``ξ = (ω, v)`` with
    ``transform_exp(ξ) == T_AB`` and ``|ω| ≤ π``.

    Signature: (4,4),()->(6)

    ω is :func:`rotvec_from_matrix` of the rotation block (θ = |ω| from an
    atan2, exact at θ = π) and ``v = V⁻¹ p`` with
    ``V⁻¹ = I − ½ S(ω) + (1 − (θ/2) cot(θ/2))/θ² S(ω)²`` (Lynch & Park
    §3.3.3), evaluated without cancellation near θ = 0 and well defined at
    θ = π.  At a half turn (θ = π) both ±ω are logarithms, each with its own
    v; the one returned has ω = π r with r the axis whose first non-zero
    component is positive (rotvec_from_matrix's canonical sign), and the v
    that goes with it.  At the identity ω = 0 and v = p.

    Parameters
    ----------
    T_AB : array_like, shape (..., 4, 4)
        A transform (:func:`is_transform` with ``tol``).
    tol : float, optional
        Default :func:`rotation_tolerance`.

    Returns
    -------
    ndarray, shape (..., 6)
        ``(ω, v)``.

    Examples
    --------
    >>> import numpy as np, rigidkit as rk
    >>> xi = np.array([0.1, -0.2, 0.3, 1.0, 2.0, 3.0])
    >>> bool(np.allclose(rk.transform_log(rk.transform_exp(xi)), xi))
    True
    """
    r = _ROWS["transform_log"]
    tol = _tol("transform_log", T_AB, tol)
    try:
        return _call(r.uf, r.xp, T_AB, tol)
    except _Invalid:
        r.invalid(r.uf, (T_AB,), tol)


# The relative transform T0⁻¹T1 of two transforms that pass with tol is
# orthonormal to within about 2 tol (plus rounding): its log gets 4 tol.
_RELATIVE_TOL = 4


def _interp_overflows(f, T0, T1, t):
    """The reason the path's translation overflows, or None: it is linear in
    the two translations together (see _shrink_large_translations)."""
    T0, T1 = np.broadcast_arrays(np.asarray(T0), np.asarray(T1))
    P = np.stack([T0[..., :3, 3], T1[..., :3, 3]], axis=-2)

    def path(P):
        return transform_interp(_errors.with_translation(T0, P[..., 0, :]), _errors.with_translation(T1, P[..., 1, :]), t)

    return _errors.linear_overflows(f, path, (P,), 0, 2, _errors.translation)


def _shrink_large_translations(T0, T1):
    """(T0, T1, e): where a translation of T0 or T1 is beyond 2^-24 of the
    dtype's largest number (2^1000 in float64), both
    translations of that element times 2^e, e = −8 (exact), else e = 0; e is
    None when no element needs it.  Screw interpolation commutes with scaling
    both translations by s ((R, p) ↦ (R, s p) is an automorphism of SE(3),
    which commutes with products, inverses, exp, log and t·ξ), so the path
    is the same, at 2^e of the size: T0⁻¹T1's translation R0ᵀ(p1 − p0) then
    cannot overflow where the path itself does not (p0 = −1e308 and p1 = 1e308
    at t = 1/2 give 0), and the result's translation is scaled back by 2^−e."""
    # The intermediates (T0⁻¹ and T0⁻¹T1, stored in the dtype between the
    # calls) are at most 8 times the translations: beyond 2^-24 of the
    # dtype's largest number, 2^-8 of the size keeps them finite.
    limit = float(np.finfo(_policy.float_dtype_for(np.result_type(T0, T1))).max) * 2.0**-24
    m0 = np.abs(T0[..., :3, 3]).max(axis=-1)
    m1 = np.abs(T1[..., :3, 3]).max(axis=-1)
    big = np.maximum(m0, m1) > limit
    if not big.any():
        return T0, T1, None
    e = np.where(big, -8, 0)
    T0 = T0.copy() if T0.shape[:-2] == e.shape else np.broadcast_to(T0, (*e.shape, 4, 4)).copy()
    T1 = T1.copy() if T1.shape[:-2] == e.shape else np.broadcast_to(T1, (*e.shape, 4, 4)).copy()
    T0[..., :3, 3] = np.ldexp(T0[..., :3, 3], e[..., None])
    T1[..., :3, 3] = np.ldexp(T1[..., :3, 3], e[..., None])
    return T0, T1, e


def transform_interp(T0, T1, t, /, *, tol=None):
    """Screw interpolation: ``T0 · exp(t · log(T0⁻¹ T1))``.

    The path has a constant twist in T0's body frame: the rotation turns at
    a constant rate about a fixed screw axis while translating along it
    (Lynch & Park §3.3.3), which for a pure rotation is slerp and for a pure
    translation is linear.  ``t = 0`` gives ``T0`` exactly, ``t = 1`` gives
    ``T1`` to rounding; ``t`` outside [0, 1] extrapolates.  For a relative
    half turn (θ = π) the screw is the one of :func:`transform_log`'s
    canonical twist.

    Parameters
    ----------
    T0, T1 : array_like, shape (..., 4, 4)
        Transforms (:func:`is_transform` with ``tol``).
    t : array_like, shape (...)
        Broadcasts with the batch shapes, e.g. ``t[:, None]`` for a path.
    tol : float, optional
        Default :func:`rotation_tolerance`.

    Returns
    -------
    ndarray, shape (..., 4, 4)

    Examples
    --------
    >>> import numpy as np, rigidkit as rk
    >>> T1 = rk.transform_from(rk.rotz(1.0), [2.0, 0.0, 0.0])
    >>> mid = rk.transform_interp(np.eye(4), T1, 0.5)
    >>> bool(np.allclose(rk.transform_mul(mid, mid), T1))
    True
    """
    f = "transform_interp"
    T0, T1 = _errors.as_array(f, "T0", T0), _errors.as_array(f, "T1", T1)
    t_arr = t if type(t) in (float, int) else _errors.as_array(f, "t", t)
    _errors.require_operands(f, ("T0", T0, (4, 4)), ("T1", T1, (4, 4)), ("t", t_arr, ()))
    if type(t) not in (float, int):
        t = t_arr
    tol0, tol1 = _tol(f, T0, tol), _tol(f, T1, tol)  # each operand at its own dtype's default
    numpy = not any(_policy.is_dask(a) for a in (T0, T1, t)) and _policy.namespace(T0, T1, t) is np
    if numpy:
        if not (np.all(is_transform(T0, tol=tol0)) and np.all(is_transform(T1, tol=tol1)) and np.isfinite(t).all()):
            _errors.raise_invalid(
                f,
                _errors.check_finite(f, "T0", T0, 2),
                _errors.check_finite(f, "T1", T1, 2),
                _errors.check_finite(f, "t", t, 0),
                _errors.check_transform(f, "T0", T0, tol0),
                _errors.check_transform(f, "T1", T1, tol1),
            )
    tol = max(tol0, tol1)
    T0_in, T1_in, t_in = T0, T1, t
    e = None
    if numpy:
        T0, T1, e = _shrink_large_translations(T0, T1)
    if type(t) not in (float, int):
        t = t[..., None]
    xi = None
    try:
        mul, inv, log, exp = (_ROWS[n] for n in ("transform_mul", "transform_inv", "transform_log", "transform_exp"))
        D = _call(mul.uf, mul.xp, _call(inv.uf, inv.xp, T0, tol0), T1)
        xi = _call(log.uf, log.xp, D, _RELATIVE_TOL * tol)
        with np.errstate(all="ignore"):  # t·ξ beyond the dtype (or inf·0): transform_exp rejects it, named below
            txi = xi * t
        out = _call(mul.uf, mul.xp, T0, _call(exp.uf, exp.xp, txi))
    except _Invalid:
        # The operands were checked above, and T0⁻¹T1 and its log are finite
        # (the translations are shrunk where they could overflow): what can
        # fail is exp(t·ξ) for a large t, or a result beyond the dtype.
        with np.errstate(all="ignore"):
            txi = None if xi is None else xi * t
        _errors.raise_invalid(
            f,
            None if txi is None else _errors.check_finite(f, "t times the twist log(T0⁻¹ T1)", txi, 1),
            None if txi is None else _errors.norm_overflows(
                f, "t times the twist log(T0⁻¹ T1)", txi.astype(np.float64), 3, "its rotation angle"
            ),
            lambda: _interp_overflows(f, T0_in, T1_in, t_in),
        )
    if e is not None:
        with np.errstate(over="ignore"):
            out[..., :3, 3] = np.ldexp(out[..., :3, 3], -e[..., None])
        if not np.isfinite(out).all():
            _errors.raise_invalid(f, lambda: _interp_overflows(f, T0_in, T1_in, t_in))
    if not numpy and not any(_policy.is_dask(a) for a in (T0, T1)):
        xp = _xp.namespace(out)
        ok = is_transform(T0, tol=tol0) & is_transform(T1, tol=tol1)
        out = _xp.nan_where(xp, ok, out, 2)
    return out


# -- (p, q) 7-vectors and unit dual quaternions ---------------------------------
#
# These are compositions of the functions above and of the quaternion
# functions (no kernels of their own): the 7-vector is split and joined, the
# dual quaternion's translation formed from its parts by the product written
# out below (quat_mul normalises its operands, which the dual part is not).


def _reorder_in(q, scalar_first):
    """(w, x, y, z) from a quaternion in the given order (the last axis)."""
    return q if scalar_first else _policy.concat_arrays([q[..., 3:4], q[..., :3]], -1)


def _reorder_out(q, scalar_first):
    """A (w, x, y, z) quaternion in the given order."""
    return q if scalar_first else _policy.concat_arrays([q[..., 1:4], q[..., :1]], -1)


def _vector(f, name, a, n):
    """``a`` as an array (NumPy unless another library's) with last axis ``n``."""
    a = _errors.as_array(f, name, a)
    if a.ndim < 1 or a.shape[-1] != n:
        raise ValueError(f"{f}: {name} must have shape (..., {n}); got {tuple(a.shape)}")
    return a


def _check_bool(f, name, value):
    if not isinstance(value, (bool, np.bool_)):
        raise TypeError(f"{f}: {name} must be True or False; got {value!r}")


def _renamed(f, err):
    msg = str(err)
    head, sep, tail = msg.partition(": ")
    return ValueError(f"{f}: {tail if sep else msg}")


def transform_from_pq(pq, /, *, scalar_first=True):
    """The transform ``T_AB`` of a position-quaternion 7-vector ``(p_AB, q_AB)``.

    The layout is the translation first, then the quaternion: with
    ``scalar_first=True`` (the default) ``(x, y, z, w, qx, qy, qz)``, the
    "pq" of pytransform3d; with ``scalar_first=False``
    ``(x, y, z, qx, qy, qz, w)``, the order of a ROS ``geometry_msgs/Pose``
    (position, then orientation in scalar-last order).

    Parameters
    ----------
    pq : array_like, shape (..., 7)
        ``p_AB`` (the origin of B expressed in A) then ``q_AB`` (the
        orientation of B in A, any finite non-zero norm: normalised, as
        :func:`matrix_from_quat` does).
    scalar_first : bool, optional
        The quaternion's order, (w, x, y, z) by default.

    Returns
    -------
    ndarray, shape (..., 4, 4)
        ``[[R(q), p], [0, 0, 0, 1]]``.

    Raises
    ------
    ValueError
        If the last axis is not 7 long, the quaternion is zero, or anything
        is NaN or inf.

    Examples
    --------
    >>> import numpy as np, rigidkit as rk
    >>> h = np.sqrt(0.5)
    >>> np.round(rk.transform_from_pq([1.0, 2.0, 3.0, h, 0.0, 0.0, h]), 12) + 0.0
    array([[ 0., -1.,  0.,  1.],
           [ 1.,  0.,  0.,  2.],
           [ 0.,  0.,  1.,  3.],
           [ 0.,  0.,  0.,  1.]])
    """
    from .quaternions import matrix_from_quat

    f = "transform_from_pq"
    _check_bool(f, "scalar_first", scalar_first)
    pq = _vector(f, "pq", pq, 7)
    try:
        R = matrix_from_quat(_reorder_in(pq[..., 3:], scalar_first))
        return transform_from(R, pq[..., :3])
    except ValueError as err:
        raise _renamed(f, err) from None


def pq_from_transform(T_AB, /, *, scalar_first=True, tol=None):
    """The position-quaternion 7-vector ``(p_AB, q_AB)`` of a transform.

    The inverse of :func:`transform_from_pq`, with the canonical quaternion
    (w ≥ 0) of the rotation block (:func:`quat_from_matrix`).

    Parameters
    ----------
    T_AB : array_like, shape (..., 4, 4)
        A transform (:func:`is_transform` with ``tol``).
    scalar_first : bool, optional
        The quaternion's order in the result, (w, x, y, z) by default.
    tol : float, optional
        Default :func:`rotation_tolerance`.

    Returns
    -------
    ndarray, shape (..., 7)
        ``(x, y, z, w, qx, qy, qz)`` (or ``(x, y, z, qx, qy, qz, w)``).

    Raises
    ------
    ValueError
        If ``T_AB`` is not a transform.

    Examples
    --------
    >>> import rigidkit as rk
    >>> rk.pq_from_transform(rk.transform_from(rk.rotx(0.0), [1.0, 2.0, 3.0]))
    array([1., 2., 3., 1., 0., 0., 0.])
    """
    from .quaternions import quat_from_matrix

    f = "pq_from_transform"
    _check_bool(f, "scalar_first", scalar_first)
    try:
        R, p = transform_parts(T_AB, tol=tol)
        q = quat_from_matrix(R, tol=tol)
    except ValueError as err:
        raise _renamed(f, err) from None
    return _policy.concat_arrays([p, _reorder_out(q, scalar_first)], -1)


def _check_dual_part(f, d):
    """ValueError if the dual part holds NaN or inf (NumPy, and other
    libraries whose values can be read; Dask: the NaN reaches the result)."""
    if _policy.is_dask(d):
        return
    xp = _policy.namespace(d)
    if not _policy.concrete_all(xp, xp.isfinite(d)):
        raise ValueError(f"{f}: the dual part of dual_quat holds NaN or inf")


def transform_from_dual_quat(dual_quat, /, *, scalar_first=True):
    """The transform of a unit dual quaternion ``q_r + ε q_d``.

    The real part ``q_r`` is the rotation's quaternion and the dual part
    ``q_d = ½ (0, p) ⊗ q_r`` holds the translation, ``p = 2 vec(q_d ⊗ q_r*)``
    (Kenwright, "A Beginners Guide to Dual-Quaternions", WSCG 2012).  As
    scipy's ``RigidTransform.from_dual_quat``, a dual quaternion that is not
    unit is normalised: ``(q_r, q_d)`` is divided by ``|q_r|``, and the part
    of ``q_d`` along ``q_r`` (which a unit dual quaternion does not have) is
    dropped; that part does not enter the vector ``vec(q_d ⊗ q_r*)`` at all,
    so the translation here is
    ``p = 2 (w_r d − w_d r + r × d) / |q_r|²`` with ``q_r = (w_r, r)`` and
    ``q_d = (w_d, d)``, the same transform as scipy's.  A zero real part is
    rejected (scipy replaces it by the identity).

    Parameters
    ----------
    dual_quat : array_like, shape (..., 8)
        The real part (4) then the dual part (4), each in the order that
        ``scalar_first`` names: (w, x, y, z) by default (scipy's default is
        scalar-last: pass ``scalar_first=False`` for its layout).
    scalar_first : bool, optional

    Returns
    -------
    ndarray, shape (..., 4, 4)

    Raises
    ------
    ValueError
        If the last axis is not 8 long, the real part is zero, or anything
        is NaN or inf.

    Examples
    --------
    >>> import numpy as np, rigidkit as rk
    >>> T = rk.transform_from(rk.rotz(0.5), [1.0, -2.0, 0.25])
    >>> bool(np.allclose(rk.transform_from_dual_quat(rk.dual_quat_from_transform(T)), T))
    True
    """
    from .quaternions import matrix_from_quat, quat_norm, quat_normalize

    f = "transform_from_dual_quat"
    _check_bool(f, "scalar_first", scalar_first)
    dq = _vector(f, "dual_quat", dual_quat, 8)
    try:
        r = _reorder_in(dq[..., :4], scalar_first)
        d = _reorder_in(dq[..., 4:], scalar_first)
        rn = quat_normalize(r)
    except ValueError as err:
        raise _renamed(f, ValueError(f"{f}: the real part: {str(err).partition(': ')[2]}")) from None
    _check_dual_part(f, d)
    # d / |q_r| (not d / |q_r|² after a product with the raw q_r): no
    # overflow for a large real part, one rounding per component.
    n = quat_norm(r)[..., None]
    dn = d / n
    w_r, x_r, y_r, z_r = (rn[..., k] for k in range(4))
    w_d, x_d, y_d, z_d = (dn[..., k] for k in range(4))
    # vec(q_d ⊗ q_r*) = w_r d − w_d r + r × d, component by component.
    with np.errstate(over="ignore", invalid="ignore"):  # beyond the dtype: transform_from names it
        px = 2 * (w_r * x_d - w_d * x_r + (y_r * z_d - z_r * y_d))
        py = 2 * (w_r * y_d - w_d * y_r + (z_r * x_d - x_r * z_d))
        pz = 2 * (w_r * z_d - w_d * z_r + (x_r * y_d - y_r * x_d))
    p = _policy.concat_arrays([px[..., None], py[..., None], pz[..., None]], -1)
    try:
        return transform_from(matrix_from_quat(rn), p)
    except ValueError as err:
        raise _renamed(f, err) from None


def dual_quat_from_transform(T_AB, /, *, scalar_first=True, tol=None):
    """The unit dual quaternion ``q_r + ε q_d`` of a transform.

    ``q_r`` is the canonical quaternion (w ≥ 0) of the rotation block and
    ``q_d = ½ (0, p) ⊗ q_r``, i.e. ``w_d = −½ p·r`` and
    ``d = ½ (w_r p + p × r)``; the inverse of
    :func:`transform_from_dual_quat`.

    Parameters
    ----------
    T_AB : array_like, shape (..., 4, 4)
        A transform (:func:`is_transform` with ``tol``).
    scalar_first : bool, optional
        The order of both quaternions in the result, (w, x, y, z) by default.
    tol : float, optional
        Default :func:`rotation_tolerance`.

    Returns
    -------
    ndarray, shape (..., 8)
        The real part then the dual part.

    Raises
    ------
    ValueError
        If ``T_AB`` is not a transform.

    Examples
    --------
    >>> import rigidkit as rk
    >>> rk.dual_quat_from_transform(rk.transform_from(rk.rotx(0.0), [2.0, 0.0, 0.0]))
    array([1., 0., 0., 0., 0., 1., 0., 0.])
    """
    from .quaternions import quat_from_matrix

    f = "dual_quat_from_transform"
    _check_bool(f, "scalar_first", scalar_first)
    try:
        R, p = transform_parts(T_AB, tol=tol)
        q = quat_from_matrix(R, tol=tol)
    except ValueError as err:
        raise _renamed(f, err) from None
    w_r, x_r, y_r, z_r = (q[..., k] for k in range(4))
    # h = p/2 first: each component of (0, h) ⊗ q_r is then a sum of three
    # terms whose magnitudes add up to at most |h| |q_r| = |p|/2
    # (Cauchy–Schwarz), so nothing overflows for any finite p (halving is
    # exact but in the subnormal range, where it costs at most 2^-1075).
    h = 0.5 * p
    x, y, z = (h[..., k] for k in range(3))
    w_d = 0.0 - (x * x_r + y * y_r + z * z_r)  # 0 − (…): +0, not −0, where p ⟂ r
    x_d = w_r * x + (y * z_r - z * y_r)
    y_d = w_r * y + (z * x_r - x * z_r)
    z_d = w_r * z + (x * y_r - y * x_r)
    d = _policy.concat_arrays([w_d[..., None], x_d[..., None], y_d[..., None], z_d[..., None]], -1)
    return _policy.concat_arrays([_reorder_out(q, scalar_first), _reorder_out(d, scalar_first)], -1)
