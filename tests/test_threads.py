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
