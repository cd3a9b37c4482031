"""trig.hpp's hand-written lane functions against mpmath, in ulps.

vatan2 (the full-quadrant atan2 of R → Euler), vatan2_q1 (the first-quadrant
one of quat → axis-angle) and vsincos (sin and cos of the axis-angle and pose
exponentials) are reached through the test-only gufuncs ``_test_atan2``,
``_test_atan2_q1`` and ``_test_sincos``, each exactly one call per element.
The regimes (tests/trig_cases.py: around the −π cut, the axes, the
diagonals, the reduction's breakpoints, tiny and huge arguments) are those of
benchmarks/measure_trig_ulp.py, which measures the figures below over 1.2e7
inputs; here a few hundred per regime keep the test fast.  The bounds are the
figures trig.hpp states, which that script measured (a bound in ulps of the
exact value: 0.5 is a correctly rounded result).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import trig_cases as tc
from rigidkit._kernels import _gufuncs as gu

N = 300  # per regime: 8 atan2 regimes, 5 sin/cos ones, ~4 s of mpmath in all
# The worst errors over 1.2e7 inputs (benchmarks/measure_trig_ulp.py), as
# trig.hpp states them.
VATAN2_ULP = 0.58  # 0.574 measured
VATAN2_Q1_ULP = 1.5  # 1.498
VSINCOS_ULP = 0.8  # sin 0.794, cos 0.789 (2.35 before the reduction kept its tail)


def _seed(*parts):
    return sum(ord(ch) * (i + 1) for i, ch in enumerate("/".join(map(str, parts)))) % 2**32


def _lanes_and_scalar(uf, *args):
    """The gufunc on contiguous input (lanes for the first n − n mod 4
    elements) and on a strided copy (the scalar loop for every element):
    the bits must agree."""
    lanes = uf(*args)
    strided = [np.repeat(a, 2)[::2] for a in args]
    assert not strided[0].flags.c_contiguous
    scalar = uf(*strided)
    for a, b in zip(lanes if isinstance(lanes, tuple) else (lanes,), scalar if isinstance(scalar, tuple) else (scalar,)):
        np.testing.assert_array_equal(a.view(np.int64), b.view(np.int64))
    return lanes


@pytest.mark.parametrize("regime", tc.ATAN2_REGIMES, ids=str)
def test_vatan2_ulps(regime):
    rng = np.random.default_rng(_seed("atan2", regime))
    y, x = tc.ATAN2_REGIMES[regime](rng, N)
    got = _lanes_and_scalar(gu._test_atan2, y, x)
    errs = [tc.ulps(g, tc.exact_atan2(b, a)) for g, b, a in zip(got, y, x)]
    assert max(errs) <= VATAN2_ULP, (max(errs), y[int(np.argmax(errs))], x[int(np.argmax(errs))])


@pytest.mark.parametrize("regime", tc.ATAN2_REGIMES, ids=str)
def test_vatan2_q1_ulps(regime):
    rng = np.random.default_rng(_seed("atan2_q1", regime))
    y, x = (np.abs(a) for a in tc.ATAN2_REGIMES[regime](rng, N))
    keep = (y > 0) | (x > 0)  # not defined at (0, 0)
    y, x = y[keep], x[keep]
    got = _lanes_and_scalar(gu._test_atan2_q1, y, x)
    errs = [tc.ulps(g, tc.exact_atan2(b, a)) for g, b, a in zip(got, y, x)]
    assert max(errs) <= VATAN2_Q1_ULP, (max(errs), y[int(np.argmax(errs))], x[int(np.argmax(errs))])


@pytest.mark.parametrize("regime", tc.SINCOS_REGIMES, ids=str)
def test_vsincos_ulps(regime):
    rng = np.random.default_rng(_seed("sincos", regime))
    x = tc.SINCOS_REGIMES[regime](rng, N)
    s, c = _lanes_and_scalar(gu._test_sincos, x)
    exact = [tc.exact_sincos(v) for v in x]
    es = [tc.ulps(g, e[0]) for g, e in zip(s, exact)]
    ec = [tc.ulps(g, e[1]) for g, e in zip(c, exact)]
    assert max(es) <= VSINCOS_ULP, (max(es), x[int(np.argmax(es))])
    assert max(ec) <= VSINCOS_ULP, (max(ec), x[int(np.argmax(ec))])


def test_vatan2_exact_values_and_zeros():
    """The axes and the diagonals give the double nearest the exact angle
    (fl(π/2), fl(π), fl(π/4), fl(3π/4)), (0, 0) gives 0 or π, and y = −0
    reads as y ≥ 0 (trig.hpp: callers make −π and −0 canonical)."""
    pi, h, q = math.pi, math.pi / 2, math.pi / 4
    y = np.array([0.0, 0.0, 1.0, -1.0, 1e-300, 1e300, -1e300, 1.0, -1.0, 2.0**-1074, -0.0, 0.0, -0.0, 0.0, 3e-310])
    x = np.array([1.0, -1.0, 0.0, 0.0, 1e-300, 1e300, -1e300, 0.0, 0.0, 2.0**-1074, -1.0, 0.0, 0.0, -0.0, 3e-310])
    want = np.array([0.0, pi, h, -h, q, q, -3 * q, h, -h, q, pi, 0.0, 0.0, 0.0, q])
    got = _lanes_and_scalar(gu._test_atan2, y, x)
    np.testing.assert_array_equal(got, want)
    assert float(tc.exact_atan2(1.0, 0.0)) == h and float(tc.exact_atan2(1.0, -1.0)) == 3 * q  # the references


def test_vatan2_beyond_the_exact_product_range():
    """two_prod is exact for factors within 2^±400 only: vatan2 gave NaN for
    coordinates beyond about 1e300 and a wrong angle (~1e15 ulp) when both
    are below 2^-1000; vatan2_q1 gave atan2(1e-310, 3e-310) = 1e-9."""
    y = np.array([1e305, 1.7e308, 1.3e300, 3e-310, 1e-310, 1e-320])
    x = np.array([1e306, 1.6e308, 1.7e300, 1e-310, 3e-310, 2e-320])
    for uf in (gu._test_atan2, gu._test_atan2_q1):
        got = _lanes_and_scalar(uf, y, x)
        errs = [tc.ulps(g, tc.exact_atan2(b, a)) for g, b, a in zip(got, y, x)]
        assert max(errs) <= VATAN2_Q1_ULP, (uf.__name__, errs)


def test_vsincos_exact_values():
    """sin ±0 = 0 (the sign of a zero is not kept: r = −0 + 0), cos 0 = 1,
    sin x = x for tiny x."""
    x = np.array([0.0, -0.0, 1e-300, -(2.0**-1074), 1e-9])
    s, c = _lanes_and_scalar(gu._test_sincos, x)
    np.testing.assert_array_equal(s[:4], x[:4])
    np.testing.assert_array_equal(c[:4], 1.0)
    assert s[4] == float(tc.exact_sincos(1e-9)[0])


def test_test_gufuncs_are_private():
    """The _test_* gufuncs are no public name."""
    import rigidkit as rk

    names = {n for n in dir(gu) if n.startswith("_test_")}
    assert names == {"_test_atan2", "_test_atan2_q1", "_test_sincos"}
    assert not names & set(rk.__all__) and not any(hasattr(rk, n) for n in names)
