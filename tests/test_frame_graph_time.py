"""FrameGraph with stamped edges (issue 15): lookups at stamps are the
stamped poses bit for bit, between stamps they are an independent slerp of
the rotation and lerp of the translation, outside the data they raise (or
extrapolate within the bound asked for), time travel composes the two
direct lookups, and the buffer, appends, merges, loops and errors behave as
documented."""

from __future__ import annotations

import bisect
import sys
import threading
import time

import numpy as np
import pytest

import rigidkit as rk
from rigidkit import (
    ExtrapolationError,
    FrameGraph,
    FrameGraphError,
    LoopError,
    NoPathError,
    NotRigidError,
    Pose,
    UnknownFrameError,
)

EPS = float(np.finfo(np.float64).eps)

# Between stamps the library converts each stamped matrix to a quaternion
# (≤ 4 eps), slerps (≤ 4 eps), converts back (≤ 4 eps per entry) and the
# reference below slerps the exact quaternions with its own rounding (a few
# eps): 16 eps per rotation entry bounds the sum.  The translation is
# (1 − s) p0 + s p1 in both, up to the order of two roundings: 4 eps of
# (1 + |p|).  A path of k edges adds these per edge plus the products'
# rounding (a few eps of the translations' scale per product).
ROT_TOL = 16 * EPS
POS_TOL = 4 * EPS


# -- an independent reference, in plain NumPy ------------------------------------


def _unit_quats(n, rng):
    q = rng.standard_normal((n, 4))
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def _matrix_of_quat(q):
    """R of unit quaternions (w, x, y, z), the textbook formula."""
    w, x, y, z = np.moveaxis(q, -1, 0)
    return np.stack(
        [
            np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
            np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
            np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1),
        ],
        -2,
    )


def _ref_slerp(q0, q1, s):
    """Shoemake's slerp on the shorter arc, the angle from atan2 (well
    conditioned at every angle, unlike arccos of the dot product)."""
    sign = np.where(np.sum(q0 * q1, -1) < 0, -1.0, 1.0)[..., None]
    q1 = sign * q1
    omega = 2 * np.arctan2(np.linalg.norm(q1 - q0, axis=-1), np.linalg.norm(q1 + q0, axis=-1))  # the angle on S³
    so = np.sin(omega)
    s = np.asarray(s, float)
    small = so < 1e-12  # the same rotation (to rounding): either end
    a = np.where(small, 1 - s, np.sin((1 - s) * omega) / np.where(small, 1, so))
    b = np.where(small, s, np.sin(s * omega) / np.where(small, 1, so))
    return a[..., None] * q0 + b[..., None] * q1


def _ref_at(times, q, p, u):
    """ᵃT_b at the times ``u`` from the exact quaternions and translations,
    the interval found by bisect one time at a time (extrapolating from the
    end intervals); (n, 4, 4)."""
    out = np.zeros((len(u), 4, 4))
    out[:, 3, 3] = 1
    for k, x in enumerate(u):
        i = min(max(bisect.bisect_right(list(times), x) - 1, 0), len(times) - 2)
        s = (x - times[i]) / (times[i + 1] - times[i])
        out[k, :3, :3] = _matrix_of_quat(_ref_slerp(q[i], q[i + 1], s))
        out[k, :3, 3] = (1 - s) * p[i] + s * p[i + 1]
    return out


def _assert_pose_close(M, ref, rot_tol=ROT_TOL, pos_tol=POS_TOL, what=""):
    rot = np.abs(M[..., :3, :3] - ref[..., :3, :3]).max()
    scale = 1 + np.abs(ref[..., :3, 3]).max()
    pos = np.abs(M[..., :3, 3] - ref[..., :3, 3]).max()
    assert rot <= rot_tol, (what, rot / EPS)
    assert pos <= pos_tol * scale, (what, pos / EPS / scale)
    np.testing.assert_array_equal(M[..., 3, :], np.broadcast_to([0.0, 0.0, 0.0, 1.0], M[..., 3, :].shape))


