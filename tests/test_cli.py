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
        assert np.allclose(rk.matrix_from_euler(row, "ZYX", degrees=degrees), R, atol=8 * np.finfo(float).eps)


def test_json_numbers_are_repr_digits():
    # "-2e-3": a negative number in exponent notation is a value, not an option
    rc, out, err = run("convert", "--rotvec", "0.1", "-2e-3", "0.3", "--json", "--digits", "3")
    assert rc == 0, err
    r = json.loads(out)
    v = rk.rotvec_from_matrix(rk.matrix_from_rotvec([0.1, -2e-3, 0.3]))
    assert r["rotvec"] == v.tolist()  # --digits is for display; JSON keeps every digit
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
