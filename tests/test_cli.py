"""The command line, through a real subprocess (``python -m rigidkit``), as a user runs it."""

from __future__ import annotations

import importlib.metadata
import io
from decimal import Decimal
from fractions import Fraction
import itertools
import json
import math
import pathlib
import re
import shlex
import subprocess
import sys

import numpy as np
import pytest

import rigidkit as rk
from rigidkit import cli


def run(*args, stdin=None):
    """``python -m rigidkit *args``: (exit status, stdout, stderr)."""
    proc = subprocess.run(
        [sys.executable, "-m", "rigidkit", *args], input=stdin, capture_output=True, text=True, timeout=120
    )
    return proc.returncode, proc.stdout, proc.stderr


def convert_json(*args):
    rc, out, err = run("convert", *args, "--json")
    assert rc == 0, err
    assert err == ""
    return json.loads(out)


# Each input form, with the matrix rigidkit computes in-process for it: the CLI
# must give exactly the same numbers (JSON carries repr digits, which read back exactly).
S = math.sqrt(0.5)
FORMS = [
    (["--matrix", *map(repr, rk.rotz(0.3).ravel().tolist())], rk.rotz(0.3), None),
    (["--quat-wxyz", "0.5", "0.5", "0.5", "0.5"], None, [0.5, 0.5, 0.5, 0.5]),
    (["--quat-xyzw", "0", "0", repr(-S), repr(-S)], None, [-S, 0.0, 0.0, -S]),
    (["--axis-angle", "0.7", "1", "2", "3"], rk.matrix_from_axis_angle(0.7, [1.0, 2.0, 3.0]), None),
    (["--rotvec", "0.1", "-0.2", "0.3"], rk.matrix_from_rotvec([0.1, -0.2, 0.3]), None),
    (
        ["--euler", "xyz", "10", "-20", "30", "--degrees"],
        rk.matrix_from_euler([10.0, -20.0, 30.0], "xyz", degrees=True),
        None,
    ),
]


@pytest.mark.parametrize(("args", "R", "q_in"), FORMS, ids=lambda a: a[0] if isinstance(a, list) else "")
def test_each_input_form_gives_every_representation_at_full_precision(args, R, q_in):
    r = convert_json(*args)
    assert r["valid_rotation"] is True
    degrees = "--degrees" in args
    # exact equality with the same calls in-process: the numbers round-trip
    # through the JSON text; in degrees the CLI prints the library's
    # degrees=True answers (exact degree reduction), not np.degrees of radians
    if q_in is None:
        q, rotvec = rk.quat_from_matrix(R), rk.rotvec_from_matrix(R, degrees=degrees)
    else:  # a quaternion is converted as given, not through its matrix
        R, q, rotvec = rk.matrix_from_quat(q_in), rk.quat_canonical(q_in), rk.rotvec_from_quat(q_in, degrees=degrees)
    assert np.array_equal(r["matrix"], R)
    assert np.array_equal(r["quat_wxyz"], q) and np.array_equal(r["quat_xyzw"], q[[1, 2, 3, 0]])
    assert q[0] >= 0  # canonical, whatever the sign given
    aa = rk.axis_angle_solutions(R, degrees=degrees)
    assert r["axis_angle"]["status"] == rk.Status(aa.status).name
    assert [s["angle"] for s in r["axis_angle"]["solutions"]] == aa.angle.tolist()
    assert [s["axis"] for s in r["axis_angle"]["solutions"]] == aa.axis.tolist()
    assert np.array_equal(r["rotvec"], rotvec)
    eu = rk.euler_solutions(R, "ZYX", degrees=degrees)
    assert r["euler"]["seq"] == "ZYX" and r["euler"]["status"] == "REGULAR" and r["euler"]["note"] is None
    assert np.array_equal(r["euler"]["solutions"], eu.angles)
    for row in r["euler"]["solutions"]:  # each branch rebuilds R
        # each of R(angles) and R within 4 eps of the exact matrix (test_euler)
        assert np.allclose(rk.matrix_from_euler(row, "ZYX", degrees=degrees), R, atol=8 * np.finfo(float).eps, rtol=0)


def test_json_numbers_are_repr_digits():
    # "-2e-3": a negative number in exponent notation is a value, not an option
    rc, out, err = run("convert", "--rotvec", "0.1", "-2e-3", "0.3", "--json")
    assert rc == 0, err
    r = json.loads(out)
    v = rk.rotvec_from_matrix(rk.matrix_from_rotvec([0.1, -2e-3, 0.3]))
    assert r["rotvec"] == v.tolist()
    for x in v:
        assert repr(float(x)) in out and float(repr(float(x))) == x


def test_gimbal_lock_and_half_turn_in_words():
    rc, out, err = run("convert", "--euler", "ZYX", "30", "90", "10", "--degrees")
    assert rc == 0 and err == ""
    assert "[GIMBAL_LOCK]" in out
    assert "gimbal lock in ZYX (pitch = 90.0°): only yaw − roll is determined" in out
    rc, out, err = run(
        "convert", "--axis-angle", "180", "0", "0", "2", "--degrees", "--to-euler", "zxz", "--digits", "6"
    )
    assert rc == 0 and err == ""
    assert "[HALF_TURN]" in out and "half turn (θ = π)" in out
    assert "the axis was normalised, its length was 2.0" in out
    # zxz (extrinsic) of a half turn about z: β = 0, where only α + γ is determined
    assert "gimbal lock in zxz (β = 0°): only α + γ is determined (= 180°)" in out
    assert "   180   0   0   1" in out  # 6 significant digits: the exact half turn prints as 180


def test_not_a_rotation_is_reported_and_projected_or_rejected():
    r = convert_json("--matrix", "1", "0.01", "0", "0", "1", "0", "0", "0", "1")
    M = np.array([[1, 0.01, 0], [0, 1, 0], [0, 0, 1.0]])
    R, d = rk.project_to_rotation(M, return_distance=True)
    assert r["valid_rotation"] is False
    assert np.array_equal(r["matrix"], R) and r["input_check"]["frobenius_distance"] == float(d)
    # the largest entry of MᵀM − I is the 0.01 off the diagonal, a product by 1
    # and a sum with 0, so exact up to the one rounding of 0.01 itself
    assert r["input_check"]["max_abs_RtR_minus_I"] == np.abs(M.T @ M - np.eye(3)).max() == 0.01
    assert "nearest rotation" in r["input_check"]["note"]
    r = convert_json("--quat-wxyz", "2", "0", "0", "0")
    assert r["valid_rotation"] is False and r["input_check"]["norm"] == 2.0 and r["quat_wxyz"] == [1.0, 0.0, 0.0, 0.0]


