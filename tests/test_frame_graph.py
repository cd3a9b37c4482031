"""FrameGraph: lookups along a random tree equal the direct products, loops
are checked, errors name the frames, and the graph prints as text and dot."""

from __future__ import annotations

import numpy as np
import pytest

import rigidkit as rk
from rigidkit import FrameGraph, FrameGraphError, FrameMismatchError, Pose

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
    T_38 = g.get("f3", "f8")
    off = T_38 @ Pose.exp([0.0, 0.0, 1e-3, 0.0, 0.0, 0.0], frames=("f8", "f8"))
    with pytest.raises(FrameGraphError, match="inconsistent") as err:
        g.add(Pose.from_matrix(off.as_matrix(), frames=("f3", "f8")))
    assert "'f3'" in str(err.value) and "'f8'" in str(err.value)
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


# --------------------------------------------------------------------------
# Issue 10: moving joints (replace and remove an edge) and threads.
# --------------------------------------------------------------------------


def _assert_all_lookups_direct(g, parent, edges):
    """Every lookup equals the direct product along the tree (as in the first test)."""
    for a in g.frames():
        for b in g.frames():
            M, steps = _direct(parent, edges, a, b)
            scale = 1 + np.abs(M[:3, 3]).max()
            assert np.abs(g.get(a, b).as_matrix() - M).max() <= 32 * EPS * max(steps, 1) * scale, (a, b)


def test_an_existing_edge_is_not_added_again_and_the_error_says_what_to_call():
    g = FrameGraph([Pose.identity(frames=("a", "b"))])
    for frames in [("a", "b"), ("b", "a")]:
        with pytest.raises(FrameGraphError, match=r"already has an edge 'a' -> 'b'.*set_transform.*remove\('a', 'b'\)"):
            g.add(Pose(rk.Rotation.identity(), [1.0, 0.0, 0.0], frames=frames))
    assert g.edges() == [("a", "b")]
    np.testing.assert_array_equal(g.get("a", "b").translation, [0.0, 0.0, 0.0])


def test_set_transform_replaces_an_edge_and_only_the_lookups_through_it():
    parent, edges = _random_tree(20, 5)
    g = FrameGraph(edges)
    frames = g.frames()
    cached = {(a, b): g.get(a, b) for a in frames for b in frames}
    k = 7
    child = f"f{k + 1}"
    T_old = edges[k]
    x, y = T_old.frames
    T_new = Pose.random((), 99, frames=(x, y))
    g.set_transform(x, y, T_new)
    edges[k] = T_new
    assert g.edge(x, y) is T_new and g.edges()[k] == (x, y) and len(g.edges()) == 19
    below = {f for f in frames if child in _root_path(parent, f)}  # the subtree under the edge
    for (a, b), T in cached.items():
        through = (a in below) != (b in below)
        assert (g.get(a, b) is T) == (not through), (a, b)  # untouched lookups stay cached
    _assert_all_lookups_direct(g, parent, edges)  # and every lookup through the edge sees the new pose
    # Given the other way round, unlabelled, or as a matrix: the same edge, stored as given.
    g.set_transform(y, x, T_old.inv().as_matrix())
    assert g.edges()[k] == (y, x) and g.edge(y, x).frames == (y, x)
    edges[k] = T_old
    g.set_transform(y, x, Pose.from_matrix(T_old.inv().as_matrix()))
    _assert_all_lookups_direct(g, parent, edges)
    with pytest.raises(FrameMismatchError, match="set_transform"):
        g.set_transform(x, y, Pose.identity(frames=("p", "q")))
    with pytest.raises(TypeError, match="set_transform"):
        g.set_transform(x, y, rk.Rotation.identity())


def test_set_transform_adds_a_new_edge():
    g = FrameGraph()
    g.set_transform("world", "base", Pose(rk.Rotation.identity(), [1.0, 0.0, 0.0]))
    g.set_transform("base", "tool", np.eye(4))
    assert g.edges() == [("world", "base"), ("base", "tool")]
    np.testing.assert_array_equal(g.get("world", "tool").translation, [1.0, 0.0, 0.0])


