"""Unit quaternions: Hamilton convention, scalar first, ``q = (w, x, y, z)``,
the lecture's Q = {η, ε} = {cos θ/2, sin θ/2 r}.

Policy for quaternion inputs, the same in every function: any finite
non-zero quaternion is accepted and read as the rotation of ``q/|q|``, so
non-unit input is normalised, not rejected; the zero quaternion, NaN and inf
raise ``ValueError``.  Conversions that produce a quaternion return the
canonical one: unit, ``w ≥ 0``, and at ``w = 0`` the first non-zero of
x, y, z positive, so q and −q (the same rotation) give one answer.
Products keep their sign (``quat_mul`` is the group operation on unit
quaternions, not a conversion).
"""

from __future__ import annotations

import numpy as np

from . import _dispatch, _errors, _policy, _registry

__all__ = [
    "matrix_from_quat",
    "quat_from_matrix",
    "quat_mul",
    "quat_conj",
    "quat_inv",
    "quat_normalize",
    "quat_canonical",
    "quat_apply",
    "quat_identity",
    "quat_from_axis_angle",
    "slerp",
]

_call = _dispatch.call
_Invalid = _dispatch.InvalidInput
_ROWS = _registry.ROWS
_tol = _policy.tolerance


@_registry.checked
def matrix_from_quat(q_AB, /):
    """Rotation matrix ``R_AB`` of the quaternion ``q_AB`` = (w, x, y, z).

    Signature: (4)->(3,3)

    The lecture's R(η, ε), evaluated as ``1 − 2(y² + z²)``, ``2(xy − wz)``,
    ... with 2/|q|² in place of 2, which normalises without a square root.

    Parameters
    ----------
    q_AB : array_like, shape (..., 4)
        Scalar-first (w, x, y, z); any finite non-zero norm.

    Returns
    -------
    ndarray, shape (..., 3, 3)
        q and −q give the same matrix.

    Raises
    ------
    ValueError
        For a zero quaternion, NaN or inf.

    Examples
    --------
    >>> import numpy as np, rigidkit as rk
    >>> h = np.sqrt(0.5)
    >>> np.round(rk.matrix_from_quat([h, 0.0, 0.0, h]), 12) + 0.0   # 90° about z
    array([[ 0., -1.,  0.],
           [ 1.,  0.,  0.],
           [ 0.,  0.,  1.]])
    """
    r = _ROWS["matrix_from_quat"]
    try:
        return _call(r.uf, r.xp, q_AB)
    except _Invalid:
        r.invalid(r.uf, (q_AB,))


@_registry.checked
def quat_from_matrix(R_AB, /, *, tol=None):
    """Canonical unit quaternion (w, x, y, z) of the rotation matrix ``R_AB``.

    Signature: (3,3),()->(4)

    Shepperd's largest-pivot method: of 4w², 4x², 4y², 4z² it takes the
    square root of the largest (at least 1), so the result is accurate to a
    few ulp for every rotation, θ = π included.

    Parameters
    ----------
    R_AB : array_like, shape (..., 3, 3)
        Must be a rotation by :func:`is_rotation` with ``tol``.  Matrices
        further from SO(3) are rejected rather than silently projected: call
        :func:`project_to_rotation` first to use their nearest rotation.
    tol : float, optional
        Orthonormality tolerance, default :func:`rotation_tolerance`.

    Returns
    -------
    ndarray, shape (..., 4)
        Unit, w ≥ 0 (at w = 0 the first non-zero of x, y, z is positive).

    Raises
    ------
    ValueError
        If a matrix is not a rotation (orthonormality error above ``tol``,
        det < 0, NaN or inf).

    Examples
    --------
    >>> import rigidkit as rk
    >>> rk.quat_from_matrix(rk.rotx(180, degrees=True))
    array([0., 1., 0., 0.])
    """
    r = _ROWS["quat_from_matrix"]
    tol = _tol("quat_from_matrix", R_AB, tol)
    try:
        return _call(r.uf, r.xp, R_AB, tol)
    except _Invalid:
        r.invalid(r.uf, (R_AB,), tol)


