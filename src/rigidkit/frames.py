"""Frame labels, and the vectors and points that carry one.

The lecture writes every quantity with its frames: ᴬR_B is the orientation of
frame B relative to frame A, ᴬp is a position expressed in A, and a product
is only meaningful when the inner labels agree (ᵏR_i ⁱR_j = ᵏR_j).  rigidkit's
objects carry those labels and check them:

- a :class:`~rigidkit.Rotation` or :class:`~rigidkit.Pose` has ``frames =
  (A, B)`` meaning ᴬR_B / ᴬT_B (B relative to A; it maps B-coordinates to
  A-coordinates);
- a :class:`Vector` or :class:`Point` has one ``frame``, the frame its
  coordinates are expressed in.  A vector (a direction, a velocity, a
  difference of points) only rotates under a change of frame; a point (a
  position) also translates under a pose.

A label is a string or ``None`` (unknown).  An unknown label agrees with
anything, and a result keeps whatever labels are known; two known labels
that differ where they must agree raise :class:`FrameMismatchError`.
"""

from __future__ import annotations

import threading
from collections import OrderedDict

import numpy as np

from .matrices import rotation_tolerance

__all__ = ["FrameMismatchError", "FrameGraphError", "FrameGraph", "Vector", "Point"]


class FrameMismatchError(ValueError):
    """Two frame labels that must agree (the inner frames of a product, the
    frame of a vector and the frame a rotation expects) are both known and
    differ.

    Examples
    --------
    >>> import rigidkit as rk
    >>> R_AB = rk.Rotation.identity(frames=("A", "B"))
    >>> R_AB @ rk.Vector([1.0, 0.0, 0.0], frame="C")
    Traceback (most recent call last):
        ...
    rigidkit.frames.FrameMismatchError: cannot apply a Rotation with frames ('A', 'B') to a Vector expressed in 'C':
    it maps coordinates in 'B' to coordinates in 'A'
    """


def check_frames(frames, where):
    """``frames`` as a ``(str | None, str | None)`` tuple, or a TypeError."""
    if frames is None:
        return (None, None)
    if isinstance(frames, str) or not isinstance(frames, tuple | list) or len(frames) != 2:
        raise TypeError(
            f"{where}: frames must be a pair (A, B) meaning the orientation of B relative to A, "
            f"e.g. frames=('world', 'camera'); got {frames!r}"
        )
    return (check_label(frames[0], where), check_label(frames[1], where))


def check_label(label, where):
    """One frame label: a non-empty string or None."""
    if label is None or (isinstance(label, str) and label):
        return label
    raise TypeError(f"{where}: a frame label is a non-empty string or None; got {label!r}")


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


def _fmt(frames):
    return "(" + ", ".join("?" if f is None else repr(f) for f in frames) + ")"


def compose_frames(left, right, kind):
    """Frames of ``left @ right`` for two frame pairs: ``(left[0], right[1])``,
    after checking that the inner labels agree."""
    inner_l, inner_r = left[1], right[0]
    if inner_l is not None and inner_r is not None and inner_l != inner_r:
        raise FrameMismatchError(
            f"cannot compose {kind}s with frames {_fmt(left)} @ {_fmt(right)}: the inner frames "
            f"{inner_l!r} and {inner_r!r} differ (a product of frames (A, B) @ (B, C) needs the same B)"
        )
    return (left[0], right[1])


def same_frames(a, b, what):
    """The frames shared by two objects that must be labelled alike (the end
    points of an interpolation, the members of a concatenation): known labels
    must be equal; an unknown one takes the other's."""
    out = []
    for x, y in zip(a, b):
        if x is not None and y is not None and x != y:
            raise FrameMismatchError(f"{what}: frames {_fmt(a)} and {_fmt(b)} differ")
        out.append(x if x is not None else y)
    return tuple(out)


