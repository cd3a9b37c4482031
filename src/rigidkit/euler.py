"""Euler and roll-pitch-yaw angles: all 24 conventions, the direct problem
(angles → matrix or quaternion) and the inverse problem with its whole
solution set and a per-element status.

Conventions (as scipy's ``Rotation.from_euler``): ``seq`` is three letters
from x, y, z with no axis repeated consecutively, the 6 Tait–Bryan sequences
(xyz, xzy, yxz, yzx, zxy, zyx) and the 6 proper Euler sequences (xyx, xzx,
yxy, yzy, zxz, zyz).  Uppercase is intrinsic (rotating axes): ``"ZYX"`` with
angles (α, β, γ) is R_z(α) R_y(β) R_x(γ), first about z, then about the new
y, then about the newest x.  Lowercase is extrinsic (fixed axes): ``"xyz"``
with (α, β, γ) is R_z(γ) R_y(β) R_x(α), first about the fixed x, then the
fixed y, then the fixed z; it is the same rotation as ``"ZYX"`` with
(γ, β, α).  Roll-pitch-yaw (roll φ about x, pitch θ about y, yaw ψ about z)
is ``"ZYX"`` with (ψ, θ, φ), or ``"xyz"`` with (φ, θ, ψ).  Angles are in
radians unless ``degrees=True``.

Canonical answers of the inverse problem: the middle angle in [−π/2, π/2]
for Tait–Bryan sequences and in [0, π] for proper Euler sequences; the first
and third angles in (−π, π] (degrees: [−90, 90], [0, 180], (−180, 180]).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from . import _dispatch, _errors, _policy, _registry
from ._kernels._gufuncs import EULER_LOCK_SIGMA, EULER_SEQUENCE_CODES
from ._status import Status

__all__ = [
    "EulerSolutions",
    "matrix_from_euler",
    "quat_from_euler",
    "euler_from_matrix",
    "euler_from_quat",
    "euler_solutions",
]

_call = _dispatch.call
_Invalid = _dispatch.InvalidInput
_ROWS = _registry.ROWS
_tol = _policy.tolerance

# The code of each of the 24 sequences, as the kernels define it (euler_seq_code in _kernels/euler.hpp).
_SEQ_CODES = {name: float(code) for name, code in EULER_SEQUENCE_CODES.items()}


def _seq_code(func, seq, data, data_name):
    """The kernels' code of ``seq``, or a ValueError that lists the valid
    sequences (and, for ``func("ZYX", angles)``, scipy's order, says that
    the data come first)."""
    code = _SEQ_CODES.get(seq) if isinstance(seq, str) else None
    if code is None:
        swapped = isinstance(data, str) and data in _SEQ_CODES
        hint = (
            f" (the data come first: {func}({data_name}, seq); scipy's Rotation.from_euler takes seq first)"
            if swapped
            else ""
        )
        raise ValueError(
            f"{func}: seq must be three letters from x, y, z with no axis repeated consecutively, "
            "all uppercase (intrinsic, rotating axes, e.g. 'ZYX') or all lowercase (extrinsic, fixed "
            "axes, e.g. 'xyz'): the Tait-Bryan sequences xyz, xzy, yxz, yzx, zxy, zyx and the proper "
            f"Euler sequences xyx, xzx, yxy, yzy, zxz, zyz; got {seq!r}{hint}"
        )
    return code



class EulerSolutions(NamedTuple):
    """Both Euler-angle branches and the status of each element: ``angles``
    (..., 2, 3) in radians (degrees with ``degrees=True``), ``status`` (...) of :class:`rigidkit.Status`
    codes (int8: ``REGULAR`` or ``GIMBAL_LOCK``), and ``sigma`` (...) int8:
    at gimbal lock the sign σ = ±1 for which only u1 + σ·u3 (the first and
    third angles) is determined, 0 at a regular element (both are).

    Examples
    --------
    >>> import rigidkit as rk
    >>> sol = rk.euler_solutions(rk.rotz(30, degrees=True), "ZYX", degrees=True)
    >>> sol.angles
    array([[  30.,    0.,    0.],
           [-150.,  180.,  180.]])
    >>> rk.Status(sol.status).name, int(sol.sigma)
    ('REGULAR', 0)
    >>> sol = rk.euler_solutions(rk.roty(90, degrees=True), "ZYX")
    >>> rk.Status(sol.status).name, int(sol.sigma)       # only α − γ is determined
    ('GIMBAL_LOCK', -1)
    """

    angles: object
    status: object
    sigma: object


_GIMBAL_LOCK = int(Status.GIMBAL_LOCK)


def _sigma(seq, angles, status, degrees):
    """σ per element (int8) at GIMBAL_LOCK, 0 elsewhere: the kernel's
    ``EULER_LOCK_SIGMA[seq]`` = (σ at the lock with sin β > 0 (Tait–Bryan,
    β = +π/2) or cos β > 0 (proper, β = 0), σ at the other lock), picked by
    row 0's middle angle."""
    if isinstance(status, (np.ndarray, np.generic)):
        locked = status == _GIMBAL_LOCK
        if not locked.any():  # the common case, on the path of every call: no lock, σ = 0
            return np.zeros_like(status)[()]
    xp = _policy.namespace(angles)
    beta = angles[..., 0, 1]
    first, other = EULER_LOCK_SIGMA[seq]
    quarter = 90.0 if degrees else math.pi / 2
    # At the lock β is within an eps of ±π/2 (Tait–Bryan) or of 0 or π (proper).
    positive = (beta < quarter) if seq[0].lower() == seq[2].lower() else (beta > 0)
    one = xp.ones_like(status)
    sigma = xp.where(positive, first * one, other * one)
    sigma = xp.where(status == _GIMBAL_LOCK, sigma, 0 * one)
    return sigma[()] if xp is np else sigma


