"""Position coordinates: cylindrical (r, θ, h) and spherical (r, θ, φ).

The lecture's formulas and its atan2 table through the public functions,
the statuses of the singular points, degrees, the ranges of the angles,
round trips (hypothesis, hard regimes mixed in), the status output of the
gufuncs, and the mpmath oracle in float64 and float32 with the budgets of
oracle.BUDGET."""

from __future__ import annotations

import math

import mpmath as mp
import numpy as np
import pytest
from hypothesis import example, given, settings

import oracle
import rigidkit as rk
from oracle import BUDGET, angle_err_eps, radius_err_eps, scaled_err_eps
from rigidkit import Status
from rigidkit._kernels import _gufuncs as gu
from rigidkit._xp import coordinates as xpc
from strategies import point_regimes, points

EPS = np.finfo(np.float64).eps
TINY = np.finfo(np.float64).smallest_subnormal
DTYPES = [np.float64, np.float32]
INVERSE = {"cylindrical": rk.cylindrical_from_cartesian, "spherical": rk.spherical_from_cartesian}
DIRECT = {"cylindrical": rk.cartesian_from_cylindrical, "spherical": rk.cartesian_from_spherical}


def _seed_of(*parts):
    """A stable seed per parametrisation (hash() of str is salted)."""
    return sum(ord(ch) * (i + 1) for i, ch in enumerate("/".join(map(str, parts)))) % 2**32


def _pi(dtype):
    """π as the dtype stores it (float32's π is above the real π, float64's below)."""
    return dtype(np.pi)


# --------------------------------------------------------------------------
# The lecture's formulas.
# --------------------------------------------------------------------------


@pytest.mark.parametrize("theta", [0.0, math.pi / 6, 2.0, -2.5, math.pi, 10.0])
def test_lecture_direct_cylindrical(theta):
    # x = r cos θ, y = r sin θ, z = h: libm's sin and cos and one product each,
    # in both, so the two agree to one rounding of the product (1 eps of r).
    r, h = 2.0, -3.0
    p = rk.cartesian_from_cylindrical([r, theta, h])
    np.testing.assert_allclose(p, [r * math.cos(theta), r * math.sin(theta), h], rtol=0, atol=EPS * r)
    assert p[2] == h


def test_lecture_direct_is_defined_at_r_zero():
    # "always well defined (with r > 0 or r ≥ 0)": r = 0 is the z axis for any θ.
    for theta in (0.0, 1.0, -3.0, 100.0):
        np.testing.assert_array_equal(rk.cartesian_from_cylindrical([0.0, theta, 4.0]), [0.0, 0.0, 4.0])


def test_lecture_inverse_cylindrical():
    # r = √(x² + y²), θ = atan2(y, x), h = z; for (3, 4, 5) r is exactly 5.
    c = rk.cylindrical_from_cartesian([3.0, 4.0, 5.0])
    assert c[0] == 5.0 and c[2] == 5.0
    assert c[1] == math.atan2(4.0, 3.0)  # the same libm atan2 on the same arguments
    np.testing.assert_allclose(rk.cartesian_from_cylindrical(c), [3.0, 4.0, 5.0], rtol=0, atol=2 * EPS * 5)


# The lecture's table of atan2(y, x), evaluated exactly (mpmath) case by case.
ATAN2_TABLE = [
    # (x, y, case of the table)
    (2.0, 1.0, "x > 0"),
    (2.0, -1.0, "x > 0"),
    (1e-3, 5.0, "x > 0"),
    (-2.0, 1.0, "y >= 0, x < 0"),
    (-2.0, 0.0, "y >= 0, x < 0"),
    (-2.0, -0.0, "y >= 0, x < 0"),  # y = −0 is y = 0: π, not −π
    (-2.0, -1.0, "y < 0, x < 0"),
    (-1e-3, -5.0, "y < 0, x < 0"),
    (0.0, 3.0, "y > 0, x = 0"),
    (-0.0, 3.0, "y > 0, x = 0"),
    (0.0, -3.0, "y < 0, x = 0"),
]


