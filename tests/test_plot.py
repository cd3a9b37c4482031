"""rigidkit.plot: render to PNG and check what is in the picture."""

from __future__ import annotations

import doctest
import io
import subprocess
import sys

import numpy as np
import pytest

pytest.importorskip("matplotlib")

import matplotlib.image  # noqa: E402
from mpl_toolkits.mplot3d import proj3d  # noqa: E402

import rigidkit as rk  # noqa: E402
from rigidkit import plot  # noqa: E402

PURE = {"red": (1.0, 0.0, 0.0), "green": (0.0, 1.0, 0.0), "blue": (0.0, 0.0, 1.0)}
SIZE = (int(plot.FIGSIZE[1] * plot.DPI), int(plot.FIGSIZE[0] * plot.DPI))  # (rows, columns)


def png(ax):
    buf = io.BytesIO()
    plot.save(ax, buf, format="png")
    return buf.getvalue()


def pixels(data):
    return matplotlib.image.imread(io.BytesIO(data), format="png")[..., :3]


def count(img, colour, box=None):
    """Pixels within 0.1 of a pure colour in each channel, in box = (row0, row1, col0, col1)."""
    if box is not None:
        r0, r1, c0, c1 = (max(int(v), 0) for v in box)
        img = img[r0:r1, c0:c1]
    return int((np.abs(img - np.array(PURE[colour])) < 0.1).all(axis=-1).sum())


def pixel_of(ax, point):
    """(row, column) in the saved image of a 3-D point of the axes."""
    ax.figure.canvas.draw()
    x, y, _ = proj3d.proj_transform(*point, ax.get_proj())
    col, row_up = ax.transData.transform((x, y))
    return SIZE[0] - row_up, col


def box_around(ax, point, half):
    row, col = pixel_of(ax, point)
    return row - half, row + half, col - half, col + half


def test_one_frame_has_its_three_colours_where_it_is_drawn():
    empty = pixels(png(plot.new_axes()))
    assert empty.shape[:2] == SIZE
    assert all(count(empty, c) == 0 for c in PURE)  # nothing pure red, green or blue but the axes

    ax = plot.plot_frame(None, rk.matrix_from_euler([30, 20, 10], "ZYX", degrees=True), label="B")
    img = pixels(png(ax))
    assert img.shape[:2] == SIZE
    near = box_around(ax, (0.0, 0.0, 0.0), 120)
    for c in PURE:
        assert count(img, c, near) > 100, c
        assert count(img, c, near) > 0.9 * count(img, c)  # and only there


def test_transform_is_drawn_at_its_origin_and_batches_at_theirs():
    T = np.eye(4)
    T[:3, :3] = rk.rotx(0.5)
    T[:3, 3] = [3.0, 0.0, 0.0]
    ax = plot.plot_frame(None, T, label="B", length=0.8)
    ax = plot.plot_frame(ax, np.eye(3), label="A", length=0.8)
    img = pixels(png(ax))
    for origin in ((0.0, 0.0, 0.0), (3.0, 0.0, 0.0)):
        near = box_around(ax, origin, 60)
        assert all(count(img, c, near) > 30 for c in PURE), origin

    Rs = rk.rotz(np.radians([0.0, 45.0, 90.0]))
    ax = plot.plot_frames(None, Rs, origins=[[0, 0, 0], [3, 0, 0], [0, 3, 0]], length=0.8)
    img = pixels(png(ax))
    for origin in ((0, 0, 0), (3, 0, 0), (0, 3, 0)):
        near = box_around(ax, origin, 50)
        assert all(count(img, c, near) > 20 for c in PURE), origin


def test_rendering_is_deterministic():
    def render():
        ax = plot.plot_axis_angle(120.0, [1.0, 1.0, 1.0], degrees=True)
        return png(ax)

    a, b = render(), render()
    assert a == b
    assert b"matplotlib" not in a.lower()  # no software name (nor a version) in the metadata


