"""The ``rigidkit`` command line.

``rigidkit convert`` turns one rotation, given in any representation, into
every other one, with the whole solution set of each inverse problem and its
status; with ``--from``/``--to`` it converts a file (or stdin) of rotations,
one per line.  Run ``rigidkit convert --help`` for the options.

There are no maths here: every conversion and every check is a call to the
functional API (or a plain NumPy comparison to find which rows are bad).
Errors in the input are one line on stderr, ``rigidkit: error: ...``, and
exit status 2; a traceback means a bug in rigidkit.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import re
import sys
import time

import numpy as np

from . import __version__
from ._status import Status
from ._xp._common import scaled_norm2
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
from .matrices import is_rotation, matrix_mul, project_to_rotation, rotation_tolerance
from .quaternions import matrix_from_quat, quat_canonical, quat_from_matrix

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


def _number(token, where):
    try:
        x = float(token)
    except ValueError:
        raise CLIError(f"{where}: {token!r} is not a number") from None
    if not math.isfinite(x):
        raise CLIError(f"{where}: {token} is not a finite number")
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
    how far they were in ``info``.
    """

    def __init__(self, kind, value, bad, fixed, info):
        self.kind, self.value, self.bad, self.fixed, self.info = kind, value, bad, fixed, info

    def matrix(self):
        return self.value if self.kind == "matrix" else matrix_from_quat(self.value)


def _scaled_norm(a):
    """|a| along the last axis, without overflow for huge components (the
    library's power-of-two scaling, _xp._common.scaled_norm2)."""
    scaled, n2, scale = scaled_norm2(np, a)
    return scale * np.sqrt(n2)


def _interpret(form, seq, data, *, degrees, strict):
    """Rotations from the rows of ``data`` (n, k) in ``form``; see :class:`_Rotations`."""
    n = data.shape[0]
    bad = {}
    fixed = np.zeros(n, dtype=bool)
    info = {}
    tol = rotation_tolerance(np.float64)
    if form == "matrix":
        # Entries near the top of the float range overflow RᵀR, det and the
        # distance: those are then inf (reported so), with no NumPy warning.
        with np.errstate(over="ignore", invalid="ignore"):
            return _interpret_matrices(data.reshape(n, 3, 3), bad, fixed, info, strict=strict)

    if form in ("quat-wxyz", "quat-xyzw"):
        q = data if form == "quat-wxyz" else data[:, [3, 0, 1, 2]]
        q = np.ascontiguousarray(q)
        norm = _scaled_norm(q)
        info["norm"] = norm
        for i in np.flatnonzero(norm == 0):
            bad[int(i)] = "the zero quaternion is not a rotation"
        off = np.flatnonzero((norm != 0) & ~(np.abs(norm - 1) <= tol))
        if strict:
            for i in off:
                bad[int(i)] = f"not a unit quaternion: |q| = {float(norm[i])!r} (tolerance {tol:.3g})"
        else:
            fixed[off] = True
        for i in bad:
            q[i] = (1.0, 0.0, 0.0, 0.0)
        return _Rotations("quat", q, bad, fixed, info)

    if form == "axis-angle":
        angle, axis = data[:, 0], np.ascontiguousarray(data[:, 1:4])
        if degrees:
            angle = np.radians(angle)
        info["axis_norm"] = _scaled_norm(axis)
        for i in np.flatnonzero((info["axis_norm"] == 0) & (angle != 0)):
            bad[int(i)] = "the axis is the zero vector but the angle is not zero"
        return _convert_rows(matrix_from_axis_angle, (angle, axis), bad, fixed, info)

    if form == "rotvec":
        v = np.radians(data) if degrees else data
        return _convert_rows(matrix_from_rotvec, (v,), bad, fixed, info)

    if form == "euler":
        return _convert_rows(lambda a: matrix_from_euler(a, seq, degrees=degrees), (data,), bad, fixed, info)

    raise AssertionError(form)  # pragma: no cover - _parse_form admits only FORMS


