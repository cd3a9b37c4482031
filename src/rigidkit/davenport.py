"""Davenport angles: rotations about three arbitrary axes, the direct problem
(angles → matrix or quaternion) and the inverse problem with both solutions
and a per-element gimbal-lock status, as :mod:`rigidkit.euler` for the 24
Euler conventions.

Conventions (as scipy's ``Rotation.from_davenport(axes, order, angles)`` and
``as_davenport(axes, order)``): ``axes`` is (3, 3), its rows the axes a1, a2,
a3, with a1 ⟂ a2 and a2 ⟂ a3 (a1 and a3 at any angle: a1 = a3 gives the
proper Euler sequences, a1 ⟂ a3 the Tait–Bryan ones).  ``order="intrinsic"``
(rotating axes) with angles (t1, t2, t3) is R = R(a1, t1) R(a2, t2) R(a3, t3);
``order="extrinsic"`` (fixed axes) is R = R(a3, t3) R(a2, t2) R(a1, t1).
R(a, t) is the rotation by t about the unit axis a.  Angles are in radians
unless ``degrees=True``.

Canonical answers of the inverse problem (scipy's): let (b1, b2, b3) be
(a1, a2, a3) for an intrinsic order and (a3, a2, a1) for an extrinsic one,
and λ = atan2(b1 · (b3 × b2), b1 · b3) ∈ (−π, π] the angle from b1 to b3
about −b2 (λ = 0 for proper Euler axes, ±π/2 for Tait–Bryan ones).  The
middle angle is in [−λ, π − λ] for λ ≥ 0 and in [−λ − π, −λ] for λ < 0 (for
the coordinate axes: [0, π] for proper sequences, [−π/2, π/2] for
Tait–Bryan ones, as :func:`rigidkit.euler_from_matrix`); the first and third
angles are in (−π, π] (degrees: the same ranges in degrees).

The method (Shuster & Markley, "Generalization of the Euler angles",
J. Astronaut. Sci. 51(2), 123–132, 2003): in the orthonormal frame
C = [b1 | b2 | b1 × b2], b3 = R_y(λ) e_x, so R(b3, t) = C R_y(λ) R_x(t)
R_y(−λ) Cᵀ and

    Cᵀ R C R_y(λ) = R_x(u1) R_y(t2 + λ) R_x(u3),

the proper Euler sequence "XYX" (intrinsic order; "xyx" for extrinsic) with
the middle angle t2 + λ ∈ [0, π].  (For λ < 0, b2 is replaced by −b2, which
turns t2 into −t2 and λ into −λ.)  For π/4 < λ < 3π/4 the Tait–Bryan form
is used instead: b3 = −C R_y(μ) e_z with μ = λ − π/2, so Cᵀ R C R_y(μ) =
R_x(u1) R_y(t2 + μ) R_z(−u3) ("XYZ", or "zyx" extrinsic, with the angle
about b3 negated and σ with it).  For the coordinate axes C is then a signed
permutation and μ = 0, so the frame change is exact and the answers are the
Euler functions' to the rounding of their own formulas.  (|sin λ| ≤ 8 eps is
taken as λ = 0 or π, so that the branch does not hang on the sign of a
rounding error of the axes.)  The direct problem is the product of the
three elementary rotations (:func:`matrix_from_axis_angle`,
:func:`quat_from_axis_angle`); every inverse function is the matching
Euler function of :mod:`rigidkit.euler` (its kernels for NumPy and Dask, its
Array API code for the other backends), between two products with constant
matrices; the gimbal lock (the middle angle at −λ or π − λ, within about an
eps of the frame's Euler angle; the frame change adds its rounding, a few
eps, for axes other than the coordinate axes) and the two solutions are
Euler's, with the same status and σ (negated in the Tait–Bryan form).

``axes`` are a constant of the call: they are read as NumPy float64 (a
torch tensor or JAX array of axes is converted; a traced one cannot be),
each row divided by its norm (as scipy does), and rejected with a
ValueError when a row is zero or not finite, or when |a1 · a2| or
|a2 · a3| exceeds ``AXES_TOL`` = 1e-7 after the normalisation (scipy's
threshold).  The inverse problem builds its frame by Gram–Schmidt (b2 made
orthogonal to b1, b3's component along b2 dropped): exact for orthogonal
axes; for axes orthogonal only to δ the answer is that of the nearest
orthogonal axes, within about δ.
"""

