"""rigidkit.scipy.Rotation against scipy.spatial.transform.Rotation (issue 14 item 4).

The drop-in layer's promise: the same scipy statements, with only the import
changed, run at least 5x faster on single rotations (construction and one
conversion, composition, application) and at least 3x faster at N = 1e6.
Every statement below runs verbatim on both classes (``R`` is one or the
other), side by side in one process, float64, the repeats of the two
interleaved (``bench_foundation.time_stmts``: the minimum over repeats of
the mean over enough loops to fill a repeat), reported as ratios (scipy's
time / rigidkit.scipy's; > 1 means rigidkit is faster).

Threads: scipy is single-threaded.  Each thread count of rigidkit (1, and
all logical processors) runs in its own interpreter with
RIGIDKIT_NUM_THREADS set before rigidkit is imported; single rotations run
on one thread whatever the setting.  The one-thread ratio is the
like-for-like one, the all-thread ratio what a user gets by default.

Before timing, each row's two results are checked to be the same (rebuilt
as rotation matrices, or compared as vectors and angles, within AGREE_EPS
eps, element by element); a failure names the row and exits with status 1.
``--mutate ROW`` spoils one row's rigidkit result on purpose and must exit
1.  Nothing here asserts anything about times.

    python benchmarks/bench_scipy.py                  # N = 1 and N = 1e6, 1 and all threads
    python benchmarks/bench_scipy.py --quick          # smoke run (N = 1e4)
    python benchmarks/bench_scipy.py --write-tables   # the section of benchmarks/README.md
    python benchmarks/bench_scipy.py --check-only --mutate compose   # must exit 1
"""

from __future__ import annotations

import argparse
import json
import os
import re
import subprocess
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))

# (row, statement, kind of result, target at N = 1, target at N = 1e6).
# ``R`` is the Rotation class under test; ``q`` scalar-last quaternions (not
# normalised: scipy normalises them), ``M`` rotation matrices, ``e``
# xyz angles, ``rv`` rotation vectors, ``a``/``b`` rotations of the class,
# ``v`` vectors.
CASES = [
    ("from_quat + as_matrix", "R.from_quat(q).as_matrix()", "matrix", 5, 3),
    ("from_euler + as_quat", "R.from_euler('xyz', e).as_quat()", "quat", 5, 3),
    ("from_matrix + as_rotvec", "R.from_matrix(M).as_rotvec()", "rotvec", 5, 3),
    ("from_rotvec + as_quat", "R.from_rotvec(rv).as_quat()", "quat", 5, 3),
    ("compose", "a * b", "object", 5, 3),
    ("apply", "a.apply(v)", "vector", 5, 3),
    ("apply(inverse=True)", "a.apply(v, inverse=True)", "vector", None, None),
    ("inv", "a.inv()", "object", None, None),
    ("as_euler", "a.as_euler('zyx')", "euler_zyx", None, None),
    ("magnitude", "a.magnitude()", "angle", None, None),
]
ROWS = [c[0] for c in CASES]
# Two correct float64 results of one of these operations differ by a few eps
# (rigidkit's budget is 4 eps, scipy's of the same order; rebuilding a
# quaternion, rotation vector or angles as a matrix rounds a few times
# more): 32 eps, as bench_objects.py.  A real defect (a transposed matrix, a
# wrong sign, a component order mixed up) is orders of magnitude larger;
# --mutate spoils one row by 256 eps.
AGREE_EPS = 32.0
MUTATE_EPS = 256.0
EPS = float(np.finfo(np.float64).eps)


def make_namespace(R, n, seed=7):
    """The inputs of CASES, the same numbers for either class; n = 0 is one
    rotation (shape ()), else batches of n."""
    from scipy.spatial.transform import Rotation as SR

    rng = np.random.default_rng(seed)
    shape = () if n == 0 else (n,)
    q = rng.normal(size=shape + (4,))
    ref = SR.from_quat(q)
    return dict(
        R=R,
        q=q,
        M=ref.as_matrix(),
        e=rng.uniform(-1.5, 1.5, size=shape + (3,)),
        rv=ref.as_rotvec(),
        a=R.from_quat(q),
        b=R.from_quat(rng.normal(size=shape + (4,))),
        v=rng.normal(size=shape + (3,)),
    )