def _lecture_atan2(x, y, case):
    x, y = mp.mpf(x), mp.mpf(y)
    return {
        "x > 0": lambda: mp.atan(y / x),
        "y >= 0, x < 0": lambda: mp.pi + mp.atan(y / x),
        "y < 0, x < 0": lambda: -mp.pi + mp.atan(y / x),
        "y > 0, x = 0": lambda: mp.pi / 2,
        "y < 0, x = 0": lambda: -mp.pi / 2,
    }[case]()


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize(("x", "y", "case"), ATAN2_TABLE, ids=lambda v: str(v))
def test_lecture_atan2_table(x, y, case, dtype):
    ref = _lecture_atan2(x, y, case)
    p = np.array([x, y, 0.5], dtype)
    theta = rk.cylindrical_from_cartesian(p)[1]
    phi = rk.spherical_from_cartesian(p)[2]
    assert theta == phi
    assert angle_err_eps(theta, ref, dtype) <= BUDGET["coordinates_angle"]
    # Exactly the stored ±π/2 and π on the axes.
    exact = {"y > 0, x = 0": np.pi / 2, "y < 0, x = 0": -np.pi / 2}.get(case, np.pi if y == 0 else None)
    if exact is not None:
        assert theta == dtype(exact)
    deg = rk.cylindrical_from_cartesian(p, degrees=True)[1]
    assert angle_err_eps(deg, ref, dtype, degrees=True) <= BUDGET["coordinates_angle"]
    if exact is not None:
        assert deg == dtype(180 * exact / np.pi)  # 90, −90, 180 exactly


def test_lecture_atan2_undefined_at_the_origin():
    # "undefined for (0, 0)": the singularity x = y = 0, reported, θ = 0 given.
    for x, y in [(0.0, 0.0), (-0.0, 0.0), (0.0, -0.0), (-0.0, -0.0)]:
        c, status = rk.cylindrical_from_cartesian([x, y, 2.0], return_status=True)
        np.testing.assert_array_equal(c, [0.0, 0.0, 2.0])
        assert status == Status.AZIMUTH_UNDEFINED


# --------------------------------------------------------------------------
# Statuses of the singular points.
# --------------------------------------------------------------------------


def test_cylindrical_statuses():
    p = np.array([[1.0, 2.0, 3.0], [0.0, 0.0, 3.0], [0.0, 0.0, 0.0], [0.0, 1e-300, 0.0], [-0.0, 0.0, -1.0]])
    out = rk.cylindrical_from_cartesian(p, return_status=True)
    assert isinstance(out, rk.Coordinates) and out.coords is out[0] and out.status is out[1]
    assert out.status.dtype == np.int8 and out.status.shape == (5,)
    assert [Status(s) for s in out.status] == [
        Status.REGULAR, Status.AZIMUTH_UNDEFINED, Status.AZIMUTH_UNDEFINED, Status.REGULAR, Status.AZIMUTH_UNDEFINED,
    ]  # fmt: skip
    np.testing.assert_array_equal(out.coords[[1, 2, 4]], [[0.0, 0.0, 3.0], [0.0, 0.0, 0.0], [0.0, 0.0, -1.0]])
    assert out.coords[3, 1] == np.pi / 2  # 1e-300 off the axis is regular, with its exact azimuth
    np.testing.assert_array_equal(rk.cylindrical_from_cartesian(p), out.coords)


def test_spherical_statuses():
    p = np.array([[1, 2, 3], [0, 0, 3], [0, 0, -2], [0, 0, 0], [-0.0, 0, -0.0], [1e-300, 0, 1]])
    s, status = rk.spherical_from_cartesian(p, return_status=True)
    assert status.dtype == np.int8
    assert [Status(v) for v in status] == [
        Status.REGULAR, Status.AZIMUTH_UNDEFINED, Status.AZIMUTH_UNDEFINED, Status.ORIGIN, Status.ORIGIN, Status.REGULAR,
    ]  # fmt: skip
    # On the z axis φ = 0 and θ = 0 (+z) or π (−z); at the origin θ = φ = 0.
    np.testing.assert_array_equal(s[1:5], [[3.0, 0.0, 0.0], [2.0, np.pi, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]])
    assert s[5, 1] == 1e-300 and s[5, 2] == 0.0  # θ = atan2(1e-300, 1), exact; φ = 0 regularly


