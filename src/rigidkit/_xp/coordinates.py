"""Position coordinates on the Array API: the same functions and the same
maths as ``_kernels/coords.hpp`` (cylindrical (r, θ, h), spherical (r, θ, φ)
in the ISO 80000-2 convention), branches as ``where`` selections.  Invalid
elements are replaced by zeros before any arithmetic, so that NumPy raises
no warnings, and come back as NaN with status 0 (REGULAR), as from the
kernels."""

from __future__ import annotations

import math

from ._common import all_finite, common, nan_where, scaled_norm2
from .matrices import sincos_deg

from .._kernels._gufuncs import STATUS_CODES

# Codes of rigidkit.Status, as the kernels define them (status.hpp).
_REGULAR, _AZIMUTH_UNDEFINED, _ORIGIN = (STATUS_CODES[n] for n in ("REGULAR", "AZIMUTH_UNDEFINED", "ORIGIN"))


def _norm(xp, a):
    """(|a| along the last axis, fits, a/scale, |a|/scale, scale): the norm
    without overflow or underflow in the squares (``scaled_norm2`` works at unit
    scale, with an exact power of two), and False where the norm itself is too
    large for the dtype (its value is then finite garbage)."""
    u, n2, scale = scaled_norm2(xp, a)
    # < 4: the largest scaled component is below 2.  √ has no derivative at
    # 0 (the axis, the origin): there the gradient of the radius is 0, by a
    # where on both sides (0 · inf would be NaN).
    pos = n2 > 0
    unit = xp.where(pos, xp.sqrt(xp.where(pos, n2, xp.ones_like(n2))), xp.zeros_like(n2))
    big = xp.finfo(unit.dtype).max
    large = scale > 1.0
    over = large & (unit > big / xp.where(large, scale, xp.ones_like(scale)))
    return unit * xp.where(over, xp.ones_like(scale), scale), ~over, u, unit, scale


def atan2_deg(xp, y, x):
    """atan2 in degrees, exact on the axes: the first-octant angle placed by
    exact reflections, as ``atan2_deg`` in coords.hpp."""
    ax, ay = xp.abs(x), xp.abs(y)
    steep = ay > ax
    a = xp.atan2(xp.where(steep, ax, ay), xp.where(steep, ay, ax)) * (180.0 / math.pi)
    b = xp.where(steep, 90.0 - a, a)
    b = xp.where(xp.signbit(x), 180.0 - b, b)
    return xp.where(xp.signbit(y), -b, b)


def _angle(xp, y, x, degrees):
    return atan2_deg(xp, y, x) if degrees else xp.atan2(y, x)


def _azimuth(xp, y, x, degrees):
    """atan2(y, x) in (−π, π]: −π (y = −0 or tiny negative, x < 0) is given as
    +π, and −0 as +0; compared in the dtype, which is how it is stored."""
    a = _angle(xp, y, x, degrees)
    half = xp.full_like(a, 180.0 if degrees else math.pi)
    return xp.where(a == -half, half, a + 0.0)


def _off_axis(xp, at, y, x):
    """(y, x), with (0, 1) where ``at``: the angle there is set to 0 by the
    caller, and atan2's derivative at (0, 0) would be NaN (the double where;
    the angle's gradient there is 0)."""
    return xp.where(at, xp.zeros_like(y), y), xp.where(at, xp.ones_like(x), x)


def _status(xp, ok, like, *cases):
    """int8 status codes: the first of ``cases`` (mask, code) that holds, else
    REGULAR; REGULAR for invalid elements (``ok`` False)."""
    s = xp.zeros_like(like, dtype=xp.int8)
    for mask, code in reversed(cases):
        s = xp.where(mask & ok, xp.full_like(s, code), s)
    return s


def _valid_points(xp, p):
    ok = all_finite(xp, p, 1)
    return xp.where(ok[..., None], p, xp.zeros_like(p)), ok