BAD = [
    (["--matrix", "1", "2", "3"], "needs 9 numbers"),
    (["--quat-wxyz", "0", "0", "0", "0"], "zero quaternion"),
    (["--quat-xyzw", "nan", "0", "0", "1"], "not a finite number"),
    (["--rotvec", "1", "x", "3"], "'x' is not a number"),
    (["--euler", "ABC", "1", "2", "3"], "unknown Euler sequence 'ABC'"),
    (["--rotvec", "1", "2", "3", "--to-euler", "xxy"], "unknown Euler sequence 'xxy'"),
    (["--axis-angle", "1", "0", "0", "0"], "the axis is the zero vector"),
    (["--matrix", "1", "0", "0", "0", "1", "0", "0", "0", "-1", "--strict"], "a reflection"),
    (["--quat-wxyz", "2", "0", "0", "0", "--strict"], "not a unit quaternion"),
    (["--rotvec", "1", "2", "3", "--quat-wxyz", "1", "0", "0", "0"], "exactly one"),
    (["--bogus"], "unrecognized arguments"),  # argparse's own errors: one line as well
    (["--euler"], "expected at least one argument"),
    ([], "give one rotation"),
    (["--from", "quat", "--to", "matrix"], "unknown representation 'quat'"),
    # JSON carries every digit: --digits with it is refused, not ignored (issue 10, item 11)
    (["--rotvec", "0.1", "0", "0", "--json", "--digits", "3"], "--digits is for the text report"),
    (["--rotvec", "0.1", "0", "0", "--tol", "0"], "--tol must be a number between 0 and 1"),
    (["--rotvec", "0.1", "0", "0", "--tol", "nan"], "--tol must be a number between 0 and 1"),
    (["--rotvec", "0.1", "0", "0", "--header"], "need --from"),
    (["--rotvec", "0.1", "0", "0", "--on-error", "nan"], "--on-error is for a file"),
    # a reflection is not a rotation, --strict or not (issue 10, item 2)
    (["--matrix", "1", "0", "0", "0", "1", "0", "0", "0", "-1"], "det = -1 (a reflection: rotations have det = +1)"),
    (["--matrix", "-1", "0", "0", "0", "-1", "0", "0", "0", "-1"], "det = -1 (a reflection"),
    (["--rotvec", "\u22121", "0", "0x"], "'0x' is not a number"),
    (["--rotvec", "\u20131", "0", "0"], "use an ASCII minus"),
]


@pytest.mark.parametrize(("args", "words"), BAD, ids=lambda a: " ".join(a) if isinstance(a, list) else "")
def test_bad_input_is_one_line_and_status_2(args, words):
    rc, out, err = run("convert", *args)
    assert rc == 2
    assert out == ""
    assert "Traceback" not in err
    assert err.count("\n") == 1 and err.startswith("rigidkit: error: "), err
    assert words in err


BATCH = """\
# w x y z
1 0 0 0
0.5 0.5 0.5 0.5

1 2 3
0 0 0 0
0.7071067811865476 0 0.7071067811865476 0
oops 0 0 1
"""


def test_batch_file_with_bad_rows_fail_and_skip(tmp_path):
    path = tmp_path / "q.txt"
    path.write_text(BATCH)
    rc, out, err = run("convert", "--from", "quat-wxyz", "--to", "euler:ZYX", str(path))
    assert rc == 2 and out == ""  # fail (the default): nothing written
    assert "Traceback" not in err
    lines = err.splitlines()
    assert lines == [
        f"rigidkit: error: {path}:5: expected 4 numbers, got 3",
        f"rigidkit: error: {path}:6: the zero quaternion is not a rotation",
        f"rigidkit: error: {path}:8: 'oops' is not a number",
    ]

    out_path = tmp_path / "out.txt"
    rc, out, err = run(
        "convert", "--from", "quat-wxyz", "--to", "euler:ZYX", str(path), "--on-error", "skip", "-o", str(out_path)
    )
    assert rc == 0 and out == ""
    q = np.array([[1, 0, 0, 0], [0.5, 0.5, 0.5, 0.5], [0.7071067811865476, 0, 0.7071067811865476, 0]])
    written = [[float(x) for x in line.split()] for line in out_path.read_text().splitlines()]
    assert written == rk.euler_from_quat(q, "ZYX").tolist()  # one vectorised call, the same numbers
    assert f"rigidkit: warning: {path}:5: expected 4 numbers, got 3 (skipped)" in err
    assert f"{path}:6" in err and f"{path}:8" in err
    assert f"1 row at gimbal lock in ZYX (first at {path}:7)" in err
    assert err.splitlines()[-1] == "rigidkit: skipped 3 of 6 rows"


def test_batch_stdin_csv_and_projection_notes():
    M = np.stack([rk.rotx(0.2), rk.roty(-1.0), np.array([[1, 0.001, 0], [0, 1, 0], [0, 0, 1.0]])])
    text = "\n".join(",".join(map(repr, m.ravel().tolist())) for m in M) + "\n"
    rc, out, err = run("convert", "--from", "matrix", "--to", "quat-xyzw", stdin=text)
    assert rc == 0
    R = M.copy()
    R[2] = rk.project_to_rotation(M[2])
    expected = rk.quat_from_matrix(R)[:, [1, 2, 3, 0]]
    assert [[float(x) for x in line.split(",")] for line in out.splitlines()] == expected.tolist()  # CSV in, CSV out
    assert "1 row not a rotation matrix" in err and "(first at <stdin>:3)" in err and "nearest rotation" in err
    rc, out, err = run("convert", "--from", "matrix", "--to", "quat-xyzw", "--strict", "-", stdin=text)
    assert rc == 2 and out == "" and "<stdin>:3: not a rotation matrix" in err and "Traceback" not in err

    rc, out, err = run("convert", "--from", "euler:ZYX", "--to", "axis-angle", "--degrees", "--digits", "6",
                       stdin="0 0 0\n180 0 0\n30 20 10\n")
    assert rc == 0
    assert out.splitlines()[:2] == ["0 0 0 0", "180 0 0 1"]
    assert "1 row at the identity (θ = 0) (first at <stdin>:1)" in err
    assert "1 row at a half turn (θ = π) (first at <stdin>:2)" in err


# Without a subprocess: the wording rule, checked against the maths for every sequence.


@pytest.mark.parametrize("seq", ["".join(a).upper() for a in itertools.product("xyz", repeat=3)
                                 if a[0] != a[1] and a[1] != a[2]] + ["".join(a) for a in itertools.product(
                                     "xyz", repeat=3) if a[0] != a[1] and a[1] != a[2]])
def test_gimbal_lock_combination_is_the_determined_one(seq):
    proper = seq[0].lower() == seq[2].lower()
    for beta in (0.0, np.pi) if proper else (np.pi / 2, -np.pi / 2):
        R = rk.matrix_from_euler([0.4, beta, 0.1], seq)
        sigma = int(rk.euler_solutions(R, seq).sigma)  # the σ the note quotes (EulerSolutions.sigma)
        # moving u1 by t and u3 by −σ t keeps u1 + σ u3, and the rotation: each
        # matrix is within 4 eps of the exact one (test_euler), so the same
        # rotation twice agrees to 8 eps (measured: 0.75), and the other sign
        # turns R by 0.6 rad about the lock axis, which moves entries by 0.4 or more
        eps = float(np.finfo(np.float64).eps)
        same = rk.matrix_from_euler([0.7, beta, 0.1 - sigma * 0.3], seq)
        other = rk.matrix_from_euler([0.7, beta, 0.1 + sigma * 0.3], seq)
        assert np.abs(same - R).max() <= 8 * eps and np.abs(other - R).max() > 0.1
        sol = rk.euler_solutions(R, seq)
        assert rk.Status(sol.status) == rk.Status.GIMBAL_LOCK
        # the note quotes row 0's first angle: the determined combination, to
        # the 8 eps of R times the lock's condition number 1 (measured: exact)
        assert abs(sol.angles[0, 0] - (0.4 + sigma * 0.1)) <= 8 * eps
    assert int(rk.euler_solutions(rk.roty(np.pi / 2), "ZYX").sigma) == -1  # "only yaw − roll", as the docs say


class _Terminal(io.StringIO):
    def isatty(self):
        return True


def test_progress_only_on_a_terminal(monkeypatch):
    t = [0.0]
    monkeypatch.setattr(cli.batch.time, "monotonic", lambda: t[0])
    quiet = cli.batch._Progress(io.StringIO())
    tty = cli.batch._Progress(_Terminal())
    for p in (quiet, tty):
        p.update("reading", 10, 100)  # too soon: nothing yet
    assert tty.stream.getvalue() == ""
    t[0] = 1.0
    for p in (quiet, tty):
        p.update("reading", 50, 100)
        p.done()
    assert quiet.stream.getvalue() == ""
    assert "reading [" in tty.stream.getvalue() and "50.0%" in tty.stream.getvalue()
    assert tty.stream.getvalue().endswith("\r\033[K")


