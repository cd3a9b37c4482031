"""Pictures of frames: RGB triads (x red, y green, z blue) for rotation
matrices, homogeneous transforms, batches, rotation and pose objects and
frame graphs, and the picture of an axis-angle rotation.

Needs matplotlib (``pip install "matplotlib>=3.7"``, or ``pip install ".[plot]"``
from a clone of rigidkit, as the README installs it), imported only when a
function here is called.  Functions given ``ax=None`` draw on a new figure of
fixed size and resolution that is not managed by pyplot (no window opens, no
figure is left open); draw on your own 3-D axes
(``plt.figure().add_subplot(projection="3d")``) to show one interactively.
:func:`save` writes a figure with the Agg renderer and without a timestamp,
so the same picture gives the same bytes.

A frame is drawn where its pose puts it: a rotation ``R_AB`` draws frame B's
axes (the columns of ``R_AB``) at the origin of A, or at ``origin``; a
transform ``T_AB`` draws them at ``p_AB``, the origin of B in A.  Objects are
duck-typed: anything with ``.as_matrix()`` returning (..., 3, 3) or
(..., 4, 4) (``rigidkit.Rotation``, ``rigidkit.Pose``) is drawn as that
matrix, labelled with the second of its ``.frames`` (the child frame B of
ᴬR_B); a frame graph (``.frames()``, ``.edges()``, ``.get(a, b)``) is drawn by
:func:`plot_graph`.
"""

from __future__ import annotations

import numpy as np

from .axis_angle import axis_angle_apply, matrix_from_axis_angle
from .matrices import is_rotation
from .quaternions import quat_normalize

__all__ = ["AXIS_COLORS", "plot_frame", "plot_frames", "plot_graph", "plot_graph_multiples", "plot_axis_angle", "new_axes",
           "save"]

#: Colours of the x, y and z axes: pure red, green and blue (RGB = xyz).
AXIS_COLORS = ("#ff0000", "#00ff00", "#0000ff")
#: The size (inches) and resolution (dots per inch) of a new figure.
FIGSIZE, DPI = (6.0, 6.0), 100
_AXIS_LETTERS = "xyz"
_AXIS_COLOR = "#7f3fbf"  # a rotation axis: purple, far from each of the RGB axis colours
_EDGE_COLOR = "#808080"


def _mpl():
    """The matplotlib modules this needs, or an ImportError that says how to get them."""
    try:
        import matplotlib
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure
    except ImportError as err:
        raise ImportError(
            'rigidkit.plot needs matplotlib: install it with pip install "matplotlib>=3.7" '
            '(or, in a clone of rigidkit, pip install ".[plot]")'
        ) from err
    return matplotlib, Figure, FigureCanvasAgg


def new_axes(*, figsize=FIGSIZE, dpi=DPI):
    """A new 3-D axes on a figure of fixed size, with the Agg canvas.

    Parameters
    ----------
    figsize : (float, float), optional
        Inches; default ``FIGSIZE``.
    dpi : float, optional
        Dots per inch; default ``DPI``.

    Returns
    -------
    mpl_toolkits.mplot3d.axes3d.Axes3D
        Its figure is ``ax.figure``; it is not registered with pyplot.
    """
    _, Figure, FigureCanvasAgg = _mpl()
    fig = Figure(figsize=figsize, dpi=dpi)
    FigureCanvasAgg(fig)
    ax = fig.add_subplot(projection="3d")
    # Draw in the order drawn (the frames over the rotation axis), not by a
    # depth sort that lets a thick arrow hide a frame axis it runs along.
    ax.computed_zorder = False
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.set_zlabel("z")
    return ax


def save(fig_or_ax, path, **kwargs):
    """Save a figure deterministically: Agg renderer, no timestamp or
    software name in the file's metadata.

    Parameters
    ----------
    fig_or_ax : matplotlib.figure.Figure or Axes
        The figure, or an axes on it.
    path : str or path-like
        The format is taken from the suffix (png, svg, pdf, ...).
    **kwargs
        Passed to ``Figure.savefig``.
    """
    matplotlib, _, FigureCanvasAgg = _mpl()
    fig = getattr(fig_or_ax, "figure", fig_or_ax)
    if not isinstance(fig.canvas, FigureCanvasAgg):
        FigureCanvasAgg(fig)
    fmt = kwargs.get("format") or str(path).rpartition(".")[2].lower()
    metadata = {"png": {"Software": None}, "svg": {"Date": None}, "pdf": {"CreationDate": None}}.get(fmt)
    if metadata is not None:
        kwargs.setdefault("metadata", metadata)
    with matplotlib.rc_context({"svg.hashsalt": "rigidkit"}):
        fig.savefig(path, **kwargs)


