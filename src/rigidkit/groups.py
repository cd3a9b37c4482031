"""The finite rotation groups of 3-D space and the reduction of rotations by them.

:func:`quat_group` gives the elements of the cyclic groups C_n, the dihedral
groups D_n and the three polyhedral groups T (tetrahedral, 12 elements),
O (octahedral, 24) and I (icosahedral, 60), the rotation groups that scipy's
``Rotation.create_group`` builds, as canonical unit quaternions computed from
their closed forms (0, ±1, ±1/2, ±1/√2, the golden-ratio values
φ/2 and 1/(2φ) of the icosians, and cos/sin(kπ/n) for C_n and D_n).

:func:`quat_reduce` reduces rotations by left and right sets of rotations
(usually symmetry groups): ``q' = l ⊗ q ⊗ r`` of the smallest angle over
every ``l`` of the left set and ``r`` of the right set, scipy's
``Rotation.reduce``.

References: the point groups in three dimensions (Coxeter, "Regular
Polytopes", §3.5; the 120 unit icosians of Conway & Smith, "On Quaternions
and Octonions", 2003, §4.3, whose halves up to sign are the 60 elements of I).
"""

from __future__ import annotations

import itertools
import math
from typing import NamedTuple

import numpy as np

from . import _policy
from . import quaternions as _qt

__all__ = ["Reduction", "quat_group", "quat_reduce"]


def renamed(where, err):
    """``err`` (a ValueError of the functional API) under ``where``'s name."""
    head, sep, tail = str(err).partition(": ")
    return ValueError(f"{where}: {tail if sep else head}")


class Reduction(NamedTuple):
    """The result of :func:`quat_reduce`.

    ``quat`` (..., 4): the canonical quaternions ``l ⊗ q ⊗ r`` of smallest
    angle; ``left_index`` and ``right_index`` (...): the indices of the
    chosen ``l`` in ``left`` and ``r`` in ``right`` (None where that set was
    not given).

    Examples
    --------
    >>> import rigidkit as rk
    >>> red = rk.quat_reduce(rk.quat_from_axis_angle(3.0, [0.0, 0.0, 1.0]), left=rk.quat_group("C4"))
    >>> int(red.left_index)
    2
    """

    quat: object
    left_index: object
    right_index: object


# -- exact elements -----------------------------------------------------------
#
# Every component is formed in NumPy's longdouble (80-bit extended precision on
# x86, 64 significant bits) and rounded once to the dtype, so that it is the
# correctly rounded value of its closed form (up to the rare double rounding
# of a value within 2^-64 of a halfway point); where longdouble is float64 the
# components are within 1 ulp.

_LD = np.longdouble
_PI = _LD("3.14159265358979323846264338327950288419716939937510")
_SQRT5 = _LD("2.23606797749978969640917366873127623544061835961153")


def _cos_sin_pi(k, n):
    """(cos(πk/n), sin(πk/n)) in longdouble for 0 ≤ k/n ≤ 1, from the argument
    reduced to [0, π/4]: with x = k/n, cos(πx) = sin(π(1/2 − x)) for
    x ∈ (1/4, 3/4] and cos(πx) = −cos(π(1 − x)) beyond, so that no argument is
    larger than π/4 (where cos and sin of the rounded π·x lose nothing to the
    rounding of π) and the exact values at x = 0, 1/2, 1 come out exact."""
    # Work with the integers m = 4k and 4n: x = m / (4n).
    if 2 * k > n:  # x > 1/2: cos(πx) = −cos(π(1 − x)), sin(πx) = sin(π(1 − x))
        c, s = _cos_sin_pi(n - k, n)
        return -c, s
    if 4 * k <= n:  # x ≤ 1/4
        a = _PI * _LD(k) / _LD(n)
        return np.cos(a), np.sin(a)
    a = _PI * _LD(n - 2 * k) / _LD(2 * n)  # π(1/2 − x) ∈ [0, π/4)
    return np.sin(a), np.cos(a)


def _axis_index(axis):
    if isinstance(axis, str) and axis in ("x", "y", "z", "X", "Y", "Z"):
        return "xyz".index(axis.lower())
    raise ValueError(f"quat_group: `axis` must be one of 'x', 'y', 'z' (or uppercase); got {axis!r}")


