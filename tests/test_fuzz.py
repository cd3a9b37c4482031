"""The fuzz families of tests/fuzz.py against the rules of issue 10.

For every public gufunc-backed function (every row of test_shapes.CASES), in
float32 and float64, on inputs that span the dtype's whole range:

- a call raises nothing but ValueError or TypeError, with a message that
  names its reason: never the generic "a kernel rejected an element", never
  an internal kernel's name; and it warns of nothing (pytest turns warnings
  into errors for the whole suite);
- a batch gives bit for bit the results of its elements called alone, in a
  strided layout as in a contiguous one, and a batch with bad elements raises
  the error of the element it names, as that element alone does;
- the answer, or the exception, is the same at 1, 2 and 8 threads.

The families are small here (CI); benchmarks/fuzz_long.py runs them longer.
"""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
import pathlib

import numpy as np
import pytest

import fuzz
import rigidkit as rk

FLOATS = [np.float32, np.float64]
SEED = 10  # the number; any seed must pass
N = 128
# The alone-and-batched test runs more: seed 3 at 256 elements once found a
# batch whose lanes differed from the same elements alone (a lane block
# rescaled as a whole because one of its lanes overflowed).
FAMILY_RUNS = [(SEED, N), (3, 256)]
# Four of the kernels' smallest chunks (65536 elements): 1, 2 and 4 chunks at 1, 2 and 8 threads.
THREAD_BATCH = 4 * 65536
_INDEX = re.compile(r"at batch index \((\d+),\)")


def _alone(case, args):
    return [fuzz.outcome(case.func, tuple(a[i] for a in args)) for i in range(len(args[0]))]


def _finite(args, i):
    return all(np.isfinite(a[i]).all() for a in args)


@pytest.mark.parametrize("seed, n", FAMILY_RUNS, ids=lambda x: str(x))
@pytest.mark.parametrize("dtype", FLOATS, ids=lambda d: np.dtype(d).name)
@pytest.mark.parametrize("case", fuzz.CASES, ids=str)
def test_family_alone_and_batched(case, dtype, seed, n):
    args = fuzz.family(case, seed, n, dtype)
    alone = _alone(case, args)
    problems = []
    for i, o in enumerate(alone):
        if o[0] == "error":
            problems += fuzz.check_message(case.name, o[2], _finite(args, i))
    assert not problems, "\n".join(problems[:10])

    good = [i for i, o in enumerate(alone) if o[0] == "ok"]
    assert len(good) >= n // 4, "the family should be mostly valid input"
    # The valid elements as one batch: each element's bits as alone.
    batch = fuzz.outcome(case.func, tuple(a[good] for a in args))
    assert batch[0] == "ok", batch
    expect = np.stack([np.frombuffer(alone[i][3], dtype=batch[1]).reshape(alone[i][2]) for i in good])
    got = np.frombuffer(batch[3], dtype=batch[1]).reshape(batch[2])
    assert got.tobytes() == expect.tobytes(), "a batch differs from its elements called alone"
    # ... and in a strided layout (every other element of a larger buffer).
    strided = []
    for a in args:
        buf = np.zeros((2 * len(good), *a.shape[1:]), a.dtype)
        buf[::2] = a[good]
        strided.append(buf[::2])
    assert fuzz.outcome(case.func, tuple(strided)) == batch

    # The whole family as one batch: the error of the element it names.
    whole = fuzz.outcome(case.func, args)
    if len(good) == n:
        assert whole == batch
        return
    assert whole[0] == "error", "a batch with invalid elements must raise"
    named = _INDEX.search(whole[2])
    assert named, f"a batch error must name its batch index: {whole[2]}"
    i = int(named.group(1))
    assert alone[i][0] == "error"
    assert (whole[1], fuzz.strip_index(whole[2])) == (alone[i][1], alone[i][2])


