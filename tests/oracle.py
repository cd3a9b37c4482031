"""mpmath references at 50 digits, and the one table of error budgets.

Errors are measured in units of the dtype's eps: absolute for unit-scale
outputs (matrix entries, quaternion components), relative to |v| for rotated
vectors.  Every reference is computed from the floating-point input itself
(not from the value it was meant to be), so the budgets measure only
rigidkit's own rounding."""

from __future__ import annotations

import mpmath as mp
import numpy as np

mp.mp.dps = 50

# Error budgets in eps of the dtype, one row per function (DESIGN: ≤ 4 eps on
# unit-scale outputs, in every regime).
BUDGET = {
    "matrix_from_quat": 4,
    "quat_from_matrix": 4,
    "quat_mul": 4,
    "quat_apply": 4,
}


def _mpf(x):
    return mp.mpf(float(x))


def quat_unit(q):
    q = [_mpf(c) for c in q]
    n = mp.sqrt(sum(c * c for c in q))
    return [c / n for c in q]


def matrix_from_quat(q):
    """Exact R(q/|q|), row-major 3x3 list."""
    w, x, y, z = quat_unit(q)
    return [
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ]


def canonical(q):
    """The canonical sign (w > 0, or at w = 0 the first non-zero of x, y, z)."""
    for c in q:
        if c != 0:
            return q if c > 0 else [-d for d in q]
    return q


def quat_of_nearest_rotation(R):
    """Canonical quaternion of the rotation nearest to the float matrix R.

    The nearest rotation in the Frobenius norm maximises tr(Qᵀ R) over
    rotations Q, and tr(Q(q)ᵀ R) = qᵀ K q for the symmetric 4x4 K below, so
    its quaternion is K's top eigenvector (Bar-Itzhack, "New method for
    extracting the quaternion from a rotation matrix", 2000).  For an exact
    rotation it is the exact quaternion."""
    M = [[_mpf(R[i][j]) for j in range(3)] for i in range(3)]
    K = mp.matrix(
        [
            [M[0][0] + M[1][1] + M[2][2], M[2][1] - M[1][2], M[0][2] - M[2][0], M[1][0] - M[0][1]],
            [M[2][1] - M[1][2], M[0][0] - M[1][1] - M[2][2], M[0][1] + M[1][0], M[0][2] + M[2][0]],
            [M[0][2] - M[2][0], M[0][1] + M[1][0], M[1][1] - M[0][0] - M[2][2], M[1][2] + M[2][1]],
            [M[1][0] - M[0][1], M[0][2] + M[2][0], M[1][2] + M[2][1], M[2][2] - M[0][0] - M[1][1]],
        ]
    )
    E, Q = mp.eigsy(K)
    k = max(range(4), key=lambda i: E[i])
    q = [Q[i, k] for i in range(4)]
    n = mp.sqrt(sum(c * c for c in q))
    return canonical([c / n for c in q])


def quat_mul(p, q):
    a, b = quat_unit(p), quat_unit(q)
    return [
        a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
        a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
        a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
        a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0],
    ]


def quat_apply(q, v):
    R = matrix_from_quat(q)
    vv = [_mpf(c) for c in v]
    return [sum(R[i][j] * vv[j] for j in range(3)) for i in range(3)]


def abs_err_eps(got, ref, dtype):
    """max |got − ref| in eps of ``dtype`` (for unit-scale outputs)."""
    got = np.asarray(got, dtype=np.float64).ravel()
    ref = [mp.mpf(r) for r in np.asarray(ref, dtype=object).ravel()]
    eps = mp.mpf(float(np.finfo(dtype).eps))
    return float(max(abs(_mpf(g) - r) for g, r in zip(got, ref)) / eps)


def rel_err_eps(got, ref, scale, dtype):
    """max |got − ref| / scale in eps of ``dtype``."""
    return abs_err_eps(got, ref, dtype) / float(scale)
