"""Broad accuracy sweep of the axis-angle family's direct conversions.

A quick companion of bench_accuracy.py for many samples: the reference is
computed in NumPy's long double (x87 80-bit on x86-64: a 64-bit significand,
2^-64 ≈ 1/4096 of a float64 eps; every reference operation rounds at that
level, so the reference is good to about 0.001 float64 eps), vectorised, so
that tens of thousands of inputs per regime take seconds.  Where long double
is only double (Windows, macOS on ARM) the script refuses to run.  The test
suite's oracle (tests/oracle.py, mpmath at 50 digits) is the authority; this
script only finds the worst cases fast.

Errors, in eps of the dtype, worst over the regime:
- matrices: absolute error of an entry ("abs"), and relative to the size of
  the entry's terms ("terms", as tests/oracle.rel_err_entries_eps: near θ = 0
  an off-diagonal entry ≈ ±r_k θ must keep its relative accuracy; for
  rotation vectors only where θ < 1);
- quaternions: absolute error of a component, up to the sign of q;
- rotated vectors: max component error / |v|.

    python benchmarks/measure_axis_angle.py            # 20000 axes per regime
    python benchmarks/measure_axis_angle.py -n 2000
"""

from __future__ import annotations

import argparse
import math

import numpy as np

import rigidkit as rk

LD = np.longdouble
if np.finfo(LD).nmant < 63:  # pragma: no cover - platform dependent
    raise SystemExit("long double is not extended precision here: use bench_accuracy.py (mpmath)")

PI_LD = LD("3.14159265358979323846264338327950288")


def angles(regime, rng, n):
    u = rng.uniform(0.5, 2.0, n)
    return {
        "uniform": rng.uniform(0.0, math.pi, n),
        "1e-8": 1e-8 * u,
        "pi-1e-4": math.pi - 1e-4 * u,
        "pi-1e-8": math.pi - 1e-8 * u,
        "fl(pi)": np.full(n, math.pi),
        "pi-1e-16..1e-1": math.pi - 10.0 ** rng.uniform(-16, -1, n),
    }[regime]


REGIMES = ["uniform", "1e-8", "pi-1e-4", "pi-1e-8", "fl(pi)", "pi-1e-16..1e-1"]


def unit_axes(rng, n):
    a = rng.standard_normal((n, 3))
    return a / np.linalg.norm(a, axis=-1, keepdims=True)


def ld(x):
    return np.asarray(x, dtype=np.float64).astype(LD)


def ld_unit(a):
    a = ld(a)
    m = np.abs(a).max(axis=-1, keepdims=True)
    a = a / m  # rounds at 2^-64 (for axes of norm 1e-3..1e3: no overflow either way)
    return a / np.sqrt((a * a).sum(axis=-1, keepdims=True))


def ref_matrix(theta, r):
    """R(θ, r) and the size of each entry's terms, in long double."""
    return ref_matrix_ld(ld(theta), r)


def errs_matrix(got, R, S, dtype):
    eps = LD(float(np.finfo(dtype).eps))
    d = abs(ld(got.reshape(-1, 9)) - R)
    tiny = LD(float(np.finfo(dtype).tiny))
    return float((d / eps).max()), float((d / (np.maximum(S, tiny) * eps)).max())


def err_quat(got, ref, dtype):
    """Absolute error of a component, up to the sign of q (at w ≈ 0, and for
    angles rounded beyond π, the canonical sign is the other one)."""
    eps = LD(float(np.finfo(dtype).eps))
    g = ld(got)
    d = np.minimum(abs(g - ref).max(-1), abs(g + ref).max(-1))
    return float((d / eps).max())


