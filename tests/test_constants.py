"""One source per fact: the constants the compiled kernels export, and the
tests that fail if a second copy appears where it can be detected.

The kernels (``rigidkit._kernels._gufuncs``) export the status codes, the
thresholds the Python side needs, the Euler sequence codes with their
decoding and the σ of each gimbal-lock family; ``rigidkit.Status``, the
``_xp`` backend and the wrappers read them.  Here: the Status enum against
the exported codes, every gufunc's signature string against its kernel's
core shapes (the check module import makes), the exported Euler data against
what the kernels compute, and a scan of the Python sources for literal copies.
"""

from __future__ import annotations

import ast
import math
import pathlib

import numpy as np
import pytest

import rigidkit as rk
from rigidkit._kernels import _gufuncs as gu

SRC = pathlib.Path(rk.__file__).parent
GUFUNCS = sorted(n for n in dir(gu) if isinstance(getattr(gu, n), np.ufunc) and getattr(gu, n).signature)
EXPORTED_SCALARS = [
    "LOCK_EPS",
    "EULER_NEAR_LOCK",
    "HALF_TURN_EPS",
    "ROTATION_ENTRY_BOUND",
    "FLOAT32_OVERFLOW",
    "POSE_SIN_SERIES_BELOW",
    "POSE_COT_SERIES_BELOW",
]
_TRIPLES = [(a, b, c) for a in range(3) for b in range(3) for c in range(3) if a != b and b != c]


# -- the status codes ----------------------------------------------------------


def test_status_enum_is_the_kernels_codes():
    assert {m.name: int(m) for m in rk.Status} == gu.STATUS_CODES


def test_status_codes_are_what_the_kernels_write():
    # A half turn, the identity and a gimbal lock, each through its kernel:
    # the int8 codes written are the exported ones.
    sol = rk.axis_angle_solutions(np.stack([np.eye(3), np.diag([1.0, -1.0, -1.0]), rk.rotz(0.3)]))
    assert list(sol.status) == [gu.STATUS_CODES[n] for n in ("AXIS_UNDEFINED", "HALF_TURN", "REGULAR")]
    eu = rk.euler_solutions(rk.matrix_from_euler([0.2, math.pi / 2, 0.1], "ZYX"), "ZYX")
    assert int(eu.status) == gu.STATUS_CODES["GIMBAL_LOCK"]
    _, status = rk.spherical_from_cartesian(np.array([[0.0, 0.0, 0.0], [0.0, 0.0, 2.0]]), return_status=True)
    assert list(status) == [gu.STATUS_CODES["ORIGIN"], gu.STATUS_CODES["AZIMUTH_UNDEFINED"]]


# -- signatures against the kernels' core shapes ------------------------------


@pytest.mark.parametrize("name", GUFUNCS)
def test_signature_matches_core(name):
    # Module import already refuses a mismatch; this asserts the check holds
    # for the registered string, and that it catches a typo in any row.
    sig = getattr(gu, name).signature
    assert gu._signature_error(name, sig) is None
    digit = next(ch for ch in sig if ch.isdigit()) if any(ch.isdigit() for ch in sig) else None
    typo = sig.replace(digit, "5" if digit != "5" else "6", 1) if digit else sig.replace("()", "(3)", 1)
    msg = gu._signature_error(name, typo)
    assert msg is not None and name in msg and typo in msg and sig in msg


def test_signature_check_names_the_row():
    msg = gu._signature_error("quat_mul", "(4),(3)->(4)")
    assert msg == (
        "rigidkit._kernels._gufuncs: the table row of quat_mul gives the signature '(4),(3)->(4)', "
        "but its kernel's core shapes (K::core) are '(4),(4)->(4)'"
    )


# -- the Euler sequences ---------------------------------------------------------


def _name(axes, extrinsic):
    letters = "".join("xyz"[a] for a in axes)
    return letters if extrinsic else letters.upper()


def test_euler_sequence_codes_cover_the_24_conventions():
    names = {_name(t, e) for t in _TRIPLES for e in (False, True)}
    assert set(gu.EULER_SEQUENCE_CODES) == names
    assert len(set(gu.EULER_SEQUENCE_CODES.values())) == 24
    assert set(gu.EULER_DECODED) == set(gu.EULER_SEQUENCE_CODES.values())
    assert set(gu.EULER_LOCK_SIGMA) == names