def _edge(k, seed, t0=0.0, dt=0.1):
    """K stamped poses: random stamps with gaps of about dt, exact
    quaternions, translations ~ 1; as (times, q, p, Pose batch)."""
    rng = np.random.default_rng(seed)
    times = t0 + np.cumsum(rng.uniform(0.5 * dt, 1.5 * dt, k))
    q = _unit_quats(k, rng)
    p = rng.standard_normal((k, 3))
    return times, q, p, Pose(rk.Rotation.from_quat_wxyz(q), p)


# -- at the stamps and between them -----------------------------------------------


def test_lookups_at_stamps_are_the_stamped_poses_bit_for_bit():
    times, q, p, T = _edge(50, 1)
    g = FrameGraph(buffer=None)
    g.set_transform("world", "base", T, times=times)
    M = T.as_matrix()
    np.testing.assert_array_equal(g.get("world", "base", times).as_matrix(), M)
    np.testing.assert_array_equal(g.get("world", "base", times[::-1]).as_matrix(), M[::-1])
    for k in [0, 17, 49]:  # one at a time, the first and the last included
        np.testing.assert_array_equal(g.get("world", "base", times[k]).as_matrix(), M[k])
    # Walked backwards: the inverse of the stamped pose, as Pose.inv gives it.
    np.testing.assert_array_equal(g.get("base", "world", times).as_matrix(), T.inv().as_matrix())
    # Given as matrices: the stored poses are Pose.from_matrix's, also returned as they are.
    g.set_transform("world", "cam", M, times=times)
    np.testing.assert_array_equal(g.get("world", "cam", times).as_matrix(), Pose.from_matrix(M).as_matrix())
    np.testing.assert_array_equal(g.edge("world", "base").as_matrix(), M)
    np.testing.assert_array_equal(g.stamps("base", "world"), times)


def test_between_stamps_is_slerp_of_the_rotation_and_lerp_of_the_translation():
    times, q, p, T = _edge(40, 2)
    g = FrameGraph(buffer=None)
    g.set_transform("world", "base", T, times=times)
    rng = np.random.default_rng(3)
    u = np.sort(rng.uniform(times[0], times[-1], 500))
    # and times a hair from a stamp, either side (s → 0 and s → 1)
    u = np.concatenate([u, np.nextafter(times[1:-1], -np.inf), np.nextafter(times[1:-1], np.inf)])
    got = g.get("world", "base", u)
    assert got.shape == u.shape and got.frames == ("world", "base")
    _assert_pose_close(got.as_matrix(), _ref_at(times, q, p, u))
    # Half way between two stamps the rotation is the half-angle one: the
    # relative rotation R0ᵀ R(t) is half of R0ᵀ R1 (an identity of slerp,
    # not a second formula).
    mid = (times[5] + times[6]) / 2
    R0, R1, Rm = T[5].rotation, T[6].rotation, g.get("world", "base", mid).rotation
    half = (R0.inv() @ Rm).magnitude()
    assert abs(2 * half - (R0.inv() @ R1).magnitude()) <= 16 * EPS


def test_shortest_arc_whatever_the_stored_quaternion_signs():
    """Two stamps whose quaternions (as given) are on opposite hemispheres:
    the interpolation takes the shorter arc (a small turn, not a turn the
    long way round)."""
    q0 = rk.quat_from_axis_angle(0.1, [0.0, 0.0, 1.0])
    q1 = -rk.quat_from_axis_angle(0.3, [0.0, 0.0, 1.0])
    T = Pose(rk.Rotation.from_quat_wxyz(np.stack([q0, q1])), np.zeros((2, 3)))
    g = FrameGraph()
    g.set_transform("a", "b", T, times=[0.0, 1.0])
    angle = g.get("a", "b", 0.5).rotation.as_axis_angle()[0]
    assert abs(angle - 0.2) <= 16 * EPS


def test_times_of_any_shape():
    times, q, p, T = _edge(20, 4)
    g = FrameGraph(buffer=None)
    g.set_transform("world", "base", T, times=times)
    rng = np.random.default_rng(5)
    u = rng.uniform(times[0], times[-1], (6, 7))
    flat = g.get("world", "base", u.reshape(-1)).as_matrix()
    got = g.get("world", "base", u)
    assert got.shape == (6, 7)
    np.testing.assert_array_equal(got.as_matrix(), flat.reshape(6, 7, 4, 4))
    one = g.get("world", "base", u[2, 3])
    assert one.shape == () and np.array_equal(one.as_matrix(), flat[2 * 7 + 3])
    assert g.get("world", "base", np.float32(times[3])).shape == ()  # float32 and int times are seconds too
    assert g.get("world", "base", np.empty((0, 3))).shape == (0, 3)


