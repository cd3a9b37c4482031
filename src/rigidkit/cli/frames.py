"""``rigidkit frames``: the pose of one link of a URDF robot relative to
another, for joint values given on the command line, in every
representation ``rigidkit convert`` prints (its report code); or, with
``--tree``, the robot's kinematic tree.  The library computes
(:meth:`rigidkit.FrameGraph.from_urdf`, ``set_joints``, ``get``); this
module reads the options and formats."""

from __future__ import annotations

import json
import math
import re
import sys

from .. import FrameGraph, FrameGraphError, quat_from_matrix, rotvec_from_matrix
from ..urdf import JointLimitError, did_you_mean
from .forms import check_seq
from .report import rotation_lines, rotation_result
from .text import CLIError, fmt_aligned, fmt_number, fmt_row, read_number

_SPLIT = re.compile(r"[,;\s]+")
# What a value of each joint type is, for the help and the errors.
_VALUE_WORDS = {
    "revolute": "an angle",
    "continuous": "an angle",
    "prismatic": "a distance",
    "planar": "3 numbers X,Y,THETA",
    "floating": "7 numbers X,Y,Z,W,QX,QY,QZ (position, then the quaternion scalar first)",
}


def _load(path):
    try:
        return FrameGraph.from_urdf(path)
    except ImportError as err:
        raise CLIError(str(err)) from None
    except (ValueError, OSError) as err:
        raise CLIError(str(err).removeprefix("FrameGraph.from_urdf: ")) from None


def _joint_values(g, tokens):
    """``{name: float or list}`` from the ``--joint NAME=VALUE`` tokens."""
    values = {}
    joints = g.joints
    for tok in tokens:
        name, eq, text = tok.partition("=")
        name = name.strip()
        if not eq or not name:
            raise CLIError(f"--joint takes NAME=VALUE; got {tok!r}")
        if name in values:
            raise CLIError(f"--joint {name} is given twice")
        j = joints.get(name)
        if j is None:
            hint = did_you_mean(name, list(joints))
            raise CLIError(f"--joint {name}: the robot has no joint {name!r}{hint} ('--tree' lists them)")
        if j.type == "fixed":
            raise CLIError(f"--joint {name}: {name!r} is a fixed joint: it takes no value")
        if j.mimic is not None:
            raise CLIError(f"--joint {name}: {name!r} mimics {j.mimic.joint!r}: give {j.mimic.joint!r} instead")
        pieces = [p for p in _SPLIT.split(text.strip()) if p]
        nums = [read_number(p, f"--joint {name}") for p in pieces]
        width = g.joint_slices[name].stop - g.joint_slices[name].start
        if len(nums) != width:
            raise CLIError(f"--joint {name}: a {j.type} joint takes {_VALUE_WORDS[j.type]}; got {len(nums)} numbers")
        values[name] = nums[0] if width == 1 else nums
    return values


def _unit(j, degrees):
    return ("°" if degrees else " rad") if j.type in ("revolute", "continuous") else ""


def _tree(g, args):
    joints = g.joints
    by_child = {j.child: j for j in joints.values()}
    children = {link: [] for link in g.links}
    for j in joints.values():  # file order
        children[j.parent].append(j.child)
    name = g.robot_name
    if args.json:
        out = {
            "robot": name,
            "root": g.root_link,
            "links": g.links,
            "joint_names": g.joint_names,
            "joints": [
                {
                    "name": j.name,
                    "type": j.type,
                    "parent": j.parent,
                    "child": j.child,
                    "origin": j.origin.tolist(),
                    "axis": None if j.axis is None else j.axis.tolist(),
                    "limits": None if j.limits is None else list(j.limits),
                    "mimic": None if j.mimic is None or j.type == "fixed" else j.mimic._asdict(),
                }
                for j in joints.values()
            ],
        }
        sys.stdout.write(json.dumps(out, ensure_ascii=False, allow_nan=False) + "\n")
        return
    counts = {}
    for j in joints.values():
        counts[j.type] = counts.get(j.type, 0) + 1
    kinds = ", ".join(f"{n} {t}" for t, n in counts.items())
    lines = [f"robot {name!r}: {len(g.links)} links, {len(joints)} joints ({kinds}); "
             f"{len(g.joint_names)} that --joint sets (the others fixed or mimic)"]

    def describe(j):
        words = [j.type]
        if j.axis is not None:
            words.append(f"axis ({', '.join(fmt_number(a, args.digits) for a in j.axis)})")
        if j.limits is not None:
            lo, hi = j.limits
            unit = "m" if j.type == "prismatic" else "rad"
            if args.degrees and j.type == "revolute":
                lo, hi, unit = math.degrees(lo), math.degrees(hi), "°"
            words.append(f"limits [{fmt_number(lo, args.digits)}, {fmt_number(hi, args.digits)}] {unit}")
        if j.mimic is not None and j.type != "fixed":
            m = j.mimic
            words.append(f"mimics {m.joint} (× {fmt_number(m.multiplier, None)} + {fmt_number(m.offset, None)})")
        return f"{j.name}: " + ", ".join(words)

    def show(link, prefix, last, top):
        if top:
            lines.append(link)
            inner = ""
        else:
            lines.append(f"{prefix}{'└── ' if last else '├── '}{link}  [{describe(by_child[link])}]")
            inner = prefix + ("    " if last else "│   ")
        kids = children[link]
        for i, c in enumerate(kids):
            show(c, inner, i == len(kids) - 1, False)

    show(g.root_link, "", True, True)
    sys.stdout.write("\n".join(lines) + "\n")


