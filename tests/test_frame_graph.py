"""FrameGraph: lookups along a random tree equal the direct products, loops
are checked, errors name the frames, and the graph prints as text and dot."""

from __future__ import annotations

import numpy as np
import pytest

import rigidkit as rk
from rigidkit import FrameGraph, FrameGraphError, Pose

EPS = float(np.finfo(np.float64).eps)


def _random_tree(n, seed):
    """Frame i's parent is uniform among the frames before it; each edge is
    stored either as parent -> child or as child -> parent (so lookups must
    invert some edges)."""
    rng = np.random.default_rng(seed)
    poses = Pose.random((n - 1,), rng)
    parent = {f"f{i}": f"f{int(rng.integers(0, i))}" for i in range(1, n)}
    flip = rng.random(n - 1) < 0.5
    edges = []
    for k, (child, par) in enumerate(parent.items()):
        T = Pose.from_matrix(poses[k].as_matrix(), frames=(par, child))
        edges.append(T.inv() if flip[k] else T)
    return parent, edges


def _root_path(parent, f):
    out = [f]
    while out[-1] in parent:
        out.append(parent[out[-1]])
    return out


def _direct(parent, edges, a, b):
    """ᵃT_b as the product of the edge matrices along the tree path, written
    independently of FrameGraph: up from a to the common ancestor, then down
    to b, each step T_parent_child or its inverse, in NumPy."""
    by_pair = {}
    for T in edges:
        x, y = T.frames
        by_pair[(x, y)] = T.as_matrix()
        by_pair[(y, x)] = np.linalg.inv(T.as_matrix())
    pa, pb = _root_path(parent, a), _root_path(parent, b)
    common = next(f for f in pa if f in set(pb))
    path = pa[: pa.index(common) + 1] + pb[: pb.index(common)][::-1]
    M = np.eye(4)
    for x, y in zip(path, path[1:]):
        M = M @ by_pair[(x, y)]
    return M, len(path) - 1


def test_every_lookup_in_a_random_tree_of_50_frames_is_the_direct_product():
    parent, edges = _random_tree(50, 1)
    g = FrameGraph(edges)
    assert sorted(g.frames()) == sorted({f for T in edges for f in T.frames})
    assert len(g) == 50 and len(g.edges()) == 49
    frames = g.frames()
    for a in frames:
        for b in frames:
            T = g.get(a, b)
            assert T.frames == (a, b)
            M, steps = _direct(parent, edges, a, b)
            # Each step adds a few eps relative to the translations' scale
            # (the random poses have |p| ~ 1.7, composed |p| ≲ steps·2); the
            # NumPy reference itself inverts with LU.  32 eps per step.
            scale = 1 + np.abs(M[:3, 3]).max()
            assert np.abs(T.as_matrix() - M).max() <= 32 * EPS * max(steps, 1) * scale, (a, b)
    # the cache returns the same answer
    assert g.get(frames[3], frames[40]) is g.get(frames[3], frames[40])


def test_paths_and_inverse_lookups():
    parent, edges = _random_tree(20, 2)
    g = FrameGraph(edges)
    a, b = "f7", "f13"
    path = g.path(a, b)
    assert path[0] == a and path[-1] == b and len(set(path)) == len(path)
    for x, y in zip(path, path[1:]):
        assert parent.get(x) == y or parent.get(y) == x
    assert (g.get(a, b) @ g.get(b, a)).allclose(Pose.identity(frames=(a, a)), atol=64 * EPS)
    assert g.get(a, a).frames == (a, a)


def test_consistent_loop_is_accepted_and_inconsistent_loop_is_reported():
    parent, edges = _random_tree(10, 3)
    g = FrameGraph(edges)
    T_26 = g.get("f2", "f6")
    g.add(Pose.from_matrix(T_26.as_matrix(), frames=("f2", "f6")))  # closes a loop, consistent
    assert ("f2", "f6") in g.edges() and len(g.edges()) == 10
    off = T_26 @ Pose.exp([0.0, 0.0, 1e-3, 0.0, 0.0, 0.0], frames=("f6", "f6"))
    with pytest.raises(FrameGraphError, match="inconsistent") as err:
        g.add(Pose.from_matrix(off.as_matrix(), frames=("f2", "f6")))
    assert "'f2'" in str(err.value) and "'f6'" in str(err.value)
    assert len(g.edges()) == 10  # the refused edge was not added
    assert "loop edges" in str(g) and "style=dashed" in g.to_dot()


def test_errors_name_the_problem():
    g = FrameGraph([Pose.identity(frames=("a", "b")), Pose.identity(frames=("c", "d"))])
    with pytest.raises(FrameGraphError, match="unknown frame 'z'"):
        g.get("a", "z")
    with pytest.raises(FrameGraphError, match="no path from frame 'a' to frame 'c'"):
        g.get("a", "c")
    with pytest.raises(ValueError, match="both frames"):
        g.add(Pose.identity(frames=("a", None)))
    with pytest.raises(TypeError, match="Pose"):
        g.add(rk.Rotation.identity(frames=("a", "e")))
    # joining the two trees makes the lookup possible
    g.add(Pose(rk.Rotation.identity(), [1.0, 2.0, 3.0], frames=("d", "a")))
    np.testing.assert_array_equal(g.get("c", "b").translation, [1.0, 2.0, 3.0])


def test_text_and_dot():
    g = FrameGraph(
        [
            Pose.identity(frames=("world", "base")),
            Pose.identity(frames=("arm", "base")),  # stored against the tree's direction
            Pose.identity(frames=("world", "table")),
        ]
    )
    text = str(g)
    assert text.splitlines() == [
        "FrameGraph: 4 frames, 3 edges",
        "world",
        "├── base",
        "│   └── arm  (pose given as arm -> base)",
        "└── table",
    ]
    dot = g.to_dot()
    assert dot.startswith("digraph frames {") and '"arm" -> "base";' in dot and dot.endswith("}")
