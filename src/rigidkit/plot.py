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

__all__ = ["AXIS_COLORS", "plot_frame", "plot_frames", "plot_graph", "plot_axis_angle", "new_axes", "save"]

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


def _draw(ax, R, p, label, length, *, alpha=1.0, linestyle="-", linewidth=2.5, label_at=-0.08, zorder=3):
    """One triad: frame axes R's columns from origin p; the label at
    ``label_at`` times the diagonal x + y + z of the frame."""
    for k in range(3):
        tip = p + length * R[:, k]
        ax.plot(*zip(p, tip), color=AXIS_COLORS[k], alpha=alpha, linestyle=linestyle, linewidth=linewidth,
                zorder=zorder)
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


def plot_graph(graph, root=None, *, ax=None, length=1.0):
    """Draw every frame of a frame graph where its pose relative to ``root``
    puts it, with each edge as a line between the two origins.

    Parameters
    ----------
    graph : FrameGraph-like
        Has ``.frames()`` (list of names), ``.edges()`` (list of
        (parent, child) pairs) and ``.get(a, b)`` (the pose ``T_ab`` of b in
        a, an object with ``.as_matrix()`` (4, 4)).
    root : str, optional
        The frame everything is expressed in; default the first frame.
    ax : Axes3D, optional
    length : float, optional

    Returns
    -------
    Axes3D

    Raises
    ------
    ValueError
        If ``root`` is not a frame of the graph, or the graph has no frames.
    """
    names = list(graph.frames())
    if not names:
        raise ValueError("plot_graph: the graph has no frames")
    root = names[0] if root is None else root
    if root not in names:
        known = ", ".join(map(str, names))
        raise ValueError(f"plot_graph: root {root!r} is not a frame of the graph (frames: {known})")
    if ax is None:
        ax = new_axes()
    origins = {}
    for name in names:
        T = np.eye(4) if name == root else graph.get(root, name)
        R, p, _, batch = _as_frames("plot_graph", T)
        if batch:
            raise ValueError(f"plot_graph: the pose of {name!r} is a batch of shape {batch}")
        origins[name] = p[0]
        _draw(ax, R[0], p[0], name, length)
    for parent, child in graph.edges():
        a, b = origins[parent], origins[child]
        ax.plot(*zip(a, b), color=_EDGE_COLOR, linestyle="--", linewidth=1.0)
    _fit(ax, np.array(list(origins.values())), length)
    return ax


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
