"""The coverage table: every public function and object method × every backend.

Each case is called on valid inputs made on the backend (``Backend.asarray``
of NumPy samples) and on the same inputs as NumPy arrays of the same
precision.  A case passes on a backend when every array it returns is the
backend's own array type, of the dtype NumPy returns (float at the input's
precision, bool, int8 statuses) and on the input's device (no silent
conversion to NumPy), and agrees with NumPy within ``K_EPS`` eps.

The table with the measured errors is docs/backends.md, between its markers;
``RIGIDKIT_WRITE_TABLES=1 python -m pytest tests/test_coverage.py`` rewrites it,
and ``test_committed_table_is_measured`` fails when the committed status
columns differ from what this run measures (the errors are shown, not
compared: they may move by an eps between machines).

A case that cannot pass on a backend would be listed in ``XFAIL`` below
with its reason (strict: a fix makes the case pass, the xfail then fails and
must be removed).  The table is empty: every case passes on every backend.
"""

from __future__ import annotations

import functools
import inspect
import os
import pathlib
import re
from dataclasses import dataclass
from typing import Callable

import numpy as np
import pytest

import rigidkit as rk
from backends import BY_NAME, CPU_BACKENDS, Backend
from rigidkit import FrameGraph, Point, Pose, Rotation, Vector
from test_backends import PUBLIC, Public, _public_sample, _seed

# The error budget, in eps of the backend's dtype, of each element relative
# to max(1, its 2-norm) (the norm over the core axes: a quaternion, a matrix,
# a vector; 1 for a unit-scale output, so angles and unit quaternions get an
# absolute budget).  Both sides run the same formulas on the same rounded
# inputs (the _xp code against the gufuncs, or the gufuncs on both for Dask),
# each within about 2 eps of the exact value: the parity budget of
# tests/test_backends.py (BUDGET_EPS = 4).  An object method is one or two
# functional calls on both sides (a composition then a canonicalisation; an
# average of n = 7 quaternions), within 2 eps per step of the same formulas:
# 4 eps as well (the table shows what was measured).
K_EPS = 4

DOC = pathlib.Path(__file__).resolve().parents[1] / "docs" / "backends.md"
BEGIN, END = "<!-- BEGIN generated:coverage -->", "<!-- END generated:coverage -->"


# --------------------------------------------------------------------------
# The cases.  A case is a callable ``run(w, dt)``: ``w`` turns a NumPy array
# into the backend's array (floats at the backend's precision), ``dt`` is the
# backend's float dtype object (for the dtype= arguments).  It is run once
# with a NumPy ``w`` (the reference) and once with the backend's.
# --------------------------------------------------------------------------


@dataclass(frozen=True)
class Case:
    name: str  # "rk.quat_mul", "Rotation.as_matrix(degrees=True)", ...
    run: Callable
    core: int = 1  # core rank of a plain array result (Rotation, Pose, Vector, Point know theirs)

    @property
    def takes_no_array(self):
        """A dtype= case: its only input is the backend's dtype object."""
        return self.name.endswith("(dtype=)")

    def __str__(self):
        return self.name


def _sample_args(kinds, name, fix=None):
    """The samples of test_backends' public-function cases: batch (7,), in float64."""
    rng = np.random.default_rng(_seed("coverage", name))
    args = [_public_sample(k, rng, (7,), np.float64) for k in kinds]
    if fix:
        args = fix(args)
    return args


def _function_case(p: Public):
    fix = None
    if p.name == "project_to_rotation":
        fix = lambda a: [a[0] + 3 * np.eye(3)]  # noqa: E731 (well away from rank-deficient, as in test_backends)
    args = _sample_args(p.kinds, p.name, fix)
    return Case(f"rk.{p.name}", lambda w, dt: p.func(*(w(a) for a in args)), 0 if p.is_bool else p.out_core)


def _rng(name):
    return np.random.default_rng(_seed("coverage-objects", name))


def _quats(name, n=7):
    return _rng(name).normal(size=(n, 4))


def _clustered_quats(name, n=7):
    """Rotations within 0.6 rad of one another, for the means.  The mean is
    the polar factor of M = Σ wᵢRᵢ, whose perturbation is bounded by
    2‖δM‖/(σ₂ + sign(det M)·σ₃) (R.-C. Li, "New perturbation bounds for the
    unitary polar factor", SIAM J. Matrix Anal. Appl. 16, 1995): a spread
    sample (random quaternions: Σwᵢ/(σ₂ ± σ₃) = 3.5 to 14) multiplies the
    parity budget by that condition number; a clustered one (about 1.1)
    keeps the budget of a well-conditioned function."""
    r = _rng(name)
    base = rk.quat_from_rotvec(r.normal(size=3))
    return rk.quat_mul(base, rk.quat_from_rotvec(r.uniform(-0.2, 0.2, (n, 3))))