def _interpret_matrices(M, bad, fixed, info, *, strict):
    """The matrix case of :func:`_interpret`."""
    n = M.shape[0]
    tol = rotation_tolerance(np.float64)
    R = M.copy()
    ok = is_rotation(M)
    info["orthonormality_error"] = np.abs(matrix_mul(np.swapaxes(M, -1, -2), M) - np.eye(3)).max(axis=(-2, -1))
    info["det"] = np.linalg.det(M)
    info["frobenius_distance"] = np.zeros(n)
    idx = np.flatnonzero(~ok)
    if idx.size:
        singular = np.linalg.matrix_rank(M[idx]) < 3
        for i in idx[singular]:
            bad[int(i)] = "a singular matrix is not a rotation and has no unique nearest rotation"
        idx = idx[~singular]
    if idx.size:
        if strict:
            for i in idx:
                orth, det = info["orthonormality_error"][i], info["det"][i]
                bad[int(i)] = (
                    f"not a rotation matrix: max |RᵀR − I| = {orth:.3g} exceeds the tolerance {tol:.3g}"
                    if orth > tol
                    else f"not a rotation matrix: det = {det:.6g} (a reflection: rotations have det = +1)"
                )
        else:
            R[idx], info["frobenius_distance"][idx] = project_to_rotation(M[idx], return_distance=True)
            fixed[idx] = True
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
    member with u3 = 0 (radians), so its first angle is the determined combination."""
    first, middle, third = _angle_names(seq)
    sigma = _gimbal_lock_combination(seq, row0[1])
    combo = f"{first} {'+' if sigma > 0 else '−'} {third}"
    unit = "°" if degrees else " rad"
    beta, value = (np.degrees(row0[1]), np.degrees(row0[0])) if degrees else (row0[1], row0[0])
    return (
        f"gimbal lock in {seq} ({middle} = {_fmt(beta, digits)}{unit}): only {combo} is determined "
        f"(= {_fmt(value, digits)}{unit}); every {first} and {third} with that "
        f"{'sum' if sigma > 0 else 'difference'} is the same rotation; shown: {third} = 0, and {first} = 0"
    )


def _axis_angle_note(status):
    if status == Status.HALF_TURN:
        return (
            "half turn (θ = π): (π, r) and (π, −r) are the same rotation; "
            "the sign of the axis is a convention (first non-zero component positive)"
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
    """(valid, note, measures) for the single input row."""
    info = {k: float(v[0]) for k, v in rot.info.items()}
    tol = rotation_tolerance(np.float64)
    if form == "matrix":
        measures = {
            "max_abs_RtR_minus_I": info["orthonormality_error"],
            "det": info["det"],
            "frobenius_distance": info["frobenius_distance"],
        }
        if rot.fixed[0]:
            note = (
                f"max |RᵀR − I| = {info['orthonormality_error']:.3g} > {tol:.3g}, det = {info['det']:.6g}: "
                f"using the nearest rotation, at Frobenius distance {info['frobenius_distance']!r}"
            )
            return False, note, measures
        return True, f"max |RᵀR − I| = {info['orthonormality_error']:.3g}, det = {info['det']:.17g}", measures
    if form.startswith("quat"):
        measures = {"norm": info["norm"]}
        if rot.fixed[0]:
            return False, f"not a unit quaternion, |q| = {info['norm']!r}: normalised", measures
        return True, f"a unit quaternion, |q| = {info['norm']!r}", measures
    if form == "axis-angle" and info["axis_norm"] not in (0.0, 1.0):
        note = f"all angles with a non-zero axis are; the axis was normalised, its length was {info['axis_norm']!r}"
        return True, note, {"axis_norm": info["axis_norm"]}
    what = {"axis-angle": "angles with a non-zero axis", "rotvec": "rotation vectors", "euler": "Euler angles"}
    return True, f"all finite {what[form]} are", {}


def _convert_one(args):
    form, seq, values = _single_input(args)
    to_seq = _check_seq(args.to_euler, "--to-euler")
    degrees, digits = args.degrees, args.digits
    rot = _interpret(form, seq, values[None, :], degrees=degrees, strict=args.strict)
    if rot.bad:
        raise CLIError(f"{_SINGLE_OPTS[form]}: {rot.bad[0]}")
    valid, validity_note, measures = _validity(form, rot)
    # JSON has no inf: a measure that overflowed (entries near 1e308) is null, and the note says inf.
    measures = {k: v if math.isfinite(v) else None for k, v in measures.items()}
    R = rot.matrix()[0]
    q = quat_from_matrix(R) if rot.kind == "matrix" else quat_canonical(rot.value[0])
    aa = axis_angle_solutions(R)
    rotvec = rotvec_from_matrix(R) if rot.kind == "matrix" else rotvec_from_quat(rot.value[0])
    eu = euler_solutions(R, to_seq)
    aa_status, eu_status = Status(int(aa.status)), Status(int(eu.status))

    to_unit = np.degrees if degrees else (lambda a: a)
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
                {"angle": float(to_unit(aa.angle[k])), "axis": aa.axis[k].tolist()} for k in range(2)
            ],
            "note": _axis_angle_note(aa_status),
        },
        "rotvec": to_unit(rotvec).tolist(),
        "euler": {
            "seq": to_seq,
            "status": eu_status.name,
            "solutions": to_unit(eu.angles).tolist(),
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
    sol = axis_angle_from_matrix(R)
    try:
        angle = float(np.degrees(sol.angle)) if degrees else float(sol.angle)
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


def _read_rows(stream, need, progress, total_bytes):
    """Parse one rotation per line: numbers separated by commas or whitespace;
    blank lines and lines starting with '#' are skipped.  Returns the line
    numbers, the data (n, need), a dict of row index -> reason for rows that
    cannot be read, and whether the input was comma-separated."""
    lines, rows, bad = [], [], {}
    csv = None
    nbytes = 0
    for lineno, line in enumerate(stream, start=1):
        nbytes += len(line)
        if lineno % 8192 == 0:
            progress.update("reading", nbytes if total_bytes else lineno, total_bytes)
        text = line.strip()
        if not text or text.startswith("#"):
            continue
        if csv is None:
            csv = "," in text
        fields = [f.strip() for f in text.split(",")] if "," in text else text.split()
        row = len(rows)
        lines.append(lineno)
        values = [0.0] * need
        if len(fields) != need:
            bad[row] = f"expected {need} numbers, got {len(fields)}"
        else:
            for k, f in enumerate(fields):
                try:
                    x = float(f)
                except ValueError:
                    bad[row] = f"{f!r} is not a number" if f else "an empty field"
                    break
                if not math.isfinite(x):
                    bad[row] = f"{f} is not a finite number"
                    break
                values[k] = x
        rows.append(values)
    data = np.array(rows, dtype=np.float64).reshape(len(rows), need)
    return np.array(lines, dtype=np.int64), data, bad, bool(csv)


def _targets(rot, form, seq, degrees):
    """The converted rows (n, k) in ``form`` and the status of each row
    (or None where the target has no singular case)."""
    to_unit = np.degrees if degrees else (lambda a: a)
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
            return to_unit(rotvec_from_matrix(R) if R is not None else rotvec_from_quat(q)), status
        angle, axis = axis_angle_from_matrix(R) if R is not None else axis_angle_from_quat(q)
        return np.concatenate([to_unit(angle)[:, None], axis], axis=1), status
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


def _report_bad(bad, lines, source, skip):
    level = "warning" if skip else "error"
    for k, i in enumerate(sorted(bad)):
        if k == _MAX_REPORTED:
            sys.stderr.write(f"{PROG}: {level}: ... and {len(bad) - _MAX_REPORTED} more bad rows\n")
            break
        suffix = " (skipped)" if skip else ""
        sys.stderr.write(f"{PROG}: {level}: {source}:{lines[i]}: {bad[i]}{suffix}\n")


def _first_line(mask, lines):
    return int(lines[np.flatnonzero(mask)[0]])


def _batch_notes(rot, good, lines, form_from, to_form, to_seq, status, source):
    """Summary lines (stderr) for rows that were not exact rotations and for
    singular cases of the target: reported, not hidden, but one line each."""
    notes = []
    tol = rotation_tolerance(np.float64)
    fixed = rot.fixed & good
    if fixed.any():
        first, count = _first_line(fixed, lines), int(fixed.sum())
        rows = f"{count} row{'s' if count > 1 else ''}"
        if form_from == "matrix":
            worst = rot.info["frobenius_distance"][fixed].max()
            notes.append(
                f"{rows} not a rotation matrix (max |RᵀR − I| > {tol:.3g}) (first at {source}:{first}): replaced "
                f"by the nearest rotation, at Frobenius distance up to {worst:.3g}; --strict rejects such rows"
            )
        else:
            worst = np.abs(rot.info["norm"][fixed] - 1).max()
            notes.append(
                f"{rows} not a unit quaternion (| |q| − 1 | > {tol:.3g}) (first at {source}:{first}): normalised, "
                f"| |q| − 1 | up to {worst:.3g}; --strict rejects such rows"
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


def _convert_batch(args):
    form_from, seq_from = _parse_form(args.from_, "--from")
    if args.to is None:
        raise CLIError("--from needs --to, e.g. --from quat-wxyz --to euler:ZYX")
    form_to, seq_to = _parse_form(args.to, "--to")
    need = FORMS[form_from][0]
    progress = _Progress()
    path = args.file
    source = "<stdin>" if path in (None, "-") else path
    try:
        if path in (None, "-"):
            lines, data, bad, csv = _read_rows(sys.stdin, need, progress, None)
        else:
            with open(path, encoding="utf-8") as f:
                lines, data, bad, csv = _read_rows(f, need, progress, os.path.getsize(path))
    except OSError as err:
        raise CLIError(f"cannot read {source}: {err.strerror or err}") from None
    except UnicodeDecodeError:
        raise CLIError(f"cannot read {source}: not UTF-8 text") from None
    progress.update("converting")
    for i in bad:  # rows that could not be read: a placeholder that converts (the identity)
        data[i] = _IDENTITY[form_from]
    rot = _interpret(form_from, seq_from, data, degrees=args.degrees, strict=args.strict)
    bad = {**rot.bad, **bad}  # a row that could not be read is reported for that
    rot.bad = bad
    skip = args.on_error == "skip"
    if bad:
        progress.done()
        _report_bad(bad, lines, source, skip)
        if not skip:
            raise SystemExit(2)
    good = np.ones(len(lines), dtype=bool)
    good[list(bad)] = False
    out, status = _targets(rot, form_to, seq_to, args.degrees)
    sep = "," if csv else " "
    fmt = repr if args.digits is None else f"{{:.{args.digits}g}}".format
    rows = out[good].tolist()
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
    _batch_notes(rot, good, lines, form_from, form_to, seq_to, status, source)
    if bad:
        sys.stderr.write(f"{PROG}: skipped {len(bad)} of {len(lines)} rows\n")


# ---------------------------------------------------------------------------
# The command line


def _build_parser():
    parser = _Parser(
        prog=PROG,
        description="Rotations of rigid bodies, converted between representations with every solution "
        "and singular case reported.",
    )
    parser.add_argument("--version", action="version", version=f"{PROG} {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND", parser_class=_Parser)
    c = sub.add_parser(
        "convert",
        help="convert a rotation (or a file of rotations) between representations",
        description="Convert one rotation to every representation (matrix, both quaternion orders, both "
        "axis-angle solutions, rotation vector, both Euler branches, with notes at θ = π and gimbal lock), "
        "or, with --from/--to, a file of rotations one per line.",
        epilog="Exit status: 0 on success, 2 for unusable input or options (one line on stderr).",
    )
    one = c.add_argument_group("one rotation (give exactly one)")
    one.add_argument("--matrix", nargs="+", metavar="R", help="9 numbers R11 R12 R13 R21 ... R33, row-major")
    one.add_argument("--quat-wxyz", nargs="+", metavar="N", help="W X Y Z (Hamilton, scalar first)")
    one.add_argument("--quat-xyzw", nargs="+", metavar="N", help="X Y Z W (scalar last)")
    one.add_argument("--axis-angle", nargs="+", metavar="N", help="ANGLE RX RY RZ")
    one.add_argument("--rotvec", nargs="+", metavar="N", help="X Y Z")
    one.add_argument("--euler", nargs="+", metavar="ARG", help="SEQ A B C, e.g. ZYX 30 20 10 (any of the 24 sequences)")
    one.add_argument("--to-euler", default="ZYX", metavar="SEQ", help="Euler sequence of the output (default ZYX)")
    one.add_argument("--json", action="store_true", help="print one JSON object (numbers at full precision)")
    one.add_argument("--plot", metavar="PNG", help="save a picture of the frame against the reference frame")
    many = c.add_argument_group("many rotations, one per line (CSV or whitespace; '#' starts a comment line)")
    many.add_argument("--from", dest="from_", metavar="FORM", help=f"input form: {', '.join(_form_names())}")
    many.add_argument("--to", metavar="FORM", help="output form, the same choices")
    many.add_argument("file", nargs="?", metavar="FILE", help="input file (default, or '-': stdin)")
    many.add_argument("-o", "--output", metavar="FILE", help="output file (default stdout)")
    many.add_argument(
        "--on-error",
        choices=("fail", "skip"),
        default="fail",
        help="a bad row stops the run with nothing written (fail, the default) or is skipped (skip); "
        "either way each is reported on stderr with its line number",
    )
    both = c.add_argument_group("both")
    both.add_argument("--degrees", action="store_true", help="angles in and out in degrees")
    both.add_argument(
        "--strict",
        action="store_true",
        help="reject matrices that are not rotations and quaternions that are not unit (to within √eps) "
        "instead of using the nearest rotation",
    )
    both.add_argument(
        "--digits", type=int, metavar="N", help="show N significant digits (default: full precision; not --json)"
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
        singles = [o for f, o in _SINGLE_OPTS.items() if getattr(args, f.replace("-", "_")) is not None]
        if args.from_ is not None:
            if singles:
                raise CLIError(f"{singles[0]} gives one rotation; --from converts a file: use one or the other")
            if args.json or args.plot:
                raise CLIError(f"{'--json' if args.json else '--plot'} is for one rotation, not with --from")
            _convert_batch(args)
        else:
            if args.to is not None or args.file is not None or args.output is not None:
                raise CLIError("--to, FILE and -o convert a file and need --from")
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