@pytest.mark.parametrize("name", ["cylindrical_from_cartesian", "spherical_from_cartesian"])
def test_status_of_invalid_element_is_regular(name):
    """Straight from the gufunc: an invalid element is NaN with status REGULAR (0)."""
    with np.errstate(invalid="ignore"):
        c, status = getattr(gu, name)(np.array([[np.nan, 0.0, 0.0], [0.0, 0.0, 0.0]]))
    assert np.isnan(c[0]).all() and status[0] == Status.REGULAR
    assert status[1] == (Status.ORIGIN if name.startswith("spherical") else Status.AZIMUTH_UNDEFINED)


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("kind", list(INVERSE))
def test_status_batches_and_layouts(kind, dtype):
    """The status follows batching, broadcasting and strides as the values do."""
    func = INVERSE[kind]
    rng = np.random.default_rng(3)
    p = rng.normal(size=(4, 5, 3)).astype(dtype)
    p[rng.random((4, 5)) < 0.4, :2] = 0.0
    p[0, 0] = p[3, 4] = 0.0
    c, status = func(p, return_status=True)
    assert status.shape == (4, 5)
    for idx in np.ndindex(4, 5):
        one = func(p[idx], return_status=True)
        assert one.status == status[idx] and one.coords.tobytes() == c[idx].tobytes()
    strided = np.asfortranarray(p)[::-1, ::2]
    got = func(strided, return_status=True)
    np.testing.assert_array_equal(got.status, status[::-1, ::2])
    assert got.coords.tobytes() == np.ascontiguousarray(c[::-1, ::2]).tobytes()
    # Strided int8 and real outputs given to the gufunc itself.
    uf = getattr(gu, f"{kind}_from_cartesian")
    out_c = np.full((4, 5, 6), -7, dtype)[..., ::2]
    out_s = np.full((4, 10), -7, np.int8)[:, ::2]
    uf(p, out=(out_c, out_s))
    np.testing.assert_array_equal(out_s, status)
    assert np.ascontiguousarray(out_c).tobytes() == c.tobytes()


# --------------------------------------------------------------------------
# Ranges of the angles and the cut of atan2.
# --------------------------------------------------------------------------


@pytest.mark.parametrize("degrees", [False, True], ids=["rad", "deg"])
@pytest.mark.parametrize("dtype", DTYPES)
def test_angle_ranges(dtype, degrees):
    """Azimuths in (−π, π] and polar angles in [0, π], as the dtype stores π:
    −π itself never comes out, +π does (the negative x axis)."""
    half = dtype(180.0) if degrees else _pi(dtype)
    p = np.concatenate(list(point_regimes(np.random.default_rng(5), dtype).values()))
    theta = rk.cylindrical_from_cartesian(p, degrees=degrees)[:, 1]
    s = rk.spherical_from_cartesian(p, degrees=degrees)
    for azimuth in (theta, s[:, 2]):
        assert ((azimuth > -half) & (azimuth <= half)).all()
        assert (azimuth == half).any()
        assert not np.signbit(azimuth[azimuth == 0]).any()  # +0, never −0
    assert ((s[:, 1] >= 0) & (s[:, 1] <= half)).all()


def test_float32_cut_is_decided_as_stored():
    """float32 data is computed in double; −π + 1e-8 rounds to float32's −π,
    and so is returned as +π, in both backends."""
    import rigidkit._xp.coordinates as xpc

    p = np.array([[-1.0, -1e-8, 0.0], [-1.0, -1e-6, 0.0]], np.float32)
    for theta in (rk.cylindrical_from_cartesian(p)[:, 1], xpc.cylindrical_from_cartesian(p)[0][:, 1]):
        assert theta[0] == _pi(np.float32)
        assert -_pi(np.float32) < theta[1] < -3.14159  # a whole float32 ulp away: kept
    # In float64 the same point keeps its own azimuth.
    assert rk.cylindrical_from_cartesian(p[0].astype(np.float64))[1] == math.atan2(np.float32(-1e-8), -1.0)


