"""Measure the accuracy of rigidkit, scipy and pytransform3d against mpmath.

For each conversion and each regime (random rotations, θ near 0, θ near π,
θ = fl(π), and for Euler angles the gimbal lock and its neighbourhood) the
script draws inputs, computes the exact answer at 50 digits from the
floating-point input itself (``tests/oracle.py``), and prints the largest
error of each library in units of the dtype's eps, as markdown tables.

Errors (in eps of the dtype the library computed in):

- matrices and quaternions: max absolute error of an entry (quaternions up to
  sign, since q and −q are one rotation);
- axis-angle: the angle's error relative to min(θ, 1) (relative for small
  angles, absolute for large ones) and the axis's absolute error;
- rotation vectors: |Δv| / |v|;
- Euler angles: the round trip R → angles → R, with the rebuilt matrix exact
  (mpmath from the returned angles), compared with the exact rotation nearest
  to the input R: only the inverse conversion's error counts.

Within 8 eps of π (θ = fl(π), and θ = π − 1e-8 in float32) the sign of the
axis of a rounded matrix is fixed only by its rounding noise, so r and −r are
both accepted there (rigidkit reports ``Status.HALF_TURN`` in that band).  "raises" counts inputs
a library rejected; a NaN result counts as an infinite error.

    python benchmarks/bench_accuracy.py            # default run (1-2 minutes on 2 cores)
    python benchmarks/bench_accuracy.py --quick    # smoke run
    python benchmarks/bench_accuracy.py -n 2000    # more samples per regime
    python benchmarks/bench_accuracy.py --write-docs docs/accuracy.md
                                                   # and rewrite the page's generated parts

Each library is scored against the exact conversion of the input it was
actually given: scipy has no axis-angle call, so its "axis-angle → matrix" is
``from_rotvec(θ a)`` and its reference is the exact rotation of the rounded
rotation vector fl(θ a) it received, not R(θ, a) (which would charge it for
the rounding of the product).

With ``--write-docs`` the tables and every sentence of docs/accuracy.md that
quotes a number are rewritten from this run, between the markers
``<!-- bench_accuracy: NAME -->`` and ``<!-- /bench_accuracy: NAME -->``;
nothing between them is edited by hand.
"""

# ruff: noqa: B023  (the measuring lambdas are called at once, within their iteration)
from __future__ import annotations

import argparse
import datetime
import math
import pathlib
import platform
import re
import subprocess
import sys
import time
import warnings

import mpmath as mp
import numpy as np

import rigidkit as rk

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "tests"))
import oracle  # the test suite's mpmath references, 50 digits

try:
    import scipy
    from scipy.spatial.transform import Rotation
except ImportError:  # pragma: no cover
    scipy = None
try:
    import pytransform3d
    import pytransform3d.rotations as pr
except ImportError:  # pragma: no cover
    pytransform3d = None

F64, F32 = np.float64, np.float32

# Libraries with no axis-angle call: their "axis-angle → matrix" is given the
# rotation vector θ·a (rounded in float64) and is scored against its exact
# rotation.
ROTVEC_FOR_AXIS_ANGLE = {"scipy"}


# -- exact references (mpmath, from the float input) ---------------------------


def mpf(x):
    return mp.mpf(float(x))


def ref_matrix_of_rotvec(v):
    """Exact exp(S(v)) = I + sin θ/θ S + (1 − cos θ)/θ² S², θ = |v|."""
    x, y, z = (mpf(c) for c in v)
    t = mp.sqrt(x * x + y * y + z * z)
    a = mp.sin(t) / t
    b = 2 * mp.sin(t / 2) ** 2 / (t * t)
    S = mp.matrix([[0, -z, y], [z, 0, -x], [-y, x, 0]])
    M = mp.eye(3) + a * S + b * S * S
    return [[M[i, j] for j in range(3)] for i in range(3)]


