"""Axis-angle and rotation vectors: the lecture's direct problem R(θ, r) and
Rodrigues' formula, the inverse problem with its whole solution set, and the
exponential and logarithm of SO(3) as rotation vectors.

Conventions: the angle θ is positive counter-clockwise about the axis r
(right-hand rule, the lecture's "observer with the head on the arrow"); axes
of any finite non-zero length are normalised; a zero axis is accepted only with
θ = 0.  Canonical answers have θ ∈ [0, π]; rotation vectors θ r have norm
≤ π.  At the identity the axis is undefined and returned as the zero vector
(so that ``matrix_from_axis_angle(0.0, [0, 0, 0])`` rebuilds it);
:func:`axis_angle_solutions` reports it as ``Status.AXIS_UNDEFINED``.

Half turns, one rule: where cos(θ/2) ≤ eps of the dtype (θ ≥ π − 2 eps, the
status ``Status.HALF_TURN``) every canonical answer (:func:`axis_angle_from_matrix`,
:func:`axis_angle_from_quat`, the rotation vectors, the first solution of
:func:`axis_angle_solutions`, and :func:`transform_log`'s ω) is θ = π exactly
with the axis whose first non-zero component is positive.

Every function that takes or returns an angle has ``degrees=False``; with
``degrees=True`` the angle (the norm of a rotation vector) is in degrees and
the kernels reduce it exactly, so multiples of 90° give exact results.
"""

from __future__ import annotations

from typing import NamedTuple

from . import _dispatch, _errors, _policy, _registry

__all__ = [
    "AxisAngle",
    "AxisAngleSolutions",
    "matrix_from_axis_angle",
    "axis_angle_apply",
    "axis_angle_from_matrix",
    "axis_angle_solutions",
    "axis_angle_from_quat",
    "matrix_from_rotvec",
    "rotvec_from_matrix",
    "quat_from_rotvec",
    "rotvec_from_quat",
]

_call = _dispatch.call
_Invalid = _dispatch.InvalidInput
_ROWS = _registry.ROWS
_tol = _policy.tolerance


class AxisAngle(NamedTuple):
    """The canonical answer of an inverse problem: ``angle`` (...) in [0, π]
    and the unit ``axis`` (..., 3), the zero vector where θ = 0.

    Examples
    --------
    >>> import rigidkit as rk
    >>> rk.axis_angle_from_matrix(rk.rotz(90, degrees=True), degrees=True)
    AxisAngle(angle=np.float64(90.0), axis=array([0., 0., 1.]))
    """

    angle: object
    axis: object


class AxisAngleSolutions(NamedTuple):
    """Both solutions of the inverse problem and the status of each element:
    ``angle`` (..., 2), ``axis`` (..., 2, 3), ``status`` (...) of
    :class:`rigidkit.Status` codes (int8).

    Examples
    --------
    >>> import rigidkit as rk
    >>> rk.axis_angle_solutions(rk.rotz(90, degrees=True), degrees=True)
    AxisAngleSolutions(angle=array([ 90., -90.]), axis=array([[ 0.,  0.,  1.],
           [ 0.,  0., -1.]]), status=np.int8(0))
    """

    angle: object
    axis: object
    status: object


@_registry.checked
def matrix_from_axis_angle(angle, axis, /, *, degrees=False):
    """The direct problem: R(θ, r) = r rᵀ + (I − r rᵀ) cos θ + S(r) sin θ.

    Signature: (),(3)->(3,3)

    Accurate entry by entry near θ = 0: 1 − cos θ is computed as 2 sin²(θ/2),
    so the off-diagonal entries keep full relative accuracy for any small θ.
    Equivalent to the lecture's C R_z(θ) Cᵀ with C = [n s r].

    Parameters
    ----------
    angle : array_like, shape (...)
        θ in radians (degrees with ``degrees=True``).
    axis : array_like, shape (..., 3)
        Any finite non-zero length (normalised); zero only with θ = 0.
    degrees : bool, optional
        ``angle`` is in degrees (default radians), reduced exactly in the
        kernel: multiples of 90° about a coordinate axis give exact zeros
        and ones.

    Returns
    -------
    ndarray, shape (..., 3, 3)

    Examples
    --------
    >>> import numpy as np, rigidkit as rk
    >>> bool(np.allclose(rk.matrix_from_axis_angle(0.3, [0, 0, 2.0]), rk.rotz(0.3)))
    True
    >>> rk.matrix_from_axis_angle(90, [0, 0, 1.0], degrees=True)   # exact
    array([[ 0., -1.,  0.],
           [ 1.,  0.,  0.],
           [ 0.,  0.,  1.]])
    """
    if degrees is not False and degrees is not True:  # identity tests: the fast path pays nothing
        degrees = _errors.flag("matrix_from_axis_angle", "degrees", degrees)
    r = _ROWS["matrix_from_axis_angle"]
    uf, xf = (r.uf_deg, r.xp_deg) if degrees else (r.uf, r.xp)
    try:
        return _call(uf, xf, angle, axis)
    except _Invalid:
        r.invalid(uf, (angle, axis))


