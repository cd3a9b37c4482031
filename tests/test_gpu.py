"""The coverage of tests/test_coverage.py on a GPU: every public function and
object method on CUDA torch, JAX on a GPU and CuPy, float32 and float64,
where this machine has one (skipped otherwise).

A case must keep the array on its device (``Backend.check`` compares the
result's device with the input's) and agree with NumPy within the same
``K_EPS`` as on the CPU.  The CPU table's xfails (``test_coverage.XFAIL``) are
expected on the GPU twin of their backend too, but not strictly: nothing has
measured them on a GPU yet, and a case that passes there is no error.
Anything else that fails is one.
"""

from __future__ import annotations

import pytest

import test_coverage as tc
from backends import GPU_BACKENDS

GPU = [b for b in GPU_BACKENDS if b.available()]

# The CPU column whose xfails a GPU backend shares.
CPU_TWIN = {
    "torch cuda f32": "torch f32",
    "torch cuda f64": "torch f64",
    "jax gpu f32": "jax f32",
    "jax gpu f64": "jax f64",
    "cupy f32": "array_api_strict",  # another Array API array that is not NumPy's
    "cupy f64": "array_api_strict",
}


def _params():
    for case in tc.CASES:
        for b in GPU:
            reason = tc.xfail_reason(case.name, CPU_TWIN[b.name])
            marks = [pytest.mark.xfail(strict=False, reason=reason)] if reason else []
            yield pytest.param(case.name, b, id=f"{case.name}-{b.id}", marks=marks)


@pytest.mark.skipif(not GPU, reason="no GPU: CUDA torch, JAX on a GPU and CuPy need one")
@pytest.mark.parametrize(("case", "backend"), list(_params()) or [pytest.param(None, None, id="no-gpu")])
def test_gpu_coverage(case, backend):
    res = tc.run_case(tc.BY_CASE[case], backend)
    assert res.status == "ok", res.why


def test_gpu_twins_cover_every_gpu_backend():
    assert set(CPU_TWIN) == {b.name for b in GPU_BACKENDS}
    assert set(CPU_TWIN.values()) <= set(tc.BACKEND_NAMES)
