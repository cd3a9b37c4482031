"""Frame labels and what the frame-labelled objects share (private).

The lecture writes every quantity with its frames: ᴬR_B is the orientation of
frame B relative to frame A, ᴬp is a position expressed in A, and a product
is only meaningful when the inner labels agree (ᵏR_i ⁱR_j = ᵏR_j).  rigidkit's
objects carry those labels and check them:

- a :class:`~rigidkit.Rotation` or :class:`~rigidkit.Pose` has ``frames =
  (A, B)`` meaning ᴬR_B / ᴬT_B (B relative to A; it maps B-coordinates to
  A-coordinates);
- a :class:`~rigidkit.Vector` or :class:`~rigidkit.Point` has one
  ``frame``, the frame its coordinates are expressed in.  A vector (a direction, a velocity, a
  difference of points) only rotates under a change of frame; a point (a
  position) also translates under a pose.

A label is a string or ``None`` (unknown).  An unknown label agrees with
anything, and a result keeps whatever labels are known; two known labels
that differ where they must agree raise :class:`~rigidkit.FrameMismatchError`.

This module holds the label checks, :class:`FramedBatch` (what Rotation and
Pose share), the interpolation-parameter and distance helpers, and
:func:`renamed`; its public names are the objects' shared private API.
Vector and Point are in :mod:`rigidkit.vectors`, FrameGraph in
:mod:`rigidkit.frame_graph` (above :mod:`rigidkit.pose`).
"""

from __future__ import annotations

import math

import numpy as np

from ._policy import concat_arrays, copy_array, is_dask, is_foreign, is_traced, namespace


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

    # The name tracebacks show and users catch: rigidkit.frames re-exports it
    # (this module is private), so the name and pickles stay as they were.
    __module__ = "rigidkit.frames"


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

def fmt_frames(frames):
    return "(" + ", ".join("?" if f is None else repr(f) for f in frames) + ")"


def compose_frames(left, right, kind):
    """Frames of ``left @ right`` for two frame pairs: ``(left[0], right[1])``,
    after checking that the inner labels agree."""
    inner_l, inner_r = left[1], right[0]
    if inner_l is not None and inner_r is not None and inner_l != inner_r:
        raise FrameMismatchError(
            f"cannot compose {kind}s with frames {fmt_frames(left)} @ {fmt_frames(right)}: the inner frames "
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
            raise FrameMismatchError(f"{what}: frames {fmt_frames(a)} and {fmt_frames(b)} differ")
        out.append(x if x is not None else y)
    return tuple(out)


def apply_frame(frames, frame, kind, what):
    """The frame of ``T @ x`` where ``T`` has ``frames`` and ``x`` is a
    ``what`` expressed in ``frame``."""
    if frames[1] is not None and frame is not None and frames[1] != frame:
        raise FrameMismatchError(
            f"cannot apply a {kind} with frames {fmt_frames(frames)} to a {what} expressed in {frame!r}: "
            f"it maps coordinates in {frames[1]!r} to coordinates in "
            f"{'?' if frames[0] is None else repr(frames[0])}"
        )
    return frames[0]


def xp_of(a):
    """The namespace of an object's stored array: NumPy for NumPy (and what
    NumPy converts), else the array's own (array-api-compat's for torch)."""
    return np if isinstance(a, np.ndarray | np.generic) else namespace(a)


def result_dtype(a, b):
    """The dtype two objects' arrays promote to, in their library."""
    if isinstance(a, np.ndarray) and isinstance(b, np.ndarray):
        return np.result_type(a.dtype, b.dtype)
    return xp_of(a).result_type(a, b)


def all_true(a, where):
    """``all(a)`` as a Python bool, for a boolean array of any library; a
    TypeError naming ``where`` for a JAX tracer, which has no Python value."""
    if is_traced(a):
        raise TypeError(
            f"{where} returns a Python bool, which a value traced by JAX (jit, vmap, grad) cannot give; "
            "use isclose(...).all() inside the traced function"
        )
    xp = xp_of(a)
    return bool(np.all(a)) if xp is np else bool(xp.all(a))


def param_array(t, dtype, where, name="t", like=None):
    """An interpolation parameter (or times) as an array of ``dtype``
    (the objects' dtype, so float32 stays float32), in the library of
    ``like`` (the objects' array; NumPy when None): real, and, for NumPy, a
    ValueError for a finite value beyond the dtype's range (t = 1e300 for
    float32) instead of an inf and a RuntimeWarning from the cast."""
    if like is not None and not isinstance(like, np.ndarray) and not is_dask(like):
        xp = namespace(like)
        if is_foreign(t):
            if not (xp.isdtype(t.dtype, "real floating") or xp.isdtype(t.dtype, "integral")):
                raise TypeError(f"{where}: {name} must be real numbers; got dtype {t.dtype}")
            return t if t.dtype == dtype else xp.astype(t, dtype)
        a = np.asarray(t)
        if a.dtype.kind not in "biuf":
            raise TypeError(f"{where}: {name} must be real numbers; got dtype {a.dtype}")
        kw = {"device": like.device} if hasattr(like, "device") else {}
        return xp.asarray(a, dtype=dtype, **kw)
    if is_dask(t):  # lazily: a value beyond the dtype's range becomes inf, then a NaN result
        if t.dtype.kind not in "biuf":
            raise TypeError(f"{where}: {name} must be real numbers; got dtype {t.dtype}")
        return t if t.dtype == dtype else t.astype(dtype)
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
        return math.prod(self.shape)

    @property
    def dtype(self):
        return self._data.dtype

    def __len__(self):
        if not self.shape:
            raise TypeError(f"a single {self._KIND} has no len()")
        return self.shape[0]

    def __bool__(self):
        # Always true, as scipy's Rotation (see rigidkit.vectors._Located.__bool__).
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
        core = tuple(self._data.shape[self._data.ndim - self._CORE :])
        data = self._data
        if isinstance(data, np.ndarray) or is_dask(data):
            return self._new(data.reshape(*shape, *core), self._frames)
        return self._new(namespace(data).reshape(data, (*shape, *core)), self._frames)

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


def renamed(where, err):
    """``err`` (a functional API ValueError) re-raised under the method's name."""
    msg = str(err)
    head, sep, tail = msg.partition(": ")
    return ValueError(f"{where}: {tail if sep else msg}")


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
        n = numpy_norm(d)
        return np.where(over, 2 * n, n) if over.any() else n


def numpy_norm(a):
    """|a| along the last axis of a NumPy array, without overflow or
    underflow in the squares (the library's power-of-two scaling); inf only
    where |a| itself overflows the dtype."""
    from ._xp._common import norm

    return norm(np, np.asarray(a))
