"""Rotation matrices on the Array API: the same functions as
``_kernels/gu_matrix.cpp``, plus the matrix functions that have no kernel
(the SVD projection, the symmetric/skew split, stacking axes)."""

from __future__ import annotations

import math

import numpy as np

from .._kernels._gufuncs import ROTATION_ENTRY_BOUND  # the rotation test's bound on |R_ij| (matrix.hpp)
from .._policy import dask_blocks, is_dask_namespace
from ._common import all_finite, common, nan_where, namespace


def stack_matrix(xp, rows):
    """A (..., 3, 3) array from nine (...) arrays, row-major."""
    return xp.stack([xp.stack(rows[3 * i : 3 * i + 3], axis=-1) for i in range(3)], axis=-2)


def _finite_or_zero(xp, a, ok, core_ndim):
    """``a`` with its invalid elements (``ok`` False) zeroed, so that the
    arithmetic on them raises no floating-point warnings; they are replaced
    by NaN at the end."""
    for _ in range(core_ndim):
        ok = ok[..., None]
    return xp.where(ok, a, xp.zeros_like(a))


def elementary(angle, axis, degrees=False):
    xp, (a,) = common(angle)
    ok = xp.isfinite(a)
    a = xp.where(ok, a, xp.zeros_like(a))
    if degrees:
        s, c = sincos_deg(xp, a)
    else:
        s, c = xp.sin(a), xp.cos(a)
    one, zero = xp.ones_like(a), xp.zeros_like(a)
    if axis == "x":
        rows = [one, zero, zero, zero, c, -s, zero, s, c]
    elif axis == "y":
        rows = [c, zero, s, zero, one, zero, -s, zero, c]
    else:
        rows = [c, -s, zero, s, c, zero, zero, zero, one]
    return nan_where(xp, ok, stack_matrix(xp, rows), 2)


def sincos_deg(xp, x):
    """sin and cos of x degrees, exact at multiples of 90 (see numerics.hpp).

    The standard has no fmod: angles of at most one turn are used as they
    are, larger ones are reduced with ``remainder`` into (−180, 180], which is
    exact except within an ulp of 360 of a multiple of 360."""
    r = xp.remainder(x, 360.0)
    r = xp.where(r > 180.0, r - 360.0, r)
    r = xp.where(xp.abs(x) < 360.0, x, r)
    q = xp.round(r / 90.0)
    y = r - q * 90.0
    a = y * (math.pi / 180.0)
    # sin 45° = cos 45° = fl(√½), as in numerics.hpp (sin fl(π/4) rounds below).
    ca = xp.cos(a)
    sa = xp.where(xp.abs(y) == 45.0, xp.where(y < 0, 0.0 - ca, ca), xp.sin(a))
    # The quadrant as a float (0, 1, 2, 3 exactly, |q| <= 2): an int64 cast
    # warns on JAX without x64 and truncates there.
    k = xp.remainder(q, 4.0)
    msa, mca = 0.0 - sa, 0.0 - ca  # +0, not −0, for exact zeros
    s = xp.where(k == 0, sa, xp.where(k == 1, ca, xp.where(k == 2, msa, mca)))
    c = xp.where(k == 0, ca, xp.where(k == 1, msa, xp.where(k == 2, mca, sa)))
    return s, c


def matrix_mul(A, B):
    xp, (A, B) = common(A, B)
    okA, okB = all_finite(xp, A, 2), all_finite(xp, B, 2)
    A, B = _finite_or_zero(xp, A, okA, 2), _finite_or_zero(xp, B, okB, 2)
    return nan_where(xp, okA & okB, xp.matmul(A, B), 2)


def matrix_apply(A, v):
    xp, (A, v) = common(A, v)
    okA, okv = all_finite(xp, A, 2), all_finite(xp, v, 1)
    A, v = _finite_or_zero(xp, A, okA, 2), _finite_or_zero(xp, v, okv, 1)
    return nan_where(xp, okA & okv, xp.matmul(A, v[..., None])[..., 0], 1)


def matrix_inv(R, tol):
    xp, (R,) = common(R)
    return nan_where(xp, is_rotation(R, tol), xp.matrix_transpose(R), 2)


def skew(v):
    xp, (v,) = common(v)
    x, y, z = v[..., 0], v[..., 1], v[..., 2]
    zero = xp.zeros_like(x)
    S = stack_matrix(xp, [zero, -z, y, z, zero, -x, -y, x, zero])
    return nan_where(xp, all_finite(xp, v, 1), S, 2)