def _cyclic(n, a):
    """C_n about the axis e_a: the turns by 2πk/n, k = 0 … n−1 (scipy's order),
    as canonical quaternions: (cos(πk/n), sin(πk/n) e_a) for k ≤ n/2 and, for
    k > n/2, the same rotation as the turn by −2π(n−k)/n,
    (cos(π(n−k)/n), −sin(π(n−k)/n) e_a)."""
    out = np.zeros((n, 4), dtype=_LD)
    for k in range(n):
        m, sign = (k, 1) if 2 * k <= n else (n - k, -1)
        c, s = _cos_sin_pi(m, n)
        out[k, 0] = c
        out[k, 1 + a] = sign * s
    return out


def _dihedral(n, a):
    """D_n about e_a: C_n, then the n half turns about the axes at the angles
    πj/n, j = 0 … n−1, in the plane orthogonal to e_a (scipy's order): the axis
    (cos(πj/n), sin(πj/n)) in the coordinates (e_{a+1}, e_{a+2}) cyclically
    (for a = z: the x axis first), each the canonical (0, u) with the first
    non-zero of u positive."""
    half = np.zeros((n, 4), dtype=_LD)
    for j in range(n):
        c, s = _cos_sin_pi(j, n)  # s ≥ 0 for πj/n ∈ [0, π)
        u = np.zeros(3, dtype=_LD)
        u[(a + 1) % 3], u[(a + 2) % 3] = c, s
        first = u[np.flatnonzero(u)[0]]
        half[j, 1:] = u if first > 0 else -u
    return np.concatenate([_cyclic(n, a), half])


def _tetrahedral():
    """T: the identity, the three half turns about the coordinate axes, and the
    eight turns by ±2π/3 about the cube's diagonals, ½(1, ±1, ±1, ±1)."""
    out = [np.eye(4, dtype=_LD)]
    h = _LD(1) / 2
    out.append(np.array([[h, x, y, z] for x in (h, -h) for y in (h, -h) for z in (h, -h)], dtype=_LD))
    return np.concatenate(out)


def _octahedral():
    """O: T, the six quarter turns about the coordinate axes, (1/√2)(1, ±e_i),
    and the six half turns about the edge midpoints' axes, (1/√2)(0, e_i ± e_j)
    (canonical: the first non-zero of the axis positive)."""
    c = np.sqrt(_LD(1) / 2)
    quarter = []
    for i in range(3):
        for sign in (1, -1):
            q = np.zeros(4, dtype=_LD)
            q[0], q[1 + i] = c, sign * c
            quarter.append(q)
    edges = []
    for i, j in ((0, 1), (0, 2), (1, 2)):
        for sign in (1, -1):
            q = np.zeros(4, dtype=_LD)
            q[1 + i], q[1 + j] = c, sign * c
            edges.append(q)
    return np.concatenate([_tetrahedral(), np.array(quarter), np.array(edges)])


def _canonical_ld(q):
    """Whether q (exact components) is canonical: w > 0, or w = 0 and the
    first non-zero of x, y, z positive (quat_canonical's rule)."""
    nz = q[np.flatnonzero(q)[0]]
    return nz > 0


def _icosahedral():
    """I: T, then the 48 turns ½(0, ±1, ±1/φ, ±φ) under the even permutations
    of the four components, one of each ± pair (the canonical one): of the 120
    unit icosians (Conway & Smith §4.3) 8 + 16 + 96 = 120, halved by ±q."""
    a = _LD(1) / 2
    b = (_SQRT5 - 1) / 4  # 1/(2φ) = (√5 − 1)/4
    c = (_SQRT5 + 1) / 4  # φ/2 = (1 + √5)/4
    base = (_LD(0), a, b, c)
    even = [p for p in itertools.permutations(range(4)) if _parity(p) == 0]
    found = []
    for p in even:
        for signs in itertools.product((1, -1), repeat=3):
            v = [base[0], signs[0] * base[1], signs[1] * base[2], signs[2] * base[3]]
            q = np.zeros(4, dtype=_LD)
            for src, dst in enumerate(p):
                q[dst] = v[src]
            if _canonical_ld(q):
                found.append(q)
    # A fixed, readable order: by w descending, then x, y, z descending.
    found.sort(key=lambda q: tuple(-q))
    return np.concatenate([_tetrahedral(), np.array(found)])


def _parity(p):
    inversions = sum(1 for i in range(len(p)) for j in range(i + 1, len(p)) if p[i] > p[j])
    return inversions % 2