# The public functions that are not rows of the registry (test_backends' PUBLIC
# has the registry's, and PUBLIC_OTHER's five).
def _extra_functions():
    r = _rng("extra")
    M = rk.matrix_from_quat(r.normal(size=(7, 4))) * r.uniform(0.5, 2, (7, 3, 1))
    T0 = rk.transform_from(rk.matrix_from_quat(r.normal(size=(7, 4))), r.normal(size=(7, 3)))
    T1 = rk.transform_from(rk.matrix_from_quat(r.normal(size=(7, 4))), r.normal(size=(7, 3)))
    q = r.normal(size=(7, 4))
    qc = _clustered_quats("extra-mean")
    R = rk.matrix_from_quat(q)
    t = r.uniform(0, 1, 7)
    times = np.arange(7.0)
    ang = r.uniform(-3, 3, (7, 3))
    G = rk.quat_group("O")
    pq = np.concatenate([r.normal(size=(7, 3)), q], axis=-1)
    dq = np.concatenate([q, r.normal(size=(7, 4))], axis=-1)
    return [
        Case("rk.numerical_rank", lambda w, dt: rk.numerical_rank(w(M)), 0),
        Case("rk.orthonormality", lambda w, dt: rk.orthonormality(w(R)), 0),
        Case("rk.quat_norm", lambda w, dt: rk.quat_norm(w(q)), 0),
        Case("rk.quat_mean", lambda w, dt: rk.quat_mean(w(qc)), 1),
        Case("rk.quat_interpolate", lambda w, dt: rk.quat_interpolate(w(times), w(q), w(6 * t)), 1),
        Case("rk.quat_identity(dtype=)", lambda w, dt: rk.quat_identity((7,), dt), 1),
        Case("rk.transform_interp", lambda w, dt: rk.transform_interp(w(T0), w(T1), w(t)), 2),
        # issue 14 (align): a whole-set reduction, as quat_mean
        Case("rk.align_vectors", lambda w, dt: rk.align_vectors(w(R[0]), w(R[1])).quat, 1),
        # Davenport angles (axes a NumPy constant of the call; λ = −π/4, the proper form)
        Case("rk.matrix_from_davenport", lambda w, dt: rk.matrix_from_davenport(w(ang), DAV, "intrinsic"), 2),
        Case("rk.quat_from_davenport", lambda w, dt: rk.quat_from_davenport(w(ang), DAV, "extrinsic"), 1),
        Case("rk.davenport_from_matrix", lambda w, dt: rk.davenport_from_matrix(w(R), DAV, "intrinsic"), 1),
        Case("rk.davenport_from_quat", lambda w, dt: rk.davenport_from_quat(w(q), DAV_TB, "extrinsic"), 1),
        Case("rk.davenport_from_quat(degrees=True)", lambda w, dt: rk.davenport_from_quat(w(q), DAV, "intrinsic", degrees=True), 1),
        Case("rk.davenport_solutions", lambda w, dt: tuple(rk.davenport_solutions(w(R), DAV_TB, "intrinsic")), 0),
        # issue 14 (groups): the finite groups, the reduction (a whole-set
        # search), and the 7-vector and dual-quaternion forms of transforms
        Case("rk.quat_group(dtype=)", lambda w, dt: rk.quat_group("O", dtype=dt), 1),
        Case("rk.quat_reduce", lambda w, dt: tuple(rk.quat_reduce(w(q), left=w(G), right=w(G[:5]))), 1),
        Case("rk.transform_from_pq", lambda w, dt: rk.transform_from_pq(w(pq)), 2),
        Case("rk.pq_from_transform", lambda w, dt: rk.pq_from_transform(w(T0), scalar_first=False), 1),
        Case("rk.transform_from_dual_quat", lambda w, dt: rk.transform_from_dual_quat(w(dq)), 2),
        Case("rk.dual_quat_from_transform", lambda w, dt: rk.dual_quat_from_transform(w(T0)), 1),
    ]


