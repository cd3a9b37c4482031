"""Position coordinates: cylindrical and spherical coordinates of a point,
and back to Cartesian (the lecture's "Position of a rigid body").

Conventions (see ``docs/conventions.md``, "Position coordinates"):

- **Cylindrical** ``(r, θ, h)``: x = r cos θ, y = r sin θ, z = h, with the
  radius r = √(x² + y²) ≥ 0 and the azimuth θ = atan2(y, x) ∈ (−π, π].
- **Spherical** ``(r, θ, φ)``, ISO 80000-2 (the physics convention): x = r sin θ
  cos φ, y = r sin θ sin φ, z = r cos θ, with r = |p| ≥ 0, the polar angle
  θ ∈ [0, π] measured from +z, and the azimuth φ ∈ (−π, π] measured in the
  xy-plane from +x, as the cylindrical θ.  (Mathematics texts often swap the
  names θ and φ; the order of the stored values here is always r, polar,
  azimuth.)
- Every angle of an inverse map comes from the four-quadrant atan2, the
  lecture's table: atan2(y, x) is π/2 on +y, −π/2 on −y and π on the negative
  x axis (y = 0, or y = −0: the range is half-open, −π is never returned).
  The polar angle is atan2(ρ, z) with ρ = √(x² + y²), never arccos(z/r), which
  loses half its digits near the poles.
- Radii are computed without overflow or underflow at any scale (1e-300 and
  1e300 included); a radius too large for the dtype is an error.
- **Singular points** are reported, never hidden: at x = y = 0 the azimuth
  is undefined (the lecture's singularity of atan2), and 0 is returned with
  status ``Status.AZIMUTH_UNDEFINED``; at p = 0 both angles of the spherical
  coordinates are undefined, 0 is returned with status ``Status.ORIGIN``.
  Everywhere else the status is ``Status.REGULAR``.
- The direct maps accept any finite angles (θ and θ + 2π give the same
  point) and require r ≥ 0.  With ``degrees=True`` angles are in degrees;
  the direct maps are then exact at multiples of 90°, and the inverse maps
  exact on the coordinate axes (0, ±90, 180).
"""

from __future__ import annotations

from typing import NamedTuple

from . import _dispatch, _errors, _registry

__all__ = [
    "Coordinates",
    "cylindrical_from_cartesian",
    "cartesian_from_cylindrical",
    "spherical_from_cartesian",
    "cartesian_from_spherical",
]

_call = _dispatch.call
_Invalid = _dispatch.InvalidInput
_ROWS = _registry.ROWS


class Coordinates(NamedTuple):
    """Coordinates of points and the per-element status of the conversion.

    Examples
    --------
    >>> import rigidkit as rk
    >>> c = rk.cylindrical_from_cartesian([[3.0, 4.0, 1.0], [0.0, 0.0, 2.0]], return_status=True)
    >>> c.coords
    array([[5.        , 0.92729522, 1.        ],
           [0.        , 0.        , 2.        ]])
    >>> [rk.Status(s).name for s in c.status]
    ['REGULAR', 'AZIMUTH_UNDEFINED']
    """

    #: (..., 3): (r, θ, h) or (r, θ, φ).
    coords: object
    #: (...) int8 codes of :class:`rigidkit.Status`.
    status: object


def _inverse(func, p, degrees, return_status):
    """Call an inverse map (its radius's overflow is named by its row)."""
    if degrees is not False and degrees is not True:  # identity tests: the fast path pays nothing
        degrees = _errors.flag(func, "degrees", degrees)
    if return_status is not False and return_status is not True:
        return_status = _errors.flag(func, "return_status", return_status)
    r = _ROWS[func]
    uf, xf = (r.uf_deg, r.xp_deg) if degrees else (r.uf, r.xp)
    try:
        coords, status = _call(uf, xf, p)
    except _Invalid:
        r.invalid(uf, (p,))
    return Coordinates(coords, status) if return_status else coords


def _direct(func, a, degrees):
    if degrees is not False and degrees is not True:  # identity tests: the fast path pays nothing
        degrees = _errors.flag(func, "degrees", degrees)
    r = _ROWS[func]
    uf, xf = (r.uf_deg, r.xp_deg) if degrees else (r.uf, r.xp)
    try:
        return _call(uf, xf, a)
    except _Invalid:
        r.invalid(uf, (a,))