def test_axis_angle_picture():
    ax = plot.plot_axis_angle(60.0, [1.0, 2.0, 3.0], degrees=True)
    img = pixels(png(ax))
    near = box_around(ax, (0.0, 0.0, 0.0), 150)
    assert all(count(img, c, near) > 100 for c in PURE)
    texts = [t.get_text() for t in ax.texts]
    assert "θ = 60°" in texts and "A" in texts and "B" in texts
    purple = (np.abs(img - np.array([0x7F, 0x3F, 0xBF]) / 255) < 0.1).all(axis=-1).sum()
    assert purple > 50  # the axis arrow


# The library's own objects, built the way the tests below use them.


def Rotation(R, frames=(None, None)):
    return rk.Rotation.from_matrix(R, frames=frames)


def Pose(R, p, frames=(None, None)):
    return rk.Pose(R, p, frames=frames)


def FrameGraph():
    """world -> base (at x = 3, turned 90° about z) -> tool (at (0, -2, 1) in base)."""
    return rk.FrameGraph([Pose(rk.rotz(90, degrees=True), [3.0, 0.0, 0.0], ("world", "base")),
                          Pose(np.eye(3), [0.0, -2.0, 1.0], ("base", "tool"))])


def test_objects_are_drawn_with_their_frame_names():
    ax = plot.plot_frame(None, Rotation(rk.rotx(0.3), ("A", "B")))
    assert "B" in [t.get_text() for t in ax.texts]
    ax = plot.plot_frame(None, Pose(np.eye(3), [1.0, 2.0, 3.0], ("A", "C")))
    assert "C" in [t.get_text() for t in ax.texts]
    img = pixels(png(ax))
    assert all(count(img, c, box_around(ax, (1.0, 2.0, 3.0), 120)) > 50 for c in PURE)
    ax = plot.plot_frames(None, [Rotation(np.eye(3), ("A", "B")), Pose(np.eye(3), [2.0, 0, 0], ("A", "C"))])
    assert {"B", "C"} <= {t.get_text() for t in ax.texts}


def test_frame_graph_frames_at_their_poses_and_edges():
    ax = plot.plot_graph(FrameGraph())
    img = pixels(png(ax))
    names = {t.get_text() for t in ax.texts}
    assert {"world", "base", "tool"} <= names
    # base is turned 90° about z, so its −y axis is world's +x: tool is at (3, 0, 0) + (2, 0, 1)
    for origin in ((0.0, 0.0, 0.0), (3.0, 0.0, 0.0), (5.0, 0.0, 1.0)):
        near = box_around(ax, origin, 40)
        assert all(count(img, c, near) > 10 for c in PURE), origin
    grey = (np.abs(img - 0x80 / 255) < 0.05).all(axis=-1).sum()
    assert grey > 20  # the edges
    assert len(ax.lines) == 3 * 3 + 2  # three triads and two edges
    ax = plot.plot_graph(FrameGraph(), root="world")
    with pytest.raises(ValueError, match="root 'nowhere' is not a frame"):
        plot.plot_graph(FrameGraph(), root="nowhere")


def _arm(n):
    """A two-link arm in the plane z = 0 with a batch of n configurations:
    base -> l1 turns by q_k about z, l1 -> tip is 2 along l1's x (static)."""
    q = np.linspace(0.0, np.pi / 2, n)
    g = rk.FrameGraph()
    g.set_transform("base", "l1", Pose(rk.rotz(q), np.zeros((n, 3))))
    g.set_transform("l1", "tip", Pose(np.eye(3), [2.0, 0.0, 0.0]))
    return g, q


def _line_ends(ax):
    """The end points of the dashed edge lines drawn on a 3-D axes."""
    return [np.array(ln.get_data_3d()).T for ln in ax.lines if ln.get_linestyle() == "--"]


def test_a_batched_graph_is_drawn_at_the_chosen_element():
    g, q = _arm(5)
    with pytest.raises(ValueError, match=r"a batch of shape \(5,\).*pass index="):
        plot.plot_graph(g)
    with pytest.raises(ValueError, match="index 7 is out of range"):
        plot.plot_graph(g, index=7)
    ax = plot.plot_graph(g, index=4, frames=["tip"], labels=False, axis_letters=False)
    tip = 2.0 * np.array([np.cos(q[4]), np.sin(q[4]), 0.0])  # (0, 2, 0)
    ends = _line_ends(ax)
    assert len(ends) == 2 and any(np.allclose(e[1], tip, atol=1e-15) for e in ends)
    assert len(ax.lines) == 2 + 3 and not ax.texts  # two edges, one triad, no text
    img = pixels(png(ax))
    assert all(count(img, c, box_around(ax, tip, 40)) > 10 for c in PURE)
    assert all(count(img, c, box_around(ax, (2.0, 0.0, 0.0), 20)) == 0 for c in PURE)  # not element 0's tip
    with pytest.raises(ValueError, match=r"frames \['moon'\] are not frames"):
        plot.plot_graph(g, index=0, frames=["moon"])
    with pytest.raises(ValueError, match="not a batch"):
        plot.plot_graph(FrameGraph(), index=0)


