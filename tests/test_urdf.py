"""URDF robots in FrameGraph: from_urdf, set_joints, link_poses.

Real robots (example-robot-data's URDFs) against Pinocchio's forward
kinematics and pytransform3d's UrdfTransformManager; synthetic URDFs for each
joint type, mimic joints, limits, the rpy convention and every error."""

from __future__ import annotations

import importlib.metadata
import math
import pathlib
import sys

import numpy as np
import pytest

import rigidkit as rk
from rigidkit.urdf import JointLimitError

pytest.importorskip("yourdfpy")

EPS = np.finfo(np.float64).eps


# ---------------------------------------------------------------------------
# Synthetic URDFs


def joint(name, type_, parent, child, *, xyz=None, rpy=None, axis=None, limit=None, mimic=None):
    origin = ""
    if xyz is not None or rpy is not None:
        attrs = (f' xyz="{" ".join(map(repr, xyz))}"' if xyz is not None else "") + (
            f' rpy="{" ".join(map(repr, rpy))}"' if rpy is not None else "")
        origin = f"<origin{attrs}/>"
    ax = f'<axis xyz="{" ".join(map(repr, axis))}"/>' if axis is not None else ""
    lim = f'<limit lower="{limit[0]!r}" upper="{limit[1]!r}" effort="1" velocity="1"/>' if limit is not None else ""
    mim = ""
    if mimic is not None:
        mim = f'<mimic joint="{mimic[0]}" multiplier="{mimic[1]!r}" offset="{mimic[2]!r}"/>'
    return (f'<joint name="{name}" type="{type_}"><parent link="{parent}"/><child link="{child}"/>'
            f"{origin}{ax}{lim}{mim}</joint>")


def robot(*joints, links=None):
    if links is None:
        links = []
        for j in joints:
            for tag in ("parent", "child"):
                n = j.split(f'<{tag} link="')[1].split('"')[0]
                if n not in links:
                    links.append(n)
    body = "".join(f'<link name="{n}"/>' for n in links) + "".join(joints)
    return f'<?xml version="1.0"?>\n<robot name="test">{body}</robot>'


def one(type_, **kw):
    return rk.FrameGraph.from_urdf(robot(joint("j", type_, "a", "b", **kw)))


def T_of(g, a="a", b="b"):
    return g.get(a, b).as_matrix()


# ---------------------------------------------------------------------------
# The rpy convention and each joint type


def test_rpy_is_extrinsic_xyz_roll_pitch_yaw():
    # By hand: Rx(90°) = [[1,0,0],[0,0,-1],[0,1,0]], Rz(90°) = [[0,-1,0],[1,0,0],[0,0,1]];
    # URDF's R = Rz(yaw) Ry(pitch) Rx(roll) = Rz(90°) Rx(90°) = [[0,0,1],[1,0,0],[0,1,0]].
    # The intrinsic reading Rx Rz would give [[0,-1,0],[0,0,-1],[1,0,0]].
    h = math.pi / 2
    g = one("fixed", xyz=(1.0, 2.0, 3.0), rpy=(h, 0.0, h))
    T = T_of(g)
    want = np.array([[0, 0, 1], [1, 0, 0], [0, 1, 0.0]])
    # cos(π/2 rounded) = 6.1e-17 < EPS: each entry a product of two sines or
    # cosines, within 2 eps of the exact 0 or 1.
    assert np.abs(T[:3, :3] - want).max() <= 2 * EPS
    assert T[:3, 3].tolist() == [1.0, 2.0, 3.0]
    # and the library's extrinsic "xyz" is that product, for general angles
    r, p, y = 0.3, -1.1, 2.5
    g = one("fixed", rpy=(r, p, y))
    by_hand = rk.rotz(y) @ rk.roty(p) @ rk.rotx(r)
    assert np.abs(T_of(g)[:3, :3] - by_hand).max() <= 4 * EPS  # two 3-term products of unit rows: 4 eps
    assert np.abs(rk.matrix_from_euler([r, p, y], "xyz") - by_hand).max() <= 4 * EPS


