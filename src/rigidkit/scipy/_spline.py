"""scipy.spatial.transform.RotationSpline's interface over :class:`rigidkit.RotationSpline`.

No maths here: the spline is rigidkit's (the same method as scipy's, with
the rate equations solved to rounding; see :mod:`rigidkit.spline`).  This
layer takes and returns :class:`rigidkit.scipy.Rotation` and raises scipy's
errors with scipy's messages.
"""

from __future__ import annotations

import numpy as np

from ..spline import RotationSpline as _Spline
from ._rotation import Rotation

__all__ = ["RotationSpline"]


def _numpy(x):
    """scipy's RotationSpline has no Array API support: it converts any
    array to NumPy (and returns NumPy); so does this one."""
    if hasattr(x, "__array_namespace__") and not isinstance(x, (np.ndarray, np.generic)):
        return np.from_dlpack(x) if hasattr(x, "__dlpack__") else np.asarray(x)
    return x


class RotationSpline:
    """Interpolate rotations with continuous angular rate and acceleration
    (scipy's ``RotationSpline``), computed by :class:`rigidkit.RotationSpline`.

    The rotation vectors of the increments between consecutive keys are cubic
    in time, with the angular rate and acceleration continuous at the knots
    (N. Mayorov, "Smooth Attitude Interpolation", the reference of scipy's).
    scipy stops the iteration for the knot rates at a relative 1e-9 (at most
    10 steps); rigidkit solves the same equations by Newton's method to
    rounding, so results agree with scipy's to about 1e-9 where scipy's
    iteration converges, and are C² where it does not.

    Parameters
    ----------
    times : array_like, shape (N,)
        At least 2 strictly increasing times.
    rotations : rigidkit.scipy.Rotation, shape (N,)
        The key rotations.

    Examples
    --------
    >>> import numpy as np
    >>> from rigidkit.scipy import Rotation
    >>> from rigidkit.scipy._spline import RotationSpline
    >>> keys = Rotation.from_euler("XYZ", [[-10, 20, 30], [0, 15, 40], [-30, 45, 30]], degrees=True)
    >>> spline = RotationSpline([0, 10, 20], keys)
    >>> bool(np.allclose(spline([0, 10, 20]).as_matrix(), keys.as_matrix()))
    True
    >>> spline(5.0, 1).shape
    (3,)
    """

    def __init__(self, times, rotations):
        if not isinstance(rotations, Rotation):
            raise TypeError("`rotations` must be a `Rotation` instance.")
        if rotations.single:
            raise ValueError("`rotations` must be a sequence of rotations.")
        q = np.asarray(_numpy(rotations.as_quat(scalar_first=True)))
        if q.ndim > 2:
            raise ValueError("Rotations with more than 1 leading dimension are not supported.")
        if len(rotations) == 1:
            raise ValueError("`rotations` must contain at least 2 rotations.")
        times = np.asarray(_numpy(times), dtype=float)
        if times.ndim != 1:
            raise ValueError("`times` must be 1-dimensional.")
        if len(times) != len(rotations):
            raise ValueError(
                "Expected number of rotations to be equal to number of timestamps given, "
                f"got {len(rotations)} rotations and {len(times)} timestamps."
            )
        if np.any(np.diff(times) <= 0):
            raise ValueError("Values in `times` must be in a strictly increasing order.")
        self._spline = _Spline(times, q)
        self.times = self._spline.times
        self.rotations = rotations

    def __call__(self, times, order=0):
        """The interpolated rotations (order 0), angular rates in rad per unit
        of time (order 1) or angular accelerations (order 2) at ``times`` (a
        number or a 1-D array); outside the key times the end cubics are
        continued, as scipy's."""
        if order not in [0, 1, 2]:
            raise ValueError("`order` must be 0, 1 or 2.")
        times = np.asarray(_numpy(times), dtype=float)
        if times.ndim > 1:
            raise ValueError("`times` must be at most 1-dimensional.")
        out = self._spline(times, int(order))
        if order == 0:
            return Rotation.from_quat(out, scalar_first=True)
        return out