def test_small_multiples_one_panel_per_configuration_on_shared_limits():
    g, q = _arm(6)
    fig = plot.plot_graph_multiples(g, which=[0, 2, 5], ncols=2)
    axes = fig.axes
    assert len(axes) == 3 and [a.get_title() for a in axes] == ["configuration 0", "configuration 2", "configuration 5"]
    assert all(a.get_xlim() == axes[0].get_xlim() and a.get_zlim() == axes[0].get_zlim() for a in axes)
    for a, k in zip(axes, (0, 2, 5)):
        tip = 2.0 * np.array([np.cos(q[k]), np.sin(q[k]), 0.0])
        assert any(np.allclose(e[1], tip, atol=1e-15) for e in _line_ends(a)), k
    assert len(plot.plot_graph_multiples(g).axes) == 6
    with pytest.raises(ValueError, match=r"which has \[6\], outside the batch of 6"):
        plot.plot_graph_multiples(g, which=[6])
    with pytest.raises(ValueError, match="one-dimensional batch"):
        plot.plot_graph_multiples(FrameGraph())
    buf = io.BytesIO()
    plot.save(fig, buf, format="png")
    assert buf.getvalue()[:8] == b"\x89PNG\r\n\x1a\n"


def test_bad_frames_are_errors():
    with pytest.raises(ValueError, match="use plot_frames"):
        plot.plot_frame(None, np.stack([np.eye(3)] * 2))
    with pytest.raises(ValueError, match="is not a rotation"):
        plot.plot_frame(None, 2 * np.eye(3))
    with pytest.raises(ValueError, match=r"\(\.\.\., 3, 3\)"):
        plot.plot_frame(None, np.eye(2))
    with pytest.raises(ValueError, match=r"last row \[0, 0, 0, 1\]"):
        plot.plot_frame(None, 2 * np.eye(4))


def test_without_matplotlib_the_error_says_how_to_install_it(monkeypatch):
    # rigidkit is installed from a clone (README), so "rigidkit[plot]" from an
    # index is not a command that works: name matplotlib and the clone's extra.
    monkeypatch.setitem(sys.modules, "matplotlib", None)
    with pytest.raises(ImportError, match=r'pip install "matplotlib>=3\.7".*pip install "\.\[plot\]"') as err:
        plot.new_axes()
    assert "rigidkit[plot]" not in str(err.value)


def test_docstring_examples():
    assert doctest.testmod(plot, optionflags=doctest.NORMALIZE_WHITESPACE).failed == 0


def test_cli_plot(tmp_path):
    out = tmp_path / "frame.png"
    args = ["convert", "--euler", "ZYX", "30", "20", "10", "--degrees", "--plot", str(out)]
    proc = subprocess.run([sys.executable, "-m", "rigidkit", *args], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert f"plot: {out}" in proc.stdout
    img = pixels(out.read_bytes())
    assert img.shape[:2] == SIZE and all(count(img, c) > 100 for c in PURE)


def test_a_batch_object_draws_every_element():
    batch = rk.Pose(rk.Rotation.random((3,), 1), [[0.0, 0, 0], [2.0, 0, 0], [0.0, 2.0, 0]], frames=("A", "B"))
    ax = plot.plot_frames(None, batch)
    assert len(ax.lines) == 3 * 3
    img = pixels(png(ax))
    for origin in ((0.0, 0.0, 0.0), (2.0, 0.0, 0.0), (0.0, 2.0, 0.0)):
        assert all(count(img, c, box_around(ax, origin, 60)) > 10 for c in PURE), origin