# -- outside the data ---------------------------------------------------------------


def test_a_time_outside_the_data_raises_naming_the_edge_its_range_and_the_times():
    g = FrameGraph()
    T = Pose(rk.Rotation.identity(), [[0.0, 0, 0], [1.0, 0, 0], [2.0, 0, 0]])
    g.set_transform("world", "base", T, times=[1.0, 2.0, 3.0])
    g.add(Pose.identity(frames=("base", "camera")))
    msg = (
        r"FrameGraph.get: the time 3.5 is outside the data of the stamped edge 'world' -> 'base' "
        r"\(3 stamps, from 1.0 to 3.0 s\): look up times in that range .*extrapolation=seconds"
    )
    with pytest.raises(ExtrapolationError, match=msg):
        g.get("camera", "world", 3.5)
    with pytest.raises(FrameGraphError, match=r"the times 0.5, 3.25 are outside"):
        g.get("world", "camera", [0.5, 1.0, 3.25])
    with pytest.raises(ExtrapolationError, match=r"4 of the 6 times \(from 0.0 to 3.75\) are outside"):
        g.get("world", "camera", [0.0, 0.25, 2.0, 3.5, 3.75, 1.0])
    # The ends themselves are data.
    np.testing.assert_array_equal(g.get("world", "base", [1.0, 3.0]).translation, [[0.0, 0, 0], [2.0, 0, 0]])


def test_bounded_extrapolation_when_asked_for():
    times, q, p, T = _edge(10, 6, t0=0.0, dt=1.0)
    lo, hi = times[0], times[-1]
    u = np.array([lo - 0.3, hi + 0.2, hi + 0.5])
    ref = _ref_at(times, q, p, u)  # the end intervals' formulas, s < 0 and s > 1
    g = FrameGraph(extrapolation=0.5, buffer=None)
    g.set_transform("w", "b", T, times=times)
    _assert_pose_close(g.get("w", "b", u).as_matrix(), ref, what="graph's extrapolation")
    with pytest.raises(ExtrapolationError, match=r"more than extrapolation=0.5 s outside"):
        g.get("w", "b", hi + 0.51)
    with pytest.raises(ExtrapolationError, match="is outside"):
        g.get("w", "b", hi + 0.2, extrapolation=0.0)  # per call, tighter
    g0 = FrameGraph(buffer=None)  # off by default
    g0.set_transform("w", "b", T, times=times)
    with pytest.raises(ExtrapolationError):
        g0.get("w", "b", hi + 1e-9)
    _assert_pose_close(g0.get("w", "b", u, extrapolation=0.5).as_matrix(), ref, what="per call")
    # A single stamp is held within the bound, and is the only time without it.
    g1 = FrameGraph(extrapolation=1.0)
    g1.set_transform("w", "b", T[3], times=5.0)
    np.testing.assert_array_equal(g1.get("w", "b", [4.5, 5.0, 6.0]).as_matrix(), np.stack([T[3].as_matrix()] * 3))
    with pytest.raises(ValueError, match="extrapolation must be ≥ 0"):
        FrameGraph(extrapolation=-1.0)


# -- paths: static and stamped, time travel ---------------------------------------


def _chain():
    """world -(static)-> a -(stamped)-> b <-(static, stored b <- c)- c
    <-(stamped, stored d -> c)- d, with the references of each edge."""
    rng = np.random.default_rng(7)
    S_wa = Pose.random((), rng, frames=("world", "a"))
    S_cb = Pose.random((), rng, frames=("c", "b"))
    t1, q1, p1, T1 = _edge(30, 8, t0=0.0)
    t2, q2, p2, T2 = _edge(25, 9, t0=0.2, dt=0.12)
    g = FrameGraph(buffer=None)
    g.add(S_wa)
    g.set_transform("a", "b", T1, times=t1)
    g.add(S_cb)
    g.set_transform("d", "c", T2, times=t2)
    return g, S_wa, S_cb, (t1, q1, p1), (t2, q2, p2)


