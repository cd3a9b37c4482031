"""Inputs and the mpmath ulp measure for trig.hpp's lane functions.

Shared by tests/test_trig.py (a few thousand points) and
benchmarks/measure_trig_ulp.py (the full-size run): each regime is a function
of (rng, n) giving n inputs, so the two sizes measure the same regimes.
"""

from __future__ import annotations

import math

import mpmath as mp
import numpy as np

PREC = 200  # bits: enough for every input here (sin/cos of x < 2^19 needs ~130; mpmath adds more for larger x)
TINY = 2.0**-1074


def ulp_of(exact):
    """The ulp of a double at the exact value ``exact`` (an mpf): the spacing
    of the binade holding |exact|, 2^-1074 at most for subnormals."""
    if exact == 0:
        return mp.mpf(TINY)
    _, e = mp.frexp(exact)  # exact = m·2^e, 1/2 ≤ |m| < 1
    return mp.ldexp(1, max(int(e) - 53, -1074))


def ulps(got, exact):
    """|got − exact| in ulps of the exact value (inf if got is not finite)."""
    if not math.isfinite(got):
        return math.inf
    return float(abs(mp.mpf(float(got)) - exact) / ulp_of(exact))


def exact_atan2(y, x):
    with mp.workprec(PREC):
        return mp.atan2(mp.mpf(float(y)), mp.mpf(float(x)))


def exact_sincos(x):
    with mp.workprec(PREC):
        v = mp.mpf(float(x))
        return mp.sin(v), mp.cos(v)


def _signs(rng, y, x):
    """(y, x) in all four quadrants at random."""
    return y * rng.choice([-1.0, 1.0], y.size), x * rng.choice([-1.0, 1.0], x.size)


def _steps(rng, n, lo, hi):
    """n random integers k with lo ≤ |k| < hi, of random sign (ulp steps)."""
    return rng.integers(lo, hi, n) * rng.choice([-1, 1], n)


# Regimes of (y, x) for atan2, each (rng, n) -> (y, x).
def atan2_uniform(rng, n):
    return _signs(rng, rng.random(n), rng.random(n))


def atan2_unit_circle(rng, n):
    a = rng.uniform(-np.pi, np.pi, n)
    return np.sin(a), np.cos(a)


def atan2_near_axes(rng, n):
    """One coordinate 2^-60 to 2^-1 of the other, on either axis."""
    big = rng.uniform(0.5, 2.0, n)
    small = big * 2.0 ** rng.uniform(-60, -1, n)
    swap = rng.random(n) < 0.5
    return _signs(rng, np.where(swap, big, small), np.where(swap, small, big))


def atan2_near_diagonals(rng, n):
    """|y| = |x|·(1 + k·2^-52), |k| < 2^12, and exactly on the diagonals."""
    x = rng.uniform(0.5, 2.0, n)
    k = _steps(rng, n, 0, 2**12)
    return _signs(rng, x * (1.0 + k * 2.0**-52), x)


def atan2_near_breakpoints(rng, n):
    """t = min/max within a few thousand ulps of the reduction's breakpoints
    (vatan2: 1/4, 11/16; vatan2_q1: 7/16, 11/16, 19/16, 39/16)."""
    b = rng.choice([0.25, 0.4375, 0.6875, 1.1875, 2.4375], n)
    t = b * (1.0 + _steps(rng, n, 0, 2**12) * 2.0**-52)
    x = rng.uniform(0.5, 2.0, n)
    return _signs(rng, t * x, x)


def atan2_wide(rng, n):
    """Each coordinate log-uniform over 2^±60."""
    return _signs(rng, 2.0 ** rng.uniform(-60, 60, n), 2.0 ** rng.uniform(-60, 60, n))


def atan2_near_cut(rng, n):
    """x < 0 and y a tiny ±(2^-1074 … 2^-20)·|x|, or ±0: around the −π cut."""
    x = -(2.0 ** rng.uniform(-60, 60, n))
    y = x * 2.0 ** rng.uniform(-1074, -20, n) * rng.choice([-1.0, 1.0], n)
    y[: max(1, n // 50)] = 0.0
    return y, x


def atan2_tiny_huge(rng, n):
    """A pair at unit ratio scaled to 2^±(500 … 1023), subnormals included,
    and pairs of very different size (ratio 2^±(200 … 2000))."""
    y, x = _signs(rng, rng.uniform(0.1, 1.0, n), rng.uniform(0.1, 1.0, n))
    e = rng.uniform(500, 1023, n) * rng.choice([-1, 1], n)
    s = np.ldexp(1.0, e.astype(int))
    ys, xs = y * s, x * s
    far = rng.random(n) < 0.3
    ey = rng.integers(-1074, 1023, n)
    ys = np.where(far, y * np.ldexp(1.0, ey), ys)
    xs = np.where(far, x * np.ldexp(1.0, np.clip(ey + rng.integers(200, 600, n) * rng.choice([-1, 1], n), -1074, 1023)), xs)
    return ys, xs


ATAN2_REGIMES = {
    "uniform": atan2_uniform,
    "unit circle": atan2_unit_circle,
    "near the axes": atan2_near_axes,
    "near the diagonals": atan2_near_diagonals,
    "near the breakpoints": atan2_near_breakpoints,
    "over 2^±60": atan2_wide,
    "near the −π cut": atan2_near_cut,
    "tiny and huge": atan2_tiny_huge,
}


# Regimes of x for sin and cos, each (rng, n) -> x.
def sincos_quarter_turn(rng, n):
    return rng.uniform(-np.pi, np.pi, n)


def sincos_near_multiples(rng, n):
    """Within 2^-40·k of k·π/4 (k up to 2^16): the reduction's cancellations
    around k·π/2 and the kernel's edge at π/4."""
    k = rng.integers(-(2**16), 2**16, n)
    return k * (np.pi / 4) * (1.0 + rng.uniform(-1, 1, n) * 2.0**-40) + _steps(rng, n, 0, 4) * 2.0**-50


def sincos_fl_multiples(rng, n):
    """fl(k·π/2) itself and its neighbours, |k| < 2^18: r ≈ 6e-17·k after the
    reduction, where the last part of π/2 decides."""
    k = rng.integers(-(2**18), 2**18, n).astype(float)
    x = k * (np.pi / 2)
    return np.nextafter(x, x + _steps(rng, n, 0, 3))


def sincos_reduced_range(rng, n):
    """Uniform over |x| < 2^19, the whole reduced range."""
    return rng.uniform(-(2.0**19), 2.0**19, n)


def sincos_tiny_huge(rng, n):
    """|x| from 2^-1074 to 2^-20 (sin x = x, cos x = 1), around 2^19 (the
    switch to libm) and up to 1e308 (libm)."""
    tiny = 2.0 ** rng.uniform(-1074, -20, n)
    edge = 2.0**19 * (1.0 + _steps(rng, n, 0, 2**10) * 2.0**-52)
    huge = 2.0 ** rng.uniform(19, 1023, n)
    pick = rng.integers(0, 3, n)
    return np.choose(pick, [tiny, edge, huge]) * rng.choice([-1.0, 1.0], n)


SINCOS_REGIMES = {
    "[−π, π]": sincos_quarter_turn,
    "near k·π/4": sincos_near_multiples,
    "fl(k·π/2) ± ulps": sincos_fl_multiples,
    "(−2^19, 2^19)": sincos_reduced_range,
    "tiny and huge": sincos_tiny_huge,
}