def _as_frames(func, frame):
    """(R (n, 3, 3), p (n, 3), labels or None, batch shape) of a matrix,
    a transform, a batch of either, or an object with ``.as_matrix()``."""
    label = None
    if hasattr(frame, "as_matrix"):
        frames = getattr(frame, "frames", None)
        if frames is not None and len(frames) == 2:
            label = frames[1] if frames[1] is not None else frames[0]
        frame = frame.as_matrix()
    M = np.asarray(frame, dtype=np.float64)
    if M.ndim < 2 or M.shape[-2:] not in ((3, 3), (4, 4)):
        raise ValueError(
            f"{func}: a frame is a (..., 3, 3) rotation matrix or a (..., 4, 4) transform; got shape {M.shape}"
        )
    batch = M.shape[:-2]
    M = M.reshape(-1, *M.shape[-2:])
    if M.shape[-1] == 4:
        bottom = M[:, 3, :]
        if not np.array_equal(bottom, np.broadcast_to([0.0, 0.0, 0.0, 1.0], bottom.shape)):
            raise ValueError(f"{func}: a homogeneous transform has the last row [0, 0, 0, 1]")
        R, p = M[:, :3, :3], M[:, :3, 3]
    else:
        R, p = M, np.zeros((M.shape[0], 3))
    ok = is_rotation(R)
    if not np.all(ok):
        i = int(np.flatnonzero(~ok)[0])
        raise ValueError(f"{func}: frame {i} is not a rotation (see rigidkit.is_rotation and project_to_rotation)")
    return R, p, label, batch


def _draw(ax, R, p, label, length, *, alpha=1.0, linestyle="-", linewidth=2.5, label_at=-0.08, zorder=3,
          letters=True):
    """One triad: frame axes R's columns from origin p (with the letters x,
    y, z at their tips unless ``letters`` is false); the label at
    ``label_at`` times the diagonal x + y + z of the frame."""
    for k in range(3):
        tip = p + length * R[:, k]
        ax.plot(*zip(p, tip), color=AXIS_COLORS[k], alpha=alpha, linestyle=linestyle, linewidth=linewidth,
                zorder=zorder)
        if letters:
            ax.text(*(p + 1.08 * length * R[:, k]), _AXIS_LETTERS[k], color=AXIS_COLORS[k], alpha=alpha,
                    ha="center", va="center")
    if label is not None:
        ax.text(*(p + label_at * length * (R[:, 0] + R[:, 1] + R[:, 2])), str(label), color="black", alpha=alpha,
                ha="center", va="center")


def _fit(ax, points, length):
    """Equal scales on the three axes, holding every point with a margin."""
    points = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    old = getattr(ax, "_rigidkit_points", None)
    if old is not None:
        points = np.concatenate([old, points])
    ax._rigidkit_points = points
    lo, hi = points.min(axis=0) - 1.2 * length, points.max(axis=0) + 1.2 * length
    centre, half = (lo + hi) / 2, (hi - lo).max() / 2
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(centre[2] - half, centre[2] + half)
    ax.set_box_aspect((1, 1, 1))


def plot_frame(ax, frame, *, label=None, length=1.0, origin=None):
    """Draw one frame as a labelled RGB triad (x red, y green, z blue).

    Parameters
    ----------
    ax : Axes3D or None
        3-D axes to draw on, or None for :func:`new_axes`.
    frame : array_like (3, 3) or (4, 4), or an object with ``.as_matrix()``
        A rotation ``R_AB`` (drawn at ``origin``) or a transform ``T_AB``
        (drawn at ``p_AB``), or a ``Rotation``/``Pose``-like object.
    label : str, optional
        Written at the frame's origin; default the object's child frame
        (``frames[1]``), else none.
    length : float, optional
        Length of the drawn axes.
    origin : array_like (3,), optional
        Where to draw a rotation's axes (default the origin); for a
        transform, added to ``p_AB``.

    Returns
    -------
    Axes3D
        ``ax``, or the new axes.

    Raises
    ------
    ValueError
        For a batch (use :func:`plot_frames`), a shape that is not (3, 3) or
        (4, 4), or a matrix that is not a rotation.
    ImportError
        Without matplotlib.

    Examples
    --------
    >>> import rigidkit as rk
    >>> from rigidkit import plot
    >>> ax = plot.plot_frame(None, rk.rotz(30, degrees=True), label="B")
    """
    R, p, obj_label, batch = _as_frames("plot_frame", frame)
    if batch:
        raise ValueError(f"plot_frame draws one frame; got a batch of shape {batch}: use plot_frames")
    if ax is None:
        ax = new_axes()
    if origin is not None:
        p = p + np.asarray(origin, dtype=np.float64)
    _draw(ax, R[0], p[0], label if label is not None else obj_label, length)
    _fit(ax, p, length)
    return ax