from __future__ import annotations

import math

import numpy as np

from . import _errors, _policy
from . import axis_angle as _aa
from . import euler as _eu
from . import matrices as _mx
from . import quaternions as _q

__all__ = [
    "matrix_from_davenport",
    "quat_from_davenport",
    "davenport_from_matrix",
    "davenport_from_quat",
    "davenport_solutions",
]

#: Largest |a1 · a2| and |a2 · a3| of the normalised axes accepted (scipy's).
AXES_TOL = 1e-7

_TWO_PI_LO = 2.4492935982947064e-16  # 2π − fl(2π)


class _Frame:
    """The constants of one (axes, order): C, M = C R_y(μ) (and their
    transposes), the quaternion q_y(μ) of R_y(μ) and its conjugate (None for
    μ = 0), the offset μ of
    the middle angle (radians and degrees), the sign s of the middle angle
    (−1 where b2 was flipped), the Euler sequence, and ``tb``: the
    Tait–Bryan form (the angle about b3 negated, σ negated)."""

    __slots__ = ("axes", "C", "M", "Ct", "MT", "qy", "qy_conj", "mu", "mu_deg", "sign", "seq", "tb", "extrinsic")


def _order(func, order):
    if order in ("intrinsic", "i"):
        return False
    if order in ("extrinsic", "e"):
        return True
    raise ValueError(f"{func}: order must be 'intrinsic' (rotating axes) or 'extrinsic' (fixed axes); got {order!r}")


_CACHE: dict = {}

# |sin λ| at or below this is λ = 0 or π (a3 = ±a1 to the rounding of the
# axes): the branch of the middle angle (scipy's λ ≥ 0 or λ < 0) must not
# hang on the sign of a rounding error.
_SNAP = 8 * np.finfo(np.float64).eps


