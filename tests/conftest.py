"""Shared fixtures.

``xp``: one :class:`backends.Backend` per array library the suite runs
through (NumPy, array_api_strict, torch f32/f64, JAX f32/f64, Dask; CuPy,
CUDA torch and JAX on a GPU when this machine has one).  A test that takes
``xp`` makes its inputs with ``xp.asarray(numpy_array)``, compares with
``xp.to_numpy(result)`` and checks ``xp.check(result, numpy_dtype)`` (the
caller's array type, dtype and device).  A CPU backend whose library is not
installed is skipped; the GPU ones are listed only where a device is present.
"""

from __future__ import annotations

import pytest

from backends import CPU_BACKENDS, GPU_BACKENDS


def xp_params(backends):
    return [pytest.param(b, id=b.id) for b in backends]


def gpu_backends():
    return [b for b in GPU_BACKENDS if b.available()]


@pytest.fixture(params=xp_params(CPU_BACKENDS + gpu_backends()))
def xp(request):
    backend = request.param
    if not backend.available():
        pytest.skip(f"{backend.library} is not installed")
    return backend


def pytest_terminal_summary(terminalreporter, exitstatus, config):
    """The per-file counts of scipy's own tests run against rigidkit.scipy
    (tests/test_scipy_suite.py), when that test ran."""
    import sys

    mod = sys.modules.get("scipy_suite")
    if mod is None or not mod.RESULTS:
        return
    terminalreporter.section("scipy.spatial.transform's tests on rigidkit.scipy")
    for line in mod.summary_lines(mod.RESULTS):
        terminalreporter.write_line(line)
