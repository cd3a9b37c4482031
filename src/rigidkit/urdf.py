"""URDF robots: their links as frames, their joints as the edges between
them, and forward kinematics of every link at once, batched.

This module is what :meth:`FrameGraph.from_urdf`, :meth:`FrameGraph.set_joints`
and :meth:`FrameGraph.link_poses` run; it sits beside
:mod:`rigidkit.frame_graph` (which imports it lazily, so that its optional
dependency stays optional) and above :mod:`rigidkit.pose`.

The URDF is read by yourdfpy (``pip install ".[urdf]"`` in a clone), which
needs no mesh files for this: the document is first checked to be
well-formed XML (yourdfpy would otherwise fall back to a recovering parser
that silently drops what it cannot read), then handed to yourdfpy for the
robot's links, joints, axes, limits and mimic tags.  The joint origins are
built here from the ``<origin xyz rpy>`` text itself, as the URDF
specification defines them: ``ᵖᵃʳᵉⁿᵗT_origin = [R, xyz]`` with
``R = Rz(yaw) Ry(pitch) Rx(roll)`` (roll, pitch, yaw about the fixed x, y, z
axes), which is rigidkit's extrinsic Euler sequence ``"xyz"``:
``matrix_from_euler(rpy, "xyz")``.

Each joint is the edge parent link → child link with the pose
``ᵖᵃʳᵉⁿᵗT_child = T_origin · T_joint(q)``, where ``T_joint`` is, for the
joint axis ``a`` (normalised when read; a zero axis is an error):

============  ======================  =============================================
type          value                   ``T_joint``
============  ======================  =============================================
fixed         none                    identity
revolute      angle θ                 rotation by θ about ``a``
continuous    angle θ                 rotation by θ about ``a`` (no limits)
prismatic     distance d              translation by ``d · a``
planar        (x, y, θ)               rotation by θ about ``a``, translation
                                      ``x u + y v``, with (u, v, a) right-handed:
                                      u, v the images of the x and y axes under
                                      the shortest rotation taking z to ``a``
                                      (for ``a = z``: x along x, y along y; for
                                      ``a = −z``: a half turn about x)
floating      a pose                  the pose: a :class:`~rigidkit.Pose`,
                                      matrices (..., 4, 4) or position-quaternion
                                      7-vectors (x, y, z, w, qx, qy, qz), scalar
                                      first as :func:`rigidkit.transform_from_pq`
============  ======================  =============================================

A ``<mimic joint="j" multiplier="m" offset="c">`` joint is not set directly:
its value is ``m · q_j + c`` (in the joint's own unit, radians or metres),
and its own ``<limit>`` is not applied (it follows its driver exactly).  A
fixed joint's ``<mimic>`` is ignored (reduced models such as Talos' lock
mimic joints as fixed ones); a planar or floating joint cannot mimic, and a
mimic must follow a revolute, continuous or prismatic joint.

Forward kinematics: the links are ordered breadth-first from the root (the
children of a link in file order), so every depth level is a contiguous
block whose parents lie in the block before; the poses of all links,
``ʳᵒᵒᵗT_link``, are then one batched transform product per depth level
(:func:`rigidkit.transform_mul`'s gufunc on arrays (k, ..., 4, 4)), after one
batched construction of all joint transforms per joint type.  No Python loop
runs over configurations.

Examples
--------
A one-joint arm, read from its text; the joint at 90°, then a batch of three
angles:

>>> import numpy as np, rigidkit as rk
>>> g = rk.FrameGraph.from_urdf('''<robot name="arm">
...   <link name="base"/> <link name="tip"/>
...   <joint name="elbow" type="revolute"> <parent link="base"/> <child link="tip"/>
...     <origin xyz="0 0 1"/> <axis xyz="0 0 1"/> <limit lower="-2" upper="2" effort="1" velocity="1"/>
...   </joint> </robot>''')
>>> g.joint_names, g.links
(['elbow'], ['base', 'tip'])
>>> g.set_joints({"elbow": 90.0}, degrees=True)
>>> g.get("base", "tip").as_matrix()
array([[ 0., -1.,  0.,  0.],
       [ 1.,  0.,  0.,  0.],
       [ 0.,  0.,  1.,  1.],
       [ 0.,  0.,  0.,  1.]])
>>> g.set_joints({"elbow": np.array([-1.0, 0.0, 1.0])})
>>> g.link_transforms().shape          # (batch, links, 4, 4)
(3, 2, 4, 4)
>>> g.set_joints({"elbow": 3.0})
Traceback (most recent call last):
    ...
rigidkit.urdf.JointLimitError: set_joints: joint 'elbow' = 3.0 rad is outside its limits [-2.0, 2.0] rad (limits='clip' clips it, limits='ignore' skips the check)
"""

from __future__ import annotations

import difflib
import io
import math
import os
from typing import NamedTuple

import numpy as np

