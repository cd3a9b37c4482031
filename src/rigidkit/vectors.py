"""``Vector`` and ``Point``: coordinates ``(..., 3)`` with the frame they are
expressed in.

A vector (a direction, a velocity, a difference of points) only rotates
under a change of frame; a point (a position) also translates under a pose.
A label is a string or ``None`` (unknown); see :class:`~rigidkit.Rotation`
and :class:`~rigidkit.Pose` for the frame pairs that act on them.
"""

from __future__ import annotations

import math
import operator

import numpy as np

from ._frames import check_label, index_batch, numpy_norm, same_frames
from ._policy import cast_float, copy_array, float_dtype_for, is_dask, is_foreign, namespace

__all__ = ["Vector", "Point"]


def _as_coords(coords, where):
    if not isinstance(coords, np.ndarray) and (is_foreign(coords) or is_dask(coords)):
        # another Array API backend (torch, JAX, ...) or Dask: kept as it is
        # (lazy for Dask), its values checked when used
        if coords.ndim < 1 or coords.shape[-1] != 3:
            raise ValueError(f"{where}: coordinates must have shape (..., 3); got {tuple(coords.shape)}")
        if is_dask(coords):
            if coords.dtype.kind not in "biuf":
                raise TypeError(f"{where}: coordinates must be real numbers; got dtype {coords.dtype}")
            if coords.dtype.char not in "fd":
                coords = coords.astype(float_dtype_for(coords.dtype))
        return coords
    a = coords if isinstance(coords, np.ndarray) else np.asarray(coords)
    if a.dtype.kind not in "biuf":
        raise TypeError(f"{where}: coordinates must be real numbers; got dtype {a.dtype}")
    if a.ndim < 1 or a.shape[-1] != 3:
        raise ValueError(f"{where}: coordinates must have shape (..., 3); got {a.shape}")
    if a.dtype.kind == "f" and not np.isfinite(a).all():
        raise ValueError(f"{where}: coordinates contain NaN or inf")
    if a.dtype.char not in "fd":
        a = cast_float(a, where, "coords")
    return a


def _checked(coords, where):
    """The NumPy result of an operation on finite coordinates, or a
    ValueError where it overflowed (the exact result is beyond the dtype's
    range); other arrays are returned as they are (their libraries'
    invalid-element policy)."""
    if isinstance(coords, np.ndarray | np.generic) and not np.isfinite(coords).all():
        raise ValueError(f"{where}: the result overflows {coords.dtype} (its exact value is beyond the dtype's range)")
    return coords


def _scalar(s, where, nonzero=False, like=None):
    """A scale factor: real, finite (and non-zero for a division).  A Python
    number stays one (a "weak" scalar, as NumPy's and every library's
    promotion treats it: float32 coordinates stay float32); an array gets a
    trailing axis (to scale (..., 3) coordinates).  With coordinates of
    another library (``like``) an array joins that library; an array of
    that library is taken as it is (its own policy for values)."""
    if type(s) in (int, float):
        try:
            value = float(s)
        except OverflowError:  # an int beyond every float
            raise ValueError(f"{where}: the scale factor is beyond the range of float64; got {s!r}") from None
        if not math.isfinite(value):
            raise ValueError(f"{where}: the scale factor must be finite; got {s!r}")
        if nonzero and value == 0:
            raise ValueError(f"{where}: division by zero")
        return s
    if like is not None and not isinstance(like, np.ndarray) and is_foreign(like):
        if is_foreign(s):
            return s[..., None]
        a = _scalar(s, where, nonzero)[..., 0]
        kw = {"device": like.device} if hasattr(like, "device") else {}
        return namespace(like).asarray(a, **kw)[..., None]
    if is_dask(s):
        # Lazily, with Dask's policy for invalid elements: NaN where the
        # factor is not finite (or zero, for a division).
        if s.dtype.kind not in "biuf":
            raise TypeError(f"{where}: the scale factor must be a real number or array; got dtype {s.dtype}")
        import dask.array as da

        ok = (s == s) & (abs(s) < np.inf)
        if nonzero:
            ok = ok & (s != 0)
        return da.where(ok, s, np.nan)[..., None]
    a = np.asarray(s)
    if a.dtype.kind not in "biuf":
        raise TypeError(f"{where}: the scale factor must be a real number or array; got dtype {a.dtype}")
    if a.dtype.kind == "f" and not np.isfinite(a).all():
        raise ValueError(f"{where}: the scale factor must be finite; got {s!r}")
    if nonzero and (a == 0).any():
        raise ValueError(f"{where}: division by zero")
    return a[..., None]