@_registry.checked
def quat_mul(p, q, /):
    """Hamilton product p ⊗ q: the composition of rotations, so that
    ``matrix_from_quat(quat_mul(p, q)) == matrix_from_quat(p) @ matrix_from_quat(q)``.

    Signature: (4),(4)->(4)

    The lecture's rule Q₁ * Q₂ = {η₁η₂ − ε₁ᵀε₂, η₁ε₂ + η₂ε₁ + ε₁ × ε₂},
    applied to p/|p| and q/|q|.  With monogram names, ``q_AC = quat_mul(q_AB, q_BC)``.

    Parameters
    ----------
    p, q : array_like, shape (..., 4)
        (w, x, y, z); batch shapes broadcast.

    Returns
    -------
    ndarray, shape (..., 4)
        Unit; the sign is that of the product (not canonicalised).

    Examples
    --------
    >>> import numpy as np, rigidkit as rk
    >>> i, j = [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]
    >>> rk.quat_mul(i, j)          # i j = k
    array([0., 0., 0., 1.])
    """
    r = _ROWS["quat_mul"]
    try:
        return _call(r.uf, r.xp, p, q)
    except _Invalid:
        r.invalid(r.uf, (p, q))


@_registry.checked
def quat_conj(q, /):
    """Conjugate q* = (w, −x, −y, −z), exactly: for a unit q the inverse rotation.

    Signature: (4)->(4)

    Parameters
    ----------
    q : array_like, shape (..., 4)

    Returns
    -------
    ndarray, shape (..., 4)

    Examples
    --------
    >>> import rigidkit as rk
    >>> rk.quat_conj([0.5, 0.5, 0.5, 0.5])
    array([ 0.5, -0.5, -0.5, -0.5])
    """
    r = _ROWS["quat_conj"]
    try:
        return _call(r.uf, r.xp, q)
    except _Invalid:
        r.invalid(r.uf, (q,))


@_registry.checked
def quat_inv(q, /):
    """Inverse q⁻¹ = q*/|q|², with q⁻¹ ⊗ q = 1; the inverse rotation.

    Signature: (4)->(4)

    Parameters
    ----------
    q : array_like, shape (..., 4)

    Returns
    -------
    ndarray, shape (..., 4)

    Raises
    ------
    ValueError
        For a zero quaternion, NaN, inf, or a q so small that 1/|q| overflows.

    Examples
    --------
    >>> import rigidkit as rk
    >>> rk.quat_inv([0.0, 2.0, 0.0, 0.0]) + 0.0
    array([ 0. , -0.5,  0. ,  0. ])
    """
    r = _ROWS["quat_inv"]
    try:
        return _call(r.uf, r.xp, q)
    except _Invalid:
        r.invalid(r.uf, (q,))


@_registry.checked
def quat_normalize(q, /):
    """``q/|q|``, with the sign kept; exact for any finite non-zero scale.

    Signature: (4)->(4)

    Parameters
    ----------
    q : array_like, shape (..., 4)

    Returns
    -------
    ndarray, shape (..., 4)

    Examples
    --------
    >>> import rigidkit as rk
    >>> rk.quat_normalize([0.0, 3.0, 0.0, 4.0])
    array([0. , 0.6, 0. , 0.8])
    """
    r = _ROWS["quat_normalize"]
    try:
        return _call(r.uf, r.xp, q)
    except _Invalid:
        r.invalid(r.uf, (q,))


@_registry.checked
def quat_canonical(q, /):
    """The canonical representative of q's rotation: ``±q/|q|`` with w > 0,
    or at w = 0 the first non-zero of x, y, z positive.

    Signature: (4)->(4)

    Parameters
    ----------
    q : array_like, shape (..., 4)

    Returns
    -------
    ndarray, shape (..., 4)

    Examples
    --------
    >>> import rigidkit as rk
    >>> rk.quat_canonical([-2.0, 0.0, 0.0, 0.0])
    array([1., 0., 0., 0.])
    """
    r = _ROWS["quat_canonical"]
    try:
        return _call(r.uf, r.xp, q)
    except _Invalid:
        r.invalid(r.uf, (q,))


@_registry.checked
def quat_apply(q_AB, v_B, /):
    """Rotate vectors by ``q_AB``, or change their coordinates from B to A:
    ``v_A = R(q_AB) v_B``, without forming the matrix.

    Signature: (4),(3)->(3)

    With t = (2/|q|²)(ε × v): v' = v + η t + ε × t.

    Parameters
    ----------
    q_AB : array_like, shape (..., 4)
        (w, x, y, z).
    v_B : array_like, shape (..., 3)
        Batch shapes broadcast with ``q_AB``'s.

    Returns
    -------
    ndarray, shape (..., 3)

    Examples
    --------
    >>> import numpy as np, rigidkit as rk
    >>> h = np.sqrt(0.5)
    >>> np.round(rk.quat_apply([h, 0.0, 0.0, h], [1.0, 0.0, 0.0]), 12) + 0.0
    array([0., 1., 0.])
    """
    r = _ROWS["quat_apply"]
    try:
        return _call(r.uf, r.xp, q_AB, v_B)
    except _Invalid:
        r.invalid(r.uf, (q_AB, v_B))