def test_revolute_turns_about_the_normalised_axis_after_the_origin():
    g = one("revolute", xyz=(0.5, 0.0, 0.0), rpy=(0.0, 0.0, 0.25), axis=(0.0, 0.0, 2.0), limit=(-2.0, 2.0))
    assert np.array_equal(g.joints["j"].axis, [0.0, 0.0, 1.0])
    g.set_joints({"j": 0.7})
    T = T_of(g)
    assert np.abs(T[:3, :3] - rk.rotz(0.95)).max() <= 4 * EPS  # Rz(0.25) Rz(0.7): one product, 4 eps
    assert T[:3, 3].tolist() == [0.5, 0.0, 0.0]
    g.set_joints({"j": 90.0}, degrees=True)  # exact degree reduction: the exact quarter turn
    g2 = one("revolute", axis=(0, 0, 1), limit=(-2.0, 2.0))
    g2.set_joints({"j": 90.0}, degrees=True)
    assert np.array_equal(T_of(g2)[:3, :3], [[0, -1, 0], [1, 0, 0], [0, 0, 1.0]])


def test_continuous_has_no_limits_and_prismatic_moves_along_the_axis():
    g = one("continuous", axis=(1.0, 0.0, 0.0), limit=(-0.1, 0.1))  # URDF: a continuous joint has none
    assert g.joints["j"].limits is None
    g.set_joints({"j": 10.0})
    assert np.abs(T_of(g)[:3, :3] - rk.rotx(10.0)).max() <= 4 * EPS
    g = one("prismatic", xyz=(1.0, 0.0, 0.0), rpy=(0.0, 0.0, math.pi / 2), axis=(3.0, 0.0, 0.0), limit=(-1, 1))
    g.set_joints({"j": 0.5})
    # the axis x of the joint frame is y of the parent (rpy turns it): origin + 0.5 ŷ
    assert np.abs(T_of(g)[:3, 3] - [1.0, 0.5, 0.0]).max() <= 2 * EPS


@pytest.mark.parametrize("axis", [(0, 0, 1), (0, 0, -1), (1, 0, 0), (0.3, -0.4, 1.2)])
def test_planar_moves_in_the_plane_normal_to_the_axis(axis):
    g = one("planar", xyz=(0.0, 0.0, 1.0), axis=axis)
    a = np.array(axis, float) / np.linalg.norm(axis)
    g.set_joints({"j": [0.3, -0.2, 0.4]})
    T = T_of(g)
    # rotation by θ about a; translation in the plane ⟂ a, of length |(x, y)|
    assert np.abs(T[:3, :3] - rk.matrix_from_axis_angle(0.4, a)).max() <= 8 * EPS
    d = T[:3, 3] - [0.0, 0.0, 1.0]
    assert abs(d @ a) <= 4 * EPS and abs(np.linalg.norm(d) - math.hypot(0.3, 0.2)) <= 4 * EPS
    # u = image of x, v of y under the shortest rotation z → a: (u, v, a) right-handed
    g.set_joints({"j": [1.0, 0.0, 0.0]})
    u = T_of(g)[:3, 3] - [0.0, 0.0, 1.0]
    g.set_joints({"j": [0.0, 1.0, 0.0]})
    v = T_of(g)[:3, 3] - [0.0, 0.0, 1.0]
    assert np.abs(np.cross(u, v) - a).max() <= 8 * EPS
    if axis == (0, 0, 1):  # the common case: x and y are the joint frame's own
        assert np.array_equal(u, [1.0, 0.0, 0.0]) and np.array_equal(v, [0.0, 1.0, 0.0])


def test_floating_takes_a_pose_a_matrix_or_a_7_vector():
    g = one("floating", xyz=(0.0, 1.0, 0.0))
    T = rk.Pose.random(5, rng=1)
    g.set_joints({"j": T})
    A = T_of(g)
    g.set_joints({"j": T.as_matrix()})
    assert np.array_equal(T_of(g), A)
    g.set_joints({"j": T.as_pq()})  # (x, y, z, w, qx, qy, qz)
    assert np.abs(T_of(g) - A).max() <= 8 * EPS  # through the quaternion: 4 eps per rotation entry, twice
    want = T.as_matrix()
    want[:, 1, 3] += 1.0
    assert np.abs(A - want).max() <= 2 * EPS
    with pytest.raises(ValueError, match="floating joint 'j' takes a Pose"):
        g.set_joints({"j": np.zeros((5, 3))})
    with pytest.raises(ValueError, match="floating joint 'j'"):
        g.set_joints({"j": 2 * np.eye(4)})
    # the array form: the 7-vector
    assert g.joint_slices == {"j": slice(0, 7)}
    g.set_joints(T.as_pq())
    assert np.abs(T_of(g) - A).max() <= 8 * EPS


