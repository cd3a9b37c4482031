"""Helpers shared by the Array API families."""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np

# The dtype policy and the backend detector are rigidkit's, one copy each.
from .._policy import asarray_float, cast_float, namespace


def common(*arrays):
    """Namespace, and the arrays as floats broadcast to one batch shape-free
    dtype (the result type of the inputs)."""
    xp = namespace(*arrays)
    scalar = [isinstance(a, (int, float)) and not isinstance(a, bool) for a in arrays]
    arrs = [None if s else asarray_float(a, xp) for a, s in zip(arrays, scalar)]
    present = [a for a in arrs if a is not None]
    dtype = xp.float64 if not present else present[0].dtype if len(present) == 1 else xp.result_type(*present)
    # Python numbers take the arrays' dtype, as NumPy's "weak" scalars do.
    arrs = [xp.asarray(v, dtype=dtype) if a is None else a for a, v in zip(arrs, arrays)]
    arrs = [xp.astype(a, dtype) if a.dtype != dtype else a for a in arrs]
    return xp, arrs


def nan_where(xp, ok, value, core_ndim):
    """``value`` with the elements where ``ok`` is False replaced by NaN."""
    for _ in range(core_ndim):
        ok = ok[..., None]
    return xp.where(ok, value, xp.asarray(float("nan"), dtype=value.dtype))


def all_finite(xp, a, core_ndim):
    ok = xp.isfinite(a)
    for _ in range(core_ndim):
        ok = xp.all(ok, axis=-1)
    return ok


def scaled_norm2(xp, a):
    """(a scaled to unit scale, |scaled|², scale) along the last axis, as
    scaled_norm2 in numerics.hpp: unchanged when the largest component has
    magnitude in [1/2, 2], else divided by a power of two (exactly)."""
    m = xp.max(xp.abs(a), axis=-1)
    inside = ((m >= 0.5) & (m <= 2.0)) | (m == 0)
    safe_m = xp.where(inside, xp.ones_like(m), m)
    # ⌊log2 m⌋ may round up to the exponent past the largest finite power of
    # two (log2(1.797e308) rounds to 1024): capped there, the scaled maximum
    # is still below 2 (and a power of two off either way changes nothing,
    # since the scaling is exact).
    emax = float(math.frexp(float(xp.finfo(m.dtype).max))[1] - 1)  # 1023 (float64), 127 (float32)
    e = xp.minimum(xp.floor(xp.log2(safe_m)), xp.asarray(emax, dtype=m.dtype))
    scale = xp.where(inside, xp.ones_like(m), xp.pow(xp.asarray(2.0, dtype=m.dtype), e))
    a = a / scale[..., None]
    return a, xp.sum(a * a, axis=-1), scale


def norm(xp, a):
    """|a| along the last axis for any finite ``a``: the norm at unit scale
    (scaled_norm2; accurate_norm3 for 3-vectors) times the power of two, so
    the squares neither overflow nor underflow.  inf only where |a| itself
    exceeds the dtype's largest number (no NumPy warning for that)."""
    s, n2, scale = scaled_norm2(xp, a)
    n = accurate_norm3(xp, s) if a.shape[-1] == 3 else xp.sqrt(n2)
    if xp is np:
        with np.errstate(over="ignore"):
            return n * scale
    return n * scale


def normalize(xp, a):
    """(a/|a|, ok) with ok False for a zero vector."""
    s, n2, _ = scaled_norm2(xp, a)
    ok = n2 > 0
    inv = 1.0 / xp.sqrt(xp.where(ok, n2, xp.ones_like(n2)))
    return s * inv[..., None], ok


# Error-free transformations (numerics.hpp's two_sum, two_prod, two_square),
# the one copy of the _xp backend, in the input's dtype: Veltkamp's split
# constant is 2^⌈p/2⌉ + 1 for its precision p (split_constant).


def split_constant(xp, dtype):
    """Veltkamp's 2^⌈p/2⌉ + 1 of ``dtype``: 2^27 + 1 for float64, 2^12 + 1 for float32."""
    return 4097.0 if dtype == xp.float32 else 134217729.0


def _split(a, c):
    """Veltkamp's split of a into (high, low) halves, c = split_constant."""
    t = c * a
    hi = t - (t - a)
    return hi, a - hi


def two_square(a, c):
    """a² = hi + lo exactly (Dekker, Veltkamp's split), as two_square in numerics.hpp."""
    ah, al = _split(a, c)
    hi = a * a
    return hi, ((ah * ah - hi) + 2.0 * ah * al) + al * al


def two_prod(a, b, c):
    """a·b = p + e exactly (Dekker's product), as two_prod in numerics.hpp."""
    p = a * b
    ah, al = _split(a, c)
    bh, bl = _split(b, c)
    return p, ((ah * bh - p) + ah * bl + al * bh) + al * bl


def two_sum(a, b):
    """a + b = s + e exactly (Knuth's TwoSum), as two_sum in numerics.hpp."""
    s = a + b
    bb = s - a
    return s, (a - (s - bb)) + (b - bb)