# --------------------------------------------------------------------------
# Degrees.
# --------------------------------------------------------------------------


@pytest.mark.parametrize("dtype", DTYPES)
def test_degrees_exact_on_the_axes(dtype):
    axes = np.array([[2.0, 0, 1], [0, 2.0, 1], [-2.0, 0, 1], [0, -2.0, 1], [-2.0, -0.0, 1]], dtype)
    np.testing.assert_array_equal(rk.cylindrical_from_cartesian(axes, degrees=True)[:, 1], [0, 90, 180, -90, 180])
    p = np.array([[0, 0, 3.0], [0, 0, -3.0], [3.0, 0, 0], [0, -3.0, 0]], dtype)
    np.testing.assert_array_equal(rk.spherical_from_cartesian(p, degrees=True), [[3, 0, 0], [3, 180, 0], [3, 90, 0], [3, 90, -90]])
    # Multiples of 90° back to exact zeros, in both direct maps.
    k = np.arange(-8, 9, dtype=dtype)
    c = np.stack([np.full_like(k, 2), 90 * k, np.ones_like(k)], axis=-1)
    quarter = k.astype(int) % 4
    p = rk.cartesian_from_cylindrical(c, degrees=True)
    np.testing.assert_array_equal(p[:, :2], 2 * np.array([[1, 0], [0, 1], [-1, 0], [0, -1]])[quarter])
    np.testing.assert_array_equal(rk.cartesian_from_spherical(c, degrees=True)[:, 2], 2 * np.array([1, 0, -1, 0])[quarter])
    s = np.array([[2.0, 90.0, 180.0], [2.0, 180.0, 45.0]], dtype)
    np.testing.assert_array_equal(rk.cartesian_from_spherical(s, degrees=True), [[-2, 0, 0], [0, 0, -2]])


@pytest.mark.parametrize("kind", list(INVERSE))
def test_degrees_are_radians_times_180_over_pi(kind):
    rng = np.random.default_rng(9)
    p = rng.normal(size=(200, 3))
    rad, deg = INVERSE[kind](p), INVERSE[kind](p, degrees=True)
    angles = [1] if kind == "cylindrical" else [1, 2]
    np.testing.assert_array_equal(np.delete(rad, angles, axis=-1), np.delete(deg, angles, axis=-1))
    # Each side within 2 eps (radians) of the exact angle (oracle test below),
    # and 180/π scales radians to degrees: 4 eps of 180/π.
    np.testing.assert_allclose(np.degrees(rad[:, angles]), deg[:, angles], rtol=0, atol=4 * EPS * 180 / np.pi)
    c = np.abs(p) * 2  # r ≤ 8, angles up to about 8 rad
    c_deg = c.copy()
    c_deg[:, angles] = np.degrees(c[:, angles])
    # |x|, |y| ≤ r ≤ 8: a few roundings of sines, cosines and products each
    # (and of the conversion to degrees): 4 eps of 8.
    np.testing.assert_allclose(DIRECT[kind](c), DIRECT[kind](c_deg, degrees=True), rtol=0, atol=4 * EPS * 8)


# --------------------------------------------------------------------------
# Round trips.
# --------------------------------------------------------------------------


def _status_of(p, kind):
    """The status the lecture's singularities give the point p."""
    if not p[:2].any():
        return Status.ORIGIN if kind == "spherical" and p[2] == 0 else Status.AZIMUTH_UNDEFINED
    return Status.REGULAR