from . import _policy, _registry
from .euler import matrix_from_euler
from .axis_angle import matrix_from_axis_angle
from .matrices import matrix_apply, rotation_tolerance
from .pose import Pose
from .poses import transform_from, transform_from_pq, transform_inv

__all__ = ["Joint", "Mimic", "JointLimitError", "JOINT_TYPES", "INSTALL_HINT"]

JOINT_TYPES = ("fixed", "revolute", "continuous", "prismatic", "floating", "planar")
# rigidkit is installed from a clone (README): name the package, and the
# clone's extra (as rigidkit.plot does for matplotlib).
INSTALL_HINT = 'pip install "yourdfpy>=0.0.56" (or, in a clone of rigidkit, pip install ".[urdf]")'

# Numbers per joint in set_joints' array form (and per CLI value).
_WIDTH = {"revolute": 1, "continuous": 1, "prismatic": 1, "planar": 3, "floating": 7}
_ANGULAR = {"revolute", "continuous"}  # scalar joints whose value is an angle
_SCALAR = ("revolute", "continuous", "prismatic")
_LIMITS = ("raise", "clip", "ignore")

# The compiled products, called with out= on views (their operands are built
# here from validated, finite values: the public wrappers' checks would only
# repeat that).
_TMUL = _registry.ROWS["transform_mul"].uf
_MMUL = _registry.ROWS["matrix_mul"].uf
_TFROM = _registry.ROWS["transform_from"].uf
_ROT_TOL = rotation_tolerance(np.float64)


class Mimic(NamedTuple):
    """A mimic tag: the joint's value is ``multiplier · q[joint] + offset``."""

    joint: str
    multiplier: float
    offset: float


class Joint(NamedTuple):
    """One URDF joint, as read.

    ``origin`` is ᵖᵃʳᵉⁿᵗT_origin (4, 4, read-only); ``axis`` the unit axis
    (3,) in the joint frame, None for fixed and floating joints; ``limits``
    ``(lower, upper)`` for revolute and prismatic joints (radians or
    metres; None if the joint has no ``<limit>``), else None; ``mimic`` a
    :class:`Mimic` or None.
    """

    name: str
    type: str
    parent: str
    child: str
    origin: np.ndarray
    axis: np.ndarray | None
    limits: tuple[float, float] | None
    mimic: Mimic | None


class JointLimitError(ValueError):
    """A joint value outside the joint's ``<limit>`` (set_joints with
    ``limits="raise"``): ``joint``, ``value``, ``lower``, ``upper`` (in the
    unit the value was given in, ``unit``) and the batch ``index``."""

    def __init__(self, joint, value, lower, upper, unit, index):
        self.joint, self.value, self.lower, self.upper, self.unit, self.index = joint, value, lower, upper, unit, index
        super().__init__(
            f"set_joints: {self.describe()} (limits='clip' clips it, limits='ignore' skips the check)"
        )

    def describe(self):
        """The violation in words, without the hint."""
        u = _fmt_unit(self.unit)
        at = f" at batch index {self.index}" if self.index else ""
        return (f"joint {self.joint!r} = {self.value!r}{u}{at} is outside its limits "
                f"[{self.lower!r}, {self.upper!r}]{u}")


def _fmt_unit(unit):
    return unit if unit == "°" else f" {unit}"


# ---------------------------------------------------------------------------
# Reading


def _yourdfpy():
    try:
        import yourdfpy
    except ImportError as err:
        raise ImportError(f"FrameGraph.from_urdf needs yourdfpy, which is not installed: {INSTALL_HINT}") from err
    return yourdfpy


def _source(urdf):
    """(bytes of the document, how to name it in errors)."""
    if isinstance(urdf, bytes | bytearray):
        return bytes(urdf), "the URDF text"
    if isinstance(urdf, str) and urdf.lstrip().startswith("<"):
        return urdf.encode("utf-8"), "the URDF text"
    if isinstance(urdf, str | os.PathLike):
        path = os.fspath(urdf)
        try:
            with open(path, "rb") as f:
                return f.read(), repr(path)
        except FileNotFoundError:
            raise FileNotFoundError(f"FrameGraph.from_urdf: no such file {path!r}") from None
        except IsADirectoryError:
            raise IsADirectoryError(f"FrameGraph.from_urdf: {path!r} is a directory, not a URDF file") from None
    raise TypeError(
        f"FrameGraph.from_urdf takes a path or the URDF's XML text; got {type(urdf).__name__}"
    )


def _numbers(text, count, what):
    parts = text.split()
    try:
        vals = [float(p) for p in parts]
    except ValueError:
        vals = None
    if vals is None or len(vals) != count or not all(math.isfinite(v) for v in vals):
        raise ValueError(f"{what} must be {count} finite numbers; got {text!r}")
    return np.array(vals)