@pytest.mark.parametrize("axes", _TRIPLES)
@pytest.mark.parametrize("extrinsic", [False, True])
def test_euler_code_is_the_sequence(axes, extrinsic):
    # The exported code, given to the kernel, is the product of elementary
    # rotations the name says: intrinsic R_a0(t0) R_a1(t1) R_a2(t2), extrinsic
    # R_a2(t2) R_a1(t1) R_a0(t0).  Tolerance: two 3x3 products of rounded
    # entries, a few eps each.
    name = _name(axes, extrinsic)
    code = float(gu.EULER_SEQUENCE_CODES[name])
    t = np.array([0.3, -1.1, 2.0])
    elem = [rk.rotx, rk.roty, rk.rotz]
    parts = [elem[a](x) for a, x in zip(axes, t, strict=True)]
    want = parts[2] @ parts[1] @ parts[0] if extrinsic else parts[0] @ parts[1] @ parts[2]
    got = gu.matrix_from_euler(t, code)
    assert np.abs(got - want).max() <= 8 * np.finfo(np.float64).eps
    i, j, k, proper, ext, parity = gu.EULER_DECODED[gu.EULER_SEQUENCE_CODES[name]]
    assert (i, j, k) == (tuple(reversed(axes)) if extrinsic else axes)
    assert proper == (axes[0] == axes[2]) and ext == extrinsic
    assert parity == (1 if (j - i) % 3 == 1 else -1)


@pytest.mark.parametrize("name", sorted({_name(t, e) for t in _TRIPLES for e in (False, True)}))
def test_euler_lock_sigma_is_the_kernels(name):
    # At each lock the kernel reports the member with the third angle 0, whose
    # first angle is the determined combination u1 + σ u3 of the angles that
    # built R: σ as exported, (at β = π/2 or 0, at β = −π/2 or π).
    # Tolerance: the combination is determined to a few eps of angle.
    proper = name[0].lower() == name[2].lower()
    locks = (0.0, math.pi) if proper else (math.pi / 2, -math.pi / 2)
    rng = np.random.default_rng(sum(map(ord, name)))
    for beta, sigma in zip(locks, gu.EULER_LOCK_SIGMA[name], strict=True):
        a = rng.uniform(-1, 1, (20, 3))
        a[:, 1] = beta
        sol = rk.euler_solutions(rk.matrix_from_euler(a, name), name)
        assert (sol.status == rk.Status.GIMBAL_LOCK).all()
        diff = np.angle(np.exp(1j * (sol.angles[:, 0, 0] - (a[:, 0] + sigma * a[:, 2]))))
        assert np.abs(diff).max() <= 16 * np.finfo(np.float64).eps


def test_public_sequence_codes_are_the_exported_ones():
    from rigidkit import euler

    assert euler._SEQ_CODES == {k: float(v) for k, v in gu.EULER_SEQUENCE_CODES.items()}


# -- exported thresholds -----------------------------------------------------------


def test_exported_thresholds_are_numbers():
    for name in EXPORTED_SCALARS:
        value = getattr(gu, name)
        assert type(value) is float and math.isfinite(value) and value > 0, name
    assert gu.FLOAT32_OVERFLOW == 2.0**128 - 2.0**103  # the float32 rounding midpoint (numerics.hpp)
    assert len(gu.POSE_SIN_SERIES) == 12 and len(gu.POSE_COT_SERIES) == 10


def test_rotation_entry_bound_is_the_kernels():
    # An entry just above the bound fails the kernels' rotation test whatever
    # tol is; one at it passes the entry test (and fails on orthonormality,
    # so is_rotation is False for both, but the orthonormality kernel says which).
    b = gu.ROTATION_ENTRY_BOUND
    above = np.eye(3)
    above[0, 0] = np.nextafter(b, np.inf)
    at = np.eye(3)
    at[0, 0] = b
    assert np.isinf(gu.rotation_deviation(above)[0]) and np.isfinite(gu.rotation_deviation(at)[0])


# -- no second copy in the Python sources ----------------------------------------------


def _sources():
    return sorted(p for p in SRC.rglob("*.py"))


def _numbers(node):
    return [n.value for n in ast.walk(node) if isinstance(n, ast.Constant) and type(n.value) in (int, float)]


def _target_names(node):
    targets = node.targets if isinstance(node, ast.Assign) else [node.target]
    for t in targets:
        for n in ast.walk(t):
            if isinstance(n, ast.Name):
                yield n.id