def test_readme_main_command_prints_what_the_readme_shows():
    text = (pathlib.Path(__file__).resolve().parents[1] / "README.md").read_text()
    m = re.search(r"```bash\npip install \. && rigidkit (convert [^\n]*)\n```\n(.*?)```console\n(.*?)```", text, re.S)
    assert m, "README's main command is a rigidkit convert call followed by its output"
    rc, out, err = run(*shlex.split(m.group(1)))
    assert rc == 0 and err == ""
    assert out == m.group(3)


# ---------------------------------------------------------------------------
# In-process runs, for the large tables (a subprocess per case would take minutes).


def main_in_process(monkeypatch, capsys, *args, stdin=""):
    """``cli.main(args)`` with ``stdin``: (exit status, stdout, stderr).  An
    exception other than SystemExit escapes and fails the test, as would a
    warning (pytest turns warnings into errors)."""
    monkeypatch.setattr(sys, "stdin", io.StringIO(stdin))
    try:
        rc = cli.main(list(args))
    except SystemExit as exc:
        rc = exc.code
    out, err = capsys.readouterr()
    return rc, out, err


# issue 10, item 14: extreme values through every input form, in every mode.
EXTREME = [
    "1.7976931348623157e308", "-1e308", "1e300", "1e200", "1e154", "1e-154", "1e-300",
    "2.2250738585072014e-308", "1e-308", "5e-324", "-5e-324", "0", "-0", "nan", "inf", "-inf",
]
INPUT_FORMS = {"matrix": 9, "quat-wxyz": 4, "quat-xyzw": 4, "axis-angle": 4, "rotvec": 3, "euler:ZYX": 3,
               "euler:xzx": 3}


def extreme_rows(n):
    for x in EXTREME:
        neg = x[1:] if x.startswith("-") else "-" + x
        yield [x] * n
        yield [x if k % 2 == 0 else neg for k in range(n)]
        yield [x, "1"] + ["0"] * (n - 2)
        yield ["1", x] + ["0"] * (n - 2)
        yield [x if sign > 0 else neg for sign in (1, 1, 1, -1, 1, 1, 1, 1, -1)[:n]]  # the issue's matrix


@pytest.mark.parametrize("form", list(INPUT_FORMS))
def test_extreme_inputs_never_crash(monkeypatch, capsys, form):
    n = INPUT_FORMS[form]
    name, _, seq = form.partition(":")
    rows = list(extreme_rows(n))
    for row in rows:
        single = ["convert", f"--{name}", *([seq] if seq else []), *row]
        for mode in ([], ["--json"], ["--strict"], ["--degrees", "--digits", "3"], ["--to-euler", "zyz"]):
            rc, out, err = main_in_process(monkeypatch, capsys, *single, *mode)
            assert rc in (0, 2), (single, mode, err)
            assert (rc == 0) == (out != ""), (single, mode, err)
            if rc == 0:
                assert "nan" not in out.lower(), (single, mode, out)
    rows.append(list(cli.forms.IDENTITY[name] if name != "euler" else (0.0, 0.0, 0.0)))  # one good row at least
    text = "".join(" ".join(map(str, r)) + "\n" for r in rows)
    for to in ("matrix", "quat-xyzw", "axis-angle", "rotvec", "euler:YXY"):
        for mode in (["--on-error", "skip"], ["--on-error", "nan"], ["--strict", "--on-error", "nan"], [],
                     ["--degrees", "--digits", "3", "--on-error", "nan"]):
            rc, out, err = main_in_process(monkeypatch, capsys, "convert", "--from", form, "--to", to, *mode,
                                           stdin=text)
            assert rc in (0, 2), (form, to, mode, err)
            if "nan" in mode:  # aligned: one output row per input row
                assert rc == 0 and len(out.splitlines()) == len(rows), (form, to, mode, err)


def test_the_issue_matrix_of_1e200_is_a_reflection_not_a_traceback(tmp_path):
    M = ["1e200", "1e200", "1e200", "-1e200", "1e200", "1e200", "1e200", "1e200", "-1e200"]
    # det = 1e600 · det([[1, 1, 1], [-1, 1, 1], [1, 1, -1]]) = -4e600, beyond float64's range
    for extra in ([], ["--json"], ["--strict"]):
        rc, out, err = run("convert", "--matrix", *M, *extra)
        assert (rc, out) == (2, "") and "Traceback" not in err
        assert err == "rigidkit: error: --matrix: not a rotation matrix: det = -4e+600 (a reflection: rotations have " \
                      "det = +1)\n"
    path = tmp_path / "m.txt"
    path.write_text(" ".join(M) + "\n" + " ".join(map(repr, rk.rotx(0.5).ravel().tolist())) + "\n")
    rc, out, err = run("convert", "--from", "matrix", "--to", "quat-wxyz", str(path))
    assert (rc, out) == (2, "") and "Traceback" not in err
    assert err == f"rigidkit: error: {path}:1: not a rotation matrix: det = -4e+600 (a reflection: rotations have " \
                  "det = +1)\n"
    rc, out, err = run("convert", "--from", "matrix", "--to", "quat-wxyz", str(path), "--on-error", "nan")
    assert rc == 0 and "Traceback" not in err
    assert out.splitlines() == ["nan nan nan nan", " ".join(map(repr, rk.quat_from_matrix(rk.rotx(0.5)).tolist()))]
    # 1e200·I is not a rotation, but it is no reflection: its nearest rotation is I, at distance √3·(1e200 − 1)
    r = convert_json("--matrix", "1e200", "0", "0", "0", "1e200", "0", "0", "0", "1e200")
    assert r["valid_rotation"] is False and r["matrix"] == np.eye(3).tolist()
    assert r["input_check"]["det"] is None and r["input_check"]["max_abs_RtR_minus_I"] is None  # beyond float64
    assert r["input_check"]["note"].startswith("max |RᵀR − I| > 1.79e+308 (beyond float64's range), det = 1e+600:")
    assert r["input_check"]["frobenius_distance"] == math.sqrt(3) * 1e200


def test_reflections_are_refused_in_batch_mode(tmp_path):
    text = "1 0 0 0 1 0 0 0 1\n1 0 0 0 1 0 0 0 -1\n"
    rc, out, err = run("convert", "--from", "matrix", "--to", "quat-wxyz", stdin=text)
    assert (rc, out) == (2, "")
    assert err == "rigidkit: error: <stdin>:2: not a rotation matrix: det = -1 (a reflection: rotations have " \
                  "det = +1)\n"
    rc, out, err = run("convert", "--from", "matrix", "--to", "quat-wxyz", "--on-error", "skip", stdin=text)
    assert rc == 0 and out == "1.0 0.0 0.0 0.0\n"
    assert "<stdin>:2: not a rotation matrix: det = -1 (a reflection: rotations have det = +1) (skipped)" in err
    assert "nearest rotation" not in err


# issue 10, item 11: batch rows stay aligned, headers, --tol, all-bad input.