def test_mimic_follows_its_driver():
    g = rk.FrameGraph.from_urdf(robot(
        joint("a", "revolute", "l0", "l1", axis=(0, 0, 1), limit=(-3, 3)),
        joint("m", "revolute", "l1", "l2", axis=(0, 0, 1), limit=(-0.1, 0.1), mimic=("a", -2.0, 0.5)),
        joint("mm", "prismatic", "l2", "l3", axis=(1, 0, 0), limit=(0, 0), mimic=("m", 0.1, 0.0)),
    ))
    assert g.joint_names == ["a"]
    g.set_joints({"a": np.array([0.0, 0.25, 1.0])})  # the mimic's own limits are not applied
    R = g.link_poses()["l2"].rotation.as_matrix()
    for k, qa in enumerate([0.0, 0.25, 1.0]):
        qm = -2.0 * qa + 0.5
        assert np.abs(R[k] - rk.rotz(qa + qm)).max() <= 8 * EPS  # two joint rotations and a product
        assert abs(g.get("l2", "l3").translation[k, 0] - 0.1 * qm) <= EPS
    g.set_joints({"a": 90.0}, degrees=True)  # the offset stays radians, as the URDF gives it
    # m = −2 · (π/2) + 0.5 rad; a mimic angle in degrees goes through radians: 8 eps
    assert np.abs(g.get("l1", "l2").rotation.as_matrix() - rk.rotz(-math.pi + 0.5)).max() <= 8 * EPS
    with pytest.raises(ValueError, match="'m' mimics 'a'.*set 'a' instead"):
        g.set_joints({"m": 0.1})


@pytest.mark.parametrize(("joints", "words"), [
    ([joint("m", "revolute", "a", "b", axis=(0, 0, 1), limit=(0, 1), mimic=("nope", 1.0, 0.0))], "mimics 'nope'"),
    ([joint("m", "revolute", "a", "b", axis=(0, 0, 1), limit=(0, 1), mimic=("n", 1.0, 0.0)),
      joint("n", "revolute", "b", "c", axis=(0, 0, 1), limit=(0, 1), mimic=("m", 1.0, 0.0))], "form a cycle"),
    ([joint("f", "floating", "a", "b"),
      joint("m", "revolute", "b", "c", axis=(0, 0, 1), limit=(0, 1), mimic=("f", 1.0, 0.0))], "a floating joint"),
])
def test_bad_mimics_are_named(joints, words):
    with pytest.raises(ValueError, match=words):
        rk.FrameGraph.from_urdf(robot(*joints))


def test_a_fixed_joints_mimic_is_ignored():  # Talos' reduced model locks its mimic joints as fixed ones
    g = rk.FrameGraph.from_urdf(robot(
        joint("a", "revolute", "l0", "l1", axis=(0, 0, 1), limit=(-3, 3)),
        joint("m", "fixed", "l1", "l2", mimic=("a", 2.0, 0.0)),
    ))
    g.set_joints({"a": 1.0})
    assert np.array_equal(g.get("l1", "l2").as_matrix(), np.eye(4))


# ---------------------------------------------------------------------------
# set_joints: values, shapes, limits, errors


ARM = robot(
    joint("j1", "revolute", "base", "l1", xyz=(0, 0, 0.3), axis=(0, 0, 1), limit=(-2.0, 2.0)),
    joint("j2", "revolute", "l1", "l2", xyz=(0, 0.1, 0.2), axis=(0, 1, 0), limit=(0.5, 1.5)),
    joint("fix", "fixed", "l2", "tool", xyz=(0.1, 0, 0), rpy=(0.1, 0.2, 0.3)),
    joint("slide", "prismatic", "l1", "rail", axis=(1, 0, 0), limit=(0.0, 0.4)),
)


def test_order_names_home_and_tree():
    g = rk.FrameGraph.from_urdf(ARM)
    assert g.joint_names == ["j1", "j2", "slide"]  # movable, not mimic, file order
    assert g.links == ["base", "l1", "l2", "rail", "tool"]  # breadth-first, children in file order
    assert g.root_link == "base"
    assert g.joint_slices == {"j1": slice(0, 1), "j2": slice(1, 2), "slide": slice(2, 3)}
    # home: 0, or the nearest limit where 0 is outside (j2: [0.5, 1.5] -> 0.5)
    home = g.link_poses()["l2"].as_matrix()
    g.set_joints({"j2": 0.5})
    assert np.array_equal(g.link_poses()["l2"].as_matrix(), home)
    assert set(g.edges()) == {("base", "l1"), ("l1", "l2"), ("l2", "tool"), ("l1", "rail")}