def ref_of_matrix(R):
    """(canonical quaternion, θ, axis, rotvec, matrix) of the exact rotation
    nearest to the float matrix R."""
    q = oracle.quat_of_nearest_rotation(np.asarray(R, dtype=F64).tolist())
    theta, axis = oracle.axis_angle_of_quat(q)
    w, x, y, z = q
    M = [
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ]
    return q, theta, axis, [theta * a for a in axis], M


# -- error measures, in eps of dtype --------------------------------------------


def _eps(dtype):
    return mp.mpf(float(np.finfo(dtype).eps))


def _finite(a):
    return bool(np.all(np.isfinite(np.asarray(a, dtype=F64))))


def err_abs(got, ref, dtype):
    if not _finite(got):
        return math.inf
    ref = [r for row in ref for r in row] if isinstance(ref[0], list) else list(ref)
    return float(max(abs(mpf(g) - r) for g, r in zip(np.ravel(got), ref)) / _eps(dtype))


def err_quat(got, ref, dtype):
    return min(err_abs(got, ref, dtype), err_abs(-np.asarray(got, dtype=F64), ref, dtype))


def err_angle(got, ref, dtype):
    """|Δθ| / min(θ, 1): relative for small angles, absolute for large ones."""
    if not _finite(got):
        return math.inf
    scale = min(ref, mp.mpf(1)) if ref else mp.mpf(1)
    return float(abs(mpf(got) - ref) / scale / _eps(dtype))


def err_axis(got, ref, theta, dtype):
    if not any(ref):  # identity: no axis to compare
        return 0.0
    e = err_abs(got, ref, dtype)
    if mp.pi - theta <= 8 * _eps(dtype):
        e = min(e, err_abs(-np.asarray(got, dtype=F64), ref, dtype))
    return e


def err_roundtrip(angles, seq, ref, dtype):
    """The exact matrix of the returned angles against the exact ``ref``."""
    if not _finite(angles):
        return math.inf
    rebuilt = oracle.matrix_from_euler(np.asarray(angles, F64).tolist(), seq)
    return float(max(abs(x - y) for rx, ry in zip(rebuilt, ref) for x, y in zip(rx, ry)) / _eps(dtype))


def err_rotvec(got, ref, theta, dtype):
    if not _finite(got):
        return math.inf
    if theta == 0:
        return float(max(abs(mpf(g)) for g in np.ravel(got)) / _eps(dtype))
    d = float(max(abs(mpf(g) - r) for g, r in zip(np.ravel(got), ref)) / theta / _eps(dtype))
    if mp.pi - theta <= 8 * _eps(dtype):
        d = min(d, float(max(abs(mpf(g) + r) for g, r in zip(np.ravel(got), ref)) / theta / _eps(dtype)))
    return d


# -- inputs -------------------------------------------------------------------------

ROT_REGIMES = {
    "random": None,
    "θ = 1e-8": 1e-8,
    "θ = π − 1e-8": math.pi - 1e-8,
    "θ = fl(π)": math.pi,
}
# Euler regimes: the middle angle; Tait–Bryan locks at β = ±π/2, proper
# Euler sequences at β = 0 (and π).
LOCKS = {"ZYX": math.pi / 2, "ZXZ": 0.0}
EULER_REGIMES = ["random", "β at the lock", "lock − 1e-7", "lock − 1e-12"]


def unit_axes(rng, n):
    a = rng.standard_normal((n, 3))
    return a / np.linalg.norm(a, axis=-1, keepdims=True)


def rotation_inputs(regime, rng, n):
    """(quaternions, matrices, rotation vectors, angles, unit axes), float64."""
    theta = ROT_REGIMES[regime]
    if theta is None:
        q = rk.quat_normalize(rng.standard_normal((n, 4)))
        angle, axes = rk.axis_angle_from_quat(q)
        return q, rk.matrix_from_quat(q), rk.rotvec_from_quat(q), angle, axes
    axes = unit_axes(rng, n)
    angle = np.full(n, theta)
    return rk.quat_from_axis_angle(theta, axes), rk.matrix_from_axis_angle(theta, axes), theta * axes, angle, axes