def test_on_error_nan_keeps_output_row_n_on_input_row_n(tmp_path):
    path = tmp_path / "q.csv"
    path.write_text("# w,x,y,z\n1,0,0,0\n0,0,0,0\n\n0.5,0.5,0.5,0.5\n1,2\n0,1,0,0\n")
    rc, out, err = run("convert", "--from", "quat-wxyz", "--to", "rotvec", str(path), "--on-error", "nan")
    assert rc == 0
    good = rk.rotvec_from_quat(np.array([[1, 0, 0, 0], [0.5, 0.5, 0.5, 0.5], [0, 1, 0, 0.0]]))
    lines = out.splitlines()
    assert len(lines) == 5  # one per data row of the input
    assert lines[1] == lines[3] == "nan,nan,nan"
    assert [[float(x) for x in lines[k].split(",")] for k in (0, 2, 4)] == good.tolist()
    assert f"rigidkit: warning: {path}:3: the zero quaternion is not a rotation (written as a row of nan)" in err
    assert f"rigidkit: warning: {path}:6: expected 4 numbers, got 2 (written as a row of nan)" in err
    assert err.splitlines()[-1] == "rigidkit: wrote 2 of 5 rows as nan"


def test_all_bad_rows_under_skip_or_nan_exit_non_zero():
    for mode in ("skip", "nan"):
        rc, out, err = run("convert", "--from", "quat-wxyz", "--to", "matrix", "--on-error", mode,
                           stdin="0 0 0 0\n1 2 3\n")
        assert (rc, out) == (2, "")
        assert err.splitlines()[-1] == "rigidkit: error: all 2 rows of <stdin> are bad: nothing written"


def test_header_line_is_refused_with_a_hint_or_skipped_with_header():
    text = "w,x,y,z\n1,0,0,0\n0,1,0,0\n"
    for mode in ("fail", "skip", "nan"):
        rc, out, err = run("convert", "--from", "quat-wxyz", "--to", "quat-xyzw", "--on-error", mode, stdin=text)
        assert (rc, out) == (2, "")
        assert err == "rigidkit: error: <stdin>:1: 'w,x,y,z' is not numbers: a header line? use --header to skip it\n"
    rc, out, err = run("convert", "--from", "quat-wxyz", "--to", "quat-xyzw", "--header", stdin="# log\n" + text)
    assert (rc, err) == (0, "")
    assert out == "0.0,0.0,0.0,1.0\n1.0,0.0,0.0,0.0\n"


def test_tol_sets_the_validity_tolerance_of_strict(tmp_path):
    q = ["0.7071068", "0.7071068", "0", "0"]  # 7 digits, as in a log: | |q| − 1 | = 2.7e-8 > √eps
    rc, out, err = run("convert", "--quat-wxyz", *q, "--strict")
    assert rc == 2 and "| |q| − 1 | = 2.66e-08 > 1.49e-08 (the tolerance, --tol)" in err
    r = convert_json("--quat-wxyz", *q, "--strict", "--tol", "1e-6")
    assert r["valid_rotation"] is True
    assert r["input_check"]["note"].startswith("a unit quaternion to within the tolerance 1e-06 (--tol)")
    assert r["quat_wxyz"] == rk.quat_normalize([0.7071068, 0.7071068, 0, 0]).tolist()
    M = np.round(rk.rotz(0.3), 6)  # a matrix written with 6 decimals
    text = " ".join(map(repr, M.ravel().tolist())) + "\n"
    rc, out, err = run("convert", "--from", "matrix", "--to", "matrix", "--strict", stdin=text)
    assert rc == 2 and "exceeds" not in err and "> 1.49e-08 (the tolerance, --tol)" in err
    rc, out, err = run("convert", "--from", "matrix", "--to", "matrix", "--strict", "--tol", "1e-5", stdin=text)
    assert rc == 0
    assert [float(x) for x in out.split()] == rk.project_to_rotation(M).ravel().tolist()
    assert "1 row not a rotation matrix (max |RᵀR − I| > 1.49e-08" in err
    assert "all within the tolerance 1e-05 (--tol), which --strict accepts" in err


def test_help_shows_examples_units_conventions_and_the_output_format():
    rc, out, err = run("--help")
    assert rc == 0
    assert "examples:" in out and "rigidkit convert --euler ZYX 30 90 10 --degrees" in out
    assert "Angles are in radians unless --degrees is given." in out
    rc, out, err = run("convert", "--help")
    assert rc == 0
    assert "UPPERCASE = intrinsic" in out and "lowercase = extrinsic" in out
    assert "Output files (--to): one line per input row" in out and "--on-error nan" in out
    readme = (pathlib.Path(__file__).resolve().parents[1] / "README.md").read_text()
    for text in (out, readme):  # the limit of a line, as documented
        assert re.search(rf"at most\s+{cli.MAX_LINE}\s+characters", text)


# issue 10, item 22: the input as files and stdin come.


def run_bytes(*args, stdin):
    proc = subprocess.run([sys.executable, "-m", "rigidkit", *args], input=stdin, capture_output=True, timeout=120)
    return proc.returncode, proc.stdout.decode(), proc.stderr.decode()


def test_bom_unicode_minus_and_cr_line_ends(tmp_path):
    rows = ["1 0 0 0", "0.5 0.5 0.5 \u22120.5"]  # U+2212 MINUS SIGN, as word processors write it
    expected = "1.0 0.0 0.0 0.0\n0.5 0.5 0.5 -0.5\n"  # both canonical already (w > 0)
    path = tmp_path / "bom.txt"
    path.write_bytes(("\ufeff" + "\n".join(rows) + "\n").encode())  # a byte-order mark, as some editors write
    rc, out, err = run("convert", "--from", "quat-wxyz", "--to", "quat-wxyz", str(path))
    assert (rc, out, err) == (0, expected, "")
    for sep in ("\r", "\r\n", "\n"):  # CR-only, as old Mac tools write: still one row per line from stdin
        rc, out, err = run_bytes("convert", "--from", "quat-wxyz", "--to", "quat-wxyz",
                                 stdin=("\ufeff" + sep.join(rows) + sep).encode())
        assert (rc, out, err) == (0, expected, ""), repr(sep)
    r = convert_json("--rotvec", "\u22120.25", "0", "0")
    assert r["input"]["values"] == [-0.25, 0.0, 0.0]


def test_lines_are_bounded(monkeypatch, capsys):
    at_limit = "1 0 0 0".ljust(cli.MAX_LINE) + "\n"  # padded with spaces: a valid row of MAX_LINE characters
    over = "1 0 0 0".ljust(cli.MAX_LINE + 1) + "\n"
    comment = "#" * (3 * cli.MAX_LINE) + "\n"  # a long comment is still a comment
    rc, out, err = main_in_process(monkeypatch, capsys, "convert", "--from", "quat-wxyz", "--to", "quat-wxyz",
                                   "--on-error", "nan", stdin=at_limit + over + comment + at_limit)
    assert rc == 0
    assert out.splitlines() == ["1.0 0.0 0.0 0.0", "nan nan nan nan", "1.0 0.0 0.0 0.0"]
    assert f"<stdin>:2: the line is longer than {cli.MAX_LINE} characters (the most a line may have)" in err
    # the rest of a long line is read in pieces and dropped: memory stays bounded (_lines never holds more)
    pieces = list(cli.batch._lines(io.StringIO("x" * (50 * cli.MAX_LINE) + "\n1 0 0 0\n")))
    assert [(n, t) for n, t, _ in pieces] == [(1, None), (2, "1 0 0 0\n")]
    assert max(len(start) for _, _, start in pieces) <= cli.MAX_LINE + 1


# ---------------------------------------------------------------------------
# Acceptance (issue 10): every statement `rigidkit convert` prints about its
# input is checked against numbers recomputed here, exactly (fractions) where
# float64 cannot hold them.

EPS = Fraction(float(np.finfo(np.float64).eps))  # exact, so that the checks below stay in fractions
TOL = rk.rotation_tolerance(np.float64)
I9 = ["1", "0", "0", "0", "1", "0", "0", "0", "1"]


def mat(*rows):
    return ["--matrix", *[repr(float(x)) for x in np.ravel(rows)]]