_THREADS_SCRIPT = r"""
import json, sys
sys.path.insert(0, {tests!r})
import numpy as np
import fuzz
out = {{}}
for case in fuzz.CASES:
    for dtype in (np.float32, np.float64):
        args = fuzz.family(case, {seed}, {n}, dtype)
        alone = [fuzz.outcome(case.func, tuple(a[i] for a in args)) for i in range(len(args[0]))]
        # The whole family; its valid elements; and the elements rejected for
        # what the kernel computed (an overflow), which input checks cannot
        # see: alone, their error can only come from the kernel's flag.
        subsets = [
            range(len(alone)),
            [i for i, o in enumerate(alone) if o[0] == "ok"],
            [i for i, o in enumerate(alone) if o[0] == "error" and fuzz.result_reason(o[2])],
        ]
        out[case.name + "/" + np.dtype(dtype).name] = [
            fuzz.digest(fuzz.outcome(case.func, fuzz.padded(case, tuple(a[list(s)] for a in args), {size})))
            for s in subsets if len(s)
        ]
print(json.dumps(out))
"""


def test_thread_count_changes_no_answer_and_no_exception():
    """Each family, followed by copies of one valid element up to 4·65536
    elements, gives the same results or the same exception at 1, 2 and 8
    threads.  The family sits in the first chunk, which the calling thread
    runs on one thread and a worker runs on several: an invalid element must
    be reported from either.  RIGIDKIT_NUM_THREADS is read once per process,
    so each count runs in its own interpreter."""
    tests = str(pathlib.Path(__file__).resolve().parent)
    code = _THREADS_SCRIPT.format(tests=tests, seed=SEED, n=N, size=THREAD_BATCH)
    runs = {}
    for threads in ("1", "2", "8"):
        env = dict(os.environ, RIGIDKIT_NUM_THREADS=threads, PYTHONWARNINGS="error")
        proc = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True)
        assert proc.returncode == 0, proc.stderr[-3000:]
        runs[threads] = json.loads(proc.stdout)
    differ = [key for key in runs["1"] if not (runs["1"][key] == runs["2"][key] == runs["8"][key])]
    assert not differ, f"results or exceptions depend on the thread count: {differ}"
    assert set(runs["1"]) == {f"{c.name}/{d}" for c in fuzz.CASES for d in ("float32", "float64")}


# --------------------------------------------------------------------------
# Options: bad values are named errors, never IndexError or a silent answer.
# --------------------------------------------------------------------------

BAD_TOLS = [np.array([1e-6]), [[1e-6]], -1.0, float("nan"), "1e-6"]


@pytest.mark.parametrize("tol", BAD_TOLS, ids=repr)
@pytest.mark.parametrize("case", [c for c in fuzz.CASES if c.name in fuzz.TAKES_TOL], ids=str)
def test_bad_tolerance_is_a_named_error(case, tol):
    args = fuzz.family(case, SEED, 4, np.float64)
    with pytest.raises((ValueError, TypeError)) as err:
        case.func(*(a[0] for a in args), tol=tol)
    assert "tol" in str(err.value)
    assert not fuzz.check_message(case.name, str(err.value), True)


DEGREE_FUNCS = [
    lambda d: rk.rotx(90, degrees=d),
    lambda d: rk.matrix_from_euler([90, 0, 0], "ZYX", degrees=d),
    lambda d: rk.euler_from_matrix(np.eye(3), "ZYX", degrees=d),
    lambda d: rk.cylindrical_from_cartesian([1.0, 1.0, 0.0], degrees=d),
    lambda d: rk.matrix_from_axis_angle(90, [0.0, 0.0, 1.0], degrees=d),
    lambda d: rk.rotvec_from_quat([1.0, 0.0, 0.0, 0.0], degrees=d),
    lambda d: rk.euler_solutions(np.eye(3), "ZYX", degrees=d),
    lambda d: rk.quat_from_axis_angle(90, [0.0, 0.0, 1.0], degrees=d),
    lambda d: rk.Rotation.identity().magnitude(degrees=d),
]