def test_a_path_of_static_and_stamped_edges_is_the_product_at_each_time():
    g, S_wa, S_cb, e1, e2 = _chain()
    assert g.path("world", "d") == ["world", "a", "b", "c", "d"]
    start, end = g.time_range("world", "d")
    assert start == max(e1[0][0], e2[0][0]) and end == min(e1[0][-1], e2[0][-1])
    u = np.linspace(start, end, 200)
    ref = (
        S_wa.as_matrix()
        @ _ref_at(*e1, u)
        @ np.linalg.inv(S_cb.as_matrix())
        @ np.linalg.inv(_ref_at(*e2, u))
    )
    got = g.get("world", "d", u)
    assert got.frames == ("world", "d") and got.shape == (200,)
    # Four edges, two interpolated and two inverted (LU in the reference):
    # twice the one-edge budget for the rotation (the products of unit-scale
    # rotations add about an eps each), four times for the translation
    # (each product adds a few eps of the translations' scale).
    _assert_pose_close(got.as_matrix(), ref, 2 * ROT_TOL, 4 * POS_TOL)
    # The other way round: the inverse.
    _assert_pose_close(g.get("d", "world", u).as_matrix(), np.linalg.inv(ref), 2 * ROT_TOL, 4 * POS_TOL)
    # Inside a static part of the path t only gives the shape; a stamped part needs t.
    np.testing.assert_array_equal(g.get("b", "c", u[:3]).as_matrix(), np.stack([S_cb.inv().as_matrix()] * 3))
    assert g.get("b", "c") is g.get("b", "c")  # static lookups stay cached
    assert g.get("b", "b", u[:3]).shape == (3,)


def test_t_none_on_a_path_through_a_stamped_edge_names_the_edge():
    g, *_ = _chain()
    with pytest.raises(
        FrameGraphError,
        match=r"the path from 'world' to 'c' runs through the stamped edge 'a' -> 'b': pass a time, "
        r"get\('world', 'c', t\) \(time_range\('world', 'c'\)",
    ):
        g.get("world", "c")
    latest = g.time_range("world", "c")[1]  # tf2's latest common time, asked for explicitly
    assert g.get("world", "c", latest).shape == ()


def test_static_batches_broadcast_against_the_times():
    rng = np.random.default_rng(10)
    S = Pose.random((3,), rng, frames=("world", "a"))
    times, q, p, T = _edge(10, 11)
    g = FrameGraph(buffer=None)
    g.add(S)
    g.set_transform("a", "b", T, times=times)
    u = np.linspace(times[0], times[-1], 5)
    got = g.get("world", "b", u[:, None])  # (5, 1) against (3,): (5, 3)
    assert got.shape == (5, 3)
    ref = S.as_matrix()[None, :] @ _ref_at(times, q, p, u)[:, None]
    _assert_pose_close(got.as_matrix(), ref, ROT_TOL, 2 * POS_TOL)  # one product more than one edge
    with pytest.raises(ValueError, match=r"the times' shape \(5,\) does not broadcast against the batch shape \(3,\)"):
        g.get("world", "b", u)


def test_time_travel_is_the_two_direct_lookups_composed():
    g, S_wa, S_cb, e1, e2 = _chain()
    u = np.linspace(0.5, 2.0, 7)
    us = np.linspace(1.0, 2.5, 7)
    got = g.get("b", "d", u, source_time=us, fixed="world")
    assert got.frames == ("b", "d") and got.shape == (7,)
    by_hand = g.get("b", "world", u).as_matrix() @ g.get("world", "d", us).as_matrix()
    scale = 1 + np.abs(by_hand[..., :3, 3]).max()
    # One product of the same two factors: a few eps of the translations' scale.
    assert np.abs(got.as_matrix() - by_hand).max() <= 8 * EPS * scale
    # At equal times, through a frame on the path, it is the plain lookup.
    same = g.get("b", "d", u, source_time=u, fixed="c")
    _assert_pose_close(same.as_matrix(), g.get("b", "d", u).as_matrix(), 2 * ROT_TOL, 4 * POS_TOL)
    # Scalar times against an array: broadcast.
    assert g.get("b", "d", 1.0, source_time=us, fixed="world").shape == (7,)
    with pytest.raises(TypeError, match="both source_time and fixed"):
        g.get("b", "d", 1.0, source_time=2.0)
    with pytest.raises(TypeError, match="both source_time and fixed"):
        g.get("b", "d", 1.0, fixed="world")
    with pytest.raises(UnknownFrameError, match="unknown frame 'moon'"):
        g.get("b", "d", 1.0, source_time=2.0, fixed="moon")