STATEMENT_INPUTS = [
    # regular
    ["--rotvec", "0.1", "-0.2", "0.3"],
    ["--euler", "ZYX", "30", "20", "10", "--degrees"],
    ["--quat-xyzw", "0", "0", repr(-S), repr(-S)],
    # the identity
    ["--quat-wxyz", "1", "0", "0", "0"],
    ["--matrix", *I9],
    ["--axis-angle", "0", "0", "0", "0"],
    # half turns, axes of either sign
    ["--axis-angle", "180", "0", "0", "1", "--degrees"],
    ["--axis-angle", "180", "0", "0", "-1", "--degrees"],
    ["--axis-angle", "180", "-1", "-2", "-3", "--degrees"],
    ["--axis-angle", repr(math.pi), "-1", "0", "0"],
    ["--quat-wxyz", "0", "0", "0", "-1"],
    ["--quat-wxyz", "0", "-1", "2", "0"],
    mat([-1, 0, 0], [0, -1, 0], [0, 0, 1]),
    mat([1, 0, 0], [0, -1, 0], [0, 0, -1]),
    # gimbal lock, in several sequences, with the sum and with the difference determined
    ["--euler", "ZYX", "30", "90", "10", "--degrees"],
    ["--euler", "ZYX", "30", "-90", "10", "--degrees"],
    ["--euler", "xyz", "10", "90", "20", "--degrees", "--to-euler", "xyz"],
    ["--euler", "xyz", "10", "-90", "20", "--degrees", "--to-euler", "xyz"],
    ["--euler", "zyx", "1", "-90", "2", "--degrees", "--to-euler", "zyx"],
    ["--euler", "YXZ", "0.3", repr(math.pi / 2), "0.2", "--to-euler", "YXZ"],
    ["--rotvec", "0", "0", "0.5", "--to-euler", "zxz"],
    ["--rotvec", "0", "0", "0.5", "--to-euler", "ZXZ"],
    ["--axis-angle", "180", "1", "0", "0", "--degrees", "--to-euler", "zxz"],
    ["--axis-angle", "90", "0", "1", "0", "--degrees", "--to-euler", "XZY"],
    # quaternions that are not unit, at every scale
    ["--quat-wxyz", "2", "0", "0", "0"],
    ["--quat-wxyz", "1.0000000001", "0", "0", "0"],
    ["--quat-wxyz", "0.7071068", "0.7071068", "0", "0"],
    ["--quat-wxyz", "0.7071068", "0.7071068", "0", "0", "--tol", "1e-6"],
    ["--quat-xyzw", "1e308", "1e308", "1e308", "1e308"],
    ["--quat-wxyz", "1.7976931348623157e308", "0", "0", "0"],
    ["--quat-wxyz", "1e-320", "1e-320", "1e-320", "0"],
    ["--quat-wxyz", "5e-324", "0", "0", "0"],
    # matrices near a rotation and far from one, at every scale
    mat([1, 0.01, 0], [0, 1, 0], [0, 0, 1]),
    mat(np.round(rk.rotz(0.3), 6)),
    mat(np.round(rk.rotz(0.3), 6)) + ["--tol", "1e-5"],
    mat(np.diag([1, 1, 1.00000001])),
    mat(2 * np.eye(3)),
    mat(1e200 * np.eye(3)),
    mat(1e-320 * np.eye(3)),
    mat(1.7e308 * rk.rotz(0.3)),
    # axes of every length
    ["--axis-angle", "1", "0", "0", "2"],
    ["--axis-angle", "0.7", "1e308", "1e308", "0"],
    ["--axis-angle", "0.7", "1.7e308", "1.7e308", "1.7e308"],
    ["--axis-angle", "1", "1e-320", "0", "0"],
    # refused: reflections, singular matrices, --strict
    mat(np.diag([1, 1, -1])),
    mat(-np.eye(3)),
    ["--matrix", "1e200", "1e200", "1e200", "-1e200", "1e200", "1e200", "1e200", "1e200", "-1e200"],
    mat(1e-300 * np.diag([1, 1, -1])),
    mat(np.diag([1, 1, 0])),
    mat(np.diag([1, 0, 0])),
    mat(np.zeros((3, 3))),
    ["--quat-wxyz", "2", "0", "0", "0", "--strict"],
    ["--quat-wxyz", "0.7071068", "0.7071068", "0", "0", "--strict"],
    mat([1, 0.01, 0], [0, 1, 0], [0, 0, 1]) + ["--strict"],
    mat(1e200 * np.eye(3)) + ["--strict"],
]

NUM = r"(-?[0-9.]+(?:e[+-]?[0-9]+)?)"


def exact(x):
    """A printed number (any size: '4e+600' too) as an exact fraction."""
    return Fraction(Decimal(x))


def close(printed, value, rel):
    """The printed number is ``value`` to within ``rel`` (relative)."""
    return abs(exact(printed) - value) <= rel * abs(value)


# Printed at 3 significant digits (or at 6, or in full): within half a unit
# of the third digit, the coarsest the CLI prints.
DIGITS3 = Fraction(5, 1000)


def exact_measures(M):
    M = [[Fraction(float(x)) for x in row] for row in M]
    cols = [[M[k][j] for k in range(3)] for j in range(3)]
    G = [[sum(a * b for a, b in zip(cols[i], cols[j])) for j in range(3)] for i in range(3)]
    orth = max(abs(G[i][j] - (i == j)) for i in range(3) for j in range(3))
    det = (M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1]) - M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0])
           + M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0]))
    return orth, det, max(G[i][i] for i in range(3))


def check_validity_note(form, values, r, tol):
    note = r["input_check"]["note"]
    if form == "matrix":
        M = np.array(values).reshape(3, 3)
        orth, det, g = exact_measures(M)
        # the library computes |RᵀR − I| in float64: a few roundings of the largest |column|²
        slack = 4 * EPS * max(1, g)
        if m := re.search(rf"max \|RᵀR − I\| = {NUM}(?: (>|≤) {NUM})?", note):
            assert abs(exact(m[1]) - orth) <= DIGITS3 * orth + slack, note
            if m[2]:
                assert (float(m[1]) > float(m[3])) if m[2] == ">" else (float(m[1]) <= float(m[3])), note
                assert close(m[3], Fraction(tol), DIGITS3) and ((orth > tol) if m[2] == ">" else (orth <= tol)), note
        else:
            assert "max |RᵀR − I| > 1.79e+308 (beyond float64's range)" in note and orth > exact("1.79e308")
        d = re.search(rf"det = {NUM}", note)
        # |det| ≤ g^(3/2) (Hadamard), and its rounding a few eps of that
        assert abs(exact(d[1]) - det) <= DIGITS3 * abs(det) + 16 * EPS * max(g, g * g), note
        valid = orth <= tol and det > 0
        assert r["valid_rotation"] is valid
        R = np.array(r["matrix"])
        scaled = np.ldexp(M, -np.frexp(np.abs(M).max())[1])  # exact: the same nearest rotation
        # R is the nearest rotation (that of the scaled matrix: the same), to within the rounding of two SVDs
        # of well-conditioned matrices (8 eps)
        assert np.allclose(R, rk.project_to_rotation(scaled), atol=8 * float(EPS), rtol=0)
        if "using the nearest rotation" in note:
            f = re.search(rf"at Frobenius distance {NUM}", note)[1]
            d2 = sum((Fraction(float(a)) - Fraction(b)) ** 2 for a, b in zip(M.ravel(), R.ravel()))
            # the distance is printed in full (16 eps: the roundings of a sum of 9 squares and a square root)
            # or, beyond float64's range, at 3 digits
            assert abs(exact(f) ** 2 - d2) <= (16 * EPS if "e+" not in f or float(f) < 1e308 else DIGITS3) * d2, note
        else:
            assert np.array_equal(R, M) and valid
    elif form.startswith("quat"):
        q = [Fraction(float(x)) for x in values]
        n2 = sum(x * x for x in q)
        printed = re.search(rf"\|q\| = {NUM}", note)[1]
        assert abs(exact(printed) ** 2 - n2) <= (16 * EPS if 1e-307 < float(printed) < 1e308 else DIGITS3) * n2, note
        off = lambda t: n2 > (1 + Fraction(t)) ** 2 or n2 < (1 - Fraction(t)) ** 2  # noqa: E731  | |q| − 1 | > t
        if note.startswith("not a unit quaternion"):
            assert r["valid_rotation"] is False and off(tol) and note.endswith(": normalised")
        elif "to within the tolerance" in note:
            assert r["valid_rotation"] is True and not off(tol) and off(TOL) and note.endswith(": normalised")
        else:
            assert note.startswith("a unit quaternion, |q| = ") and not off(TOL) and r["valid_rotation"] is True
    elif form == "axis-angle":
        axis = [Fraction(float(x)) for x in values[1:]]
        if m := re.search(rf"its length was {NUM}", note):
            n2 = sum(x * x for x in axis)
            assert abs(exact(m[1]) ** 2 - n2) <= (16 * EPS if 1e-307 < float(m[1]) < 1e308 else DIGITS3) * n2
        else:
            assert sum(x * x for x in axis) in (0, 1)