def test_dict_values_broadcast_and_the_array_form_agrees():
    g = rk.FrameGraph.from_urdf(ARM)
    q1 = np.linspace(-1, 1, 3)[:, None]  # (3, 1)
    q2 = np.linspace(0.6, 1.4, 4)  # (4,)
    g.set_joints({"j1": q1, "j2": q2})
    X = g.link_transforms()
    assert X.shape == (3, 4, 5, 4, 4)
    Q = np.stack(np.broadcast_arrays(q1, q2, np.zeros((3, 4))), axis=-1)
    g.set_joints(Q)
    assert np.array_equal(g.link_transforms(), X)
    # the link poses are the graph's own lookups
    P = g.link_poses()
    for link in g.links[1:]:
        assert np.abs(g.get("base", link).as_matrix() - P[link].as_matrix()).max() <= 16 * EPS
    # relative to another link: one product with the inverse of that link's pose
    rel = g.link_poses(root="l1")
    assert rel["l1"].frames == ("l1", "l1") and np.abs(rel["l1"].as_matrix() - np.eye(4)).max() <= 4 * EPS
    # l1 -> tool is two edges from l1: a few products of unit-scale poses, 16 eps
    assert np.abs(rel["tool"].as_matrix() - g.get("l1", "tool").as_matrix()).max() <= 16 * EPS
    assert not X.flags.writeable


def test_limits_raise_clip_ignore():
    g = rk.FrameGraph.from_urdf(ARM)
    with pytest.raises(JointLimitError) as info:
        g.set_joints({"j2": np.array([0.7, 1.6, 0.9])})
    msg = str(info.value)
    assert "joint 'j2' = 1.6 rad at batch index (1,) is outside its limits [0.5, 1.5] rad" in msg
    assert info.value.joint == "j2" and info.value.index == (1,)
    with pytest.raises(JointLimitError, match=r"'j1' = 180.0° is outside its limits \[-114.59"):
        g.set_joints({"j1": 180.0}, degrees=True)
    g.set_joints({"j2": 1.6}, limits="clip")
    used = g.joint_values()  # what the edges were built from: clipped, and the home values
    assert used["j2"] == 1.5 and used["j1"] == 0.0 and used["slide"] == 0.0
    clipped = g.get("l1", "l2").as_matrix()
    g.set_joints({"j2": 1.5})
    assert np.array_equal(g.get("l1", "l2").as_matrix(), clipped)
    g.set_joints({"j2": 1.6}, limits="ignore")
    assert np.abs(g.get("l1", "l2").rotation.as_matrix() - rk.roty(1.6)).max() <= 4 * EPS
    with pytest.raises(ValueError, match="limits must be one of 'raise', 'clip', 'ignore'"):
        g.set_joints({}, limits="wrap")


@pytest.mark.parametrize(("values", "error", "words"), [
    ({"j3": 0.1}, ValueError, "no joint 'j3'; did you mean 'j2' or 'j1'"),
    ({"fix": 0.1}, ValueError, "joint 'fix' is fixed"),
    ({"j1": np.nan}, ValueError, "joint 'j1' is nan"),
    ({"j1": [0.1, np.inf]}, ValueError, r"joint 'j1' is inf at index \(1,\)"),
    ({"j1": np.zeros(3), "j2": np.full(4, 1.0)}, ValueError, "do not broadcast .'j1': .3,., 'j2': .4,."),
    ({"j1": "0.1"}, TypeError, "real numbers"),
    ({"j1": True}, TypeError, "real numbers"),
    (np.zeros((5, 2)), ValueError, r"shape \(\.\.\., 3\).*'j1', 'j2', 'slide'.*got shape \(5, 2\)"),
    (0.5, ValueError, r"shape \(\.\.\., 3\)"),
    (rk.Pose.identity(), TypeError, "dict"),
])
def test_bad_values_are_named_and_leave_the_graph_unchanged(values, error, words):
    g = rk.FrameGraph.from_urdf(ARM)
    g.set_joints({"j1": 0.3})
    before = g.link_transforms()
    with pytest.raises(error, match=words):
        g.set_joints(values)
    assert g.link_transforms() is not None and np.array_equal(g.link_transforms(), before)


