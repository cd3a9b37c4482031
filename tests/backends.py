"""The array backends the suite runs through, one description each.

A :class:`Backend` knows how to make an array of a dtype from a NumPy array
(``asarray``), how to bring one back to NumPy for comparison (``to_numpy``)
and what a result must be to count as "kept on the backend"
(``check``: the array type, the dtype and the device of the input, never a
silent NumPy array).  ``BACKENDS`` lists the CPU ones (NumPy,
array_api_strict, torch f32/f64, JAX f32/f64, Dask) and, when present, CuPy,
CUDA torch and JAX on a GPU; ``available()`` says whether this machine has
one.  ``tests/conftest.py`` turns them into the ``xp`` fixture.

JAX's float64 needs ``jax_enable_x64``: it is switched on here, once, before
any JAX array exists (float32 arrays stay float32 with it on).
"""

from __future__ import annotations

import functools
import glob
import importlib
from dataclasses import dataclass

import numpy as np


@functools.cache
def _module(name):
    try:
        mod = importlib.import_module(name)
    except ImportError:
        return None
    if name == "jax":
        mod.config.update("jax_enable_x64", True)
    return mod


def _device_of(a):
    """The device of an array in array_api_compat's words ("cpu" for NumPy and Dask)."""
    compat = importlib.import_module("array_api_compat")
    return compat.device(a)


