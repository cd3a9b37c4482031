"""The input forms: one :data:`FORMS` row each (how many numbers, what they
are, how the report names them, and how rows of them become rotations, each
row checked on its own)."""

from __future__ import annotations

import math
from typing import Callable, NamedTuple

import numpy as np

from .. import (
    is_rotation,
    matrix_from_axis_angle,
    matrix_from_euler,
    matrix_from_quat,
    matrix_from_rotvec,
    numerical_rank,
    orthonormality,
    project_to_rotation,
    quat_norm,
    quat_normalize,
    rotation_tolerance,
)
from .text import CLIError, fmt_cmp, fmt_pow2, pow2_split, scaled_norm


class Rotations:
    """Rows of input turned into rotations, each row checked on its own.

    ``kind`` is ``"matrix"`` (``value`` of shape (n, 3, 3)) or ``"quat"``
    ((n, 4), w x y z); ``bad`` maps a row index to the reason it is unusable
    (its ``value`` row is then a placeholder, the identity); ``fixed`` marks
    rows that were not exact rotations and were replaced by their nearest
    rotation (matrices) or normalised (quaternions), with the measures of
    how far they were in ``info`` (``tol``; ``valid``, the rows within it;
    and per form the measures, as ``(m, e)`` pairs where float64 may not
    hold them, see :func:`pow2_split`).
    """

    def __init__(self, kind, value, bad, fixed, info):
        self.kind, self.value, self.bad, self.fixed, self.info = kind, value, bad, fixed, info

    def matrix(self):
        return self.value if self.kind == "matrix" else matrix_from_quat(self.value)



def _quats(data, seq, *, degrees, strict, tol, order):
    """Quaternion rows, ``order`` the columns of w, x, y, z in ``data``."""
    n = data.shape[0]
    bad, fixed, info = {}, np.zeros(n, dtype=bool), {"tol": tol}
    exact_tol = min(tol, rotation_tolerance(np.float64))
    q = np.array(data[:, order])  # a copy: rows are replaced below
    # |q| = m · 2**e, m the library's norm of q scaled by a power of two: |q|
    # may be beyond float64's range.
    qs, e = pow2_split(q, (-1,))
    m = quat_norm(qs)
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
                f"not a unit quaternion: |q| = {fmt_pow2(m[i], e[i])}, "
                f"| |q| − 1 | = {fmt_cmp(float(dev[i]), '>', tol)} (the tolerance, --tol)"
                if math.isfinite(dev[i])
                else f"not a unit quaternion: |q| = {fmt_pow2(m[i], e[i])}"
            )
    fixed[(m != 0) & ~(dev <= exact_tol)] = True
    fixed[list(bad)] = False
    for i in bad:
        q[i] = (1.0, 0.0, 0.0, 0.0)
    # Normalised from the scaled quaternion: |q| can be beyond float64's range.
    idx = np.flatnonzero(fixed)
    q[idx] = quat_normalize(qs[idx])
    return Rotations("quat", q, bad, fixed, info)


def _matrices(data, seq, *, degrees, strict, tol):
    n = data.shape[0]
    exact_tol = min(tol, rotation_tolerance(np.float64))
    return _interpret_matrices(data.reshape(n, 3, 3), {}, np.zeros(n, dtype=bool), {"tol": tol}, strict=strict,
                               exact_tol=exact_tol)


def _axis_angles(data, seq, *, degrees, strict, tol):
    n = data.shape[0]
    bad, fixed, info = {}, np.zeros(n, dtype=bool), {"tol": tol}
    angle, axis = data[:, 0], np.ascontiguousarray(data[:, 1:4])
    info["axis_norm_m"], info["axis_norm_e"] = scaled_norm(axis)
    for i in np.flatnonzero((info["axis_norm_m"] == 0) & (angle != 0)):
        bad[int(i)] = "the axis is the zero vector but the angle is not zero"
    return _convert_rows(lambda a, r: matrix_from_axis_angle(a, r, degrees=degrees), (angle, axis), bad, fixed, info)


def _rotvecs(data, seq, *, degrees, strict, tol):
    n = data.shape[0]
    return _convert_rows(lambda v: matrix_from_rotvec(v, degrees=degrees), (data,), {}, np.zeros(n, dtype=bool),
                         {"tol": tol})


def _eulers(data, seq, *, degrees, strict, tol):
    n = data.shape[0]
    return _convert_rows(lambda a: matrix_from_euler(a, seq, degrees=degrees), (data,), {}, np.zeros(n, dtype=bool),
                         {"tol": tol})


class Form(NamedTuple):
    """An input form: ``count`` numbers per rotation, ``numbers`` what they
    are (help and errors), ``words`` how the report names the input
    (``{seq}`` for the sequence), ``angles`` whether they include angles
    (so --degrees applies), ``identity`` a row of the identity rotation
    (the placeholder of a bad row), and ``parse(data, seq, *, degrees,
    strict, tol)``, the rows (n, count) as :class:`Rotations`."""

    count: int
    numbers: str
    words: str
    angles: bool
    identity: tuple
    parse: Callable