def euler_inputs(seq, regime, rng, n):
    a = rng.uniform(-math.pi, math.pi, (n, 3))
    if seq == "ZYX":
        a[:, 1] = rng.uniform(-math.pi / 2, math.pi / 2, n)
    else:
        a[:, 1] = rng.uniform(0, math.pi, n)
    lock = LOCKS[seq]
    sign = -1 if seq == "ZXZ" else 1  # ZXZ: approach β = 0 from above
    if regime == "β at the lock":
        a[:, 1] = lock
    elif regime == "lock − 1e-7":
        a[:, 1] = lock - sign * 1e-7
    elif regime == "lock − 1e-12":
        a[:, 1] = lock - sign * 1e-12
    return a


# -- the libraries, one call per sample ---------------------------------------------


def _pt3d_axes(seq):
    return ["xyz".index(c) for c in seq.lower()] + [seq.islower()]


def libraries(dtype):
    """name -> {function -> callable on one float64 input (cast to dtype inside)}."""

    def c(x):
        return np.asarray(x, dtype=dtype)

    libs = {
        "rigidkit": {
            "quat → matrix": lambda q: rk.matrix_from_quat(c(q)),
            "matrix → quat": lambda R: rk.quat_from_matrix(c(R)),
            "matrix → axis-angle": lambda R: rk.axis_angle_from_matrix(c(R)),
            "axis-angle → matrix": lambda t, a: rk.matrix_from_axis_angle(c(t), c(a)),
            "rotvec → matrix": lambda v: rk.matrix_from_rotvec(c(v)),
            "matrix → rotvec": lambda R: rk.rotvec_from_matrix(c(R)),
            "Euler → matrix": lambda a, seq: rk.matrix_from_euler(c(a), seq),
            "matrix → Euler": lambda R, seq: rk.euler_from_matrix(c(R), seq),
        }
    }
    if dtype is F32:
        return libs
    if scipy is not None:

        def sp_axis_angle(R):
            v = Rotation.from_matrix(R).as_rotvec()
            t = np.linalg.norm(v)
            return t, (v / t if t else v)

        libs["scipy"] = {
            "quat → matrix": lambda q: Rotation.from_quat(np.roll(q, -1)).as_matrix(),
            "matrix → quat": lambda R: np.roll(Rotation.from_matrix(R).as_quat(), 1),
            "matrix → axis-angle": sp_axis_angle,
            "axis-angle → matrix": lambda t, a: Rotation.from_rotvec(t * a).as_matrix(),
            "rotvec → matrix": lambda v: Rotation.from_rotvec(v).as_matrix(),
            "matrix → rotvec": lambda R: Rotation.from_matrix(R).as_rotvec(),
            "Euler → matrix": lambda a, seq: Rotation.from_euler(seq, a).as_matrix(),
            "matrix → Euler": lambda R, seq: Rotation.from_matrix(R).as_euler(seq),
        }
    if pytransform3d is not None:

        def pt_axis_angle(R):
            a = pr.axis_angle_from_matrix(R)
            return a[3], a[:3]

        libs["pytransform3d"] = {
            "quat → matrix": lambda q: pr.matrix_from_quaternion(q),
            "matrix → quat": lambda R: pr.quaternion_from_matrix(R),
            "matrix → axis-angle": pt_axis_angle,
            "axis-angle → matrix": lambda t, a: pr.matrix_from_axis_angle(np.r_[a, t]),
            "rotvec → matrix": lambda v: pr.matrix_from_compact_axis_angle(v),
            "matrix → rotvec": lambda R: pr.compact_axis_angle_from_matrix(R),
            "Euler → matrix": lambda a, seq: pr.matrix_from_euler(a, *_pt3d_axes(seq)),
            "matrix → Euler": lambda R, seq: pr.euler_from_matrix(R, *_pt3d_axes(seq)),
        }
    return libs


