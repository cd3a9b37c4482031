"""Rotation matrices: elementary rotations, direction cosines, the rotation
test and the nearest rotation, composition and change of coordinates, chains,
and the skew-symmetric map.

A rotation matrix ``R_AB`` (the lecture's ᴬR_B) is the orientation of frame B
relative to frame A: its columns are B's unit axes expressed in A, it changes
coordinates ``p_A = R_AB @ p_B``, and it is the operator that rotates a vector
expressed in A.  Matrices act on column vectors; arrays have shape
``(..., 3, 3)`` and every function broadcasts over the leading dimensions.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from . import _dispatch, _errors, _policy, _registry
from . import _xp

__all__ = [
    "rotx",
    "roty",
    "rotz",
    "matrix_mul",
    "matrix_inv",
    "matrix_apply",
    "matrix_from_axes",
    "direction_cosines",
    "is_rotation",
    "rotation_tolerance",
    "project_to_rotation",
    "chain_apply",
    "chain_cost",
    "skew",
    "vee",
    "sym_skew",
    "orthonormality",
    "numerical_rank",
]

_call = _dispatch.call
_Invalid = _dispatch.InvalidInput
_ROWS = _registry.ROWS
_tol = _policy.tolerance


def rotation_tolerance(dtype=np.float64):
    """The default tolerance of :func:`is_rotation` and of every function
    that requires a rotation matrix: ``sqrt(eps)`` of the dtype.

    ``sqrt(eps)`` (1.5e-8 for float64, 3.5e-4 for float32) accepts matrices
    that carry rounding from long chains of products or from text written
    with 8 or more significant digits, and rejects matrices that were never
    rotations.  A matrix accepted with orthonormality error δ gives results
    within about δ of those of its nearest rotation.

    Examples
    --------
    >>> import numpy as np, rigidkit as rk
    >>> float(rk.rotation_tolerance(np.float64)) == float(np.sqrt(np.finfo(np.float64).eps))
    True
    """
    return _policy.rotation_tolerance(dtype)


def _elementary(name, axis_letter):
    r = _ROWS[name]

    def rot(angle, /, *, degrees=False):
        if degrees is not False and degrees is not True:  # identity tests: the fast path pays nothing
            degrees = _errors.flag(name, "degrees", degrees)
        uf, xf = (r.uf_deg, r.xp_deg) if degrees else (r.uf, r.xp)
        try:
            return _call(uf, xf, angle)
        except _Invalid:
            r.invalid(uf, (angle,))

    rot.__name__ = rot.__qualname__ = name
    rot.__doc__ = f"""Elementary rotation R_{axis_letter}(θ) about the {axis_letter} axis.

    Signature: ()->(3,3)

    Parameters
    ----------
    angle : array_like, shape (...)
        θ, positive counter-clockwise about +{axis_letter} (right-hand rule).
    degrees : bool, optional
        ``angle`` is in degrees.  Multiples of 90° give exact zeros and ones.

    Returns
    -------
    ndarray, shape (..., 3, 3)
        R_{axis_letter}(θ), with R_{axis_letter}(−θ) = R_{axis_letter}(θ)ᵀ.

    Raises
    ------
    ValueError
        If ``angle`` is NaN or infinite.
    """
    return rot


rotx = _registry.checked(_elementary("rotx", "x"))
roty = _registry.checked(_elementary("roty", "y"))
rotz = _registry.checked(_elementary("rotz", "z"))
rotx.__doc__ += """
    Examples
    --------
    >>> import rigidkit as rk
    >>> rk.rotx(90, degrees=True)
    array([[ 1.,  0.,  0.],
           [ 0.,  0., -1.],
           [ 0.,  1.,  0.]])
    """
roty.__doc__ += """
    Examples
    --------
    >>> import rigidkit as rk
    >>> rk.roty(90, degrees=True)
    array([[ 0.,  0.,  1.],
           [ 0.,  1.,  0.],
           [-1.,  0.,  0.]])
    """
rotz.__doc__ += """
    Examples
    --------
    >>> import rigidkit as rk
    >>> rk.rotz(90, degrees=True)
    array([[ 0., -1.,  0.],
           [ 1.,  0.,  0.],
           [ 0.,  0.,  1.]])
    """


@_registry.checked
def matrix_mul(R_AB, R_BC, /):
    """Compose rotations: ``R_AC = R_AB @ R_BC`` (the chain rule ᴬR_B ᴮR_C = ᴬR_C).

    Signature: (3,3),(3,3)->(3,3)

    The product is plain matrix algebra: the operands are not checked to be
    rotations (use :func:`is_rotation`), only to be finite.

    Parameters
    ----------
    R_AB, R_BC : array_like, shape (..., 3, 3)
        Orientation of B in A and of C in B; batch shapes broadcast.

    Returns
    -------
    ndarray, shape (..., 3, 3)
        ``R_AC``.

    Examples
    --------
    >>> import rigidkit as rk
    >>> R_AB = rk.rotz(90, degrees=True); R_BC = rk.rotx(90, degrees=True)
    >>> rk.matrix_mul(R_AB, R_BC)
    array([[0., 0., 1.],
           [1., 0., 0.],
           [0., 1., 0.]])
    """
    r = _ROWS["matrix_mul"]
    try:
        return _call(r.uf, r.xp, R_AB, R_BC)
    except _Invalid:
        r.invalid(r.uf, (R_AB, R_BC))


@_registry.checked
def matrix_inv(R_AB, /, *, tol=None):
    """Inverse of a rotation, its transpose: ``R_BA = R_ABᵀ``.

    Signature: (3,3),()->(3,3)

    The transpose is the inverse of a rotation only, so ``R_AB`` is checked
    as :func:`quat_from_matrix` checks it (for the inverse of any matrix,
    use ``numpy.linalg.inv``).

    Parameters
    ----------
    R_AB : array_like, shape (..., 3, 3)
        A rotation (:func:`is_rotation` with ``tol``).
    tol : float, optional
        Orthonormality tolerance, default :func:`rotation_tolerance`.

    Returns
    -------
    ndarray, shape (..., 3, 3)
        ``R_BA``, a new array (not a view).

    Raises
    ------
    ValueError
        If a matrix is not a rotation (orthonormality error above ``tol``,
        det < 0, NaN or inf).

    Examples
    --------
    >>> import rigidkit as rk
    >>> rk.matrix_inv(rk.rotz(90, degrees=True))
    array([[ 0.,  1.,  0.],
           [-1.,  0.,  0.],
           [ 0.,  0.,  1.]])
    """
    r = _ROWS["matrix_inv"]
    tol = _tol("matrix_inv", R_AB, tol)
    try:
        return _call(r.uf, r.xp, R_AB, tol)
    except _Invalid:
        r.invalid(r.uf, (R_AB,), tol)


@_registry.checked
def matrix_apply(R_AB, v_B, /):
    """Change coordinates, ``v_A = R_AB @ v_B``, or rotate a vector.

    Signature: (3,3),(3)->(3)

    Parameters
    ----------
    R_AB : array_like, shape (..., 3, 3)
    v_B : array_like, shape (..., 3)
        Vectors expressed in B; batch shapes broadcast with ``R_AB``'s.

    Returns
    -------
    ndarray, shape (..., 3)
        The same vectors expressed in A.

    Examples
    --------
    The lecture's change of coordinates, ⁰p = ⁰R₁ ¹p:

    >>> import numpy as np, rigidkit as rk
    >>> s3, s6, s2 = np.sqrt([3.0, 6.0, 2.0])
    >>> R_01 = [[1/s3, 1/s3, 1/s3], [1/s6, -2/s6, 1/s6], [1/s2, 0, -1/s2]]
    >>> np.allclose(rk.matrix_apply(R_01, [1.0, 1.0, 1.0]), [s3, 0.0, 0.0])
    True
    """
    r = _ROWS["matrix_apply"]
    try:
        return _call(r.uf, r.xp, R_AB, v_B)
    except _Invalid:
        r.invalid(r.uf, (R_AB, v_B))


@_registry.checked
def skew(v, /):
    """The skew-symmetric matrix S(v), with S(v) w = v × w.

    Signature: (3)->(3,3)

    Parameters
    ----------
    v : array_like, shape (..., 3)

    Returns
    -------
    ndarray, shape (..., 3, 3)
        ``[[0, -z, y], [z, 0, -x], [-y, x, 0]]``.

    Examples
    --------
    >>> import rigidkit as rk
    >>> rk.skew([1.0, 2.0, 3.0])
    array([[ 0., -3.,  2.],
           [ 3.,  0., -1.],
           [-2.,  1.,  0.]])
    """
    r = _ROWS["skew"]
    try:
        return _call(r.uf, r.xp, v)
    except _Invalid:
        r.invalid(r.uf, (v,))


@_registry.checked
def vee(S, /):
    """The vee map S^∨, inverse of :func:`skew`.

    Signature: (3,3)->(3)

    For a matrix that is not skew-symmetric, the vee of its skew part
    (S − Sᵀ)/2 is returned: the symmetric part is ignored, so
    ``vee(S) == vee(sym_skew(S).skew)`` for every S.

    Parameters
    ----------
    S : array_like, shape (..., 3, 3)

    Returns
    -------
    ndarray, shape (..., 3)
        ``((S₃₂ − S₂₃)/2, (S₁₃ − S₃₁)/2, (S₂₁ − S₁₂)/2)``.

    Examples
    --------
    >>> import rigidkit as rk
    >>> rk.vee(rk.skew([1.0, 2.0, 3.0]))
    array([1., 2., 3.])
    """
    r = _ROWS["vee"]
    try:
        return _call(r.uf, r.xp, S)
    except _Invalid:
        r.invalid(r.uf, (S,))


class SymSkew(NamedTuple):
    """The split A = A_sym + A_skew of a square matrix."""

    sym: object
    skew: object


def sym_skew(A, /):
    """Split a square matrix into its symmetric and skew-symmetric parts,
    ``A = (A + Aᵀ)/2 + (A − Aᵀ)/2``.

    Parameters
    ----------
    A : array_like, shape (..., n, n)

    Returns
    -------
    SymSkew
        ``(sym, skew)``, each of shape (..., n, n).  In a quadratic form only
        the symmetric part counts: xᵀ A x = xᵀ A_sym x.  Finite for every
        finite A (entries up to the dtype's largest number included).

    Raises
    ------
    ValueError
        If A contains NaN or inf (other Array API libraries: NaN matrices).

    Examples
    --------
    >>> import rigidkit as rk
    >>> sym, skew = rk.sym_skew([[1.0, 2.0], [0.0, 3.0]])
    >>> sym
    array([[1., 1.],
           [1., 3.]])
    >>> skew
    array([[ 0.,  1.],
           [-1.,  0.]])
    """
    A = _errors.as_array("sym_skew", "A", A)
    if A.ndim < 2 or A.shape[-1] != A.shape[-2]:
        raise ValueError(f"sym_skew: A must be square, with shape (..., n, n); got {tuple(A.shape)}")
    if _xp.namespace(A) is np and not np.isfinite(A).all():
        _errors.raise_invalid("sym_skew", _errors.check_finite("sym_skew", "A", A, 2))
    sym, sk = _xp.matrices.sym_skew(A)
    return SymSkew(sym, sk)


@_registry.checked
def is_rotation(R, /, *, tol=None):
    """Whether each matrix is a rotation: finite, every entry of magnitude at
    most 2, orthonormal to within ``tol`` (max |RᵀR − I| ≤ tol) and
    right-handed (det > 0).  The test of every function that requires a
    rotation, with the same ``tol`` (the entry bound decides only for
    ``tol`` ≥ 3: below, |R_ij| > 2 already makes max |RᵀR − I| > 3).

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)
    tol : float, optional
        A finite real number ≥ 0; default :func:`rotation_tolerance` of R's dtype.

    Returns
    -------
    ndarray of bool, shape (...)
        Never raises for bad values: NaN, inf or a reflection give False.

    Examples
    --------
    >>> import numpy as np, rigidkit as rk
    >>> bool(rk.is_rotation(rk.rotx(0.3))), bool(rk.is_rotation(np.diag([1.0, 1.0, -1.0])))
    (True, False)
    """
    r = _ROWS["is_rotation"]
    dev = _call(r.uf, r.xp, R)
    # The deviation is (inf, NaN) beyond the entry bound: with a finite tol
    # this is the kernels' is_rotation (matrix.hpp), element for element.
    tol = _tol("is_rotation", dev, tol)
    return (dev[..., 0] <= tol) & (dev[..., 1] > 0)


def project_to_rotation(M, /, *, return_distance=False):
    """The rotation nearest to ``M`` in the Frobenius norm.

    The orthogonal Procrustes solution: with the SVD M = U Σ Vᵀ, the nearest
    rotation is U diag(1, 1, det(U Vᵀ)) Vᵀ (the last singular direction is
    flipped when M is closer to a reflection), following Higham, "Matrix
    nearness problems and applications" (1989).

    Parameters
    ----------
    M : array_like, shape (..., 3, 3)
        Any finite matrix.
    return_distance : bool, optional
        Also return ‖M − R‖_F, how far M was from the rotation used.

    Returns
    -------
    R : ndarray, shape (..., 3, 3)
    distance : ndarray, shape (...)
        Only if ``return_distance``.

    Raises
    ------
    ValueError
        If M contains NaN or inf.

    Examples
    --------
    >>> import numpy as np, rigidkit as rk
    >>> R, d = rk.project_to_rotation(np.diag([2.0, 1.0, 1.0]), return_distance=True)
    >>> R, float(d)
    (array([[1., 0., 0.],
           [0., 1., 0.],
           [0., 0., 1.]]), 1.0)
    """
    f = "project_to_rotation"
    return_distance = _errors.flag(f, "return_distance", return_distance)
    M = _errors.as_array(f, "M", M)
    _errors.require_operands(f, ("M", M, (3, 3)))
    xp = _xp.namespace(M)
    if xp is np and not np.isfinite(M).all():
        _errors.raise_invalid("project_to_rotation", _errors.check_finite("project_to_rotation", "M", M, 2))
    R = _xp.matrices.project_to_rotation(M)
    if return_distance:
        # Scaled by powers of two: a finite M has a finite distance unless
        # the distance itself is beyond the dtype's range (|M_ij| ≈ 1e308).
        D = M - R
        if xp is not np:  # NaN where M was not finite (R is NaN there), without a warning
            ok = _xp.all_finite(xp, D, 2)
            D = xp.where(ok[..., None, None], D, xp.zeros_like(D))
            return R, _xp.nan_where(xp, ok, _xp.norm(xp, xp.reshape(D, (*M.shape[:-2], 9))), 0)
        d = _xp.norm(xp, xp.reshape(D, (*M.shape[:-2], 9)))
        if np.isinf(d).any():
            raise ValueError(
                f"project_to_rotation: the distance ‖M − R‖_F overflows {d.dtype} "
                "(M is finite, the distance is beyond the dtype's range)"
            )
        return R, d
    return R


def matrix_from_axes(x_B, y_B, z_B, /, *, tol=None):
    """The rotation matrix ``R_AB = [x_B y_B z_B]`` from the unit axes of
    frame B expressed in A (its columns).

    Parameters
    ----------
    x_B, y_B, z_B : array_like, shape (..., 3)
        B's axes in A; batch shapes broadcast.
    tol : float, optional
        Orthonormality tolerance, default :func:`rotation_tolerance`.

    Returns
    -------
    ndarray, shape (..., 3, 3)

    Raises
    ------
    ValueError
        If the axes are not a right-handed orthonormal triad.

    Examples
    --------
    The lecture's ᴬR_B, whose x axis is A's y axis:

    >>> import rigidkit as rk
    >>> rk.matrix_from_axes([0, 1, 0], [-1, 0, 0], [0, 0, 1])
    array([[ 0., -1.,  0.],
           [ 1.,  0.,  0.],
           [ 0.,  0.,  1.]])
    """
    f = "matrix_from_axes"
    x_B, y_B, z_B = (_errors.as_array(f, n, a) for n, a in (("x_B", x_B), ("y_B", y_B), ("z_B", z_B)))
    _errors.require_operands(f, ("x_B", x_B, (3,)), ("y_B", y_B, (3,)), ("z_B", z_B, (3,)))
    R = _xp.matrices.from_columns(x_B, y_B, z_B)
    return _require_rotation(f, "[x_B y_B z_B]", R, _tol(f, R, tol))


def direction_cosines(axes_A, axes_B, /, *, tol=None):
    """``R_AB`` from the axes of two frames expressed in a common frame W:
    the entry (i, j) is the direction cosine a_iᵀ b_j, so ``R_AB = R_WAᵀ R_WB``.

    Parameters
    ----------
    axes_A, axes_B : array_like, shape (..., 3, 3)
        ``R_WA`` and ``R_WB``: columns are the frames' unit axes in W.
    tol : float, optional
        Orthonormality tolerance for both, default :func:`rotation_tolerance`.

    Returns
    -------
    ndarray, shape (..., 3, 3)
        ``R_AB``.

    Raises
    ------
    ValueError
        If either set of axes is not a right-handed orthonormal triad.

    Examples
    --------
    Frame A is W turned 90° about z, frame B is W turned 180°: B is A
    turned 90°.

    >>> import rigidkit as rk
    >>> rk.direction_cosines(rk.rotz(90, degrees=True), rk.rotz(180, degrees=True))
    array([[ 0., -1.,  0.],
           [ 1.,  0.,  0.],
           [ 0.,  0.,  1.]])
    """
    f = "direction_cosines"
    A, B = _errors.as_array(f, "axes_A", axes_A), _errors.as_array(f, "axes_B", axes_B)
    _errors.require_operands(f, ("axes_A", A, (3, 3)), ("axes_B", B, (3, 3)))
    tol = None if tol is None else _policy.check_tolerance(f, tol)  # None: each operand at its own dtype's default
    A = _require_rotation(f, "axes_A", A, tol)
    B = _require_rotation(f, "axes_B", B, tol)
    return matrix_mul(matrix_inv(A, tol=tol), B)


def _require_rotation(func, name, R, tol):
    """``R`` (of core shape (3, 3), checked) if every element passes the
    rotation test with the validated ``tol`` (None: R's default): otherwise a
    ValueError for NumPy, and NaN in place of each non-rotation for other
    Array API libraries (their invalid-element policy)."""
    ok = is_rotation(R, tol=tol)
    xp = _xp.namespace(R)
    if xp is np:
        if not np.all(ok):
            _errors.raise_invalid(func, _errors.check_rotation(func, name, R, _tol(func, R, tol)))
        return R
    return _xp.nan_where(xp, ok, R, 2)


class ChainCost(NamedTuple):
    """Multiplications and additions of the two ways to evaluate a chain."""

    precompose_products: int
    precompose_sums: int
    sequential_products: int
    sequential_sums: int


def chain_cost(k, n_vectors=1):
    """Operation counts of ⁰p = ⁰R₁ ¹R₂ … ᵏ⁻¹R_k ᵏp for ``n_vectors`` vectors.

    Precomposing, (⁰R₁ ¹R₂ …) ᵏp, costs k − 1 matrix products (27
    multiplications and 18 additions each) and then one matrix-vector product
    per vector (9 and 6); applying the matrices one by one, ⁰R₁(¹R₂(… ᵏp)),
    costs k matrix-vector products per vector.

    Examples
    --------
    The lecture's count for three rotations and one vector:

    >>> import rigidkit as rk
    >>> rk.chain_cost(3)
    ChainCost(precompose_products=63, precompose_sums=42, sequential_products=27, sequential_sums=18)
    """
    k, n = _errors.count("chain_cost", "k", k, 1), _errors.count("chain_cost", "n_vectors", n_vectors, 0)
    return ChainCost(27 * (k - 1) + 9 * n, 18 * (k - 1) + 6 * n, 9 * k * n, 6 * k * n)


def chain_apply(rotations, p, /, *, order="auto"):
    """Evaluate ⁰p = ⁰R₁ ¹R₂ … ᵏ⁻¹R_k ᵏp in the cheaper order.

    Parameters
    ----------
    rotations : sequence of array_like, each of shape (..., 3, 3)
        ``[R_01, R_12, ..., R_{k-1,k}]``, leftmost first.
    p : array_like, shape (..., 3)
        Vectors in frame k; all batch shapes broadcast together.
    order : {"auto", "precompose", "sequential"}
        ``"auto"`` picks the order with fewer multiplications, counted as in
        :func:`chain_cost` over the actual batch sizes: one vector through
        three rotations is cheaper one by one (27 against 63 products), many
        vectors through the same rotations are cheaper precomposed.

    Returns
    -------
    ndarray, shape (..., 3)
        The vectors in frame 0.

    Examples
    --------
    >>> import rigidkit as rk
    >>> R_01, R_12 = rk.rotz(90, degrees=True), rk.rotx(90, degrees=True)
    >>> rk.chain_apply([R_01, R_12], [0.0, 1.0, 0.0])
    array([0., 0., 1.])
    """
    f = "chain_apply"
    if order not in ("auto", "precompose", "sequential"):
        raise ValueError(f"chain_apply: order must be 'auto', 'precompose' or 'sequential'; got {order!r}")
    Rs = [_errors.as_array(f, f"rotations[{i}]", R) for i, R in enumerate(rotations)]
    if not Rs:
        raise ValueError("chain_apply: need at least one rotation")
    p = _errors.as_array(f, "p", p)
    _errors.require_operands(f, *((f"rotations[{i}]", R, (3, 3)) for i, R in enumerate(Rs)), ("p", p, (3,)))
    if order == "auto":
        shapes = [R.shape[:-2] for R in Rs]
        pb = p.shape[:-1]
        pre = 0
        acc = shapes[0]
        for s in shapes[1:]:
            acc = np.broadcast_shapes(acc, s)
            pre += 27 * math.prod(acc)
        pre += 9 * math.prod(np.broadcast_shapes(acc, pb))
        seq = 0
        acc = pb
        for s in reversed(shapes):
            acc = np.broadcast_shapes(acc, s)
            seq += 9 * math.prod(acc)
        order = "precompose" if pre < seq else "sequential"
    if order == "precompose":
        R = Rs[0]
        for Rn in Rs[1:]:
            R = matrix_mul(R, Rn)
        return matrix_apply(R, p)
    for R in reversed(Rs):
        p = matrix_apply(R, p)
    return p


class Orthonormality(NamedTuple):
    """How far each matrix is from a rotation: ``error`` = max |RᵀR − I|
    and ``det`` = det R, each of shape (...)."""

    error: object
    det: object


@_registry.checked
def orthonormality(R, /):
    """How far each matrix is from a rotation: max |RᵀR − I| and det R, the
    two numbers of the rotation test (:func:`is_rotation`).

    Signature: (3,3)->(2)

    Both are the matrix's own for every finite matrix, however large or
    small its entries: within the entry bound of :func:`is_rotation` (|R_ij|
    ≤ 2) they are the test's own numbers, bit for bit; beyond it they are
    computed from R scaled by a power of two (exactly) and scaled back, so
    that a value beyond the dtype's range is ±inf (it is then beyond the
    largest finite number) and every other value is finite, rounded as the
    dtype rounds it.  No NaN and no inf stand in for a finite number.

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)
        Any finite matrices.

    Returns
    -------
    Orthonormality
        ``(error, det)``, each of shape (...): ``error`` = max_ij |(RᵀR − I)_ij|
        (≥ 0), ``det`` = det R.  A rotation has error ≤ ``tol`` and det > 0
        (:func:`is_rotation`).

    Raises
    ------
    ValueError
        If R contains NaN or inf (other Array API libraries: NaN for such
        a matrix).

    Examples
    --------
    >>> import numpy as np, rigidkit as rk
    >>> rk.orthonormality(rk.rotx(np.pi / 2))
    Orthonormality(error=np.float64(0.0), det=np.float64(1.0))
    >>> rk.orthonormality(np.diag([3.0, 1.0, -1.0]))           # max |RᵀR − I| = 3² − 1
    Orthonormality(error=np.float64(8.0), det=np.float64(-3.0))
    >>> rk.orthonormality(1e200 * np.eye(3))                   # (1e200)² and (1e200)³: beyond float64
    Orthonormality(error=np.float64(inf), det=np.float64(inf))
    """
    r = _ROWS["orthonormality"]
    try:
        dev = _call(r.uf, r.xp, R)
    except _Invalid:
        r.invalid(r.uf, (R,))
    error, det = dev[..., 0], dev[..., 1]
    if isinstance(dev, np.ndarray):  # NumPy scalars for one matrix, as the gufuncs give
        error, det = error[()], det[()]
    return Orthonormality(error, det)


def numerical_rank(M, /):
    """The rank of each 3×3 matrix to within rounding.

    The number of singular values above 3 eps of the largest (of M scaled by
    a power of two, exactly, so that any finite M has one), where a matrix
    of full rank whose determinant has one sign from its entries and the
    other from its SVD counts as rank 2: it is singular to within rounding
    (as near a reflection as a rotation).  A matrix of rank 3 has a unique
    nearest rotation if det > 0 (:func:`project_to_rotation`); at rank 0 or
    1 the nearest rotations are a whole family.

    Parameters
    ----------
    M : array_like, shape (..., 3, 3)
        Any finite matrices.

    Returns
    -------
    ndarray of int8, shape (...)
        0, 1, 2 or 3.

    Raises
    ------
    ValueError
        If M contains NaN or inf (Dask: when the result is computed).

    Examples
    --------
    >>> import numpy as np, rigidkit as rk
    >>> rk.numerical_rank(np.stack([rk.rotz(0.3), np.diag([1.0, 1.0, 0.0]), np.zeros((3, 3))]))
    array([3, 2, 0], dtype=int8)
    >>> int(rk.numerical_rank(1e300 * np.ones((3, 3))))   # one direction: rank 1
    1
    """
    f = "numerical_rank"
    M = _errors.as_array(f, "M", M)
    _errors.require_operands(f, ("M", M, (3, 3)))
    if _policy.is_dask(M):
        # Block by block (Dask's SVD takes one tall-and-skinny matrix); a
        # block with NaN or inf raises this function's error when computed.
        return _policy.dask_blocks(lambda b: np.asarray(numerical_rank(b)), "(i,j)->()", M, output_dtypes=np.int8)
    xp = _xp.namespace(M)
    if xp is np and not np.isfinite(M).all():
        _errors.raise_invalid(f, _errors.check_finite(f, "M", M, 2))
    rank = _xp.matrices.numerical_rank(M)
    return rank[()] if xp is np else rank