# Davenport axes: a1 ⟂ a2, a3 at λ = −π/4 from a1 (the proper form), and
# tilted axes at λ = 1.2 (the Tait–Bryan form).
DAV = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [np.sqrt(0.5), 0.0, np.sqrt(0.5)]])
DAV_TB = np.array([[0.0, 0.6, 0.8], [1.0, 0.0, 0.0], [0.0, 0.6 * np.cos(1.2) - 0.8 * np.sin(1.2), 0.8 * np.cos(1.2) + 0.6 * np.sin(1.2)]])


# Public names of __all__ that take no array and return none: nothing to cover.
NOT_ARRAY_FUNCTIONS = {
    "chain_cost": "counts operations of a chain (integers in, integers out)",
    "rotation_tolerance": "a dtype in, a Python float out (its dtype argument is checked in XFAIL's dtype= cases)",
}


def _object_cases():
    q, q2 = _quats("q"), _quats("q2")
    qc = _clustered_quats("mean")
    r = _rng("obj")
    R = rk.matrix_from_quat(r.normal(size=(7, 4)))
    ang, ax = r.uniform(-3, 3, 7), r.normal(size=(7, 3))
    rv = r.normal(size=(7, 3))
    eul = r.uniform(-1.5, 1.5, (7, 3))
    v, v2, p = r.normal(size=(7, 3)), r.normal(size=(7, 3)), r.normal(size=(7, 3))
    t = r.uniform(0, 1, 7)
    wts = r.uniform(0.5, 2, 7)
    xi = r.normal(size=(7, 6))
    T = rk.transform_from(R, p)
    times = np.array([0.0, 1.0, 2.0, 3.0])
    key_q = r.normal(size=(4, 4))
    # issue 14 (mrp), drawn last so that the samples above stay as they were
    mrp = r.normal(size=(7, 3))  # both sets (|p| > 1: the shadow set)
    pw = r.uniform(-2.5, 2.5, 7)
    ROT = lambda w, name="q": Rotation.from_quat_wxyz(w(q if name == "q" else q2))  # noqa: E731
    POSE = lambda w, name="a": Pose(ROT(w, "q" if name == "a" else "q2"), w(p if name == "a" else v2))  # noqa: E731

    def graph(w):
        g = FrameGraph()
        g.add(Pose(ROT(w)[0], w(p[0]), frames=("world", "base")))
        g.add(Pose(ROT(w, "q2")[0], w(v2[0]), frames=("base", "tool")))
        return g

    def graph_set(w):
        g = graph(w)
        g.set_transform("world", "base", Pose(ROT(w, "q2")[1], w(v[1])))
        return g.get("world", "tool")

    def graph_set_many(w):
        g = graph(w)
        g.set_transforms([("world", "base", Pose(ROT(w, "q2")[1], w(v[1]))), ("base", "tool", Pose(ROT(w)[2], w(p[2])))])
        return g.get("world", "tool")

    # A two-joint arm (revolute about z, then prismatic along x), its joint
    # values in the backend's arrays (the URDF itself is text).
    arm = (
        '<robot name="arm"><link name="base"/><link name="l1"/><link name="l2"/>'
        '<joint name="j1" type="continuous"><parent link="base"/><child link="l1"/>'
        '<origin xyz="0 0 0.5" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/></joint>'
        '<joint name="j2" type="prismatic"><parent link="l1"/><child link="l2"/><axis xyz="1 0 0"/>'
        '<limit lower="-10" upper="10" effort="1" velocity="1"/></joint></robot>'
    )

    def robot(w):
        g = FrameGraph.from_urdf(arm)
        g.set_joints({"j1": w(ang), "j2": w(t)})
        return g

    cases = [
        # Rotation: constructors
        Case("Rotation.from_quat_wxyz", lambda w, dt: Rotation.from_quat_wxyz(w(q))),
        Case("Rotation.from_quat_xyzw", lambda w, dt: Rotation.from_quat_xyzw(w(q))),
        Case("Rotation.from_matrix", lambda w, dt: Rotation.from_matrix(w(R))),
        Case("Rotation.from_axis_angle", lambda w, dt: Rotation.from_axis_angle(w(ang), w(ax))),
        Case("Rotation.from_axis_angle(degrees=True)", lambda w, dt: Rotation.from_axis_angle(w(ang * 60), w(ax), degrees=True)),
        Case("Rotation.from_rotvec", lambda w, dt: Rotation.from_rotvec(w(rv))),
        Case("Rotation.from_rotvec(degrees=True)", lambda w, dt: Rotation.from_rotvec(w(rv * 60), degrees=True)),
        Case("Rotation.from_euler", lambda w, dt: Rotation.from_euler(w(eul), "ZYX")),
        Case("Rotation.from_euler(degrees=True)", lambda w, dt: Rotation.from_euler(w(eul * 60), "xyz", degrees=True)),
        Case("Rotation.from_mrp", lambda w, dt: Rotation.from_mrp(w(mrp))),
        Case("Rotation.from_davenport", lambda w, dt: Rotation.from_davenport(w(eul), DAV, "intrinsic")),
        Case("Rotation.identity(dtype=)", lambda w, dt: Rotation.identity((7,), dtype=dt)),
        Case("Rotation.random(dtype=)", lambda w, dt: Rotation.random((7,), 5, dtype=dt)),
        Case("Rotation.create_group(dtype=)", lambda w, dt: Rotation.create_group("D3", "x", dtype=dt)),
        Case("Rotation.concatenate", lambda w, dt: Rotation.concatenate([ROT(w), ROT(w, "q2")])),
        # Rotation: readers
        Case("Rotation.as_quat_wxyz", lambda w, dt: ROT(w).as_quat_wxyz()),
        Case("Rotation.as_quat_xyzw", lambda w, dt: ROT(w).as_quat_xyzw()),
        Case("Rotation.as_matrix", lambda w, dt: ROT(w).as_matrix(), 2),
        Case("Rotation.as_axis_angle", lambda w, dt: tuple(ROT(w).as_axis_angle()), 0),
        Case("Rotation.as_axis_angle(degrees=True)", lambda w, dt: tuple(ROT(w).as_axis_angle(degrees=True)), 0),
        Case("Rotation.as_rotvec", lambda w, dt: ROT(w).as_rotvec()),
        Case("Rotation.as_rotvec(degrees=True)", lambda w, dt: ROT(w).as_rotvec(degrees=True)),
        Case("Rotation.as_euler", lambda w, dt: ROT(w).as_euler("ZYX")),
        Case("Rotation.as_euler(degrees=True)", lambda w, dt: ROT(w).as_euler("zxz", degrees=True)),
        Case("Rotation.as_mrp", lambda w, dt: ROT(w).as_mrp()),
        Case("Rotation.as_davenport", lambda w, dt: ROT(w).as_davenport(DAV_TB, "extrinsic")),
        Case("Rotation.magnitude", lambda w, dt: ROT(w).magnitude(), 0),
        Case("Rotation.magnitude(degrees=True)", lambda w, dt: ROT(w).magnitude(degrees=True), 0),
        # Rotation: operations
        Case("Rotation.inv", lambda w, dt: ROT(w).inv()),
        Case("Rotation @ Rotation", lambda w, dt: ROT(w) @ ROT(w, "q2")),
        Case("Rotation @ Vector", lambda w, dt: ROT(w) @ Vector(w(v))),
        Case("Rotation @ array", lambda w, dt: ROT(w) @ w(v)),
        Case("Rotation.angle_between", lambda w, dt: ROT(w).angle_between(ROT(w, "q2")), 0),
        Case("Rotation.angle_between(degrees=True)", lambda w, dt: ROT(w).angle_between(ROT(w, "q2"), degrees=True), 0),
        Case("Rotation.isclose", lambda w, dt: ROT(w).isclose(ROT(w, "q2")), 0),
        Case("Rotation.allclose", lambda w, dt: ROT(w).allclose(ROT(w))),
        Case("Rotation.mean", lambda w, dt: Rotation.from_quat_wxyz(w(qc)).mean()),
        Case("Rotation.mean(weights)", lambda w, dt: Rotation.from_quat_wxyz(w(qc)).mean(w(wts))),
        Case("Rotation.slerp", lambda w, dt: ROT(w).slerp(ROT(w, "q2"), w(t))),
        Case("Rotation ** scalar", lambda w, dt: ROT(w) ** 0.7),
        Case("Rotation ** array", lambda w, dt: ROT(w) ** w(pw)),
        Case("Rotation.interpolate", lambda w, dt: Rotation.from_quat_wxyz(w(key_q)).interpolate(w(times), w(t * 3))),
        Case("Rotation.reduce", lambda w, dt: ROT(w).reduce(Rotation.from_quat_wxyz(w(key_q)), ROT(w, "q2")[:3], True)),
        # Rotation: batch behaviour
        Case("Rotation[index]", lambda w, dt: ROT(w)[1:5]),
        Case("iter(Rotation)", lambda w, dt: list(ROT(w))),
        Case("Rotation.reshape", lambda w, dt: Rotation.from_quat_wxyz(w(_quats("q", 6))).reshape(2, 3)),
        # Pose
        Case("Pose(Rotation, translation)", lambda w, dt: POSE(w)),
        Case("Pose(Rotation, Vector)", lambda w, dt: Pose(ROT(w), Vector(w(p)))),
        Case("Pose.from_matrix", lambda w, dt: Pose.from_matrix(w(T))),
        Case("Pose.from_components", lambda w, dt: Pose.from_components(w(p), ROT(w))),
        Case("Pose.from_pq", lambda w, dt: Pose.from_pq(w(np.concatenate([p, q], -1)), scalar_first=False)),
        Case("Pose.from_dual_quat", lambda w, dt: Pose.from_dual_quat(w(np.concatenate([q, q2], -1)))),
        Case("Pose.as_pq", lambda w, dt: POSE(w).as_pq()),
        Case("Pose.as_dual_quat", lambda w, dt: POSE(w).as_dual_quat(scalar_first=False)),
        Case("Pose.identity(dtype=)", lambda w, dt: Pose.identity((7,), dtype=dt)),
        Case("Pose.random(dtype=)", lambda w, dt: Pose.random((7,), 5, dtype=dt)),
        Case("Pose.exp", lambda w, dt: Pose.exp(w(xi))),
        Case("Pose.concatenate", lambda w, dt: Pose.concatenate([POSE(w), POSE(w, "b")])),
        Case("Pose.as_matrix", lambda w, dt: POSE(w).as_matrix(), 2),
        Case("Pose.rotation", lambda w, dt: POSE(w).rotation),
        Case("Pose.translation", lambda w, dt: POSE(w).translation),
        Case("Pose.log", lambda w, dt: POSE(w).log()),
        Case("Pose.inv", lambda w, dt: POSE(w).inv()),
        Case("Pose @ Pose", lambda w, dt: POSE(w) @ POSE(w, "b")),
        Case("Pose @ Point", lambda w, dt: POSE(w) @ Point(w(v))),
        Case("Pose @ Vector", lambda w, dt: POSE(w) @ Vector(w(v))),
        Case("Pose @ array", lambda w, dt: POSE(w) @ w(v)),
        Case("Pose.interp", lambda w, dt: POSE(w).interp(POSE(w, "b"), w(t))),
        Case("Pose.difference", lambda w, dt: tuple(POSE(w).difference(POSE(w, "b"))), 0),
        Case("Pose.difference(degrees=True)", lambda w, dt: tuple(POSE(w).difference(POSE(w, "b"), degrees=True)), 0),
        Case("Pose.isclose", lambda w, dt: POSE(w).isclose(POSE(w, "b")), 0),
        Case("Pose.allclose", lambda w, dt: POSE(w).allclose(POSE(w))),
        Case("Pose[index]", lambda w, dt: POSE(w)[2]),
        Case("Pose.reshape", lambda w, dt: Pose(Rotation.from_quat_wxyz(w(q[:6])), w(p[:6])).reshape(3, 2)),
        # Vector and Point
        Case("Vector(array)", lambda w, dt: Vector(w(v), frame="A")),
        Case("Vector.coords", lambda w, dt: Vector(w(v)).coords),
        Case("Vector + Vector", lambda w, dt: Vector(w(v)) + Vector(w(v2))),
        Case("Vector - Vector", lambda w, dt: Vector(w(v)) - Vector(w(v2))),
        Case("-Vector", lambda w, dt: -Vector(w(v))),
        Case("Vector * scalar", lambda w, dt: Vector(w(v)) * 2.5),
        Case("Vector * array", lambda w, dt: Vector(w(v)) * w(t[:, None])),
        Case("Vector / scalar", lambda w, dt: Vector(w(v)) / 4.0),
        Case("Vector.norm", lambda w, dt: Vector(w(v)).norm(), 0),
        Case("Vector[index]", lambda w, dt: Vector(w(v))[3]),
        Case("Point(array)", lambda w, dt: Point(w(p), frame="A")),
        Case("Point + Vector", lambda w, dt: Point(w(p)) + Vector(w(v))),
        Case("Point - Point", lambda w, dt: Point(w(p)) - Point(w(v))),
        Case("Point - Vector", lambda w, dt: Point(w(p)) - Vector(w(v))),
        # FrameGraph
        Case("FrameGraph.get", lambda w, dt: graph(w).get("tool", "world")),
        Case("FrameGraph.edge", lambda w, dt: graph(w).edge("base", "tool")),
        Case("FrameGraph.set_transform", lambda w, dt: graph_set(w)),
        Case("FrameGraph.set_transforms", lambda w, dt: graph_set_many(w)),
        # a URDF robot (yourdfpy reads it: a test dependency)
        Case("FrameGraph.set_joints, FrameGraph.link_transforms", lambda w, dt: robot(w).link_transforms()),
        Case("FrameGraph.link_poses", lambda w, dt: robot(w).link_poses()["l2"]),
        Case("FrameGraph.joint_values", lambda w, dt: robot(w).joint_values()["j1"]),
    ]
    return cases