def apply_frame(frames, frame, kind, what):
    """The frame of ``T @ x`` where ``T`` has ``frames`` and ``x`` is a
    ``what`` expressed in ``frame``."""
    if frames[1] is not None and frame is not None and frames[1] != frame:
        raise FrameMismatchError(
            f"cannot apply a {kind} with frames {_fmt(frames)} to a {what} expressed in {frame!r}: "
            f"it maps coordinates in {frames[1]!r} to coordinates in "
            f"{'?' if frames[0] is None else repr(frames[0])}"
        )
    return frames[0]


def _as_coords(coords, where):
    if not isinstance(coords, np.ndarray) and hasattr(coords, "__array_namespace__"):
        # another Array API backend (torch, JAX, ...): kept as it is, checked when used
        if coords.ndim < 1 or coords.shape[-1] != 3:
            raise ValueError(f"{where}: coordinates must have shape (..., 3); got {tuple(coords.shape)}")
        return coords
    a = coords if isinstance(coords, np.ndarray) else np.asarray(coords)
    if a.dtype.kind not in "biuf":
        raise TypeError(f"{where}: coordinates must be real numbers; got dtype {a.dtype}")
    if a.ndim < 1 or a.shape[-1] != 3:
        raise ValueError(f"{where}: coordinates must have shape (..., 3); got {a.shape}")
    if a.dtype.kind == "f" and not np.isfinite(a).all():
        raise ValueError(f"{where}: coordinates contain NaN or inf")
    if a.dtype.char not in "fd":
        from ._xp._common import cast_float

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


def param_array(t, dtype, where, name="t"):
    """An interpolation parameter (or times) as a NumPy array of ``dtype``
    (the objects' dtype, so float32 stays float32): real, and a ValueError
    for a finite value beyond the dtype's range (t = 1e300 for float32)
    instead of an inf and a RuntimeWarning from the cast."""
    a = np.asarray(t)
    if a.dtype.kind not in "biuf":
        raise TypeError(f"{where}: {name} must be real numbers; got dtype {a.dtype}")
    if a.dtype == dtype:
        return a
    with np.errstate(over="ignore"):
        out = a.astype(dtype)
    if a.dtype.kind == "f" and not (np.isfinite(out) | ~np.isfinite(a)).all():
        raise ValueError(f"{where}: {name} has values beyond the range of {np.dtype(dtype)} (the dtype of the objects)")
    return out


def _scalar(s, where, nonzero=False):
    """A scale factor: real, finite (and non-zero for a division), as an array."""
    a = np.asarray(s)
    if a.dtype.kind not in "biuf":
        raise TypeError(f"{where}: the scale factor must be a real number or array; got dtype {a.dtype}")
    if a.dtype.kind == "f" and not np.isfinite(a).all():
        raise ValueError(f"{where}: the scale factor must be finite; got {s!r}")
    if nonzero and (a == 0).any():
        raise ValueError(f"{where}: division by zero")
    return a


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
        body = np.array2string(self._coords, precision=6, separator=", ", threshold=12)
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
        s = _scalar(s, "Vector * s")
        with np.errstate(over="ignore"):
            c = self._coords * s[..., None]
        return Vector._new(_checked(c, "Vector * s"), self._frame)

    __rmul__ = __mul__

    def __truediv__(self, s):
        if isinstance(s, _Located) or hasattr(s, "frames"):
            return NotImplemented
        s = _scalar(s, "Vector / s", nonzero=True)
        with np.errstate(over="ignore", under="ignore"):
            c = self._coords / s[..., None]
        return Vector._new(_checked(c, "Vector / s"), self._frame)

    def norm(self):
        """The Euclidean length of each vector (frame-independent), for any
        finite coordinates (scaled by powers of two, so 1e308 and 1e-308
        components are fine); ValueError if the length itself is beyond
        the dtype's range."""
        if isinstance(self._coords, np.ndarray):
            return _checked(_norm(self._coords), "Vector.norm")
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


