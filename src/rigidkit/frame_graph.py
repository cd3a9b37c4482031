"""``FrameGraph``: a graph of frames joined by poses; add ᴬT_B, ask for any ᴬT_C.

Edges are static poses or stamped ones (ᴬT_B(t), sampled at times and
interpolated between them: tf2's buffer, without ROS).  It composes
:class:`~rigidkit.Pose` objects, so it sits above :mod:`rigidkit.pose`
(which never imports it).
"""

from __future__ import annotations

import math
import threading
from collections import OrderedDict

import numpy as np

from . import poses as _ps
from ._frames import FramedBatch, check_label, fmt_frames, numpy_norm, same_frames
from .matrices import rotation_tolerance
from .pose import Pose
from .axis_angle import axis_angle_from_quat
from .quaternions import matrix_from_quat, quat_conj, quat_from_axis_angle, quat_from_matrix, quat_mul
from .vectors import Point, Vector

__all__ = [
    "FrameGraphError",
    "UnknownFrameError",
    "NoPathError",
    "ExtrapolationError",
    "NotRigidError",
    "LoopError",
    "FrameGraph",
]


class FrameGraphError(ValueError):
    """A FrameGraph lookup or edge that cannot be honoured: an unknown
    frame, no path between two frames, a time outside a stamped edge's data,
    a pose that is not rigid, or an edge inconsistent with the poses already
    in the graph.  Each has its own subclass (:class:`UnknownFrameError`,
    :class:`NoPathError`, :class:`ExtrapolationError`,
    :class:`NotRigidError`, :class:`LoopError`); catching FrameGraphError
    catches them all.

    Examples
    --------
    >>> import rigidkit as rk
    >>> g = rk.FrameGraph([rk.Pose(rk.Rotation.identity(), [1.0, 0.0, 0.0], frames=("world", "base"))])
    >>> g.get("world", "moon")
    Traceback (most recent call last):
        ...
    rigidkit.frames.UnknownFrameError: unknown frame 'moon'; the graph has frames 'world', 'base'
    """

    # The name tracebacks show and users catch: rigidkit.frames re-exports it,
    # so the name and pickles stay as they were.
    __module__ = "rigidkit.frames"


class UnknownFrameError(FrameGraphError):
    """A frame the graph does not have (tf2's ``LookupException``); the
    message lists the frames it has.

    Examples
    --------
    >>> import rigidkit as rk
    >>> g = rk.FrameGraph([rk.Pose.identity(frames=("world", "base"))])
    >>> try:
    ...     g.get("world", "camera")
    ... except rk.UnknownFrameError as err:
    ...     print(err)
    unknown frame 'camera'; the graph has frames 'world', 'base'
    """

    __module__ = "rigidkit.frames"


class NoPathError(FrameGraphError):
    """Two frames in separate trees of the graph (tf2's
    ``ConnectivityException``); the message names both trees (their roots
    and sizes).

    Examples
    --------
    >>> import rigidkit as rk
    >>> g = rk.FrameGraph([rk.Pose.identity(frames=("world", "base")), rk.Pose.identity(frames=("map", "odom"))])
    >>> try:
    ...     g.get("base", "odom")
    ... except rk.NoPathError as err:
    ...     print(err)  # doctest: +NORMALIZE_WHITESPACE
    no path from frame 'base' to frame 'odom': they are in separate trees ('base' in the tree rooted at
    'world', 2 frames; 'odom' in the tree rooted at 'map', 2 frames); an edge joining the two trees
    (set_transform) makes the lookup possible
    """

    __module__ = "rigidkit.frames"


class ExtrapolationError(FrameGraphError):
    """A time outside the data of a stamped edge (tf2's
    ``ExtrapolationException``); the message names the edge, its data range
    and the times asked for.  Bounded extrapolation is off unless asked for
    (``FrameGraph(extrapolation=seconds)`` or ``get(..., extrapolation=seconds)``).

    Examples
    --------
    >>> import rigidkit as rk
    >>> g = rk.FrameGraph()
    >>> g.set_transform("world", "base", rk.Pose.identity((2,)), times=[0.0, 1.0])
    >>> try:
    ...     g.get("world", "base", 1.5)
    ... except rk.ExtrapolationError as err:
    ...     print(err)  # doctest: +NORMALIZE_WHITESPACE
    FrameGraph.get: the time 1.5 is outside the data of the stamped edge 'world' -> 'base' (2 stamps,
    from 0.0 to 1.0 s): look up times in that range (time_range(target, source) gives a path's), or
    allow extrapolation=seconds beyond it
    """

    __module__ = "rigidkit.frames"


class NotRigidError(FrameGraphError):
    """A pose given to the graph that is not a rigid transform (tf2 warns of
    an unnormalised quaternion; this refuses).  The message says which
    element and by how much.

    Examples
    --------
    >>> import numpy as np, rigidkit as rk
    >>> T = np.eye(4)
    >>> T[0, 0] = 2.0
    >>> try:
    ...     rk.FrameGraph().set_transform("world", "base", T)
    ... except rk.NotRigidError as err:
    ...     print(err)  # doctest: +NORMALIZE_WHITESPACE
    FrameGraph.set_transform('world', 'base'): the pose is not a rigid transform: the rotation block
    T_AB[..., :3, :3] is not a rotation matrix: max |RᵀR − I| = 3 exceeds the tolerance 1.49e-08
    (project_to_rotation gives the nearest rotation)
    """

    __module__ = "rigidkit.frames"


class LoopError(FrameGraphError):
    """An edge that closes a loop the graph cannot accept: a static loop
    whose poses disagree, or any loop through a stamped edge (a loop's
    consistency can only be checked for static poses).

    Examples
    --------
    >>> import rigidkit as rk
    >>> g = rk.FrameGraph([rk.Pose.identity(frames=("world", "base")), rk.Pose.identity(frames=("base", "arm"))])
    >>> try:
    ...     g.set_transform("world", "arm", rk.Pose.identity((2,)), times=[0.0, 1.0])
    ... except rk.LoopError as err:
    ...     print(err)  # doctest: +NORMALIZE_WHITESPACE
    FrameGraph.set_transform: the edge 'world' -> 'arm' would close a loop: the graph already joins them
    (world -> base -> arm), and a stamped edge may lie on no loop (a loop's consistency can only be checked
    for static poses); remove an edge of the loop first, or make the stamped edge static
    """

    __module__ = "rigidkit.frames"


def _fmt_time(x):
    return repr(float(x))


def _times_array(t, where, name):
    """``t`` as a float64 array of finite times (a new array: the caller's
    may change later), any shape."""
    arr = np.asarray(t)
    if arr.dtype.kind not in "iuf":
        raise TypeError(f"{where}: {name} must be real numbers (seconds); got an array of dtype {arr.dtype}")
    arr = arr.astype(np.float64)  # a copy even if float64
    if not np.isfinite(arr).all():
        bad = np.argwhere(~np.isfinite(arr))[0]
        at = f"[{', '.join(str(int(i)) for i in bad)}]" if arr.ndim else ""
        raise ValueError(f"{where}: {name}{at} is {float(arr[tuple(bad)])!r}; times must be finite numbers of seconds")
    return arr


