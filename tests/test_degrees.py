"""Angles in degrees on every path, and the one half-turn rule (issue 10,
items 1, 4 and 15).

- Every function and method that takes or returns an angle has
  ``degrees=False``, computed with exact degree reduction in the kernels:
  multiples of 90° about a coordinate axis give exact matrices, exact
  canonical angles, w = 0 exactly at half turns, on the functional and the
  object paths, in float32 and float64, through the gufuncs and ``_xp``.
- Integers and booleans are float64 there too (the dtype policy).
- At a half turn (``Status.HALF_TURN``: cos(θ/2) ≤ eps of the dtype) every
  canonical answer is θ = π exactly with the axis whose first non-zero
  component is positive, and the CLI says so and prints it.
"""

from __future__ import annotations

import itertools
import json
import math
import subprocess
import sys

import numpy as np
import pytest

import rigidkit as rk
from rigidkit import Rotation, Status, _xp

DTYPES = [np.float64, np.float32]
EPS = {np.float64: float(np.finfo(np.float64).eps), np.float32: float(np.finfo(np.float32).eps)}
MULTIPLES = [90.0 * k for k in range(-5, 9)]  # −450° … 720°
AXES = [s * e for e in np.eye(3) for s in (1.0, -1.0)]  # ±e_x, ±e_y, ±e_z
TABLE = [(a, ax) for a in MULTIPLES for ax in AXES]


def _exact(angle, axis):
    """R(angle°, axis) for a multiple of 90° about ±e_k: the rounded radian
    matrix is within 1e-15 of an integer matrix, which is the exact one."""
    R = np.rint(rk.matrix_from_axis_angle(math.radians(angle), axis))
    return R + 0.0  # −0 → +0 (array_equal does not tell them apart anyway)


def _canonical(angle, axis):
    """The canonical (θ°, r) of the rotation: θ ∈ [0, 180], r's sign fixed at
    θ = 180 by the half-turn rule (first non-zero component positive)."""
    k = int(round(angle / 90.0)) % 4
    theta = {0: 0.0, 1: 90.0, 2: 180.0, 3: 90.0}[k]
    r = np.asarray(axis) * (1.0 if k == 1 else -1.0 if k == 3 else 1.0)
    if k == 0:
        r = np.zeros(3)
    if k == 2 and r.sum() < 0:  # ±e_k: its only non-zero component made positive
        r = -r
    return theta, r


def _table(dtype):
    angle = np.array([a for a, _ in TABLE], dtype=dtype)
    axis = np.array([ax for _, ax in TABLE], dtype=dtype)
    R = np.array([_exact(a, ax) for a, ax in TABLE])
    theta, r = map(np.array, zip(*[_canonical(a, ax) for a, ax in TABLE]))
    return angle, axis, R, theta, r


# -- forward: an angle in degrees -> a rotation ---------------------------------------


@pytest.mark.parametrize("dtype", DTYPES)
def test_multiples_of_90_give_exact_matrices_on_every_forward_path(dtype):
    angle, axis, R, _, _ = _table(dtype)
    paths = {
        "matrix_from_axis_angle": rk.matrix_from_axis_angle(angle, axis, degrees=True),
        "matrix_from_axis_angle, axis of length 2": rk.matrix_from_axis_angle(angle, 2 * axis, degrees=True),
        "matrix_from_quat(quat_from_axis_angle)": rk.matrix_from_quat(rk.quat_from_axis_angle(angle, axis, degrees=True)),
        "matrix_from_rotvec": rk.matrix_from_rotvec(angle[:, None] * axis, degrees=True),
        "matrix_from_quat(quat_from_rotvec)": rk.matrix_from_quat(rk.quat_from_rotvec(angle[:, None] * axis, degrees=True)),
        "Rotation.from_axis_angle": Rotation.from_axis_angle(angle, axis, degrees=True).as_matrix(),
        "Rotation.from_rotvec": Rotation.from_rotvec(angle[:, None] * axis, degrees=True).as_matrix(),
        "_xp matrix_from_axis_angle_deg": _xp.axis_angle.matrix_from_axis_angle_deg(angle, axis),
        "_xp matrix_from_rotvec_deg": _xp.axis_angle.matrix_from_rotvec_deg(angle[:, None] * axis),
        "_xp matrix_from_quat(quat_from_axis_angle_deg)": _xp.quaternions.matrix_from_quat(
            _xp.quaternions.quat_from_axis_angle_deg(angle, axis)
        ),
    }
    for name, out in paths.items():
        assert out.dtype == dtype, name
        np.testing.assert_array_equal(out, R, err_msg=name)
    # Rodrigues' formula on integer vectors: exact integer results.
    v = np.tile(np.array([1.0, -2.0, 3.0], dtype), (len(angle), 1))
    expected = np.einsum("...ij,...j->...i", R, v.astype(np.float64))
    np.testing.assert_array_equal(rk.axis_angle_apply(angle, axis, v, degrees=True), expected)
    np.testing.assert_array_equal(_xp.axis_angle.axis_angle_apply_deg(angle, axis, v), expected)