def check_axis_angle_note(r, degrees):
    aa, R = r["axis_angle"], np.array(r["matrix"])
    note, (s0, s1) = aa["note"], aa["solutions"]
    half = 180.0 if degrees else math.pi
    if aa["status"] == "HALF_TURN":
        assert note.startswith("half turn (θ = π): (π, r) and (π, −r) are the same rotation")
        assert s0["angle"] == s1["angle"] == half and s0["axis"] == [-a for a in s1["axis"]]
        # a turn by π about the first axis is R, to within a few roundings per entry (8 eps)
        assert np.allclose(rk.matrix_from_axis_angle(math.pi, s0["axis"]), R, atol=8 * float(EPS), rtol=0)
        if "first non-zero component positive" in note:
            first = next(a for a in s0["axis"] if a != 0)
            assert first > 0, (note, s0)
    elif aa["status"] == "AXIS_UNDEFINED":
        assert note == "the identity (θ = 0): the axis is undefined (given as the zero vector)"
        assert s0 == s1 == {"angle": 0.0, "axis": [0.0, 0.0, 0.0]} and np.array_equal(R, np.eye(3))
    else:
        assert aa["status"] == "REGULAR" and note is None


GIMBAL = re.compile(
    rf"gimbal lock in (\S+) \((\S+) = {NUM}(°| rad)\): only (\S+) ([+−]) (\S+) is determined \(= {NUM}(°| rad)\); "
    r"every (\S+) and (\S+) with that (sum|difference) is the same rotation; shown: (\S+) = 0, and (\S+) = 0$"
)


def check_gimbal_note(r, degrees):
    eu, R = r["euler"], np.array(r["matrix"])
    if eu["status"] != "GIMBAL_LOCK":
        assert eu["note"] is None
        return
    m = GIMBAL.match(eu["note"])
    assert m, eu["note"]
    seq, middle, beta, unit, first, sign, third, value = m.group(1, 2, 3, 4, 5, 6, 7, 8)
    assert seq == eu["seq"] and unit == m[9] == ("°" if degrees else " rad")
    assert (first, middle, third) == cli.report._angle_names(seq) and (m[10], m[11]) == (first, third)
    assert m[12] == ("sum" if sign == "+" else "difference") and (m[13], m[14]) == (third, first)
    row0, row1 = eu["solutions"]
    assert float(beta) == row0[1] == row1[1] and float(value) == row0[0]
    assert row0[2] == 0 and row1[0] == 0  # "shown: third = 0, and first = 0"
    sigma = 1 if sign == "+" else -1
    for t in (0.3, -1.1):  # every (u1, u3) with u1 + σ u3 = value is R; the other combination is not
        t = math.degrees(t) if degrees else t
        same = rk.matrix_from_euler([float(value) - sigma * t, float(beta), t], seq, degrees=degrees)
        other = rk.matrix_from_euler([float(value) + sigma * t, float(beta), t], seq, degrees=degrees)
        # 8 eps: a few roundings in each entry of a product of three elementary rotations
        atol = 8 * float(EPS)
        assert np.allclose(same, R, atol=atol, rtol=0) and not np.allclose(other, R, atol=atol, rtol=0)


def check_error(form, values, err, tol):
    assert err.count("\n") == 1 and err.startswith("rigidkit: error: --")
    if form != "matrix":
        q = [Fraction(float(x)) for x in values]
        m = re.search(rf"\| \|q\| − 1 \| = {NUM} > {NUM} \(the tolerance, --tol\)", err)
        n2 = sum(x * x for x in q)
        assert m and float(m[1]) > float(m[2]) and (n2 > (1 + Fraction(tol)) ** 2 or n2 < (1 - Fraction(tol)) ** 2)
        return
    M = np.array(values).reshape(3, 3)
    orth, det, g = exact_measures(M)
    scaled = np.ldexp(M, -np.frexp(np.abs(M).max())[1])  # exact: the same rank, the same nearest rotation
    if m := re.search(rf"det = {NUM} \(a reflection: rotations have det = \+1\)", err):
        assert det < 0 and close(m[1], det, DIGITS3), err
    elif m := re.search(r"a matrix of rank (\d) is not a rotation and has no unique nearest rotation", err):
        assert np.linalg.matrix_rank(scaled) == int(m[1]) < 2
    elif "a singular matrix (rank 2 to within rounding)" in err:
        assert np.linalg.matrix_rank(scaled) == 2
    elif m := re.search(rf"max \|RᵀR − I\| = {NUM} > {NUM} \(the tolerance, --tol\)", err):
        assert float(m[1]) > float(m[2]) and orth > tol and close(m[1], orth, DIGITS3)
    else:
        assert "max |RᵀR − I| > 1.79e+308 (beyond float64's range)" in err and orth > exact("1.79e308")


@pytest.mark.parametrize("args", STATEMENT_INPUTS, ids=lambda a: " ".join(a)[:60])
def test_every_statement_about_the_input_is_true(monkeypatch, capsys, args):
    form = next(f for f in cli.forms.SINGLE_OPTS if f"--{f}" == args[0])
    values = [float(x.replace("\u2212", "-")) for x in args[1:] if re.fullmatch(NUM, x)][: cli.FORMS[form][0]]
    degrees = "--degrees" in args
    tol = float(args[args.index("--tol") + 1]) if "--tol" in args else TOL
    rc, out, err = main_in_process(monkeypatch, capsys, "convert", *args, "--json")
    if rc == 2:
        check_error(form, values, err, tol)
        return
    assert rc == 0 and err == ""
    r = json.loads(out)
    assert r["input"]["values"] == values  # the input as given, whatever was done to it
    check_validity_note(form, values, r, tol)
    check_axis_angle_note(r, degrees)
    check_gimbal_note(r, degrees)
    # the text report at 3 digits: an inequality printed is true as printed
    rc, out, err = main_in_process(monkeypatch, capsys, "convert", *args, "--digits", "3")
    assert rc == 0
    line = out.splitlines()[1]
    assert line.startswith(f"valid rotation: {'yes' if r['valid_rotation'] else 'no'} (")
    for a, op, b in re.findall(rf"{NUM} (>|≤|<=) {NUM}", line):
        assert (float(a) > float(b)) if op == ">" else (float(a) <= float(b)), line