def plot_frames(ax, frames, *, labels=None, length=1.0, origins=None):
    """Draw a batch of frames, each a labelled RGB triad.

    Parameters
    ----------
    ax : Axes3D or None
        3-D axes to draw on, or None for :func:`new_axes`.
    frames : array_like (..., 3, 3) or (..., 4, 4), an object with a batched ``.as_matrix()``, or a sequence of frames
        Rotations, transforms or ``Rotation``/``Pose``-like objects.
    labels : sequence of str, optional
        One per frame (in C order of the batch); default the objects' child
        frames, else the index of each frame.
    length : float, optional
    origins : array_like (..., 3), optional
        Added to each frame's origin (broadcast).

    Returns
    -------
    Axes3D

    Examples
    --------
    >>> import numpy as np, rigidkit as rk
    >>> from rigidkit import plot
    >>> ax = plot.plot_frames(None, rk.rotz(np.radians([0.0, 45.0, 90.0])), origins=[[0, 0, 0], [2, 0, 0], [4, 0, 0]])
    """
    if isinstance(frames, (list, tuple)) and frames and (hasattr(frames[0], "as_matrix") or np.ndim(frames[0]) >= 2):
        parts = [_as_frames("plot_frames", f) for f in frames]
        R = np.concatenate([r for r, *_ in parts])
        p = np.concatenate([q for _, q, *_ in parts])
        obj_labels = [lab for _, q, lab, _ in parts for _ in range(len(q))]
    else:
        R, p, lab, _ = _as_frames("plot_frames", frames)
        obj_labels = [lab] * len(R) if lab is not None and len(R) == 1 else [None] * len(R)
    n = len(R)
    if labels is None:
        labels = [lab if lab is not None else str(i) for i, lab in enumerate(obj_labels)]
    elif len(labels) != n:
        raise ValueError(f"plot_frames: {n} frames but {len(labels)} labels")
    if origins is not None:
        p = p + np.asarray(origins, dtype=np.float64).reshape(-1, 3)  # one origin for all, or one each
    if ax is None:
        ax = new_axes()
    for i in range(n):
        _draw(ax, R[i], p[i], labels[i], length)
    _fit(ax, p, length)
    return ax


def _graph_poses(func, graph, root, t):
    """(frame names, {name: ᴿᴼᴼᵀT_name as an ndarray (..., 4, 4)}) of a frame
    graph (root: default the first frame), at time(s) ``t`` when given."""
    names = list(graph.frames())
    if not names:
        raise ValueError(f"{func}: the graph has no frames")
    root = names[0] if root is None else root
    if root not in names:
        known = ", ".join(map(str, names))
        raise ValueError(f"{func}: root {root!r} is not a frame of the graph (frames: {known})")
    poses = {}
    for name in names:
        T = graph.get(root, name) if t is None else graph.get(root, name, t=t)
        M = np.asarray(T.as_matrix() if hasattr(T, "as_matrix") else T, dtype=np.float64)
        if M.ndim < 2 or M.shape[-2:] != (4, 4):
            raise ValueError(f"{func}: the pose of {name!r} is not a (..., 4, 4) transform; got shape {M.shape}")
        poses[name] = M
    return names, poses


def _batch_shape(poses):
    return np.broadcast_shapes(*(M.shape[:-2] for M in poses.values()))


def _pick(func, poses, index, batch):
    """Each pose at batch element ``index`` (static poses broadcast)."""
    if not batch:
        if index is not None:
            raise ValueError(f"{func}: index={index!r} was given but the graph's poses are not a batch")
        return {n: M for n, M in poses.items()}
    if index is None:
        raise ValueError(
            f"{func}: the graph's poses are a batch of shape {batch} (joint configurations or times): "
            "pass index= to choose one (plot_graph_multiples draws several)"
        )
    try:
        return {n: np.broadcast_to(M, batch + (4, 4))[index] for n, M in poses.items()}
    except IndexError as err:
        raise ValueError(f"{func}: index {index!r} is out of range for the batch of shape {batch}") from err


