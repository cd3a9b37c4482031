"""The report of one conversion: every representation, both solutions of
each inverse problem, the check of the input and the singular cases in
words, as text or as one JSON object."""

from __future__ import annotations

import json
import math
import re
import sys

import numpy as np

from .. import (
    Status,
    axis_angle_from_matrix,
    axis_angle_solutions,
    euler_solutions,
    quat_canonical,
    quat_from_matrix,
    rotvec_from_matrix,
    rotvec_from_quat,
)
from .forms import FORMS, SINGLE_OPTS, check_seq, interpret
from .text import CLIError, fmt_aligned, fmt_cmp, fmt_number, fmt_pow2, fmt_row, pow2_value, read_number

# Names of the angles of the two roll-pitch-yaw conventions (docs/conventions.md).
_RPY_NAMES = {"ZYX": ("yaw", "pitch", "roll"), "xyz": ("roll", "pitch", "yaw")}
_SPLIT = re.compile(r"[,;\s]+")


# ---------------------------------------------------------------------------
# Singular cases, in words


def _angle_names(seq):
    """Names of the three angles of ``seq``: roll/pitch/yaw for the two
    roll-pitch-yaw conventions, α, β, γ otherwise."""
    return _RPY_NAMES.get(seq, ("α", "β", "γ"))


def _seq_words(seq):
    return f"{seq}, {'intrinsic' if seq.isupper() else 'extrinsic'}"