@pytest.mark.parametrize("dtype", DTYPES)
def test_half_turns_in_degrees_have_w_exactly_zero(dtype):
    axis = np.array([[1.0, 2.0, 3.0], [-1.0, -2.0, -3.0], [0.0, 0.0, -1.0]], dtype)
    for q in (
        rk.quat_from_axis_angle(180.0, axis, degrees=True),
        rk.quat_from_axis_angle(-540.0, axis, degrees=True),
        rk.quat_from_rotvec(np.array([[0.0, -180.0, 0.0], [0.0, 0.0, 540.0]], dtype), degrees=True),
        Rotation.from_axis_angle(180.0, axis, degrees=True).as_quat_wxyz(),
        Rotation.from_rotvec([0.0, 0.0, 180.0], degrees=True).as_quat_wxyz()[None],
        _xp.quaternions.quat_from_axis_angle_deg(np.full(len(axis), 180.0, dtype), axis),
    ):
        assert (q[..., 0] == 0).all(), q


@pytest.mark.parametrize("dtype", DTYPES)
def test_euler_multiples_of_90_give_exact_matrices_through_the_objects(dtype):
    # Rotation stores the quaternion: sin 45° = cos 45° in the kernels and
    # matrix_from_quat dividing once make every product of 90° turns exact.
    angles = np.array(list(itertools.product([-90.0, 0.0, 90.0, 180.0, 270.0], repeat=3)), dtype)
    for seq in ("ZYX", "xyz", "ZXZ", "yzy"):
        R = rk.matrix_from_euler(angles, seq, degrees=True)
        assert set(np.unique(R)) <= {-1.0, 0.0, 1.0}
        np.testing.assert_array_equal(Rotation.from_euler(angles, seq, degrees=True).as_matrix(), R, err_msg=seq)
        np.testing.assert_array_equal(rk.matrix_from_quat(rk.quat_from_euler(angles, seq, degrees=True)), R)
        np.testing.assert_array_equal(
            _xp.quaternions.matrix_from_quat(_xp.euler.quat_from_euler_deg(angles, rk.euler._SEQ_CODES[seq])), R
        )
    expected = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    np.testing.assert_array_equal(Rotation.from_euler([90, 0, 0], "ZYX", degrees=True).as_matrix(), expected)
    T = rk.Pose(Rotation.from_euler([90.0, 0, 0], "ZYX", degrees=True), [1.0, 0, 0]).as_matrix()
    np.testing.assert_array_equal(T[:3, :3], expected)


# -- inverse: a rotation -> an angle in degrees ---------------------------------------