#: The representations (``euler:SEQ`` for any sequence), in the order of the help.
FORMS = {
    "matrix": Form(9, "r11 r12 r13 r21 r22 r23 r31 r32 r33, row-major", "rotation matrix (row-major)", False,
                   (1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0), _matrices),
    "quat-wxyz": Form(4, "w x y z, scalar first", "quaternion (w, x, y, z)", False, (1.0, 0.0, 0.0, 0.0),
                      lambda d, s, **kw: _quats(d, s, order=[0, 1, 2, 3], **kw)),
    "quat-xyzw": Form(4, "x y z w, scalar last as in scipy", "quaternion (x, y, z, w)", False, (0.0, 0.0, 0.0, 1.0),
                      lambda d, s, **kw: _quats(d, s, order=[3, 0, 1, 2], **kw)),
    "axis-angle": Form(4, "angle rx ry rz", "axis-angle (angle, axis)", True, (0.0, 0.0, 0.0, 0.0), _axis_angles),
    "rotvec": Form(3, "x y z, the angle times the unit axis", "rotation vector", True, (0.0, 0.0, 0.0), _rotvecs),
    "euler": Form(3, "a b c, the angles in the order of SEQ", "Euler angles {seq}", True, (0.0, 0.0, 0.0), _eulers),
}

#: The option of one rotation in each form.
SINGLE_OPTS = {name: f"--{name}" for name in FORMS}
#: A row of each form that is the identity rotation.
IDENTITY = {name: form.identity for name, form in FORMS.items()}


def check_seq(seq, where):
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


def parse_form(text, where):
    """(form, seq) from ``matrix``, ``quat-wxyz``, ..., ``euler:SEQ``."""
    name, _, seq = text.partition(":")
    if name not in FORMS:
        raise CLIError(f"{where}: unknown representation {text!r}: use one of {', '.join(form_names())}")
    if name == "euler":
        if not seq:
            raise CLIError(f"{where}: give the Euler sequence as euler:SEQ, e.g. euler:ZYX")
        return name, check_seq(seq, where)
    if seq:
        raise CLIError(f"{where}: {name} takes no ':' suffix")
    return name, None


def form_names():
    return [n if n != "euler" else "euler:SEQ" for n in FORMS]


def interpret(form, seq, data, *, degrees, strict, tol):
    """Rotations from the rows of ``data`` (n, k) in ``form``; see :class:`Rotations`.

    ``tol`` is the validity tolerance: rows within it are valid rotations,
    rows beyond it are refused under ``strict``.  Rows that are not exact
    rotations at the library's default tolerance (or at ``tol``, if smaller)
    are replaced by their nearest rotation (matrices) or normalised
    (quaternions) and marked ``fixed``; ``info["valid"]`` says which rows
    were within ``tol``.
    """
    return FORMS[form].parse(data, seq, degrees=degrees, strict=strict, tol=tol)


def _interpret_matrices(M, bad, fixed, info, *, strict, exact_tol):
    """The matrix case of :func:`interpret`.

    The measures reported are those of the input itself: max |RᵀR − I| from
    the library's check, det and the distance to the nearest rotation from
    the matrix scaled by a power of two (exactly), so that they are true for
    entries near 1e308 and 1e-308 as well (``det_m · 2**det_e``).
    """
    n = M.shape[0]
    tol = info["tol"]
    R = M.copy()
    orth = orthonormality(M).error  # the matrix's own: inf only where beyond float64's range
    Ms, e = pow2_split(M, (-2, -1))  # M = Ms · 2**e, max |Ms_ij| in [1/2, 1)
    det_m = orthonormality(Ms).det  # det M = det_m · 2**(3e), which may be beyond float64's range
    info["orthonormality_error"] = orth
    info["det_m"], info["det_e"] = det_m, 3 * e
    info["distance_m"], info["distance_e"] = np.zeros(n), np.zeros(n, dtype=e.dtype)
    # The library's test of a rotation (is_rotation), which the numbers reported pass or fail.
    valid = is_rotation(M, tol=tol)
    info["valid"] = valid
    idx = np.flatnonzero(~is_rotation(M, tol=exact_tol))
    if idx.size:
        # Rank 0 or 1 leaves a whole family of nearest rotations; at rank 2
        # to within rounding the matrix is as near a reflection as a
        # rotation; det < 0 is a reflection, refused as the library refuses
        # it (its nearest rotation need not be unique: I, Rx(π) and Ry(π) are
        # all at distance 2 from diag(1, 1, −1)).
        rank = numerical_rank(Ms[idx])
        det_i = det_m[idx]
        few = rank < 2
        singular = ~few & (rank < 3)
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
                    f"not a rotation matrix: det = {fmt_pow2(det_m[i], 3 * e[i], lambda x: f'{x:.6g}')} "
                    "(a reflection: rotations have det = +1)"
                )
            else:
                bad[i] = (
                    f"not a rotation matrix: max |RᵀR − I| = {fmt_cmp(float(orth[i]), '>', tol)} "
                    "(the tolerance, --tol)"
                    if math.isfinite(orth[i])
                    else "not a rotation matrix: max |RᵀR − I| > 1.79e+308 (beyond float64's range)"
                )
        proj = idx[~refused]
        if proj.size:
            P = project_to_rotation(Ms[proj])
            # ‖M − R‖_F: M − R does not overflow (|R_ij| ≤ 1); its norm may be beyond float64's range.
            info["distance_m"][proj], info["distance_e"][proj] = scaled_norm((M[proj] - P).reshape(-1, 9))
            R[proj] = P
            fixed[proj] = True
    for i in bad:
        R[i] = np.eye(3)
    return Rotations("matrix", R, bad, fixed, info)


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
    return Rotations("matrix", R, bad, fixed, info)

