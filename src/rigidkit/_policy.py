"""What every layer applies to arrays alike (private): copying and joining
arrays in their own library (NumPy, Dask, any Array API array).
"""

from __future__ import annotations

import numpy as np


def copy_array(a):
    """A copy of ``a``, for NumPy, Dask and any Array API array."""
    if isinstance(a, np.ndarray):
        return a.copy()
    if hasattr(a, "__array_namespace__"):
        return a.__array_namespace__().asarray(a, copy=True)
    if hasattr(a, "copy"):  # Dask (which needs no array-api-compat for this)
        return a.copy()
    from ._xp import namespace

    return namespace(a).asarray(a, copy=True)


def concat_arrays(arrays, axis):
    """``arrays`` joined along ``axis``, in their own library."""
    a = arrays[0]
    if isinstance(a, np.ndarray):
        return np.concatenate(arrays, axis=axis)
    if type(a).__module__.partition(".")[0] == "dask":
        import dask.array as da

        return da.concatenate(arrays, axis=axis)
    from ._xp import namespace

    return namespace(a).concat(arrays, axis=axis)