@dataclass(frozen=True)
class Backend:
    """One array library at one float dtype (``precision``: "f32" or "f64")."""

    name: str  # the column of the coverage table: "torch f32", ...
    library: str  # "numpy", "array_api_strict", "torch", "jax", "dask", "cupy"
    precision: str
    device: str = "cpu"  # "cpu", "cuda", "gpu"
    gpu: bool = False

    def __str__(self):
        return self.name

    @property
    def id(self):
        return self.name.replace(" ", "-")

    @property
    def np_dtype(self):
        """The NumPy dtype of the same precision: the reference's."""
        return np.dtype(np.float32 if self.precision == "f32" else np.float64)

    def module(self):
        return _module({"dask": "dask.array", "jax": "jax"}.get(self.library, self.library))

    def available(self):
        """Whether this machine can run the backend (library installed, device present)."""
        if self.gpu and not glob.glob("/dev/nvidia[0-9]*"):
            return False  # no NVIDIA device node: no need to import torch or JAX to know
        if self.library != "numpy" and _module("array_api_compat") is None:
            return False
        mod = self.module()
        if mod is None:
            return False
        if self.library == "torch" and self.device == "cuda":
            return bool(mod.cuda.is_available())
        if self.library == "jax":
            try:
                return bool(mod.devices("gpu")) if self.gpu else True
            except RuntimeError:  # no GPU platform
                return False
        if self.library == "cupy":
            try:
                return mod.cuda.runtime.getDeviceCount() > 0
            except Exception:  # noqa: BLE001 (no driver, no device: CuPy raises its own errors)
                return False
        return True

    # -- the three things a test needs ---------------------------------------

    def dtype(self, kind="float"):
        """The backend's own dtype object for ``kind`` ("float" at this
        precision, or a NumPy dtype name such as "bool" or "int8")."""
        name = {"f32": "float32", "f64": "float64"}[self.precision] if kind == "float" else np.dtype(kind).name
        mod = self.module()
        if self.library in ("numpy", "dask", "cupy"):
            return np.dtype(name)
        if self.library == "jax":
            return np.dtype(name)  # JAX's dtypes are NumPy's
        return getattr(mod, name)  # torch, array_api_strict

    def asarray(self, a):
        """``a`` (array-like) on this backend: floats at this precision,
        other dtypes (bool, int) kept."""
        a = np.asarray(a)
        if a.dtype.kind == "f":
            a = a.astype(self.np_dtype)
        mod = self.module()
        lib = self.library
        if lib == "numpy":
            return a
        if lib == "array_api_strict":
            return mod.asarray(a)
        if lib == "torch":
            return mod.asarray(a.copy(), device=self.device)
        if lib == "jax":
            dev = mod.devices("gpu")[0] if self.gpu else mod.devices("cpu")[0]
            return mod.device_put(mod.numpy.asarray(a), dev)
        if lib == "dask":
            # Two chunks along a first axis longer than 6 (a batch axis: no
            # core axis is longer than a twist's 6), every other axis whole,
            # as a gufunc's core axes must be.
            split = a.ndim and a.shape[0] > 6
            chunks = ((a.shape[0] + 1) // 2 if split else a.shape[0], *a.shape[1:]) if a.ndim else ()
            return mod.from_array(a, chunks=chunks)
        if lib == "cupy":
            return mod.asarray(a)
        raise AssertionError(lib)

    def to_numpy(self, a):
        """A result of this backend as a NumPy array (computing Dask)."""
        lib = self.library
        if lib == "dask":
            return np.asarray(a.compute())
        if lib == "torch":
            return a.detach().cpu().numpy()
        if lib == "cupy":
            return self.module().asnumpy(a)
        if lib == "array_api_strict":
            return np.asarray(a)
        return np.asarray(a)

    def array_type(self):
        mod = self.module()
        return {
            "numpy": np.ndarray,
            "array_api_strict": type(mod.asarray(0.0)) if self.library == "array_api_strict" else None,
            "torch": getattr(mod, "Tensor", None),
            "jax": getattr(mod, "Array", None),
            "dask": getattr(mod, "Array", None),
            "cupy": getattr(mod, "ndarray", None),
        }[self.library]

    def check(self, out, np_dtype):
        """Why ``out`` is not this backend's array of the dtype that matches
        ``np_dtype`` on the input's device, or None if it is.  A NumPy scalar
        counts as a NumPy array (a gufunc's 0-d result)."""
        want = self.array_type()
        ok_type = isinstance(out, want) or (self.library == "numpy" and isinstance(out, np.generic))
        if not ok_type:
            return f"type {type(out).__module__}.{type(out).__name__}, not {want.__module__}.{want.__name__}"
        np_dtype = np.dtype(np_dtype)
        kind = "float" if np_dtype.kind == "f" else np_dtype.name
        if self.library in ("numpy", "dask", "cupy", "jax"):
            if np.dtype(out.dtype) != (self.np_dtype if kind == "float" else np_dtype):
                return f"dtype {out.dtype}, not {self.dtype(kind)} (NumPy: {np_dtype})"
        elif out.dtype != self.dtype(kind):
            return f"dtype {out.dtype}, not {self.dtype(kind)} (NumPy: {np_dtype})"
        if self.library == "dask":
            meta = getattr(out, "_meta", None)
            if not isinstance(meta, np.ndarray):
                return f"a Dask array of {type(meta).__name__} blocks"
            return None
        if self.library != "numpy":
            got, expected = _device_of(out), _device_of(self.asarray(np.zeros(1)))
            if got != expected:
                return f"device {got}, not {expected}"
        return None


CPU_BACKENDS = [
    Backend("numpy", "numpy", "f64"),
    Backend("array_api_strict", "array_api_strict", "f64"),
    Backend("torch f32", "torch", "f32"),
    Backend("torch f64", "torch", "f64"),
    Backend("jax f32", "jax", "f32"),
    Backend("jax f64", "jax", "f64"),
    Backend("dask", "dask", "f64"),
]
GPU_BACKENDS = [
    Backend("torch cuda f32", "torch", "f32", device="cuda", gpu=True),
    Backend("torch cuda f64", "torch", "f64", device="cuda", gpu=True),
    Backend("jax gpu f32", "jax", "f32", device="gpu", gpu=True),
    Backend("jax gpu f64", "jax", "f64", device="gpu", gpu=True),
    Backend("cupy f32", "cupy", "f32", device="cuda", gpu=True),
    Backend("cupy f64", "cupy", "f64", device="cuda", gpu=True),
]
BACKENDS = CPU_BACKENDS + GPU_BACKENDS
BY_NAME = {b.name: b for b in BACKENDS}