def measure(n, seed=0):
    rows = []
    for dtype in (np.float64, np.float32):
        eps = LD(float(np.finfo(dtype).eps))
        for regime in REGIMES:
            rng = np.random.default_rng([seed, REGIMES.index(regime)])
            theta = angles(regime, rng, n).astype(dtype)
            u = unit_axes(rng, n)
            k = 10.0 ** rng.uniform(-3, 3, (n, 1))
            for kind, axis in (("unit", u.astype(dtype)), ("non-unit", (u * k).astype(dtype))):
                r = ld_unit(axis)
                R, S = ref_matrix(theta, r)
                rows.append((dtype, regime, kind, "matrix_from_axis_angle", *errs_matrix(rk.matrix_from_axis_angle(theta, axis), R, S, dtype)))
                v = (rng.standard_normal((n, 3)) * 10.0 ** rng.integers(-3, 4, (n, 1))).astype(dtype)
                out = ld(rk.axis_angle_apply(theta, axis, v))
                vl = ld(v)
                ref = (R.reshape(-1, 3, 3) @ vl[..., None])[..., 0]
                nv = np.sqrt((vl * vl).sum(-1))
                e = float((abs(out - ref).max(-1) / (nv * eps)).max())
                rows.append((dtype, regime, kind, "axis_angle_apply", e, e))
                t = ld(theta)
                qref = np.concatenate([np.cos(t / 2)[:, None], np.sin(t / 2)[:, None] * r], axis=-1)
                e = err_quat(rk.quat_from_axis_angle(theta, axis), qref, dtype)
                rows.append((dtype, regime, kind, "quat_from_axis_angle", e, e))
                # matrix_from_quat of the rounded quaternion (unit and scaled by 10^±3)
                qin = (qref.astype(np.float64) * (1.0 if kind == "unit" else k)).astype(dtype)
                Rq = ref_matrix_of_quat(qin)
                rows.append((dtype, regime, kind, "matrix_from_quat", *errs_matrix(rk.matrix_from_quat(qin), Rq, np.ones_like(Rq), dtype)))
            # rotation vectors θ u
            rv = (theta.astype(np.float64)[:, None] * u).astype(dtype)
            vl = ld(rv)
            tl = np.sqrt((vl * vl).sum(-1))
            safe = np.where(tl > 0, tl, 1)[:, None]
            r = vl / safe
            R, S = ref_matrix_ld(tl, r)
            # The rounding of θ = |v| moves an entry by up to |dR/dθ| ulp(θ)/2 ≈ eps
            # near π whatever the size of its terms: relative to the terms only
            # for θ < 1, absolute beyond (as tests/test_oracle's transform_exp).
            S = np.where((tl < 1)[:, None], S, LD(1))
            rows.append((dtype, regime, "rotvec", "matrix_from_rotvec", *errs_matrix(rk.matrix_from_rotvec(rv), R, S, dtype)))
            qref = np.concatenate([np.cos(tl / 2)[:, None], np.sin(tl / 2)[:, None] * r], axis=-1)
            e = err_quat(rk.quat_from_rotvec(rv), qref, dtype)
            rows.append((dtype, regime, "rotvec", "quat_from_rotvec", e, e))
    return rows


def ref_matrix_ld(t, r):
    """R(θ, r) and the size of each entry's terms, θ and r in long double."""
    sh, ch = np.sin(t / 2), np.cos(t / 2)
    C, s = 2 * sh * sh, 2 * sh * ch
    x, y, z = r[..., 0], r[..., 1], r[..., 2]
    R = np.stack(
        [1 - (y * y + z * z) * C, x * y * C - z * s, x * z * C + y * s,
         x * y * C + z * s, 1 - (x * x + z * z) * C, y * z * C - x * s,
         x * z * C - y * s, y * z * C + x * s, 1 - (x * x + y * y) * C], axis=-1)  # fmt: skip
    one = np.ones_like(x)
    S = np.stack(
        [one, abs(x * y * C) + abs(z * s), abs(x * z * C) + abs(y * s),
         abs(x * y * C) + abs(z * s), one, abs(y * z * C) + abs(x * s),
         abs(x * z * C) + abs(y * s), abs(y * z * C) + abs(x * s), one], axis=-1)  # fmt: skip
    return R, S


def ref_matrix_of_quat(q):
    q = ld(q)
    q = q / np.sqrt((q * q).sum(-1, keepdims=True))
    w, x, y, z = q[:, 0], q[:, 1], q[:, 2], q[:, 3]
    return np.stack(
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y),
         2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
         2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], axis=-1)  # fmt: skip


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("-n", type=int, default=20000, help="axes per regime")
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    rows = measure(args.n, args.seed)
    print(f"worst error in eps of the dtype, {args.n} inputs per regime; matrices: abs / terms-relative")
    funcs = list(dict.fromkeys(r[3] for r in rows))
    for dtype in (np.float64, np.float32):
        print(f"\n## {np.dtype(dtype).name}\n")
        print("| function | axes | " + " | ".join(REGIMES) + " |")
        print("|---|---|" + "---|" * len(REGIMES))
        for f in funcs:
            for kind in ("unit", "non-unit", "rotvec"):
                cells = {r[1]: r for r in rows if r[0] is dtype and r[3] == f and r[2] == kind}
                if not cells:
                    continue
                fmt = (lambda r: f"{r[4]:.2f} / {r[5]:.2f}") if f.startswith("matrix") else (lambda r: f"{r[4]:.2f}")
                print(f"| {f} | {kind} | " + " | ".join(fmt(cells[g]) for g in REGIMES) + " |")


if __name__ == "__main__":
    main()