def rebuild(kind, out):
    """What a result stands for, by one rule for both libraries: rotation
    matrices for rotations (so a quaternion's sign cannot matter), the
    array itself for vectors and angles."""
    from scipy.spatial.transform import Rotation as SR

    if kind == "object":
        return np.asarray(out.as_matrix())
    out = np.asarray(out, dtype=np.float64)
    if kind == "quat":
        return SR.from_quat(out).as_matrix()
    if kind == "rotvec":
        return SR.from_rotvec(out).as_matrix()
    if kind == "euler_zyx":
        return SR.from_euler("zyx", out).as_matrix()
    return out


def discrepancy(kind, x, y):
    """The largest discrepancy over the elements, in eps: ‖X − Y‖_F/√2 for
    rotation matrices (the angle between them, to within θ³/24), ‖u − v‖/‖v‖
    for vectors, |x − y| (radians) for angles."""
    x, y = np.asarray(x, dtype=np.float64), np.asarray(y, dtype=np.float64)
    if x.shape != y.shape:
        return float("inf")
    if kind in ("matrix", "quat", "rotvec", "euler_zyx", "object"):
        d = np.linalg.norm(x - y, axis=(-2, -1)) / np.sqrt(2.0)
    elif kind == "vector":
        d = np.linalg.norm(x - y, axis=-1) / np.linalg.norm(y, axis=-1)
    else:
        d = np.abs(x - y)
    d = np.asarray(d)
    return float(np.max(d)) / EPS if np.all(np.isfinite(d)) else float("inf")


def check_agreement(n, mutate=None):
    """Every row gives the same result on both classes; exits 1 naming each
    row that does not.  Returns {row: discrepancy in eps}."""
    from scipy.spatial.transform import Rotation as SR

    import rigidkit.scipy as rks

    ours, theirs = make_namespace(rks.Rotation, n), make_namespace(SR, n)
    errs, failed = {}, []
    for name, stmt, kind, *_ in CASES:
        x = rebuild(kind, eval(stmt, ours))
        if name == mutate:
            x = np.array(x, copy=True)
            x.reshape(-1)[::3] *= 1 + MUTATE_EPS * EPS
        errs[name] = err = discrepancy(kind, x, rebuild(kind, eval(stmt, theirs)))
        if not err <= AGREE_EPS:
            failed.append(name)
            print(f"FAILED: rigidkit.scipy and scipy disagree on {name!r} (N = {n or 1}): {err:.3g} eps > "
                  f"{AGREE_EPS:g} eps", file=sys.stderr)  # fmt: skip
    if failed:
        sys.exit(1)
    return errs


def time_rows(n, repeats, min_time):
    """{row: (t rigidkit.scipy, t scipy)} in seconds, batch size n (0: one rotation)."""
    from bench_foundation import time_stmts
    from scipy.spatial.transform import Rotation as SR

    import rigidkit.scipy as rks

    ours, theirs = make_namespace(rks.Rotation, n), make_namespace(SR, n)
    ns = {**{f"o_{k}": v for k, v in ours.items()}, **{f"s_{k}": v for k, v in theirs.items()}}
    # The same statement on each side: its names prefixed o_ / s_.
    names = re.compile(r"\b(" + "|".join(sorted(ours, key=len, reverse=True)) + r")\b")
    out = {}
    for name, stmt, *_ in CASES:
        o = names.sub(lambda m: "o_" + m.group(1), stmt)
        s = names.sub(lambda m: "s_" + m.group(1), stmt)
        out[name] = tuple(time_stmts([o, s], ns, repeats, min_time))
    return out


def in_subprocess(threads, n, repeats, min_time):
    """time_rows(n) in a fresh interpreter with RIGIDKIT_NUM_THREADS=threads."""
    env = dict(os.environ, RIGIDKIT_NUM_THREADS=str(threads))
    cmd = [sys.executable, os.path.abspath(__file__), "--child", str(n), str(repeats), str(min_time)]
    res = subprocess.run(cmd, env=env, capture_output=True, text=True, cwd=HERE, check=False)
    if res.returncode:
        sys.exit(res.stderr or f"child exited with status {res.returncode}")
    return json.loads(res.stdout.strip().splitlines()[-1])


def fmt_n(n):
    e = int(round(np.log10(n)))
    return f"1e{e}" if 10**e == n else str(n)