def _scaled(coords, s, op):
    """``op(coords, s)`` (multiply or divide).  NumPy float32 coordinates and
    a Python number: computed in float64 and rounded once to float32, since
    NumPy would first round the number itself to float32 (1e-50 to 0, 1e300
    to inf), and 1e30 · 1e-50 = 1e-20 is a float32."""
    with np.errstate(over="ignore", under="ignore"):
        if type(s) in (int, float) and isinstance(coords, np.ndarray) and coords.dtype == np.float32:
            return op(coords.astype(np.float64), s).astype(np.float32)
        return op(coords, s)


class _Located:
    """What Vector and Point share: coordinates ``(..., 3)`` and one frame."""

    __slots__ = ("_coords", "_frame")
    __array_ufunc__ = None  # NumPy defers to our operators instead of broadcasting over us

    def __init__(self, coords, frame=None):
        name = type(self).__name__
        self._coords = _as_coords(coords, name)
        self._frame = check_label(frame, name)

    @classmethod
    def _new(cls, coords, frame):
        obj = object.__new__(cls)
        obj._coords = coords
        obj._frame = frame
        return obj

    @property
    def coords(self):
        """The coordinates, an array of shape ``(..., 3)`` (a copy)."""
        return copy_array(self._coords)

    @property
    def frame(self):
        """The frame the coordinates are expressed in, or None."""
        return self._frame

    @property
    def shape(self):
        """The batch shape (the coordinates' shape without the last axis)."""
        return self._coords.shape[:-1]

    @property
    def dtype(self):
        return self._coords.dtype

    def __len__(self):
        if not self.shape:
            raise TypeError(f"a single {type(self).__name__} has no len()")
        return self.shape[0]

    def __bool__(self):
        # Always true, as scipy's Rotation: without this Python would fall
        # back to __len__ (a TypeError for a single one, False for an empty
        # batch); truth does not test the size (len() and .shape do).
        return True

    def __getitem__(self, key):
        if not self.shape:
            raise TypeError(f"a single {type(self).__name__} cannot be indexed")
        return self._new(index_batch(self._coords, 1, key, self.shape), self._frame)

    def __iter__(self):
        for i in range(len(self)):
            yield self[i]

    def __array__(self, dtype=None, copy=None):
        if copy is False:
            raise ValueError(f"a {type(self).__name__}'s coordinates cannot be read without a copy")
        return np.array(self._coords, dtype=dtype)

    def __eq__(self, other):
        raise TypeError(
            f"{type(self).__name__}s are compared with a tolerance: compare their coords "
            "(e.g. numpy.allclose(a.coords, b.coords)) after checking their frames"
        )

    __ne__ = __eq__
    __hash__ = object.__hash__

    def _frame_with(self, other, op):
        return same_frames((self._frame,), (other._frame,), f"{type(self).__name__} {op} {type(other).__name__}")[0]

    def __repr__(self):
        try:
            body = np.array2string(np.asarray(self._coords), precision=6, separator=", ", threshold=12)
        except Exception:  # a traced, lazy or gradient-carrying array: not converted for a repr
            body = repr(self._coords)
        return f"{type(self).__name__}({body}, frame={self._frame!r})"

    def __reduce__(self):
        return (type(self)._new, (self._coords, self._frame))