def _draw_graph(func, ax, graph, names, mats, frames, length, labels, axis_letters):
    """The edges of the graph as lines between origins, then a triad for each
    frame of ``frames`` (default all); returns the origins drawn."""
    if frames is None:
        frames = names
    else:
        frames = list(frames)
        missing = [f for f in frames if f not in mats]
        if missing:
            raise ValueError(f"{func}: frames {missing!r} are not frames of the graph")
    origins = {}
    for name in names:
        M = mats[name]
        if M.shape != (4, 4):
            raise ValueError(f"{func}: the pose of {name!r} is a batch of shape {M.shape[:-2]}")
        origins[name] = M[:3, 3]
    for parent, child in graph.edges():
        a, b = origins[parent], origins[child]
        ax.plot(*zip(a, b), color=_EDGE_COLOR, linestyle="--", linewidth=1.0)
    for name in frames:
        R, p, _, _ = _as_frames(func, mats[name])
        _draw(ax, R[0], p[0], name if labels else None, length, letters=axis_letters)
    return origins


def plot_graph(graph, root=None, *, ax=None, length=1.0, index=None, t=None, frames=None, labels=True,
               axis_letters=True):
    """Draw every frame of a frame graph where its pose relative to ``root``
    puts it, with each edge as a line between the two origins.

    For a robot (:meth:`rigidkit.FrameGraph.from_urdf`), the frames are its
    links and the edges its joints: after ``set_joints`` with a batch of
    configurations, ``index`` picks the one drawn; for stamped edges ``t``
    is the time looked up (a batch of times with ``index``).

    Parameters
    ----------
    graph : FrameGraph-like
        Has ``.frames()`` (list of names), ``.edges()`` (list of
        (parent, child) pairs) and ``.get(a, b)`` (the pose ``T_ab`` of b in
        a, an object with ``.as_matrix()`` (..., 4, 4)), and ``.get(a, b, t=t)``
        when ``t`` is given.
    root : str, optional
        The frame everything is expressed in; default the first frame.
    ax : Axes3D, optional
    length : float, optional
        The length of each triad's axes.
    index : int or tuple, optional
        Which element of a batched graph to draw (required when the poses
        are a batch, refused when they are not).
    t : float or array_like, optional
        The time of the lookups (stamped edges).
    frames : sequence of str, optional
        The frames drawn as triads (default all); the edges join every
        frame's origin whichever are drawn.
    labels : bool, optional
        Write each drawn frame's name beside it.
    axis_letters : bool, optional
        Write x, y, z at the tips of each triad's axes.

    Returns
    -------
    Axes3D

    Raises
    ------
    ValueError
        If ``root`` or a name in ``frames`` is not a frame of the graph, the
        graph has no frames, or ``index`` does not fit the batch.
    """
    func = "plot_graph"
    names, poses = _graph_poses(func, graph, root, t)
    mats = _pick(func, poses, index, _batch_shape(poses))
    if ax is None:
        ax = new_axes()
    origins = _draw_graph(func, ax, graph, names, mats, frames, length, labels, axis_letters)
    _fit(ax, np.array(list(origins.values())), length)
    return ax