def table(single, large, big, info):
    """The markdown section of benchmarks/README.md."""
    from bench_foundation import mtime

    threads = sorted(large)
    cols = [f"N = {fmt_n(big)}, rigidkit on {t} thread{'s' if t > 1 else ''}" for t in threads]
    lines = [
        f"Measured {info['date']} at commit {info['commit']} on {info['machine']}; {info['versions']}; "
        f"load average before the run {info['load']}. float64; scipy on one thread in every column. "
        f"Ratios are scipy's time / rigidkit.scipy's (> 1: rigidkit faster); the targets are issue 14's "
        "(≥ 5× on one rotation, ≥ 3× at N = 1e6, for construction + one conversion, compose and apply).",
        "",
        "| statement (the same for both) | one rotation: rigidkit.scipy | scipy | ratio | "
        + " | ".join(f"{c}: ratio" for c in cols) + " | target |",
        "|---|---:|---:|---:|" + "---:|" * len(cols) + "---|",
    ]
    missed = []
    for name, stmt, _, t1, tn in CASES:
        o, s = single[name]
        row = f"| `{stmt}` | {mtime(o)} | {mtime(s)} | {s / o:.1f}× |"
        for t in threads:
            lo, ls = large[t][name]
            row += f" {ls / lo:.1f}× |"
        if t1 is None:
            row += " |"
        else:
            best = max(large[t][name][1] / large[t][name][0] for t in threads)
            one = large[threads[0]][name][1] / large[threads[0]][name][0]
            ok1, okn = s / o >= t1, best >= tn
            row += f" {t1}× / {tn}×: {'met' if ok1 else 'missed'} / {'met' if okn else 'missed'}"
            row += "" if one >= tn or not okn else " (all threads only)"
            row += " |"
            if not (ok1 and okn):
                missed.append(name)
        lines.append(row)
    lines.append("")
    lines.append(
        "Rows that miss a target: " + (", ".join(missed) if missed else "none") + ". "
        "(`python benchmarks/bench_scipy.py --write-tables` regenerates this section.)"
    )
    return "\n".join(lines)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--quick", action="store_true", help="smoke run: N = 1e4, short repeats")
    p.add_argument("--n", type=int, default=10**6, help="batch size of the batch rows")
    p.add_argument("--repeats", type=int, default=5)
    p.add_argument("--min-time", type=float, default=0.1)
    p.add_argument("--check-only", action="store_true")
    p.add_argument("--mutate", choices=ROWS)
    p.add_argument("--write-tables", action="store_true")
    p.add_argument("--child", nargs=3, help=argparse.SUPPRESS)
    args = p.parse_args(argv)
    sys.path.insert(0, HERE)
    if args.child:
        n, repeats, min_time = int(args.child[0]), int(args.child[1]), float(args.child[2])
        check_agreement(n)
        print(json.dumps(time_rows(n, repeats, min_time)))
        return 0
    big = 10**4 if args.quick else args.n
    for n in (0, 1000):
        check_agreement(n, args.mutate)
    if args.check_only:
        print(f"agreement: every row within {AGREE_EPS:g} eps (N = 1 and N = 1000)")
        return 0
    repeats, min_time = (2, 0.02) if args.quick else (args.repeats, args.min_time)
    from bench_foundation import fmt_time, header, run_info, write_section

    header(np.float64)
    info = run_info(np.float64, "bench_scipy")
    single = time_rows(0, repeats, min_time)
    threads = sorted({1, os.cpu_count() or 1})
    large = {t: in_subprocess(t, big, repeats, min_time) for t in threads}
    print(f"\n{'row':24s} {'rk.scipy':>10s} {'scipy':>10s} {'ratio':>7s}"
          + "".join(f" {f'N={fmt_n(big)},{t}thr':>13s}" for t in threads))  # fmt: skip
    for name, *_ in CASES:
        o, s = single[name]
        print(f"{name:24s} {fmt_time(o):>10s} {fmt_time(s):>10s} {s / o:6.1f}x"
              + "".join(f" {large[t][name][1] / large[t][name][0]:12.1f}x" for t in threads))  # fmt: skip
    text = table(single, large, big, info)
    if args.write_tables:
        write_section(os.path.join(HERE, "README.md"), "scipy-layer", text)
        print("\nwrote benchmarks/README.md (section scipy-layer)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