def _frame(func, axes, order):
    """The frame of ``axes`` (validated) and ``order``."""
    extrinsic = _order(func, order)
    if isinstance(axes, str):
        raise TypeError(f"{func}: axes must be a (3, 3) array of real numbers, its rows the three axes; got {axes!r}")
    if _policy.is_traced(axes):
        raise TypeError(f"{func}: axes must be concrete (they are a constant of the call); got a traced array")
    if type(axes) is np.ndarray and axes.dtype == np.float64 and axes.shape == (3, 3):  # the common case, first
        key = (axes.tobytes(), extrinsic)
        f = _CACHE.get(key)
        if f is not None:
            return f
    try:
        a = np.asarray(axes.detach().cpu() if hasattr(axes, "detach") else axes)
    except (TypeError, ValueError) as e:
        raise ValueError(f"{func}: axes must be a (3, 3) array of real numbers ({e})") from None
    if a.dtype.kind not in "fiub":
        raise TypeError(f"{func}: axes must be real numbers; got dtype {a.dtype}")
    if a.shape != (3, 3):
        raise ValueError(f"{func}: axes must have shape (3, 3), its rows the three axes a1, a2, a3; got shape {a.shape}")
    a = a.astype(np.float64)
    key = (a.tobytes(), extrinsic)
    f = _CACHE.get(key)
    if f is not None:
        return f
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{func}: axes must be finite; got {a.tolist()}")
    n = np.sqrt(np.sum(a * a, axis=1))
    if np.any(n == 0):
        raise ValueError(f"{func}: axis a{int(np.argmin(n)) + 1} is zero")
    a = a / n[:, None]
    d12, d23 = abs(float(a[0] @ a[1])), abs(float(a[1] @ a[2]))
    if d12 > AXES_TOL or d23 > AXES_TOL:
        which = "a1 and a2" if d12 > AXES_TOL else "a2 and a3"
        raise ValueError(
            f"{func}: consecutive axes must be orthogonal: {which} have |cos| = {max(d12, d23):.3g} "
            f"> {AXES_TOL} (after normalising the rows)"
        )
    b1, b2, b3 = (a[2], a[1], a[0]) if extrinsic else (a[0], a[1], a[2])
    # Gram–Schmidt (a no-op for exactly orthogonal axes: the dot product is then 0).
    d = float(b1 @ b2)
    if d != 0.0:
        b2 = b2 - d * b1
        b2 = b2 / math.sqrt(float(b2 @ b2))
    c = np.cross(b1, b2)
    cl, sl = float(b1 @ b3), -float(c @ b3)  # b3 in the frame: (cos λ, ·, −sin λ)
    if abs(sl) <= _SNAP:
        cl, sl = math.copysign(1.0, cl), 0.0
    h = math.hypot(cl, sl)
    cl, sl = cl / h, sl / h  # exact for the coordinate axes (h = 1)
    sign = 1.0
    if sl < 0:  # scipy's choice of the branch: λ ≥ 0 with b2 → −b2, t2 → −t2
        b2, c, sl, sign = -b2, -c, -sl, -1.0
    fr = _Frame()
    fr.axes = a
    fr.C = np.stack([b1, b2, c], axis=1)
    fr.extrinsic = extrinsic
    fr.sign = sign
    # λ ∈ [0, π].  Near 0 or π (|cos λ| ≥ sin λ) the proper form
    # Cᵀ R C R_y(λ) = R_x(u1) R_y(t2 + λ) R_x(u3); near π/2 the Tait–Bryan
    # form: b3 = −R_y(μ) e_z with μ = λ − π/2, so
    # Cᵀ R C R_y(μ) = R_x(φ) R_y(t2 + μ) R_z(−ψ) (φ, ψ the angles about b1, b3).
    # For the coordinate axes μ = 0: C is a signed permutation and both
    # products are exact.
    fr.tb = abs(cl) < sl
    if fr.tb:
        cm, sm = sl, -cl  # (cos, sin)(λ − π/2)
        fr.seq = "zyx" if extrinsic else "XYZ"
    else:
        cm, sm = cl, sl
        fr.seq = "xyx" if extrinsic else "XYX"
    Ry = np.array([[cm, 0.0, sm], [0.0, 1.0, 0.0], [-sm, 0.0, cm]])
    fr.M = fr.C @ Ry
    fr.Ct, fr.MT = np.ascontiguousarray(fr.C.T), np.ascontiguousarray(fr.M.T)
    # The quaternion of Cᵀ R C is (w, Cᵀ v) (C a rotation), then ⊗ q_y(μ);
    # q_y(μ) is None for μ = 0 (nothing to multiply), exact for μ = π.
    half = math.atan2(sm, cm) / 2
    fr.qy = None if (sm == 0 and cm == 1) else np.array([math.cos(half), 0.0, math.sin(half), 0.0])
    if sm == 0 and cm == -1:
        fr.qy = np.array([0.0, 0.0, 1.0, 0.0])
    fr.qy_conj = None if fr.qy is None else fr.qy * np.array([1.0, -1.0, -1.0, -1.0])
    fr.mu = math.atan2(sm, cm)
    # In degrees, μ = 0 and 180 exactly where the axes make them so.
    fr.mu_deg = 0.0 if sm == 0 and cm > 0 else 180.0 if sm == 0 else math.degrees(fr.mu)
    if len(_CACHE) < 256:
        _CACHE[key] = fr
    return fr


def _const(xp, like, A):
    """The NumPy constant ``A`` in ``like``'s namespace, dtype and device."""
    if xp is np or _policy.is_dask(like):
        return A if A.dtype == like.dtype else A.astype(like.dtype)
    kw = {"device": like.device} if hasattr(like, "device") else {}
    return xp.asarray(A, dtype=like.dtype, **kw)


def _data(func, name, a, n):
    a = _errors.as_array(func, name, a)
    core = (3, 3) if n == 2 else (n,)
    if tuple(a.shape[a.ndim - len(core):]) != core:
        want = "(..., 3, 3)" if n == 2 else f"(..., {n})"
        raise ValueError(f"{func}: {name} must have shape {want}; got shape {tuple(a.shape)}")
    return a, _policy.namespace(a)


def _numpy(a):
    """``a`` as NumPy, for the error path's diagnosis."""
    if hasattr(a, "detach"):
        a = a.detach().cpu()
    return np.asarray(a)


def _diagnose(func, err, euler_name, *reasons):
    """Raise the reason the input is invalid, named for ``func`` (the input
    as given: the frame change keeps shapes and finiteness, and the
    orthonormality error to rounding); failing that, the Euler function's
    own error under ``func``'s name."""
    for r in reasons:
        e = r()
        if e is not None:
            raise e from None
    raise type(err)(str(err).replace(euler_name, func)) from None