def _origin(elem, what):
    """ᵖᵃʳᵉⁿᵗT_origin from an ``<origin>`` element (absent: the identity)."""
    if elem is None:
        return np.eye(4)
    xyz = _numbers(elem.get("xyz", "0 0 0"), 3, f"{what}: <origin xyz>")
    rpy = _numbers(elem.get("rpy", "0 0 0"), 3, f"{what}: <origin rpy>")
    # URDF: roll, pitch, yaw about the fixed x, y, z axes, R = Rz(y) Ry(p) Rx(r).
    return transform_from(matrix_from_euler(rpy, "xyz"), xyz)


def _check_elements(root, where):
    """The few facts yourdfpy assumes without checking, checked here so that
    a broken file gets its own message (not a KeyError from inside it)."""
    if root.tag != "robot":
        raise ValueError(f"{where}: the root element is <{root.tag}>, not <robot>: not a URDF")
    if not root.get("name"):
        raise ValueError(f"{where}: the <robot> element has no name attribute (URDF requires one)")
    for k, link in enumerate(root.findall("link")):
        if not link.get("name"):
            raise ValueError(f"{where}: <link> number {k + 1} has no name attribute")
    for k, j in enumerate(root.findall("joint")):
        name = j.get("name")
        if not name:
            raise ValueError(f"{where}: <joint> number {k + 1} has no name attribute")
        if j.get("type") not in JOINT_TYPES:
            raise ValueError(
                f"{where}: joint {name!r} has type {j.get('type')!r}; URDF joint types are {', '.join(JOINT_TYPES)}"
            )
        for tag in ("parent", "child"):
            e = j.find(tag)
            if e is None or not e.get("link"):
                raise ValueError(f"{where}: joint {name!r} has no <{tag} link=...>")
        m = j.find("mimic")
        if m is not None:
            if not m.get("joint"):
                raise ValueError(f"{where}: joint {name!r}: <mimic> has no joint attribute")
            for attr in ("multiplier", "offset"):
                if m.get(attr) is not None:
                    _numbers(m.get(attr), 1, f"{where}: joint {name!r}: <mimic {attr}>")
        ax = j.find("axis")
        if ax is not None and ax.get("xyz") is not None:
            _numbers(ax.get("xyz"), 3, f"{where}: joint {name!r}: <axis xyz>")
        lim = j.find("limit")
        if lim is not None:
            for attr in ("lower", "upper"):
                if lim.get(attr) is not None:
                    _numbers(lim.get(attr), 1, f"{where}: joint {name!r}: <limit {attr}>")


def _unit_axis(axis, name, where):
    a = np.asarray(axis, dtype=float)
    if a.shape != (3,) or not np.isfinite(a).all():
        raise ValueError(f"{where}: joint {name!r}: <axis xyz> must be 3 finite numbers; got {a.tolist()}")
    scale = np.abs(a).max()
    if scale == 0:
        raise ValueError(f"{where}: joint {name!r}: the axis is the zero vector (0, 0, 0); a joint needs a direction")
    a = a / scale  # scaled first: |a| cannot overflow or underflow
    return a / math.sqrt(float(a @ a))


def load(urdf):
    """Read a URDF (a path, or its XML text as str or bytes): a :class:`Robot`."""
    yourdfpy = _yourdfpy()
    from lxml import etree  # yourdfpy's own XML library

    data, where = _source(urdf)
    where = f"FrameGraph.from_urdf: {where}"
    parser = etree.XMLParser(remove_blank_text=True, resolve_entities=False, no_network=True)
    try:
        root = etree.fromstring(data, parser)
    except etree.XMLSyntaxError as err:
        raise ValueError(f"{where} is not well-formed XML: {err}") from None
    _check_elements(root, where)
    xml_joints = root.findall("joint")
    origins = [_origin(xj.find("origin"), f"{where}: joint {xj.get('name')!r}") for xj in xml_joints]
    try:
        model = yourdfpy.URDF.load(
            io.BytesIO(data),
            build_scene_graph=False,
            build_collision_scene_graph=False,
            load_meshes=False,
            load_collision_meshes=False,
        ).robot
    except Exception as err:  # yourdfpy's own errors have no common base class
        raise ValueError(f"{where}: yourdfpy could not read it: {type(err).__name__}: {err}") from None
    if [j.get("name") for j in xml_joints] != [j.name for j in model.joints]:  # pragma: no cover - yourdfpy's order
        raise ValueError(f"{where}: yourdfpy read the joints in another order than the file has them")
    joints = []
    for origin, j in zip(origins, model.joints):
        what = f"{where}: joint {j.name!r}"
        axis = None if j.type in ("fixed", "floating") else _unit_axis(j.axis, j.name, where)
        limits = None
        if j.type in ("revolute", "prismatic") and j.limit is not None:
            # URDF: lower and upper default to 0 when the <limit> leaves them out.
            lo = 0.0 if j.limit.lower is None else float(j.limit.lower)
            hi = 0.0 if j.limit.upper is None else float(j.limit.upper)
            if not lo <= hi:
                raise ValueError(f"{what}: its lower limit {lo!r} is above its upper limit {hi!r}")
            limits = (lo, hi)
        mimic = None
        if j.mimic is not None:
            mimic = Mimic(
                j.mimic.joint,
                1.0 if j.mimic.multiplier is None else float(j.mimic.multiplier),
                0.0 if j.mimic.offset is None else float(j.mimic.offset),
            )
        origin.flags.writeable = False
        joints.append(Joint(j.name, j.type, j.parent, j.child, origin, axis, limits, mimic))
    return Robot(model.name, [link.name for link in model.links], joints, where)