def _cylindrical_from_cartesian(p, degrees):
    xp, (p,) = common(p)
    p, ok = _valid_points(xp, p)
    x, y, z = p[..., 0], p[..., 1], p[..., 2]
    r, fits, *_ = _norm(xp, p[..., :2])
    ok = ok & fits
    on_axis = (x == 0) & (y == 0)
    theta = xp.where(on_axis, xp.zeros_like(x), _azimuth(xp, *_off_axis(xp, on_axis, y, x), degrees))
    c = nan_where(xp, ok, xp.stack([r, theta, z], axis=-1), 1)
    return c, _status(xp, ok, x, (on_axis, _AZIMUTH_UNDEFINED))


def _spherical_from_cartesian(p, degrees):
    xp, (p,) = common(p)
    p, ok = _valid_points(xp, p)
    x, y, z = p[..., 0], p[..., 1], p[..., 2]
    r, fits, u, _, scale = _norm(xp, p)
    ok = ok & fits
    # atan2 reads (ρ, z) at p's unit scale (no subnormals); ρ at its own scale
    # first (x, y may be far below |z|), then by the exact ratio of the scales,
    # which is ≤ 1 but for x = y = 0 (ρ = 0: the ratio is not needed, and
    # 1/scale would overflow for a subnormal z).
    _, _, _, rho_xy, scale_xy = _norm(xp, p[..., :2])
    rho = rho_xy * (xp.where(rho_xy > 0, scale_xy, scale) / scale)
    on_axis = (x == 0) & (y == 0)
    origin = on_axis & (z == 0)
    zero = xp.zeros_like(x)
    theta = xp.where(origin, zero, _angle(xp, *_off_axis(xp, origin, rho, u[..., 2]), degrees))
    phi = xp.where(on_axis, zero, _azimuth(xp, *_off_axis(xp, on_axis, y, x), degrees))
    s = nan_where(xp, ok, xp.stack([r, theta, phi], axis=-1), 1)
    return s, _status(xp, ok, x, (origin, _ORIGIN), (on_axis, _AZIMUTH_UNDEFINED))


def _sincos(xp, a, degrees):
    return sincos_deg(xp, a) if degrees else (xp.sin(a), xp.cos(a))


def _valid_radius(xp, c):
    """(c with invalid elements zeroed, ok): finite, and r = c[..., 0] ≥ 0."""
    ok = all_finite(xp, c, 1)
    c = xp.where(ok[..., None], c, xp.zeros_like(c))
    ok = ok & (c[..., 0] >= 0)
    return xp.where(ok[..., None], c, xp.zeros_like(c)), ok


def _cartesian_from_cylindrical(c, degrees):
    xp, (c,) = common(c)
    c, ok = _valid_radius(xp, c)
    r = c[..., 0] + 0.0  # −0 → +0
    s, co = _sincos(xp, c[..., 1], degrees)
    return nan_where(xp, ok, xp.stack([r * co, r * s, c[..., 2]], axis=-1), 1)


def _cartesian_from_spherical(s, degrees):
    xp, (s,) = common(s)
    s, ok = _valid_radius(xp, s)
    r = s[..., 0] + 0.0
    st, ct = _sincos(xp, s[..., 1], degrees)
    sp, cp = _sincos(xp, s[..., 2], degrees)
    rho = r * st
    return nan_where(xp, ok, xp.stack([rho * cp, rho * sp, r * ct], axis=-1), 1)


# The gufuncs' names and positional arguments.  The inverse maps return
# (coordinates, status), as the gufuncs do.


def cylindrical_from_cartesian(p):
    return _cylindrical_from_cartesian(p, False)


def cylindrical_from_cartesian_deg(p):
    return _cylindrical_from_cartesian(p, True)


def spherical_from_cartesian(p):
    return _spherical_from_cartesian(p, False)


def spherical_from_cartesian_deg(p):
    return _spherical_from_cartesian(p, True)


def cartesian_from_cylindrical(c):
    return _cartesian_from_cylindrical(c, False)


def cartesian_from_cylindrical_deg(c):
    return _cartesian_from_cylindrical(c, True)


def cartesian_from_spherical(s):
    return _cartesian_from_spherical(s, False)


def cartesian_from_spherical_deg(s):
    return _cartesian_from_spherical(s, True)
