"""The ``rigidkit`` command line.

``rigidkit convert`` turns one rotation, given in any representation, into
every other one, with the whole solution set of each inverse problem and its
status; with ``--from``/``--to`` it converts a file (or stdin) of rotations,
one per line.  Run ``rigidkit convert --help`` for the options.

Every conversion and every check is a call to the functional API (or a
plain NumPy comparison to find which rows are bad).  What the CLI adds is
the report: each measure it prints about the input (|q|, max |RᵀR − I|,
det, the distance to the nearest rotation) is the input's own, computed
from the input scaled by a power of two, so that it is true for entries
near 1e308 and 1e-308 too (:func:`_pow2_split`).  Errors in the input are
one line on stderr, ``rigidkit: error: ...``, and exit status 2; a
traceback means a bug in rigidkit.
"""

from __future__ import annotations

import argparse
import io
import json
import math
import os
import re
import sys
import time

import numpy as np

from . import __version__
from ._status import Status
from ._kernels import _gufuncs as _gu
from .axis_angle import (
    axis_angle_from_matrix,
    axis_angle_from_quat,
    axis_angle_solutions,
    matrix_from_axis_angle,
    matrix_from_rotvec,
    rotvec_from_matrix,
    rotvec_from_quat,
)
from .euler import euler_from_matrix, euler_from_quat, euler_solutions, matrix_from_euler
from .matrices import project_to_rotation, rotation_tolerance
from .quaternions import matrix_from_quat, quat_canonical, quat_from_matrix, quat_normalize

__all__ = ["main", "CLIError"]

PROG = "rigidkit"

#: The representations, with the numbers each takes (``euler:SEQ`` for any sequence).
FORMS = {
    "matrix": (9, "r11 r12 r13 r21 r22 r23 r31 r32 r33, row-major"),
    "quat-wxyz": (4, "w x y z, scalar first"),
    "quat-xyzw": (4, "x y z w, scalar last as in scipy"),
    "axis-angle": (4, "angle rx ry rz"),
    "rotvec": (3, "x y z, the angle times the unit axis"),
    "euler": (3, "a b c, the angles in the order of SEQ"),
}

_TAIT_BRYAN_CYCLIC = ("xyz", "yzx", "zxy")
# Names of the angles of the two roll-pitch-yaw conventions (docs/conventions.md).
_RPY_NAMES = {"ZYX": ("yaw", "pitch", "roll"), "xyz": ("roll", "pitch", "yaw")}
_SPLIT = re.compile(r"[,;\s]+")


class CLIError(Exception):
    """Unusable input or options: reported as one line and exit status 2."""