@_registry.checked
def axis_angle_apply(angle, axis, v, /, *, degrees=False):
    """Rotate vectors by θ about r with Rodrigues' formula,
    v' = v cos θ + (r × v) sin θ + (1 − cos θ)(rᵀv) r, without forming R.

    Signature: (),(3),(3)->(3)

    Parameters
    ----------
    angle : array_like, shape (...)
    axis : array_like, shape (..., 3)
    v : array_like, shape (..., 3)
        Batch shapes broadcast.
    degrees : bool, optional
        ``angle`` is in degrees (default radians), reduced exactly in the
        kernel: multiples of 90° about a coordinate axis give exact zeros
        and ones.

    Returns
    -------
    ndarray, shape (..., 3)
        R(θ, r) v.

    Examples
    --------
    >>> import numpy as np, rigidkit as rk
    >>> np.round(rk.axis_angle_apply(np.pi / 2, [0, 0, 1.0], [1.0, 0, 0]), 12) + 0.0
    array([0., 1., 0.])
    """
    if degrees is not False and degrees is not True:  # identity tests: the fast path pays nothing
        degrees = _errors.flag("axis_angle_apply", "degrees", degrees)
    r = _ROWS["axis_angle_apply"]
    uf, xf = (r.uf_deg, r.xp_deg) if degrees else (r.uf, r.xp)
    try:
        return _call(uf, xf, angle, axis, v)
    except _Invalid:
        r.invalid(uf, (angle, axis, v))


@_registry.checked
def axis_angle_from_matrix(R_AB, /, *, degrees=False, tol=None):
    """The inverse problem, canonical answer: (θ, r) with θ ∈ [0, π].

    Signature: (3,3),()->(),(3)

    θ comes from an atan2 (never from arccos((tr R − 1)/2), which loses
    accuracy as θ → 0); the axis from the skew part R − Rᵀ when tr R is the
    largest pivot, otherwise from the largest column of the symmetric part
    R + Rᵀ − (tr R − 1) I ∝ r rᵀ with the sign fixed by the skew part
    (Shepperd's method, through the quaternion).  At the identity θ = 0 and
    the axis is the zero vector.  For both solutions and the status, see
    :func:`axis_angle_solutions`.

    Parameters
    ----------
    R_AB : array_like, shape (..., 3, 3)
        A rotation (:func:`is_rotation` with ``tol``).
    degrees : bool, optional
        Return the angle in degrees, in [0, 180] (exact for multiples of 90°
        about a coordinate axis).
    tol : float, optional
        Default :func:`rotation_tolerance`.

    Returns
    -------
    AxisAngle
        ``angle`` (...) in [0, π] and ``axis`` (..., 3), unit (zero at the
        identity).  At a half turn (``Status.HALF_TURN``: cos(θ/2) ≤ eps of
        the dtype) the angle is π exactly and the axis the canonical one of
        ±r: its first non-zero component is positive.

    Examples
    --------
    >>> import rigidkit as rk
    >>> angle, axis = rk.axis_angle_from_matrix(rk.rotz(-0.5))
    >>> float(angle), axis
    (0.5, array([ 0.,  0., -1.]))
    """
    tol = _tol("axis_angle_from_matrix", R_AB, tol)
    if degrees is not False and degrees is not True:  # identity tests: the fast path pays nothing
        degrees = _errors.flag("axis_angle_from_matrix", "degrees", degrees)
    r = _ROWS["axis_angle_from_matrix"]
    uf, xf = (r.uf_deg, r.xp_deg) if degrees else (r.uf, r.xp)
    try:
        return AxisAngle(*_call(uf, xf, R_AB, tol))
    except _Invalid:
        r.invalid(uf, (R_AB,), tol)