def frames_command(args):
    if args.digits is not None and not 1 <= args.digits <= 17:
        raise CLIError("--digits must be between 1 and 17")
    if args.digits is not None and args.json:
        raise CLIError("--digits is for the text report: --json always carries every digit")
    to_seq = check_seq(args.to_euler, "--to-euler")
    g = _load(args.urdf)
    if args.tree:
        if args.joint or args.from_ is not None or args.to is not None:
            raise CLIError("--tree prints the kinematic tree; --joint, --from and --to compute a pose: use one or "
                           "the other")
        _tree(g, args)
        return
    if args.to is None:
        raise CLIError("give --to LINK (and --from LINK, default the root link) for a pose, or --tree")
    values = _joint_values(g, args.joint or [])
    frm = g.root_link if args.from_ is None else args.from_
    for opt, link in (("--from", frm), ("--to", args.to)):
        if link not in g.links:
            try:
                g.link_poses(root=link)
            except FrameGraphError as err:
                raise CLIError(f"{opt}: {str(err).removeprefix('link_poses: ')}") from None
    try:
        g.set_joints(values, limits=args.limits, degrees=args.degrees)
    except JointLimitError as err:
        raise CLIError(f"--joint {err.joint}: {err.describe()} (--limits ignore uses it as given)") from None
    except ValueError as err:
        raise CLIError(f"--joint: {str(err).removeprefix('set_joints: ')}") from None
    T = g.get(frm, args.to).as_matrix()
    R, p = T[:3, :3], T[:3, 3]
    degrees = args.degrees
    q = quat_from_matrix(R)
    rotvec = rotvec_from_matrix(R, degrees=degrees)
    joints = g.joints
    used = g.joint_values()  # what the pose was computed from (home values included)
    shown = {}
    for n in g.joint_names:
        if n in values:
            shown[n] = values[n]
        elif joints[n].type == "floating":  # the home pose as the 7 numbers a user gives
            shown[n] = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0]
        else:
            shown[n] = used[n].tolist()
    result = {
        "robot": g.robot_name,
        "from": frm,
        "to": args.to,
        "joints": shown,
        "joints_given": list(values),
        "limits": args.limits,
        "translation": p.tolist(),
        "transform": T.tolist(),
        **rotation_result(R, q, rotvec, to_seq, degrees, None if args.json else args.digits),
        "degrees": degrees,
    }
    if args.json:
        sys.stdout.write(json.dumps(result, ensure_ascii=False, allow_nan=False) + "\n")
        return
    digits = args.digits
    lines = [f"robot {g.robot_name!r}: the pose of {args.to!r} relative to {frm!r}"]
    parts = []
    for n, v in shown.items():
        unit = _unit(joints[n], degrees)
        text = fmt_number(v, None) if not isinstance(v, list) else "(" + ", ".join(fmt_number(x, None) for x in v) + ")"
        parts.append(f"{n} = {text}{unit}{'' if n in values else ' (home)'}")
    if parts:
        lines.append("joints: " + "; ".join(parts))
    mimics = [j for j in joints.values() if j.mimic is not None and j.type != "fixed"]
    if mimics:
        lines.append("mimic joints (offsets in the URDF's rad or m): " + "; ".join(
            f"{j.name} = {fmt_number(j.mimic.multiplier, None)} × {j.mimic.joint} + {fmt_number(j.mimic.offset, None)}"
            for j in mimics))
    lines.append(f"translation (the origin of {args.to!r} in {frm!r}): {fmt_row(p, digits)}")
    lines.append("transform T (rows):")
    lines += fmt_aligned(T.tolist(), digits, "  ")
    lines += rotation_lines(result, digits)
    sys.stdout.write("\n".join(lines) + "\n")