PROTECTED = set(gu.STATUS_CODES) | set(EXPORTED_SCALARS) | {"POSE_SIN_SERIES", "POSE_COT_SERIES", "SEQ_CODES"}


def copies_in(source, filename="<source>"):
    """Literal copies of the exported facts in one module's source: a name of
    an exported constant (a status name, LOCK_EPS, ..., SEQ_CODES; leading
    underscores aside, upper case as constants are written) assigned numbers, a
    float literal equal to one of the pose series' coefficients, or the
    Euler code rule (an expression with both 9 * x and 3 * y)."""
    tree = ast.parse(source, filename)
    found = []
    coeffs = set(gu.POSE_SIN_SERIES + gu.POSE_COT_SERIES) - {1.0, 0.5}
    for node in ast.walk(tree):
        if isinstance(node, ast.Assign | ast.AnnAssign) and node.value is not None:
            names = {n.lstrip("_") for n in _target_names(node)}
            if names & PROTECTED and _numbers(node.value):
                found.append(f"{filename}:{node.lineno}: {sorted(names & PROTECTED)} assigned a literal")
        if isinstance(node, ast.Constant) and type(node.value) is float and node.value in coeffs:
            found.append(f"{filename}:{node.lineno}: the pose series coefficient {node.value!r}")
        if isinstance(node, ast.BinOp) and isinstance(node.op, ast.Add):
            factors = {
                n.left.value if isinstance(n.left, ast.Constant) else n.right.value
                for n in ast.walk(node)
                if isinstance(n, ast.BinOp) and isinstance(n.op, ast.Mult)
                and (isinstance(n.left, ast.Constant) or isinstance(n.right, ast.Constant))
            }  # fmt: skip
            if {9, 3} <= factors:
                found.append(f"{filename}:{node.lineno}: the Euler code rule 9·a0 + 3·a1 + a2")
    return found


def test_source_scan_catches_copies():
    # The scan itself: each kind of copy it looks for is found.
    assert copies_in("_REGULAR, _GIMBAL_LOCK = 0, 3")
    assert copies_in("LOCK_EPS = 1.0")
    assert copies_in("_LOCK_EPS = 1.0  # as kLockEps")
    assert copies_in("ROTATION_ENTRY_BOUND: float = 2.0")
    assert copies_in("class Status:\n    HALF_TURN = 2\n")
    assert copies_in("_SIN_SERIES = (0.16666666666666666, -0.008333333333333333)")
    assert copies_in("code = 9 * a0 + 3 * a1 + a2")
    assert not copies_in('REGULAR = _CODES["REGULAR"]')
    assert not copies_in("x = 9 * a + 2")


@pytest.mark.parametrize("path", _sources(), ids=lambda p: str(p.relative_to(SRC)))
def test_no_literal_copy_in_python_sources(path):
    assert copies_in(path.read_text(encoding="utf-8"), str(path.relative_to(SRC))) == []


# -- thresholds in eps of the stored dtype: one mechanism ------------------------------


def test_no_gufunc_takes_an_eps_operand():
    # A threshold in eps of the stored dtype is the kernel's (eps_of<S> in
    # numerics.hpp, on def<template> kernels), never an operand the Python
    # side fills in: axis_angle_solutions took the half-turn eps as one.
    assert gu.axis_angle_solutions.nin == 2 and gu.axis_angle_solutions_deg.nin == 2
    from rigidkit import _registry

    assert "eps" not in _registry.FILLED


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_half_turn_status_is_the_canonical_answers_threshold(dtype):
    # Near θ = π, element by element: HALF_TURN exactly where the canonical
    # answer takes θ = π (the one threshold, half_turn_eta of the dtype), on
    # both sides of it (w from 0 to 4 eps in steps of eps/4).
    eps = float(np.finfo(dtype).eps)
    w = np.arange(17) * (eps / 4)
    q = np.stack([w, np.sqrt(1 - w * w), np.zeros_like(w), np.zeros_like(w)], axis=-1)
    R = rk.matrix_from_quat(q).astype(dtype)
    sol = rk.axis_angle_solutions(R)
    canonical = rk.axis_angle_from_matrix(R).angle
    half = sol.status == rk.Status.HALF_TURN
    assert half.any() and not half.all()
    assert np.array_equal(half, canonical == np.asarray(math.pi, dtype))
