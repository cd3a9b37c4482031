"""``FrameGraph``: a graph of frames joined by poses; add ᴬT_B, ask for any ᴬT_C.

It composes :class:`~rigidkit.Pose` objects, so it sits above
:mod:`rigidkit.pose` (which never imports it).
"""

from __future__ import annotations

import threading
from collections import OrderedDict

import numpy as np

from ._frames import FramedBatch, check_label, fmt_frames, numpy_norm, same_frames
from .matrices import rotation_tolerance
from .pose import Pose
from .vectors import Point, Vector

__all__ = ["FrameGraphError", "FrameGraph"]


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

    # The name tracebacks show and users catch: rigidkit.frames re-exports it,
    # so the name and pickles stay as they were.
    __module__ = "rigidkit.frames"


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
        where = "FrameGraph.set_transform"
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

    # -- URDF robots (the work is in rigidkit.urdf, imported only here) ----------

    @classmethod
    def from_urdf(cls, urdf, *, tol=None):
        """The frames of a URDF robot: one frame per link, one edge per
        joint, ᵖᵃʳᵉⁿᵗT_child = T_origin · T_joint(q), at the home
        configuration (every joint 0, or its nearest limit where 0 is
        outside its limits; floating joints the identity).

        The URDF is read by yourdfpy (``pip install "rigidkit[urdf]"``),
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
        Only the movable joints' edges are replaced, each by
        :meth:`set_transform`; a lookup running in another thread during
        the call may see some joints moved and others not.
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