class Worst:
    """Largest error over the samples of one cell, and how many raised."""

    def __init__(self):
        self.err, self.raised = 0.0, 0

    def run(self, fn, measure):
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")  # scipy warns at gimbal lock; we measure
                got = fn()
        except Exception:  # noqa: BLE001  (a rejected input is a result here)
            self.raised += 1
            return
        self.err = max(self.err, measure(got))

    def __str__(self):
        s = "NaN/inf" if math.isinf(self.err) else (f"{self.err:.2f}" if self.err < 100 else f"{self.err:.3g}")
        return s + (f" ({self.raised} raise)" if self.raised else "")


ROT_FUNCS = [
    "quat → matrix",
    "matrix → quat",
    "axis-angle → matrix",
    "matrix → axis-angle",
    "rotvec → matrix",
    "matrix → rotvec",
]


def measure_rotations(libs, dtype, n, rng):
    """{(function, regime): {library: Worst}}."""
    out = {}
    for regime in ROT_REGIMES:
        inputs = rotation_inputs(regime, rng, n)
        Q, Rm, V, Th, Ax = (np.asarray(x, dtype=dtype).astype(F64) for x in inputs)  # what the library sees
        cells = {f: {lib: Worst() for lib in libs} for f in ROT_FUNCS}
        for q, R, v, th, ax in zip(Q, Rm, V, Th, Ax):
            ref_q, theta, axis, rotvec, _ = ref_of_matrix(R)
            ref_R_of_q = oracle.matrix_from_quat(q.tolist())
            ref_R_of_v = ref_matrix_of_rotvec(v)
            ref_R_of_aa = oracle.matrix_from_axis_angle(th, ax)[0]  # R(θ, ax/|ax|), exact
            # what a ROTVEC_FOR_AXIS_ANGLE library is given: fl(θ·a), the same
            # float64 product its call forms; the reference is its exact rotation
            ref_R_of_aa_rv = ref_matrix_of_rotvec(th * ax) if ROTVEC_FOR_AXIS_ANGLE & set(libs) else None
            for lib, f in libs.items():
                cells["quat → matrix"][lib].run(lambda: f["quat → matrix"](q), lambda g: err_abs(g, ref_R_of_q, dtype))
                cells["matrix → quat"][lib].run(lambda: f["matrix → quat"](R), lambda g: err_quat(g, ref_q, dtype))
                cells["matrix → axis-angle"][lib].run(
                    lambda: f["matrix → axis-angle"](R),
                    lambda g: max(err_angle(g[0], theta, dtype), err_axis(g[1], axis, theta, dtype)),
                )
                ref_aa = ref_R_of_aa_rv if lib in ROTVEC_FOR_AXIS_ANGLE else ref_R_of_aa
                cells["axis-angle → matrix"][lib].run(
                    lambda: f["axis-angle → matrix"](th, ax), lambda g: err_abs(g, ref_aa, dtype)
                )
                cells["rotvec → matrix"][lib].run(
                    lambda: f["rotvec → matrix"](v), lambda g: err_abs(g, ref_R_of_v, dtype)
                )
                cells["matrix → rotvec"][lib].run(
                    lambda: f["matrix → rotvec"](R), lambda g: err_rotvec(g, rotvec, theta, dtype)
                )
        for fn, row in cells.items():
            out[(fn, regime)] = row
    return out


def measure_euler(libs, dtype, n, rng):
    out = {}
    for seq in LOCKS:
        for regime in EULER_REGIMES:
            A = np.asarray(euler_inputs(seq, regime, rng, n), dtype=dtype).astype(F64)
            Rm = np.asarray(rk.matrix_from_euler(A, seq), dtype=dtype).astype(F64)
            fwd = {lib: Worst() for lib in libs}
            back = {lib: Worst() for lib in libs}
            for a, R in zip(A, Rm):
                ref_fwd = oracle.matrix_from_euler(a.tolist(), seq)
                ref_back = ref_of_matrix(R)[4]
                for lib, f in libs.items():
                    fwd[lib].run(lambda: f["Euler → matrix"](a, seq), lambda g: err_abs(g, ref_fwd, dtype))
                    back[lib].run(lambda: f["matrix → Euler"](R, seq), lambda g: err_roundtrip(g, seq, ref_back, dtype))
            out[(f"Euler {seq} → matrix", regime)] = fwd
            out[(f"matrix → Euler {seq} → matrix", regime)] = back
    return out