@_registry.checked
def matrix_from_euler(angles, seq, /, *, degrees=False):
    """Rotation matrix of Euler angles in any of the 24 conventions.

    Signature: (3),()->(3,3)

    The product of the three elementary rotations: for an intrinsic ``seq``
    "IJK", R = R_I(α) R_J(β) R_K(γ); for an extrinsic "ijk",
    R = R_k(γ) R_j(β) R_i(α) (see the module docstring).  Exactly scipy's
    ``Rotation.from_euler(seq, angles).as_matrix()`` up to rounding.  In
    degrees, multiples of 90 give exact matrices.

    Parameters
    ----------
    angles : array_like, shape (..., 3)
        (α, β, γ) in the order of ``seq``; any finite values.
    seq : str
        One of the 24 conventions, e.g. ``"ZYX"`` (intrinsic) or ``"xyz"``
        (extrinsic).
    degrees : bool, optional
        Angles in degrees instead of radians.

    Returns
    -------
    ndarray, shape (..., 3, 3)

    Examples
    --------
    >>> import numpy as np, rigidkit as rk
    >>> R = rk.matrix_from_euler([0.3, -0.2, 0.1], "ZYX")
    >>> bool(np.allclose(R, rk.rotz(0.3) @ rk.roty(-0.2) @ rk.rotx(0.1)))
    True
    >>> rk.matrix_from_euler([90, 0, 0], "zyx", degrees=True)   # exact: R_z(90°)
    array([[ 0., -1.,  0.],
           [ 1.,  0.,  0.],
           [ 0.,  0.,  1.]])
    """
    code = _seq_code("matrix_from_euler", seq, angles, "angles")
    if degrees is not False and degrees is not True:  # identity tests: the fast path pays nothing
        degrees = _errors.flag("matrix_from_euler", "degrees", degrees)
    r = _ROWS["matrix_from_euler"]
    uf, xf = (r.uf_deg, r.xp_deg) if degrees else (r.uf, r.xp)
    try:
        return _call(uf, xf, angles, code)
    except _Invalid:
        r.invalid(uf, (angles,))


@_registry.checked
def quat_from_euler(angles, seq, /, *, degrees=False):
    """Canonical unit quaternion (w, x, y, z), w ≥ 0, of Euler angles.

    Signature: (3),()->(4)

    q = q_I(α) ⊗ q_J(β) ⊗ q_K(γ) for an intrinsic ``seq`` "IJK" (and in the
    reverse order for an extrinsic one), with q_n(θ) = (cos θ/2, sin θ/2 e_n).

    Parameters
    ----------
    angles : array_like, shape (..., 3)
    seq : str
        One of the 24 conventions (see :func:`matrix_from_euler`).
    degrees : bool, optional

    Returns
    -------
    ndarray, shape (..., 4)

    Examples
    --------
    >>> import numpy as np, rigidkit as rk
    >>> q = rk.quat_from_euler([0.3, -0.2, 0.1], "ZYX")
    >>> bool(np.allclose(rk.matrix_from_quat(q), rk.matrix_from_euler([0.3, -0.2, 0.1], "ZYX")))
    True
    """
    code = _seq_code("quat_from_euler", seq, angles, "angles")
    if degrees is not False and degrees is not True:  # identity tests: the fast path pays nothing
        degrees = _errors.flag("quat_from_euler", "degrees", degrees)
    r = _ROWS["quat_from_euler"]
    uf, xf = (r.uf_deg, r.xp_deg) if degrees else (r.uf, r.xp)
    try:
        return _call(uf, xf, angles, code)
    except _Invalid:
        r.invalid(uf, (angles,))


