"""Large batches are split across threads (RIGIDKIT_NUM_THREADS, default the
number of processors): the split must change no bit of any result, and an
invalid element in any thread's chunk must still raise."""

from __future__ import annotations

import hashlib
import os
import subprocess
import sys

import numpy as np
import pytest

import rigidkit as rk

N = 400_000  # several chunks of the 65536-element minimum


@pytest.fixture(scope="module")
def quats():
    return np.random.default_rng(0).standard_normal((N, 4))


@pytest.mark.parametrize(
    "func",
    [rk.matrix_from_quat, rk.quat_normalize, rk.rotvec_from_quat, lambda q: rk.quat_apply(q, q[:, 1:])],
    ids=["matrix_from_quat (lanes)", "quat_normalize (scalar)", "rotvec_from_quat", "quat_apply"],
)
def test_threaded_equals_sliced(func, quats):
    whole = func(quats)
    sliced = np.concatenate([func(quats[i : i + 1000]) for i in range(0, N, 1000)])  # one thread each
    assert whole.tobytes() == sliced.tobytes()


@pytest.mark.parametrize("where", [0, N // 2, N - 1])
def test_invalid_element_in_any_chunk_raises(quats, where):
    q = quats.copy()
    q[where] = np.nan
    with pytest.raises(ValueError, match=rf"NaN or inf at batch index \({where},\)"):
        rk.matrix_from_quat(q)


def test_thread_count_does_not_change_results(quats):
    code = (
        "import hashlib, numpy as np, rigidkit as rk;"
        f"q = np.random.default_rng(0).standard_normal(({N}, 4));"
        "print(hashlib.sha256(rk.matrix_from_quat(q).tobytes() + rk.rotvec_from_quat(q).tobytes()).hexdigest())"
    )
    digests = set()
    for threads in ("1", "3"):
        env = dict(os.environ, RIGIDKIT_NUM_THREADS=threads)
        out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
        digests.add(out.stdout.strip())
    here = hashlib.sha256(rk.matrix_from_quat(quats).tobytes() + rk.rotvec_from_quat(quats).tobytes()).hexdigest()
    assert digests == {here}


# Issue 10, item 13: an element whose intermediates overflowed (inf − inf)
# raised alone or on one thread, and came back as a silent NaN from a worker
# thread, whose floating-point flags were lost.  Whether an element is
# invalid is now decided per element (the kernel's mask, or an output that
# does not fit the dtype), never by the flags, so the answer and the
# exception are the same at every thread count.  Each family gets a batch of
# 4·65536 elements (several chunks) with one extreme element in the first
# chunk, which a worker thread takes, and one in the middle.
_EXTREME_FAMILIES = r"""
import hashlib, numpy as np, rigidkit as rk
n = 4 * 65536
big = 1e308
def batch(one, extreme, where=(0, n // 2)):
    a = np.tile(np.asarray(one, dtype=float), (n,) + (1,) * np.ndim(one))
    for i in where:
        a[i] = extreme
    return a
T = rk.transform_from(rk.rotz(3.0), [1.0, 2.0, 3.0])
T_big = rk.transform_from(rk.rotz(3.0), [big, -big, 0.5 * big])
T_over = rk.transform_from(rk.rotz(0.5), [1.7e308, 1.7e308, 0.0])
M_big = np.array([[big, -big, big], [1.0, 2.0, 3.0], [-big, big, big]])
families = {
    "quat_apply": lambda: rk.quat_apply(batch([1.0, 0, 0, 0], [1.0, 1, 1, 1]), batch([1.0, 1, 1], [big, -big, big])),
    "quat_apply_over": lambda: rk.quat_apply(batch([1.0, 0, 0, 0], [0.9238795325112867, 0, 0, 0.3826834323650898]),
                                             batch([1.0, 1, 1], [1.7e308, 1.7e308, 0])),
    "matrix_apply": lambda: rk.matrix_apply(batch(np.eye(3), M_big), batch([1.0, 1, 1], [1.0, 1.0, 0.5])),
    "matrix_mul": lambda: rk.matrix_mul(batch(np.eye(3), M_big), batch(np.eye(3), rk.rotz(0.3))),
    "matrix_mul_over": lambda: rk.matrix_mul(batch(np.eye(3), 1e200 * np.eye(3)), batch(np.eye(3), 1e200 * np.eye(3))),
    "transform_mul": lambda: rk.transform_mul(batch(T, T_big), batch(T, T_big)),
    "transform_apply": lambda: rk.transform_apply(batch(T, T_big), batch([1.0, 1, 1], [big, -big, -0.25 * big])),
    "transform_log": lambda: rk.transform_log(batch(T, T_big)),
    "transform_log_over": lambda: rk.transform_log(batch(T, T_over)),
    "axis_angle_apply": lambda: rk.axis_angle_apply(2.0, batch([1.0, 2, 3], [1.0, 2, 3]),
                                                    batch([1.0, 1, 1], [big, -big, big])),
    "transform_interp": lambda: rk.transform_interp(batch(np.eye(4), rk.transform_from(np.eye(3), [-big, big, 0.0])),
                                                    batch(T, T_big), 0.5),
}
for name, f in families.items():
    try:
        out = f()
        print(name, hashlib.sha256(np.ascontiguousarray(out).tobytes()).hexdigest(), np.isfinite(out).all())
    except ValueError as e:
        print(name, type(e).__name__, e)
"""


def test_extreme_elements_same_answer_at_every_thread_count():
    runs = {}
    for threads in ("1", "2", "8"):
        env = dict(os.environ, RIGIDKIT_NUM_THREADS=threads)
        out = subprocess.run(
            [sys.executable, "-c", _EXTREME_FAMILIES], env=env, capture_output=True, text=True, check=True
        )
        assert out.stderr == ""  # no warning either
        runs[threads] = out.stdout.splitlines()
    assert runs["1"] == runs["2"] == runs["8"]
    lines = dict(line.split(" ", 1) for line in runs["1"])
    assert len(lines) == 11
    # finite exact results are computed (no NaN or inf anywhere), exact overflows named
    for name, line in lines.items():
        if name.endswith("_over"):
            assert "the result overflows float64 at batch index (0,)" in line, line
        else:
            assert line.endswith("True"), line