def quat_group(name, axis="z", *, dtype=None, like=None):
    """The elements of a finite rotation group, as canonical unit quaternions.

    The rotation groups of scipy's ``Rotation.create_group`` (the same sets;
    C_n and D_n in scipy's order, T, O and I in the order below, and each
    element as its canonical quaternion, where scipy's may be the other sign):

    * ``"C<n>"``: cyclic, the n turns by 2πk/n about ``axis`` (n ≥ 1);
    * ``"D<n>"``: dihedral (scipy: dicyclic), C_n and the n half turns about
      the axes at angles πj/n in the plane orthogonal to ``axis`` (the first
      along the next coordinate axis: x for ``axis="z"``), 2n elements;
    * ``"T"``: tetrahedral (12), ``"O"``: octahedral (24), ``"I"``:
      icosahedral (60), the rotations of the regular tetrahedron, cube and
      icosahedron with vertices (±1, ±1, ±1) (T: alternate ones), (±1, 0, 0)
      (O) and the cyclic permutations of (0, ±1, ±φ) (I); ``axis`` is ignored.

    The components are the closed forms (0, ±1, ±1/2, ±1/√2, (√5 ± 1)/4,
    cos/sin(kπ/n)) rounded once to the dtype (correctly rounded where NumPy's
    longdouble is wider than float64, within 1 ulp elsewhere): half turns
    have w = 0 exactly, and the set is closed under :func:`quat_mul` to
    rounding.

    Parameters
    ----------
    name : str
        ``"C1"``, ``"C2"``, …, ``"D1"``, …, ``"T"``, ``"O"`` or ``"I"``.
    axis : {"x", "y", "z"}, optional
        The principal axis of C_n and D_n (uppercase accepted, as scipy's).
    dtype, like : optional
        The result's dtype (NumPy's, default float64, or another array
        library's) and an array whose library to take, as
        :func:`quat_identity`.

    Returns
    -------
    ndarray, shape (n, 4)
        (w, x, y, z), canonical (w > 0, or w = 0 and the first non-zero of
        x, y, z positive); the identity first.

    Raises
    ------
    ValueError
        If ``name`` is not a string or not one of these names, n < 1, or the
        axis is not one of x, y, z (scipy's messages).

    Examples
    --------
    >>> import rigidkit as rk
    >>> rk.quat_group("C4")
    array([[ 1.        ,  0.        ,  0.        ,  0.        ],
           [ 0.70710678,  0.        ,  0.        ,  0.70710678],
           [ 0.        ,  0.        ,  0.        ,  1.        ],
           [ 0.70710678,  0.        ,  0.        , -0.70710678]])
    >>> [len(rk.quat_group(g)) for g in ("D3", "T", "O", "I")]
    [6, 12, 24, 60]
    """
    if not isinstance(name, str):
        raise ValueError(f"quat_group: the group name must be a string; got {type(name).__name__}")
    a = _axis_index(axis)
    if name in ("I", "O", "T"):
        q = {"I": _icosahedral, "O": _octahedral, "T": _tetrahedral}[name]()
    elif name[:1] in ("C", "D") and name[1:].isdigit() and name[1:].isascii():
        n = int(name[1:])
        if n < 1:
            raise ValueError(f"quat_group: Group order must be positive (n ≥ 1); got {name!r}")
        q = (_cyclic if name[0] == "C" else _dihedral)(n, a)
    else:
        raise ValueError(f"quat_group: the group name must be one of 'I', 'O', 'T', 'Dn', 'Cn' (n ≥ 1); got {name!r}")
    xp, dtype = _policy.dtype_namespace(dtype, like, "quat_group")
    # One rounding from longdouble to float64, then (float32) the cast of
    # NumPy's dtype: the double rounding can only matter within 2^-53 of a
    # float32 halfway point, where it is still within 1 ulp.
    q64 = q.astype(np.float64)
    if xp is np:
        return q64.astype(dtype)
    kw = {"device": like.device} if like is not None and hasattr(like, "device") else {}
    return xp.astype(xp.asarray(q64, **kw), dtype)


# -- reduction ----------------------------------------------------------------

# Elements of l ⊗ q ⊗ r formed at once per chunk of the batch: the
# chunk holds (batch chunk) × L × R scores; chunking changes nothing in a
# result (every score is computed element by element), only the memory.
_CHUNK_SCORES = 1 << 21