@_registry.checked
def axis_angle_solutions(R_AB, /, *, degrees=False, tol=None):
    """The whole solution set of the inverse problem, with a status per element.

    Signature: (3,3),()->(2),(2,3),()

    As the lecture derives it:

    - regular case (``Status.REGULAR``): (θ, r) and (−θ, −r), θ ∈ (0, π);
    - θ = π (``Status.HALF_TURN``): (π, r) and (π, −r), the relative signs of
      r's components fixed by the off-diagonal products
      (r_x r_y = R₁₂/2, ...) and exact zeros of r kept exact; the first
      solution is the canonical answer (first non-zero component of r
      positive), as :func:`axis_angle_from_matrix` returns it.  Declared
      when cos(θ/2) ≤ eps of the dtype (θ ≥ π − 2 eps): a matrix rounded
      from an exact half turn has cos(θ/2) ≲ eps/2;
    - θ = 0 (``Status.AXIS_UNDEFINED``): no solution for r; both angles 0 and
      both axes the zero vector.  Exact: a rotation with a non-zero skew part,
      however small, has its axis to full relative accuracy.

    Parameters
    ----------
    R_AB : array_like, shape (..., 3, 3)
    degrees : bool, optional
        Return the angles in degrees.
    tol : float, optional
        Orthonormality tolerance, default :func:`rotation_tolerance`.

    Returns
    -------
    AxisAngleSolutions
        ``angle`` (..., 2), ``axis`` (..., 2, 3), ``status`` (...) int8.

    Examples
    --------
    The lecture's homework:

    >>> import numpy as np, rigidkit as rk
    >>> s = np.sqrt(0.5)
    >>> sol = rk.axis_angle_solutions([[-1, 0, 0], [0, -s, -s], [0, -s, s]])
    >>> sol.angle, rk.Status(sol.status).name
    (array([3.14159265, 3.14159265]), 'HALF_TURN')
    >>> sol.axis
    array([[ 0.        ,  0.38268343, -0.92387953],
           [ 0.        , -0.38268343,  0.92387953]])
    """
    tol = _tol("axis_angle_solutions", R_AB, tol)
    if degrees is not False and degrees is not True:  # identity tests: the fast path pays nothing
        degrees = _errors.flag("axis_angle_solutions", "degrees", degrees)
    r = _ROWS["axis_angle_solutions"]
    uf, xf = (r.uf_deg, r.xp_deg) if degrees else (r.uf, r.xp)
    try:
        return AxisAngleSolutions(*_call(uf, xf, R_AB, tol))
    except _Invalid:
        r.invalid(uf, (R_AB,), tol)


@_registry.checked
def axis_angle_from_quat(q_AB, /, *, degrees=False):
    """Canonical (θ, r) of a quaternion: θ = 2 atan2(|ε|, η) ∈ [0, π] for the
    canonical sign of q (η ≥ 0), r = ε/|ε|; the zero axis at the identity.

    Signature: (4)->(),(3)

    Parameters
    ----------
    q_AB : array_like, shape (..., 4)
        (w, x, y, z), any finite non-zero norm.
    degrees : bool, optional
        Return the angle in degrees, in [0, 180].

    Returns
    -------
    AxisAngle
        At a half turn (w ≤ eps of the dtype after normalisation) the angle
        is π exactly and the axis has its first non-zero component positive.

    Examples
    --------
    >>> import numpy as np, rigidkit as rk
    >>> angle, axis = rk.axis_angle_from_quat([0.0, 0.0, -1.0, 0.0])   # a half turn about ∓y
    >>> float(angle) == np.pi, axis
    (True, array([0., 1., 0.]))
    """
    if degrees is not False and degrees is not True:  # identity tests: the fast path pays nothing
        degrees = _errors.flag("axis_angle_from_quat", "degrees", degrees)
    r = _ROWS["axis_angle_from_quat"]
    uf, xf = (r.uf_deg, r.xp_deg) if degrees else (r.uf, r.xp)
    try:
        return AxisAngle(*_call(uf, xf, q_AB))
    except _Invalid:
        r.invalid(uf, (q_AB,))


@_registry.checked
def matrix_from_rotvec(rotvec, /, *, degrees=False):
    """The exponential map of SO(3): the rotation by θ = |v| about v/|v|.

    Signature: (3)->(3,3)

    |v| is formed without overflow or underflow: norms of 1e-300 keep full
    relative accuracy, and a norm of 1e160 is a valid rotation.

    Parameters
    ----------
    rotvec : array_like, shape (..., 3)
    degrees : bool, optional
        The norm of ``rotvec`` is the angle in degrees (multiples of 90°
        along a coordinate axis give exact matrices).

    Returns
    -------
    ndarray, shape (..., 3, 3)

    Examples
    --------
    >>> import numpy as np, rigidkit as rk
    >>> bool(np.allclose(rk.matrix_from_rotvec([0, 0.3, 0]), rk.roty(0.3)))
    True
    """
    if degrees is not False and degrees is not True:  # identity tests: the fast path pays nothing
        degrees = _errors.flag("matrix_from_rotvec", "degrees", degrees)
    r = _ROWS["matrix_from_rotvec"]
    uf, xf = (r.uf_deg, r.xp_deg) if degrees else (r.uf, r.xp)
    try:
        return _call(uf, xf, rotvec)
    except _Invalid:
        r.invalid(uf, (rotvec,))