class Vector(_Located):
    """A free vector (a direction, a velocity, a difference of two points)
    with coordinates expressed in ``frame``.

    A change of frame only rotates it: ``R_AB @ v_B`` and ``T_AB @ v_B`` give
    the same :class:`Vector` in A.  Vectors in the same frame add and
    subtract; a scalar scales one.

    Parameters
    ----------
    coords : array_like, shape (..., 3)
    frame : str, optional
        The frame the coordinates are expressed in; None if unknown.

    Examples
    --------
    >>> import rigidkit as rk
    >>> R_AB = rk.Rotation.from_euler([90.0, 0.0, 0.0], "ZYX", degrees=True, frames=("A", "B"))
    >>> v_A = R_AB @ rk.Vector([1.0, 0.0, 0.0], frame="B")
    >>> v_A.frame, v_A.coords.round(12) + 0.0
    ('A', array([0., 1., 0.]))
    """

    __slots__ = ()

    def __add__(self, other):
        if type(other) is Vector:
            frame = self._frame_with(other, "+")
            with np.errstate(over="ignore"):
                c = self._coords + other._coords
            return Vector._new(_checked(c, "Vector + Vector"), frame)
        if type(other) is Point:
            return other.__add__(self)
        return NotImplemented

    def __sub__(self, other):
        if type(other) is Vector:
            frame = self._frame_with(other, "-")
            with np.errstate(over="ignore"):
                c = self._coords - other._coords
            return Vector._new(_checked(c, "Vector - Vector"), frame)
        return NotImplemented

    def __neg__(self):
        return Vector._new(-self._coords, self._frame)

    def __mul__(self, s):
        if isinstance(s, _Located) or hasattr(s, "frames"):
            return NotImplemented
        s = _scalar(s, "Vector * s", like=self._coords)
        return Vector._new(_checked(_scaled(self._coords, s, operator.mul), "Vector * s"), self._frame)

    __rmul__ = __mul__

    def __truediv__(self, s):
        if isinstance(s, _Located) or hasattr(s, "frames"):
            return NotImplemented
        s = _scalar(s, "Vector / s", nonzero=True, like=self._coords)
        return Vector._new(_checked(_scaled(self._coords, s, operator.truediv), "Vector / s"), self._frame)

    def norm(self):
        """The Euclidean length of each vector (frame-independent), for any
        finite coordinates (scaled by powers of two, so 1e308 and 1e-308
        components are fine); ValueError if the length itself is beyond
        the dtype's range."""
        if isinstance(self._coords, np.ndarray):
            return _checked(numpy_norm(self._coords), "Vector.norm")
        from ._xp._common import namespace, norm

        return norm(namespace(self._coords), self._coords)


class Point(_Located):
    """A point (a position) with coordinates expressed in ``frame``.

    A pose moves it with its translation: ``T_AB @ p_B`` is ``R_AB p_B +
    p_AB``, the lecture's ⁰p = ⁰R₁ ¹p + ⁰o₁.  A rotation alone refuses to
    act on a point, since the result depends on where the two frames'
    origins are (use a :class:`~rigidkit.Pose` with zero translation when
    they coincide).  ``Point − Point`` is a :class:`Vector`, ``Point ±
    Vector`` is a Point; two points do not add.

    Parameters
    ----------
    coords : array_like, shape (..., 3)
    frame : str, optional
        The frame the coordinates are expressed in; None if unknown.

    Examples
    --------
    A pose moves a point with its rotation and its translation:

    >>> import rigidkit as rk
    >>> R = rk.Rotation.from_euler([90.0, 0.0, 0.0], "ZYX", degrees=True)
    >>> T_AB = rk.Pose(R, [1.0, 0.0, 0.0], frames=("A", "B"))
    >>> T_AB @ rk.Point([1.0, 0.0, 0.0], frame="B")
    Point([1., 1., 0.], frame='A')
    >>> rk.Point([1.0, 2.0, 3.0], frame="A") - rk.Point([1.0, 0.0, 0.0], frame="A")
    Vector([0., 2., 3.], frame='A')
    """

    __slots__ = ()

    def __add__(self, other):
        if type(other) is Vector:
            frame = self._frame_with(other, "+")
            with np.errstate(over="ignore"):
                c = self._coords + other._coords
            return Point._new(_checked(c, "Point + Vector"), frame)
        if type(other) is Point:
            raise TypeError("two Points do not add (a point plus a Vector is a Point)")
        return NotImplemented

    __radd__ = __add__

    def __sub__(self, other):
        if type(other) in (Point, Vector):
            frame = self._frame_with(other, "-")
            with np.errstate(over="ignore"):
                c = self._coords - other._coords
            kind = Vector if type(other) is Point else Point
            return kind._new(_checked(c, f"Point - {type(other).__name__}"), frame)
        return NotImplemented