def _as_set(xp, s, name, like):
    """A set of quaternions as (k, 4): a (4,) quaternion is a set of one."""
    if _policy.is_foreign(s) or _policy.is_dask(s):
        arr = s
    else:
        arr = np.asarray(s)
        if xp is not np:
            kw = {"device": like.device} if hasattr(like, "device") else {}
            arr = xp.asarray(arr, **kw)
    if arr.ndim == 1:
        arr = arr[None, :]
    if arr.ndim != 2 or arr.shape[-1] != 4 or arr.shape[0] == 0:
        raise ValueError(f"quat_reduce: {name} must be a non-empty set of quaternions, shape (k, 4) or (4,); got {tuple(arr.shape)}")
    try:
        return _qt.quat_normalize(arr)
    except ValueError as err:
        raise ValueError(f"quat_reduce: {name}: {str(err).partition(': ')[2]}") from None


def _half_angles(xp, qr, left):
    """Half the angle of l ⊗ m, atan2(|vec|, |w|), for every l of ``left``
    (L, 4) and every m of ``qr`` (..., R, 4), shape (..., L, R).

    The angle from atan2 is within a few eps everywhere; |w| = cos(θ/2)
    alone (scipy's criterion) cannot tell apart angles closer than about
    √eps near θ = 0, where cos is flat.  The product's components are
    formed element by element in a fixed order (no BLAS: the same rounding
    for every batch size and thread count)."""
    m = qr[..., None, :, :]  # (..., 1, R, 4)
    mw, mx, my, mz = m[..., 0], m[..., 1], m[..., 2], m[..., 3]
    lw, lx, ly, lz = (left[:, k][:, None] for k in range(4))  # (L, 1) each
    # The Hamilton product l ⊗ m, component by component.
    w = lw * mw - (lx * mx + ly * my + lz * mz)
    x = lw * mx + lx * mw + (ly * mz - lz * my)
    y = lw * my + ly * mw + (lz * mx - lx * mz)
    z = lw * mz + lz * mw + (lx * my - ly * mx)
    return xp.atan2(xp.sqrt(x * x + y * y + z * z), xp.abs(w))


# Pairs whose angles agree within this many eps of the dtype are taken as
# equal (each angle is within about 4 eps of the exact one: two products of
# unit quaternions and an atan2): the first of them in (l, r) order wins, so
# that the choice among the pairs of a group that give the same rotation
# does not hang on the last bits of the inputs.
_TIE_EPS = 16


def _first_best(xp, half):
    """The flat index (over the last axis) of the first angle within
    _TIE_EPS eps of the smallest, per row."""
    tie = _TIE_EPS * float(xp.finfo(half.dtype).eps)
    low = xp.min(half, axis=-1, keepdims=True)
    return xp.argmax(xp.astype(half <= low + tie, xp.int8), axis=-1)