@pytest.mark.parametrize("dtype", DTYPES)
def test_multiples_of_90_give_exact_canonical_angles_on_every_inverse_path(dtype):
    angle, axis, R, theta, r = _table(dtype)
    R = R.astype(dtype)
    q = rk.quat_from_axis_angle(angle, axis, degrees=True)
    rot = Rotation.from_axis_angle(angle, axis, degrees=True)
    tol = rk.rotation_tolerance(dtype)
    pairs = {
        "axis_angle_from_matrix": rk.axis_angle_from_matrix(R, degrees=True),
        "axis_angle_from_quat": rk.axis_angle_from_quat(q, degrees=True),
        "Rotation.as_axis_angle": rot.as_axis_angle(degrees=True),
        "_xp axis_angle_from_matrix_deg": _xp.axis_angle.axis_angle_from_matrix_deg(R, tol),
        "_xp axis_angle_from_quat_deg": _xp.axis_angle.axis_angle_from_quat_deg(q),
    }
    for name, (t, a) in pairs.items():
        assert t.dtype == dtype, name
        np.testing.assert_array_equal(t, theta, err_msg=name)
        np.testing.assert_array_equal(a, r, err_msg=name)
    vectors = {
        "rotvec_from_matrix": rk.rotvec_from_matrix(R, degrees=True),
        "rotvec_from_quat": rk.rotvec_from_quat(q, degrees=True),
        "Rotation.as_rotvec": rot.as_rotvec(degrees=True),
        "_xp rotvec_from_matrix_deg": _xp.axis_angle.rotvec_from_matrix_deg(R, tol),
        "_xp rotvec_from_quat_deg": _xp.axis_angle.rotvec_from_quat_deg(q),
    }
    for name, v in vectors.items():
        np.testing.assert_array_equal(v, theta[:, None] * r, err_msg=name)
    np.testing.assert_array_equal(rot.magnitude(degrees=True), theta)
    np.testing.assert_array_equal(rot.angle_between(Rotation.identity(len(theta), dtype=dtype), degrees=True), theta)
    pose = rk.Pose(rot, np.zeros((len(theta), 3), dtype))
    np.testing.assert_array_equal(pose.difference(rk.Pose.identity(len(theta), dtype=dtype), degrees=True)[0], theta)
    sol = rk.axis_angle_solutions(R, degrees=True)
    np.testing.assert_array_equal(sol.angle[:, 0], theta)
    np.testing.assert_array_equal(sol.axis[:, 0], r)
    half = theta == 180.0
    np.testing.assert_array_equal(sol.status == Status.HALF_TURN, half)
    np.testing.assert_array_equal(sol.angle[:, 1], np.where(half, 180.0, -theta))


@pytest.mark.parametrize("dtype", DTYPES)
def test_euler_in_degrees_exact_for_single_turns_and_both_branches(dtype):
    a = np.array(MULTIPLES, dtype)
    zero = np.zeros_like(a)
    rot = Rotation.from_euler(np.stack([a, zero, zero], axis=-1), "ZYX", degrees=True)
    canonical = (a + 180.0) % 360.0 - 180.0
    canonical[canonical == -180.0] = 180.0
    np.testing.assert_array_equal(rot.as_euler("ZYX", degrees=True), np.stack([canonical, zero, zero], axis=-1))
    sol = rk.euler_solutions(rk.rotz(90.0, degrees=True).astype(dtype), "ZYX", degrees=True)
    np.testing.assert_array_equal(sol.angles, [[90.0, 0.0, 0.0], [-90.0, 180.0, 180.0]])
    assert sol.angles.dtype == dtype
    xp_sol = _xp.euler.euler_solutions_deg(rk.rotz(90.0, degrees=True).astype(dtype), rk.euler._SEQ_CODES["ZYX"], 1e-6)
    np.testing.assert_array_equal(xp_sol[0], sol.angles)


def test_euler_solutions_in_degrees_are_the_radian_solutions_converted():
    R = rk.matrix_from_quat(np.random.default_rng(7).normal(size=(200, 4)))
    for seq in ("ZYX", "zxz"):
        rad, deg = rk.euler_solutions(R, seq), rk.euler_solutions(R, seq, degrees=True)
        np.testing.assert_array_equal(deg.status, rad.status)
        # two roundings apart (π/180 and each atan2): a few eps of 180°
        np.testing.assert_allclose(deg.angles, np.degrees(rad.angles), rtol=0, atol=8 * 180 * EPS[np.float64])


# -- integers and booleans are float64 (item 15) --------------------------------------


@pytest.mark.parametrize("value", [np.uint8(45), np.int16(45), 45, np.array([45], np.uint8)])
def test_integer_degrees_compute_in_float64(value):
    rot = Rotation.from_axis_angle(value, [0, 0, 1], degrees=True)
    assert rot.as_quat_wxyz().dtype == np.float64
    expected = rk.axis_angle_from_quat(rk.quat_from_axis_angle(45.0, [0.0, 0.0, 1.0], degrees=True))[0]
    np.testing.assert_array_equal(rot.magnitude(), expected)  # not 0.78515625, a float16 deg2rad
    assert rk.matrix_from_axis_angle(value, [0, 0, 1], degrees=True).dtype == np.float64
    assert Rotation.from_rotvec(np.array([0, 0, 45], np.uint8), degrees=True).as_quat_wxyz().dtype == np.float64
    assert Rotation.from_euler(np.array([45, 0, 0], np.int8), "ZYX", degrees=True).as_quat_wxyz().dtype == np.float64