def vee(S):
    xp, (S,) = common(S)
    ok = all_finite(xp, S, 2)
    S = _finite_or_zero(xp, S, ok, 2)
    v = xp.stack(
        [(S[..., 2, 1] - S[..., 1, 2]) * 0.5, (S[..., 0, 2] - S[..., 2, 0]) * 0.5, (S[..., 1, 0] - S[..., 0, 1]) * 0.5],
        axis=-1,
    )
    return nan_where(xp, ok, v, 1)


def rotation_deviation(R):
    """(max |RᵀR − I|, det R) per matrix as the rotation test sees it: (inf,
    NaN) beyond its entry bound; NaN for non-finite R."""
    xp, (R,) = common(R)
    ok = all_finite(xp, R, 2)
    R = _finite_or_zero(xp, R, ok, 2)
    # Entries beyond the rotation test's bound: (inf, NaN), as the kernel
    # (ROTATION_ENTRY_BOUND, kRotationEntryBound in matrix.hpp), before RᵀR
    # can overflow the dtype.
    big = xp.max(xp.reshape(xp.abs(R), (*R.shape[:-2], 9)), axis=-1) > ROTATION_ENTRY_BOUND
    R = xp.where(big[..., None, None], xp.zeros_like(R), R)
    G = xp.matmul(xp.matrix_transpose(R), R)
    eye = xp.eye(3, dtype=R.dtype)
    err = xp.max(xp.reshape(xp.abs(G - eye), (*G.shape[:-2], 9)), axis=-1)
    det = xp.linalg.det(R) if hasattr(xp, "linalg") else det3(R)
    err = xp.where(big, xp.asarray(float("inf"), dtype=R.dtype), err)
    det = xp.where(big, xp.asarray(float("nan"), dtype=R.dtype), det)
    out = xp.stack([err, det], axis=-1)
    return nan_where(xp, ok, out, 1)


def _deviation_from(xp, R, one):
    """(max |RᵀR − I|, det R) with ``one`` in place of 1 on I's diagonal, in
    the kernel's order (deviation_from in matrix.hpp)."""
    c = [[R[..., k, i] for k in range(3)] for i in range(3)]  # c[i]: column i
    err = None
    for i in range(3):
        for j in range(i, 3):
            d = c[i][0] * c[j][0] + c[i][1] * c[j][1] + c[i][2] * c[j][2]
            d = xp.abs(d - one if i == j else d)
            err = d if err is None else xp.maximum(err, d)
    return err, _det_of_columns(c)


def _det_of_columns(c):
    """det = c0 · (c1 × c2) from the columns ``c[i][k]`` = R[..., k, i], in
    the kernel's order (matrix.hpp)."""
    return (
        c[0][0] * (c[1][1] * c[2][2] - c[1][2] * c[2][1])
        + c[0][1] * (c[1][2] * c[2][0] - c[1][0] * c[2][2])
        + c[0][2] * (c[1][0] * c[2][1] - c[1][1] * c[2][0])
    )


def det3(R):
    """det R per 3×3 matrix, in the kernel's order (for namespaces without
    ``linalg``, and where the sign must be the kernel's)."""
    return _det_of_columns([[R[..., k, i] for k in range(3)] for i in range(3)])


def _pow2_below(xp, m):
    """2^⌊log2 m⌋ for m > 0, capped at the largest power of two of m's dtype
    (log2 of the largest finite number rounds up to the exponent past it):
    m divided by it lies in [1/2, 2), exactly, as numerics.hpp scales."""
    emax = float(math.frexp(float(xp.finfo(m.dtype).max))[1] - 1)
    e = xp.minimum(xp.floor(xp.log2(m)), xp.asarray(emax, dtype=m.dtype))
    return xp.pow(xp.asarray(2.0, dtype=m.dtype), e)