class _Parser(argparse.ArgumentParser):
    """argparse with one-line errors (``rigidkit: error: ...``, status 2) and
    negative numbers in any notation read as values, not options."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        # argparse (before 3.13) reads "-1e-3" and "-inf" as unknown options.
        self._negative_number_matcher = re.compile(r"^-(\d|\.\d|inf|nan)", re.IGNORECASE)

    def error(self, message):
        sys.stderr.write(f"{PROG}: error: {message} (see '{self.prog} --help')\n")
        raise SystemExit(2)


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


def _parse_number(token):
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


def _looks_numeric(token):
    """Whether ``token`` is number text, finite or not (a header has none)."""
    try:
        _float(token)
    except ValueError:
        return False
    return True


def _number(token, where):
    x, reason = _parse_number(token)
    if reason:
        raise CLIError(f"{where}: {reason}")
    return x


def _check_seq(seq, where):
    """``seq`` if it is one of the 24 Euler sequences, else a CLIError."""
    try:
        matrix_from_euler([0.0, 0.0, 0.0], seq)
    except ValueError:
        raise CLIError(
            f"{where}: unknown Euler sequence {seq!r}: use three letters from x, y, z with no axis repeated "
            "consecutively, uppercase for intrinsic (rotating axes, e.g. ZYX) or lowercase for extrinsic "
            "(fixed axes, e.g. xyz)"
        ) from None
    return seq


def _parse_form(text, where):
    """(form, seq) from ``matrix``, ``quat-wxyz``, ..., ``euler:SEQ``."""
    name, _, seq = text.partition(":")
    if name not in FORMS:
        raise CLIError(f"{where}: unknown representation {text!r}: use one of {', '.join(_form_names())}")
    if name == "euler":
        if not seq:
            raise CLIError(f"{where}: give the Euler sequence as euler:SEQ, e.g. euler:ZYX")
        return name, _check_seq(seq, where)
    if seq:
        raise CLIError(f"{where}: {name} takes no ':' suffix")
    return name, None


def _form_names():
    return [n if n != "euler" else "euler:SEQ" for n in FORMS]


# ---------------------------------------------------------------------------
# From input numbers to rotations, with per-row validation


class _Rotations:
    """Rows of input turned into rotations, each row checked on its own.

    ``kind`` is ``"matrix"`` (``value`` of shape (n, 3, 3)) or ``"quat"``
    ((n, 4), w x y z); ``bad`` maps a row index to the reason it is unusable
    (its ``value`` row is then a placeholder, the identity); ``fixed`` marks
    rows that were not exact rotations and were replaced by their nearest
    rotation (matrices) or normalised (quaternions), with the measures of
    how far they were in ``info`` (``tol``; ``valid``, the rows within it;
    and per form the measures, as ``(m, e)`` pairs where float64 may not
    hold them, see :func:`_pow2_split`).
    """

    def __init__(self, kind, value, bad, fixed, info):
        self.kind, self.value, self.bad, self.fixed, self.info = kind, value, bad, fixed, info

    def matrix(self):
        return self.value if self.kind == "matrix" else matrix_from_quat(self.value)


def _pow2_split(a, axes):
    """``(m, e)`` with ``a = m · 2**e`` exactly, ``m`` of the largest magnitude
    over ``axes`` in [1/2, 1) (e = 0 for zeros).  The CLI needs the exponent
    itself: it reports measures of the input (|q|, det, distances) that
    float64 cannot hold for entries near 1e308 or 1e-308, and power-of-two
    scaling commutes with rounding, so the scaled numbers are the unscaled
    ones wherever those are representable."""
    _, e = np.frexp(np.abs(a).max(axis=axes, keepdims=True))
    return np.ldexp(a, -e), e.reshape(e.shape[: a.ndim - len(axes)])


def _scaled_norm(a):
    """|a| along the last axis as ``(m, e)``, |a| = m · 2**e (see :func:`_pow2_split`)."""
    s, e = _pow2_split(a, (-1,))
    return np.sqrt(np.sum(s * s, axis=-1)), e


def _pow2_value(m, e):
    """``m · 2**e`` as a float if float64 holds it to full precision (zero or
    a normal number), else None."""
    m = float(m)
    with np.errstate(over="ignore", under="ignore"):
        x = float(np.ldexp(m, int(e)))
    if (x == 0.0 and m == 0.0) or (math.isfinite(x) and abs(x) >= sys.float_info.min):
        return x
    return None


def _fmt_pow2(m, e, fmt=repr, *, up=False):
    """``m · 2**e`` as text: ``fmt`` of the float where float64 holds it, else
    three significant digits in decimal ("4e+600", "8.56e-324"), rounded up
    (for a positive bound) with ``up``."""
    x = _pow2_value(m, e)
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


def _fmt_cmp(a, op, b):
    """``a op b`` (op ">" or "≤") as text, each number with the fewest
    significant digits (at least 3) at which the printed numbers themselves
    satisfy ``op``."""
    for digits in range(3, 18):
        ta, tb = f"{a:.{digits}g}", f"{b:.{digits}g}"
        if (float(ta) > float(tb)) if op == ">" else (float(ta) <= float(tb)):
            break
    return f"{ta} {op} {tb}"


def _interpret(form, seq, data, *, degrees, strict, tol):
    """Rotations from the rows of ``data`` (n, k) in ``form``; see :class:`_Rotations`.

    ``tol`` is the validity tolerance: rows within it are valid rotations,
    rows beyond it are refused under ``strict``.  Rows that are not exact
    rotations at the library's default tolerance (or at ``tol``, if smaller)
    are replaced by their nearest rotation (matrices) or normalised
    (quaternions) and marked ``fixed``; ``info["valid"]`` says which rows
    were within ``tol``.
    """
    n = data.shape[0]
    bad = {}
    fixed = np.zeros(n, dtype=bool)
    info = {"tol": tol}
    exact_tol = min(tol, rotation_tolerance(np.float64))
    if form == "matrix":
        return _interpret_matrices(data.reshape(n, 3, 3), bad, fixed, info, strict=strict, exact_tol=exact_tol)

    if form in ("quat-wxyz", "quat-xyzw"):
        q = np.array(data if form == "quat-wxyz" else data[:, [3, 0, 1, 2]])  # a copy: rows are replaced below
        m, e = _scaled_norm(q)
        info["norm_m"], info["norm_e"] = m, e
        # | |q| − 1 |: exact to rounding wherever |q| is a normal float64; inf
        # where |q| is beyond float64's range (it is then > 1.79e308), and 1 where
        # |q| underflows (it is then < 2.3e-308).
        with np.errstate(over="ignore", under="ignore"):
            dev = np.abs(np.ldexp(m, e) - 1.0)
        info["norm_dev"] = dev
        for i in np.flatnonzero(m == 0):
            bad[int(i)] = "the zero quaternion is not a rotation"
        valid = (m != 0) & (dev <= tol)
        info["valid"] = valid
        if strict:
            for i in np.flatnonzero((m != 0) & ~valid):
                bad[int(i)] = (
                    f"not a unit quaternion: |q| = {_fmt_pow2(m[i], e[i])}, "
                    f"| |q| − 1 | = {_fmt_cmp(float(dev[i]), '>', tol)} (the tolerance, --tol)"
                    if math.isfinite(dev[i])
                    else f"not a unit quaternion: |q| = {_fmt_pow2(m[i], e[i])}"
                )
        fixed[(m != 0) & ~(dev <= exact_tol)] = True
        fixed[list(bad)] = False
        for i in bad:
            q[i] = (1.0, 0.0, 0.0, 0.0)
        # Normalised here, from the scaled quaternion: |q| can be beyond float64's range.
        idx = np.flatnonzero(fixed)
        q[idx] = quat_normalize(np.ldexp(q[idx], -e[idx, None]))
        return _Rotations("quat", q, bad, fixed, info)

    if form == "axis-angle":
        angle, axis = data[:, 0], np.ascontiguousarray(data[:, 1:4])
        info["axis_norm_m"], info["axis_norm_e"] = _scaled_norm(axis)
        for i in np.flatnonzero((info["axis_norm_m"] == 0) & (angle != 0)):
            bad[int(i)] = "the axis is the zero vector but the angle is not zero"
        return _convert_rows(lambda a, r: matrix_from_axis_angle(a, r, degrees=degrees), (angle, axis), bad, fixed, info)

    if form == "rotvec":
        return _convert_rows(lambda v: matrix_from_rotvec(v, degrees=degrees), (data,), bad, fixed, info)

    if form == "euler":
        return _convert_rows(lambda a: matrix_from_euler(a, seq, degrees=degrees), (data,), bad, fixed, info)

    raise AssertionError(form)  # pragma: no cover - _parse_form admits only FORMS


def _orthonormality(M):
    """(max |MᵀM − I|, det M) of each matrix, by the library's own check (the
    gufunc behind is_rotation).  Under errstate: for entries beyond about
    1e154 the error overflows to inf (it is then > 1.79e308: a diagonal entry
    of MᵀM is a sum of squares, and an off-diagonal product can overflow only
    where a square does) and det may be NaN."""
    with np.errstate(all="ignore"):
        dev = _gu.orthonormality(np.ascontiguousarray(M, dtype=np.float64))
    return dev[..., 0], dev[..., 1]


def _interpret_matrices(M, bad, fixed, info, *, strict, exact_tol):
    """The matrix case of :func:`_interpret`.

    The measures reported are those of the input itself: max |RᵀR − I| from
    the library's check, det and the distance to the nearest rotation from
    the matrix scaled by a power of two (exactly), so that they are true for
    entries near 1e308 and 1e-308 as well (``det_m · 2**det_e``).
    """
    n = M.shape[0]
    tol = info["tol"]
    R = M.copy()
    orth, _ = _orthonormality(M)
    Ms, e = _pow2_split(M, (-2, -1))  # M = Ms · 2**e, max |Ms_ij| in [1/2, 1)
    _, det_m = _orthonormality(Ms)
    info["orthonormality_error"] = orth
    info["det_m"], info["det_e"] = det_m, 3 * e
    info["distance_m"], info["distance_e"] = np.zeros(n), np.zeros(n, dtype=e.dtype)
    # The library's test of a rotation (is_rotation), on the numbers reported.
    valid = (orth <= tol) & (det_m > 0)
    info["valid"] = valid
    idx = np.flatnonzero(~((orth <= exact_tol) & (det_m > 0)))
    if idx.size:
        # From the SVD of the scaled matrix (the same rank, the same nearest
        # rotation): rank 0 or 1 leaves a whole family of nearest rotations;
        # at rank 2, or where the sign of det from the SVD and from the entries
        # disagree, the matrix is as near a reflection as a rotation to within
        # rounding; det < 0 is a reflection, refused as the library refuses it
        # (its nearest rotation need not be unique: I, Rx(π) and Ry(π) are all
        # at distance 2 from diag(1, 1, −1)).
        U, S, Vt = np.linalg.svd(Ms[idx])
        rank = np.sum(S > S[:, :1] * 3 * np.finfo(np.float64).eps, axis=-1)
        svd_sign = np.sign(np.linalg.det(U) * np.linalg.det(Vt))
        det_i = det_m[idx]
        few = rank < 2
        singular = ~few & ((rank < 3) | (svd_sign != np.sign(det_i)))
        reflection = ~few & ~singular & (det_i < 0)
        refused = few | singular | reflection | (strict & ~valid[idx])
        for k in np.flatnonzero(refused):  # only the rows refused: a loop in Python, with a message each
            i = int(idx[k])
            if few[k]:
                bad[i] = f"a matrix of rank {rank[k]} is not a rotation and has no unique nearest rotation"
            elif singular[k]:
                bad[i] = (
                    "a singular matrix (rank 2 to within rounding) is not a rotation: it is as near a reflection "
                    "as a rotation"
                )
            elif reflection[k]:
                bad[i] = (
                    f"not a rotation matrix: det = {_fmt_pow2(det_m[i], 3 * e[i], lambda x: f'{x:.6g}')} "
                    "(a reflection: rotations have det = +1)"
                )
            else:
                bad[i] = (
                    f"not a rotation matrix: max |RᵀR − I| = {_fmt_cmp(float(orth[i]), '>', tol)} "
                    "(the tolerance, --tol)"
                    if math.isfinite(orth[i])
                    else "not a rotation matrix: max |RᵀR − I| > 1.79e+308 (beyond float64's range)"
                )
        proj = idx[~refused]
        if proj.size:
            P = project_to_rotation(Ms[proj])
            # ‖M − R‖_F: M − R does not overflow (|R_ij| ≤ 1); its norm may be beyond float64's range.
            info["distance_m"][proj], info["distance_e"][proj] = _scaled_norm((M[proj] - P).reshape(-1, 9))
            R[proj] = P
            fixed[proj] = True
    for i in bad:
        R[i] = np.eye(3)
    return _Rotations("matrix", R, bad, fixed, info)


def _convert_rows(func, args, bad, fixed, info):
    """The matrices ``func(*args)`` of all rows at once; if rigidkit rejects
    the batch, row by row, so that each rejected row is reported with its
    reason.  Matrices, not quaternions: in degrees, multiples of 90 give exact
    matrices, so that a lock or a half turn given exactly is found exactly."""
    n = args[0].shape[0]
    args = [a.copy() for a in args]
    for i in bad:  # placeholders that convert: the identity
        for a in args:
            a[i] = 0.0
    try:
        R = func(*args)
    except ValueError:
        R = np.empty((n, 3, 3))
        for i in range(n):
            try:
                R[i] = func(*(a[i] for a in args))
            except ValueError as err:
                bad[i] = str(err).partition(": ")[2] or str(err)
                R[i] = np.eye(3)
    return _Rotations("matrix", R, bad, fixed, info)


# ---------------------------------------------------------------------------
# Number formatting


def _fmt(x, digits):
    """Full precision (the shortest repr that reads back exactly) or ``digits`` significant digits."""
    x = float(x)
    return repr(x) if digits is None else f"{x:.{digits}g}"


def _row(values, digits, sep=" "):
    return sep.join(_fmt(v, digits) for v in np.ravel(values))


def _aligned(rows, digits, indent):
    """Rows of numbers as text, columns aligned on the left edge of each number."""
    cells = [[_fmt(v, digits) for v in r] for r in rows]
    widths = [max(len(c) + (not c.startswith("-")) for c in col) for col in zip(*cells)]
    lines = []
    for r in cells:
        parts = [(c if c.startswith("-") else " " + c).ljust(w) for c, w in zip(r, widths)]
        lines.append(indent + "  ".join(parts).rstrip())
    return lines


# ---------------------------------------------------------------------------
# Singular cases, in words


def _gimbal_lock_combination(seq, beta):
    """The sign σ of the combination u1 + σ u3 of the first and third angles
    that is determined at gimbal lock, for sequence ``seq`` locked at middle
    angle ``beta`` (radians), as stated in docs/conventions.md."""
    letters = seq.lower()
    if letters[0] == letters[2]:  # proper Euler: locked at β = 0 (sum) or β = π (difference)
        return 1 if abs(beta) < math.pi / 2 else -1
    p = 1 if letters in _TAIT_BRYAN_CYCLIC else -1
    s = p if beta > 0 else -p
    return s if seq.isupper() else -s


def _angle_names(seq):
    """Names of the three angles of ``seq``: roll/pitch/yaw for the two
    roll-pitch-yaw conventions, α, β, γ otherwise."""
    return _RPY_NAMES.get(seq, ("α", "β", "γ"))


def _seq_words(seq):
    return f"{seq}, {'intrinsic' if seq.isupper() else 'extrinsic'}"


def _gimbal_note(seq, row0, degrees, digits):
    """The plain-words note of an Euler pair at gimbal lock; ``row0`` is the
    member with u3 = 0 (in degrees if ``degrees``), so its first angle is the
    determined combination."""
    first, middle, third = _angle_names(seq)
    beta, value = row0[1], row0[0]
    sigma = _gimbal_lock_combination(seq, math.radians(beta) if degrees else beta)
    combo = f"{first} {'+' if sigma > 0 else '−'} {third}"
    unit = "°" if degrees else " rad"
    return (
        f"gimbal lock in {seq} ({middle} = {_fmt(beta, digits)}{unit}): only {combo} is determined "
        f"(= {_fmt(value, digits)}{unit}); every {first} and {third} with that "
        f"{'sum' if sigma > 0 else 'difference'} is the same rotation; shown: {third} = 0, and {first} = 0"
    )


def _axis_angle_note(status):
    if status == Status.HALF_TURN:
        # What is printed follows the library's one half-turn rule
        # (docs/conventions.md): the first solution and the rotation vector
        # have the axis with its first non-zero component positive.
        return (
            "half turn (θ = π): (π, r) and (π, −r) are the same rotation; "
            "the first solution and the rotation vector shown use the axis whose first non-zero component is positive"
        )
    if status == Status.AXIS_UNDEFINED:
        return "the identity (θ = 0): the axis is undefined (given as the zero vector)"
    return None


# ---------------------------------------------------------------------------
# Single conversion


_SINGLE_OPTS = {
    "matrix": "--matrix",
    "quat-wxyz": "--quat-wxyz",
    "quat-xyzw": "--quat-xyzw",
    "axis-angle": "--axis-angle",
    "rotvec": "--rotvec",
    "euler": "--euler",
}


def _single_input(args):
    given = [(form, getattr(args, form.replace("-", "_"))) for form in _SINGLE_OPTS]
    given = [(f, v) for f, v in given if v is not None]
    if len(given) > 1:
        raise CLIError("give exactly one input rotation; got " + " and ".join(_SINGLE_OPTS[f] for f, _ in given))
    form, tokens = given[0]
    opt = _SINGLE_OPTS[form]
    seq = None
    if form == "euler":
        if not tokens:
            raise CLIError(f"{opt} needs SEQ A B C, e.g. {opt} ZYX 30 20 10 --degrees")
        seq = _check_seq(tokens[0], opt)
        tokens = tokens[1:]
    pieces = [p for t in tokens for p in _SPLIT.split(t.strip()) if p]
    need, what = FORMS[form]
    if len(pieces) != need:
        raise CLIError(f"{opt} needs {need} numbers ({what}); got {len(pieces)}")
    values = np.array([_number(p, opt) for p in pieces])
    return form, seq, values


def _describe_input(form, seq, degrees):
    words = {
        "matrix": "rotation matrix (row-major)",
        "quat-wxyz": "quaternion (w, x, y, z)",
        "quat-xyzw": "quaternion (x, y, z, w)",
        "axis-angle": "axis-angle (angle, axis)",
        "rotvec": "rotation vector",
        "euler": f"Euler angles {_seq_words(seq) if seq else ''}",
    }[form]
    if degrees and form in ("axis-angle", "rotvec", "euler"):
        words += ", degrees"
    return words


def _validity(form, rot):
    """(valid, note, measures) for the single input row.  Each number in the
    note is the input's own (see :func:`_pow2_split`); a measure that float64
    cannot hold is null in ``measures`` and written in decimal in the note."""
    info = {k: (v[0] if isinstance(v, np.ndarray) else v) for k, v in rot.info.items()}
    tol, valid, fixed = info["tol"], bool(info.get("valid", True)), bool(rot.fixed[0])
    if form == "matrix":
        orth = float(info["orthonormality_error"])
        det_m, det_e = info["det_m"], info["det_e"]
        dist_m, dist_e = info["distance_m"], info["distance_e"]
        measures = {
            "max_abs_RtR_minus_I": orth if math.isfinite(orth) else None,
            "det": _pow2_value(det_m, det_e),
            "frobenius_distance": _pow2_value(dist_m, dist_e),
        }
        if not fixed:
            return True, f"max |RᵀR − I| = {orth:.3g}, det = {_fmt_pow2(det_m, det_e, lambda x: f'{x:.17g}')}", measures
        if not math.isfinite(orth):
            orth_text = "max |RᵀR − I| > 1.79e+308 (beyond float64's range)"
        else:
            orth_text = f"max |RᵀR − I| = {_fmt_cmp(orth, '≤' if valid else '>', tol)}" + (" (--tol)" if valid else "")
        note = (
            f"{orth_text}, det = {_fmt_pow2(det_m, det_e, lambda x: f'{x:.6g}')}: "
            f"using the nearest rotation, at Frobenius distance {_fmt_pow2(dist_m, dist_e)}"
        )
        return valid, note, measures
    if form.startswith("quat"):
        norm = _fmt_pow2(info["norm_m"], info["norm_e"])
        measures = {"norm": _pow2_value(info["norm_m"], info["norm_e"])}
        if not fixed:
            return True, f"a unit quaternion, |q| = {norm}", measures
        if valid:
            note = f"a unit quaternion to within the tolerance {tol:.3g} (--tol), |q| = {norm}: normalised"
            return True, note, measures
        return False, f"not a unit quaternion, |q| = {norm}: normalised", measures
    if form == "axis-angle" and _pow2_value(info["axis_norm_m"], info["axis_norm_e"]) not in (0.0, 1.0):
        length = _fmt_pow2(info["axis_norm_m"], info["axis_norm_e"])
        note = f"all angles with a non-zero axis are; the axis was normalised, its length was {length}"
        return True, note, {"axis_norm": _pow2_value(info["axis_norm_m"], info["axis_norm_e"])}
    what = {"axis-angle": "angles with a non-zero axis", "rotvec": "rotation vectors", "euler": "Euler angles"}
    return True, f"all finite {what[form]} are", {}


def _convert_one(args):
    form, seq, values = _single_input(args)
    to_seq = _check_seq(args.to_euler, "--to-euler")
    degrees, digits = args.degrees, args.digits
    rot = _interpret(form, seq, values[None, :], degrees=degrees, strict=args.strict, tol=args.tol)
    if rot.bad:
        raise CLIError(f"{_SINGLE_OPTS[form]}: {rot.bad[0]}")
    valid, validity_note, measures = _validity(form, rot)
    R = rot.matrix()[0]
    q = quat_from_matrix(R) if rot.kind == "matrix" else quat_canonical(rot.value[0])
    aa = axis_angle_solutions(R, degrees=degrees)
    rotvec = rotvec_from_matrix(R, degrees=degrees) if rot.kind == "matrix" else rotvec_from_quat(rot.value[0], degrees=degrees)
    eu = euler_solutions(R, to_seq, degrees=degrees)
    aa_status, eu_status = Status(int(aa.status)), Status(int(eu.status))

    note_digits = None if args.json else digits  # JSON carries every digit, in its notes too
    eu_note = _gimbal_note(to_seq, eu.angles[0], degrees, note_digits) if eu_status == Status.GIMBAL_LOCK else None
    result = {
        "input": {"form": form, **({"seq": seq} if seq else {}), "values": values.tolist(), "degrees": degrees},
        "valid_rotation": bool(valid),
        "input_check": {"note": validity_note, **measures},
        "matrix": R.tolist(),
        "quat_wxyz": q.tolist(),
        "quat_xyzw": q[[1, 2, 3, 0]].tolist(),
        "axis_angle": {
            "status": aa_status.name,
            "solutions": [
                {"angle": float(aa.angle[k]), "axis": aa.axis[k].tolist()} for k in range(2)
            ],
            "note": _axis_angle_note(aa_status),
        },
        "rotvec": rotvec.tolist(),
        "euler": {
            "seq": to_seq,
            "status": eu_status.name,
            "solutions": eu.angles.tolist(),
            "note": eu_note,
        },
        "degrees": degrees,
    }
    if args.plot:
        _save_plot(args.plot, R, degrees=degrees)
        result["plot"] = args.plot
    if args.json:
        sys.stdout.write(json.dumps(result, ensure_ascii=False, allow_nan=False) + "\n")
    else:
        sys.stdout.write(_text(result, digits) + "\n")


def _text(r, digits):
    """The human-readable report of one conversion."""
    unit = "degrees" if r["degrees"] else "radians"
    inp = r["input"]
    lines = [f"input: {_describe_input(inp['form'], inp.get('seq'), r['degrees'])}: "
             f"{_row(inp['values'], None)}"]
    lines.append(f"valid rotation: {'yes' if r['valid_rotation'] else 'no'} ({r['input_check']['note']})")
    lines.append("matrix R (rows; its columns are the frame's axes in the reference frame):")
    lines += _aligned(r["matrix"], digits, "  ")
    lines.append(f"quaternion (w, x, y, z): {_row(r['quat_wxyz'], digits)}")
    lines.append(f"quaternion (x, y, z, w): {_row(r['quat_xyzw'], digits)}")
    aa = r["axis_angle"]
    lines.append(f"axis-angle (angle, {unit} | axis), both solutions [{aa['status']}]:")
    lines += _aligned([[s["angle"], *s["axis"]] for s in aa["solutions"]], digits, "  ")
    if aa["note"]:
        lines += _wrapped("note: " + aa["note"])
    lines.append(f"rotation vector ({unit}): {_row(r['rotvec'], digits)}")
    eu = r["euler"]
    names = " | ".join(_angle_names(eu["seq"]))
    lines.append(f"Euler {_seq_words(eu['seq'])} ({names}, {unit}), both branches [{eu['status']}]:")
    lines += _aligned(eu["solutions"], digits, "  ")
    if eu["note"]:
        lines += _wrapped("note: " + eu["note"])
    if "plot" in r:
        lines.append(f"plot: {r['plot']}")
    return "\n".join(lines)


def _wrapped(text):
    """A note as lines: one clause (up to "; ") per line."""
    parts = text.split("; ")
    return ["  " + p + ";" if i == 0 else "    " + p + ";" for i, p in enumerate(parts[:-1])] + [
        ("  " if len(parts) == 1 else "    ") + parts[-1]
    ]


def _save_plot(path, R, *, degrees):
    try:
        from . import plot
    except ImportError as err:  # pragma: no cover - plot itself imports nothing optional
        raise CLIError(str(err)) from None
    sol = axis_angle_from_matrix(R, degrees=degrees)
    try:
        angle = float(sol.angle)
        ax = plot.plot_axis_angle(angle, sol.axis, degrees=degrees, labels=("reference", "input"))
        plot.save(ax, path)
    except ImportError as err:
        raise CLIError(f"--plot: {err}") from None
    except OSError as err:
        raise CLIError(f"--plot: cannot write {path}: {err.strerror or err}") from None


# ---------------------------------------------------------------------------
# Batch conversion


class _Progress:
    """A one-line progress indicator on stderr, drawn only when stderr is a
    terminal and the work has taken more than half a second."""

    def __init__(self, stream=None):
        self.stream = stream if stream is not None else sys.stderr
        self.enabled = bool(getattr(self.stream, "isatty", lambda: False)())
        self.start = self.last = time.monotonic()
        self.drawn = False

    def update(self, what, done=None, total=None):
        if not self.enabled:
            return
        now = time.monotonic()
        if now - self.start < 0.5 or now - self.last < 0.1:
            return
        self.last = now
        if total:
            frac = min(done / total, 1.0)
            bar = "#" * int(30 * frac)
            text = f"{PROG}: {what} [{bar:<30}] {100 * frac:5.1f}%"
        elif done is not None:
            text = f"{PROG}: {what} {done}"
        else:
            text = f"{PROG}: {what} ..."
        self.stream.write("\r" + text + "\033[K")
        self.stream.flush()
        self.drawn = True

    def done(self):
        if self.drawn:
            self.stream.write("\r\033[K")
            self.stream.flush()
            self.drawn = False


#: The most characters a line of batch input may have (a row of 9 numbers at
#: full precision is under 250): longer lines are bad rows, read and dropped
#: in pieces, so that memory stays bounded whatever the input.
MAX_LINE = 4096


def _lines(stream):
    """(line number, text) for each line of ``stream``; text is None for a
    line longer than :data:`MAX_LINE` (then the second item is its start)."""
    lineno = 0
    while True:
        line = stream.readline(MAX_LINE + 1)
        if not line:
            return
        lineno += 1
        if len(line) > MAX_LINE and not line.endswith("\n"):
            rest = line
            while rest and not rest.endswith("\n"):
                rest = stream.readline(1 << 16)
            yield lineno, None, line
        else:
            yield lineno, line, line


def _read_rows(stream, need, progress, total_bytes, *, header, source):
    """Parse one rotation per line: numbers separated by commas or whitespace;
    blank lines and lines starting with '#' are skipped, and with ``header``
    the first other line.  Returns the line numbers, the data (n, need), a
    dict of row index -> reason for rows that cannot be read, and whether the
    input was comma-separated."""
    lines, rows, bad = [], [], {}
    csv = None
    nbytes = 0
    for lineno, line, start in _lines(stream):
        nbytes += len(start)
        if lineno % 8192 == 0:
            progress.update("reading", nbytes if total_bytes else lineno, total_bytes)
        if lineno == 1:
            start = start.removeprefix("\ufeff")  # a byte-order mark (stdin replaced by a text stream)
            line = line and line.removeprefix("\ufeff")
        if start.lstrip().startswith("#"):
            continue
        if line is not None and not line.strip():
            continue
        if header:
            header = False
            continue
        row = len(rows)
        lines.append(lineno)
        values = [0.0] * need
        rows.append(values)
        if line is None:
            bad[row] = f"the line is longer than {MAX_LINE} characters (the most a line may have)"
            continue
        text = line.strip()
        if csv is None:
            csv = "," in text
        fields = [f.strip() for f in text.split(",")] if "," in text else text.split()
        if row == 0 and all(f and not _looks_numeric(f) for f in fields):
            raise CLIError(f"{source}:{lineno}: {text[:60]!r} is not numbers: a header line? use --header to skip it")
        if len(fields) != need:
            bad[row] = f"expected {need} numbers, got {len(fields)}"
            continue
        try:  # the common case first: plain finite numbers
            xs = [float(f) for f in fields]
            if all(map(math.isfinite, xs)):
                values[:] = xs
                continue
        except ValueError:
            pass
        for k, f in enumerate(fields):
            x, reason = _parse_number(f)
            if reason:
                bad[row] = reason
                break
            values[k] = x
    data = np.array(rows, dtype=np.float64).reshape(len(rows), need)
    return np.array(lines, dtype=np.int64), data, bad, bool(csv)


def _targets(rot, form, seq, degrees):
    """The converted rows (n, k) in ``form`` and the status of each row
    (or None where the target has no singular case)."""
    R = rot.value if rot.kind == "matrix" else None
    q = rot.value if rot.kind == "quat" else None
    if form == "matrix":
        return (R if R is not None else matrix_from_quat(q)).reshape(-1, 9), None
    if form in ("quat-wxyz", "quat-xyzw"):
        out = quat_from_matrix(R) if R is not None else quat_canonical(q)
        return (out if form == "quat-wxyz" else out[:, [1, 2, 3, 0]]), None
    if form in ("axis-angle", "rotvec"):
        status = axis_angle_solutions(R if R is not None else matrix_from_quat(q)).status
        if form == "rotvec":
            return (rotvec_from_matrix(R, degrees=degrees) if R is not None else rotvec_from_quat(q, degrees=degrees)), status
        angle, axis = axis_angle_from_matrix(R, degrees=degrees) if R is not None else axis_angle_from_quat(q, degrees=degrees)
        return np.concatenate([angle[:, None], axis], axis=1), status
    if form == "euler":
        status = euler_solutions(R if R is not None else matrix_from_quat(q), seq).status
        out = euler_from_matrix(R, seq, degrees=degrees) if R is not None else euler_from_quat(q, seq, degrees=degrees)
        return out, status
    raise AssertionError(form)  # pragma: no cover


_MAX_REPORTED = 20
# A row of each form that is the identity rotation.
_IDENTITY = {
    "matrix": (1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0),
    "quat-wxyz": (1.0, 0.0, 0.0, 0.0),
    "quat-xyzw": (0.0, 0.0, 0.0, 1.0),
    "axis-angle": (0.0, 0.0, 0.0, 0.0),
    "rotvec": (0.0, 0.0, 0.0),
    "euler": (0.0, 0.0, 0.0),
}


# What happens to a bad row under each --on-error mode, as said on stderr.
_ON_ERROR_WORDS = {"fail": "", "skip": " (skipped)", "nan": " (written as a row of nan)"}


def _report_bad(bad, lines, source, on_error):
    level = "error" if on_error == "fail" else "warning"
    for k, i in enumerate(sorted(bad)):
        if k == _MAX_REPORTED:
            sys.stderr.write(f"{PROG}: {level}: ... and {len(bad) - _MAX_REPORTED} more bad rows\n")
            break
        sys.stderr.write(f"{PROG}: {level}: {source}:{lines[i]}: {bad[i]}{_ON_ERROR_WORDS[on_error]}\n")


def _first_line(mask, lines):
    return int(lines[np.flatnonzero(mask)[0]])


def _fmt_up(x):
    """``x`` with the fewest significant digits (at least 3) that are not
    below it: the text of an "up to" bound."""
    for digits in range(3, 18):
        t = f"{x:.{digits}g}"
        if float(t) >= x:
            return t
    return repr(x)


def _largest_pow2(m, e):
    """Index of the largest of the positive numbers m · 2**e."""
    return int(np.argmax(e + np.log2(m)))


def _batch_notes(rot, good, lines, form_from, to_form, to_seq, status, source, strict):
    """Summary lines (stderr) for rows that were not exact rotations and for
    singular cases of the target: reported, not hidden, but one line each."""
    notes = []
    info = rot.info
    tol = info["tol"]
    exact_tol = min(tol, rotation_tolerance(np.float64))
    fixed = rot.fixed & good
    if fixed.any():
        first, count = _first_line(fixed, lines), int(fixed.sum())
        rows = f"{count} row{'s' if count > 1 else ''}"
        strict_words = (
            f"all within the tolerance {tol:.3g} (--tol), which --strict accepts"
            if strict
            else f"--strict rejects those beyond the tolerance {tol:.3g} (--tol)"
        )
        if form_from == "matrix":
            orth = info["orthonormality_error"][fixed]
            worst_orth = (
                f"up to {_fmt_up(float(orth.max()))}"
                if np.isfinite(orth).all()
                else "some > 1.79e+308 (beyond float64's range)"
            )
            k = _largest_pow2(info["distance_m"][fixed], info["distance_e"][fixed])
            worst = _fmt_pow2(info["distance_m"][fixed][k], info["distance_e"][fixed][k], _fmt_up, up=True)
            notes.append(
                f"{rows} not a rotation matrix (max |RᵀR − I| > {exact_tol:.3g}, {worst_orth}) "
                f"(first at {source}:{first}): replaced by the nearest rotation, at Frobenius distance up to "
                f"{worst}; {strict_words}"
            )
        else:
            dev = info["norm_dev"][fixed]
            if np.isfinite(dev).all():
                worst = _fmt_up(float(dev.max()))
            else:  # | |q| − 1 | = |q| to 3 digits where |q| is beyond float64's range
                k = _largest_pow2(info["norm_m"][fixed], info["norm_e"][fixed])
                worst = _fmt_pow2(info["norm_m"][fixed][k], info["norm_e"][fixed][k], _fmt_up, up=True)
            notes.append(
                f"{rows} not a unit quaternion (| |q| − 1 | > {exact_tol:.3g}) (first at {source}:{first}): "
                f"normalised, | |q| − 1 | up to {worst}; {strict_words}"
            )
    if status is not None:
        for code, (subject, why) in _STATUS_WORDS.get(to_form, {}).items():
            hit = (status == code) & good
            if hit.any():
                count = int(hit.sum())
                notes.append(
                    f"{count} row{'s' if count > 1 else ''} at {subject.format(seq=to_seq)} "
                    f"(first at {source}:{_first_line(hit, lines)}): {why}"
                )
    for n in notes:
        sys.stderr.write(f"{PROG}: note: {n}\n")


# The singular cases of each target: (what the rows are at, what that means for the row written).
_STATUS_WORDS = {
    "axis-angle": {
        Status.HALF_TURN: (
            "a half turn (θ = π)",
            "(π, r) and (π, −r) are the same rotation; the axis written has its first non-zero component positive",
        ),
        Status.AXIS_UNDEFINED: ("the identity (θ = 0)", "the axis is undefined and written as 0 0 0"),
    },
    "rotvec": {
        Status.HALF_TURN: (
            "a half turn (θ = π)",
            "v and −v are the same rotation; the vector written has its first non-zero component positive",
        ),
    },
    "euler": {
        Status.GIMBAL_LOCK: (
            "gimbal lock in {seq}",
            "only a combination of the first and third angles is determined (see rigidkit convert --euler ... "
            "for which); the row written has the third angle 0",
        ),
    },
}


def _stdin():
    """stdin as text: UTF-8 with an optional byte-order mark, and universal
    newlines (a line ends at \\n, \\r\\n or a lone \\r, as in files)."""
    buf = getattr(sys.stdin, "buffer", None)
    if buf is None:  # stdin replaced by a text stream (embedding, tests)
        return sys.stdin
    return io.TextIOWrapper(buf, encoding="utf-8-sig", newline=None)


def _convert_batch(args):
    form_from, seq_from = _parse_form(args.from_, "--from")
    if args.to is None:
        raise CLIError("--from needs --to, e.g. --from quat-wxyz --to euler:ZYX")
    form_to, seq_to = _parse_form(args.to, "--to")
    need = FORMS[form_from][0]
    progress = _Progress()
    path = args.file
    source = "<stdin>" if path in (None, "-") else path
    read = lambda f, size: _read_rows(f, need, progress, size, header=args.header, source=source)  # noqa: E731
    try:
        if path in (None, "-"):
            stream = _stdin()
            try:
                lines, data, bad, csv = read(stream, None)
            finally:
                if stream is not sys.stdin:
                    stream.detach()  # leave sys.stdin's buffer open
        else:
            with open(path, encoding="utf-8-sig") as f:
                lines, data, bad, csv = read(f, os.path.getsize(path))
    except OSError as err:
        raise CLIError(f"cannot read {source}: {err.strerror or err}") from None
    except UnicodeDecodeError:
        raise CLIError(f"cannot read {source}: not UTF-8 text") from None
    progress.update("converting")
    for i in bad:  # rows that could not be read: a placeholder that converts (the identity)
        data[i] = _IDENTITY[form_from]
    rot = _interpret(form_from, seq_from, data, degrees=args.degrees, strict=args.strict, tol=args.tol)
    bad = {**rot.bad, **bad}  # a row that could not be read is reported for that
    rot.bad = bad
    if bad:
        progress.done()
        _report_bad(bad, lines, source, args.on_error)
        if args.on_error == "fail":
            raise SystemExit(2)
        if len(bad) == len(lines):
            raise CLIError(f"all {len(lines)} rows of {source} are bad: nothing written")
    good = np.ones(len(lines), dtype=bool)
    good[list(bad)] = False
    out, status = _targets(rot, form_to, seq_to, args.degrees)
    if args.on_error == "nan":
        out = np.where(good[:, None], out, np.nan)
    else:
        out = out[good]
    sep = "," if csv else " "
    fmt = repr if args.digits is None else f"{{:.{args.digits}g}}".format
    rows = out.tolist()
    text_rows = []
    for k, r in enumerate(rows):
        if k % 8192 == 0:
            progress.update("writing", k, len(rows))
        text_rows.append(sep.join(map(fmt, r)))
    progress.done()
    text = "\n".join(text_rows) + ("\n" if text_rows else "")
    if args.output in (None, "-"):
        sys.stdout.write(text)
    else:
        try:
            with open(args.output, "w", encoding="utf-8") as f:
                f.write(text)
        except OSError as err:
            raise CLIError(f"cannot write {args.output}: {err.strerror or err}") from None
    _batch_notes(rot, good, lines, form_from, form_to, seq_to, status, source, args.strict)
    if bad:
        counts = f"{len(bad)} of {len(lines)} rows"
        done = f"skipped {counts}" if args.on_error == "skip" else f"wrote {counts} as nan"
        sys.stderr.write(f"{PROG}: {done}\n")


# ---------------------------------------------------------------------------
# The command line


_MAIN_EPILOG = """\
Angles are in radians unless --degrees is given.

