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

from . import _dispatch, _errors, _policy, _registry, _xp

__all__ = [
    "matrix_from_quat",
    "quat_from_matrix",
    "quat_mul",
    "quat_conj",
    "quat_inv",
    "quat_normalize",
    "quat_norm",
    "quat_canonical",
    "quat_from_xyzw",
    "quat_to_xyzw",
    "quat_apply",
    "quat_identity",
    "quat_from_axis_angle",
    "slerp",
    "quat_mean",
    "quat_interpolate",
    # issue 14 (mrp)
    "mrp_from_quat",
    "shadow_mrp_from_quat",
    "quat_from_mrp",
    "quat_pow",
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
def quat_from_xyzw(q_xyzw, /):
    """A quaternion stored scalar last, ``(x, y, z, w)`` (the order of scipy,
    ROS messages and Eigen's coefficients), as rigidkit's ``(w, x, y, z)``,
    normalised with its sign kept: :func:`quat_normalize` of the reordered
    components, bit for bit, in one pass over the data.

    Signature: (4)->(4)

    Parameters
    ----------
    q_xyzw : array_like, shape (..., 4)
        (x, y, z, w), any finite non-zero norm.

    Returns
    -------
    ndarray, shape (..., 4)
        (w, x, y, z), unit; not canonicalised (:func:`quat_canonical` gives
        w ≥ 0), so that a sequence keeps its signs.

    Examples
    --------
    >>> import rigidkit as rk
    >>> rk.quat_from_xyzw([0.0, 0.0, 3.0, 4.0])   # 2 atan(3/4) about z
    array([0.8, 0. , 0. , 0.6])
    """
    r = _ROWS["quat_from_xyzw"]
    try:
        return _call(r.uf, r.xp, q_xyzw)
    except _Invalid:
        r.invalid(r.uf, (q_xyzw,))


@_registry.checked
def quat_to_xyzw(q, /):
    """The components of ``(w, x, y, z)`` in scalar-last order ``(x, y, z,
    w)``, unchanged (no normalisation: the reordering is exact), for code
    that stores quaternions that way (scipy, ROS, Eigen).

    Signature: (4)->(4)

    Parameters
    ----------
    q : array_like, shape (..., 4)
        (w, x, y, z), any finite non-zero norm.

    Returns
    -------
    ndarray, shape (..., 4)

    Examples
    --------
    >>> import rigidkit as rk
    >>> rk.quat_to_xyzw([0.8, 0.0, 0.0, 0.6])
    array([0. , 0. , 0.6, 0.8])
    """
    r = _ROWS["quat_to_xyzw"]
    try:
        return _call(r.uf, r.xp, q)
    except _Invalid:
        r.invalid(r.uf, (q,))


@_registry.checked
def quat_apply(q_AB, v_B, /):
    """Rotate vectors by ``q_AB``, or change their coordinates from B to A:
    ``v_A = R(q_AB) v_B``.

    Signature: (4),(3)->(3)

    Through the matrix R(q/|q|) of :func:`matrix_from_quat`, then R v: within
    2 eps of |v| (v + η t + ε × t with t = (2/|q|²)(ε × v), cheaper, is 4.3).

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


def quat_identity(shape=(), dtype=None, *, like=None):
    """The identity rotation Q = {1, 0}, as an array of shape ``(*shape, 4)``.

    Parameters
    ----------
    shape : int or tuple of int
        The batch shape.
    dtype : dtype, optional
        NumPy's (default float64) or another array library's (``torch.float32``,
        array_api_strict's): the result is an array of that library.
    like : array, optional
        An array whose library (and, without ``dtype``, dtype) the result takes
        (JAX, whose dtypes are NumPy's, needs it).

    Examples
    --------
    >>> import rigidkit as rk
    >>> rk.quat_identity((2,))
    array([[1., 0., 0., 0.],
           [1., 0., 0., 0.]])
    """
    xp, dtype = _policy.dtype_namespace(dtype, like, "quat_identity")
    shape = (shape,) if isinstance(shape, int) else tuple(shape)
    if xp is np:
        q = np.zeros((*shape, 4), dtype=dtype)
        q[..., 0] = 1
        return q
    kw = {} if like is None or not hasattr(like, "device") else {"device": like.device}
    one = xp.ones((*shape, 1), dtype=dtype, **kw)
    return xp.concat([one, xp.zeros((*shape, 3), dtype=dtype, **kw)], axis=-1)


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


def quat_norm(q, /):
    """The norm |q| = √(w² + x² + y² + z²) of each quaternion.

    The quaternion's own norm for every finite q, however large or small its
    components: computed at unit scale (q divided by a power of two, exactly)
    and scaled back, so that it is inf only where |q| is beyond the dtype's
    largest number, and never 0 for a non-zero q whose norm the dtype holds.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Any finite quaternions, (w, x, y, z).

    Returns
    -------
    ndarray, shape (...)
        |q|; a unit quaternion has |q| = 1 to within rounding.

    Raises
    ------
    ValueError
        If q contains NaN or inf (other Array API libraries: NaN for such
        a quaternion).

    Examples
    --------
    >>> import numpy as np, rigidkit as rk
    >>> float(rk.quat_norm([1.0, 2.0, 2.0, 4.0]))
    5.0
    >>> rk.quat_norm(np.array([[3e300, 0.0, 4e300, 0.0], [3e-320, 0.0, 4e-320, 0.0]]))
    array([5.e+300, 5.e-320])
    """
    f = "quat_norm"
    q = _errors.as_array(f, "q", q)
    _errors.require_operands(f, ("q", q, (4,)))
    xp = _xp.namespace(q)
    if xp is np and not np.isfinite(q).all():
        _errors.raise_invalid(f, _errors.check_finite(f, "q", q, 1))
    n = _xp.norm(xp, q)
    if xp is np:
        return n[()]  # a scalar for one quaternion, as the gufuncs give
    ok = _xp.all_finite(xp, q, 1)
    return _xp.nan_where(xp, ok, xp.where(ok, n, xp.zeros_like(n)), 0)


def _flat_batch(xp, a, core):
    """``a`` with its batch axes flattened into one (Array API reshape)."""
    return xp.reshape(a, (-1, *a.shape[a.ndim - core :]))


def quat_mean(q, /, weights=None):
    """The chordal L2 mean of a batch of rotations, as one canonical quaternion.

    The rotation R minimising Σ wᵢ ‖R − Rᵢ‖²_F, which is the rotation nearest
    to Σ wᵢ Rᵢ (Hartley, Trumpf, Dai & Li, "Rotation averaging", IJCV 2013,
    §5.3), computed with :func:`project_to_rotation`.  The whole batch is
    averaged (every axis but the last).

    Parameters
    ----------
    q : array_like, shape (..., 4)
        (w, x, y, z), any finite non-zero norm; NumPy or any Array API array
        (the result has its library, dtype and device).
    weights : array_like, shape (...), optional
        Finite, non-negative, not all zero (equal weights when omitted); the
        mean does not change when every weight is scaled.

    Returns
    -------
    ndarray, shape (4,)
        The canonical unit quaternion (w ≥ 0) of the mean.

    Raises
    ------
    ValueError
        For an empty batch, bad weights, or when the mean is not unique (the
        weighted sum of matrices has a degenerate nearest rotation, e.g. two
        rotations half a turn apart with equal weights).  Under ``jax.jit``
        the values cannot be checked: a non-unique mean is then NaN.  Dask
        input stays lazy (Σ wᵢRᵢ is reduced over the chunks): the errors
        that need values are raised when the result is computed.

    Examples
    --------
    >>> import numpy as np, rigidkit as rk
    >>> q = rk.quat_from_axis_angle([0.2, 0.4], [0.0, 0.0, 1.0])
    >>> bool(np.allclose(rk.quat_mean(q), rk.quat_from_axis_angle(0.3, [0.0, 0.0, 1.0])))
    True
    >>> bool(np.allclose(rk.quat_mean(q, [1.0, 0.0]), q[0]))
    True
    """
    from . import matrices as _mx

    if _policy.is_dask(q) or _policy.is_dask(weights):
        return _quat_mean_dask(q, weights)
    xp = _policy.namespace(q)
    R = matrix_from_quat(q)
    if xp is np:
        return _quat_mean_numpy(R, weights, np.shape(q)[:-1])
    R = _flat_batch(xp, R, 2)
    if R.shape[0] == 0:
        raise ValueError("quat_mean: the batch is empty")
    if weights is None:
        M = xp.sum(R, axis=0)
        total = float(R.shape[0])
    else:
        if _policy.is_foreign(weights):
            w = weights
        else:
            kw = {"device": q.device} if hasattr(q, "device") else {}
            w = xp.asarray(np.asarray(weights), **kw)
        if not (xp.isdtype(w.dtype, "real floating") or xp.isdtype(w.dtype, ("integral", "bool"))) or xp.isdtype(w.dtype, "bool"):
            raise TypeError(f"quat_mean: weights must be real numbers; got dtype {w.dtype}")
        if tuple(w.shape) != tuple(q.shape[:-1]):
            raise ValueError(f"quat_mean: weights must have the batch shape {tuple(q.shape[:-1])}; got {tuple(w.shape)}")
        w = xp.astype(xp.reshape(w, (-1,)), R.dtype)
        if not _policy.concrete_all(xp, xp.isfinite(w) & (w >= 0)) or not (
            _policy.is_traced(w) or bool(xp.any(w > 0))
        ):
            raise ValueError("quat_mean: weights must be finite, non-negative and not all zero")
        # Scale invariance: a power of two bringing the largest weight near 1
        # keeps Σ wᵢ Rᵢ from overflowing or underflowing (exact scaling).
        big = xp.max(w)
        e = xp.floor(xp.log2(xp.where(big > 0, big, xp.ones_like(big))))
        w = w * xp.pow(xp.asarray(2.0, dtype=R.dtype), -e - 1)
        M = xp.sum(w[:, None, None] * R, axis=0)
        total = xp.sum(w)
    # Procrustes is unique iff σ₂ + sign(det M)·σ₃ > 0 (as the NumPy path).
    s = xp.linalg.svdvals(M)
    gap = xp.where(s[2] > 0, s[1] + xp.sign(xp.linalg.det(M)) * s[2], s[1])
    ok = gap > 64 * xp.finfo(M.dtype).eps * total
    if not _policy.concrete_all(xp, ok):
        raise ValueError("quat_mean: the mean is not unique (the rotations are spread too widely)")
    out = quat_from_matrix(_mx.project_to_rotation(M))
    return xp.where(ok, out, xp.full_like(out, float("nan"))) if _policy.is_traced(ok) else out


def _check_weights_type(w, batch):
    if w.dtype.kind not in "biuf":
        raise TypeError(f"quat_mean: weights must be real numbers; got dtype {w.dtype}")
    if w.shape != batch:
        raise ValueError(f"quat_mean: weights must have the batch shape {batch}; got {w.shape}")


def _weights_ok(w):
    """Whether the weights (NumPy or Dask, flat) are finite, non-negative
    and not all zero (lazy for Dask)."""
    finite = (w == w) & (abs(w) < np.inf) if w.dtype.kind == "f" else True
    return (finite & (w >= 0)).all() & (w > 0).any()


_BAD_WEIGHTS = "quat_mean: weights must be finite, non-negative and not all zero"


def _quat_mean_numpy(R, weights, batch):
    R = R.reshape(-1, 3, 3)

    if R.shape[0] == 0:
        raise ValueError("quat_mean: the batch is empty")
    if weights is None:
        M = R.sum(axis=0)
        total = R.shape[0]
    else:
        w = np.asarray(weights)
        _check_weights_type(w, batch)
        w = w.reshape(-1)
        if not _weights_ok(w):
            raise ValueError(_BAD_WEIGHTS)
        # The mean does not change when every weight is scaled: by a
        # power of two (exact) that brings the largest to [1/2, 1), so
        # that neither the weights' sum nor Σ wᵢRᵢ can overflow (weights
        # of 1e308) or lose precision to underflow (weights of 1e-320).
        _, e = np.frexp(w.max())
        with np.errstate(under="ignore"):  # weights below 2^-1074 of the largest: negligible
            w = np.ldexp(w if w.dtype.kind == "f" else w.astype(np.float64), -int(e)).astype(R.dtype)
        M = np.einsum("n,nij->ij", w, R)
        total = w.sum()
    return _mean_of_sum(M, total)


def _quat_mean_dask(q, weights):
    """quat_mean of Dask input, lazily: Σ wᵢRᵢ is a Dask reduction over the
    chunks, and its nearest rotation one task at the end (where a bad
    weight, an invalid quaternion or a mean that is not unique raises
    quat_mean's error when the graph is computed)."""
    import dask.array as da

    R = matrix_from_quat(q)  # NaN where a quaternion is invalid (Dask's policy for the gufuncs)
    batch = tuple(R.shape[:-2])
    R = R.reshape(-1, 3, 3)
    if R.shape[0] == 0:
        raise ValueError("quat_mean: the batch is empty")
    if weights is None:
        M = R.sum(axis=0)
        total, ok = da.asarray(np.asarray(R.shape[0], dtype=R.dtype)), da.asarray(True)
    else:
        w = weights if _policy.is_dask(weights) else np.asarray(weights)
        _check_weights_type(w, batch)
        w = da.asarray(w).reshape(-1)
        ok = _weights_ok(w)
        w = w.astype(np.float64) if w.dtype.kind != "f" else w
        # As the NumPy path: the largest weight brought to [1/2, 1) exactly.
        _, e = da.frexp(w.max())
        w = da.ldexp(w, -e).astype(R.dtype)
        M = da.einsum("n,nij->ij", w, R)
        total = w.sum()

    def finish(M, total, ok):
        if not ok:
            raise ValueError(_BAD_WEIGHTS)
        if not np.isfinite(M).all():
            raise ValueError("quat_mean: q has an element with NaN, inf or zero norm")
        return _mean_of_sum(M, total)

    return _policy.dask_blocks(finish, "(i,j),(),()->(k)", M, total, ok, output_dtypes=R.dtype, output_sizes={"k": 4})


def _mean_of_sum(M, total):
    """The canonical quaternion nearest to M = Σ wᵢRᵢ (NumPy), or the
    ValueError of a mean that is not unique."""
    from . import matrices as _mx

    # Procrustes is unique iff σ₂ + sign(det M)·σ₃ > 0 (the flipped
    # direction, if any, must be strictly the weakest).  M is known to
    # within a few eps of Σ|wᵢ| (each ‖Rᵢ‖₂ = 1), not of σ₁: a sum that
    # cancels to rounding noise (I + Rx(π) + Ry(π) + Rz(π) = 0) has no
    # mean, however its noise looks.
    s = np.linalg.svd(M, compute_uv=False)
    # (det of a singular M is not needed, and LAPACK may warn on it.)
    gap = s[1] + np.sign(np.linalg.det(M)) * s[2] if s[2] > 0 else s[1]
    if not gap > 64 * np.finfo(M.dtype).eps * total:
        raise ValueError("quat_mean: the mean is not unique (the rotations are spread too widely)")
    return quat_from_matrix(_mx.project_to_rotation(M))


def _param(xp, t, where, name, like):
    """An interpolation parameter as an array of ``like``'s library: real
    numbers (integers to float64 or the library's default float)."""
    if xp is np or not _policy.is_foreign(t):
        a = np.asarray(t)
        if a.dtype.kind not in "biuf":
            raise TypeError(f"{where}: {name} must be real numbers; got dtype {a.dtype}")
        if xp is np:  # float64 (times near the largest float32 are fine)
            if a.dtype == np.float64:
                return a
            with np.errstate(over="ignore"):
                out = a.astype(np.float64)
            if a.dtype.kind == "f" and not (np.isfinite(out) | ~np.isfinite(a)).all():
                raise ValueError(f"{where}: {name} has values beyond the range of float64")
            return out
        # Python numbers and NumPy arrays join the keys' library in the keys'
        # dtype (JAX without x64 has no float64).
        kw = {"device": like.device} if hasattr(like, "device") else {}
        return xp.asarray(a, dtype=like.dtype, **kw)
    if not (xp.isdtype(t.dtype, "real floating") or xp.isdtype(t.dtype, "integral")):
        raise TypeError(f"{where}: {name} must be real numbers; got dtype {t.dtype}")
    return t if xp.isdtype(t.dtype, "real floating") else xp.astype(t, like.dtype)


def quat_interpolate(times, q, t, /):
    """Piecewise slerp through key rotations ``q`` at strictly increasing
    ``times``, evaluated at ``t``: the canonical quaternions of the path.

    Between keys i and i + 1 the path is :func:`slerp` with parameter
    u = (t − tᵢ)/(tᵢ₊₁ − tᵢ), at constant angular speed; at a key it is that
    key (the later segment is taken at an inner key).

    Parameters
    ----------
    times : array_like, shape (n,)
        n ≥ 2 finite, strictly increasing times.
    q : array_like, shape (n, 4)
        The key rotations (w, x, y, z), any finite non-zero norm.
    t : array_like, any shape
        Within [times[0], times[-1]] (no extrapolation).

    Returns
    -------
    ndarray, shape (*t.shape, 4)
        Canonical unit quaternions (w ≥ 0), in ``q``'s library and dtype.

    Raises
    ------
    ValueError
        For keys of the wrong shape, times that are not finite and strictly
        increasing, or a t outside them (Dask: when the result is computed,
        each chunk of t against all the keys).

    Examples
    --------
    >>> import numpy as np, rigidkit as rk
    >>> keys = rk.quat_from_axis_angle([0.0, 1.0, 3.0], [0.0, 0.0, 1.0])
    >>> out = rk.quat_interpolate([0.0, 1.0, 2.0], keys, [0.5, 1.5])
    >>> bool(np.allclose(out, rk.quat_from_axis_angle([0.5, 2.0], [0.0, 0.0, 1.0])))
    True
    """
    where = "quat_interpolate"
    if any(_policy.is_dask(a) for a in (times, q, t)):
        # Chunk by chunk of t, each with all the keys (the searches need
        # them whole); bad keys, times or t raise this function's errors
        # when the graph is computed.
        dtype = _policy.float_dtype_for(np.dtype(q.dtype) if hasattr(q, "dtype") else np.asarray(q).dtype)
        return _policy.dask_blocks(
            quat_interpolate, "(n),(n,k),()->(k)", times, q, t, output_dtypes=dtype, output_sizes={"k": 4}
        )
    foreign = [a for a in (q, times, t) if _policy.is_foreign(a)]
    xp = _policy.namespace(foreign[0]) if foreign else np
    if xp is np:
        q = np.asarray(q)
    elif not _policy.is_foreign(q):  # NumPy keys, times or t of another library: the keys join it
        kw = {"device": foreign[0].device} if hasattr(foreign[0], "device") else {}
        q = xp.asarray(np.asarray(q), **kw)
    if q.ndim != 2 or q.shape[0] < 2 or q.shape[1] != 4:
        raise ValueError(f"{where}: the key rotations must have shape (n, 4) with n >= 2; got {tuple(q.shape)}")
    times = _param(xp, times, where, "times", q)
    t = _param(xp, t, where, "t", q)
    if tuple(times.shape) != (q.shape[0],):
        raise ValueError(f"{where}: times must have shape {(q.shape[0],)}; got {tuple(times.shape)}")
    if not _policy.concrete_all(xp, xp.isfinite(times)) or not _policy.concrete_all(xp, times[1:] > times[:-1]):
        raise ValueError(f"{where}: times must be finite and strictly increasing")
    inside = xp.isfinite(t) & (t >= times[0]) & (t <= times[-1])
    if not _policy.concrete_all(xp, inside):
        lo, hi = float(times[0]), float(times[-1])
        raise ValueError(f"{where}: t must lie within [{lo!r}, {hi!r}] (no extrapolation)")
    n = q.shape[0]
    if xp is np:
        i = np.clip(np.searchsorted(times, t, side="right") - 1, 0, n - 2)
        t0, t1, q0, q1 = times[i], times[i + 1], q[i], q[i + 1]
        big = np.finfo(times.dtype).max / 4
    else:
        shape = tuple(t.shape)
        tf = xp.reshape(t, (-1,))
        i = xp.clip(xp.searchsorted(times, xp.astype(tf, times.dtype), side="right") - 1, min=0, max=n - 2)
        t0, t1 = xp.take(times, i, axis=0), xp.take(times, i + 1, axis=0)
        q0, q1 = xp.take(q, i, axis=0), xp.take(q, i + 1, axis=0)
        t = tf
        big = xp.finfo(times.dtype).max / 4
    # With both ends within a quarter of the largest number no difference
    # can overflow; beyond, the differences are formed from halves (exact
    # at such magnitudes), which leaves the ratio u as it is.
    half, one = (0.5, 1.0) if xp is np else (xp.asarray(0.5, dtype=t0.dtype), xp.asarray(1.0, dtype=t0.dtype))
    h = xp.where(xp.maximum(xp.abs(t0), xp.abs(t1)) > big, half, one)
    u = (t * h - t0 * h) / (t1 * h - t0 * h)
    u = u.astype(q.dtype, copy=False) if xp is np else xp.astype(u, q.dtype)
    out = quat_canonical(slerp(q0, q1, u))
    return out if xp is np else xp.reshape(out, (*shape, 4))


# issue 14 (mrp): modified Rodrigues parameters and powers


@_registry.checked
def mrp_from_quat(q_AB, /):
    """Modified Rodrigues parameters p = ε/(1 + η) = tan(θ/4) r of a quaternion.

    Signature: (4)->(3)

    The set with |p| ≤ 1 (the rotation by θ ∈ [0, π] of the canonical
    quaternion, η ≥ 0), as scipy's ``Rotation.as_mrp``; its shadow set
    −p/|p|² is :func:`shadow_mrp_from_quat`.  At a half turn (η = 0) |p| = 1
    and p is the canonical axis (first non-zero component positive).

    Parameters
    ----------
    q_AB : array_like, shape (..., 4)
        (w, x, y, z), any finite non-zero norm.

    Returns
    -------
    ndarray, shape (..., 3)
        |p| ≤ 1; ≈ ε/2 with full relative accuracy for tiny rotations.

    Examples
    --------
    >>> import rigidkit as rk
    >>> rk.mrp_from_quat(rk.quat_from_axis_angle(90, [0.0, 0.0, 1.0], degrees=True))  # tan(22.5°) z
    array([0.        , 0.        , 0.41421356])
    """
    r = _ROWS["mrp_from_quat"]
    try:
        return _call(r.uf, r.xp, q_AB)
    except _Invalid:
        r.invalid(r.uf, (q_AB,))


@_registry.checked
def shadow_mrp_from_quat(q_AB, /):
    """The shadow set p_s = −p/|p|² = −ε/(1 − η) of the modified Rodrigues parameters.

    Signature: (4)->(3)

    The MRP of −q (the same rotation, as the rotation by θ − 2π), |p_s| ≥ 1;
    computed as −(1 + η) ε/|ε|², with no cancellation near the identity.

    Parameters
    ----------
    q_AB : array_like, shape (..., 4)
        (w, x, y, z), any finite non-zero norm, not the identity.

    Returns
    -------
    ndarray, shape (..., 3)
        |p_s| = 1/tan(θ/4) ≥ 1 for θ ∈ (0, π] of the canonical quaternion.

    Raises
    ------
    ValueError
        At the identity, whose shadow set is at infinity (a rotation by 2π),
        and where |p_s| overflows the dtype (a rotation within about 4/max of
        the identity).

    Examples
    --------
    >>> import rigidkit as rk
    >>> rk.shadow_mrp_from_quat([0.0, 0.0, 0.0, 1.0])  # a half turn: p_s = −p
    array([-0., -0., -1.])
    """
    r = _ROWS["shadow_mrp_from_quat"]
    try:
        return _call(r.uf, r.xp, q_AB)
    except _Invalid:
        r.invalid(r.uf, (q_AB,))


@_registry.checked
def quat_from_mrp(p, /):
    """Canonical quaternion (1 − |p|², 2p)/(1 + |p|²) of modified Rodrigues parameters.

    Signature: (3)->(4)

    Either set is accepted (p and its shadow −p/|p|² give the same
    quaternion), as scipy's ``Rotation.from_mrp``; the result is canonical
    (w ≥ 0), where scipy's has w < 0 for |p| > 1.

    Parameters
    ----------
    p : array_like, shape (..., 3)
        Any finite vector (|p| = tan(θ/4)).

    Returns
    -------
    ndarray, shape (..., 4)
        (w, x, y, z), unit, w ≥ 0.

    Examples
    --------
    >>> import rigidkit as rk
    >>> rk.quat_from_mrp([0.0, 0.0, -1e300])  # a shadow set near 2π: the identity
    array([1.e+000, 0.e+000, 0.e+000, 2.e-300])
    """
    r = _ROWS["quat_from_mrp"]
    try:
        return _call(r.uf, r.xp, p)
    except _Invalid:
        r.invalid(r.uf, (p,))


@_registry.checked
def quat_pow(q, t, /):
    """The power q^t: the rotation by t·θ about the axis of q, along the shorter arc.

    Signature: (4),()->(4)

    (cos(tθ/2), sin(tθ/2) r) with (θ ∈ [0, π], r) the angle and axis of the
    canonical quaternion, as scipy's ``Rotation.__pow__``
    (``from_rotvec(t * as_rotvec())``): t = 0 gives the identity, an integer
    t the t-fold product (t < 0 of the inverse), and q^t at the identity is
    the identity.  At a half turn the axis is the canonical one (first
    non-zero component positive).  The error grows as eps·(1 + |t|θ), the
    condition of the problem.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        (w, x, y, z), any finite non-zero norm.
    t : array_like, shape (...)
        The exponent, any finite real; batch shapes broadcast.

    Returns
    -------
    ndarray, shape (..., 4)
        Unit, w = cos(tθ/2): continuous in t, not canonicalised (w < 0 where
        |t|θ > π).

    Examples
    --------
    >>> import numpy as np, rigidkit as rk
    >>> q = rk.quat_from_axis_angle(90, [0.0, 0.0, 1.0], degrees=True)
    >>> half = rk.quat_pow(q, 0.5)
    >>> bool(np.allclose(half, rk.quat_from_axis_angle(45, [0.0, 0.0, 1.0], degrees=True)))
    True
    """
    r = _ROWS["quat_pow"]
    try:
        return _call(r.uf, r.xp, q, t)
    except _Invalid:
        r.invalid(r.uf, (q, t))
