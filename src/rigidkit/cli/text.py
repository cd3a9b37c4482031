"""Numbers in and out: reading a number as a user writes it, and writing the
input's measures, which may be beyond float64's range, as true text."""

from __future__ import annotations

import math
import sys

import numpy as np

PROG = "rigidkit"


class CLIError(Exception):
    """Unusable input or options: reported as one line and exit status 2."""



# ---------------------------------------------------------------------------
# Reading numbers


# U+2212 MINUS SIGN, as word processors, PDFs and some locales write a minus: read as '-'.
_MINUS = "\u2212"
# Other dashes that look like a minus but are not one: refused with a hint.
_DASHES = "\u2010\u2011\u2012\u2013\u2014\u2015\ufe63\uff0d"


def _float(token):
    """float(token), with U+2212 read as '-' (ValueError as float's)."""
    try:
        return float(token)
    except ValueError:
        if _MINUS not in token:
            raise
        return float(token.replace(_MINUS, "-"))


def parse_number(token):
    """(float, None) for a finite number, else (None, the reason in words).
    ``token`` is one field: ASCII or typographic (U+2212) minus."""
    try:
        x = _float(token)
    except ValueError:
        if not token:
            return None, "an empty field"
        if any(c in _DASHES for c in token):
            return None, f"{token!r} is not a number (use an ASCII minus '-')"
        return None, f"{token!r} is not a number"
    if not math.isfinite(x):
        return None, f"{token} is not a finite number"
    return x, None


def looks_numeric(token):
    """Whether ``token`` is number text, finite or not (a header has none)."""
    try:
        _float(token)
    except ValueError:
        return False
    return True


def read_number(token, where):
    x, reason = parse_number(token)
    if reason:
        raise CLIError(f"{where}: {reason}")
    return x



# ---------------------------------------------------------------------------
# Numbers beyond float64's range, as a mantissa and a power of two


def pow2_split(a, axes):
    """``(m, e)`` with ``a = m · 2**e`` exactly, ``m`` of the largest magnitude
    over ``axes`` in [1/2, 1) (e = 0 for zeros).  The CLI needs the exponent
    itself: it reports measures of the input (|q|, det, distances) that
    float64 cannot hold for entries near 1e308 or 1e-308, and power-of-two
    scaling commutes with rounding, so the scaled numbers are the unscaled
    ones wherever those are representable."""
    _, e = np.frexp(np.abs(a).max(axis=axes, keepdims=True))
    return np.ldexp(a, -e), e.reshape(e.shape[: a.ndim - len(axes)])


def scaled_norm(a):
    """|a| along the last axis as ``(m, e)``, |a| = m · 2**e (see :func:`pow2_split`)."""
    s, e = pow2_split(a, (-1,))
    return np.sqrt(np.sum(s * s, axis=-1)), e


def pow2_value(m, e):
    """``m · 2**e`` as a float if float64 holds it to full precision (zero or
    a normal number), else None."""
    m = float(m)
    with np.errstate(over="ignore", under="ignore"):
        x = float(np.ldexp(m, int(e)))
    if (x == 0.0 and m == 0.0) or (math.isfinite(x) and abs(x) >= sys.float_info.min):
        return x
    return None


def fmt_pow2(m, e, fmt=repr, *, up=False):
    """``m · 2**e`` as text: ``fmt`` of the float where float64 holds it, else
    three significant digits in decimal ("4e+600", "8.56e-324"), rounded up
    (for a positive bound) with ``up``."""
    x = pow2_value(m, e)
    if x is not None:
        return fmt(x)
    m = float(m)
    exp10 = math.log10(abs(m)) + int(e) * math.log10(2.0)
    d = math.floor(exp10)
    mant = 10.0 ** (exp10 - d)
    # log10 carries a relative error near 1e-13 here: far below the 3 digits shown.
    mant = f"{math.ceil(mant * 100) / 100 if up else mant:.3g}"
    if mant == "10":
        mant, d = "1", d + 1
    return f"{'-' if m < 0 else ''}{mant}e{d:+d}"


def fmt_cmp(a, op, b):
    """``a op b`` (op ">" or "≤") as text, each number with the fewest
    significant digits (at least 3) at which the printed numbers themselves
    satisfy ``op``."""
    for digits in range(3, 18):
        ta, tb = f"{a:.{digits}g}", f"{b:.{digits}g}"
        if (float(ta) > float(tb)) if op == ">" else (float(ta) <= float(tb)):
            break
    return f"{ta} {op} {tb}"



# ---------------------------------------------------------------------------
# Number formatting


def fmt_number(x, digits):
    """Full precision (the shortest repr that reads back exactly) or ``digits`` significant digits."""
    x = float(x)
    return repr(x) if digits is None else f"{x:.{digits}g}"


def fmt_row(values, digits, sep=" "):
    return sep.join(fmt_number(v, digits) for v in np.ravel(values))


def fmt_aligned(rows, digits, indent):
    """Rows of numbers as text, columns aligned on the left edge of each number."""
    cells = [[fmt_number(v, digits) for v in r] for r in rows]
    widths = [max(len(c) + (not c.startswith("-")) for c in col) for col in zip(*cells)]
    lines = []
    for r in cells:
        parts = [(c if c.startswith("-") else " " + c).ljust(w) for c, w in zip(r, widths)]
        lines.append(indent + "  ".join(parts).rstrip())
    return lines



def fmt_up(x):
    """``x`` with the fewest significant digits (at least 3) that are not
    below it: the text of an "up to" bound."""
    for digits in range(3, 18):
        t = f"{x:.{digits}g}"
        if float(t) >= x:
            return t
    return repr(x)


def largest_pow2(m, e):
    """Index of the largest of the positive numbers m · 2**e."""
    return int(np.argmax(e + np.log2(m)))