def check_conventions():
    """The peers' calls above mean what rigidkit's do (a wrong reading would
    show up as a huge error; fail loudly instead)."""
    rng = np.random.default_rng(1)
    q = rk.quat_normalize(rng.standard_normal(4))
    R = rk.matrix_from_quat(q)
    a = np.array([0.3, -0.4, 1.1])
    for name, f in libraries(F64).items():
        for seq in LOCKS:
            assert np.allclose(f["Euler → matrix"](a, seq), rk.matrix_from_euler(a, seq)), (name, seq)
        assert np.allclose(f["quat → matrix"](q), R), name
        assert np.allclose(f["matrix → rotvec"](R), rk.rotvec_from_matrix(R)), name


def table(results, libs):
    regimes = list(dict.fromkeys(r for _, r in results))
    funcs = list(dict.fromkeys(f for f, _ in results))
    lines = []
    head = "| conversion | regime | " + " | ".join(libs) + " |"
    lines += [head, "|---|---|" + "---:|" * len(libs)]
    for fn in funcs:
        for regime in regimes:
            if (fn, regime) in results:
                row = results[(fn, regime)]
                lines.append(f"| {fn} | {regime} | " + " | ".join(str(row[lib]) for lib in libs) + " |")
    return "\n".join(lines)


def header(n):
    try:
        commit = subprocess.run(
            ["git", "rev-parse", "--short", "HEAD"],
            check=False,
            capture_output=True,
            text=True,
            cwd=pathlib.Path(__file__).parent,
        ).stdout.strip()
    except OSError:
        commit = "?"
    now = datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%d %H:%M UTC")
    peers = []
    if scipy is not None:
        peers.append(f"SciPy {scipy.__version__}")
    if pytransform3d is not None:
        peers.append(f"pytransform3d {pytransform3d.__version__}")
    return (
        f"Run on {now}, rigidkit commit `{commit}`, {n} samples per regime, "
        f"Python {platform.python_version()}, NumPy {np.__version__}, {', '.join(peers)}, mpmath {mp.__version__}."
    )


def _lock_eps():
    """kLockEps, the kernels' gimbal-lock threshold in eps, read from the source."""
    src = pathlib.Path(__file__).resolve().parents[1] / "src/rigidkit/_kernels/euler.hpp"
    m = re.search(r"kLockEps\s*=\s*([0-9.eE+-]+)\s*;", src.read_text())
    return float(m.group(1))


def _fmt(x):
    return f"{x:.2f}" if x < 100 else f"{x:.3g}"


def _sci(x, digits=2):
    """x as 9.0e8, 2.7e3, 2.0e-7 (the page's style), or plainly from 0.01 to 100."""
    if 0.01 <= x < 100:
        return _fmt(x)
    m, e = f"{x:.{digits - 1}e}".split("e")
    return f"{m}e{int(e)}"


def _err(results, fn, regime, lib):
    return results[(fn, regime)][lib].err