def _stamps(times, where):
    """The stamps of new data: 1-D, finite, strictly increasing float64."""
    t = _times_array(times, where, "times")
    if t.ndim == 0:
        t = t.reshape(1)
    if t.ndim != 1:
        raise ValueError(f"{where}: times must be one-dimensional (one stamp per pose); got shape {t.shape}")
    if t.size == 0:
        raise ValueError(f"{where}: times is empty; a stamped edge needs at least one stamp")
    steps = np.diff(t)
    if (steps <= 0).any():
        i = int(np.argmax(steps <= 0)) + 1
        raise ValueError(
            f"{where}: times must be strictly increasing; times[{i}] = {_fmt_time(t[i])} does not come after "
            f"times[{i - 1}] = {_fmt_time(t[i - 1])}"
        )
    return t


class _Stamped:
    """The data of one stamped edge ᵃT_b(t): its stamps, the stamped 4×4
    matrices (returned as they are at a stamp), their quaternions
    (converted once, here) and, for the interval from each stamp to the
    next, the axis and angle of the relative rotation q_k* ⊗ q_{k+1} (the
    shorter arc), in buffers with spare room at the end.

    The data is ``[lo:hi]`` of each buffer: dropping old data moves ``lo``,
    appending newer data writes after ``hi``, and only when the room runs
    out are the buffers reallocated, at twice the size of the data, so an
    append costs O(its own size) amortised.
    """

    __slots__ = ("t", "T", "q", "p", "ax", "th", "lo", "hi")

    def __init__(self, t, T, q):
        n = len(t)
        self._alloc(max(2 * n, 8), T.dtype)
        self.t[:n], self.T[:n], self.q[:n], self.p[:n] = t, T, q, T[:, :3, 3]
        self.lo, self.hi = 0, n
        self._intervals(0, n)

    def _alloc(self, cap, dtype):
        self.t = np.empty(cap, np.float64)
        self.T = np.empty((cap, 4, 4), dtype)
        self.q = np.empty((cap, 4), dtype)
        self.p = np.empty((cap, 3), dtype)  # the translations again, contiguous for the gathers
        self.ax = np.empty((cap, 3), dtype)
        self.th = np.empty(cap, dtype)

    def _intervals(self, i, j):
        """The relative rotations of the intervals from stamp k to k + 1
        for k in [i, j − 1): the canonical axis-angle of q_k* ⊗ q_{k+1},
        θ ∈ [0, π], so that slerp at fraction s is q_k ⊗ R(s θ, axis)."""
        if j - i < 2:
            return
        q = self.q
        r = quat_mul(quat_conj(q[i : j - 1]), q[i + 1 : j])
        self.th[i : j - 1], self.ax[i : j - 1] = axis_angle_from_quat(r)

    @property
    def n(self):
        return self.hi - self.lo

    def times(self):
        return self.t[self.lo : self.hi]

    def matrices(self):
        return self.T[self.lo : self.hi]

    def _realloc(self, room, dtype):
        n, lo, hi = self.n, self.lo, self.hi
        old = self.t, self.T, self.q, self.p, self.ax, self.th
        self._alloc(max(2 * (n + room), 8), dtype)
        for new, was in zip((self.t, self.T, self.q, self.p, self.ax, self.th), old):
            new[:n] = was[lo:hi]
        self.lo, self.hi = 0, n

    def add(self, t, T, q):
        """New data; stamps after the last are appended, others merged in
        (an equal stamp is replaced)."""
        dtype = np.result_type(self.T.dtype, T.dtype)
        k = len(t)
        if self.n == 0 or t[0] > self.t[self.hi - 1]:
            if dtype != self.T.dtype or self.hi + k > len(self.t):
                self._realloc(k, dtype)
            h = self.hi
            self.t[h : h + k], self.T[h : h + k], self.q[h : h + k], self.p[h : h + k] = t, T, q, T[:, :3, 3]
            self.hi += k
            self._intervals(max(h - 1, self.lo), self.hi)  # the new intervals, and the one joining old and new
            return
        # Overlapping data: merged in time order, O(old + new).  The stable
        # sort keeps an old stamp before an equal new one, and of each run of
        # equal stamps the last (the new one) is kept.
        all_t = np.concatenate([self.times(), t])
        order = np.argsort(all_t, kind="stable")
        s = all_t[order]
        keep = np.ones(len(s), bool)
        keep[:-1] = s[1:] != s[:-1]
        idx = order[keep]
        T_all = np.concatenate([self.matrices(), T.astype(dtype, copy=False)])[idx]
        q_all = np.concatenate([self.q[self.lo : self.hi], q.astype(dtype, copy=False)])[idx]
        self.__init__(all_t[idx], T_all, q_all)

    def drop_before(self, time):
        """Drop the stamps before ``time``; the number dropped."""
        k = int(np.searchsorted(self.times(), time, side="left"))
        self.lo += k
        return k

    def describe(self):
        if self.n == 0:
            return "stamped: no data"
        t = self.times()
        return f"stamped: {self.n} pose{'s' if self.n != 1 else ''}, t {float(t[0]):g} .. {float(t[-1]):g}"

    def _locate(self, u):
        """j with ts[j] ≤ u < ts[j + 1] for each time (−1 before the first
        stamp, n − 1 at or after the last), as searchsorted gives it.  Many
        times at once are first guessed by interpolation (stamps from a
        sensor are close to evenly spaced), each guess checked against its
        two neighbours, and searchsorted asked only where a guess is wrong:
        the answer is searchsorted's in every case."""
        ts = self.times()
        n = len(ts)
        if len(u) < 32 or n < 32:
            return np.searchsorted(ts, u, side="right") - 1
        rate = (n - 1) / (ts[-1] - ts[0])
        j = ((u - ts[0]) * rate).astype(np.intp)  # truncation: the floor for u ≥ ts[0]; u < ts[0] fails the check
        np.clip(j, 0, n - 1, out=j)
        ok = np.take(ts, j) <= u
        ok &= (j == n - 1) | (u < np.take(ts, j + 1, mode="clip"))
        if not ok.all():
            bad = ~ok
            j[bad] = np.searchsorted(ts, u[bad], side="right") - 1
        return j

    def at(self, u, ext, a, b, where):
        """ᵃT_b at the times ``u`` (1-D float64), (n, 4, 4): the stamped
        matrix at a stamp, bit for bit; between stamps slerp of the
        quaternions and linear interpolation of the translations; within
        ``ext`` seconds beyond the data, the same formulas extrapolated from
        the nearest two stamps (the only one held, with a single stamp)."""
        n = self.n
        ts = self.times()
        if n == 0:
            raise ExtrapolationError(
                f"{where}: the stamped edge {a!r} -> {b!r} has no data (drop_before or the buffer dropped it all); "
                f"set_transform({a!r}, {b!r}, poses, times) adds some"
            )
        t0, t1 = ts[0], ts[-1]
        bad = (u < t0 - ext) | (u > t1 + ext)
        if bad.any():
            raise ExtrapolationError(self._outside(u, bad, ext, a, b, where))
        lo = self.lo
        if n == 1:
            return np.repeat(self.T[lo : lo + 1], len(u), axis=0)
        if len(u) == 1:
            return self._at_one(float(u[0]), a, b, where)
        # j: the stamp at or before each time (−1 before the first); i: the
        # left end of the interval used, so that times beyond the data
        # extrapolate from the first or last interval.
        j = self._locate(u)
        i = np.clip(j, 0, n - 2)
        ta, tb = np.take(ts, i), np.take(ts, i + 1)
        dtype = self.T.dtype
        s = ((u - ta) / (tb - ta)).astype(dtype, copy=False)
        i += lo
        # slerp(q_i, q_{i+1}, s) = q_i ⊗ (q_i* ⊗ q_{i+1})^s (Shoemake), the
        # relative rotation's axis and angle θ ∈ [0, π] (the shorter arc)
        # held per interval since the data was added: at lookup its power
        # is the rotation by s θ about that axis, one vectorised sincos.
        r = quat_from_axis_angle(s * np.take(self.th, i), np.take(self.ax, i, axis=0))
        q = quat_mul(np.take(self.q, i, axis=0), r)
        out = np.empty((len(u), 4, 4), dtype)
        out[:, :3, :3] = matrix_from_quat(q)
        # (1 − s) p0 + s p1 rather than p0 + s (p1 − p0): no difference of
        # two finite translations to overflow.
        p0 = np.take(self.p, i, axis=0)
        p1 = np.take(self.p, i + 1, axis=0)
        p0 *= (1 - s)[:, None]
        p1 *= s[:, None]
        p0 += p1
        out[:, :3, 3] = p0
        out[:, 3, :3] = 0
        out[:, 3, 3] = 1
        jc = np.maximum(j, 0)
        exact = np.take(ts, jc) == u
        if exact.any():
            out[exact] = self.T[lo + jc[exact]]
        if not np.isfinite(out).all():
            raise ValueError(
                f"{where}: interpolating the stamped edge {a!r} -> {b!r} overflows {dtype} (translations near the "
                f"largest {dtype} number)"
            )
        return out

    def _at_one(self, x, a, b, where):
        """at() for one time (in range, two stamps or more), the same
        operations on one element without the gathers: a lookup at one time
        is a few microseconds of NumPy calls, not dozens."""
        ts, lo, n = self.times(), self.lo, self.n
        j = int(np.searchsorted(ts, x, side="right")) - 1
        if j >= 0 and ts[j] == x:
            return self.T[lo + j][None].copy()
        i = min(max(j, 0), n - 2)
        dtype = self.T.dtype.type
        s = dtype((x - ts[i]) / (ts[i + 1] - ts[i]))
        k = lo + i
        out = np.empty((1, 4, 4), self.T.dtype)
        out[0, :3, :3] = matrix_from_quat(quat_mul(self.q[k], quat_from_axis_angle(s * self.th[k], self.ax[k])))
        out[0, :3, 3] = self.p[k] * (1 - s) + self.p[k + 1] * s
        out[0, 3, :3] = 0
        out[0, 3, 3] = 1
        if not np.isfinite(out).all():
            raise ValueError(
                f"{where}: interpolating the stamped edge {a!r} -> {b!r} overflows {self.T.dtype} (translations near "
                f"the largest {self.T.dtype} number)"
            )
        return out

    def _outside(self, u, bad, ext, a, b, where):
        ts = self.times()
        wrong = u[bad]
        if len(wrong) <= 3:
            what = ", ".join(_fmt_time(x) for x in wrong)
            what = f"the time{'s' if len(wrong) > 1 else ''} {what} {'are' if len(wrong) > 1 else 'is'}"
        else:
            what = (
                f"{len(wrong)} of the {len(u)} times (from {_fmt_time(wrong.min())} to {_fmt_time(wrong.max())}) are"
            )
        beyond = "outside" if ext == 0 else f"more than extrapolation={ext:g} s outside"
        stamps = f"{self.n} stamp{'s' if self.n != 1 else ''}"
        return (
            f"{where}: {what} {beyond} the data of the stamped edge {a!r} -> {b!r} ({stamps}, from "
            f"{_fmt_time(ts[0])} to {_fmt_time(ts[-1])} s): look up times in that range (time_range(target, source) "
            f"gives a path's), or allow extrapolation=seconds beyond it"
        )