def index_batch(data, core_ndim, key, shape):
    """``data[key]`` where ``key`` indexes only the batch axes of ``data``
    (the last ``core_ndim`` axes hold one element)."""
    if not isinstance(key, tuple):
        key = (key,)
    full = (*key, *(slice(None),) * core_ndim) if any(k is Ellipsis for k in key) else (*key, Ellipsis)
    out = data[full]
    if out.ndim < core_ndim or out.shape[out.ndim - core_ndim :] != data.shape[data.ndim - core_ndim :]:
        raise IndexError(f"too many indices for a batch of shape {shape}")
    return out


class FramedBatch:
    """What Rotation and Pose share: one stored array whose last
    ``_CORE`` axes hold an element, a batch shape in front, and a frame pair.
    Subclasses set ``_CORE`` and ``_KIND`` and implement ``_new``."""

    __slots__ = ("_data", "_frames")
    __array_ufunc__ = None  # NumPy defers ``array @ obj`` to us (and we refuse it)
    _CORE = 1
    _KIND = "object"

    @classmethod
    def _new(cls, data, frames):
        obj = object.__new__(cls)
        obj._data = data
        obj._frames = frames
        return obj

    @property
    def frames(self):
        """``(A, B)``: this is ᴬX_B, B relative to A; None for an unknown label."""
        return self._frames

    @property
    def shape(self):
        """The batch shape: ``()`` for a single element."""
        return self._data.shape[: self._data.ndim - self._CORE]

    @property
    def ndim(self):
        return self._data.ndim - self._CORE

    @property
    def size(self):
        return int(np.prod(self.shape))

    @property
    def dtype(self):
        return self._data.dtype

    def __len__(self):
        if not self.shape:
            raise TypeError(f"a single {self._KIND} has no len()")
        return self.shape[0]

    def __bool__(self):
        # Always true, as scipy's Rotation (see _Located.__bool__).
        return True

    def __getitem__(self, key):
        if not self.shape:
            raise TypeError(f"a single {self._KIND} cannot be indexed")
        return self._new(index_batch(self._data, self._CORE, key, self.shape), self._frames)

    def __iter__(self):
        if not self.shape:
            raise TypeError(f"a single {self._KIND} is not iterable")
        for i in range(self.shape[0]):
            yield self[i]

    def reshape(self, *shape):
        """The same elements with batch shape ``shape``."""
        shape = shape[0] if len(shape) == 1 and not isinstance(shape[0], int) else shape
        core = self._data.shape[self._data.ndim - self._CORE :]
        return self._new(self._data.reshape(*shape, *core), self._frames)

    @classmethod
    def concatenate(cls, items, axis=0):
        """Join batches along an existing batch ``axis``; frames must agree
        (an unknown label takes the others' known one).  Single elements are
        read as batches of one."""
        items = list(items)
        if not items or any(type(x) is not cls for x in items):
            raise TypeError(f"{cls.__name__}.concatenate takes a non-empty sequence of {cls.__name__}s")
        frames = items[0]._frames
        for x in items[1:]:
            frames = same_frames(frames, x._frames, f"{cls.__name__}.concatenate")
        arrays = [x._data if x.ndim else x._data[None] for x in items]
        ndim = max(a.ndim for a in arrays) - cls._CORE
        if not -ndim <= axis < ndim:
            raise ValueError(f"{cls.__name__}.concatenate: axis {axis} is out of range for batches of {ndim} dimensions")
        axis = axis % ndim
        return cls._new(concat_arrays(arrays, axis), frames)

    def __reduce__(self):
        return (type(self)._new, (self._data, self._frames))

    def __copy__(self):
        return self  # immutable

    def __deepcopy__(self, memo):
        return self._new(copy_array(self._data), self._frames)

    def __eq__(self, other):
        # Rounding makes exact equality of rotations meaningless, and
        # object identity would be a silent wrong answer: refuse.
        raise TypeError(
            f"{self._KIND}s are compared with a tolerance: use isclose(other, atol=...) or allclose(other, atol=...)"
        )

    __ne__ = __eq__
    __hash__ = object.__hash__