def _frame_in(fr, xp, R):
    """Cᵀ R M, by the compiled 3×3 products (each element alone: the bits
    do not depend on the batch) or the Array API ones."""
    return _mx.matrix_mul(_mx.matrix_mul(_const(xp, R, fr.Ct), R), _const(xp, R, fr.M))


def _quat_in(fr, xp, q):
    """The quaternion of Cᵀ R(q) M: (w, Cᵀ v) ⊗ q_y(μ)."""
    v = _mx.matrix_apply(_const(xp, q, fr.Ct), q[..., 1:])
    p = xp.concat([q[..., :1], v], axis=-1) if xp is not np else np.concatenate([q[..., :1], v], axis=-1)
    return p if fr.qy is None else _q.quat_mul(p, _const(xp, p, fr.qy))


def _degrees_flag(func, degrees):
    if degrees is not False and degrees is not True:
        degrees = _errors.flag(func, "degrees", degrees)
    return degrees


def _neg(xp, x, degrees):
    """−x in (−π, π] for x in (−π, π]: −π (from x = π) is π, −0 is 0."""
    half = 180.0 if degrees else math.pi
    y = 0.0 - x
    return xp.where(y <= -half, xp.full_like(y, half), y)


def _davenport_angles(xp, ang, fr, degrees, wrap):
    """Davenport angles of Euler angles in fr.seq: t2 = s (β − μ), wrapped
    into [−π, π] where it can leave it (the second branch), and in the
    Tait–Bryan form the angle about b3 negated."""
    mu = fr.mu_deg if degrees else fr.mu
    if type(ang) is np.ndarray and not wrap:  # NumPy: in place (ang is the Euler function's own result)
        ang[..., 1] -= mu
        ang[..., 1] *= fr.sign
        if fr.tb:
            k = 0 if fr.extrinsic else 2
            ang[..., k] = _neg(np, ang[..., k], degrees)
        return ang
    mid = fr.sign * (ang[..., 1] - mu)
    if wrap:
        half = 180.0 if degrees else math.pi
        hi, lo = (360.0, 0.0) if degrees else (2 * math.pi, _TWO_PI_LO)
        mid = xp.where(mid < -half, (mid + hi) + lo, xp.where(mid > half, (mid - hi) - lo, mid))
    t1, t3 = ang[..., 0], ang[..., 2]
    if fr.tb:
        t1, t3 = (_neg(xp, t1, degrees), t3) if fr.extrinsic else (t1, _neg(xp, t3, degrees))
    return xp.stack([t1, mid, t3], axis=-1)


def matrix_from_davenport(angles, axes, order, /, *, degrees=False):
    """Rotation matrix of Davenport angles about three axes.

    R = R(a1, t1) R(a2, t2) R(a3, t3) for ``order="intrinsic"``,
    R(a3, t3) R(a2, t2) R(a1, t1) for ``"extrinsic"`` (the module
    docstring), scipy's ``Rotation.from_davenport(axes, order,
    angles).as_matrix()`` up to rounding: the product of the three
    :func:`matrix_from_axis_angle` matrices (:func:`matrix_mul`).  For the
    coordinate axes, in degrees, multiples of 90 give exact matrices.

    Parameters
    ----------
    angles : array_like, shape (..., 3)
        (t1, t2, t3), any finite values.
    axes : array_like, shape (3, 3)
        The rows a1, a2, a3 (normalised here), a1 ⟂ a2 and a2 ⟂ a3.
    order : {"intrinsic", "extrinsic"}
        Rotating axes or fixed axes (``"i"`` and ``"e"`` too, as scipy).
    degrees : bool, optional
        Angles in degrees instead of radians.

    Returns
    -------
    ndarray, shape (..., 3, 3)

    Examples
    --------
    >>> import numpy as np, rigidkit as rk
    >>> axes = [[0, 0, 1], [0, 1, 0], [1, 0, 0]]
    >>> R = rk.matrix_from_davenport([0.3, -0.2, 0.1], axes, "intrinsic")
    >>> bool(np.allclose(R, rk.matrix_from_euler([0.3, -0.2, 0.1], "ZYX")))
    True
    """
    func = "matrix_from_davenport"
    fr = _frame(func, axes, order)
    degrees = _degrees_flag(func, degrees)
    t, xp = _data(func, "angles", angles, 3)
    try:
        Rs = [_aa.matrix_from_axis_angle(t[..., i], _const(xp, t, fr.axes[i]), degrees=degrees) for i in range(3)]
        if fr.extrinsic:
            Rs.reverse()
        return _mx.matrix_mul(_mx.matrix_mul(Rs[0], Rs[1]), Rs[2])
    except ValueError as e:
        _diagnose(func, e, "matrix_from_axis_angle", lambda: _errors.check_finite(func, "angles", _numpy(t), 1))