def test_remove_splits_a_tree_and_keeps_the_other_lookups_cached():
    g = FrameGraph(
        [
            Pose(rk.Rotation.identity(), [1.0, 0.0, 0.0], frames=("w", "a")),
            Pose(rk.Rotation.identity(), [0.0, 1.0, 0.0], frames=("a", "b")),
            Pose(rk.Rotation.identity(), [0.0, 0.0, 1.0], frames=("w", "c")),
        ]
    )
    T_wc, T_ab, T_wb = g.get("w", "c"), g.get("a", "b"), g.get("w", "b")
    g.remove("a", "w")  # either direction names the edge
    assert g.edges() == [("a", "b"), ("w", "c")] and "a" in g
    assert g.get("w", "c") is T_wc and g.get("a", "b") is T_ab
    with pytest.raises(FrameGraphError, match="no path from frame 'w' to frame 'b'"):
        g.get("w", "b")
    with pytest.raises(FrameGraphError, match=r"FrameGraph.remove: no edge joins 'w' and 'a'"):
        g.remove("w", "a")
    # Re-adding joins the trees again, with the new pose.
    g.add(Pose(rk.Rotation.identity(), [2.0, 0.0, 0.0], frames=("w", "a")))
    assert g.get("w", "b") is not T_wb
    np.testing.assert_array_equal(g.get("w", "b").translation, [2.0, 1.0, 0.0])


def test_remove_of_loop_edges_and_of_a_forest_edge_a_loop_replaces():
    T = {
        ("w", "a"): Pose(rk.Rotation.from_rotvec([0.0, 0.0, 0.5]), [1.0, 0.0, 0.0], frames=("w", "a")),
        ("a", "b"): Pose(rk.Rotation.from_rotvec([0.3, 0.0, 0.0]), [0.0, 1.0, 0.0], frames=("a", "b")),
    }
    g = FrameGraph(T.values())
    T_wb = g.get("w", "b")
    g.add(Pose.from_matrix(T_wb.as_matrix(), frames=("w", "b")))  # a consistent loop edge
    T_ab = g.get("a", "b")
    # Removing the loop edge changes no lookup.
    g.remove("w", "b")
    assert g.get("w", "b") is T_wb and g.get("a", "b") is T_ab and "loop edges" not in str(g)
    # Put back, then remove the forest edge a -> b: the loop edge w -> b now joins the trees.
    g.add(Pose.from_matrix(T_wb.as_matrix(), frames=("w", "b")))
    g.remove("a", "b")
    assert g.edges() == [("w", "a"), ("w", "b")] and "loop edges" not in str(g)
    assert g.get("w", "b") is not T_wb  # recomputed along the new path
    assert g.get("w", "b").allclose(T_wb, atol=0) and g.path("a", "b") == ["a", "w", "b"]
    assert g.get("a", "b").allclose(T_ab, atol=64 * EPS)  # the loop was consistent: the same pose


def test_set_transform_refuses_to_make_a_loop_inconsistent():
    g = FrameGraph(
        [
            Pose(rk.Rotation.identity(), [1.0, 0.0, 0.0], frames=("w", "a")),
            Pose(rk.Rotation.identity(), [0.0, 1.0, 0.0], frames=("a", "b")),
        ]
    )
    g.add(Pose(rk.Rotation.identity(), [1.0, 1.0, 0.0], frames=("w", "b")))  # consistent loop edge
    T_wb = g.get("w", "b")
    moved = Pose(rk.Rotation.identity(), [0.0, 2.0, 0.0], frames=("a", "b"))
    with pytest.raises(FrameGraphError, match=r"set_transform: the new pose 'a' -> 'b' makes the loop edge 'w' -> 'b' inconsistent"):
        g.set_transform("a", "b", moved)
    assert g.get("w", "b") is T_wb  # unchanged, cache included
    np.testing.assert_array_equal(g.edge("a", "b").translation, [0.0, 1.0, 0.0])
    with pytest.raises(FrameGraphError, match="closes a loop inconsistently"):
        g.set_transform("w", "b", Pose.identity())  # the loop edge itself is checked too
    # Moving the loop out of the way first makes the change possible.
    g.remove("w", "b")
    g.set_transform("a", "b", moved)
    np.testing.assert_array_equal(g.get("w", "b").translation, [1.0, 2.0, 0.0])