def test_an_edge_replaced_by_hand_is_used_by_link_poses():
    g = rk.FrameGraph.from_urdf(ARM)
    g.set_joints({"j1": np.array([0.1, 0.2])})
    T = rk.Pose(rk.Rotation.identity(), [0.0, 0.0, 5.0])
    g.set_transform("l2", "tool", T)  # a recalibrated tool
    P = g.link_poses()
    assert np.abs(P["tool"].as_matrix() - g.get("base", "tool").as_matrix()).max() <= 16 * EPS
    g.remove("l2", "tool")
    with pytest.raises(rk.FrameGraphError, match="the edge of joint 'fix'"):
        g.link_poses()


def test_set_joints_takes_the_lock_once_and_validates_before_changing():
    """All the joint edges change under one hold of the graph's lock (a
    lookup in another thread sees one configuration, never a mixture), and
    set_transforms checks every edge before it changes any."""
    g = rk.FrameGraph.from_urdf(ARM)

    class CountingLock:
        def __init__(self, lock):
            self.lock, self.entered = lock, 0

        def __enter__(self):
            self.entered += 1
            return self.lock.__enter__()

        def __exit__(self, *exc):
            return self.lock.__exit__(*exc)

    g._lock = counting = CountingLock(g._lock)
    g.set_joints({"j1": [0.1, 0.2, 0.3], "j2": 1.0, "slide": 0.2})
    assert counting.entered == 1
    before = g.get("base", "tool")
    counting.entered = 0
    bad = np.eye(4)
    bad[0, 0] = 2.0  # not a rotation block
    with pytest.raises(rk.NotRigidError, match="'l2', 'tool'"):
        g.set_transforms([("base", "l1", rk.Pose.identity()), ("l2", "tool", bad)])
    assert counting.entered == 0  # refused before the lock was taken
    assert np.array_equal(g.get("base", "tool").as_matrix(), before.as_matrix())


def test_joint_trajectories_stamped_interpolate_as_the_joint_values():
    """set_joints(..., times=) makes the joint edges stamped: a lookup
    between two stamps of a revolute joint turning about its fixed axis at a
    constant rate (slerp) is the pose at the interpolated angle, and the
    prismatic joint's translation moves linearly; at the stamps, exactly."""
    g = rk.FrameGraph.from_urdf(ARM)
    q1, q2, sl = np.array([0.0, 1.0, 1.6]), np.array([0.5, 1.5, 0.9]), np.array([0.0, 0.4, 0.1])
    g.set_joints({"j1": q1, "j2": q2, "slide": sl}, times=[0.0, 1.0, 2.0])
    h = rk.FrameGraph.from_urdf(ARM)
    for t, f in ((0.25, 0.25), (1.5, 0.5)):
        k = int(t)
        h.set_joints({"j1": q1[k] + f * (q1[k + 1] - q1[k]), "j2": q2[k] + f * (q2[k + 1] - q2[k]),
                      "slide": sl[k] + f * (sl[k + 1] - sl[k])})
        for link in ("tool", "rail"):
            # two stamped edges on the path (slerp of each within a few eps)
            # and the fixed origin: 32 eps of unit-scale entries
            assert np.abs(g.get("base", link, t).as_matrix() - h.get("base", link).as_matrix()).max() <= 32 * EPS
    h.set_joints({"j1": q1[1], "j2": q2[1], "slide": sl[1]})
    assert np.array_equal(g.get("l1", "l2", 1.0).as_matrix(), h.get("l1", "l2").as_matrix())
    with pytest.raises(rk.ExtrapolationError):
        g.get("base", "tool", 2.5)


def test_a_graph_not_from_a_urdf_says_so():
    with pytest.raises(rk.FrameGraphError, match="not built from a URDF"):
        rk.FrameGraph().set_joints({})
    g = rk.FrameGraph.from_urdf(ARM)
    with pytest.raises(rk.FrameGraphError, match="no link 'l9'"):
        g.link_poses(root="l9")


# ---------------------------------------------------------------------------
# Reading: sources and broken files


def test_path_text_bytes_and_pathlike(tmp_path):
    p = tmp_path / "arm.urdf"
    p.write_text(ARM)
    for src in (str(p), p, ARM, ARM.encode()):
        assert rk.FrameGraph.from_urdf(src).links == ["base", "l1", "l2", "rail", "tool"]
    with pytest.raises(FileNotFoundError, match="no such file"):
        rk.FrameGraph.from_urdf(str(tmp_path / "none.urdf"))
    with pytest.raises(TypeError, match="a path or the URDF's XML text"):
        rk.FrameGraph.from_urdf(3)