def quat_reduce(q, /, left=None, right=None):
    """Reduce rotations by left and right sets: ``q' = l ⊗ q ⊗ r`` of the
    smallest angle, over every ``l`` of ``left`` and ``r`` of ``right``.

    scipy's ``Rotation.reduce``: with ``left`` and ``right`` the symmetry
    groups (see :func:`quat_group`) of two objects related by the rotation
    ``q``, the result is the smallest rotation that relates them, given
    their symmetries.  The angle of ``l ⊗ q ⊗ r`` is 2 arccos |w|, so the pair
    with the smallest angle ``2 atan2(|vec|, |w|)`` is chosen (scipy compares
    |w|, which cannot tell apart angles within about √eps of each other near
    the identity; the angle can).  Of pairs whose angles agree within 16 eps
    (equal but for rounding, as the pairs of a group that give the same
    rotation), the first in the order (l, r), ``l`` the slower index, as
    scipy's argmax takes the first.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        (w, x, y, z), any finite non-zero norm (normalised).
    left, right : array_like, shape (L, 4) and (R, 4), optional
        Sets of quaternions (any finite non-zero norms; a (4,) quaternion is
        a set of one); the identity when omitted.  NumPy or the library of
        ``q``.

    Returns
    -------
    Reduction
        ``quat`` (..., 4), the canonical ``l ⊗ q ⊗ r``; ``left_index`` and
        ``right_index`` (...) integer arrays (None for a set not given).
        Without either set, ``quat`` is the canonical ``q``.

    Raises
    ------
    ValueError
        If ``q``, ``left`` or ``right`` holds a zero, NaN or inf quaternion
        or has the wrong shape.

    Examples
    --------
    A turn by 100° about z is 10° from the quarter turn of the square's
    symmetry group C4:

    >>> import numpy as np, rigidkit as rk
    >>> q = rk.quat_from_axis_angle(np.radians(100.0), [0.0, 0.0, 1.0])
    >>> red = rk.quat_reduce(q, right=rk.quat_group("C4"))
    >>> float(np.degrees(rk.axis_angle_from_quat(red.quat).angle).round(9)), int(red.right_index)
    (10.0, 3)
    """
    if (left is not None or right is not None) and any(_policy.is_dask(a) for a in (q, left, right)):
        return _reduce_dask(q, left, right)
    try:
        q = _qt.quat_canonical(q)
    except ValueError as err:
        raise renamed("quat_reduce", err) from None
    if left is None and right is None:
        return Reduction(q, None, None)
    xp = _policy.namespace(q)
    L = None if left is None else _as_set(xp, left, "left", q)
    R = None if right is None else _as_set(xp, right, "right", q)
    ident = _qt.quat_identity((1,), q.dtype) if xp is np else _qt.quat_identity((1,), like=q)
    Ls = ident if L is None else xp.astype(L, q.dtype) if xp is not np else L.astype(q.dtype, copy=False)
    Rs = ident if R is None else xp.astype(R, q.dtype) if xp is not np else R.astype(q.dtype, copy=False)
    batch = tuple(q.shape[:-1])
    flat = xp.reshape(q, (-1, 4))
    nl, nr = Ls.shape[0], Rs.shape[0]
    if xp is np:
        n = flat.shape[0]
        step = max(1, _CHUNK_SCORES // (nl * nr))
        best = np.empty(n, dtype=np.intp)
        for s in range(0, n, step):
            qr = _qt.quat_mul(flat[s:s + step, None, :], Rs)  # (c, R, 4)
            half = _half_angles(np, qr, Ls).reshape(qr.shape[0], nl * nr)
            best[s:s + step] = _first_best(np, half)
        li, ri = best // nr, best % nr
        lq, rq = Ls[li], Rs[ri]
    else:
        qr = _qt.quat_mul(flat[:, None, :], Rs)
        half = xp.reshape(_half_angles(xp, qr, Ls), (flat.shape[0], nl * nr))
        best = _first_best(xp, half)
        li, ri = best // nr, best % nr
        lq, rq = xp.take(Ls, li, axis=0), xp.take(Rs, ri, axis=0)
    out = _qt.quat_canonical(_qt.quat_mul(lq, _qt.quat_mul(flat, rq)))
    out = xp.reshape(out, (*batch, 4))
    li = None if L is None else xp.reshape(li, batch)
    ri = None if R is None else xp.reshape(ri, batch)
    return Reduction(out, li, ri)


def _packed(block, left, right):
    """One Dask block's reduction packed as (..., 6) floats: the quaternion,
    then the two indices (exact in floating point: a set has far fewer than
    2^24 elements), 0 for a set not given."""
    red = quat_reduce(block, left=left, right=right)
    zero = np.zeros(block.shape[:-1], dtype=block.dtype)
    li = zero if red.left_index is None else red.left_index.astype(block.dtype)
    ri = zero if red.right_index is None else red.right_index.astype(block.dtype)
    return np.concatenate([red.quat, li[..., None], ri[..., None]], axis=-1)


def _reduce_dask(q, left, right):
    """quat_reduce of Dask input, lazily: one blockwise task per chunk of the
    batch, with the (small) sets whole in every task."""
    import string

    import dask.array as da

    if not _policy.is_dask(q):
        q = da.asarray(np.asarray(q))
    q = _policy.whole_core(q, 1)
    if q.ndim < 1 or q.shape[-1] != 4:
        raise ValueError(f"quat_reduce: q must have shape (..., 4); got {tuple(q.shape)}")
    dtype = _policy.float_dtype_for(q.dtype)
    letters = string.ascii_lowercase[: q.ndim]
    args = [q, letters]
    for name, s, ind in (("left", left, "LM"), ("right", right, "NP")):
        if s is None:
            args += [None, None]
        elif _policy.is_dask(s):
            if s.ndim not in (1, 2) or s.shape[-1] != 4 or s.shape[0] == 0:
                raise ValueError(f"quat_reduce: {name} must be a non-empty set of quaternions, shape (k, 4) or (4,); got {tuple(s.shape)}")
            args += [s, ind[-s.ndim:]]
        else:
            args += [np.asarray(s), None]
    packed = da.blockwise(
        _packed, letters, *args, dtype=dtype, concatenate=True, adjust_chunks={letters[-1]: 6}
    )
    quat = packed[..., :4]
    li = None if left is None else packed[..., 4].astype(np.intp)
    ri = None if right is None else packed[..., 5].astype(np.intp)
    return Reduction(quat, li, ri)