def test_loop_check_with_origins_near_the_largest_float():
    """Finite origins at ±1e308: the check neither overflows nor warns, and
    still tells a consistent loop edge from an inconsistent one."""
    big = [1e308, -1e308, 1e308]
    g = FrameGraph([Pose(rk.Rotation.identity(), big, frames=("w", "a")), Pose.identity(frames=("a", "b"))])
    g.add(Pose(rk.Rotation.identity(), big, frames=("w", "b")))  # consistent
    g2 = FrameGraph([Pose(rk.Rotation.identity(), big, frames=("w", "a")), Pose.identity(frames=("a", "b"))])
    with pytest.raises(FrameGraphError, match="inconsistent"):
        g2.add(Pose(rk.Rotation.identity(), [-1e308, 1e308, -1e308], frames=("w", "b")))


def _hammer(g, frames, seconds, check=None, mover=None):
    """16 threads look up random pairs of ``frames`` in ``g`` for
    ``seconds`` (with ``mover``, if given, changing ``g`` in a 17th), with a
    short switch interval so that threads switch often; returns the
    exceptions raised."""
    import sys
    import threading
    import time

    errors = []
    stop = time.monotonic() + seconds

    def lookups(seed):
        rng = np.random.default_rng(seed)
        try:
            while time.monotonic() < stop:
                a, b = frames[rng.integers(len(frames))], frames[rng.integers(len(frames))]
                T = g.get(a, b)
                if check is not None:
                    check(a, b, T)
        except Exception as err:  # noqa: BLE001 - reported by the caller
            errors.append(err)

    def moving():
        try:
            k = 0
            while time.monotonic() < stop:
                k += 1
                mover(k)
        except Exception as err:  # noqa: BLE001
            errors.append(err)

    old = sys.getswitchinterval()
    sys.setswitchinterval(1e-6)
    try:
        threads = [threading.Thread(target=lookups, args=(s,)) for s in range(16)]
        threads += [threading.Thread(target=moving)] if mover is not None else []
        for t in threads:
            t.start()
        for t in threads:
            t.join()
    finally:
        sys.setswitchinterval(old)
    return errors


def test_lookups_shared_between_threads():
    """16 threads look up random pairs in a graph whose cache holds fewer
    pairs than they ask for, so entries are evicted while others are read.
    Before the lock this raised KeyError from the cache's move_to_end (in
    each of 3 runs on the code of issue 10).  Bounded: 1.5 seconds."""
    _, edges = _random_tree(5, 6)
    g = FrameGraph(edges)
    g._CACHE_SIZE = 12  # of 25 pairs: about half the lookups hit, the rest evict
    errors = _hammer(g, g.frames(), 1.5)
    assert not errors, errors[:3]


def test_a_joint_moved_while_threads_look_up():
    """One thread moves a joint back and forth while 16 look up: every
    lookup is the graph's answer before or after a move, never a mixture
    (exact: the same products in the same order).  Bounded: 1.5 seconds."""
    _, edges = _random_tree(5, 6)
    g = FrameGraph(edges)
    g._CACHE_SIZE = 12
    frames = g.frames()
    x, y = edges[2].frames
    poses = [edges[2], Pose.random((), 7, frames=(x, y))]
    expected = []
    for T in poses:
        g.set_transform(x, y, T)
        expected.append({(a, b): g.get(a, b).as_matrix() for a in frames for b in frames})

    def check(a, b, T):
        M = T.as_matrix()
        assert any(np.array_equal(M, e[(a, b)]) for e in expected), (a, b)

    errors = _hammer(g, frames, 1.5, check, lambda k: g.set_transform(x, y, poses[k % 2]))
    assert not errors, errors[:3]
