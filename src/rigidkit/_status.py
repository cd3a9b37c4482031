"""Per-element status codes of the inverse problems, for batch work.

An inverse conversion that has a singular case reports it element by element
instead of raising or warning: the values returned at a singular element are
a documented representative, and the status says which case it was.
"""

from __future__ import annotations

import enum

from ._kernels._gufuncs import STATUS_CODES as _CODES  # the kernels' codes (status.hpp)


class Status(enum.IntEnum):
    """Singularity code of one element (stored as int8 in status arrays).

    Examples
    --------
    >>> from rigidkit import Status
    >>> Status(2).name
    'HALF_TURN'
    """

    #: The regular case: the solution set is the generic one.
    REGULAR = _CODES["REGULAR"]
    #: θ = 0 (the identity): the rotation axis is undefined.
    AXIS_UNDEFINED = _CODES["AXIS_UNDEFINED"]
    #: θ = π: the two solutions are (π, r) and (π, −r).
    HALF_TURN = _CODES["HALF_TURN"]
    #: Euler angles at gimbal lock: only a combination of the first and third angles is determined.
    GIMBAL_LOCK = _CODES["GIMBAL_LOCK"]
    #: x = y = 0: the azimuth (atan2(y, x)) is undefined.
    AZIMUTH_UNDEFINED = _CODES["AZIMUTH_UNDEFINED"]
    #: p = 0: every angle of the position is undefined.
    ORIGIN = _CODES["ORIGIN"]