CASES = [_function_case(p) for p in PUBLIC] + _extra_functions() + _object_cases()
BY_CASE = {c.name: c for c in CASES}
BACKEND_NAMES = [b.name for b in CPU_BACKENDS]


# --------------------------------------------------------------------------
# What fails today: (case, backend) -> reason.  Strict xfails.
# --------------------------------------------------------------------------

# (reason, backends, cases): a case that cannot pass on a backend, as a
# strict xfail with its reason (which the generated table lists).  None
# today: every case passes on every backend.
_XFAIL_ROWS: list[tuple[str, list[str], list[str]]] = [
    (
        "a URDF robot's forward kinematics runs on NumPy: set_joints refuses another library's joint values "
        "by name (TypeError), rather than dropping their gradient or laziness",
        ["array_api_strict", "torch f32", "torch f64", "jax f32", "jax f64", "dask"],
        ["FrameGraph.set_joints, FrameGraph.link_transforms", "FrameGraph.link_poses", "FrameGraph.joint_values"],
    ),
]

XFAIL = {}
for _reason, _backends, _cases in _XFAIL_ROWS:
    for _c in _cases:
        for _b in _backends:
            assert (_c, _b) not in XFAIL, (_c, _b)
            XFAIL[_c, _b] = _reason


def xfail_reason(case, backend):
    return XFAIL.get((case, backend)) or XFAIL.get((case, "*"))