# ---------------------------------------------------------------------------
# The robot: its tree, its coordinates and its forward kinematics


def _names(names, limit=12):
    s = ", ".join(repr(n) for n in names[:limit])
    return s + (f", ... ({len(names)} in all)" if len(names) > limit else "")


def did_you_mean(name, names):
    close = difflib.get_close_matches(str(name), names, n=3, cutoff=0.5)
    return f"; did you mean {' or '.join(repr(c) for c in close)}?" if close else ""


def _shortest_rotation_from_z(a):
    """The rotation taking z to the unit vector ``a`` by the smallest angle
    (about z × a); a half turn about x for a = −z, where z × a vanishes."""
    z = np.array([0.0, 0.0, 1.0])
    c = float(a @ z)
    w = np.cross(z, a)
    s = float(np.linalg.norm(w))
    if s == 0.0:
        return np.eye(3) if c > 0 else np.diag([1.0, -1.0, -1.0])
    return matrix_from_axis_angle(math.atan2(s, c), w / s)


class Robot:
    """A URDF robot as FrameGraph keeps it: the tree, the order of the
    coordinates of :meth:`FrameGraph.set_joints` and the forward kinematics.

    Attributes (read them through FrameGraph's accessors):
    ``name``; ``links`` (breadth-first from ``root``); ``joints`` (name →
    :class:`Joint`, file order); ``joint_names`` (the joints
    :meth:`FrameGraph.set_joints` sets: movable, not mimic, file order);
    ``slices`` (name → the slice of the array form's last axis).
    """

    def __init__(self, name, link_names, joints, where):
        self.name = name
        seen = set()
        for n in link_names:
            if n in seen:
                raise ValueError(f"{where}: two links are named {n!r}")
            seen.add(n)
        self.joints = {}
        for j in joints:
            if j.name in self.joints:
                raise ValueError(f"{where}: two joints are named {j.name!r}")
            self.joints[j.name] = j
        parent_joint = {}
        for j in joints:
            for end in (j.parent, j.child):
                if end not in seen:
                    raise ValueError(f"{where}: joint {j.name!r} names the link {end!r}, which the URDF does not have")
            if j.parent == j.child:
                raise ValueError(f"{where}: joint {j.name!r} joins the link {j.parent!r} to itself")
            if j.child in parent_joint:
                raise ValueError(
                    f"{where}: the link {j.child!r} is the child of two joints, {parent_joint[j.child].name!r} and "
                    f"{j.name!r}: a URDF robot is a tree"
                )
            parent_joint[j.child] = j
        roots = [n for n in link_names if n not in parent_joint]
        if len(roots) != 1:
            if not roots:
                raise ValueError(f"{where}: every link is some joint's child: the joints form a loop, not a tree")
            raise ValueError(f"{where}: {len(roots)} links are no joint's child ({_names(roots)}): a URDF robot is one tree")
        children = {n: [] for n in link_names}
        for j in joints:  # file order
            children[j.parent].append(j.child)
        order, depth = [roots[0]], {roots[0]: 0}
        for n in order:  # breadth-first: grows while it is walked
            for c in children[n]:
                depth[c] = depth[n] + 1
                order.append(c)
        if len(order) != len(link_names):
            lost = [n for n in link_names if n not in depth]
            raise ValueError(f"{where}: the links {_names(lost)} are not reachable from the root link {roots[0]!r}: "
                             "their joints form a loop")
        self.root = roots[0]
        self.links = order
        self.index = {n: i for i, n in enumerate(order)}
        self.link_joint = [None] + [parent_joint[n] for n in order[1:]]  # the joint above each link
        parent = np.array([-1] + [self.index[parent_joint[n].parent] for n in order[1:]], dtype=np.intp)
        self.depth = [depth[n] for n in order]
        self.parent = parent
        self._check_mimics(where)
        self.joint_names = [j.name for j in joints if j.type != "fixed" and j.mimic is None]
        self.slices, k = {}, 0
        for n in self.joint_names:
            w = _WIDTH[self.joints[n].type]
            self.slices[n] = slice(k, k + w)
            k += w
        self.n_coords = k
        self.origins = np.stack([np.eye(4)] + [j.origin for j in self.link_joint[1:]])
        self.origins.flags.writeable = False
        # Link indices of each joint type (mimic joints move as their own type).
        self.by_type = {t: [i for i in range(1, len(order)) if self.link_joint[i].type == t] for t in JOINT_TYPES}
        self.planar_basis = {
            i: _shortest_rotation_from_z(self.link_joint[i].axis) for i in self.by_type["planar"]
        }
        self._plan()

    def _plan(self):
        """The forward-kinematics plan.  The movable links' edge poses are
        rows of one array ``E``, grouped by joint type and in link order
        within a type (``type_rows[t]``, a slice), so each type is built in
        place.  Each depth level is split into runs of consecutive links of
        one joint type; a run's children are then consecutive rows of the
        result ``X`` and of ``E`` (or constant origins, for fixed joints),
        and its parents a slice where they are one link or consecutive ones,
        so that most runs are one gufunc call on views, with no copy."""
        n = len(self.links)
        self.erow, self.type_rows, k = {}, {}, 0
        for t in JOINT_TYPES[1:]:
            start = k
            for i in self.by_type[t]:
                self.erow[i] = k
                k += 1
            self.type_rows[t] = slice(start, k)
        self.n_movable = k
        runs, lo = [], 1
        while lo < n:
            hi = lo + 1
            kind = self.link_joint[lo].type
            while (hi < n and self.depth[hi] == self.depth[lo] and self.link_joint[hi].type == kind
                   and (kind == "fixed" or self.erow[hi] == self.erow[hi - 1] + 1)):
                hi += 1
            par = self.parent[lo:hi]
            if (par == par[0]).all():
                par = slice(int(par[0]), int(par[0]) + 1)  # one parent: broadcast over the run
            elif (np.diff(par) == 1).all():
                par = slice(int(par[0]), int(par[-1]) + 1)
            src = None if kind == "fixed" else slice(self.erow[lo], self.erow[hi - 1] + 1)
            runs.append((lo, hi, par, src))
            lo = hi
        self.runs = runs

    def _check_mimics(self, where):
        """Mimics name a movable joint, move as a scalar joint, and form no
        cycle; ``mimic_order`` lists them drivers first."""
        for j in self.joints.values():
            m = j.mimic
            if m is None or j.type == "fixed":  # a fixed joint does not move, whatever it would mimic
                continue
            if j.type not in _SCALAR:
                raise ValueError(f"{where}: joint {j.name!r} is {j.type} and has a <mimic>; only revolute, continuous "
                                 "and prismatic joints can mimic")
            if not (math.isfinite(m.multiplier) and math.isfinite(m.offset)):
                raise ValueError(f"{where}: joint {j.name!r}: the <mimic> multiplier and offset must be finite")
            d = self.joints.get(m.joint)
            if d is None:
                raise ValueError(f"{where}: joint {j.name!r} mimics {m.joint!r}, which the URDF does not have"
                                 f"{did_you_mean(m.joint, list(self.joints))}")
            if d.type not in _SCALAR:
                raise ValueError(f"{where}: joint {j.name!r} mimics {m.joint!r}, a {d.type} joint; a mimic follows a "
                                 "revolute, continuous or prismatic joint")
        order, state = [], {}

        def visit(name, chain):
            if state.get(name) == "done":
                return
            if state.get(name) == "open":
                raise ValueError(f"{where}: the mimic joints {' -> '.join(map(repr, chain + [name]))} form a cycle")
            state[name] = "open"
            m = self.joints[name].mimic
            if m is not None and self.joints[name].type != "fixed":
                visit(m.joint, chain + [name])
                order.append(name)
            state[name] = "done"

        for n, j in self.joints.items():
            if j.mimic is not None and j.type != "fixed":
                visit(n, [])
        self.mimic_order = order

    # -- values -----------------------------------------------------------------

    def home(self, name):
        """The value of an unset joint: 0 (in the joint's limits if 0 is not)."""
        j = self.joints[name]
        if j.type == "floating":
            return np.eye(4)
        if j.type == "planar":
            return np.zeros(3)
        if j.limits is not None:
            return float(np.clip(0.0, *j.limits))
        return 0.0

    def _floating(self, name, v):
        """A floating joint's value as matrices (..., 4, 4)."""
        j = self.joints[name]
        where = f"set_joints: floating joint {name!r}"
        _numpy_only(v, where)
        if type(v) is Pose:
            if v.frames != (None, None) and v.frames != (j.parent, j.child):
                raise ValueError(f"{where}: the Pose has frames {v.frames}, not ({j.parent!r}, {j.child!r}) or unknown")
            return np.asarray(v.as_matrix(), dtype=np.float64)
        a = _floats(v, where)
        if a.shape[-1:] == (7,):
            try:
                return transform_from_pq(a)
            except ValueError as err:
                raise ValueError(f"{where}: {err}") from None
        if a.shape[-2:] == (4, 4):
            _finite(a, where)
            try:
                return np.asarray(Pose.from_matrix(a).as_matrix())
            except ValueError as err:
                raise ValueError(f"{where}: {err}") from None
        raise ValueError(f"{where} takes a Pose, matrices (..., 4, 4) or position-quaternion 7-vectors (..., 7) "
                         f"(x, y, z, w, qx, qy, qz); got shape {a.shape}")

    def read_values(self, values):
        """``{name: array}`` in the user's unit (floating: matrices), and the batch shape."""
        got = {}
        if isinstance(values, dict):
            for name, v in values.items():
                j = self.joints.get(name) if isinstance(name, str) else None
                if j is None:
                    raise ValueError(f"set_joints: the robot has no joint {name!r}{did_you_mean(name, list(self.joints))}"
                                     f" (its joints: graph.joint_names)")
                if j.type == "fixed":
                    raise ValueError(f"set_joints: joint {name!r} is fixed: it takes no value")
                if j.mimic is not None:
                    raise ValueError(f"set_joints: joint {name!r} mimics {j.mimic.joint!r} (value = "
                                     f"{j.mimic.multiplier!r} · q + {j.mimic.offset!r}): set {j.mimic.joint!r} instead")
                if j.type == "floating":
                    got[name] = self._floating(name, v)
                    continue
                a = _floats(v, f"set_joints: joint {name!r}")
                if j.type == "planar" and a.shape[-1:] != (3,):
                    raise ValueError(f"set_joints: planar joint {name!r} takes (..., 3) values (x, y, θ); got shape "
                                     f"{a.shape}")
                got[name] = a
        else:
            if type(values) is Pose or values is None:
                raise TypeError(f"set_joints takes a dict {{joint name: value}} or an array (..., {self.n_coords}); "
                                f"got {type(values).__name__}")
            a = _floats(values, "set_joints")
            if a.ndim == 0 or a.shape[-1] != self.n_coords:
                raise ValueError(
                    f"set_joints: an array of joint values must have shape (..., {self.n_coords}), one column per "
                    f"coordinate of graph.joint_names ({_names(self.joint_names, 6)}); got shape {a.shape}"
                )
            for name in self.joint_names:
                col = a[..., self.slices[name]]
                if self.joints[name].type == "floating":
                    got[name] = self._floating(name, col)
                else:
                    got[name] = col if col.shape[-1] != 1 or self.joints[name].type == "planar" else col[..., 0]
        core = {n: (2 if self.joints[n].type == "floating" else 1 if self.joints[n].type == "planar" else 0) for n in got}
        shapes = {n: a.shape[: a.ndim - core[n]] for n, a in got.items()}
        try:
            shape = np.broadcast_shapes(*shapes.values()) if shapes else ()
        except ValueError:
            listed = ", ".join(f"{n!r}: {s}" for n, s in shapes.items())
            raise ValueError(f"set_joints: the batch shapes of the joint values do not broadcast ({listed})") from None
        for n, a in got.items():
            _finite(a, f"set_joints: joint {n!r}")
        return got, shape

    def check_limits(self, got, limits, degrees):
        if limits not in _LIMITS:
            raise ValueError(f"set_joints: limits must be one of {', '.join(map(repr, _LIMITS))}; got {limits!r}")
        if limits == "ignore":
            return got
        out = dict(got)
        for n, a in got.items():
            j = self.joints[n]
            if j.limits is None:
                continue
            lo, hi = j.limits
            unit = "m"
            if j.type in _ANGULAR:
                unit = "rad"
                if degrees:
                    lo, hi, unit = math.degrees(lo), math.degrees(hi), "°"
            if limits == "clip":
                out[n] = np.clip(a, lo, hi)
                continue
            bad = (a < lo) | (a > hi)
            if bad.any():
                k = tuple(int(i) for i in np.unravel_index(int(np.argmax(bad)), a.shape)) if a.ndim else ()
                raise JointLimitError(n, float(a[k]), lo, hi, unit, k)
        return out

    def scalar_values(self, got, shape, degrees):
        """The value of every scalar joint (mimic ones included), broadcast
        to ``shape``, in radians or metres — or, with ``degrees``, the
        angles in degrees (so that 90° stays exact)."""
        q = {}
        for n, j in self.joints.items():
            if j.type in _SCALAR and j.mimic is None:
                q[n] = np.broadcast_to(np.asarray(got[n] if n in got else self.home(n), dtype=np.float64), shape)
        for n in self.mimic_order:
            j = self.joints[n]
            d = self.joints[j.mimic.joint]
            qd = q[d.name]
            if degrees and d.type in _ANGULAR:
                qd = np.radians(qd)
            v = j.mimic.multiplier * qd + j.mimic.offset  # in the joint's own unit, as URDF writes it
            q[n] = np.degrees(v) if degrees and j.type in _ANGULAR else v
        return q

    # -- forward kinematics -----------------------------------------------------

    def edges(self, values, *, limits="raise", degrees=False):
        """The movable links' edge poses ᵖᵃʳᵉⁿᵗT_link = T_origin · T_joint(q),
        one read-only array (n_movable, *batch, 4, 4) in the rows of
        :meth:`_plan`, and the batch shape."""
        got, shape = self.read_values(values)
        got = self.check_limits(got, limits, degrees)
        q = self.scalar_values(got, shape, degrees)
        E = np.empty((self.n_movable, *shape, 4, 4))
        bcast = (slice(None),) + (None,) * len(shape)  # (k, 1, ..., 1, ...): per joint, constant over the batch

        def parts(t):
            idx = self.by_type[t]
            rows = E[self.type_rows[t]]  # a view
            return idx, rows, self.origins[idx, :3, :3][bcast], self.origins[idx, :3, 3][bcast]

        def stacked(idx):
            return np.stack([q[self.link_joint[i].name] for i in idx])

        def axes(idx):
            return np.stack([self.link_joint[i].axis for i in idx])[bcast]

        # Each type's rows are written whole by transform_from's gufunc (R, p)
        # -> [[R, p], [0, 0, 0, 1]], from contiguous operands: NumPy's strided
        # copies into 3×3 blocks of 4×4 matrices cost twice the maths.  Its
        # rotation check (at √eps) passes for these products of rotations.
        for t in ("revolute", "continuous"):  # [R_o R(θ, a), p_o]
            idx, rows, R_o, p_o = parts(t)
            if idx:
                R = _MMUL(R_o, matrix_from_axis_angle(stacked(idx), axes(idx), degrees=degrees))
                _TFROM(R, p_o, _ROT_TOL, out=rows)
        idx, rows, R_o, p_o = parts("prismatic")  # [R_o, p_o + R_o (d a)]
        if idx:
            _TFROM(R_o, matrix_apply(R_o, stacked(idx)[..., None] * axes(idx)) + p_o, _ROT_TOL, out=rows)
        idx, rows, R_o, p_o = parts("planar")  # [R_o R(θ, a), p_o + R_o (x u + y v)]
        if idx:
            v = np.stack([np.broadcast_to(got.get(self.link_joint[i].name, self.home(self.link_joint[i].name)),
                                          (*shape, 3)) for i in idx])
            B = np.stack([self.planar_basis[i] for i in idx])[bcast]  # columns u, v, a
            R = _MMUL(R_o, matrix_from_axis_angle(v[..., 2], axes(idx), degrees=degrees))
            t = v[..., 0, None] * B[..., :, 0] + v[..., 1, None] * B[..., :, 1]
            _TFROM(R, matrix_apply(R_o, t) + p_o, _ROT_TOL, out=rows)
        idx = self.by_type["floating"]  # T_o · T
        if idx:
            M = np.stack([np.broadcast_to(got.get(self.link_joint[i].name, np.eye(4)), (*shape, 4, 4)) for i in idx])
            _TMUL(self.origins[idx][bcast], M, out=E[self.type_rows["floating"]])
        E.flags.writeable = False
        used = {}  # the values the edges were built from (read-only broadcast views)
        for n in self.joint_names:
            t = self.joints[n].type
            if t in _SCALAR:
                used[n] = q[n]
            else:
                core = (4, 4) if t == "floating" else (3,)
                used[n] = np.broadcast_to(got.get(n, self.home(n)), (*shape, *core))
        return E, shape, used

    def edge_matrix(self, E, i):
        """Link ``i``'s edge pose from ``E`` (its origin, for a fixed joint)."""
        j = self.link_joint[i]
        return self.origins[i] if j.type == "fixed" else E[self.erow[i]]

    def forward(self, E, fixed=None):
        """ʳᵒᵒᵗT_link of every link (n_links, *batch, 4, 4), read-only, from
        the movable edge poses ``E``: one batched product per run of
        :meth:`_plan` (a depth level, or part of one), into views of the
        result.  ``fixed`` ({link index: (..., 4, 4)}) replaces fixed joints'
        origins (edges the user set by hand)."""
        shape = E.shape[1:-2]
        X = np.empty((len(self.links), *shape, 4, 4))
        X[0] = np.eye(4)
        const = (slice(None),) + (None,) * len(shape)
        for lo, hi, par, src in self.runs:
            if src is not None:
                edge = E[src]
            elif fixed:
                edge = np.stack([np.broadcast_to(fixed[i], (*shape, 4, 4)) for i in range(lo, hi)])
            else:
                edge = self.origins[lo:hi][const]
            _TMUL(X[par], edge, out=X[lo:hi])
        X.flags.writeable = False
        return X