def _close_to(p, q, k):
    """|p − q| ≤ k eps |q|, plus a few subnormal steps (below the normal range
    products lose relative precision, not absolute)."""
    p, q = np.asarray(p, np.float64), np.asarray(q, np.float64)
    m = max(np.max(np.abs(q)), TINY)
    scale = m * np.linalg.norm(q / m)  # |q| without overflow
    err = m * np.linalg.norm((p - q) / m)
    assert err <= k * EPS * scale + 8 * TINY, f"{err / (EPS * max(scale, TINY)):.2f} eps of |p|"


# Back to Cartesian: r and the angles within about 1 eps each (the oracle
# below), then a sine or cosine and a product per factor, ½ eps each: about
# 3.5 eps of |p| for cylindrical, 4.5 with the spherical's third factor
# (measured on 3e5 points: 1.5 and 1.9).  Degrees add the rounding of the
# conversion to radians inside sincos_deg.
ROUND_TRIP_EPS = {"cylindrical": 4, "spherical": 5}


@settings(max_examples=200, deadline=None)
@given(points())
@example(np.array([-1.0, -0.0, 0.0]))  # the cut of atan2, y = −0
@example(np.array([-1.0, -1e-300, 5.0]))
@example(np.array([0.0, 0.0, -3.0]))  # the z axis
@example(np.array([0.0, 0.0, 0.0]))
@example(np.array([1e-300, 2e-300, 1e300]))  # |z| ≫ |x|, |y|
@example(np.array([1e300, -1e300, 1e-300]))
def test_round_trip_cartesian(p):
    for kind, inverse in INVERSE.items():
        c, status = inverse(p, return_status=True)
        _close_to(DIRECT[kind](c), p, ROUND_TRIP_EPS[kind])
        cd = inverse(p, degrees=True)
        _close_to(DIRECT[kind](cd, degrees=True), p, ROUND_TRIP_EPS[kind] + 1)
        assert status == _status_of(p, kind)


@pytest.mark.parametrize("dtype", DTYPES)
def test_round_trip_canonical_coordinates(dtype):
    """Canonical coordinates (r > 0, angles in range) come back: r relative,
    angles absolute, within the errors of the two maps (4 eps each, twice).
    Azimuths are compared modulo 2π: float32's π is above the real π, so an
    azimuth of float32(π) is the direction −π + 9e-8, and comes back so."""
    rng = np.random.default_rng(17)
    n = 200
    r = np.exp(rng.uniform(-5, 5, n))
    az = np.concatenate([rng.uniform(-np.pi, np.pi, n - 6), [np.pi, -np.pi + 1e-6, np.pi / 2, -np.pi / 2, 0.0, 1e-9]])
    polar = np.concatenate([rng.uniform(0, np.pi, n - 6), [1e-9, np.pi - 1e-6, np.pi / 2, 0.3, 2.0, 3.0]])
    eps = np.finfo(dtype).eps
    cyl = np.stack([r, az, rng.normal(size=n)], axis=-1).astype(dtype)
    back = rk.cylindrical_from_cartesian(rk.cartesian_from_cylindrical(cyl))
    np.testing.assert_allclose(back[:, 0], cyl[:, 0], rtol=4 * eps, atol=0)
    np.testing.assert_allclose(_wrap(back[:, 1] - cyl[:, 1]), 0, rtol=0, atol=8 * eps)
    np.testing.assert_array_equal(back[:, 2], cyl[:, 2])
    sph = np.stack([r, polar, az], axis=-1).astype(dtype)
    back = rk.spherical_from_cartesian(rk.cartesian_from_spherical(sph))
    np.testing.assert_allclose(back[:, 0], sph[:, 0], rtol=4 * eps, atol=0)
    np.testing.assert_allclose(back[:, 1], sph[:, 1], rtol=0, atol=8 * eps)
    np.testing.assert_allclose(_wrap(back[:, 2] - sph[:, 2]), 0, rtol=0, atol=8 * eps)


def _wrap(d):
    """An angle difference in float64, modulo 2π, in [−π, π)."""
    d = np.asarray(d, np.float64)
    return (d + np.pi) % (2 * np.pi) - np.pi


# --------------------------------------------------------------------------
# The mpmath oracle.
# --------------------------------------------------------------------------

REGIME_NAMES = list(point_regimes(np.random.default_rng(0)))