# --------------------------------------------------------------------------
# Measuring one case on one backend.
# --------------------------------------------------------------------------


def _leaves(out, path="out"):
    """(path, value) for every array (or Python scalar) a result holds: the
    stored array of a Rotation or Pose (``_data``) and of a Vector or Point
    (``_coords``), not an accessor's copy, with its core rank."""
    if isinstance(out, (Rotation, Pose)):
        yield path, out._data, type(out)._CORE
    elif isinstance(out, (Vector, Point)):
        yield path, out._coords, 1
    elif isinstance(out, (tuple, list)):
        for i, x in enumerate(out):
            yield from _leaves(x, f"{path}[{i}]")
    else:
        yield path, out, None


def _error_eps(actual, expected, dtype, core):
    """The largest error in eps of ``dtype`` relative to max(1, the element's
    2-norm over its ``core`` axes); inf if NaN sits at different places."""
    a, b = np.asarray(actual, np.float64), np.asarray(expected, np.float64)
    if a.shape != b.shape:
        return None
    nan_a, nan_b = np.isnan(a), np.isnan(b)
    if (nan_a != nan_b).any():
        return np.inf
    if b.size == 0:
        return 0.0
    a, b = np.where(nan_a, 0, a), np.where(nan_b, 0, b)
    core = min(core, b.ndim)
    if core:
        axes = tuple(range(b.ndim - core, b.ndim))
        scale = np.sqrt(np.sum(b * b, axis=axes, keepdims=True))
    else:
        scale = np.abs(b)
    scale = np.maximum(scale, 1.0)
    return float(np.max(np.abs(a - b) / scale) / np.finfo(dtype).eps)