def accurate_norm3(xp, a):
    """|a| along the last axis, correctly rounded to within a few units of the
    dtype's doubled precision: accurate_norm3 in numerics.hpp."""
    split = split_constant(xp, a.dtype)
    (h0, l0), (h1, l1), (h2, l2) = (two_square(a[..., i], split) for i in range(3))
    s1, e1 = two_sum(h0, h1)
    s2, e2 = two_sum(s1, h2)
    lo = ((l0 + l1) + (l2 + e1)) + e2
    r = xp.sqrt(s2)
    rh, rl = two_square(r, split)
    nonzero = r > 0
    corr = (((s2 - rh) - rl) + lo) / xp.where(nonzero, 2.0 * r, xp.ones_like(r))
    return r + xp.where(nonzero, corr, xp.zeros_like(r))


def normalize3_accurate(xp, a):
    """(a/n, n, scale, ok) along the last axis, as normalize3_accurate in
    numerics.hpp: n the accurate norm of a at unit scale (|a| = n·scale), the
    unit vector by division (the kernel multiplies by a corrected reciprocal:
    each within about an ulp); ok False for a zero vector (u = 0, n = 1)."""
    s, n2, scale = scaled_norm2(xp, a)
    ok = n2 > 0
    n = xp.where(ok, accurate_norm3(xp, s), xp.ones_like(n2))
    return s / n[..., None], n, scale, ok


# -- series for the small-angle branches (gradients) ---------------------------
#
# Autodiff differentiates the formula that computed a value.  The regular
# formulas divide by |v| (or θ) and lose their derivative to cancellation as
# θ → 0: relative error about eps/θ, and NaN at θ = 0, where sqrt(|v|²) has an
# infinite derivative (a ``where`` that discards that branch still multiplies
# its derivative by 0, and 0 · inf = NaN).  Below SERIES_BELOW the functions
# take a power series in x = θ² = v·v instead, which is smooth at 0 and whose
# value and first derivative are both accurate to the dtype, and the regular
# branch is given a safe substitute input there (the "double where"), so that
# neither branch's backward pass produces NaN.
#
# θ₀ = 1/4: above it the regular formulas' derivatives are within about
# 4/θ₀ = 16 eps relative (eps/θ); below it each series is cut where the first
# omitted term at x₀ = θ₀² is below 2⁻⁶⁰ of the leading one (so value and
# derivative are within eps of the dtype's rounding for float64 and float32).
SERIES_BELOW = 0.25
_X0 = SERIES_BELOW * SERIES_BELOW


def _cut(coeffs):
    """The leading terms of ``coeffs`` (exact rationals, a generator), up to
    the first whose size at x₀ is below 2⁻⁶⁰ of the leading one, as floats."""
    out = []
    for c in coeffs:
        if out and abs(c) * _X0 ** len(out) < abs(out[0]) * 2.0**-60:
            break
        out.append(c)
    return tuple(float(c) for c in out)


def _terms(f):
    k = 0
    while True:
        yield f(k)
        k += 1


def _bernoulli_abs(n):
    """|B_n| (exact) for even n ≥ 2, by the recurrence Σ_{j<m} C(m+1, j) B_j = −(m+1) B_m."""
    B = [Fraction(1)]
    for m in range(1, n + 1):
        B.append(-sum(math.comb(m + 1, j) * B[j] for j in range(m)) / (m + 1))
    return abs(B[n])


_F = math.factorial
# sin θ/θ, (1 − cos θ)/θ², (θ − sin θ)/θ³ in x = θ².
SINC = _cut(_terms(lambda k: Fraction((-1) ** k, _F(2 * k + 1))))
COSC = _cut(_terms(lambda k: Fraction((-1) ** k, _F(2 * k + 2))))
SINC3 = _cut(_terms(lambda k: Fraction((-1) ** k, _F(2 * k + 3))))
# cos(θ/2) and sin(θ/2)/θ in x = θ².
HALF_COS = _cut(_terms(lambda k: Fraction((-1) ** k, _F(2 * k) * 4**k)))
HALF_SINC = _cut(_terms(lambda k: Fraction((-1) ** k, 2 * _F(2 * k + 1) * 4**k)))
# atan(t)/t in t² (t = tan(θ/2) ≤ tan(θ₀/2) < θ₀ for the rotation vector of a quaternion).
ATANC = _cut(_terms(lambda k: Fraction((-1) ** k, 2 * k + 1)))
# (1 − h cot h)/θ² with h = θ/2, in x = θ²: from 1 − h cot h = Σ_{k≥1} 2^{2k}
# |B_{2k}| h^{2k}/(2k)!, the coefficient of xᵏ is |B_{2k+2}|/(2k+2)!.
LOGC = _cut(_terms(lambda k: _bernoulli_abs(2 * k + 2) / _F(2 * k + 2)))


def horner(coeffs, x):
    """Σ coeffs[k] xᵏ (Horner), in x's dtype."""
    s = coeffs[-1] + 0.0 * x
    for c in reversed(coeffs[:-1]):
        s = s * x + c
    return s