def orthonormality(R):
    """(max |RᵀR − I|, det R) of any finite R, the matrix's own values, as
    orthonormality_of_any in matrix.hpp: beyond the rotation test's entry
    bound from R = p·Rs (p a power of two, exact), RᵀR − I = p²(RsᵀRs − I/p²)
    and det R = p³ det Rs, so that only a value beyond the dtype's range is
    ±inf (p ≥ 2: each partial product is smaller than the result, so none
    overflows before it does); NaN for non-finite R."""
    xp, (R,) = common(R)
    ok = all_finite(xp, R, 2)
    R = _finite_or_zero(xp, R, ok, 2)
    m = xp.max(xp.reshape(xp.abs(R), (*R.shape[:-2], 9)), axis=-1)
    within = m <= ROTATION_ENTRY_BOUND
    one = xp.ones_like(m)
    # (log2 rounding up to the next power only puts max |Rs_ij| in [1/2, 1)
    # instead of [1, 2).)
    p = xp.where(within, one, _pow2_below(xp, xp.where(within, one, m)))
    # (NumPy's error state: an inf here is the answer, not an accident; it
    # also governs array_api_strict, which computes with NumPy.)
    with np.errstate(over="ignore", under="ignore"):
        err, det = _deviation_from(xp, R / p[..., None, None], (one / p) / p)
        out = xp.stack([(err * p) * p, ((det * p) * p) * p], axis=-1)
    return nan_where(xp, ok, out, 1)


def is_rotation(R, tol):
    dev = rotation_deviation(R)
    return (dev[..., 0] <= tol) & (dev[..., 1] > 0)


def sym_skew(A):
    """((A + Aᵀ)/2, (A − Aᵀ)/2) for square A (..., n, n); NaN for a matrix
    with a NaN or inf entry.  Entries beyond half the largest number are
    halved before the sum (exact), which then cannot overflow; the others
    are halved after it (halving a subnormal first would round)."""
    xp = namespace(A)
    ok = all_finite(xp, A, 2)
    A = _finite_or_zero(xp, A, ok, 2)
    At = xp.matrix_transpose(A)
    half_max = float(xp.finfo(A.dtype).max) / 2
    big = (xp.abs(A) > half_max) | (xp.abs(At) > half_max)
    A2, At2 = xp.where(big, A * 0.5, A), xp.where(big, At * 0.5, At)
    s, d = A2 + At2, A2 - At2
    sym = xp.where(big, s, s * 0.5)
    sk = xp.where(big, d, d * 0.5)
    return nan_where(xp, ok, sym, 2), nan_where(xp, ok, sk, 2)


def from_columns(x, y, z):
    xp, (x, y, z) = common(x, y, z)
    x, y, z = xp.broadcast_arrays(x, y, z)
    return xp.stack([x, y, z], axis=-1)


def project_to_rotation(M):
    """U diag(1, 1, det(U Vᵀ)) Vᵀ from the SVD M = U Σ Vᵀ (Higham 1989);
    NaN for a matrix with a NaN or inf entry (the SVD is given the identity
    there: LAPACK's does not converge on NaN).  Dask: block by block (Dask's
    SVD takes only one tall-and-skinny matrix)."""
    xp = namespace(M)
    if is_dask_namespace(xp):
        return dask_blocks(project_to_rotation, "(i,j)->(i,j)", M, output_dtypes=M.dtype)
    ok = all_finite(xp, M, 2)
    M = xp.where(ok[..., None, None], M, xp.eye(3, dtype=M.dtype))
    U, _, Vt = xp.linalg.svd(M)
    d = xp.linalg.det(xp.matmul(U, Vt))
    ones = xp.ones_like(d)
    sign = xp.where(d < 0, -ones, ones)
    D = xp.stack([ones, ones, sign], axis=-1)
    return nan_where(xp, ok, xp.matmul(U * D[..., None, :], Vt), 2)


def numerical_rank(M):
    """The rank of each finite 3×3 M to within rounding (int8), as
    :func:`rigidkit.numerical_rank` defines it: the singular values of M
    scaled by a power of two (exactly, so any finite M has them) above
    3 eps of the largest, and rank 2 for a full-rank M whose determinant
    (from its entries) and SVD disagree in sign."""
    xp = namespace(M)
    m = xp.max(xp.reshape(xp.abs(M), (*M.shape[:-2], 9)), axis=-1)
    Ms = M / _pow2_below(xp, xp.where(m > 0, m, xp.ones_like(m)))[..., None, None]
    U, S, Vt = xp.linalg.svd(Ms)
    eps = float(xp.finfo(M.dtype).eps)
    rank = xp.sum(xp.astype(S > S[..., :1] * (3 * eps), xp.int8), axis=-1, dtype=xp.int8)
    svd_sign = xp.sign(xp.linalg.det(U) * xp.linalg.det(Vt))
    disagree = (rank == 3) & (svd_sign != xp.sign(det3(Ms)))
    return xp.where(disagree, xp.asarray(2, dtype=xp.int8), rank)