@dataclass
class Result:
    status: str  # "ok" or "fail"
    error_eps: float | None = None  # the largest error in eps, over the result's arrays
    why: str = ""


def _np_wrap(dtype):
    def w(a):
        a = np.asarray(a)
        return a.astype(dtype) if a.dtype.kind == "f" else a

    return w


def run_case(case: Case, backend: Backend) -> Result:
    expected = case.run(_np_wrap(backend.np_dtype), backend.np_dtype.type)
    try:
        actual = case.run(backend.asarray, backend.dtype())
    except Exception as err:  # noqa: BLE001 (any exception is the table's "fail", with its text)
        return Result("fail", why=f"raises {type(err).__name__}: {str(err).splitlines()[0][:160] if str(err) else ''}")
    if case.takes_no_array and isinstance(backend.dtype(), np.dtype):
        # JAX's, Dask's and CuPy's dtypes are NumPy's: a dtype alone names
        # no library, and the result is rightly a NumPy array.
        backend = Backend(f"numpy {backend.precision}", "numpy", backend.precision)
    exp_leaves, act_leaves = list(_leaves(expected)), list(_leaves(actual))
    structured = (Rotation, Pose, Vector, Point, tuple, list)
    if len(exp_leaves) != len(act_leaves) or (isinstance(expected, structured) and type(actual) is not type(expected)):
        return Result("fail", why=f"returns {type(actual).__name__}, NumPy {type(expected).__name__}")
    worst = 0.0
    for (path, e, core), (_, a, _) in zip(exp_leaves, act_leaves):
        if isinstance(e, (bool, int, float, str)) and not isinstance(e, np.generic):
            if type(a) is not type(e) or a != e:
                return Result("fail", why=f"{path}: {a!r} ({type(a).__name__}), NumPy {e!r}")
            continue
        why = backend.check(a, np.asarray(e).dtype)
        if why:
            return Result("fail", why=f"{path}: {why}")
        got = backend.to_numpy(a)
        e = np.asarray(e)
        if e.dtype.kind != "f":
            if got.shape != e.shape or not np.array_equal(got, e):
                return Result("fail", why=f"{path}: {got!r} differs from NumPy's {e!r}")
            continue
        err = _error_eps(got, e, backend.np_dtype, case.core if core is None else core)
        if err is None:
            return Result("fail", why=f"{path}: shape {got.shape}, NumPy {e.shape}")
        if err > K_EPS:
            return Result("fail", err, why=f"{path}: {err:.3g} eps from NumPy (budget {K_EPS})")
        worst = max(worst, err)
    return Result("ok", worst)


