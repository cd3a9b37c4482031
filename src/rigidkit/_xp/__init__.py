"""rigidkit's functions written against the Array API standard.

The same function names as the gufuncs, the same arguments, the same maths:
this is the backend for torch, JAX, CuPy and any other Array API library
(GPU, autodiff), and on NumPy an independent implementation that the tests
compare with the compiled kernels.

Invalid elements (NaN, inf, a zero quaternion, a matrix that is not a
rotation) come back as NaN instead of raising: an exception would need the
data on the host (a device synchronisation) and cannot work under ``jit``.
"""

from __future__ import annotations

from . import axis_angle, coordinates, euler, matrices, poses, quaternions
from ._common import all_finite, asarray_float, common, namespace, nan_where, norm

__all__ = ["axis_angle", "coordinates", "euler", "matrices", "poses", "quaternions", "namespace", "asarray_float", "common", "nan_where", "all_finite", "norm"]