def quat_identity(shape=(), dtype=np.float64):
    """The identity rotation Q = {1, 0}, as an array of shape ``(*shape, 4)``.

    Examples
    --------
    >>> import rigidkit as rk
    >>> rk.quat_identity((2,))
    array([[1., 0., 0., 0.],
           [1., 0., 0., 0.]])
    """
    shape = (shape,) if isinstance(shape, int) else tuple(shape)
    q = np.zeros((*shape, 4), dtype=dtype)
    q[..., 0] = 1
    return q


@_registry.checked
def quat_from_axis_angle(angle, axis, /, *, degrees=False):
    """Canonical quaternion Q = {cos θ/2, sin θ/2 r} of the rotation by θ
    about the unit axis r = axis/|axis|.

    Signature: (),(3)->(4)

    Parameters
    ----------
    angle : array_like, shape (...)
        θ in radians, counter-clockwise about the axis (right-hand rule).
    axis : array_like, shape (..., 3)
        Any finite non-zero length; normalised.  A zero axis is accepted only
        with θ = 0 (the identity).
    degrees : bool, optional
        ``angle`` is in degrees, reduced exactly in the kernel: w = 0 exactly
        at 180°, w = |ε| at 90° (so :func:`matrix_from_quat` gives exact
        matrices at multiples of 90°).

    Returns
    -------
    ndarray, shape (..., 4)
        Canonical: θ and θ ± 2π give the same quaternion.

    Examples
    --------
    >>> import numpy as np, rigidkit as rk
    >>> q = rk.quat_from_axis_angle(np.pi / 2, [0.0, 0.0, 2.0])
    >>> bool(np.allclose(q, [np.sqrt(0.5), 0, 0, np.sqrt(0.5)]))
    True
    >>> rk.quat_from_axis_angle(180, [1.0, 0.0, 0.0], degrees=True)   # w = 0 exactly
    array([0., 1., 0., 0.])
    """
    if degrees is not False and degrees is not True:  # identity tests: the fast path pays nothing
        degrees = _errors.flag("quat_from_axis_angle", "degrees", degrees)
    r = _ROWS["quat_from_axis_angle"]
    uf, xf = (r.uf_deg, r.xp_deg) if degrees else (r.uf, r.xp)
    try:
        return _call(uf, xf, angle, axis)
    except _Invalid:
        r.invalid(uf, (angle, axis))


@_registry.checked
def slerp(q0, q1, t, /):
    """Spherical linear interpolation between two rotations, along the shorter
    arc: ``q0 ⊗ (q0* ⊗ q1)^t``, constant angular velocity, ``q0`` at t = 0 and
    ``±q1`` at t = 1.

    Signature: (4),(4),()->(4)

    Shoemake's slerp, written so that nearby rotations (and the identity
    relative rotation) lose nothing to cancellation.  ``q1`` is replaced by
    ``−q1`` (the same rotation) when q0·q1 < 0, so the path is the shorter of
    the two; at exactly opposite rotations (a relative half turn) either is
    the shorter, and the one through ``q1`` as given is taken.

    Parameters
    ----------
    q0, q1 : array_like, shape (..., 4)
        (w, x, y, z), any finite non-zero norm.
    t : array_like, shape (...)
        The fraction of the way; values outside [0, 1] extrapolate.  Batch
        shapes broadcast, e.g. ``t[:, None]`` against one pair for a path.

    Returns
    -------
    ndarray, shape (..., 4)
        Unit; its sign follows q0 continuously in t (not canonicalised).

    Examples
    --------
    >>> import numpy as np, rigidkit as rk
    >>> q1 = rk.quat_from_axis_angle(1.0, [0.0, 0.0, 1.0])
    >>> mid = rk.slerp(rk.quat_identity(), q1, 0.5)
    >>> bool(np.allclose(mid, rk.quat_from_axis_angle(0.5, [0.0, 0.0, 1.0])))
    True
    """
    r = _ROWS["slerp"]
    try:
        return _call(r.uf, r.xp, q0, q1, t)
    except _Invalid:
        r.invalid(r.uf, (q0, q1, t))