@_registry.checked
def euler_from_matrix(R_AB, seq, /, *, degrees=False, tol=None):
    """Canonical Euler angles of a rotation matrix.

    Signature: (3,3),(),()->(3)

    One method for all 24 conventions, every angle one atan2 of matrix
    entries (Shuster & Markley's matrix form; near gimbal lock the determined
    combination of the first and third angles from 2×2 block sums, the matrix
    form of Bernardes & Viollet's half-angle pairs, PLoS ONE 2022).  The
    middle angle is in [−π/2, π/2] (Tait–Bryan) or [0, π] (proper Euler), the
    first and third in (−π, π].  Of the two branches (see
    :func:`euler_solutions`) this is the one with the middle angle in that
    range.  The angles rebuild R (:func:`matrix_from_euler`) to within 4 eps
    for a matrix rounded from an exact rotation, in every regime: near gimbal
    lock, where the split between the first and third angles is ill
    conditioned, the third is taken as the determined combination minus the
    first, so any error of the split cancels in R.  At the lock (the middle
    angle within about an eps of ±π/2, or of 0 or π for proper Euler
    sequences) the third angle is 0 and the first carries the determined
    combination, as in :func:`euler_solutions`.  No warning is ever emitted:
    :func:`euler_solutions` reports the lock per element.

    Parameters
    ----------
    R_AB : array_like, shape (..., 3, 3)
        A rotation (:func:`is_rotation` with ``tol``).
    seq : str
        One of the 24 conventions (see :func:`matrix_from_euler`).
    degrees : bool, optional
        Angles in degrees instead of radians.
    tol : float, optional
        Orthonormality tolerance, default :func:`rotation_tolerance`.

    Returns
    -------
    ndarray, shape (..., 3)

    Examples
    --------
    >>> import numpy as np, rigidkit as rk
    >>> R = rk.matrix_from_euler([0.3, -0.2, 0.1], "ZYX")
    >>> np.round(rk.euler_from_matrix(R, "ZYX"), 12)
    array([ 0.3, -0.2,  0.1])
    >>> rk.euler_from_matrix(rk.roty(np.pi / 2), "ZYX", degrees=True)   # gimbal lock
    array([ 0., 90.,  0.])
    """
    code = _seq_code("euler_from_matrix", seq, R_AB, "R_AB")
    tol = _tol("euler_from_matrix", R_AB, tol)
    if degrees is not False and degrees is not True:  # identity tests: the fast path pays nothing
        degrees = _errors.flag("euler_from_matrix", "degrees", degrees)
    r = _ROWS["euler_from_matrix"]
    uf, xf = (r.uf_deg, r.xp_deg) if degrees else (r.uf, r.xp)
    try:
        return _call(uf, xf, R_AB, code, tol)
    except _Invalid:
        r.invalid(uf, (R_AB,), tol)


@_registry.checked
def euler_from_quat(q_AB, seq, /, *, degrees=False):
    """Canonical Euler angles of a quaternion (w, x, y, z), any finite non-zero
    norm and either sign: :func:`euler_from_matrix` of its matrix, formed in
    double-double (as good as the exact R(q) rounded entry by entry, where
    :func:`matrix_from_quat` is within a few eps).

    Signature: (4),()->(3)

    Parameters
    ----------
    q_AB : array_like, shape (..., 4)
    seq : str
    degrees : bool, optional

    Returns
    -------
    ndarray, shape (..., 3)

    Examples
    --------
    >>> import numpy as np, rigidkit as rk
    >>> q = rk.quat_from_euler([10.0, 20.0, 30.0], "xyz", degrees=True)
    >>> np.round(rk.euler_from_quat(q, "xyz", degrees=True), 10)
    array([10., 20., 30.])
    """
    code = _seq_code("euler_from_quat", seq, q_AB, "q_AB")
    if degrees is not False and degrees is not True:  # identity tests: the fast path pays nothing
        degrees = _errors.flag("euler_from_quat", "degrees", degrees)
    r = _ROWS["euler_from_quat"]
    uf, xf = (r.uf_deg, r.xp_deg) if degrees else (r.uf, r.xp)
    try:
        return _call(uf, xf, q_AB, code)
    except _Invalid:
        r.invalid(uf, (q_AB,))