def _numpy_only(v, where):
    """Forward kinematics runs on NumPy: another library's array is refused
    by name rather than converted (a torch tensor's gradient, a JAX tracer
    or a Dask graph would be lost without a word)."""
    data = v._data if type(v) is Pose else v
    if _policy.is_foreign(data) or _policy.is_dask(data):
        raise TypeError(
            f"{where}: joint values must be NumPy arrays or numbers (a robot's forward kinematics runs on NumPy); "
            f"got {type(data).__module__}.{type(data).__name__}: pass numpy.asarray(value)"
        )


def _floats(v, where):
    if type(v) is Pose:
        raise TypeError(f"{where}: a Pose is the value of a floating joint only")
    _numpy_only(v, where)
    try:
        a = np.asarray(v)
    except Exception as err:
        raise TypeError(f"{where}: the value is not an array of numbers: {err}") from None
    if a.dtype.kind == "b" or a.dtype.kind not in "iuf":
        raise TypeError(f"{where}: the value must be real numbers; got {a.dtype} ({type(v).__name__})")
    return a.astype(np.float64, copy=False)


def _finite(a, where):
    bad = ~np.isfinite(a)
    if bad.any():
        k = tuple(int(i) for i in np.unravel_index(int(np.argmax(bad)), a.shape)) if a.ndim else ()
        raise ValueError(f"{where} is {float(a[k])!r}" + (f" at index {k}" if a.ndim else "") + ": values must be finite")