class FrameGraph:
    """A graph of frames joined by poses: add ᴬT_B, ask for any ᴬT_C, at
    any time.

    Every pose added must carry both frame labels, and two frames are joined
    by at most one edge: :meth:`add` refuses an edge that is already there,
    :meth:`set_transform` adds or replaces one (a moving joint) and
    :meth:`remove` takes one out.  An edge that joins two frames already
    connected closes a loop: it is checked against the pose the graph already
    implies and refused with :class:`LoopError` if the two differ by
    more than the tolerance (rotation angle ≤ ``tol``, distance between
    origins ≤ ``tol · (1 + |p|)``); a consistent loop edge is kept (and
    listed) but lookups use the first path found.  Replacing an edge that
    lies on such a loop checks the loop again.

    **Time.** ``set_transform(parent, child, poses, times)`` makes a stamped
    edge ᵖᵃʳᵉⁿᵗT_child(t), sampled at ``times`` (seconds), as tf2's buffer
    does; ``get(target, source, t)`` interpolates each stamped edge on the
    path at ``t`` (a time or an array of times of any shape) and composes the
    path for all the times at once:

    - at a stamp, the stamped pose exactly (bit for bit);
    - between two stamps, slerp of the rotation (from the quaternions,
      converted once when the data is added) and linear interpolation of the
      translation, at the same fraction of the interval.  This is tf2's
      choice: the origin moves on the straight line between the two samples,
      whatever the rotation does, so a sampled trajectory of the origin is
      interpolated as a trajectory of points is.  Screw interpolation
      (:meth:`Pose.interp`) moves the origin on a helix about the screw axis
      instead, which strays from the chord for a frame whose origin is far
      from that axis (a camera on a turning mast), and couples the position
      to the rotation;
    - outside the data of an edge, :class:`ExtrapolationError` (naming the
      edge, its data and the times), unless extrapolation is allowed
      (``extrapolation=`` seconds, here or per call; 0 by default): within
      that bound the first or last interval's formulas are extrapolated (a
      single stamp is held);
    - ``t=None`` (no time) on a path through a stamped edge is an error that
      names the edge; there is no implicit "latest" time
      (:meth:`time_range` gives the times the path has data for, and
      ``get(a, b, graph.time_range(a, b)[1])`` is tf2's latest common time);
    - a path of static edges ignores ``t`` but for its shape: the pose
      broadcast against ``t``'s shape.

    New stamps after an edge's last are appended (amortised O(new data));
    stamps that overlap its data are merged in time order, a stamp equal to
    one held replacing it.  After each addition an edge's stamps older than
    its newest − ``buffer`` seconds are dropped (tf2's rule); :meth:`drop_before`
    drops data explicitly.  A stamped edge must not lie on a loop: one that
    would close a loop, and a static edge that would close a loop through a
    stamped one, raise :class:`LoopError`.  Time travel (tf2's
    ``lookupTransform(target, target_time, source, source_time,
    fixed_frame)``): ``get(target, source, t, source_time=ts, fixed=F)`` is
    ᵗᵃʳᵍᵉᵗT_F(t) @ ᶠT_source(ts).

    Lookups: the edges that do not close loops form a spanning forest (the
    edges taken in the order added, each kept if it joins two trees), kept
    as parent pointers and depths (rebuilt lazily, O(frames), after the
    forest changes).  ``get(a, b)`` walks from both ends to their lowest
    common ancestor and composes the edges along the path, in path order
    (inverting those walked backwards); results are cached per (a, b) pair
    (least recently used, 4096 pairs): for a path through stamped edges the
    cache holds the static runs of the path composed, never a result at a
    time.  Adding an edge never changes a path in the forest, so the cache
    stays valid; replacing or removing an edge drops exactly the cached
    lookups whose path runs through it (removing a forest edge may promote a
    loop edge, which only creates paths); adding stamped data to a stamped
    edge drops none.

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
    buffer : float or None, optional
        Seconds of stamped data each edge keeps before its newest stamp
        (default 10.0, tf2's); ``None`` keeps everything.
    extrapolation : float, optional
        Seconds beyond a stamped edge's data that lookups may extrapolate
        (default 0.0: none).

    Examples
    --------
    >>> import numpy as np, rigidkit as rk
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

    A stamped edge: the base drives along x at 1 m/s while turning about z;
    look it up at one time or many.

    >>> times = np.array([0.0, 1.0, 2.0])
    >>> drive = rk.Pose(rk.Rotation.from_rotvec([[0, 0, 0], [0, 0, 0.5], [0, 0, 1.0]]), [[0, 0, 0], [1, 0, 0], [2, 0, 0]])
    >>> g.set_transform("world", "base", drive, times=times)
    >>> g.get("world", "base", 0.5).translation
    array([0.5, 0. , 0. ])
    >>> g.get("world", "camera", [[0.0, 0.5], [1.0, 1.5]]).shape
    (2, 2)
    >>> bool(np.isclose(g.get("world", "base", 1.5).rotation.magnitude(), 0.75))
    True
    >>> g.time_range("camera", "world")
    (0.0, 2.0)
    >>> print(g)
    FrameGraph: 3 frames, 2 edges
    world
    └── base  [stamped: 3 poses, t 0 .. 2]
        └── camera
    """

    _CACHE_SIZE = 4096

    def __init__(self, poses=(), *, tol=None, buffer=10.0, extrapolation=0.0):
        if buffer is not None:
            buffer = self._seconds(buffer, "buffer", positive=True)
        self._buffer = buffer
        self._extrapolation = self._seconds(extrapolation, "extrapolation")
        self._tol = tol
        self._lock = threading.Lock()  # not re-entrant: no locked method calls another
        self._order = []  # frames in the order first seen
        self._edges = {}  # edge id -> (parent, child, Pose or _Stamped), in the order added
        self._pair = {}  # (a, b) and (b, a) -> edge id
        self._next_id = 0
        self._adj = {}  # frame -> list of (neighbour, edge id) over forest edges
        self._uf = {}  # union-find parent
        self._loops = set()  # ids of the edges that close loops (not in the forest)
        self._tree = None  # frame -> (parent or None, edge id, depth); None when stale
        # (a, b) -> (value, edge ids of the path); value is the Pose of a
        # static path, or for a path through stamped edges a tuple of
        # segments: Poses (static runs, composed) and (edge id, forward).
        self._cache = OrderedDict()
        self._through = {}  # edge id -> set of cached (a, b) whose path uses it
        for T in poses:
            self.add(T)

    @staticmethod
    def _seconds(x, name, positive=False):
        where = "FrameGraph"
        if isinstance(x, bool) or not isinstance(x, int | float | np.integer | np.floating):
            raise TypeError(f"{where}: {name} must be a number of seconds; got {type(x).__name__}")
        x = float(x)
        if not (x > 0 if positive else x >= 0) or math.isnan(x):
            raise ValueError(f"{where}: {name} must be {'positive' if positive else '≥ 0'} seconds; got {x!r}")
        return x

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
        labels) as a static edge A → B.

        Raises
        ------
        FrameGraphError
            If A and B are already joined by an edge (:meth:`set_transform`
            replaces it, :meth:`remove` removes it).
        LoopError
            If the edge closes a loop whose poses disagree by more than the
            tolerance, or a loop through a stamped edge; the graph is left
            unchanged.
        """
        if type(T_AB) is not Pose:
            raise TypeError(f"FrameGraph.add takes a Pose; got {type(T_AB).__name__}")
        a, b = T_AB.frames
        if a is None or b is None:
            raise ValueError(f"FrameGraph.add: the pose must name both frames; got frames {fmt_frames(T_AB.frames)}")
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

    def set_transform(self, parent, child, poses, times=None, *, tol=None):
        """Add the edge ``parent`` → ``child`` with the pose ``poses``
        (ᵖᵃʳᵉⁿᵗT_child), or replace the edge that joins the two frames (in
        either direction; it is then stored as given); with ``times``, add
        stamped data to it.

        Without ``times`` the edge is static (a replaced stamped edge
        becomes static).  With ``times``, ``poses`` holds one pose per stamp
        and the edge is stamped: a new edge, or a static one replaced, holds
        this data; a stamped edge gets it added (stamps after its last are
        appended, overlapping stamps merged in time order with an equal
        stamp replaced), after which the stamps older than its newest −
        ``buffer`` are dropped.

        Only the cached lookups whose path runs through this edge are
        recomputed (none when data is added to a stamped edge).  An edge that
        closes a loop, or a forest edge that some loop runs through, is
        checked for consistency as in :meth:`add`; a stamped edge may lie on
        no loop.

        Parameters
        ----------
        parent, child : str
            The frames: the edge is ᵖᵃʳᵉⁿᵗT_child.
        poses : Pose or array_like, shape (..., 4, 4), or (K,) / (K, 4, 4) with times
            A :class:`~rigidkit.Pose` whose known frame labels are
            ``(parent, child)`` (unknown ones are filled in), or homogeneous
            matrices, validated as by :meth:`Pose.from_matrix`.  With
            ``times``: NumPy float32 or float64, one pose per stamp (a
            single pose for a single stamp).
        times : array_like, shape (K,), optional
            The stamps of the poses, seconds: finite and strictly increasing
            (a number for a single stamp).
        tol : float, optional
            The loop-consistency tolerance for this edge (default: the
            graph's).

        Raises
        ------
        NotRigidError
            If a pose is not a rigid transform.
        LoopError
            If the new pose makes a loop inconsistent, or the edge is
            stamped and would lie on a loop; the graph is left unchanged.
        FrameGraphError
            If stamped data is added to a stamped edge stored the other way
            round.

        Examples
        --------
        >>> import numpy as np, rigidkit as rk
        >>> g = rk.FrameGraph()
        >>> g.set_transform("odom", "base", rk.Pose.identity(), times=0.0)
        >>> g.set_transform("odom", "base", rk.Pose(rk.Rotation.identity(), [1.0, 0, 0]), times=1.0)  # appended
        >>> g.stamps("odom", "base")
        array([0., 1.])
        >>> g.get("odom", "base", 0.25).translation
        array([0.25, 0.  , 0.  ])
        """
        where = "FrameGraph.set_transform"
        parent, child, T = self._prepared(parent, child, poses, times, where)
        with self._lock:
            self._put(parent, child, T, tol, where)

    def set_transforms(self, edges, times=None, *, tol=None):
        """:meth:`set_transform` for several edges at once: every edge is
        validated first, then all are put in under one hold of the graph's
        lock, so that a lookup running in another thread sees all of them
        changed or none (:meth:`set_joints` sets a robot's joints so).

        Parameters
        ----------
        edges : iterable of (parent, child, poses)
            As :meth:`set_transform`'s arguments.
        times : array_like, optional
            The stamps of every edge's poses (stamped edges), as for
            :meth:`set_transform`.
        tol : float, optional

        Raises
        ------
        FrameGraphError, ValueError, TypeError
            As :meth:`set_transform`.  A bad label, pose or stamp is found
            before anything changes; an edge that closes a loop
            inconsistently (checked in order, as it is put in) leaves the
            edges before it changed.

        Examples
        --------
        >>> import rigidkit as rk
        >>> g = rk.FrameGraph()
        >>> g.set_transforms([("world", "a", rk.Pose.identity()), ("a", "b", rk.Pose.identity())])
        >>> g.edges()
        [('world', 'a'), ('a', 'b')]
        """
        where = "FrameGraph.set_transforms"
        ready = [self._prepared(p, c, T, times, where) for p, c, T in edges]
        with self._lock:
            for parent, child, T in ready:
                self._put(parent, child, T, tol, where)

    def _prepared(self, parent, child, poses, times, where):
        """The checked labels and the edge's data (a Pose, or a _Stamped)."""
        parent, child = check_label(parent, where), check_label(child, where)
        if parent is None or child is None:
            raise TypeError(f"{where}: parent and child must be frame names (non-empty strings)")
        if parent == child:
            raise ValueError(f"{where}: a pose from {parent!r} to itself is not an edge")
        if type(poses) is Pose:
            frames = same_frames(poses.frames, (parent, child), f"{where}({parent!r}, {child!r}, poses)")
            T = poses if frames == poses.frames else Pose._new(poses._data, frames)
        elif isinstance(poses, FramedBatch | Vector | Point):
            raise TypeError(f"{where}: poses must be a Pose or homogeneous matrices; got {type(poses).__name__}")
        else:
            try:
                T = Pose.from_matrix(poses, frames=(parent, child))
            except ValueError as err:
                if np.shape(poses)[-2:] != (4, 4):
                    raise
                detail = str(err).partition(": ")[2] or str(err)
                raise NotRigidError(
                    f"{where}({parent!r}, {child!r}): the pose{'s are' if times is not None else ' is'} not a rigid "
                    f"transform: {detail}"
                ) from None
        if times is not None:
            T = self._stamped_data(parent, child, T, times, where)
        return parent, child, T

    def _put(self, parent, child, T, tol, where):
        """The locked half of set_transform (the caller holds the lock)."""
        e = self._pair.get((parent, child))
        if e is None:
            self._insert(parent, child, T, tol, where)
            if type(T) is _Stamped:
                self._trim(T)
            return
        a, b, old = self._edges[e]
        if type(T) is _Stamped and type(old) is _Stamped:
            if (a, b) != (parent, child):
                raise FrameGraphError(
                    f"{where}: the stamped edge is stored as {a!r} -> {b!r}; add its data in that direction "
                    f"(set_transform({a!r}, {b!r}, the inverse poses, times)), or remove({a!r}, {b!r}) first"
                )
            old.add(T.times(), T.matrices(), T.q[T.lo : T.hi])
            self._trim(old)
        else:
            self._replace(e, parent, child, T, tol, where)
            if type(T) is _Stamped:
                self._trim(T)

    def _stamped_data(self, parent, child, T, times, where):
        """The validated data of a stamped edge, as a _Stamped."""
        t = _stamps(times, where)
        M = T._data
        if not isinstance(M, np.ndarray):
            raise TypeError(
                f"{where}: stamped poses must be NumPy arrays (interpolation runs on NumPy); got {type(M).__module__}"
                f".{type(M).__name__}"
            )
        if M.dtype not in (np.float32, np.float64):
            raise TypeError(f"{where}: stamped poses must be float32 or float64; got {M.dtype}")
        if M.ndim == 2 and len(t) == 1:
            M = M[None]
        if M.ndim != 3 or M.shape[0] != len(t):
            raise ValueError(
                f"{where}: {len(t)} stamp{'s' if len(t) != 1 else ''} need{'s' if len(t) == 1 else ''} {len(t)} "
                f"pose{'s' if len(t) != 1 else ''}, a batch of shape ({len(t)},); got poses of batch shape {M.shape[:-2]}"
            )
        return _Stamped(t, M, quat_from_matrix(M[:, :3, :3]))

    def _trim(self, st):
        if self._buffer is not None and st.n:
            st.drop_before(st.times()[-1] - self._buffer)

    def drop_before(self, time, parent=None, child=None):
        """Drop the stamped data before ``time`` (seconds), from every
        stamped edge or from the one joining ``parent`` and ``child``; the
        number of stamps dropped.  An edge left without data stays in the
        graph, and lookups through it raise :class:`ExtrapolationError`
        until data is added.

        Examples
        --------
        >>> import rigidkit as rk
        >>> g = rk.FrameGraph(buffer=None)
        >>> g.set_transform("odom", "base", rk.Pose.identity((4,)), times=[0.0, 1.0, 2.0, 3.0])
        >>> g.drop_before(1.5)
        2
        >>> g.stamps("odom", "base")
        array([2., 3.])
        """
        where = "FrameGraph.drop_before"
        time = _times_array(time, where, "time")
        if time.ndim:
            raise ValueError(f"{where}: time must be one number of seconds; got shape {time.shape}")
        time = float(time)
        if (parent is None) != (child is None):
            raise TypeError(f"{where}: give both parent and child (one edge), or neither (every stamped edge)")
        with self._lock:
            if parent is None:
                return sum(T.drop_before(time) for _, _, T in self._edges.values() if type(T) is _Stamped)
            T = self._stamped_edge(parent, child, where)
            return T.drop_before(time)

    def _stamped_edge(self, a, b, where):
        e = self._pair.get((a, b))
        if e is None:
            raise FrameGraphError(f"{where}: no edge joins {a!r} and {b!r} (edges() lists them)")
        x, y, T = self._edges[e]
        if type(T) is not _Stamped:
            raise FrameGraphError(f"{where}: the edge {x!r} -> {y!r} is static, not stamped")
        return T

    def stamps(self, parent, child):
        """The stamps (seconds, a copy) of the stamped edge joining
        ``parent`` and ``child`` (either direction), oldest first."""
        with self._lock:
            return self._stamped_edge(parent, child, "FrameGraph.stamps").times().copy()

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

    def _loop_refusal(self, a, b, where, stamped):
        """LoopError for a stamped edge on a loop: ``stamped`` is the
        stamped edge (a pair), the edge a -> b closing the loop."""
        path = " -> ".join(self._path_frames(a, b))
        if stamped == (a, b):
            what = f"the edge {a!r} -> {b!r} would close a loop: the graph already joins them ({path})"
        else:
            what = (
                f"the edge {a!r} -> {b!r} would close a loop ({path}) through the stamped edge "
                f"{stamped[0]!r} -> {stamped[1]!r}"
            )
        return LoopError(
            f"{where}: {what}, and a stamped edge may lie on no loop (a loop's consistency can only be checked "
            f"for static poses); remove an edge of the loop first, or make the stamped edge static"
        )

    def _insert(self, a, b, T, tol, where):
        """A new edge a → b (none joins a and b yet): a loop edge, checked,
        or a forest edge joining two trees."""
        e = self._next_id
        if self._connected(a, b):
            if type(T) is _Stamped:
                raise self._loop_refusal(a, b, where, (a, b))
            for f in self._path_edges(a, b):
                x, y, S = self._edges[f]
                if type(S) is _Stamped:
                    raise self._loop_refusal(a, b, where, (x, y))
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
        if type(T) is _Stamped:  # it must lie on no loop
            if e in self._loops:
                raise self._loop_refusal(a, b, where, (a, b))
            for l in sorted(self._loops):
                x, y, _ = self._edges[l]
                if e in self._path_edges(x, y):
                    raise self._loop_refusal(x, y, where, (a, b))
            self._edges[e] = (a, b, T)
            self._invalidate(e)
            return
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
        edge that now joins two trees joins it.  (A stamped edge lies on no
        loop, so it is a bridge and stays in the forest.)"""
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
        dist4 = numpy_norm(q0 - q1)
        scale4 = 0.25 + np.maximum(numpy_norm(q0), numpy_norm(q1))
        if not ((angle <= tol).all() and (dist4 <= tol * scale4).all()):
            edge = f"the pose {a!r} -> {b!r}"
            if changed is not None:
                edge = f"the new pose {changed[0]!r} -> {changed[1]!r} makes the loop edge {a!r} -> {b!r} inconsistent"
                how = "the edge was not changed"
            else:
                edge += " closes a loop inconsistently"
                how = "the edge was not added" if where == "FrameGraph.add" else "the graph was not changed"
            raise LoopError(
                f"{where}: {edge}: it differs from the pose the graph gives by {float(angle.max()):.3g} rad in "
                f"rotation and {4 * float(dist4.max()):.3g} in translation (tolerance {tol:.3g}); {how}"
            )

    # -- the cache --------------------------------------------------------------

    def _remember(self, key, value, path):
        self._cache[key] = (value, path)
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
        """Static edge ``e`` as a pose from frame ``frm`` to its other end."""
        a, b, T = self._edges[e]
        return T if frm == a else T.inv()

    def _check_frame(self, f):
        if f not in self._uf:
            known = ", ".join(repr(x) for x in self._order[:10]) + (", ..." if len(self._order) > 10 else "")
            raise UnknownFrameError(f"unknown frame {f!r}; the graph has frames {known or '(none)'}")

    def _check_path(self, a, b):
        self._check_frame(a)
        self._check_frame(b)
        if self._find(a) != self._find(b):
            tree = self._tree or self._build_tree()

            def root(f):
                while tree[f][0] is not None:
                    f = tree[f][0]
                return f

            ra, rb = root(a), root(b)
            na = sum(1 for f in self._order if self._find(f) == self._find(a))
            nb = sum(1 for f in self._order if self._find(f) == self._find(b))
            raise NoPathError(
                f"no path from frame {a!r} to frame {b!r}: they are in separate trees ({a!r} in the tree rooted at "
                f"{ra!r}, {na} frame{'s' if na != 1 else ''}; {b!r} in the tree rooted at {rb!r}, {nb} "
                f"frame{'s' if nb != 1 else ''}); an edge joining the two trees (set_transform) makes the lookup "
                f"possible"
            )

    def get(self, target, source, t=None, *, source_time=None, fixed=None, extrapolation=None):
        """ᵗᵃʳᵍᵉᵗT_source composed along the path from ``target`` to
        ``source``, with frames (target, source), at the time(s) ``t``.

        Parameters
        ----------
        target, source : str
            The frames: the result is ᵗᵃʳᵍᵉᵗT_source (it maps source
            coordinates to target coordinates).
        t : float or array_like, any shape, optional
            Seconds.  Each stamped edge on the path is interpolated at these
            times (see the class notes); the result has t's shape broadcast
            (NumPy rules) against the batch shapes of the static edges.
            Required when the path runs through a stamped edge.
        source_time, fixed : optional
            Time travel (tf2's ``lookupTransform`` with a fixed frame): the
            result is ᵗᵃʳᵍᵉᵗT_fixed(t) @ ᶠⁱˣᵉᵈT_source(source_time), for a
            frame ``fixed`` that does not move over the two times (the
            world, the map).  Give both or neither.
        extrapolation : float, optional
            Seconds beyond each stamped edge's data that this lookup may
            extrapolate (default: the graph's, 0 unless set).

        Raises
        ------
        UnknownFrameError, NoPathError
            If a frame is unknown or no path joins them.
        ExtrapolationError
            If a time is outside a stamped edge's data (by more than the
            extrapolation allowed).
        FrameGraphError
            If ``t`` is None and the path runs through a stamped edge.

        Examples
        --------
        >>> import numpy as np, rigidkit as rk
        >>> g = rk.FrameGraph([rk.Pose(rk.Rotation.identity(), [0.0, 0, 1.0], frames=("base", "camera"))])
        >>> g.set_transform("map", "base", rk.Pose(rk.Rotation.identity(), [[0.0, 0, 0], [2.0, 0, 0]]), times=[0.0, 1.0])
        >>> g.get("map", "camera", np.linspace(0.0, 1.0, 3)).translation
        array([[0., 0., 1.],
               [1., 0., 1.],
               [2., 0., 1.]])
        >>> g.get("map", "camera")
        Traceback (most recent call last):
            ...
        rigidkit.frames.FrameGraphError: FrameGraph.get: the path from 'map' to 'camera' runs through the stamped edge 'map' -> 'base': pass a time, get('map', 'camera', t) (time_range('map', 'camera') gives the times the path has data for)

        Where the camera is now of a point it saw at t = 0 (time travel through the map):

        >>> g.get("camera", "camera", 1.0, source_time=0.0, fixed="map").translation
        array([-2.,  0.,  0.])
        """
        where = "FrameGraph.get"
        if fixed is None and source_time is None and t is None and extrapolation is None:
            with self._lock:  # today's lookup: a cache hit is a dict read
                hit = self._cache.get((target, source))
                if hit is not None and type(hit[0]) is Pose:
                    self._cache.move_to_end((target, source))
                    return hit[0]
                return self._lookup(target, source, None, 0.0, where)
        ext = self._extrapolation if extrapolation is None else self._seconds(extrapolation, "extrapolation")
        u = None if t is None else _times_array(t, where, "t")
        if (fixed is None) != (source_time is None):
            raise TypeError(
                f"{where}: time travel takes both source_time and fixed (the frame that stays put between the two "
                "times); give both or neither"
            )
        if fixed is None:
            with self._lock:
                return self._lookup(target, source, u, ext, where)
        us = _times_array(source_time, where, "source_time")
        with self._lock:
            left = self._lookup(target, fixed, u, ext, where)
            right = self._lookup(fixed, source, us, ext, where)
        return Pose._new(_ps.transform_mul(left._data, right._data), (target, source))

    def _lookup(self, a, b, u, ext, where):
        """ᵃT_b at the times ``u`` (an array, or None); the lock is held."""
        key = (a, b)
        hit = self._cache.get(key)
        if hit is not None:
            self._cache.move_to_end(key)
            value = hit[0]
        else:
            self._check_path(a, b)
            if a == b:
                value, path = Pose.identity(frames=(a, a)), ()
            else:
                value, path = self._segments(a, b)
            self._remember(key, value, path)
        if type(value) is Pose:
            if u is None:
                return value
            M = value._data
            if not isinstance(M, np.ndarray):
                raise TypeError(f"{where}: lookups at times compose NumPy poses; the path from {a!r} to {b!r} holds "
                                f"{type(M).__module__}.{type(M).__name__}")
            shape = self._shape(M.shape[:-2], u.shape, a, b, where)
            return Pose._new(np.broadcast_to(M, (*shape, 4, 4)), (a, b))
        if u is None:
            e = next(s[0] for s in value if type(s) is tuple)
            x, y, _ = self._edges[e]
            raise FrameGraphError(
                f"{where}: the path from {a!r} to {b!r} runs through the stamped edge {x!r} -> {y!r}: pass a time, "
                f"get({a!r}, {b!r}, t) (time_range({a!r}, {b!r}) gives the times the path has data for)"
            )
        static = [s._data.shape[:-2] for s in value if type(s) is Pose]
        self._shape(np.broadcast_shapes(*static) if static else (), u.shape, a, b, where)
        flat = u.reshape(-1)
        out = None
        for s in value:
            if type(s) is Pose:
                M = s._data
            else:
                e, forward = s
                x, y, st = self._edges[e]
                M = st.at(flat, ext, x, y, where).reshape(*u.shape, 4, 4)
                if not forward:
                    M = _ps.transform_inv(M)
            out = M if out is None else _ps.transform_mul(out, M)
        return Pose._new(out, (a, b))

    @staticmethod
    def _shape(batch, tshape, a, b, where):
        try:
            return np.broadcast_shapes(batch, tshape)
        except ValueError:
            raise ValueError(
                f"{where}: the times' shape {tshape} does not broadcast against the batch shape {batch} of the "
                f"static edges on the path from {a!r} to {b!r} (NumPy rules)"
            ) from None

    def _segments(self, a, b):
        """The path from a to b for lookups: the Pose of a static path, or a
        tuple of segments (static runs composed as Poses, stamped edges as
        (edge id, forward)); and the path's edge ids."""
        up, down = self._walk(a, b)
        steps, frm = [], a
        for to, e in [*up, *reversed(down)]:
            steps.append((e, frm))
            frm = to
        segments, run = [], None
        for e, frm in steps:
            x, _, T = self._edges[e]
            if type(T) is _Stamped:
                if run is not None:
                    segments.append(run)
                    run = None
                segments.append((e, frm == x))
            else:
                P = self._edge_pose(e, frm)
                run = P if run is None else run @ P
        if run is not None:
            segments.append(run)
        path = tuple(e for _, e in up) + tuple(e for _, e in down)
        if len(segments) == 1 and type(segments[0]) is Pose:
            return segments[0], path
        for s in segments:
            if type(s) is Pose and not isinstance(s._data, np.ndarray):
                raise TypeError(
                    f"FrameGraph.get: a path through a stamped edge composes NumPy poses; the static edges from "
                    f"{a!r} to {b!r} hold {type(s._data).__module__}.{type(s._data).__name__}"
                )
        return tuple(segments), path

    def time_range(self, target, source):
        """``(start, end)``: the times (seconds) at which every stamped edge
        on the path from ``target`` to ``source`` has data, or None for a
        path of static edges.  ``end`` is tf2's latest common time.

        Raises
        ------
        ExtrapolationError
            If the stamped edges on the path have no time in common.

        Examples
        --------
        >>> import rigidkit as rk
        >>> g = rk.FrameGraph()
        >>> g.set_transform("map", "odom", rk.Pose.identity((3,)), times=[0.0, 1.0, 2.0])
        >>> g.set_transform("odom", "base", rk.Pose.identity((3,)), times=[0.5, 1.5, 2.5])
        >>> g.time_range("map", "base")
        (0.5, 2.0)
        """
        where = "FrameGraph.time_range"
        with self._lock:
            self._check_path(target, source)
            if target == source:
                return None
            start, end, spans = -math.inf, math.inf, []
            up, down = self._walk(target, source)
            for _, e in [*up, *reversed(down)]:  # in path order, for the message
                x, y, T = self._edges[e]
                if type(T) is not _Stamped:
                    continue
                if T.n == 0:
                    raise ExtrapolationError(f"{where}: the stamped edge {x!r} -> {y!r} has no data")
                ts = T.times()
                start, end = max(start, float(ts[0])), min(end, float(ts[-1]))
                spans.append(f"{x!r} -> {y!r} from {_fmt_time(ts[0])} to {_fmt_time(ts[-1])}")
            if not spans:
                return None
            if start > end:
                raise ExtrapolationError(
                    f"{where}: the stamped edges from {target!r} to {source!r} have no time in common ("
                    + "; ".join(spans) + ")"
                )
            return (start, end)

    def path(self, a, b):
        """The frames along the path from ``a`` to ``b``, both included."""
        with self._lock:
            self._check_path(a, b)
            return self._path_frames(a, b)

    def _path_frames(self, a, b):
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

    def _compose_path(self, a, b):
        """ᵃT_b along a forest path of static edges (loop checks: a loop
        runs through no stamped edge)."""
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
        """The pose stored for the edge a → b (for a stamped edge, its
        stamped poses, a batch of shape (K,) in the order of
        :meth:`stamps`), or FrameGraphError."""
        with self._lock:
            e = self._pair.get((a, b))
            if e is not None and self._edges[e][:2] == (a, b):
                T = self._edges[e][2]
                return Pose._new(T.matrices().copy(), (a, b)) if type(T) is _Stamped else T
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
                a, b, T = self._edges[tree[f][1]]
                if a == f:  # stored child -> parent: the lookup inverts it
                    line += f"  (pose given as {a} -> {b})"
                if type(T) is _Stamped:
                    line += f"  [{T.describe()}]"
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
        per pose ᴬT_B (loop edges dashed, stamped edges bold and labelled
        with their stamp count and range)."""

        def q(s):  # a dot ID in double quotes
            return '"' + s.replace("\\", "\\\\").replace('"', '\\"') + '"'

        with self._lock:
            lines = ["digraph frames {"]
            lines += [f"  {q(f)};" for f in self._order]
            for e, (a, b, T) in self._edges.items():
                style = " [style=dashed]" if e in self._loops else ""
                if type(T) is _Stamped:
                    style = f" [style=bold, label={q(T.describe())}]"
                lines.append(f"  {q(a)} -> {q(b)}{style};")
        lines.append("}")
        return "\n".join(lines)

    # -- URDF robots (the work is in rigidkit.urdf, imported only here) ----------

    @classmethod
    def from_urdf(cls, urdf, *, tol=None):
        """The frames of a URDF robot: one frame per link, one edge per
        joint, ᵖᵃʳᵉⁿᵗT_child = T_origin · T_joint(q), at the home
        configuration (every joint 0, or its nearest limit where 0 is
        outside its limits; floating joints the identity).

        The URDF is read by yourdfpy (``pip install ".[urdf]"`` in a clone),
        without its meshes; joint origins are ``[Rz(yaw) Ry(pitch) Rx(roll),
        xyz]``, rigidkit's extrinsic ``"xyz"`` sequence, and joint axes are
        normalised.  :mod:`rigidkit.urdf` states each joint type's motion
        and value.

        Parameters
        ----------
        urdf : str, bytes or os.PathLike
            A path to the URDF file, or its XML text (a str starting with
            ``<``, or bytes).
        tol : float, optional
            The graph's loop-consistency tolerance (see :class:`FrameGraph`).

        Raises
        ------
        ImportError
            If yourdfpy is not installed.
        ValueError
            If the document is not well-formed XML or not a URDF tree (each
            problem named: a joint type, a zero axis, an unknown link, a
            link with two parents, a loop, a mimic of an unknown joint ...).
        FileNotFoundError
            If the path does not exist.

        Examples
        --------
        :mod:`rigidkit.urdf` has a worked example (it needs yourdfpy).
        """
        from . import urdf as _urdf

        robot = _urdf.load(urdf)
        g = cls(tol=tol)
        state = _urdf.RobotState(robot)
        E, _, used = robot.edges({})
        state.install(g, E, movable_only=False, values=used)
        g._robot = state
        return g

    def _robot_state(self, where):
        state = getattr(self, "_robot", None)
        if state is None:
            raise FrameGraphError(f"FrameGraph.{where}: this graph was not built from a URDF (FrameGraph.from_urdf)")
        return state

    def set_joints(self, values, *, limits="raise", degrees=False, times=None):
        """Set the robot's joints: every joint edge becomes
        T_origin · T_joint(q) for the configurations given, and the pose of
        every link (:meth:`link_poses`) is computed once for the whole batch.
        Returns nothing.

        Parameters
        ----------
        values : dict or array_like
            ``{joint name: value}``, values batched as arrays whose batch
            shapes broadcast (NumPy rules): a number (..., ) for revolute,
            continuous (radians) and prismatic (metres) joints, (..., 3)
            ``(x, y, θ)`` for planar joints, and for floating joints a
            :class:`~rigidkit.Pose`, matrices (..., 4, 4) or 7-vectors
            (..., 7) ``(x, y, z, w, qx, qy, qz)``.  Or one array (..., n)
            holding the coordinates of :attr:`joint_names` in that order
            (each joint's columns: :attr:`joint_slices`; a floating joint's
            are the 7-vector).  Joints not given are at home: 0 (or the
            nearest limit where 0 is outside it; floating: the identity).
            Mimic joints follow their drivers and are not given.
        limits : {"raise", "clip", "ignore"}
            A revolute or prismatic value outside the joint's ``<limit>``
            raises (naming the joint, its limits and the value), is clipped
            to them, or is used as given.
        degrees : bool
            Revolute, continuous and planar angles (and the limits they
            are checked against) in degrees.
        times : array_like, optional
            Passed to :meth:`set_transform` for the joint edges (stamped
            edges).

        Raises
        ------
        ValueError
            An unknown, fixed or mimic joint, a shape that does not fit, a
            value not finite, or one outside its limits; the graph is then
            unchanged.

        Notes
        -----
        Only the movable joints' edges are replaced, all at once
        (:meth:`set_transforms`): a lookup running in another thread sees
        the previous configuration or the new one, never a mixture.
        """
        state = self._robot_state("set_joints")
        E, _, used = state.robot.edges(values, limits=limits, degrees=degrees)
        state.install(self, E, movable_only=True, values=used, times=times)

    def link_transforms(self, root=None):
        """ʳᵒᵒᵗT_link of every link, a read-only array (..., n_links, 4, 4)
        in :attr:`links` order (batch shape that of the last
        :meth:`set_joints`); ``root`` a link, default the URDF's root link.
        Kept from :meth:`set_joints`, or composed again from the graph's
        joint edges if one was replaced since."""
        from . import urdf as _urdf

        state = self._robot_state("link_transforms")
        X = _urdf.relative(state.current(self, FrameGraphError), state.robot, root, FrameGraphError)
        return np.moveaxis(X, 0, -3)

    def link_poses(self, root=None):
        """``{link: Pose ʳᵒᵒᵗT_link}`` for every link (frames (root, link)),
        as :meth:`link_transforms` computes them."""
        from . import urdf as _urdf

        state = self._robot_state("link_poses")
        robot = state.robot
        X = _urdf.relative(state.current(self, FrameGraphError), robot, root, FrameGraphError)
        root = robot.root if root is None else root
        return {link: Pose._new(X[i], (root, link)) for i, link in enumerate(robot.links)}

    def joint_values(self):
        """``{joint name: values}`` for :attr:`joint_names`: the values the
        joint edges were last built from (after ``limits="clip"``; joints
        not given at home), broadcast to the batch shape, read-only, in the
        units of that call (degrees if it had ``degrees=True``); floating
        joints as matrices (..., 4, 4), planar ones (..., 3)."""
        return dict(self._robot_state("joint_values").values)

    @property
    def robot_name(self):
        """The name of the URDF's ``<robot>``."""
        return self._robot_state("robot_name").robot.name

    @property
    def links(self):
        """The robot's links, breadth-first from the root link (parents
        before children; the children of a link in the file's joint order)."""
        return list(self._robot_state("links").robot.links)

    @property
    def root_link(self):
        """The robot's root link (no joint's child)."""
        return self._robot_state("root_link").robot.root

    @property
    def joint_names(self):
        """The joints :meth:`set_joints` sets, in the order of its array
        form: the movable joints that are not mimic joints, in file order."""
        return list(self._robot_state("joint_names").robot.joint_names)

    @property
    def joint_slices(self):
        """``{joint name: slice}``: each joint's columns in :meth:`set_joints`'
        array form (one for revolute, continuous and prismatic joints, three
        for planar, seven for floating)."""
        return dict(self._robot_state("joint_slices").robot.slices)

    @property
    def joints(self):
        """``{joint name: rigidkit.urdf.Joint}`` for every joint, file order
        (type, parent, child, origin, unit axis, limits, mimic)."""
        return dict(self._robot_state("joints").robot.joints)
