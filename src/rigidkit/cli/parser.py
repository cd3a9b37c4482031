"""The parser of the ``rigidkit`` command line and its entry point, :func:`main`."""

from __future__ import annotations

import argparse
import os
import re
import sys

import numpy as np

from .. import __version__, rotation_tolerance
from .batch import MAX_LINE, convert_batch
from .frames import frames_command
from .forms import SINGLE_OPTS, form_names
from .report import convert_one
from .text import CLIError, PROG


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
# The command line


_MAIN_EPILOG = """\
Angles are in radians unless --degrees is given.

examples:
  rigidkit convert --euler ZYX 30 90 10 --degrees      one rotation, in every representation
  rigidkit convert --quat-wxyz 0.5 0.5 0.5 0.5 --json  the same report as one JSON object
  rigidkit convert --matrix 0 -1 0 1 0 0 0 0 1         9 numbers, row-major
  rigidkit convert --from quat-wxyz --to euler:ZYX --degrees quats.csv -o angles.csv
                                                       a file of rotations, one per line
  rigidkit frames panda.urdf --joint panda_joint2=45 --degrees --to panda_hand
                                                       a link's pose for joint values (URDF)
  rigidkit frames panda.urdf --tree                    the robot's links and joints

Run 'rigidkit convert --help' and 'rigidkit frames --help' for every option.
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
    many.add_argument("--from", dest="from_", metavar="FORM", help=f"input form: {', '.join(form_names())}")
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
    _add_frames(sub)
    return parser


_FRAMES_EPILOG = """\
Joint values: revolute and continuous joints an angle (radians, or degrees with
--degrees), prismatic joints a distance (the URDF's unit, metres), planar
joints X,Y,THETA, floating joints X,Y,Z,W,QX,QY,QZ (the quaternion scalar
first).  Joints not given are at home: 0, or the nearest limit where 0 is
outside the joint's limits (floating: the identity).  Mimic joints follow
their drivers.  A value outside the joint's <limit> is an error unless
--limits ignore.  Needs yourdfpy: pip install ".[urdf]" in a clone.

The pose printed is T_from_to: the orientation and origin of --to's frame in
--from's frame (p_from = T p_to), with the rotation in every representation of
'rigidkit convert'.

Exit status: 0 on success, 2 for an unusable file, link, joint value or option
(one line on stderr).
"""


def _add_frames(sub):
    f = sub.add_parser(
        "frames",
        help="the pose of a URDF robot's link relative to another, or its kinematic tree",
        description="Forward kinematics of a URDF robot: the pose of link --to relative to link --from for the "
        "joint values given, in every representation; or --tree, the links and joints.",
        epilog=_FRAMES_EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    f.add_argument("urdf", metavar="ROBOT.urdf", help="the URDF file")
    f.add_argument("--joint", action="append", metavar="NAME=VALUE", help="a joint value (repeat for each joint)")
    f.add_argument("--from", dest="from_", metavar="LINK", help="the reference link (default: the root link)")
    f.add_argument("--to", metavar="LINK", help="the link whose pose to print")
    f.add_argument("--tree", action="store_true", help="print the kinematic tree (links, joints, types, axes, limits)")
    f.add_argument("--degrees", action="store_true", help="angles in (joint values, limits) and out in degrees")
    f.add_argument(
        "--limits", choices=("raise", "ignore"), default="raise",
        help="a joint value outside its limits is an error (raise, the default) or used as given (ignore)",
    )
    f.add_argument("--to-euler", default="ZYX", metavar="SEQ", help="Euler sequence of the output (default ZYX)")
    f.add_argument("--json", action="store_true", help="print one JSON object (numbers at full precision)")
    f.add_argument(
        "--digits", type=int, metavar="N", help="show N significant digits (default: full precision; not with --json)"
    )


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
        if args.command == "frames":
            frames_command(args)
            return 0
        if args.digits is not None and not 1 <= args.digits <= 17:
            raise CLIError("--digits must be between 1 and 17")
        if args.digits is not None and args.json:
            raise CLIError("--digits is for the text report: --json always carries every digit")
        if not 0 < args.tol < 1:  # also refuses nan
            raise CLIError(f"--tol must be a number between 0 and 1 (exclusive); got {args.tol!r}")
        singles = [o for f, o in SINGLE_OPTS.items() if getattr(args, f.replace("-", "_")) is not None]
        if args.from_ is not None:
            if singles:
                raise CLIError(f"{singles[0]} gives one rotation; --from converts a file: use one or the other")
            if args.json or args.plot:
                raise CLIError(f"{'--json' if args.json else '--plot'} is for one rotation, not with --from")
            convert_batch(args)
        else:
            if args.to is not None or args.file is not None or args.output is not None or args.header:
                raise CLIError("--to, FILE, -o and --header convert a file and need --from")
            if args.on_error != "fail":
                raise CLIError("--on-error is for a file of rotations (--from), not one rotation")
            if not singles:
                raise CLIError("give one rotation (--matrix, --quat-wxyz, --quat-xyzw, --axis-angle, --rotvec, "
                               "--euler) or a file with --from FORM --to FORM")
            convert_one(args)
    except CLIError as err:
        sys.stderr.write(f"{PROG}: error: {err}\n")
        return 2
    except BrokenPipeError:  # piped into e.g. head, which stopped reading: not an error
        # Python flushes stdout again at exit; point it at /dev/null so that says nothing.
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    return 0