# -- adding data, the buffer, dropping ------------------------------------------


def test_appending_newer_stamps_is_amortised_and_lookups_see_them():
    g = FrameGraph(buffer=None)
    rng = np.random.default_rng(12)
    poses = Pose.random((1000,), rng)
    g.set_transform("odom", "base", poses[0], times=0.0)
    u = 0.0
    g.get("odom", "base", u)
    st = g._edges[g._pair[("odom", "base")]][2]
    capacity = [len(st.t)]  # (ids of the buffers could be reused by NumPy: their sizes are not)
    for k in range(1, 1000):
        g.set_transform("odom", "base", poses[k], times=float(k))
        if len(st.t) != capacity[-1]:
            capacity.append(len(st.t))
    # Reallocated only when the room runs out, at twice the size: about
    # log2(1000) times, not once per append.
    assert len(capacity) <= 12 and capacity[-1] >= 1000, capacity
    np.testing.assert_array_equal(g.stamps("odom", "base"), np.arange(1000.0))
    np.testing.assert_array_equal(g.get("odom", "base", np.arange(1000.0)).as_matrix(), poses.as_matrix())
    # Between stamps, the same as the edge given all at once (the interval
    # joining each append to the data before it included).
    whole = FrameGraph(buffer=None)
    whole.set_transform("odom", "base", poses, times=np.arange(1000.0))
    mid = np.arange(999.0) + 0.375
    np.testing.assert_array_equal(g.get("odom", "base", mid).as_matrix(), whole.get("odom", "base", mid).as_matrix())
    # The cached path holds no time: a lookup after more data sees it.
    g.set_transform("odom", "base", Pose.identity(), times=1000.0)
    np.testing.assert_array_equal(g.get("odom", "base", 1000.0).as_matrix(), np.eye(4))


def test_overlapping_stamps_are_merged_in_order_and_equal_ones_replaced():
    rng = np.random.default_rng(13)
    A, B = Pose.random((4,), rng), Pose.random((3,), rng)
    g = FrameGraph(buffer=None)
    g.set_transform("w", "b", A, times=[0.0, 1.0, 2.0, 3.0])
    g.set_transform("w", "b", B, times=[0.5, 2.0, 4.0])  # 2.0 replaced, 0.5 in between, 4.0 appended
    np.testing.assert_array_equal(g.stamps("w", "b"), [0.0, 0.5, 1.0, 2.0, 3.0, 4.0])
    want = np.stack([A.as_matrix()[0], B.as_matrix()[0], A.as_matrix()[1], B.as_matrix()[1], A.as_matrix()[3], B.as_matrix()[2]])
    np.testing.assert_array_equal(g.edge("w", "b").as_matrix(), want)
    np.testing.assert_array_equal(g.get("w", "b", g.stamps("w", "b")).as_matrix(), want)
    # Data in the other direction is refused (it would not be returned as given).
    with pytest.raises(FrameGraphError, match=r"stored as 'w' -> 'b'; add its data in that direction"):
        g.set_transform("b", "w", B, times=[5.0, 6.0, 7.0])
    # Static replaces stamped and stamped replaces static.
    g.set_transform("w", "b", Pose.identity())
    assert "stamped" not in str(g) and g.get("w", "b").shape == ()
    g.set_transform("w", "b", A, times=[10.0, 11.0, 12.0, 13.0])
    np.testing.assert_array_equal(g.stamps("w", "b"), [10.0, 11.0, 12.0, 13.0])