def test_boolean_degrees_compute_in_float64():
    q = rk.quat_from_axis_angle(np.True_, [1, 0, 0], degrees=True)
    assert q.dtype == np.float64
    np.testing.assert_array_equal(q, rk.quat_from_axis_angle(1.0, [1.0, 0.0, 0.0], degrees=True))


# -- the half-turn rule (item 1) ------------------------------------------------------


def _first_nonzero_positive(r):
    r = np.asarray(r, np.float64).reshape(-1, 3)
    first = np.array([row[np.flatnonzero(row)[0]] if row.any() else 1.0 for row in r])
    return bool((first > 0).all())


def test_axis_angle_of_rotx_minus_pi_follows_the_documented_sign():
    # fl(π) < π: rotx(−π) is θ = π − 1e-16 about −x, a half turn to working precision
    R = rk.rotx(-np.pi)
    angle, axis = rk.axis_angle_from_matrix(R)
    assert angle == np.pi and axis.tolist() == [1.0, 0.0, 0.0]
    assert rk.rotvec_from_matrix(R).tolist() == [np.pi, 0.0, 0.0]
    assert rk.axis_angle_solutions(R).status == Status.HALF_TURN
    assert rk.axis_angle_solutions(R).axis[0].tolist() == [1.0, 0.0, 0.0]
    q = rk.quat_from_matrix(R)
    assert rk.axis_angle_from_quat(q).axis.tolist() == [1.0, 0.0, 0.0]
    assert Rotation.from_matrix(R).as_rotvec().tolist() == [np.pi, 0.0, 0.0]
    assert rk.transform_log(rk.transform_from(R, [0.0, 0.0, 0.0]))[:3].tolist() == [np.pi, 0.0, 0.0]