@_registry.checked
def rotvec_from_matrix(R_AB, /, *, degrees=False, tol=None):
    """The logarithm of SO(3): the canonical rotation vector θ r, θ ∈ [0, π].

    Signature: (3,3),()->(3)

    Parameters
    ----------
    R_AB : array_like, shape (..., 3, 3)
    degrees : bool, optional
        Return θ r with θ in degrees (norm ≤ 180).
    tol : float, optional
        Orthonormality tolerance, default :func:`rotation_tolerance`.

    Returns
    -------
    ndarray, shape (..., 3)
        Norm ≤ π; the zero vector at the identity; at a half turn
        (``Status.HALF_TURN``) exactly π r with the canonical r (first
        non-zero component positive).

    Examples
    --------
    >>> import rigidkit as rk
    >>> rk.rotvec_from_matrix(rk.rotz(90, degrees=True), degrees=True)
    array([ 0.,  0., 90.])
    """
    tol = _tol("rotvec_from_matrix", R_AB, tol)
    if degrees is not False and degrees is not True:  # identity tests: the fast path pays nothing
        degrees = _errors.flag("rotvec_from_matrix", "degrees", degrees)
    r = _ROWS["rotvec_from_matrix"]
    uf, xf = (r.uf_deg, r.xp_deg) if degrees else (r.uf, r.xp)
    try:
        return _call(uf, xf, R_AB, tol)
    except _Invalid:
        r.invalid(uf, (R_AB,), tol)


@_registry.checked
def quat_from_rotvec(rotvec, /, *, degrees=False):
    """Canonical quaternion {cos(θ/2), sin(θ/2) v/θ} of a rotation vector, θ = |v|.

    Signature: (3)->(4)

    Parameters
    ----------
    rotvec : array_like, shape (..., 3)
    degrees : bool, optional
        The norm of ``rotvec`` is the angle in degrees (w = 0 exactly at 180°).

    Returns
    -------
    ndarray, shape (..., 4)
        (w, x, y, z), w ≥ 0.

    Examples
    --------
    >>> import rigidkit as rk
    >>> rk.quat_from_rotvec([1e-300, 0.0, 0.0])
    array([1.e+000, 5.e-301, 0.e+000, 0.e+000])
    """
    if degrees is not False and degrees is not True:  # identity tests: the fast path pays nothing
        degrees = _errors.flag("quat_from_rotvec", "degrees", degrees)
    r = _ROWS["quat_from_rotvec"]
    uf, xf = (r.uf_deg, r.xp_deg) if degrees else (r.uf, r.xp)
    try:
        return _call(uf, xf, rotvec)
    except _Invalid:
        r.invalid(uf, (rotvec,))


@_registry.checked
def rotvec_from_quat(q_AB, /, *, degrees=False):
    """Canonical rotation vector (norm ≤ π) of a quaternion.

    Signature: (4)->(3)

    Parameters
    ----------
    q_AB : array_like, shape (..., 4)
        (w, x, y, z), any finite non-zero norm.
    degrees : bool, optional
        Return θ r with θ in degrees (norm ≤ 180).

    Returns
    -------
    ndarray, shape (..., 3)
        θ r with θ = 2 atan2(|ε|, |η|); ≈ 2ε with full relative accuracy for
        tiny rotations; at a half turn exactly π r with the canonical r.

    Examples
    --------
    A half turn about −z is given as π about +z (the canonical axis):

    >>> import rigidkit as rk
    >>> rk.rotvec_from_quat([0.0, 0.0, 0.0, -1.0])
    array([0.        , 0.        , 3.14159265])
    """
    if degrees is not False and degrees is not True:  # identity tests: the fast path pays nothing
        degrees = _errors.flag("rotvec_from_quat", "degrees", degrees)
    r = _ROWS["rotvec_from_quat"]
    uf, xf = (r.uf_deg, r.xp_deg) if degrees else (r.uf, r.xp)
    try:
        return _call(uf, xf, q_AB)
    except _Invalid:
        r.invalid(uf, (q_AB,))