def quat_from_davenport(angles, axes, order, /, *, degrees=False):
    """Canonical unit quaternion (w, x, y, z), w ≥ 0, of Davenport angles:
    q(a1, t1) ⊗ q(a2, t2) ⊗ q(a3, t3) (intrinsic; the reverse order for
    extrinsic) of :func:`quat_from_axis_angle`, as scipy's ``from_davenport``.

    Parameters
    ----------
    angles : array_like, shape (..., 3)
    axes : array_like, shape (3, 3)
    order : {"intrinsic", "extrinsic"}
    degrees : bool, optional

    Returns
    -------
    ndarray, shape (..., 4)

    Examples
    --------
    >>> import numpy as np, rigidkit as rk
    >>> axes = [[1, 0, 0], [0, 1, 0], [1, 0, 0]]
    >>> q = rk.quat_from_davenport([0.3, 0.2, 0.1], axes, "extrinsic")
    >>> bool(np.allclose(q, rk.quat_from_euler([0.3, 0.2, 0.1], "xyx")))
    True
    """
    func = "quat_from_davenport"
    fr = _frame(func, axes, order)
    degrees = _degrees_flag(func, degrees)
    t, xp = _data(func, "angles", angles, 3)
    try:
        qs = [_q.quat_from_axis_angle(t[..., i], _const(xp, t, fr.axes[i]), degrees=degrees) for i in range(3)]
        if fr.extrinsic:
            qs.reverse()
        return _q.quat_canonical(_q.quat_mul(_q.quat_mul(qs[0], qs[1]), qs[2]))
    except ValueError as e:
        _diagnose(func, e, "quat_from_axis_angle", lambda: _errors.check_finite(func, "angles", _numpy(t), 1))


def davenport_from_matrix(R_AB, axes, order, /, *, degrees=False, tol=None):
    """Canonical Davenport angles of a rotation matrix.

    The middle angle in scipy's range ([−λ, π − λ], see the module
    docstring), the first and third in (−π, π]: :func:`euler_from_matrix`
    "XYX" of Cᵀ R M (exact at gimbal lock, where the third angle is 0 and
    the first carries the determined combination, as for Euler angles).  Of
    the two branches (:func:`davenport_solutions`) the one with the middle
    angle in that range.  No warning is emitted: :func:`davenport_solutions`
    reports the lock per element.

    Parameters
    ----------
    R_AB : array_like, shape (..., 3, 3)
        A rotation (:func:`is_rotation` with ``tol``).
    axes : array_like, shape (3, 3)
        The rows a1, a2, a3, a1 ⟂ a2 and a2 ⟂ a3.
    order : {"intrinsic", "extrinsic"}
    degrees : bool, optional
    tol : float, optional
        Orthonormality tolerance, default :func:`rotation_tolerance`.

    Returns
    -------
    ndarray, shape (..., 3)

    Examples
    --------
    >>> import numpy as np, rigidkit as rk
    >>> axes = [[1, 0, 0], [0, 1, 0], [np.sqrt(0.5), 0, np.sqrt(0.5)]]
    >>> R = rk.matrix_from_davenport([0.3, -0.2, 0.1], axes, "intrinsic")
    >>> np.round(rk.davenport_from_matrix(R, axes, "intrinsic"), 12)
    array([ 0.3, -0.2,  0.1])
    """
    func = "davenport_from_matrix"
    fr = _frame(func, axes, order)
    degrees = _degrees_flag(func, degrees)
    tol = _policy.tolerance(func, R_AB, tol)
    R, xp = _data(func, "R_AB", R_AB, 2)
    try:
        ang = _eu.euler_from_matrix(_frame_in(fr, xp, R), fr.seq, degrees=degrees, tol=tol)
    except ValueError as e:
        _diagnose(func, e, "euler_from_matrix", lambda: _errors.check_rotation(func, "R_AB", _numpy(R), tol))
    return _davenport_angles(xp, ang, fr, degrees, False)