@pytest.mark.parametrize(("text", "words"), [
    ("<robot name='x'><link name='a'/>", "not well-formed XML"),
    ("<sdf name='x'/>", "the root element is <sdf>"),
    (robot(joint("j", "revolute", "a", "b", axis=(0, 0, 0), limit=(0, 1))), "the axis is the zero vector"),
    (robot(joint("j", "hinge", "a", "b")), "has type 'hinge'"),
    (robot(joint("j", "fixed", "a", "b"), links=["a"]), "names the link 'b', which the URDF does not have"),
    (robot(joint("j", "fixed", "a", "c"), joint("k", "fixed", "b", "c")), "child of two joints"),
    (robot(joint("j", "fixed", "a", "b"), links=["a", "b", "z"]), "2 links are no joint's child"),
    (robot(joint("j", "fixed", "a", "b"), joint("k", "fixed", "b", "a")), "loop"),
    (robot(joint("j", "revolute", "a", "b", axis=(0, 0, 1), limit=(1, 0))), "lower limit 1.0 is above its upper limit 0.0"),
    ('<robot name="x"><link name="a"/><link name="b"/><joint name="j" type="fixed"><parent link="a"/>'
     '<child link="b"/><origin xyz="0 0"/></joint></robot>', r"<origin xyz> must be 3 finite numbers; got '0 0'"),
    ('<robot name="x"><link name="a"/><link name="b"/><joint name="j" type="fixed"><parent link="a"/>'
     '<child link="b"/><origin rpy="0 nan 0"/></joint></robot>', "<origin rpy> must be 3 finite numbers"),
    ('<robot name="x"><link name="a"/><joint name="j" type="fixed"><parent link="a"/></joint></robot>',
     r"joint 'j' has no <child link=...>"),
    ("<robot><link name='a'/></robot>", "no name attribute"),
])
def test_broken_urdfs_are_named(text, words):
    with pytest.raises(ValueError, match=words):
        rk.FrameGraph.from_urdf(text)


def test_without_yourdfpy_the_error_says_what_to_install(monkeypatch):
    monkeypatch.setitem(sys.modules, "yourdfpy", None)
    with pytest.raises(ImportError, match=r'pip install "yourdfpy>=0\.0\.56" \(or, in a clone of rigidkit, pip install "\.\[urdf\]"\)') as err:
        rk.FrameGraph.from_urdf(ARM)
    assert "rigidkit[urdf]" not in str(err.value)  # rigidkit is installed from a clone, not an index


# ---------------------------------------------------------------------------
# Real robots against Pinocchio and pytransform3d


def robots_dir():
    pytest.importorskip("yourdfpy")
    try:
        dist = importlib.metadata.distribution("example-robot-data")
    except importlib.metadata.PackageNotFoundError:
        pytest.skip("example-robot-data is not installed")
    d = pathlib.Path(dist.locate_file("cmeel.prefix/share/example-robot-data/robots"))
    if not d.is_dir():
        pytest.skip(f"example-robot-data has no robots directory at {d}")
    return d


ROBOTS = [
    "panda_description/urdf/panda.urdf",  # revolute, prismatic, a prismatic mimic
    "ur_description/urdf/ur5_robot.urdf",
    "talos_data/robots/talos_reduced.urdf",  # fixed joints carrying <mimic>
    "talos_data/robots/talos_full_v2.urdf",  # revolute mimics, 60 links
    "kinova_description/robots/kinova.urdf",  # continuous joints
    "pr2_description/urdf/pr2.urdf",  # continuous and prismatic, 82 links, depth 15
]


def random_values(g, n, rng):
    """``{joint: (n,)}`` within the limits (continuous: in [−π, π])."""
    vals = {}
    for name in g.joint_names:
        lim = g.joints[name].limits
        vals[name] = rng.uniform(*(lim if lim is not None else (-np.pi, np.pi)), n)
    return vals


def joint_value(g, vals, name, k):
    j = g.joints[name]
    if j.mimic is not None and j.type != "fixed":
        return j.mimic.multiplier * joint_value(g, vals, j.mimic.joint, k) + j.mimic.offset
    return vals[name][k]