def test_float32_poses_stay_float32_and_are_promoted_exactly():
    rng = np.random.default_rng(14)
    A = Pose.random((3,), rng, dtype=np.float32)
    g = FrameGraph()
    g.set_transform("w", "b", A, times=[0.0, 1.0, 2.0])
    got = g.get("w", "b", [0.0, 0.5, 2.0])
    assert got.dtype == np.float32
    np.testing.assert_array_equal(got.as_matrix()[[0, 2]], A.as_matrix()[[0, 2]])
    g.set_transform("w", "b", Pose.random((1,), rng), times=[3.0])  # float64 data: the edge becomes float64
    got = g.get("w", "b", [0.0, 2.0])
    assert got.dtype == np.float64
    np.testing.assert_array_equal(got.as_matrix(), A.as_matrix()[[0, 2]].astype(np.float64))


def test_the_buffer_drops_data_older_than_newest_minus_buffer():
    g = FrameGraph(buffer=2.0)
    poses = Pose.random((11,), 15)
    g.set_transform("w", "b", poses[:6], times=np.arange(6.0))  # 0 .. 5: keeps 3, 4, 5
    np.testing.assert_array_equal(g.stamps("w", "b"), [3.0, 4.0, 5.0])
    for k in range(6, 11):
        g.set_transform("w", "b", poses[k], times=float(k))
    np.testing.assert_array_equal(g.stamps("w", "b"), [8.0, 9.0, 10.0])
    np.testing.assert_array_equal(g.get("w", "b", 8.0).as_matrix(), poses[8].as_matrix())
    with pytest.raises(ExtrapolationError, match=r"the time 7.5 is outside .*\(3 stamps, from 8.0 to 10.0 s\)"):
        g.get("w", "b", 7.5)
    keep = FrameGraph(buffer=None)
    keep.set_transform("w", "b", poses, times=np.arange(11.0) * 100)
    assert len(keep.stamps("w", "b")) == 11
    with pytest.raises(ValueError, match="buffer must be positive"):
        FrameGraph(buffer=0.0)


def test_drop_before_every_edge_or_one():
    g = FrameGraph(buffer=None)
    g.set_transform("w", "a", Pose.identity((5,)), times=np.arange(5.0))
    g.set_transform("a", "b", Pose.identity((5,)), times=np.arange(5.0) + 0.5)
    g.add(Pose.identity(frames=("w", "s")))
    assert g.drop_before(2.0) == 2 + 2
    np.testing.assert_array_equal(g.stamps("w", "a"), [2.0, 3.0, 4.0])
    np.testing.assert_array_equal(g.stamps("a", "b"), [2.5, 3.5, 4.5])
    assert g.drop_before(4.0, "b", "a") == 2  # one edge, either direction
    np.testing.assert_array_equal(g.stamps("w", "a"), [2.0, 3.0, 4.0])
    with pytest.raises(ExtrapolationError, match=r"no time in common \('w' -> 'a' from 2.0 to 4.0; 'a' -> 'b' from 4.5 to 4.5\)"):
        g.time_range("w", "b")
    assert g.drop_before(100.0, "w", "a") == 3
    with pytest.raises(ExtrapolationError, match=r"the stamped edge 'w' -> 'a' has no data .* set_transform\('w', 'a', poses, times\) adds some"):
        g.get("w", "a", 3.0)
    with pytest.raises(FrameGraphError, match="the edge 'w' -> 's' is static, not stamped"):
        g.drop_before(1.0, "w", "s")
    with pytest.raises(TypeError, match="give both parent and child"):
        g.drop_before(1.0, "w")
    assert g.time_range("w", "s") is None


# -- validation and loops -------------------------------------------------------