class FrameGraphError(ValueError):
    """A FrameGraph lookup or edge that cannot be honoured: an unknown
    frame, no path between two frames, or an edge inconsistent with the
    poses already in the graph.

    Examples
    --------
    >>> import rigidkit as rk
    >>> g = rk.FrameGraph([rk.Pose(rk.Rotation.identity(), [1.0, 0.0, 0.0], frames=("world", "base"))])
    >>> g.get("world", "moon")
    Traceback (most recent call last):
        ...
    rigidkit.frames.FrameGraphError: unknown frame 'moon'; the graph has frames 'world', 'base'
    """


class FrameGraph:
    """A graph of frames joined by poses: add ᴬT_B, ask for any ᴬT_C.

    Every pose added must carry both frame labels, and two frames are joined
    by at most one edge: :meth:`add` refuses an edge that is already there,
    :meth:`set_transform` adds or replaces one (a moving joint) and
    :meth:`remove` takes one out.  An edge that joins two frames already
    connected closes a loop: it is checked against the pose the graph already
    implies and refused with :class:`FrameGraphError` if the two differ by
    more than the tolerance (rotation angle ≤ ``tol``, distance between
    origins ≤ ``tol · (1 + |p|)``); a consistent loop edge is kept (and
    listed) but lookups use the first path found.  Replacing an edge that
    lies on such a loop checks the loop again.

    Lookups: the edges that do not close loops form a spanning forest (the
    edges taken in the order added, each kept if it joins two trees), kept
    as parent pointers and depths (rebuilt lazily, O(frames), after the
    forest changes).  ``get(a, b)`` walks from both ends to their lowest
    common ancestor and composes the edges along the path, in path order
    (inverting those walked backwards); results are cached per (a, b) pair
    (least recently used, 4096 pairs).  Adding an edge never changes a path
    in the forest, so the cache stays valid; replacing or removing an edge
    drops exactly the cached lookups whose path runs through it (removing a
    forest edge may promote a loop edge, which only creates paths).

    A FrameGraph may be shared between threads: lookups and changes take
    one lock, so a lookup sees the graph as it was before or after a
    concurrent change, never part of one.

    Parameters
    ----------
    poses : iterable of Pose, optional
        Edges to :meth:`add` at once.
    tol : float, optional
        The loop-consistency tolerance, default
        :func:`rigidkit.rotation_tolerance` (√eps of float64).

    Examples
    --------
    >>> import rigidkit as rk
    >>> g = rk.FrameGraph([
    ...     rk.Pose(rk.Rotation.identity(), [1.0, 0.0, 0.0], frames=("world", "base")),
    ...     rk.Pose(rk.Rotation.from_euler([90.0, 0, 0], "ZYX", degrees=True), [0.0, 0.0, 2.0], frames=("base", "camera")),
    ... ])
    >>> g.get("camera", "world").frames
    ('camera', 'world')
    >>> print(g)
    FrameGraph: 3 frames, 2 edges
    world
    └── base
        └── camera

    A joint moves: replace its edge, and the lookups through it follow.

    >>> g.set_transform("world", "base", rk.Pose(rk.Rotation.identity(), [2.0, 0.0, 0.0]))
    >>> g.get("world", "camera").translation
    array([2., 0., 2.])
    """

    _CACHE_SIZE = 4096

    def __init__(self, poses=(), *, tol=None):
        self._tol = tol
        self._lock = threading.Lock()  # not re-entrant: no locked method calls another
        self._order = []  # frames in the order first seen
        self._edges = {}  # edge id -> (parent, child, pose), in the order added
        self._pair = {}  # (a, b) and (b, a) -> edge id
        self._next_id = 0
        self._adj = {}  # frame -> list of (neighbour, edge id) over forest edges
        self._uf = {}  # union-find parent
        self._loops = set()  # ids of the edges that close loops (not in the forest)
        self._tree = None  # frame -> (parent or None, edge id, depth); None when stale
        self._cache = OrderedDict()  # (a, b) -> (pose, edge ids of the path)
        self._through = {}  # edge id -> set of cached (a, b) whose path uses it
        for T in poses:
            self.add(T)

    # -- building ---------------------------------------------------------------

    def _find(self, x):
        uf = self._uf
        while uf[x] != x:
            uf[x] = uf[uf[x]]
            x = uf[x]
        return x

    def _ensure(self, f):
        if f not in self._uf:
            self._uf[f] = f
            self._adj[f] = []
            self._order.append(f)

    def _connected(self, a, b):
        return a in self._uf and b in self._uf and self._find(a) == self._find(b)

    def add(self, T_AB, *, tol=None):
        """Add the pose ᴬT_B (a :class:`~rigidkit.Pose` with both frame
        labels) as an edge A → B.

        Raises
        ------
        FrameGraphError
            If A and B are already joined by an edge (:meth:`set_transform`
            replaces it, :meth:`remove` removes it), or if the edge closes a
            loop whose poses disagree by more than the tolerance; the graph is
            left unchanged.
        """
        from .pose import Pose

        if type(T_AB) is not Pose:
            raise TypeError(f"FrameGraph.add takes a Pose; got {type(T_AB).__name__}")
        a, b = T_AB.frames
        if a is None or b is None:
            raise ValueError(f"FrameGraph.add: the pose must name both frames; got frames {_fmt(T_AB.frames)}")
        if a == b:
            raise ValueError(f"FrameGraph.add: a pose from {a!r} to itself is not an edge")
        with self._lock:
            e = self._pair.get((a, b))
            if e is not None:
                x, y, _ = self._edges[e]
                raise FrameGraphError(
                    f"FrameGraph.add: the graph already has an edge {x!r} -> {y!r}; "
                    f"use set_transform({a!r}, {b!r}, pose) to replace it, or remove({x!r}, {y!r}) first"
                )
            self._insert(a, b, T_AB, tol, "FrameGraph.add")

    def set_transform(self, parent, child, poses, *, tol=None):
        """Add the edge ``parent`` → ``child`` with the pose ``poses``
        (ᵖᵃʳᵉⁿᵗT_child), or replace the edge that joins the two frames (in
        either direction; it is then stored as given).

        Only the cached lookups whose path runs through this edge are
        recomputed.  An edge that closes a loop, or a forest edge that some
        loop runs through, is checked for consistency as in :meth:`add`.

        Parameters
        ----------
        parent, child : str
            The frames: the edge is ᵖᵃʳᵉⁿᵗT_child.
        poses : Pose or array_like, shape (..., 4, 4)
            A :class:`~rigidkit.Pose` whose known frame labels are
            ``(parent, child)`` (unknown ones are filled in), or homogeneous
            matrices, validated as by :meth:`Pose.from_matrix`.
        tol : float, optional
            The loop-consistency tolerance for this edge (default: the
            graph's).

        Raises
        ------
        FrameGraphError
            If the new pose makes a loop inconsistent; the graph is left
            unchanged.
        """
        from .pose import Pose

        where = "FrameGraph.set_transform"
        parent, child = check_label(parent, where), check_label(child, where)
        if parent is None or child is None:
            raise TypeError(f"{where}: parent and child must be frame names (non-empty strings)")
        if parent == child:
            raise ValueError(f"{where}: a pose from {parent!r} to itself is not an edge")
        if type(poses) is Pose:
            frames = same_frames(poses.frames, (parent, child), f"{where}({parent!r}, {child!r}, poses)")
            T = poses if frames == poses.frames else Pose._new(poses._data, frames)
        elif isinstance(poses, FramedBatch | _Located):
            raise TypeError(f"{where}: poses must be a Pose or homogeneous matrices; got {type(poses).__name__}")
        else:
            T = Pose.from_matrix(poses, frames=(parent, child))
        with self._lock:
            e = self._pair.get((parent, child))
            if e is None:
                self._insert(parent, child, T, tol, where)
            else:
                self._replace(e, parent, child, T, tol, where)

    def remove(self, parent, child):
        """Remove the edge that joins ``parent`` and ``child`` (given in
        either direction).  The frames stay in the graph; lookups between
        the two sides work again if a loop edge still joins them, and
        otherwise raise "no path".

        Raises
        ------
        FrameGraphError
            If no edge joins the two frames.
        """
        with self._lock:
            e = self._pair.get((parent, child))
            if e is None:
                raise FrameGraphError(
                    f"FrameGraph.remove: no edge joins {parent!r} and {child!r} "
                    f"(edges() lists them; get({parent!r}, {child!r}) composes a path)"
                )
            a, b, _ = self._edges.pop(e)
            del self._pair[(a, b)], self._pair[(b, a)]
            self._invalidate(e)
            if e in self._loops:
                self._loops.discard(e)
            else:
                self._rebuild_forest()

    def _insert(self, a, b, T, tol, where):
        """A new edge a → b (none joins a and b yet): a loop edge, checked,
        or a forest edge joining two trees."""
        e = self._next_id
        if self._connected(a, b):
            self._check_loop(a, b, T, tol, where)
            self._loops.add(e)
        else:
            self._ensure(a)
            self._ensure(b)
            self._adj[a].append((b, e))
            self._adj[b].append((a, e))
            self._uf[self._find(b)] = self._find(a)
            self._tree = None
        self._next_id += 1
        self._edges[e] = (a, b, T)
        self._pair[(a, b)] = self._pair[(b, a)] = e

    def _replace(self, e, a, b, T, tol, where):
        """Edge ``e`` gets the pose ``T`` (a → b); the loops through it are
        checked first, and the graph is unchanged if one fails."""
        old = self._edges[e]
        if e in self._loops:  # no lookup uses it: check it against its path only
            self._check_loop(a, b, T, tol, where)
            self._edges[e] = (a, b, T)
            return
        self._edges[e] = (a, b, T)
        try:
            for l in sorted(self._loops):
                x, y, T_loop = self._edges[l]
                if e in self._path_edges(x, y):
                    self._check_loop(x, y, T_loop, tol, where, changed=(a, b))
        except FrameGraphError:
            self._edges[e] = old
            raise
        self._invalidate(e)

    def _rebuild_forest(self):
        """The forest again from the edges in the order added (after a forest
        edge was removed): every edge that was in it stays in it, and a loop
        edge that now joins two trees joins it."""
        self._uf = {f: f for f in self._order}
        self._adj = {f: [] for f in self._order}
        self._loops = set()
        for e, (a, b, _) in self._edges.items():
            if self._find(a) == self._find(b):
                self._loops.add(e)
            else:
                self._adj[a].append((b, e))
                self._adj[b].append((a, e))
                self._uf[self._find(b)] = self._find(a)
        self._tree = None

    def _check_loop(self, a, b, T_AB, tol, where, changed=None):
        have = self._compose_path(a, b)
        tol = tol if tol is not None else self._tol
        if tol is None:
            tol = rotation_tolerance(np.float64)
        angle = np.asarray(have.rotation.angle_between(T_AB.rotation))
        # The distance between the origins relative to 1 + |p|, formed from
        # p/4 so that neither the difference nor the norms can overflow (an
        # origin at 1e308 is finite data); p/4 is exact but for subnormal
        # components, whose rounding is far below tol·(1 + |p|).
        q0, q1 = have.translation / 4, T_AB.translation / 4
        dist4 = _norm(q0 - q1)
        scale4 = 0.25 + np.maximum(_norm(q0), _norm(q1))
        if not ((angle <= tol).all() and (dist4 <= tol * scale4).all()):
            edge = f"the pose {a!r} -> {b!r}"
            if changed is not None:
                edge = f"the new pose {changed[0]!r} -> {changed[1]!r} makes the loop edge {a!r} -> {b!r} inconsistent"
                how = "the edge was not changed"
            else:
                edge += " closes a loop inconsistently"
                how = "the edge was not added" if where == "FrameGraph.add" else "the graph was not changed"
            raise FrameGraphError(
                f"{where}: {edge}: it differs from the pose the graph gives by {float(angle.max()):.3g} rad in "
                f"rotation and {4 * float(dist4.max()):.3g} in translation (tolerance {tol:.3g}); {how}"
            )

    # -- the cache --------------------------------------------------------------

    def _remember(self, key, pose, path):
        self._cache[key] = (pose, path)
        for e in path:
            self._through.setdefault(e, set()).add(key)
        if len(self._cache) > self._CACHE_SIZE:
            old, (_, old_path) = self._cache.popitem(last=False)
            self._forget(old, old_path)

    def _forget(self, key, path):
        for e in path:
            keys = self._through.get(e)
            if keys is not None:
                keys.discard(key)
                if not keys:
                    del self._through[e]

    def _invalidate(self, e):
        """Drop the cached lookups whose path runs through edge ``e``."""
        for key in self._through.pop(e, ()):
            entry = self._cache.pop(key, None)
            if entry is not None:
                self._forget(key, entry[1])

    # -- lookups ----------------------------------------------------------------

    def _build_tree(self):
        tree = {}
        for root in self._order:
            if root in tree:
                continue
            tree[root] = (None, -1, 0)
            stack = [root]
            while stack:
                u = stack.pop()
                depth = tree[u][2] + 1
                for v, e in self._adj[u]:
                    if v not in tree:
                        tree[v] = (u, e, depth)
                        stack.append(v)
        self._tree = tree
        return tree

    def _edge_pose(self, e, frm):
        """Edge ``e`` as a pose from frame ``frm`` to its other end."""
        a, b, T = self._edges[e]
        return T if frm == a else T.inv()

    def _check_frame(self, f):
        if f not in self._uf:
            known = ", ".join(repr(x) for x in self._order[:10]) + (", ..." if len(self._order) > 10 else "")
            raise FrameGraphError(f"unknown frame {f!r}; the graph has frames {known or '(none)'}")

    def _check_path(self, a, b):
        self._check_frame(a)
        self._check_frame(b)
        if self._find(a) != self._find(b):
            raise FrameGraphError(f"no path from frame {a!r} to frame {b!r}: they are in separate trees")

    def get(self, a, b):
        """ᴬT_B composed along the path from ``a`` to ``b``, with frames (a, b).

        Raises
        ------
        FrameGraphError
            If a frame is unknown or no path joins them.
        """
        key = (a, b)
        with self._lock:
            hit = self._cache.get(key)
            if hit is not None:
                self._cache.move_to_end(key)
                return hit[0]
            self._check_path(a, b)
            if a == b:
                from .pose import Pose

                out, path = Pose.identity(frames=(a, a)), ()
            else:
                out, path = self._compose_path(a, b, with_edges=True)
            self._remember(key, out, path)
            return out

    def path(self, a, b):
        """The frames along the path from ``a`` to ``b``, both included."""
        with self._lock:
            self._check_path(a, b)
            up, down = self._walk(a, b)
            return [a, *(f for f, _ in up), *(f for f, _ in reversed(down))]

    def _walk(self, a, b):
        """Edges from a up to the common ancestor, and from b up to it:
        lists of (frame reached, edge id)."""
        tree = self._tree or self._build_tree()
        up, down = [], []
        x, y = a, b
        while tree[x][2] > tree[y][2]:
            p, e, _ = tree[x]
            up.append((p, e))
            x = p
        while tree[y][2] > tree[x][2]:
            p, e, _ = tree[y]
            down.append((y, e))
            y = p
        while x != y:
            p, e, _ = tree[x]
            up.append((p, e))
            x = p
            q, f, _ = tree[y]
            down.append((y, f))
            y = q
        return up, down

    def _path_edges(self, a, b):
        up, down = self._walk(a, b)
        return tuple(e for _, e in up) + tuple(e for _, e in down)

    def _compose_path(self, a, b, with_edges=False):
        """ᵃT_b along the forest path (and the path's edge ids if asked)."""
        up, down = self._walk(a, b)
        steps = []
        frm = a
        for to, e in up:
            steps.append(self._edge_pose(e, frm))
            frm = to
        for to, e in reversed(down):
            steps.append(self._edge_pose(e, frm))
            frm = to
        out = steps[0]
        for T in steps[1:]:
            out = out @ T
        if with_edges:
            return out, tuple(e for _, e in up) + tuple(e for _, e in down)
        return out

    # -- listing and printing ---------------------------------------------------

    def frames(self):
        """The frames, in the order they were first added."""
        with self._lock:
            return list(self._order)

    def edges(self):
        """The edges as (parent, child) pairs, in the order added (loop edges
        included; a replaced edge keeps its place)."""
        with self._lock:
            return [(a, b) for a, b, _ in self._edges.values()]

    def edge(self, a, b):
        """The pose stored for the edge a → b, or FrameGraphError."""
        with self._lock:
            e = self._pair.get((a, b))
            if e is not None and self._edges[e][:2] == (a, b):
                return self._edges[e][2]
        hint = f"; it is stored as {b!r} -> {a!r}" if e is not None else ""
        raise FrameGraphError(f"no edge {a!r} -> {b!r} is in the graph{hint} (get({a!r}, {b!r}) composes a path)")

    def __contains__(self, frame):
        return frame in self._uf

    def __len__(self):
        return len(self._order)

    def __repr__(self):
        return f"<FrameGraph: {len(self._order)} frames, {len(self._edges)} edges>"

    def __str__(self):
        with self._lock:
            return self._text()

    def _text(self):
        tree = self._tree or self._build_tree()
        children = {f: [] for f in self._order}
        for f in self._order:  # insertion order, so the print is deterministic
            parent = tree[f][0]
            if parent is not None:
                children[parent].append(f)
        lines = [f"FrameGraph: {len(self._order)} frames, {len(self._edges)} edges"]

        def show(f, prefix, last, top):
            line = f if top else f"{prefix}{'└── ' if last else '├── '}{f}"
            if not top:
                a, b, _ = self._edges[tree[f][1]]
                if a == f:  # stored child -> parent: the lookup inverts it
                    line += f"  (pose given as {a} -> {b})"
            lines.append(line)
            inner = "" if top else prefix + ("    " if last else "│   ")
            kids = children[f]
            for i, c in enumerate(kids):
                show(c, inner, i == len(kids) - 1, False)

        for f in self._order:
            if tree[f][0] is None:
                show(f, "", True, True)
        loops = [f"{a} -> {b}" for e, (a, b, _) in self._edges.items() if e in self._loops]
        if loops:
            lines.append("loop edges (checked for consistency; not used for lookups): " + ", ".join(loops))
        return "\n".join(lines)

    def to_dot(self):
        """The graph in Graphviz dot: one node per frame, one arrow A -> B
        per pose ᴬT_B (loop edges dashed)."""

        def q(s):  # a dot ID in double quotes
            return '"' + s.replace("\\", "\\\\").replace('"', '\\"') + '"'

        with self._lock:
            lines = ["digraph frames {"]
            lines += [f"  {q(f)};" for f in self._order]
            for e, (a, b, _) in self._edges.items():
                style = " [style=dashed]" if e in self._loops else ""
                lines.append(f"  {q(a)} -> {q(b)}{style};")
        lines.append("}")
        return "\n".join(lines)


def origin_distance(p0, p1):
    """|p0 − p1| along the last axis for any finite NumPy p0, p1: where the
    difference itself overflows it is formed at half scale (exact), and the
    norm is scaled; inf (no warning) only where the distance is beyond the
    dtype's range."""
    with np.errstate(over="ignore"):
        d = p0 - p1
        over = ~np.isfinite(d).all(axis=-1)
        if over.any():
            d = np.where(over[..., None], p0 * 0.5 - p1 * 0.5, d)
        n = _norm(d)
        return np.where(over, 2 * n, n) if over.any() else n


def _norm(a):
    """|a| along the last axis of a NumPy array, without overflow or
    underflow in the squares (the library's power-of-two scaling); inf only
    where |a| itself overflows the dtype."""
    from ._xp._common import norm

    return norm(np, np.asarray(a))