def reading(r64, r32, libs):
    """The "Reading the tables" bullets, every number from this run."""
    rk_max = max(row["rigidkit"].err for row in r64.values())
    rk32_max = max(row["rigidkit"].err for row in r32.values()) if r32 else None
    aa_small = _err(r64, "axis-angle → matrix", "θ = 1e-8", "rigidkit")
    aa_small_peer = min(_err(r64, "axis-angle → matrix", "θ = 1e-8", lib) for lib in libs if lib != "rigidkit")
    out = [
        f"- **rigidkit is {'within' if rk_max <= 4 else 'NOT within'} 4 eps everywhere** "
        f"({_fmt(rk_max)} eps at most here). Its",
        "  axis-angle and rotation-vector → matrix rows used to reach 5.6 eps (random)",
        "  and 4.5–5.3 eps near π: the diagonal was R_ii = 1 − (1 − r_i²) C with",
        "  C = 1 − cos θ ≈ 2 for large θ, a product up to 2 in size (an ulp of 2 eps)",
        "  rounded and then subtracted from 1, on an axis normalised with three",
        "  roundings. It is now R_ii = (a_i² + (a_j² + a_k²) cos θ)/|a|² on the axis",
        "  as given, every term at most |a|² and |a|²'s rounding counted once",
        "  (`matrix_from_axis_terms` in `axis_angle.hpp`); `matrix_from_quat` likewise",
        "  divides each entry once by |q|². The price is at θ = 1e-8, where the",
        f"  diagonal ≈ 1 is now within {_fmt(aa_small)} eps instead of the peers' {_fmt(aa_small_peer)}",
        "  (the off-diagonal entries ≈ ±r_k θ keep full relative accuracy).",
        "  `tests/test_axis_angle.py` sweeps 2000 axes per regime (unit and of",
        "  norm 1e-3..1e3) for these conversions, which the former grid of 4 random",
        "  axes could not catch.",
    ]
    if rk32_max is not None:
        out[-1] += f" Float32 input, computed in double and rounded once, is within {_fmt(rk32_max)} eps of float32."
    peers = [lib for lib in ("scipy", "pytransform3d") if lib in libs]
    if peers:
        euler = [(seq, rg) for seq in LOCKS for rg in EULER_REGIMES]
        near = {rg: max(_err(r64, f"matrix → Euler {seq} → matrix", rg, lib) for seq in LOCKS for lib in peers)
                for rg in ("lock − 1e-7", "lock − 1e-12")}
        eps64 = float(np.finfo(F64).eps)
        rk_lock = max(
            _err(r64, f"matrix → Euler {seq} → matrix", rg, "rigidkit") for seq, rg in euler if rg != "random"
        )
        out += [
            f"- **Near gimbal lock {' and '.join(peers)} give angles that do not rebuild",
            "  R.** They test whether the middle angle is within 1e-7 of the lock and, if",
            "  so, set the third angle to zero (scipy also warns \"Gimbal lock detected\").",
            "  That is right at the lock, but 1e-7 away the rotation still determines",
            "  all three angles, and dropping the third one costs up to twice the distance",
            f"  to the lock: {_sci(near['lock − 1e-7'])} eps ({_sci(near['lock − 1e-7'] * eps64)}) at 1e-7, "
            f"{_sci(near['lock − 1e-12'])} eps ({_sci(near['lock − 1e-12'] * eps64)}) at 1e-12. rigidkit's",
            f"  threshold is {_lock_eps():g} eps of the dtype (`kLockEps` in `euler.hpp`, `Status.GIMBAL_LOCK`),",
            f"  and at and near the lock its round trips rebuild R to {_fmt(rk_lock)} eps.",
        ]
    if "pytransform3d" in libs:
        pt = {rg: _err(r64, "matrix → axis-angle", rg, "pytransform3d") for rg in ROT_REGIMES}
        out += [
            "- **pytransform3d's axis-angle near π.** `axis_angle_from_matrix` reads the",
            "  axis from the skew part, R − Rᵀ = 2 sin θ S(r), whose relative error grows",
            f"  like eps / sin θ as θ → π ({_fmt(pt['random'])} eps over random rotations, from the few",
            "  that come close to π); within 1e-6 of π it switches to the diagonal,",
            "  |r_i| = √((R_ii + 1)/2), where R_ii + 1 cancels for a small component and",
            f"  its error grows like eps / |r_i|: {_sci(pt['θ = π − 1e-8'])} eps at π − 1e-8 and "
            f"{_sci(pt['θ = fl(π)'])} eps at",
            "  fl(π). rigidkit goes through Shepperd's quaternion, which picks the",
            "  largest component and never divides by a small quantity; scipy does the same.",
        ]
    out += [
        "- **Small angles.** All three libraries get θ = 1e-8 right through their",
        "  quaternion or atan2 paths. The formula the lecture warns about,",
        "  θ = arccos((tr R − 1)/2), gives 0 for every one of the θ = 1e-8 matrices",
        "  (cos θ rounds to 1 below θ ≈ 1e-8), a relative error of 100 % (see",
        "  [the tour](tour.md#axis-angle-the-inverse-problem)).",
    ]
    if "scipy" in libs:
        split = _err(r64, "matrix → axis-angle", "θ = π − 1e-8", "scipy")
        own = _err(r64, "matrix → rotvec", "θ = π − 1e-8", "scipy")
        rt = max(_err(r64, f"matrix → Euler {seq} → matrix", "random", "scipy") for seq in LOCKS)
        aa = max(_err(r64, "axis-angle → matrix", rg, "scipy") for rg in ROT_REGIMES)
        out += [
            f"- scipy's matrix → axis-angle row at π − 1e-8 ({_fmt(split)} eps, against {_fmt(own)} eps for its",
            "  rotation vector there) is the cost of splitting its rotation vector into",
            f"  norm and direction, not of scipy's kernel; its axis-angle → matrix rows ({_fmt(aa)} eps at",
            "  most) are scored against the exact rotation of the rotation vector fl(θ r) it",
            f"  was given; its Euler round trip away from the lock reaches {_fmt(rt)} eps.",
        ]
    return "\n".join(out)