@_registry.checked
def euler_solutions(R_AB, seq, /, *, degrees=False, tol=None):
    """Both branches of the inverse problem, with a status per element.

    Signature: (3,3),(),()->(2,3),()

    - Regular case (``Status.REGULAR``): row 0 is the canonical answer
      (:func:`euler_from_matrix`) (α, β, γ); row 1 the other branch,
      (α + π, π − β, γ + π) for Tait–Bryan sequences and (α + π, −β, γ + π)
      for proper Euler sequences, wrapped into (−π, π].  Both rebuild R.
    - Gimbal lock (``Status.GIMBAL_LOCK``): the middle angle β is at ±π/2
      (Tait–Bryan) or at 0 or π (proper Euler), where R depends on the first
      and third angles (u1, u3) only through u1 + σ u3, a one-parameter family
      of solutions (u1 + t, β, u3 − σ t).  For proper sequences σ = +1 at
      β = 0 (the sum is determined) and σ = −1 at β = π (the difference).
      For Tait–Bryan sequences σ = p at β = +π/2 and −p at β = −π/2 for an
      intrinsic ``seq``, the opposite for an extrinsic one, where p = +1 for
      the cyclic sequences (xyz, yzx, zxy) and −1 for the others; e.g. for
      "ZYX" at β = +π/2 only α − γ is determined.  Row 0 is the member with
      u3 = 0, row 1 the member with u1 = 0; both rebuild R.
      Declared when the middle angle is within about an eps of the dtype of
      the lock (sin of the distance ≤ eps), where the split of u1 and u3 is
      not determined to working precision; closer to the lock than that a
      rounded matrix cannot tell β from the lock.  Each row's β is the one
      that best fits R for its member (they may differ by an eps).

    Parameters
    ----------
    R_AB : array_like, shape (..., 3, 3)
    seq : str
        One of the 24 conventions (see :func:`matrix_from_euler`).
    degrees : bool, optional
        Angles in degrees instead of radians (the second branch's ±180 is
        then exact).
    tol : float, optional
        Orthonormality tolerance, default :func:`rotation_tolerance`.

    Returns
    -------
    EulerSolutions
        ``angles`` (..., 2, 3), ``status`` (...) int8, and ``sigma`` (...)
        int8: σ above at ``GIMBAL_LOCK``, 0 at ``REGULAR``.

    Examples
    --------
    >>> import numpy as np, rigidkit as rk
    >>> sol = rk.euler_solutions(rk.matrix_from_euler([0.3, 0.2, 0.1], "ZYX"), "ZYX")
    >>> np.round(sol.angles, 6), rk.Status(sol.status).name
    (array([[ 0.3     ,  0.2     ,  0.1     ],
           [-2.841593,  2.941593, -3.041593]]), 'REGULAR')
    >>> sol = rk.euler_solutions(rk.matrix_from_euler([0.5, np.pi / 2, 0.2], "ZYX"), "ZYX")
    >>> np.round(sol.angles, 6), rk.Status(sol.status).name   # only α − γ = 0.3 is determined
    (array([[ 0.3     ,  1.570796,  0.      ],
           [ 0.      ,  1.570796, -0.3     ]]), 'GIMBAL_LOCK')
    >>> int(sol.sigma)                                         # α + σγ with σ = −1
    -1
    """
    code = _seq_code("euler_solutions", seq, R_AB, "R_AB")
    tol = _tol("euler_solutions", R_AB, tol)
    if degrees is not False and degrees is not True:  # identity tests: the fast path pays nothing
        degrees = _errors.flag("euler_solutions", "degrees", degrees)
    r = _ROWS["euler_solutions"]
    uf, xf = (r.uf_deg, r.xp_deg) if degrees else (r.uf, r.xp)
    try:
        angles, status = _call(uf, xf, R_AB, code, tol)
    except _Invalid:
        r.invalid(uf, (R_AB,), tol)
    return EulerSolutions(angles, status, _sigma(seq, angles, status, degrees))