def lever_bound(g):
    """Per link: ``(depth, L)``, L the sum of the |origin translation|s along
    its chain (the lever arm a rotation error at the root is multiplied by)."""
    out = {g.root_link: (0, 0.0)}
    for link in g.links[1:]:
        j = next(j for j in g.joints.values() if j.child == link)
        d, L = out[j.parent]
        out[link] = (d + 1, L + float(np.linalg.norm(j.origin[:3, 3])))
    return out


def pin_q(pin, model, g, vals, k):
    q = pin.neutral(model)
    for jid in range(1, model.njoints):
        jm = model.joints[jid]
        v = joint_value(g, vals, model.names[jid], k)
        if jm.nq == 1:
            q[jm.idx_q] = v
        elif jm.nq == 2:  # a continuous joint: (cos θ, sin θ) in Pinocchio's q
            q[jm.idx_q:jm.idx_q + 2] = (math.cos(v), math.sin(v))
        else:  # pragma: no cover - not in these robots
            raise AssertionError(f"joint {model.names[jid]}: {jm.shortname()}")
    return q


# The bound, per entry: each depth level adds one joint transform (the
# rotation of the origin's rpy and of the joint angle, each within 2 eps per
# entry) and one 4×4 product (3-term dot products of unit rows: 2 eps), in
# both libraries, so rotation entries are within 4·eps·(depth + 1) of each
# other; a translation also carries the rotation errors times the lever arm,
# within 4·eps·(depth + 1)·(1 + L).  Observed: at most 4.5 eps (Panda's
# rotations, depth 10) and 1.5 eps·(1 + |p|) (translations), about a tenth
# of the bound.
@pytest.mark.parametrize("rel", ROBOTS)
def test_every_link_agrees_with_pinocchio(rel):
    pin = pytest.importorskip("pinocchio")
    path = robots_dir() / rel
    g = rk.FrameGraph.from_urdf(path)
    model = pin.buildModelFromUrdf(str(path))
    data = model.createData()
    fids = [model.getFrameId(link, pin.BODY) for link in g.links]
    assert all(f < model.nframes for f in fids)
    rng = np.random.default_rng(15)
    n = 1000
    vals = random_values(g, n, rng)
    g.set_joints(vals)
    X = g.link_transforms()
    assert X.shape == (n, len(g.links), 4, 4)
    depth_L = lever_bound(g)
    depth = np.array([depth_L[link][0] for link in g.links], float)
    L = np.array([depth_L[link][1] for link in g.links])
    bound_R = 4 * EPS * (depth + 1)
    bound_p = 4 * EPS * (depth + 1) * (1 + L)
    worst = 0.0
    for k in range(n):
        pin.forwardKinematics(model, data, pin_q(pin, model, g, vals, k))
        pin.updateFramePlacements(model, data)
        M = np.array([data.oMf[f].homogeneous for f in fids])
        dR = np.abs(M[:, :3, :3] - X[k, :, :3, :3]).max(axis=(1, 2))
        dp = np.abs(M[:, :3, 3] - X[k, :, :3, 3]).max(axis=1)
        worst = max(worst, (dR / bound_R).max(), (dp / bound_p).max())
        assert (dR <= bound_R).all() and (dp <= bound_p).all(), (
            f"configuration {k}: link {g.links[int(np.argmax(dR / bound_R))]}: rotation off by "
            f"{dR.max() / EPS:.1f} eps, translation by {dp.max() / EPS:.1f} eps"
        )
    assert worst <= 1