def test_batch_notes_are_true():
    M = np.stack([np.diag([1, 1, 1.00000003]), rk.rotx(0.2), 1e200 * np.eye(3), [[1, 0.01, 0], [0, 1, 0], [0, 0, 1]]])
    text = "".join(" ".join(map(repr, m.ravel().tolist())) + "\n" for m in M)
    rc, out, err = run("convert", "--from", "matrix", "--to", "matrix", stdin=text)
    assert rc == 0
    R = np.array([[float(x) for x in line.split()] for line in out.splitlines()]).reshape(-1, 3, 3)
    m = re.fullmatch(
        rf"rigidkit: note: (\d) rows not a rotation matrix \(max \|RᵀR − I\| > {NUM}, some > 1\.79e\+308 \(beyond "
        rf"float64's range\)\) \(first at <stdin>:1\): replaced by the nearest rotation, at Frobenius distance up to "
        rf"{NUM}; --strict rejects those beyond the tolerance {NUM} \(--tol\)\n", err)
    assert m, err
    fixed = [k for k in range(4) if not rk.is_rotation(M[k])]
    assert int(m[1]) == len(fixed) == 3 and float(m[2]) == float(m[4]) == float(f"{TOL:.3g}")
    assert all(exact_measures(M[k])[0] > TOL for k in fixed) and exact_measures(M[2])[0] > exact("1.79e308")
    dist2 = [sum((Fraction(float(a)) - Fraction(float(b))) ** 2 for a, b in zip(M[k].ravel(), R[k].ravel()))
             for k in fixed]
    assert exact(m[3]) ** 2 >= max(dist2)  # "up to": a bound, rounded up
    assert np.array_equal(R[1], M[1])  # a rotation is written as given

    q = "2 0 0 0\n1e308 1e308 1e308 1e308\n1 0 0 0\n1e-320 0 0 0\n"
    rc, out, err = run("convert", "--from", "quat-wxyz", "--to", "quat-wxyz", stdin=q)
    m = re.fullmatch(rf"rigidkit: note: 3 rows not a unit quaternion \(\| \|q\| − 1 \| > {NUM}\) "
                     r"\(first at <stdin>:1\): "
                     rf"normalised, \| \|q\| − 1 \| up to {NUM}; --strict rejects those beyond the tolerance {NUM} "
                     r"\(--tol\)\n", err)
    assert rc == 0 and m, err
    assert exact(m[2]) >= 2 * Fraction(1e308) - 1  # | |q| − 1 | of the second row, the largest
    assert out.splitlines()[1] == "0.5 0.5 0.5 0.5" and out.splitlines()[3] == "1.0 0.0 0.0 0.0"
    # at gimbal lock, "the row written has the third angle 0", for the rows at lock only
    rc, out, err = run("convert", "--from", "euler:ZYX", "--to", "euler:ZYX", "--degrees",
                       stdin="30 90 10\n1 2 3\n5 -90 3\n")
    rows = [[float(x) for x in line.split()] for line in out.splitlines()]
    assert rc == 0 and "2 rows at gimbal lock in ZYX (first at <stdin>:1)" in err
    assert "the row written has the third angle 0" in err and rows[0][2] == rows[2][2] == 0 and rows[1][2] != 0


# issue 12, item 5: the measures of a matrix with entries beyond 2 are its own.  The CLI took them from
# the rotation test's gufunc, which stops at the test's entry bound (2) with (inf, NaN), and printed
# "max |RᵀR − I| > 1.79e+308" for 3·I, whose max |RᵀR − I| is 8: now rk.orthonormality gives them.
@pytest.mark.parametrize("args", [mat(3 * np.eye(3)), mat(2.5 * rk.rotx(1.0)), mat(1e100 * rk.rotz(0.3)),
                                  mat(np.diag([4.0, 1.0, 1.0])) + ["--strict"]], ids=lambda a: " ".join(a)[:60])
def test_every_statement_about_a_matrix_beyond_the_entry_bound_is_true(monkeypatch, capsys, args):
    test_every_statement_about_the_input_is_true(monkeypatch, capsys, args)


def test_batch_reader_reads_as_the_per_row_reader():
    """NumPy's text reader reads the blocks of good rows; each row, good or bad, is read to the numbers (or
    the message) of the per-row reader, whatever the characters between and in the fields."""
    from rigidkit.cli import batch

    rng = np.random.default_rng(12)
    pieces = ["1", "-0.5", "2e-3", "\u22121", "1_0", "nan", "inf", "1e400", "", "x", "0x1p3", "+.5", "5."]
    seps = [" ", "  ", "\t", ",", " , ", "\xa0", "\x0c", "\x1c", "\u2003", ";"]
    texts = []
    for _ in range(3000):
        k = int(rng.integers(2, 6))
        fields = [pieces[i] for i in rng.integers(0, len(pieces), k)] if rng.random() < 0.3 else \
            [repr(float(x)) for x in rng.normal(size=k)]
        sep = seps[int(rng.integers(0, len(seps)))] if rng.random() < 0.3 else " "
        texts.append(sep.join(fields).strip() or "0")
    texts += ["1 0 0 0"] * 500
    texts = [texts[i] for i in rng.permutation(len(texts))]
    # long runs of good rows, read by NumPy's reader, with a bad row now and then (and one of 3 numbers)
    run = [repr(float(x)) for x in rng.normal(size=4)]
    texts += [" ".join(run)] * 9000 + [",".join(run)] * 9000
    for i in (3600, 9100, 12000, 12001, 17990):
        texts[i] = texts[i].replace(run[1], "oops" if i % 2 else "\u22121", 1)
    texts[15000] = ",".join(run[:3])
    for need in (3, 4):
        data, bad = np.zeros((len(texts), need)), {}
        comma = np.array(["," in t for t in texts])
        batch._parse_block(texts, np.flatnonzero(comma), ",", need, data, bad)
        batch._parse_block(texts, np.flatnonzero(~comma), None, need, data, bad)
        for i, t in enumerate(texts):
            values, reason = batch._parse_row(t, need)
            assert bad.get(i) == reason, (t, bad.get(i), reason)
            if reason is None:
                assert data[i].tolist() == values, t


# ---------------------------------------------------------------------------
# rigidkit frames: a URDF robot's link poses (issue 15)

FRAMES_URDF = """<?xml version="1.0"?>
<robot name="arm">
  <link name="base"/><link name="l1"/><link name="l2"/><link name="tool"/><link name="finger"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.3"/><axis xyz="0 0 1"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  <joint name="j2" type="continuous"><parent link="l1"/><child link="l2"/>
    <origin xyz="0 0.1 0.2" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/></joint>
  <joint name="fix" type="fixed"><parent link="l2"/><child link="tool"/><origin xyz="0.1 0 0"/></joint>
  <joint name="slide" type="prismatic"><parent link="tool"/><child link="finger"/>
    <axis xyz="1 0 0"/><limit lower="0" upper="0.04" effort="1" velocity="1"/></joint>
  <joint name="slide2" type="prismatic"><parent link="tool"/><child link="finger2"/>
    <axis xyz="-1 0 0"/><limit lower="0" upper="0.04" effort="1" velocity="1"/>
    <mimic joint="slide" multiplier="1" offset="0"/></joint>
  <link name="finger2"/>
</robot>
"""


@pytest.fixture
def arm_urdf(tmp_path):
    pytest.importorskip("yourdfpy")
    p = tmp_path / "arm.urdf"
    p.write_text(FRAMES_URDF)
    return str(p)


