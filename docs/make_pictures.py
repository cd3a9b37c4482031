"""Draw the pictures of docs/conventions.md with rigidkit.plot.

    python docs/make_pictures.py            # writes docs/img/*.png

Every picture is made by the library's own plotting code from library calls,
so the pictures show what the code does.  tests/test_docs.py runs this into a
temporary folder (the pictures are deterministic for a given matplotlib).
"""

from __future__ import annotations

import pathlib
import sys

import numpy as np

import rigidkit as rk
from rigidkit import plot

HERE = pathlib.Path(__file__).resolve().parent


def frame_B_in_A(out):
    """ᴬR_B = R_z(30°): B's axes are the columns of ᴬR_B, drawn in A."""
    ax = plot.new_axes()
    plot.plot_frame(ax, rk.Rotation.identity(frames=(None, "A")), length=1.0)
    plot.plot_frame(ax, rk.Rotation.from_matrix(rk.rotz(30, degrees=True), frames=("A", "B")), length=0.7)
    ax.set_title("R_AB = R_z(30°): the columns of R_AB are B's axes in A")
    plot.save(ax, out / "frame-B-in-A.png")


def pose_T_AB(out):
    """ᴬT_B: B's axes at p_AB, the origin of B expressed in A."""
    ax = plot.new_axes()
    plot.plot_frame(ax, rk.Pose.identity(frames=(None, "A")))
    T_AB = rk.Pose(rk.Rotation.from_euler([40.0, 0.0, 20.0], "ZYX", degrees=True), [1.0, 0.5, 0.5], frames=("A", "B"))
    plot.plot_frame(ax, T_AB, length=0.7)
    ax.set_title("T_AB: frame B at p_AB = (1, 0.5, 0.5) in A")
    plot.save(ax, out / "pose-T-AB.png")


def axis_angle(out):
    """R(θ, r): a counter-clockwise turn by θ about r (right-hand rule)."""
    ax = plot.plot_axis_angle(90.0, [1.0, 1.0, 0.0], degrees=True)
    ax.set_title("R(90°, (1, 1, 0)/√2): frame B is A turned about r")
    plot.save(ax, out / "axis-angle.png")


def euler_zyx(out):
    """Intrinsic ZYX (yaw, pitch, roll): each turn about the newest axes."""
    ax = plot.new_axes()
    yaw, pitch, roll = 60.0, -30.0, 20.0
    steps = [
        ("A", [0.0, 0.0, 0.0]),
        ("after yaw", [yaw, 0.0, 0.0]),
        ("after pitch", [yaw, pitch, 0.0]),
        ("B", [yaw, pitch, roll]),
    ]
    for i, (label, angles) in enumerate(steps):
        R = rk.Rotation.from_euler(angles, "ZYX", degrees=True, frames=(None, label))
        plot.plot_frame(ax, R, origin=[1.6 * i, 0.0, 0.0], length=0.6)
    ax.set_title("intrinsic ZYX: yaw about z, pitch about y', roll about x''")
    plot.save(ax, out / "euler-zyx.png")


def frame_graph(out):
    """A FrameGraph drawn with every frame placed by its pose from the root."""
    g = rk.FrameGraph(
        [
            rk.Pose(rk.Rotation.identity(), [2.0, 0.0, 0.0], frames=("world", "base")),
            rk.Pose(rk.Rotation.from_euler([0.0, -90.0, 0.0], "ZYX", degrees=True), [0.0, 0.0, 1.0], frames=("base", "camera")),
            rk.Pose(rk.Rotation.from_euler([90.0, 0.0, 0.0], "ZYX", degrees=True), [0.0, 2.0, 0.0], frames=("world", "table")),
        ]
    )
    ax = plot.plot_graph(g, length=0.5)
    ax.set_title("FrameGraph: world → base → camera, world → table")
    plot.save(ax, out / "frame-graph.png")


PICTURES = [frame_B_in_A, pose_T_AB, axis_angle, euler_zyx, frame_graph]


def main(out=HERE / "img"):
    out = pathlib.Path(out)
    out.mkdir(parents=True, exist_ok=True)
    for draw in PICTURES:
        draw(out)
    return sorted(p.name for p in out.glob("*.png"))


if __name__ == "__main__":
    print("\n".join(main(*sys.argv[1:])))