@pytest.mark.parametrize("degrees", [False, True], ids=["rad", "deg"])
@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("regime", REGIME_NAMES)
def test_oracle_inverse(regime, dtype, degrees):
    p = point_regimes(np.random.default_rng(20261214), dtype)[regime]
    cyl, cyl_status = rk.cylindrical_from_cartesian(p, degrees=degrees, return_status=True)
    sph, sph_status = rk.spherical_from_cartesian(p, degrees=degrees, return_status=True)
    assert cyl.dtype == sph.dtype == dtype
    worst_r = worst_angle = 0.0
    for i in range(len(p)):
        c, s = oracle.cylindrical_from_cartesian(p[i]), oracle.spherical_from_cartesian(p[i])
        worst_r = max(worst_r, radius_err_eps(cyl[i, 0], c[0], dtype), radius_err_eps(sph[i, 0], s[0], dtype))
        worst_angle = max(
            worst_angle,
            angle_err_eps(cyl[i, 1], c[1], dtype, degrees, modulo_turn=True),
            angle_err_eps(sph[i, 1], s[1], dtype, degrees),
            angle_err_eps(sph[i, 2], s[2], dtype, degrees, modulo_turn=True),
        )
        assert cyl[i, 2] == p[i, 2]  # h = z, exactly
        assert cyl_status[i] == _status_of(p[i], "cylindrical") and sph_status[i] == _status_of(p[i], "spherical")
    # the budget and the ratchet of today's worst (oracle.RATCHET)
    oracle.check("coordinates_radius", worst_r, dtype, where=regime)
    oracle.check("coordinates_angle", worst_angle, dtype, where=regime)


def _direct_inputs(rng, dtype, degrees):
    """(r, angle, angle) rows: r = 0, tiny, huge and log-uniform; angles at the
    hard values (quarter turns, tiny, near π, large) and uniform."""
    tiny, huge = (1e-300, 1e300) if dtype == np.float64 else (1e-35, 1e35)
    n = 64
    if degrees:
        hard = [0.0, 90.0, -90.0, 180.0, 270.0, 45.0, 1e-8, 89.99999, 180 - 1e-6, 359.9999, -720.0, 1e6 + 0.5]
        a = np.concatenate([hard, rng.uniform(-1000, 1000, n - len(hard))])
    else:
        hard = [0.0, 1e-9, -1e-300, np.pi / 2, np.pi, -np.pi, np.pi - 1e-8, 2 * np.pi, 40.0, 1e5, -3.0, 1.0]
        a = np.concatenate([hard, rng.uniform(-7, 7, n - len(hard))])
    r = np.exp(rng.uniform(-3, 3, n))
    r[:4] = [0.0, tiny, huge, 1.0]
    return np.stack([rng.permutation(r), a, rng.permutation(a)], axis=-1).astype(dtype)


@pytest.mark.parametrize("degrees", [False, True], ids=["rad", "deg"])
@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("kind", list(DIRECT))
def test_oracle_direct(kind, dtype, degrees):
    c = _direct_inputs(np.random.default_rng(_seed_of(kind, dtype, degrees)), dtype, degrees)
    if kind == "cylindrical":
        c[:, 2] *= 10.0 ** np.arange(-4, 4).repeat(8)  # h: any value, returned exactly
    p = DIRECT[kind](c, degrees=degrees)
    assert p.dtype == dtype
    ref = getattr(oracle, f"cartesian_from_{kind}")
    comps = 2 if kind == "cylindrical" else 3  # the cylindrical z = h is checked exactly
    worst = 0.0
    for i in range(len(c)):
        exact = ref(c[i], degrees)
        worst = max(worst, scaled_err_eps(p[i, :comps], exact[:comps], c[i, 0], dtype))
    if kind == "cylindrical":
        np.testing.assert_array_equal(p[:, 2], c[:, 2])
    oracle.check(f"cartesian_from_{kind}", worst, dtype)  # the budget and the ratchet


