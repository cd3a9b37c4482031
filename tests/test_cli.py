"""The command line, through a real subprocess (``python -m rigidkit``), as a user runs it."""

from __future__ import annotations

import io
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
    unit = np.degrees if degrees else (lambda a: a)
    # exact equality with the same calls in-process: the numbers round-trip through the JSON text
    if q_in is None:
        q, rotvec = rk.quat_from_matrix(R), rk.rotvec_from_matrix(R)
    else:  # a quaternion is converted as given, not through its matrix
        R, q, rotvec = rk.matrix_from_quat(q_in), rk.quat_canonical(q_in), rk.rotvec_from_quat(q_in)
    assert np.array_equal(r["matrix"], R)
    assert np.array_equal(r["quat_wxyz"], q) and np.array_equal(r["quat_xyzw"], q[[1, 2, 3, 0]])
    assert q[0] >= 0  # canonical, whatever the sign given
    aa = rk.axis_angle_solutions(R)
    assert r["axis_angle"]["status"] == rk.Status(aa.status).name
    assert [s["angle"] for s in r["axis_angle"]["solutions"]] == unit(aa.angle).tolist()
    assert [s["axis"] for s in r["axis_angle"]["solutions"]] == aa.axis.tolist()
    assert np.array_equal(r["rotvec"], unit(rotvec))
    eu = rk.euler_solutions(R, "ZYX")
    assert r["euler"]["seq"] == "ZYX" and r["euler"]["status"] == "REGULAR" and r["euler"]["note"] is None
    assert np.array_equal(r["euler"]["solutions"], unit(eu.angles))
    for row in r["euler"]["solutions"]:  # each branch rebuilds R
        assert np.allclose(rk.matrix_from_euler(row, "ZYX", degrees=degrees), R, atol=8 * np.finfo(float).eps)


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
    assert r["input_check"]["max_abs_RtR_minus_I"] == pytest.approx(0.01, rel=1e-3)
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
        sigma = cli._gimbal_lock_combination(seq, beta)
        R = rk.matrix_from_euler([0.4, beta, 0.1], seq)
        # moving u1 by t and u3 by −σ t keeps u1 + σ u3, and the rotation
        assert np.allclose(rk.matrix_from_euler([0.7, beta, 0.1 - sigma * 0.3], seq), R)
        assert not np.allclose(rk.matrix_from_euler([0.7, beta, 0.1 + sigma * 0.3], seq), R)
        sol = rk.euler_solutions(R, seq)
        assert rk.Status(sol.status) == rk.Status.GIMBAL_LOCK
        assert sol.angles[0, 0] == pytest.approx(0.4 + sigma * 0.1)  # the note quotes row 0's first angle
    assert cli._gimbal_lock_combination("ZYX", np.pi / 2) == -1  # "only yaw − roll", as the docs say


class _Terminal(io.StringIO):
    def isatty(self):
        return True


def test_progress_only_on_a_terminal(monkeypatch):
    t = [0.0]
    monkeypatch.setattr(cli.time, "monotonic", lambda: t[0])
    quiet = cli._Progress(io.StringIO())
    tty = cli._Progress(_Terminal())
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
    rows.append(list(cli._IDENTITY[name] if name != "euler" else (0.0, 0.0, 0.0)))  # one good row at least
    text = "".join(" ".join(map(str, r)) + "\n" for r in rows)
    for to in ("matrix", "quat-xyzw", "axis-angle", "rotvec", "euler:YXY"):
        for mode in (["--on-error", "skip"], ["--on-error", "nan"], ["--strict", "--on-error", "nan"], []):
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
    assert r["input_check"]["note"].startswith("max |RᵀR − I| > 1.8e+308 (beyond float64's range), det = 1e+600:")
    assert r["input_check"]["frobenius_distance"] == math.sqrt(3) * 1e200


def test_reflections_are_refused_in_batch_mode(tmp_path):
    text = "1 0 0 0 1 0 0 0 1\n1 0 0 0 1 0 0 0 -1\n"
    rc, out, err = run("convert", "--from", "matrix", "--to", "quat-wxyz", stdin=text)
    assert (rc, out) == (2, "")
    assert err == "rigidkit: error: <stdin>:2: not a rotation matrix: det = -1 (a reflection: rotations have det = +1)\n"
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
    assert err.splitlines()[-1] == "rigidkit: wrote as nan 2 of 5 rows"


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
    assert f"at most\n{cli.MAX_LINE} characters" in out or f"at most {cli.MAX_LINE} characters" in out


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
    pieces = list(cli._lines(io.StringIO("x" * (50 * cli.MAX_LINE) + "\n1 0 0 0\n")))
    assert [(n, t) for n, t, _ in pieces] == [(1, None), (2, "1 0 0 0\n")]
    assert max(len(start) for _, _, start in pieces) <= cli.MAX_LINE + 1