def test_stamped_poses_and_times_are_validated():
    g = FrameGraph()
    M = np.stack([np.eye(4)] * 3)
    M[1, 0, 1] = 1e-3  # not a rotation
    with pytest.raises(NotRigidError, match=r"set_transform\('w', 'b'\): the poses are not a rigid transform: .*batch index \(1,\)"):
        g.set_transform("w", "b", M, times=[0.0, 1.0, 2.0])
    M[1, 0, 1] = 0.0
    M[2, 3, 0] = 0.5  # last row
    with pytest.raises(NotRigidError, match="last row"):
        g.set_transform("w", "b", M, times=[0.0, 1.0, 2.0])
    assert "w" not in g  # nothing was added
    ok = np.stack([np.eye(4)] * 3)
    with pytest.raises(ValueError, match=r"strictly increasing; times\[2\] = 1.0 does not come after times\[1\] = 1.0"):
        g.set_transform("w", "b", ok, times=[0.0, 1.0, 1.0])
    with pytest.raises(ValueError, match=r"times\[1\] is nan; times must be finite"):
        g.set_transform("w", "b", ok, times=[0.0, np.nan, 2.0])
    with pytest.raises(ValueError, match=r"2 stamps need 2 poses, a batch of shape \(2,\); got poses of batch shape \(3,\)"):
        g.set_transform("w", "b", ok, times=[0.0, 1.0])
    with pytest.raises(TypeError, match="times must be real numbers"):
        g.set_transform("w", "b", ok, times=["a", "b", "c"])
    with pytest.raises(ValueError, match="one-dimensional"):
        g.set_transform("w", "b", ok, times=[[0.0, 1.0, 2.0]])
    g.set_transform("w", "b", ok, times=[0.0, 1.0, 2.0])
    with pytest.raises(ValueError, match=r"t\[1\] is inf"):
        g.get("w", "b", [0.0, np.inf])
    with pytest.raises(TypeError, match="t must be real numbers"):
        g.get("w", "b", "now")
    # A static pose that is not rigid is named the same way.
    bad = np.eye(4)
    bad[0, 0] = 1.5
    with pytest.raises(NotRigidError, match=r"the pose is not a rigid transform"):
        g.set_transform("w", "c", bad)


def test_a_stamped_edge_may_lie_on_no_loop():
    g = FrameGraph([Pose.identity(frames=("w", "a")), Pose.identity(frames=("a", "b"))])
    stamped = Pose.identity((2,))
    with pytest.raises(LoopError, match=r"the edge 'w' -> 'b' would close a loop: the graph already joins them \(w -> a -> b\)"):
        g.set_transform("w", "b", stamped, times=[0.0, 1.0])
    # A static edge replaced by a stamped one while a loop runs through it.
    g.add(Pose.identity(frames=("w", "b")))  # a consistent static loop
    with pytest.raises(LoopError, match=r"the edge 'w' -> 'b' would close a loop \(w -> a -> b\) through the stamped edge 'a' -> 'b'"):
        g.set_transform("a", "b", stamped, times=[0.0, 1.0])
    with pytest.raises(LoopError, match="would close a loop"):
        g.set_transform("w", "b", stamped, times=[0.0, 1.0])  # the loop edge itself
    assert g.get("a", "b").shape == ()  # unchanged: still static
    # A static edge that would close a loop through a stamped one.
    h = FrameGraph([Pose.identity(frames=("w", "a"))])
    h.set_transform("a", "b", stamped, times=[0.0, 1.0])
    with pytest.raises(LoopError, match=r"through the stamped edge 'a' -> 'b'.*remove an edge of the loop first"):
        h.add(Pose.identity(frames=("w", "b")))
    assert h.edges() == [("w", "a"), ("a", "b")]
    # Static loops keep their consistency check, now a LoopError (still a FrameGraphError).
    g.remove("w", "b")
    with pytest.raises(LoopError, match="closes a loop inconsistently"):
        g.add(Pose(rk.Rotation.identity(), [1.0, 0, 0], frames=("w", "b")))


def test_unknown_frames_and_separate_trees_are_named():
    g = FrameGraph([Pose.identity(frames=("world", "base")), Pose.identity(frames=("base", "arm"))])
    g.set_transform("map", "odom", Pose.identity((2,)), times=[0.0, 1.0])
    with pytest.raises(UnknownFrameError, match=r"unknown frame 'moon'; the graph has frames 'world', 'base', 'arm', 'map', 'odom'"):
        g.get("world", "moon", 0.5)
    with pytest.raises(
        NoPathError,
        match=r"no path from frame 'arm' to frame 'odom': they are in separate trees \('arm' in the tree rooted at "
        r"'world', 3 frames; 'odom' in the tree rooted at 'map', 2 frames\)",
    ):
        g.get("arm", "odom", 0.5)
    assert issubclass(NoPathError, FrameGraphError) and issubclass(FrameGraphError, ValueError)