@pytest.mark.parametrize("value", ["False", "True", 1, 0.0, None, np.array([True, False])], ids=repr)
@pytest.mark.parametrize(
    "call",
    DEGREE_FUNCS,
    ids=["rotx", "matrix_from_euler", "euler_from_matrix", "cylindrical", "matrix_from_axis_angle", "rotvec_from_quat", "euler_solutions", "quat_from_axis_angle", "Rotation.magnitude"],
)
def test_degrees_must_be_a_bool(call, value):
    with pytest.raises(TypeError, match="degrees"):
        call(value)


# --------------------------------------------------------------------------
# Objects built from the same families.
# --------------------------------------------------------------------------

_ROT_KINDS = {"rot": rk.Rotation.from_matrix, "quat": rk.Rotation.from_quat_wxyz, "vec": rk.Rotation.from_rotvec}
_METHODS = [
    ("as_matrix", lambda r, o, v: r.as_matrix()),
    ("as_quat_xyzw", lambda r, o, v: r.as_quat_xyzw()),
    ("as_axis_angle", lambda r, o, v: r.as_axis_angle()),
    ("as_rotvec_deg", lambda r, o, v: r.as_rotvec(degrees=True)),
    ("as_euler", lambda r, o, v: r.as_euler("zyz")),
    ("magnitude", lambda r, o, v: r.magnitude()),
    ("inv", lambda r, o, v: r.inv().as_quat_wxyz()),
    ("compose", lambda r, o, v: (r @ o).as_quat_wxyz()),
    ("apply", lambda r, o, v: r.apply(v) if hasattr(r, "apply") else (r @ rk.Vector(v)).coords),
    ("angle_between", lambda r, o, v: r.angle_between(o)),
    ("isclose", lambda r, o, v: r.isclose(o)),
    ("slerp", lambda r, o, v: r.slerp(o, 0.25).as_quat_wxyz()),
]


@pytest.mark.parametrize("kind", sorted(_ROT_KINDS))
def test_rotation_objects_on_the_families(kind):
    rng = np.random.default_rng(SEED)
    data = fuzz.operand(kind, rng, N, np.float64)
    other = rk.Rotation.from_quat_wxyz(rng.standard_normal(4))
    vectors = fuzz.operand("vec", rng, N, np.float64)
    problems, made = [], 0
    for i in range(N):
        try:
            r = _ROT_KINDS[kind](data[i])
        except (ValueError, TypeError) as err:
            problems += fuzz.check_message(f"Rotation from {kind}", str(err), bool(np.isfinite(data[i]).all()))
            continue
        made += 1
        for name, method in _METHODS:
            try:
                method(r, other, vectors[i])
            except (ValueError, TypeError) as err:
                problems += fuzz.check_message(f"Rotation.{name}", str(err), bool(np.isfinite(vectors[i]).all()))
    assert not problems, "\n".join(problems[:10])
    assert made >= N // 4


def test_pose_objects_on_the_families():
    rng = np.random.default_rng(SEED)
    T = fuzz.operand("tf", rng, N, np.float64)
    p = fuzz.operand("vec", rng, N, np.float64)
    other = rk.Pose.from_matrix(rk.transform_from(rk.rotz(0.3), [1.0, 2.0, 3.0]))
    problems, made = [], 0
    for i in range(N):
        try:
            X = rk.Pose.from_matrix(T[i])
        except (ValueError, TypeError) as err:
            problems += fuzz.check_message("Pose.from_matrix", str(err), bool(np.isfinite(T[i]).all()))
            continue
        made += 1
        for name, method in [
            ("inv", lambda: X.inv().as_matrix()),
            ("compose", lambda: (X @ other).as_matrix()),
            ("apply", lambda: (X @ rk.Point(p[i])).coords),
            ("log", lambda: X.log()),
            ("interp", lambda: X.interp(other, 0.5).as_matrix()),
            ("isclose", lambda: X.isclose(other)),
        ]:
            try:
                method()
            except (ValueError, TypeError) as err:
                problems += fuzz.check_message(f"Pose.{name}", str(err), bool(np.isfinite(p[i]).all()))
    assert not problems, "\n".join(problems[:10])
    assert made >= N // 8