@functools.cache
def measured(case_name, backend_name):
    return run_case(BY_CASE[case_name], BY_NAME[backend_name])


# --------------------------------------------------------------------------
# The tests.
# --------------------------------------------------------------------------


def test_cases_cover_every_public_function_and_method():
    """Every public function of __all__ has a case (or is listed as taking no
    array), and every public method of the objects appears in some case."""
    names = {c.name.removeprefix("rk.").split("[")[0].split("(")[0].split(".")[0].removesuffix("_deg") for c in CASES}
    functions = {n for n in rk.__all__ if inspect.isfunction(getattr(rk, n))}
    assert functions - names - set(NOT_ARRAY_FUNCTIONS) == set()
    covered = " ".join(c.name for c in CASES)
    for cls in (Rotation, Pose, Vector, Point, FrameGraph):
        for attr, value in vars(cls).items():
            if attr.startswith("_") or not callable(getattr(value, "__func__", value)) and not isinstance(value, property):
                continue
            if cls is FrameGraph and attr in ("add", "remove", "path", "frames", "edges", "to_dot"):
                continue  # labels and structure, no array (add is in every FrameGraph case)
            if cls is FrameGraph and attr in ("from_urdf", "robot_name", "links", "root_link", "joint_names",
                                              "joint_slices", "joints", "time_range", "drop_before", "stamps"):
                continue  # a robot's structure (from_urdf is in every robot case) and a stamped edge's times
            assert f"{cls.__name__}.{attr}" in covered, f"{cls.__name__}.{attr} has no coverage case"


@pytest.mark.parametrize("case", [c.name for c in CASES])
def test_coverage(case, xp, request):
    """One cell of the table: ``xp`` is the backend (tests/conftest.py)."""
    if xp.gpu:
        pytest.skip("tests/test_gpu.py runs the GPU backends")
    reason = xfail_reason(case, xp.name)
    if reason:
        request.applymarker(pytest.mark.xfail(strict=True, reason=reason))
    res = measured(case, xp.name)
    assert res.status == "ok", res.why


# The Dask cases whose answer is a Python value, which only a computation
# can give; every other case builds a graph and computes nothing.
DASK_COMPUTES = {
    "Rotation.allclose": "a Python bool",
    "Pose.allclose": "a Python bool",
}


@pytest.mark.parametrize("case", [c.name for c in CASES])
def test_dask_case_computes_nothing(case):
    """Issue 13 item 5: on Dask every function and method stays lazy (the
    coverage cell checks the result's type; this checks that no graph ran
    on the way, which a result rewrapped after an eager step would show)."""
    backend = BY_NAME["dask"]
    if not backend.available():
        pytest.skip("Dask is not installed")
    from dask.callbacks import Callback

    if xfail_reason(case, "dask"):
        pytest.skip(f"{case} does not take Dask arrays: {xfail_reason(case, 'dask')}")
    runs = []
    c = BY_CASE[case]
    with Callback(start=lambda dsk: runs.append(len(dsk))):
        c.run(backend.asarray, backend.dtype())
    if case in DASK_COMPUTES:
        assert runs, f"{case} returns {DASK_COMPUTES[case]} and computed nothing: take it out of DASK_COMPUTES"
    else:
        assert not runs, f"{case} computed {len(runs)} graph(s) of Dask input before returning"