def plot_graph_multiples(graph, which=None, *, t=None, root=None, ncols=4, length=1.0, frames=None,
                         labels=False, axis_letters=False, panel_size=3.0, dpi=DPI):
    """Small multiples: the frame graph drawn once per element of its batch
    (each joint configuration after ``set_joints``, or each time of ``t``),
    one 3-D panel each, all on the same axis limits so that the panels
    compare.

    Parameters
    ----------
    graph : FrameGraph-like
        As for :func:`plot_graph`.
    which : sequence of int, optional
        The batch elements drawn, in order (default all, at most 64: pass
        ``which`` for a larger batch).  The batch must be one-dimensional.
    t : array_like, optional
        Times of the lookups (stamped edges): the batch is then these times
        (and any batch the edges carry, broadcast).
    root, length, frames, labels, axis_letters
        As for :func:`plot_graph` (no labels or axis letters by default:
        small panels).
    ncols : int, optional
        Panels per row.
    panel_size : float, optional
        Inches per panel (square).
    dpi : float, optional

    Returns
    -------
    matplotlib.figure.Figure
        Not registered with pyplot; :func:`save` writes it.  Each panel's
        title names its element (``configuration k``, or ``t = ...``).

    Raises
    ------
    ValueError
        If the graph's poses are not a one-dimensional batch, ``which``
        names an element outside it, or more than 64 panels would be drawn.
    """
    func = "plot_graph_multiples"
    t = None if t is None else np.asarray(t, dtype=np.float64)
    names, poses = _graph_poses(func, graph, root, t)
    batch = _batch_shape(poses)
    if len(batch) != 1:
        raise ValueError(
            f"{func}: the graph's poses must be a one-dimensional batch (configurations or times); got shape {batch}"
        )
    n = batch[0]
    which = list(range(n)) if which is None else [int(k) for k in which]
    if not which:
        raise ValueError(f"{func}: no panels to draw (which is empty)")
    if len(which) > 64:
        raise ValueError(f"{func}: {len(which)} panels are too many for one figure (at most 64): pass which=")
    bad = [k for k in which if not -n <= k < n]
    if bad:
        raise ValueError(f"{func}: which has {bad!r}, outside the batch of {n}")
    if int(ncols) < 1:
        raise ValueError(f"{func}: ncols must be at least 1; got {ncols!r}")
    ncols = min(int(ncols), len(which))
    nrows = -(-len(which) // ncols)
    _, Figure, FigureCanvasAgg = _mpl()
    fig = Figure(figsize=(panel_size * ncols, panel_size * nrows), dpi=dpi)
    FigureCanvasAgg(fig)
    times = None if t is None else np.broadcast_to(t, batch)
    everything = np.concatenate([np.broadcast_to(M, batch + (4, 4))[which, :3, 3] for M in poses.values()])
    for i, k in enumerate(which):
        ax = fig.add_subplot(nrows, ncols, i + 1, projection="3d")
        ax.computed_zorder = False
        mats = _pick(func, poses, k, batch)
        _draw_graph(func, ax, graph, names, mats, frames, length, labels, axis_letters)
        _fit(ax, everything, length)
        ax.set_title(f"t = {times[k]:g}" if times is not None else f"configuration {k}", fontsize=9)
        ax.set_xticklabels([])
        ax.set_yticklabels([])
        ax.set_zticklabels([])
    return fig


def plot_axis_angle(angle, axis, *, ax=None, degrees=False, length=1.0, labels=("A", "B")):
    """Picture of the rotation by ``angle`` about ``axis``: the reference
    frame (faint, dashed), the rotated frame, the axis as an arrow with the
    angle written at its tip, and the arc that one reference axis sweeps.

    Parameters
    ----------
    angle : float
        θ, counter-clockwise about the axis (right-hand rule).
    axis : array_like (3,)
        Any finite non-zero length; zero only with θ = 0 (then no arrow).
    ax : Axes3D, optional
    degrees : bool, optional
        ``angle`` is in degrees.
    length : float, optional
    labels : (str, str), optional
        Names of the reference and rotated frames (A and B of ``R_AB``).

    Returns
    -------
    Axes3D

    Examples
    --------
    >>> from rigidkit import plot
    >>> ax = plot.plot_axis_angle(90.0, [0.0, 0.0, 1.0], degrees=True)
    """
    axis = np.asarray(axis, dtype=np.float64)
    theta = float(np.radians(angle) if degrees else angle)
    R = matrix_from_axis_angle(theta, axis)
    if ax is None:
        ax = new_axes()
    origin = np.zeros(3)
    if np.any(axis != 0):
        r = quat_normalize(np.concatenate([[0.0], axis]))[1:]  # the unit axis, at any scale of the input
        tip = 1.3 * length * r
        ax.quiver(0, 0, 0, *tip, color=_AXIS_COLOR, arrow_length_ratio=0.12, linewidth=2.0, zorder=1)
        text = f"θ = {angle:.4g}°" if degrees else f"θ = {theta:.4g} rad"
        ax.text(*(1.4 * length * r), text, color=_AXIS_COLOR, ha="center", va="bottom")
        # The tip of the reference axis least aligned with r sweeps a circle about r into the rotated one.
        k = int(np.argmin(np.abs(r)))
        t = np.linspace(0.0, 1.0, 33)
        arc = axis_angle_apply(t * theta, r, 0.6 * length * np.eye(3)[k])
        ax.plot(arc[:, 0], arc[:, 1], arc[:, 2], color=_AXIS_COLOR, linewidth=1.0, zorder=1)
    _draw(ax, np.eye(3), origin, labels[0], length, alpha=0.5, linestyle="--", linewidth=1.5, label_at=0.25, zorder=2)
    _draw(ax, R, origin, labels[1], length)
    _fit(ax, np.zeros((1, 3)), 1.2 * length)
    return ax