examples:
  rigidkit convert --euler ZYX 30 90 10 --degrees      one rotation, in every representation
  rigidkit convert --quat-wxyz 0.5 0.5 0.5 0.5 --json  the same report as one JSON object
  rigidkit convert --matrix 0 -1 0 1 0 0 0 0 1         9 numbers, row-major
  rigidkit convert --from quat-wxyz --to euler:ZYX --degrees quats.csv -o angles.csv
                                                       a file of rotations, one per line

Run 'rigidkit convert --help' for every option.
"""

_CONVERT_EPILOG = f"""\
Angles are in radians unless --degrees is given.  Euler sequences are three
letters from x, y, z (no axis twice in a row): UPPERCASE = intrinsic (rotating
axes, e.g. ZYX = yaw, pitch, roll), lowercase = extrinsic (fixed axes, e.g.
xyz); all 24 are accepted.

Input files (--from): one rotation per line, the numbers separated by commas
or by whitespace; blank lines and lines starting with '#' are skipped, and the
first line with --header.  A UTF-8 byte-order mark, \\r\\n or lone \\r line
ends and the minus sign U+2212 are accepted.  A line may have at most
{MAX_LINE} characters.

Output files (--to): one line per input row, in the order of the input, with
the numbers of the --to form (matrix: 9, row-major; quat-wxyz, quat-xyzw,
axis-angle: 4; rotvec, euler:SEQ: 3), comma-separated if the input's first row
was, else space-separated; no header and no comments.  Numbers are at full
precision (the shortest text that reads back exactly) unless --digits N.  Bad
rows are reported on stderr (line numbers of the input), and left out
(--on-error skip) or written as nan (--on-error nan).