@_registry.checked
def cylindrical_from_cartesian(p, /, *, degrees=False, return_status=False):
    """Cylindrical coordinates (r, θ, h) of the points ``p`` = (x, y, z).

    Signature: (3)->(3),()

    The lecture's inverse transformation: r = √(x² + y²) (computed without
    overflow or underflow, to about an ulp), θ = atan2(y, x) ∈ (−π, π],
    h = z.

    Parameters
    ----------
    p : array_like, shape (..., 3)
        Cartesian coordinates, any finite values.
    degrees : bool, optional
        Return θ in degrees, in (−180, 180], exact on the axes.
    return_status : bool, optional
        Also return the status of each point.

    Returns
    -------
    ndarray, shape (..., 3)
        (r, θ, h).  On the z axis (x = y = 0) θ is undefined and 0 is given.
    Coordinates
        If ``return_status``: the named tuple ``(coords, status)`` with
        ``status`` of shape (...), int8 codes of :class:`Status`:
        ``AZIMUTH_UNDEFINED`` where x = y = 0, else ``REGULAR``.

    Raises
    ------
    ValueError
        For NaN or inf, or if r is too large for the dtype.

    Examples
    --------
    >>> import rigidkit as rk
    >>> rk.cylindrical_from_cartesian([-1.0, 1.0, 2.0], degrees=True)
    array([  1.41421356, 135.        ,   2.        ])
    >>> rk.cylindrical_from_cartesian([[-1.0, 0.0, 0.0], [0.0, 0.0, 5.0]], return_status=True)
    Coordinates(coords=array([[1.        , 3.14159265, 0.        ],
           [0.        , 0.        , 5.        ]]), status=array([0, 4], dtype=int8))
    """
    return _inverse("cylindrical_from_cartesian", p, degrees, return_status)


@_registry.checked
def cartesian_from_cylindrical(c, /, *, degrees=False):
    """Cartesian coordinates (x, y, z) = (r cos θ, r sin θ, h) of the
    cylindrical coordinates ``c`` = (r, θ, h).

    Signature: (3)->(3)

    The lecture's direct transformation, defined everywhere (r = 0 included).

    Parameters
    ----------
    c : array_like, shape (..., 3)
        (r, θ, h) with r ≥ 0 and any finite θ (counter-clockwise from +x).
    degrees : bool, optional
        θ is in degrees; multiples of 90° give exact zeros.

    Returns
    -------
    ndarray, shape (..., 3)

    Raises
    ------
    ValueError
        For NaN, inf, or r < 0.

    Examples
    --------
    >>> import rigidkit as rk
    >>> rk.cartesian_from_cylindrical([2.0, 90.0, 1.0], degrees=True)
    array([0., 2., 1.])
    """
    return _direct("cartesian_from_cylindrical", c, degrees)


@_registry.checked
def spherical_from_cartesian(p, /, *, degrees=False, return_status=False):
    """Spherical coordinates (r, θ, φ) of the points ``p`` = (x, y, z), in the
    ISO 80000-2 convention: θ polar (from +z), φ azimuth.

    Signature: (3)->(3),()

    r = |p| (without overflow or underflow), θ = atan2(√(x² + y²), z) ∈ [0, π]
    (accurate at the poles, where arccos(z/r) is not), φ = atan2(y, x) ∈ (−π, π].

    Parameters
    ----------
    p : array_like, shape (..., 3)
        Cartesian coordinates, any finite values.
    degrees : bool, optional
        Return θ and φ in degrees, exact on the axes.
    return_status : bool, optional
        Also return the status of each point.

    Returns
    -------
    ndarray, shape (..., 3)
        (r, θ, φ).  On the z axis φ = 0 (undefined) and θ is 0 or π; at the
        origin θ = φ = 0 (both undefined).
    Coordinates
        If ``return_status``: the named tuple ``(coords, status)`` with
        ``status`` of shape (...), int8 codes of :class:`Status`: ``ORIGIN``
        at p = 0, ``AZIMUTH_UNDEFINED`` where x = y = 0 and z ≠ 0, else
        ``REGULAR``.

    Raises
    ------
    ValueError
        For NaN or inf, or if |p| is too large for the dtype.

    Examples
    --------
    >>> import rigidkit as rk
    >>> rk.spherical_from_cartesian([0.0, 1.0, 0.0], degrees=True)
    array([ 1., 90., 90.])
    >>> rk.spherical_from_cartesian([[0.0, 0.0, -2.0], [0.0, 0.0, 0.0]], degrees=True, return_status=True)
    Coordinates(coords=array([[  2., 180.,   0.],
           [  0.,   0.,   0.]]), status=array([4, 5], dtype=int8))
    """
    return _inverse("spherical_from_cartesian", p, degrees, return_status)


@_registry.checked
def cartesian_from_spherical(s, /, *, degrees=False):
    """Cartesian coordinates of the spherical coordinates ``s`` = (r, θ, φ):
    (r sin θ cos φ, r sin θ sin φ, r cos θ).

    Signature: (3)->(3)

    Parameters
    ----------
    s : array_like, shape (..., 3)
        (r, θ, φ) with r ≥ 0, θ the polar angle from +z and φ the azimuth
        (ISO 80000-2); any finite angles.
    degrees : bool, optional
        θ and φ are in degrees; multiples of 90° give exact zeros.

    Returns
    -------
    ndarray, shape (..., 3)

    Raises
    ------
    ValueError
        For NaN, inf, or r < 0.

    Examples
    --------
    >>> import rigidkit as rk
    >>> rk.cartesian_from_spherical([2.0, 90.0, 180.0], degrees=True)
    array([-2.,  0.,  0.])
    """
    return _direct("cartesian_from_spherical", s, degrees)