def test_synthetic_robot_of_every_joint_type_agrees_with_pinocchio():
    # Unaligned axes (Pinocchio's RevoluteUnaligned and PrismaticUnaligned),
    # a planar joint about z (Pinocchio's planar joint is about z) and a
    # floating base: the value forms map to Pinocchio's q.
    pin = pytest.importorskip("pinocchio")
    text = robot(
        joint("base", "floating", "world", "body", xyz=(0.1, 0.2, 0.3), rpy=(0.3, 0.2, 0.1)),
        joint("plane", "planar", "body", "sled", xyz=(0.0, 0.5, 0.0), rpy=(0.1, 0.0, 0.0), axis=(0, 0, 1)),
        joint("r", "revolute", "sled", "arm", xyz=(0.3, 0, 0.1), rpy=(1.0, -0.5, 2.0), axis=(1, 2, 3),
              limit=(-3, 3)),
        joint("c", "continuous", "arm", "wrist", xyz=(0.0, 0.4, 0.0), axis=(0, 1, 0)),
        joint("p", "prismatic", "wrist", "tip", xyz=(0.0, 0.0, 0.2), axis=(-1, 1, 0.5), limit=(-0.5, 0.5)),
    )
    g = rk.FrameGraph.from_urdf(text)
    model = pin.buildModelFromXML(text)
    data = model.createData()
    rng = np.random.default_rng(5)
    n = 200
    base = rk.Pose.random(n, rng, scale=2.0)
    plane = np.stack([rng.uniform(-1, 1, n), rng.uniform(-1, 1, n), rng.uniform(-np.pi, np.pi, n)], -1)
    vals = {"base": base, "plane": plane, "r": rng.uniform(-3, 3, n), "c": rng.uniform(-7, 7, n),
            "p": rng.uniform(-0.5, 0.5, n)}
    g.set_joints(vals)
    X = g.link_transforms()
    pq = base.as_pq()  # (x, y, z, w, qx, qy, qz) -> Pinocchio's (x, y, z, qx, qy, qz, qw)
    fids = [model.getFrameId(link, pin.BODY) for link in g.links]
    for k in range(n):
        q = pin.neutral(model)
        for jid in range(1, model.njoints):
            name, jm = model.names[jid], model.joints[jid]
            i = jm.idx_q
            if name == "base":
                q[i:i + 7] = [*pq[k, :3], *pq[k, 4:], pq[k, 3]]
            elif name == "plane":
                x, y, th = plane[k]
                q[i:i + 4] = [x, y, math.cos(th), math.sin(th)]
            elif name == "c":
                q[i:i + 2] = [math.cos(vals["c"][k]), math.sin(vals["c"][k])]
            else:
                q[i] = vals[name][k]
        pin.forwardKinematics(model, data, q)
        pin.updateFramePlacements(model, data)
        M = np.array([data.oMf[f].homogeneous for f in fids])
        # depth 5, |p| up to ~8 (a scale-2 base): the bound of the real robots
        # with the quaternion of the base (4 eps more per entry), 40 eps·(1 + |p|)
        assert np.abs(M[:, :3, :3] - X[k, :, :3, :3]).max() <= 40 * EPS
        assert np.abs(M[:, :3, 3] - X[k, :, :3, 3]).max() <= 40 * EPS * (1 + np.abs(M[:, :3, 3]).max())


@pytest.mark.parametrize("rel", ROBOTS[:2])
def test_every_link_agrees_with_pytransform3d(rel):
    urdf_mod = pytest.importorskip("pytransform3d.urdf")
    path = robots_dir() / rel
    g = rk.FrameGraph.from_urdf(path)
    tm = urdf_mod.UrdfTransformManager()
    tm.load_urdf(path.read_text())
    rng = np.random.default_rng(3)
    n = 50  # pytransform3d walks its graph per configuration: slow
    vals = random_values(g, n, rng)
    g.set_joints(vals)
    X = g.link_transforms()
    depth_L = lever_bound(g)
    movable = [j for j in g.joints.values() if j.type != "fixed"]
    for k in range(n):
        for j in movable:  # pytransform3d has no mimic: the mimic joint set by hand
            tm.set_joint(j.name, joint_value(g, vals, j.name, k))
        for i, link in enumerate(g.links):
            M = tm.get_transform(link, g.root_link)
            d, L = depth_L[link]
            # the bound of the Pinocchio test (pytransform3d composes the same products)
            assert np.abs(M[:3, :3] - X[k, i, :3, :3]).max() <= 4 * EPS * (d + 1), link
            assert np.abs(M[:3, 3] - X[k, i, :3, 3]).max() <= 4 * EPS * (d + 1) * (1 + L), link


def test_joint_values_of_another_library_are_refused_by_name():
    """Forward kinematics runs on NumPy: a Dask (or torch, JAX) array is
    refused with a TypeError that says so, not converted silently (its
    laziness or gradient would be lost); docs/backends.md lists it."""
    da = pytest.importorskip("dask.array")
    g = rk.FrameGraph.from_urdf(ARM)
    with pytest.raises(TypeError, match=r"joint 'j1': joint values must be NumPy arrays or numbers .*dask"):
        g.set_joints({"j1": da.zeros(3)})
    with pytest.raises(TypeError, match="must be NumPy arrays"):
        g.set_joints(da.zeros((2, 3)))
    g.set_joints({"j1": [0.1, 0.2]})  # lists and NumPy arrays are read as they are
    assert g.link_transforms().shape[0] == 2