def test_text_and_dot_mark_stamped_edges():
    g = FrameGraph([Pose.identity(frames=("world", "base"))])
    g.set_transform("base", "arm", Pose.identity((3,)), times=[0.0, 0.5, 1.25])
    g.set_transform("cam", "base", Pose.identity((1,)), times=[2.0])
    assert str(g).splitlines() == [
        "FrameGraph: 4 frames, 3 edges",
        "world",
        "└── base",
        "    ├── arm  [stamped: 3 poses, t 0 .. 1.25]",
        "    └── cam  (pose given as cam -> base)  [stamped: 1 pose, t 2 .. 2]",
    ]
    dot = g.to_dot()
    assert '"base" -> "arm" [style=bold, label="stamped: 3 poses, t 0 .. 1.25"];' in dot
    assert '"world" -> "base";' in dot


# -- scale, threads -------------------------------------------------------------


def test_1e5_stamps_per_edge_and_1e4_times_at_once():
    n, m = 100_000, 10_000
    rng = np.random.default_rng(16)
    g = FrameGraph(buffer=None)
    refs = []
    for k, (a, b) in enumerate([("world", "odom"), ("odom", "base"), ("base", "cam")]):
        times = np.arange(n) * 0.01 + 0.001 * k
        q = _unit_quats(n, rng)
        p = rng.standard_normal((n, 3))
        g.set_transform(a, b, Pose(rk.Rotation.from_quat_wxyz(q), p), times=times)
        refs.append((times, q, p))
    lo, hi = g.time_range("world", "cam")
    u = np.sort(rng.uniform(lo, hi, m))
    got = g.get("world", "cam", u).as_matrix()
    assert got.shape == (m, 4, 4) and np.isfinite(got).all()
    pick = rng.choice(m, 200, replace=False)  # the reference, one time at a time, on a sample
    ref = _ref_at(*refs[0], u[pick]) @ _ref_at(*refs[1], u[pick]) @ _ref_at(*refs[2], u[pick])
    _assert_pose_close(got[pick], ref, 2 * ROT_TOL, 4 * POS_TOL)  # three edges: as the chain above
    # The rotation blocks are rotations to rounding.
    R = got[:, :3, :3]
    assert np.abs(R.transpose(0, 2, 1) @ R - np.eye(3)).max() <= 32 * EPS


def test_lookups_while_another_thread_appends():
    """One thread appends stamps (with a 2 s buffer) while 8 look up at the
    newest time they saw and just before it: every lookup answers with a
    finite pose, or says the time was dropped when it was.  Bounded: 1 second."""
    g = FrameGraph(buffer=2.0)
    g.set_transform("w", "b", Pose.random((2,), 17), times=[0.0, 0.01])
    g.add(Pose.random((), 18, frames=("b", "c")))
    stop = time.monotonic() + 1.0
    errors = []

    def appender():
        k = 2
        poses = Pose.random((5000,), 19)
        try:
            while time.monotonic() < stop:
                g.set_transform("w", "b", poses[k % 5000], times=k * 0.01)
                k += 1
        except Exception as err:  # noqa: BLE001 - reported below
            errors.append(err)

    def looker():
        try:
            while time.monotonic() < stop:
                # The newest time and one just before.  Appends only add newer
                # stamps and the buffer keeps 2 s (200 appends) before them,
                # but a thread can wait that long for the GIL on a loaded
                # machine: then the error must be that the time was dropped.
                _, hi = g.time_range("w", "c")
                try:
                    T = g.get("w", "c", [hi - 0.005, hi])
                except ExtrapolationError:
                    assert hi - 0.005 < g.stamps("w", "b")[0]
                    continue
                assert np.isfinite(T.as_matrix()).all()
        except Exception as err:  # noqa: BLE001
            errors.append(err)

    old = sys.getswitchinterval()
    sys.setswitchinterval(1e-5)
    try:
        threads = [threading.Thread(target=appender)] + [threading.Thread(target=looker) for _ in range(8)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
    finally:
        sys.setswitchinterval(old)
    assert not errors, errors[:3]
    assert g.stamps("w", "b")[0] >= g.stamps("w", "b")[-1] - 2.0