def davenport_from_quat(q_AB, axes, order, /, *, degrees=False):
    """Canonical Davenport angles of a quaternion (w, x, y, z), any finite
    non-zero norm and either sign: :func:`euler_from_quat` "XYX" of
    q_C* ⊗ q ⊗ q_M (its matrix formed in double-double there), then the
    middle angle as in :func:`davenport_from_matrix`.

    Parameters
    ----------
    q_AB : array_like, shape (..., 4)
    axes : array_like, shape (3, 3)
    order : {"intrinsic", "extrinsic"}
    degrees : bool, optional

    Returns
    -------
    ndarray, shape (..., 3)

    Examples
    --------
    >>> import numpy as np, rigidkit as rk
    >>> axes = [[0, 0, 1], [1, 0, 0], [0, 0, 1]]
    >>> q = rk.quat_from_davenport([10.0, 20.0, 30.0], axes, "intrinsic", degrees=True)
    >>> np.round(rk.davenport_from_quat(q, axes, "intrinsic", degrees=True), 10)
    array([10., 20., 30.])
    """
    func = "davenport_from_quat"
    fr = _frame(func, axes, order)
    degrees = _degrees_flag(func, degrees)
    q, xp = _data(func, "q_AB", q_AB, 4)
    try:
        ang = _eu.euler_from_quat(_quat_in(fr, xp, q), fr.seq, degrees=degrees)
    except ValueError as e:
        _diagnose(func, e, "euler_from_quat", lambda: _errors.check_quat(func, "q_AB", _numpy(q)))
    return _davenport_angles(xp, ang, fr, degrees, False)


def davenport_solutions(R_AB, axes, order, /, *, degrees=False, tol=None):
    """Both branches of the inverse problem, with a status per element.

    - Regular case (``Status.REGULAR``): row 0 is the canonical answer
      (:func:`davenport_from_matrix`) (t1, t2, t3); row 1 the other branch,
      (t1 + π, −t2 − 2λ, t3 + π) (for λ ≥ 0; t2 wrapped into [−π, π], the
      first and third into (−π, π]).  Both rebuild R.
    - Gimbal lock (``Status.GIMBAL_LOCK``): the middle angle at −λ or π − λ
      (for λ ≥ 0; at λ and λ − π for λ < 0), i.e. the middle angle of the
      Euler "XYX" form at 0 or π, where R depends on the first and third
      angles (u1, u3) only through u1 + σ u3: σ = +1 at the first lock,
      −1 at the second, for both orders (a family (u1 + t, t2, u3 − σ t)).
      Row 0 is the member with u3 = 0, row 1 the member with u1 = 0; both
      rebuild R.  Declared as for Euler angles (:func:`euler_solutions`):
      when the middle angle is within about an eps of the lock.

    Parameters
    ----------
    R_AB : array_like, shape (..., 3, 3)
    axes : array_like, shape (3, 3)
        The rows a1, a2, a3, a1 ⟂ a2 and a2 ⟂ a3.
    order : {"intrinsic", "extrinsic"}
    degrees : bool, optional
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
    >>> axes = [[1, 0, 0], [0, 1, 0], [np.sqrt(0.5), 0, np.sqrt(0.5)]]
    >>> R = rk.matrix_from_davenport([0.5, np.pi / 4, 0.2], axes, "intrinsic")   # λ = −π/4: a lock
    >>> sol = rk.davenport_solutions(R, axes, "intrinsic")
    >>> np.round(sol.angles, 6), rk.Status(sol.status).name, int(sol.sigma)   # only t1 + t3 = 0.7
    (array([[0.7     , 0.785398, 0.      ],
           [0.      , 0.785398, 0.7     ]]), 'GIMBAL_LOCK', 1)
    """
    func = "davenport_solutions"
    fr = _frame(func, axes, order)
    degrees = _degrees_flag(func, degrees)
    tol = _policy.tolerance(func, R_AB, tol)
    R, xp = _data(func, "R_AB", R_AB, 2)
    try:
        sol = _eu.euler_solutions(_frame_in(fr, xp, R), fr.seq, degrees=degrees, tol=tol)
    except ValueError as e:
        _diagnose(func, e, "euler_solutions", lambda: _errors.check_rotation(func, "R_AB", _numpy(R), tol))
    sigma = (0 - sol.sigma) if fr.tb else sol.sigma  # u1 + σ u3 of the Euler angles, u3 negated
    return _eu.EulerSolutions(_davenport_angles(xp, sol.angles, fr, degrees, True), sol.status, sigma)