@pytest.mark.parametrize("scale", [1e-300, 1e-160, 1e160, 1e300, 2.0**-1060], ids=str)
def test_radius_at_extreme_scales(scale):
    """r of points of norm 1e-300 and 1e300: no overflow or underflow in the
    squares, the same relative accuracy (subnormal norms: in subnormal steps)."""
    rng = np.random.default_rng(int(-math.log2(scale)) % 97)
    d = rng.normal(size=(32, 3))
    p = d / np.linalg.norm(d, axis=-1, keepdims=True) * scale
    cyl, sph = rk.cylindrical_from_cartesian(p), rk.spherical_from_cartesian(p)
    for i in range(len(p)):
        c, s = oracle.cylindrical_from_cartesian(p[i]), oracle.spherical_from_cartesian(p[i])
        assert radius_err_eps(cyl[i, 0], c[0], np.float64) <= BUDGET["coordinates_radius"]
        assert radius_err_eps(sph[i, 0], s[0], np.float64) <= BUDGET["coordinates_radius"]
        assert angle_err_eps(sph[i, 1], s[1], np.float64) <= BUDGET["coordinates_angle"]
        assert angle_err_eps(cyl[i, 1], c[1], np.float64, modulo_turn=True) <= BUDGET["coordinates_angle"]


_BACKENDS = {
    "gufunc": (rk.spherical_from_cartesian, rk.cylindrical_from_cartesian),
    "xp": (lambda p: xpc.spherical_from_cartesian(p)[0], lambda p: xpc.cylindrical_from_cartesian(p)[0]),
}


@pytest.mark.parametrize("backend", list(_BACKENDS))
@pytest.mark.parametrize("theta", [1e-8, 1e-30, 1e-200, 3e-300])
def test_small_angles_relative(theta, backend):
    """Small polar angles and azimuths keep their relative accuracy (DESIGN:
    ≤ 4 ulp relative on small angles), also when |z| ≫ |x|, |y| at any scale
    (where x² would underflow at the scale of p)."""
    spherical, cylindrical = _BACKENDS[backend]
    for scale in [k for k in (1.0, 1e-90, 1e150) if theta * k > 1e-300]:  # θ·scale stays a normal number
        s = spherical(np.array([theta, 0.0, 1.0]) * scale)
        assert abs(s[1] - theta) <= 4 * EPS * theta, s[1]
        c = cylindrical(np.array([1.0, theta, 0.0]) * scale)
        assert abs(c[1] - theta) <= 4 * EPS * theta, c[1]


# --------------------------------------------------------------------------
# Other backends with the status.
# --------------------------------------------------------------------------


@pytest.mark.parametrize("kind", list(INVERSE))
def test_strict_return_status(kind):
    xs = pytest.importorskip("array_api_strict")
    p = np.array([[1.0, 2.0, 3.0], [0.0, 0.0, 1.0], [0.0, 0.0, 0.0], [np.nan, 0.0, 0.0]])
    out = INVERSE[kind](xs.asarray(p), return_status=True)
    assert isinstance(out, rk.Coordinates)
    assert out.status.dtype == xs.int8 and out.coords.dtype == xs.float64
    with np.errstate(invalid="ignore"):
        c, status = getattr(gu, f"{kind}_from_cartesian")(p)
    np.testing.assert_array_equal(np.asarray(out.status), status)  # NaN element: REGULAR in both
    np.testing.assert_allclose(np.asarray(out.coords), c, rtol=4 * EPS, atol=0)


def test_dask_return_status_lazy():
    da = pytest.importorskip("dask.array")
    p = np.random.default_rng(2).normal(size=(10, 3))
    p[[1, 6], :2] = 0.0
    d = da.from_array(p, chunks=(4, 3))
    coords, status = rk.cylindrical_from_cartesian(d, return_status=True)
    assert isinstance(status, da.Array) and status.dtype == np.int8
    expected = rk.cylindrical_from_cartesian(p, return_status=True)
    np.testing.assert_array_equal(status.compute(), expected.status)
    assert coords.compute().tobytes() == expected.coords.tobytes()