def test_xp_fixture_round_trips(xp):
    """The fixture's three parts: an array of each dtype kind made on the
    backend passes its own check and comes back to NumPy unchanged; a NumPy
    array (a silent conversion) fails the check on every other backend."""
    for a in (np.linspace(-1.0, 1.0, 12).reshape(4, 3), np.array([True, False]), np.array([1, -2], np.int8)):
        made = xp.asarray(a)
        assert xp.check(made, a.dtype if a.dtype.kind != "f" else xp.np_dtype) is None
        np.testing.assert_array_equal(xp.to_numpy(made), a.astype(xp.np_dtype) if a.dtype.kind == "f" else a)
    if xp.library != "numpy":
        assert xp.check(np.zeros(3, xp.np_dtype), xp.np_dtype) is not None


def test_xfail_table_names_real_cases():
    backends = set(BACKEND_NAMES) | {"*"}
    for case, backend in XFAIL:
        assert case in BY_CASE and backend in backends, (case, backend)


# -- the table in docs/backends.md -------------------------------------------


def _cell(res: Result, reason):
    if res is None:
        return "n/a"
    if res.status == "ok":
        return f"ok {res.error_eps:.2f}"
    return "xfail" if reason else "FAIL"


def render_table():
    """The table of every case × CPU backend (the backends installed here)."""
    lines = [
        "| case | " + " | ".join(BACKEND_NAMES) + " |",
        "|---|" + "---|" * len(BACKEND_NAMES),
    ]
    for case in CASES:
        cells = []
        for b in CPU_BACKENDS:
            res = measured(case.name, b.name) if b.available() else None
            cells.append(_cell(res, xfail_reason(case.name, b.name)))
        lines.append(f"| `{case.name}` | " + " | ".join(cells) + " |")
    reasons = sorted({r for r in XFAIL.values()})
    if reasons:
        lines += ["", "xfail reasons (the test's `XFAIL` table):", ""]
        lines += [f"- {r}" for r in reasons]
    return "\n".join(lines)


def _statuses(table):
    """{(case, backend): status word} of a rendered table (the errors dropped)."""
    out = {}
    for line in table.splitlines():
        m = re.match(r"\| `(.+)` \| (.*) \|$", line)
        if m:
            for b, cell in zip(BACKEND_NAMES, m.group(2).split(" | ")):
                out[m.group(1), b] = cell.split()[0]
    return out


def test_committed_table_is_measured():
    text = DOC.read_text(encoding="utf-8")
    head, _, rest = text.partition(BEGIN)
    old, _, tail = rest.partition(END)
    table = render_table()
    if os.environ.get("RIGIDKIT_WRITE_TABLES"):
        DOC.write_text(f"{head}{BEGIN}\n{table}\n{END}{tail}", encoding="utf-8")
        old = table
    have = {k: v for k, v in _statuses(table).items() if v != "n/a"}
    committed = _statuses(old)
    assert not [k for k, v in have.items() if v == "FAIL"], "a case fails that XFAIL does not list"
    diff = {k: (committed.get(k), v) for k, v in have.items() if committed.get(k) != v}
    assert not diff, f"docs/backends.md differs (committed, measured): {diff}; RIGIDKIT_WRITE_TABLES=1 rewrites it"


# -- the test dependencies ------------------------------------------------------

ROOT = DOC.parents[1]


def test_readme_test_command_is_what_ci_runs():
    """The README's test command is .ci/run's last line, verbatim: CI runs
    what a developer is told to run (the backends of this table included)."""
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    m = re.search(r"To install with the test dependencies and run the tests:\n\n```bash\n(.+)\n```", readme)
    assert m, "README: the test command block is gone"
    ci = [line for line in (ROOT / ".ci" / "run").read_text(encoding="utf-8").splitlines() if line.strip()]
    assert ci[-1] == m.group(1)


def test_test_extra_pins_the_cpu_torch():
    """torch in the test extra is pinned to 2.13.0, the release whose CPU
    build lies on the project's machines: a range would let pip take a
    newer release, a CUDA build of several GB."""
    import tomllib

    extra = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]["optional-dependencies"]["test"]
    assert "torch==2.13.0" in extra
    assert any(r.startswith("jax") for r in extra) and any(r.startswith("array-api-compat") for r in extra)