Exit status: 0 on success, 2 for unusable input or options (one line on stderr).
"""


def _build_parser():
    parser = _Parser(
        prog=PROG,
        description="Rotations of rigid bodies, converted between representations with every solution "
        "and singular case reported.",
        epilog=_MAIN_EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--version", action="version", version=f"{PROG} {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND", parser_class=_Parser)
    c = sub.add_parser(
        "convert",
        help="convert a rotation (or a file of rotations) between representations",
        description="Convert one rotation to every representation (matrix, both quaternion orders, both "
        "axis-angle solutions, rotation vector, both Euler branches, with notes at θ = π and gimbal lock), "
        "or, with --from/--to, a file of rotations one per line.",
        epilog=_CONVERT_EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    one = c.add_argument_group("one rotation (give exactly one)")
    one.add_argument("--matrix", nargs="+", metavar="R", help="9 numbers R11 R12 R13 R21 ... R33, row-major")
    one.add_argument("--quat-wxyz", nargs="+", metavar="N", help="W X Y Z (Hamilton, scalar first)")
    one.add_argument("--quat-xyzw", nargs="+", metavar="N", help="X Y Z W (scalar last)")
    one.add_argument("--axis-angle", nargs="+", metavar="N", help="ANGLE RX RY RZ")
    one.add_argument("--rotvec", nargs="+", metavar="N", help="X Y Z")
    one.add_argument("--euler", nargs="+", metavar="ARG", help="SEQ A B C, e.g. ZYX 30 20 10 (any of the 24 sequences)")
    one.add_argument("--to-euler", default="ZYX", metavar="SEQ", help="Euler sequence of the output (default ZYX)")
    one.add_argument(
        "--json",
        action="store_true",
        help="print one JSON object (numbers at full precision; a measure of the input beyond float64's range, "
        "such as the det of a matrix of 1e200s, is null, and its note gives it in decimal)",
    )
    one.add_argument("--plot", metavar="PNG", help="save a picture of the frame against the reference frame")
    many = c.add_argument_group("many rotations, one per line (CSV or whitespace; '#' starts a comment line)")
    many.add_argument("--from", dest="from_", metavar="FORM", help=f"input form: {', '.join(_form_names())}")
    many.add_argument("--to", metavar="FORM", help="output form, the same choices")
    many.add_argument("file", nargs="?", metavar="FILE", help="input file (default, or '-': stdin)")
    many.add_argument("-o", "--output", metavar="FILE", help="output file (default stdout)")
    many.add_argument(
        "--on-error",
        choices=("fail", "skip", "nan"),
        default="fail",
        help="a bad row stops the run with nothing written (fail, the default), is left out (skip), or is "
        "written as a row of nan, so that output line N is input row N (nan); each is reported on stderr "
        "with its line number, and if every row is bad nothing is written (exit status 2)",
    )
    many.add_argument(
        "--header", action="store_true", help="the first line (after '#' comments and blank lines) is a header: skip it"
    )
    both = c.add_argument_group("both")
    both.add_argument("--degrees", action="store_true", help="angles in and out in degrees")
    both.add_argument(
        "--strict",
        action="store_true",
        help="reject matrices that are not rotations and quaternions that are not unit (to within --tol) "
        "instead of using the nearest rotation; a reflection (det < 0) is rejected either way",
    )
    both.add_argument(
        "--tol",
        type=float,
        default=rotation_tolerance(np.float64),
        metavar="T",
        help="validity tolerance: a matrix with max |RᵀR − I| ≤ T, a quaternion with | |q| − 1 | ≤ T is a valid "
        "rotation (default √eps = 1.49e-08); --strict rejects the others",
    )
    both.add_argument(
        "--digits", type=int, metavar="N", help="show N significant digits (default: full precision; not with --json)"
    )
    return parser


def main(argv=None):
    """Run the ``rigidkit`` command line.

    Parameters
    ----------
    argv : list of str, optional
        The arguments after the program name (default ``sys.argv[1:]``).

    Returns
    -------
    int
        The exit status: 0 on success, 2 for unusable input or options (after
        one line ``rigidkit: error: ...`` on stderr).
    """
    parser = _build_parser()
    args = parser.parse_args(argv)
    try:
        if args.digits is not None and not 1 <= args.digits <= 17:
            raise CLIError("--digits must be between 1 and 17")
        if args.digits is not None and args.json:
            raise CLIError("--digits is for the text report: --json always carries every digit")
        if not 0 < args.tol < 1:  # also refuses nan
            raise CLIError(f"--tol must be a number between 0 and 1 (exclusive); got {args.tol!r}")
        singles = [o for f, o in _SINGLE_OPTS.items() if getattr(args, f.replace("-", "_")) is not None]
        if args.from_ is not None:
            if singles:
                raise CLIError(f"{singles[0]} gives one rotation; --from converts a file: use one or the other")
            if args.json or args.plot:
                raise CLIError(f"{'--json' if args.json else '--plot'} is for one rotation, not with --from")
            _convert_batch(args)
        else:
            if args.to is not None or args.file is not None or args.output is not None or args.header:
                raise CLIError("--to, FILE, -o and --header convert a file and need --from")
            if args.on_error != "fail":
                raise CLIError("--on-error is for a file of rotations (--from), not one rotation")
            if not singles:
                raise CLIError("give one rotation (--matrix, --quat-wxyz, --quat-xyzw, --axis-angle, --rotvec, "
                               "--euler) or a file with --from FORM --to FORM")
            _convert_one(args)
    except CLIError as err:
        sys.stderr.write(f"{PROG}: error: {err}\n")
        return 2
    except BrokenPipeError:  # piped into e.g. head, which stopped reading: not an error
        # Python flushes stdout again at exit; point it at /dev/null so that says nothing.
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    return 0