# ---------------------------------------------------------------------------
# The state a FrameGraph keeps for its robot


class RobotState:
    """A FrameGraph's robot and the forward kinematics of its last
    configuration: the edge poses set_joints put in the graph (kept to tell
    whether the graph's edges are still those) and the link poses."""

    def __init__(self, robot):
        self.robot = robot
        self.edge_poses = None  # link index -> the Pose object of its edge in the graph
        self.X = None  # (n_links, *batch, 4, 4) root poses, read-only
        self.values = None  # {joint name: value used}, set_joints' joints, after limits

    def install(self, graph, E, movable_only, values, times=None):
        """Put the edges ``E`` into ``graph`` (the movable joints' only, if
        ``movable_only``) and keep the forward kinematics."""
        robot = self.robot
        poses = list(self.edge_poses) if self.edge_poses is not None else [None] * len(robot.links)
        items = []
        for i in range(1, len(robot.links)):
            j = robot.link_joint[i]
            if movable_only and j.type == "fixed":
                continue
            T = Pose._new(robot.edge_matrix(E, i), (j.parent, j.child))
            items.append((j.parent, j.child, T))
            poses[i] = T
        # all the joint edges under one hold of the graph's lock: a lookup in
        # another thread sees the old configuration or the new one
        graph.set_transforms(items, times)
        X = robot.forward(E)
        self.edge_poses, self.X, self.values = poses, X, values

    def current(self, graph, error):
        """The root poses of every link for the edges the graph has now: the
        kept ones if every joint edge is still the pose set_joints put
        there, else computed again from the graph's edges."""
        robot = self.robot
        stale = []
        mats = [np.eye(4)]
        for i in range(1, len(robot.links)):
            j = robot.link_joint[i]
            T = _edge(graph, j, error)
            if self.edge_poses is None or T is not self.edge_poses[i]:
                stale.append(i)
            mats.append(T)
        if not stale:
            return self.X
        arrays = [None] + [np.asarray(T.as_matrix(), dtype=np.float64) for T in mats[1:]]
        try:
            shape = np.broadcast_shapes(*(a.shape[:-2] for a in arrays[1:]))
        except ValueError:
            raise ValueError(
                "link_poses: the batch shapes of the joint edges do not broadcast (an edge was replaced by "
                f"set_transform with another batch shape, e.g. joint {robot.link_joint[stale[0]].name!r})"
            ) from None
        # the graph's edges, fixed ones included, as the movable rows of E and
        # the origins (a copy of the robot, whose fixed edges are these)
        E = np.empty((robot.n_movable, *shape, 4, 4))
        fixed = {}
        for i in range(1, len(robot.links)):
            if robot.link_joint[i].type == "fixed":
                fixed[i] = arrays[i]
            else:
                E[robot.erow[i]] = arrays[i]
        return robot.forward(E, fixed=fixed)


def _edge(graph, j, error):
    """The graph's pose ᵖᵃʳᵉⁿᵗT_child for joint ``j`` (whichever way the
    edge is stored now); ``error`` the graph's error class (FrameGraphError,
    a ValueError: this module sits below frame_graph and does not import it)."""
    try:
        return graph.edge(j.parent, j.child)
    except error:
        pass
    try:
        return graph.edge(j.child, j.parent).inv()
    except error:
        raise error(
            f"the edge of joint {j.name!r} ({j.parent!r} -> {j.child!r}) was removed from the graph; "
            "set_transform puts one back"
        ) from None


def relative(X, robot, root, error):
    """Link poses relative to ``root`` (a link): ʳᵒᵒᵗT_link from the root
    link's ones, one batched product."""
    if root is None or root == robot.root:
        return X
    i = robot.index.get(root) if isinstance(root, str) else None
    if i is None:
        raise error(f"link_poses: the robot has no link {root!r}{did_you_mean(root, robot.links)}")
    out = _TMUL(transform_inv(X[i])[None], X)
    out.flags.writeable = False
    return out