def test_frames_json_is_the_librarys_pose_in_every_representation(arm_urdf):
    rc, out, err = run("frames", arm_urdf, "--joint", "j1=0.5", "--joint", "slide=0.01", "--from", "l1",
                       "--to", "finger", "--json")
    assert rc == 0 and err == "", err
    r = json.loads(out)
    g = rk.FrameGraph.from_urdf(arm_urdf)
    g.set_joints({"j1": 0.5, "slide": 0.01})
    T = g.get("l1", "finger").as_matrix()
    # exact: the same library calls in both processes, repr digits through JSON
    assert np.array_equal(r["transform"], T) and np.array_equal(r["translation"], T[:3, 3])
    R = T[:3, :3]
    assert np.array_equal(r["matrix"], R) and np.array_equal(r["quat_wxyz"], rk.quat_from_matrix(R))
    assert np.array_equal(r["rotvec"], rk.rotvec_from_matrix(R))
    assert np.array_equal(r["euler"]["solutions"], rk.euler_solutions(R, "ZYX").angles)
    assert r["joints"] == {"j1": 0.5, "j2": 0.0, "slide": 0.01} and r["joints_given"] == ["j1", "slide"]
    assert (r["from"], r["to"], r["robot"]) == ("l1", "finger", "arm")


def test_frames_text_in_degrees_names_home_joints_and_mimics(arm_urdf):
    rc, out, err = run("frames", arm_urdf, "--joint", "j1=90", "--degrees", "--to", "l1")
    assert rc == 0 and err == "", err
    assert "robot 'arm': the pose of 'l1' relative to 'base'" in out  # --from: the root link
    assert "j1 = 90.0°; j2 = 0.0° (home); slide = 0.0 (home)" in out
    assert "mimic joints (offsets in the URDF's rad or m): slide2 = 1.0 × slide + 0.0" in out
    # 90° exactly (degree reduction in the library), so R is the exact quarter turn
    assert "   0.0  -1.0   0.0   0.0" in out and "Euler ZYX" in out and "rotation vector (degrees): 0.0 0.0 90.0" in out


def test_frames_tree_lists_links_and_joints(arm_urdf):
    rc, out, err = run("frames", arm_urdf, "--tree")
    assert rc == 0 and err == "", err
    lines = out.splitlines()
    assert lines[0] == ("robot 'arm': 6 links, 5 joints (1 revolute, 1 continuous, 1 fixed, 2 prismatic); "
                        "3 that --joint sets (the others fixed or mimic)")
    assert lines[1] == "base"
    assert "└── l1  [j1: revolute, axis (0.0, 0.0, 1.0), limits [-2.0, 2.0] rad]" in out
    assert "├── finger  [slide: prismatic, axis (1.0, 0.0, 0.0), limits [0.0, 0.04] m]" in out
    assert "mimics slide (× 1.0 + 0.0)" in out and "tool  [fix: fixed]" in out
    rc, out, err = run("frames", arm_urdf, "--tree", "--json")
    t = json.loads(out)
    assert t["links"] == ["base", "l1", "l2", "tool", "finger", "finger2"] and t["joint_names"] == ["j1", "j2", "slide"]
    assert t["joints"][4]["mimic"] == {"joint": "slide", "multiplier": 1.0, "offset": 0.0}


FRAMES_BAD = [
    (["--to", "tol"], "--to: the robot has no link 'tol'; did you mean 'tool'"),
    (["--from", "nowhere", "--to", "l1"], "--from: the robot has no link 'nowhere'"),
    (["--joint", "j3=1", "--to", "l1"], "--joint j3: the robot has no joint 'j3'; did you mean"),
    (["--joint", "j1=3", "--to", "l1"], "--joint j1: joint 'j1' = 3.0 rad is outside its limits [-2.0, 2.0] rad"),
    (["--joint", "j1=200", "--degrees", "--to", "l1"], "= 200.0° is outside its limits [-114.59"),
    (["--joint", "fix=1", "--to", "l1"], "'fix' is a fixed joint"),
    (["--joint", "slide2=0.01", "--to", "l1"], "'slide2' mimics 'slide': give 'slide' instead"),
    (["--joint", "j1", "--to", "l1"], "--joint takes NAME=VALUE; got 'j1'"),
    (["--joint", "j1=x", "--to", "l1"], "--joint j1: 'x' is not a number"),
    (["--joint", "j1=1,2", "--to", "l1"], "a revolute joint takes an angle; got 2 numbers"),
    (["--joint", "j1=nan", "--to", "l1"], "not a finite number"),
    (["--joint", "j1=1", "--joint", "j1=2", "--to", "l1"], "--joint j1 is given twice"),
    (["--tree", "--to", "l1"], "--tree prints the kinematic tree"),
    ([], "give --to LINK"),
    (["--to", "l1", "--json", "--digits", "3"], "--digits is for the text report"),
]


@pytest.mark.parametrize(("args", "words"), FRAMES_BAD, ids=lambda a: " ".join(a) if isinstance(a, list) else "")
def test_frames_bad_input_is_one_line_and_status_2(arm_urdf, monkeypatch, capsys, args, words):
    rc, out, err = main_in_process(monkeypatch, capsys, "frames", arm_urdf, *args)
    assert rc == 2 and out == ""
    assert err.count("\n") == 1 and err.startswith("rigidkit: error: "), err
    assert words in err, err


def test_frames_bad_files_and_missing_yourdfpy_are_one_line(tmp_path, monkeypatch, capsys):
    pytest.importorskip("yourdfpy")
    bad = tmp_path / "bad.urdf"
    bad.write_text("<robot name='x'><link name='a'/>")
    zero = tmp_path / "zero.urdf"
    zero.write_text(FRAMES_URDF.replace('<axis xyz="0 1 0"/>', '<axis xyz="0 0 0"/>'))
    cases = [
        (str(tmp_path / "none.urdf"), "no such file"),
        (str(bad), "is not well-formed XML"),
        (str(zero), "joint 'j2': the axis is the zero vector"),
    ]
    for path, words in cases:
        rc, out, err = main_in_process(monkeypatch, capsys, "frames", path, "--tree")
        assert rc == 2 and out == "" and err.count("\n") == 1 and words in err, err
    monkeypatch.setitem(sys.modules, "yourdfpy", None)
    rc, out, err = main_in_process(monkeypatch, capsys, "frames", str(bad), "--tree")
    assert rc == 2 and out == "" and err.count("\n") == 1
    assert 'needs yourdfpy, which is not installed: pip install "yourdfpy>=0.0.56" (or, in a clone of rigidkit, pip install ".[urdf]")' in err
    assert "rigidkit[urdf]" not in err  # not a command that works: rigidkit is installed from a clone


def test_frames_panda_hand_is_pinocchios():
    pin = pytest.importorskip("pinocchio")
    pytest.importorskip("yourdfpy")
    try:
        dist = importlib.metadata.distribution("example-robot-data")
    except importlib.metadata.PackageNotFoundError:
        pytest.skip("example-robot-data is not installed")
    path = pathlib.Path(dist.locate_file("cmeel.prefix/share/example-robot-data/robots/panda_description/urdf/panda.urdf"))
    q = {"panda_joint1": 0.3, "panda_joint2": -0.4, "panda_joint4": -1.2, "panda_joint6": 1.0}
    rc, out, err = run("frames", str(path), *[f"--joint={k}={v!r}" for k, v in q.items()], "--to", "panda_hand",
                       "--json")
    assert rc == 0 and err == "", err
    model = pin.buildModelFromUrdf(str(path))
    data = model.createData()
    qp = pin.neutral(model)
    for k, v in q.items():
        qp[model.joints[model.getJointId(k)].idx_q] = v
    pin.forwardKinematics(model, data, qp)
    pin.updateFramePlacements(model, data)
    M = data.oMf[model.getFrameId("panda_hand", pin.BODY)].homogeneous
    # the bound of tests/test_urdf.py at depth 9, lever arm < 2 m: 4 eps · 10 · 3
    assert np.abs(np.array(r := json.loads(out)["transform"]) - M).max() <= 120 * np.finfo(float).eps, r