def _gimbal_note(seq, row0, sigma, degrees, digits):
    """The plain-words note of an Euler pair at gimbal lock; ``row0`` is the
    member with u3 = 0 (in degrees if ``degrees``), so its first angle is the
    determined combination u1 + σ·u3 (σ = ``sigma``, from euler_solutions)."""
    first, middle, third = _angle_names(seq)
    beta, value = row0[1], row0[0]
    combo = f"{first} {'+' if sigma > 0 else '−'} {third}"
    unit = "°" if degrees else " rad"
    return (
        f"gimbal lock in {seq} ({middle} = {fmt_number(beta, digits)}{unit}): only {combo} is determined "
        f"(= {fmt_number(value, digits)}{unit}); every {first} and {third} with that "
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


def _single_input(args):
    given = [(form, getattr(args, form.replace("-", "_"))) for form in SINGLE_OPTS]
    given = [(f, v) for f, v in given if v is not None]
    if len(given) > 1:
        raise CLIError("give exactly one input rotation; got " + " and ".join(SINGLE_OPTS[f] for f, _ in given))
    form, tokens = given[0]
    opt = SINGLE_OPTS[form]
    seq = None
    if form == "euler":
        if not tokens:
            raise CLIError(f"{opt} needs SEQ A B C, e.g. {opt} ZYX 30 20 10 --degrees")
        seq = check_seq(tokens[0], opt)
        tokens = tokens[1:]
    pieces = [p for t in tokens for p in _SPLIT.split(t.strip()) if p]
    need, what = FORMS[form].count, FORMS[form].numbers
    if len(pieces) != need:
        raise CLIError(f"{opt} needs {need} numbers ({what}); got {len(pieces)}")
    values = np.array([read_number(p, opt) for p in pieces])
    return form, seq, values


def _describe_input(form, seq, degrees):
    words = FORMS[form].words.format(seq=_seq_words(seq) if seq else "")
    if degrees and FORMS[form].angles:
        words += ", degrees"
    return words


def _validity(form, rot):
    """(valid, note, measures) for the single input row.  Each number in the
    note is the input's own (see :func:`pow2_split`); a measure that float64
    cannot hold is null in ``measures`` and written in decimal in the note."""
    info = {k: (v[0] if isinstance(v, np.ndarray) else v) for k, v in rot.info.items()}
    tol, valid, fixed = info["tol"], bool(info.get("valid", True)), bool(rot.fixed[0])
    if form == "matrix":
        orth = float(info["orthonormality_error"])
        det_m, det_e = info["det_m"], info["det_e"]
        dist_m, dist_e = info["distance_m"], info["distance_e"]
        measures = {
            "max_abs_RtR_minus_I": orth if math.isfinite(orth) else None,
            "det": pow2_value(det_m, det_e),
            "frobenius_distance": pow2_value(dist_m, dist_e),
        }
        if not fixed:
            return True, f"max |RᵀR − I| = {orth:.3g}, det = {fmt_pow2(det_m, det_e, lambda x: f'{x:.17g}')}", measures
        if not math.isfinite(orth):
            orth_text = "max |RᵀR − I| > 1.79e+308 (beyond float64's range)"
        else:
            orth_text = f"max |RᵀR − I| = {fmt_cmp(orth, '≤' if valid else '>', tol)}" + (" (--tol)" if valid else "")
        note = (
            f"{orth_text}, det = {fmt_pow2(det_m, det_e, lambda x: f'{x:.6g}')}: "
            f"using the nearest rotation, at Frobenius distance {fmt_pow2(dist_m, dist_e)}"
        )
        return valid, note, measures
    if form.startswith("quat"):
        norm = fmt_pow2(info["norm_m"], info["norm_e"])
        measures = {"norm": pow2_value(info["norm_m"], info["norm_e"])}
        if not fixed:
            return True, f"a unit quaternion, |q| = {norm}", measures
        if valid:
            note = f"a unit quaternion to within the tolerance {tol:.3g} (--tol), |q| = {norm}: normalised"
            return True, note, measures
        return False, f"not a unit quaternion, |q| = {norm}: normalised", measures
    if form == "axis-angle" and pow2_value(info["axis_norm_m"], info["axis_norm_e"]) not in (0.0, 1.0):
        length = fmt_pow2(info["axis_norm_m"], info["axis_norm_e"])
        note = f"all angles with a non-zero axis are; the axis was normalised, its length was {length}"
        return True, note, {"axis_norm": pow2_value(info["axis_norm_m"], info["axis_norm_e"])}
    what = {"axis-angle": "angles with a non-zero axis", "rotvec": "rotation vectors", "euler": "Euler angles"}
    return True, f"all finite {what[form]} are", {}


def rotation_result(R, q, rotvec, to_seq, degrees, note_digits):
    """The representations of the rotation ``R`` (its canonical quaternion
    ``q`` and rotation vector ``rotvec`` given, as the caller computed them
    from its input): the report's ``matrix``, ``quat_wxyz``, ``quat_xyzw``,
    ``axis_angle`` and ``euler`` (in ``to_seq``) entries, each inverse
    problem with both solutions and its status."""
    aa = axis_angle_solutions(R, degrees=degrees)
    eu = euler_solutions(R, to_seq, degrees=degrees)
    aa_status, eu_status = Status(int(aa.status)), Status(int(eu.status))
    eu_note = None
    if eu_status == Status.GIMBAL_LOCK:
        eu_note = _gimbal_note(to_seq, eu.angles[0], int(eu.sigma), degrees, note_digits)
    return {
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
    }


def convert_one(args):
    form, seq, values = _single_input(args)
    to_seq = check_seq(args.to_euler, "--to-euler")
    degrees, digits = args.degrees, args.digits
    rot = interpret(form, seq, values[None, :], degrees=degrees, strict=args.strict, tol=args.tol)
    if rot.bad:
        raise CLIError(f"{SINGLE_OPTS[form]}: {rot.bad[0]}")
    valid, validity_note, measures = _validity(form, rot)
    R = rot.matrix()[0]
    q = quat_from_matrix(R) if rot.kind == "matrix" else quat_canonical(rot.value[0])
    rotvec = rotvec_from_matrix(R, degrees=degrees) if rot.kind == "matrix" else rotvec_from_quat(rot.value[0], degrees=degrees)
    note_digits = None if args.json else digits  # JSON carries every digit, in its notes too
    result = {
        "input": {"form": form, **({"seq": seq} if seq else {}), "values": values.tolist(), "degrees": degrees},
        "valid_rotation": bool(valid),
        "input_check": {"note": validity_note, **measures},
        **rotation_result(R, q, rotvec, to_seq, degrees, note_digits),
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
    inp = r["input"]
    lines = [f"input: {_describe_input(inp['form'], inp.get('seq'), r['degrees'])}: "
             f"{fmt_row(inp['values'], None)}"]
    lines.append(f"valid rotation: {'yes' if r['valid_rotation'] else 'no'} ({r['input_check']['note']})")
    lines += rotation_lines(r, digits)
    if "plot" in r:
        lines.append(f"plot: {r['plot']}")
    return "\n".join(lines)


def rotation_lines(r, digits):
    """The text of :func:`rotation_result`'s entries of the report ``r``."""
    unit = "degrees" if r["degrees"] else "radians"
    lines = ["matrix R (rows; its columns are the frame's axes in the reference frame):"]
    lines += fmt_aligned(r["matrix"], digits, "  ")
    lines.append(f"quaternion (w, x, y, z): {fmt_row(r['quat_wxyz'], digits)}")
    lines.append(f"quaternion (x, y, z, w): {fmt_row(r['quat_xyzw'], digits)}")
    aa = r["axis_angle"]
    lines.append(f"axis-angle (angle, {unit} | axis), both solutions [{aa['status']}]:")
    lines += fmt_aligned([[s["angle"], *s["axis"]] for s in aa["solutions"]], digits, "  ")
    if aa["note"]:
        lines += _wrapped("note: " + aa["note"])
    lines.append(f"rotation vector ({unit}): {fmt_row(r['rotvec'], digits)}")
    eu = r["euler"]
    names = " | ".join(_angle_names(eu["seq"]))
    lines.append(f"Euler {_seq_words(eu['seq'])} ({names}, {unit}), both branches [{eu['status']}]:")
    lines += fmt_aligned(eu["solutions"], digits, "  ")
    if eu["note"]:
        lines += _wrapped("note: " + eu["note"])
    return lines


def _wrapped(text):
    """A note as lines: one clause (up to "; ") per line."""
    parts = text.split("; ")
    return ["  " + p + ";" if i == 0 else "    " + p + ";" for i, p in enumerate(parts[:-1])] + [
        ("  " if len(parts) == 1 else "    ") + parts[-1]
    ]


def _save_plot(path, R, *, degrees):
    try:
        from .. import plot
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