def write_docs(path, blocks):
    """Replace each ``<!-- bench_accuracy: NAME -->`` … ``<!-- /bench_accuracy: NAME -->``
    block of the page with this run's text."""
    path = pathlib.Path(path)
    text = path.read_text()
    for name, body in blocks.items():
        tag = re.escape(name)
        pat = re.compile(rf"(<!-- bench_accuracy: {tag} -->\n).*?(\n<!-- /bench_accuracy: {tag} -->)", re.S)
        if not pat.search(text):
            raise SystemExit(f"{path}: no <!-- bench_accuracy: {name} --> block")
        text = pat.sub(lambda m: m.group(1) + body + m.group(2), text)
    path.write_text(text)
    print(f"wrote {', '.join(blocks)} into {path}", file=sys.stderr)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("-n", type=int, default=1000, help="samples per regime (default 1000)")
    ap.add_argument("--quick", action="store_true", help="smoke run: 10 samples per regime")
    ap.add_argument("--seed", type=int, default=2026)
    ap.add_argument("--no-float32", action="store_true", help="skip rigidkit's float32 tables")
    ap.add_argument("--write-docs", metavar="PAGE", help="rewrite the generated blocks of PAGE (docs/accuracy.md)")
    ap.add_argument("--machine", default="", help="a sentence naming the machine, for the page")
    args = ap.parse_args(argv)
    n = 10 if args.quick else args.n
    check_conventions()
    t0 = time.perf_counter()
    parts = [header(n)]
    if args.machine:
        parts[0] += "\n" + args.machine
    parts[0] += (
        "\nThe numbers are maxima over random draws: another seed or more samples moves them by a few tenths of an eps."
    )
    parts.append("Max error in eps of float64 (2.2e-16), over all samples of a regime:")
    libs = libraries(F64)
    r64 = measure_rotations(libs, F64, n, np.random.default_rng(args.seed))
    parts.append(table(r64, libs))
    res = measure_euler(libs, F64, n, np.random.default_rng(args.seed + 1))
    parts.append(table(res, libs))
    r64.update(res)
    r32 = {}
    if not args.no_float32:
        parts.append(
            "rigidkit on float32 input, max error in eps of float32 (1.2e-7); "
            "scipy and pytransform3d compute in float64 only:"
        )
        libs32 = libraries(F32)
        r32 = measure_rotations(libs32, F32, n, np.random.default_rng(args.seed))
        r32.update(measure_euler(libs32, F32, n, np.random.default_rng(args.seed + 1)))
        parts.append(table(r32, libs32))
    results = "\n\n".join(parts)
    notes = reading(r64, r32, libs)
    print(results)
    print()
    print(notes)
    if args.write_docs:
        write_docs(args.write_docs, {"results": results, "reading": notes})
    print(f"({time.perf_counter() - t0:.0f} s)", file=sys.stderr)


if __name__ == "__main__":
    main()