def _near_half_turns(dtype, n=400):
    """Rotations within a few eps of π about random axes of either sign, and
    exact half turns about axes with zero components."""
    rng = np.random.default_rng(11)
    axes = rng.normal(size=(n, 3))
    axes[: n // 4, 0] = 0.0
    axes[n // 4 : n // 2, :2] = 0.0
    delta = rng.integers(-4, 5, n) * EPS[dtype]
    R = rk.matrix_from_axis_angle(np.pi + delta, axes)
    return R.astype(dtype)


@pytest.mark.parametrize("dtype", DTYPES)
def test_every_half_turn_element_follows_the_rule_in_batch_single_and_xp(dtype):
    R = _near_half_turns(dtype)
    tol = rk.rotation_tolerance(dtype)
    status = rk.axis_angle_solutions(R).status
    half = status == Status.HALF_TURN
    assert half.sum() > 50 and (~half).sum() > 0  # both sides of the threshold are exercised
    pi = dtype(np.pi)
    # A quaternion read back from storage is its own input: its half turns are
    # decided on its own w (stored in the dtype, then normalised), so only
    # elements clear of the threshold are compared across the two inputs.
    q = rk.quat_from_matrix(R)
    w = np.abs(q[:, 0].astype(np.float64)) / np.linalg.norm(q.astype(np.float64), axis=-1)
    half_q = half & (w <= 0.9 * EPS[dtype])
    half_xp = _xp.axis_angle.axis_angle_solutions(R, tol)[2] == Status.HALF_TURN
    assert half_q.sum() > 50 and (half_xp & half_q).sum() > 50
    answers = {
        "axis_angle_from_matrix": (rk.axis_angle_from_matrix(R), half),
        "axis_angle_from_quat": (rk.axis_angle_from_quat(q), half_q),
        "axis_angle_solutions[0]": (tuple(x[:, 0] for x in rk.axis_angle_solutions(R)[:2]), half),
        # _xp computes float32 in float32 (the kernels in double): near the
        # threshold it decides on its own w, and reports that in its status.
        "_xp axis_angle_from_matrix": (_xp.axis_angle.axis_angle_from_matrix(R, tol), half_xp),
        "_xp axis_angle_from_quat": (_xp.axis_angle.axis_angle_from_quat(q), half_q & half_xp),
    }
    for name, ((angle, axis), where) in answers.items():
        assert (angle[where] == pi).all(), name
        assert _first_nonzero_positive(axis[where]), name
    for name, v, (ref, where) in [
        ("rotvec_from_matrix", rk.rotvec_from_matrix(R), answers["axis_angle_from_matrix"]),
        ("rotvec_from_quat", rk.rotvec_from_quat(q), answers["axis_angle_from_quat"]),
        ("_xp rotvec_from_matrix", _xp.axis_angle.rotvec_from_matrix(R, tol), answers["_xp axis_angle_from_matrix"]),
    ]:
        assert _first_nonzero_positive(v[where]), name
        # θ r rounded once from the computation vs π times the rounded axis:
        # an ulp of |θ r_k| ≤ π apart at most (2 eps below 4)
        np.testing.assert_allclose(v[where], pi * ref[1][where], rtol=0, atol=2 * EPS[dtype], err_msg=name)
    batch = rk.axis_angle_from_matrix(R)
    for i in np.flatnonzero(half)[:40]:  # single calls give the batch's bits
        single = rk.axis_angle_from_matrix(R[i])
        assert single.angle == batch.angle[i] and single.axis.tolist() == batch.axis[i].tolist()


def test_half_turn_threshold_is_one_eps_of_cos_half_angle():
    # cos(θ/2) ≤ eps: θ = π − eps (cos(θ/2) ≈ eps/2) is a half turn; θ = π − 4 eps is not.
    eps = EPS[np.float64]
    axis = [0.0, -0.6, 0.8]
    assert rk.axis_angle_solutions(rk.matrix_from_axis_angle(np.pi - eps, axis)).status == Status.HALF_TURN
    R = rk.matrix_from_axis_angle(np.pi - 4 * eps, axis)
    assert rk.axis_angle_solutions(R).status == Status.REGULAR
    angle, r = rk.axis_angle_from_matrix(R)
    assert angle < np.pi and r[1] < 0  # regular: the axis as the matrix reads it


def _rigidkit(*args, stdin=None):
    proc = subprocess.run([sys.executable, "-m", "rigidkit", *args], input=stdin, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    return proc.stdout, proc.stderr


def test_cli_half_turn_prints_what_its_note_says():
    out, _ = _rigidkit("convert", "--axis-angle", "180", "-1", "-2", "-3", "--degrees", "--json")
    r = json.loads(out)
    aa = r["axis_angle"]
    assert aa["status"] == "HALF_TURN"
    assert "the first solution and the rotation vector shown use the axis whose first non-zero component is positive" in aa["note"]
    first = aa["solutions"][0]
    assert first["angle"] == 180.0 and _first_nonzero_positive(first["axis"])
    assert _first_nonzero_positive(r["rotvec"]) and r["quat_wxyz"][0] == 0.0
    np.testing.assert_array_equal(np.array(r["rotvec"]), 180.0 * np.array(first["axis"]))
    out, _ = _rigidkit("convert", "--axis-angle", "180", "-1", "-2", "-3", "--degrees")
    line = out.splitlines()[out.splitlines().index(next(x for x in out.splitlines() if "[HALF_TURN]" in x)) + 1]
    assert [float(x) for x in line.split()][1] > 0
    for to in ("axis-angle", "rotvec"):
        out, err = _rigidkit("convert", "--from", "axis-angle", "--to", to, "--degrees", stdin="180 -1 -2 -3\n")
        values = [float(x) for x in out.split()]
        assert values[0] > 0 and "first non-zero component positive" in err


def test_array_api_backends_get_the_same_degrees_and_half_turn_rule():
    xs = pytest.importorskip("array_api_strict")
    angle = xs.asarray([90.0, 180.0, -270.0])
    axis = xs.asarray([[0.0, 0.0, 1.0], [0.0, -1.0, 0.0], [1.0, 0.0, 0.0]])
    R = rk.matrix_from_axis_angle(angle, axis, degrees=True)
    assert isinstance(R, type(angle))
    expected = np.array([_exact(90.0, [0, 0, 1]), _exact(180.0, [0, -1, 0]), _exact(-270.0, [1, 0, 0])])
    np.testing.assert_array_equal(np.asarray(R), expected)
    np.testing.assert_array_equal(np.asarray(Rotation.from_axis_angle(angle, axis, degrees=True).as_matrix()), expected)
    q = rk.quat_from_axis_angle(angle, axis, degrees=True)
    assert float(q[1, 0]) == 0.0
    t, r = rk.axis_angle_from_matrix(xs.asarray(expected), degrees=True)
    np.testing.assert_array_equal(np.asarray(t), [90.0, 180.0, 90.0])
    np.testing.assert_array_equal(np.asarray(r), [[0, 0, 1.0], [0, 1.0, 0], [1.0, 0, 0]])
    t, r = rk.axis_angle_from_matrix(xs.asarray(rk.rotx(-np.pi)))
    assert float(t) == np.pi and np.asarray(r).tolist() == [1.0, 0.0, 0.0]
