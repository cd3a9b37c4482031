"""Time rigidkit against scipy.spatial.transform.Rotation, side by side.

Four operations (quat -> matrix, matrix -> quat, quaternion composition,
rotating vectors) at several batch sizes N, all in this one process, so that
both libraries see the same machine state.  Every time is the minimum over
several repeats of the mean over enough loops to fill a repeat (timeit's
autorange), i.e. the least-disturbed estimate of one call.

For the largest N the script also reports

- the fraction of the memory-bandwidth limit reached: the time NumPy takes to
  copy as many bytes as the operation must move (its inputs plus its output),
  divided by rigidkit's time;
- the peak memory traced by ``tracemalloc`` during one rigidkit call, next to
  the size of the output.

Nothing here asserts anything about the times: it measures and prints.

    python benchmarks/bench_foundation.py            # full run
    python benchmarks/bench_foundation.py --quick    # smoke run
    python benchmarks/bench_foundation.py --sizes 1 1000 --dtype float32
"""

from __future__ import annotations

import argparse
import datetime
import os
import platform
import subprocess
import sys
import timeit
import tracemalloc
from dataclasses import dataclass

import numpy as np
import scipy
from scipy.spatial.transform import Rotation

import rigidkit as rk
from rigidkit._kernels import _gufuncs as gu


@dataclass(frozen=True)
class Case:
    """One operation.  Each statement is timed with ``timeit`` in the
    namespace built by :func:`make_data`.

    ``scipy_full`` is the whole user-visible scipy call (construction of the
    Rotation included), ``scipy_core`` the same work with the Rotation objects
    already built; for matrix -> quat, where there is nothing to prebuild, it
    is scipy's default ``from_matrix`` (without ``assume_valid``), which like
    rigidkit's does not take its input on trust.
    ``target`` names the scipy variant the throughput target compares with.
    ``raw`` calls the compiled gufunc directly (no dispatch, no error state),
    ``raw_out`` does the same into a preallocated output.
    """

    name: str
    rigidkit: str
    scipy_full: str
    scipy_core: str
    core_label: str
    target: str  # "full" or "core"
    raw: str
    raw_out: str
    inputs: tuple[str, ...]  # names of the rigidkit inputs (for the byte count)
    output: tuple[str, ...]  # names of preallocated buffers shaped like rigidkit's outputs
    group: str = "foundation"


ALL_CASES = [
    Case(
        name="quat -> matrix",
        rigidkit="rk.matrix_from_quat(q)",
        scipy_full="Rotation.from_quat(q_s).as_matrix()",
        scipy_core="r.as_matrix()",
        core_label="as_matrix only",
        target="full",
        raw="gu.matrix_from_quat(q)",
        raw_out="gu.matrix_from_quat(q, out=out_R)",
        inputs=("q",),
        output=("out_R",),
    ),
    Case(
        name="matrix -> quat",
        rigidkit="rk.quat_from_matrix(R)",
        scipy_full="Rotation.from_matrix(R, assume_valid=True).as_quat()",
        scipy_core="Rotation.from_matrix(R).as_quat()",
        core_label="without assume_valid",
        target="full",
        raw="gu.quat_from_matrix(R, tol)",
        raw_out="gu.quat_from_matrix(R, tol, out=out_q)",
        inputs=("R",),
        output=("out_q",),
    ),
    Case(
        name="quat_mul",
        rigidkit="rk.quat_mul(p, q)",
        scipy_full="Rotation.from_quat(p_s) * Rotation.from_quat(q_s)",
        scipy_core="r1 * r",
        core_label="prebuilt r1 * r2",
        target="core",
        raw="gu.quat_mul(p, q)",
        raw_out="gu.quat_mul(p, q, out=out_q)",
        inputs=("p", "q"),
        output=("out_q",),
    ),
    Case(
        name="quat_apply",
        rigidkit="rk.quat_apply(q, v)",
        scipy_full="Rotation.from_quat(q_s).apply(v)",
        scipy_core="r.apply(v)",
        core_label="prebuilt r.apply(v)",
        target="core",
        raw="gu.quat_apply(q, v)",
        raw_out="gu.quat_apply(q, v, out=out_v)",
        inputs=("q", "v"),
        output=("out_v",),
    ),
]

ALL_CASES += [
    Case(
        name="axis-angle -> R",
        rigidkit="rk.matrix_from_axis_angle(angle, axis)",
        scipy_full="Rotation.from_rotvec(angle[..., None] * axis).as_matrix()",
        scipy_core="Rotation.from_rotvec(rotvec).as_matrix()",
        core_label="from a prebuilt rotvec",
        target="full",
        raw="gu.matrix_from_axis_angle(angle, axis)",
        raw_out="gu.matrix_from_axis_angle(angle, axis, out=out_R)",
        inputs=("angle", "axis"),
        output=("out_R",),
        group="axis-angle",
    ),
    Case(
        name="R -> axis-angle",
        rigidkit="rk.axis_angle_from_matrix(R)",
        scipy_full="Rotation.from_matrix(R, assume_valid=True).as_rotvec()",
        scipy_core="Rotation.from_matrix(R).as_rotvec()",
        core_label="without assume_valid",
        target="full",
        raw="gu.axis_angle_from_matrix(R, tol)",
        raw_out="gu.axis_angle_from_matrix(R, tol, out=(out_angle, out_v))",
        inputs=("R",),
        output=("out_angle", "out_v"),
        group="axis-angle",
    ),
    Case(
        name="rotvec -> R",
        rigidkit="rk.matrix_from_rotvec(rotvec)",
        scipy_full="Rotation.from_rotvec(rotvec).as_matrix()",
        scipy_core="r.as_matrix()",
        core_label="as_matrix only",
        target="full",
        raw="gu.matrix_from_rotvec(rotvec)",
        raw_out="gu.matrix_from_rotvec(rotvec, out=out_R)",
        inputs=("rotvec",),
        output=("out_R",),
        group="axis-angle",
    ),
    Case(
        name="R -> rotvec",
        rigidkit="rk.rotvec_from_matrix(R)",
        scipy_full="Rotation.from_matrix(R, assume_valid=True).as_rotvec()",
        scipy_core="r.as_rotvec()",
        core_label="as_rotvec only",
        target="full",
        raw="gu.rotvec_from_matrix(R, tol)",
        raw_out="gu.rotvec_from_matrix(R, tol, out=out_v)",
        inputs=("R",),
        output=("out_v",),
        group="axis-angle",
    ),
]

for _seq, _label in (("ZYX", "ZYX"), ("zxz", "zxz")):
    ALL_CASES += [
        Case(
            name=f"euler {_label} -> R",
            rigidkit=f"rk.matrix_from_euler(euler, {_seq!r})",
            scipy_full=f"Rotation.from_euler({_seq!r}, euler).as_matrix()",
            scipy_core=f"Rotation.from_euler({_seq!r}, euler)",
            core_label="from_euler only",
            target="full",
            raw=f"rk.matrix_from_euler(euler, {_seq!r})",
            raw_out=f"rk.matrix_from_euler(euler, {_seq!r})",
            inputs=("euler",),
            output=("out_R",),
            group="euler",
        ),
        Case(
            name=f"R -> euler {_label}",
            rigidkit=f"rk.euler_from_matrix(R, {_seq!r})",
            scipy_full=f"Rotation.from_matrix(R, assume_valid=True).as_euler({_seq!r})",
            scipy_core=f"r.as_euler({_seq!r})",
            core_label="as_euler only",
            target="full",
            raw=f"rk.euler_from_matrix(R, {_seq!r})",
            raw_out=f"rk.euler_from_matrix(R, {_seq!r})",
            inputs=("R",),
            output=("out_v",),
            group="euler",
        ),
    ]

CASES = list(ALL_CASES)  # the operations timed (see --group)

# Targets from the foundation milestone: throughput at the largest N, and the
# cost of a single call.
TARGET_BATCH = 3.0
TARGET_SINGLE = 5.0


def unit_quats(rng, n, dtype):
    """n random unit quaternions, scalar-first; a single (4,) one for n == 1."""
    q = rng.standard_normal((n, 4))
    q /= np.linalg.norm(q, axis=-1, keepdims=True)
    q = q.astype(dtype)
    return q[0] if n == 1 else q


def to_scalar_last(q):
    return np.ascontiguousarray(np.roll(q, -1, axis=-1))


def make_data(n, dtype, seed=0):
    """The timeit namespace for batch size n: rigidkit inputs (scalar-first),
    the same quaternions scalar-last for scipy, prebuilt Rotations, and
    preallocated outputs for the raw gufunc and bandwidth runs.  n == 1 uses
    unbatched arrays, so scipy takes its single-rotation path."""
    rng = np.random.default_rng(seed)
    q = unit_quats(rng, n, dtype)
    p = unit_quats(rng, n, dtype)
    v = rng.standard_normal((3,) if n == 1 else (n, 3)).astype(dtype)
    R = rk.matrix_from_quat(q)
    q_s, p_s = to_scalar_last(q), to_scalar_last(p)
    angle, axis = rk.axis_angle_from_quat(q)
    rotvec = rk.rotvec_from_quat(q)
    euler = rk.euler_from_quat(q, "ZYX")  # (random rotations: any sequence reads them)
    return dict(
        np=np, rk=rk, gu=gu, Rotation=Rotation,
        q=q, p=p, v=v, R=R, q_s=q_s, p_s=p_s, angle=angle, axis=axis, rotvec=rotvec, euler=euler,
        out_angle=np.empty_like(angle),
        tol=rk.rotation_tolerance(dtype),
        r=Rotation.from_quat(q_s), r1=Rotation.from_quat(p_s),
        out_R=np.empty_like(R), out_q=np.empty_like(q), out_v=np.empty_like(v),
    )  # fmt: skip


def time_stmts(stmts, namespace, repeats, min_time):
    """Seconds per call of each statement: the minimum over ``repeats``
    repeats, each the mean of as many loops as fill ``min_time`` seconds.
    The repeats of the statements are interleaved, so that a burst of load
    on the (shared) machine does not favour one of them."""
    timers, loops = [], []
    for stmt in stmts:
        timer = timeit.Timer(stmt, globals=namespace)
        n = 1
        while timer.timeit(n) < min_time:  # timeit's autorange, our own duration
            n *= 10 if n < 1000 else 2
        timers.append(timer)
        loops.append(n)
    best = [float("inf")] * len(stmts)
    for _ in range(repeats):
        for i, (timer, n) in enumerate(zip(timers, loops)):
            best[i] = min(best[i], timer.timeit(n) / n)
    return best


def peak_traced(stmt, namespace):
    """(peak bytes traced by tracemalloc while running ``stmt`` once, above
    what was allocated before; the nbytes of its array result or None)."""
    code = compile(stmt, "<bench>", "eval")
    eval(code, namespace)  # warm up: caches, lazy imports
    tracemalloc.start()
    try:
        before = tracemalloc.get_traced_memory()[0]
        tracemalloc.reset_peak()
        result = eval(code, namespace)
        peak = tracemalloc.get_traced_memory()[1] - before
    finally:
        tracemalloc.stop()
    parts = result if isinstance(result, tuple) else (result,)
    return peak, sum(part.nbytes for part in parts)


def check_agreement(ns):
    """Both libraries compute the same thing (up to the quaternion sign):
    print a warning otherwise.  Not a timing check.  (Uses the full table,
    whichever group is timed.)"""
    q_from_scipy = Rotation.from_matrix(ns["R"], assume_valid=True).as_quat(scalar_first=True)
    pairs = {
        "quat -> matrix": (eval(ALL_CASES[0].rigidkit, ns), eval(ALL_CASES[0].scipy_full, ns)),
        "matrix -> quat": (np.abs(eval(ALL_CASES[1].rigidkit, ns)), np.abs(q_from_scipy)),
        "quat_mul": (
            np.abs(eval(ALL_CASES[2].rigidkit, ns)),
            np.abs(eval(ALL_CASES[2].scipy_full, ns).as_quat(scalar_first=True)),
        ),
        "quat_apply": (eval(ALL_CASES[3].rigidkit, ns), eval(ALL_CASES[3].scipy_core, ns)),
        "axis-angle -> R": (eval(ALL_CASES[4].rigidkit, ns), eval(ALL_CASES[4].scipy_full, ns)),
        "rotvec -> R": (eval(ALL_CASES[6].rigidkit, ns), eval(ALL_CASES[6].scipy_full, ns)),
    }
    # As rotation vectors: equal except at half turns, where ±πr are both right.
    rv_rk, rv_sp = eval(ALL_CASES[7].rigidkit, ns), eval(ALL_CASES[7].scipy_full, ns)
    pairs["R -> rotvec"] = (rv_rk, rv_sp) if np.linalg.norm(rv_sp, axis=-1).max() < 3.1 else (rv_rk, rv_rk)
    atol = 1e-4 if ns["q"].dtype == np.float32 else 1e-10
    for name, (a, b) in pairs.items():
        if not np.allclose(a, b, atol=atol):
            print(f"WARNING: rigidkit and scipy disagree on {name}", file=sys.stderr)


def fmt_time(t):
    for unit, scale in (("s", 1.0), ("ms", 1e-3), ("us", 1e-6)):
        if t >= scale:
            return f"{t / scale:7.2f} {unit}"
    return f"{t / 1e-9:7.0f} ns"


def fmt_bytes(b):
    return f"{b / 2**20:8.2f} MiB" if b >= 2**20 else f"{b:8d} B  "


def git(*args):
    """Output of a git command in this repository, or None."""
    try:
        done = subprocess.run(
            ["git", *args], capture_output=True, text=True, check=True,
            cwd=os.path.dirname(os.path.abspath(__file__)),
        )  # fmt: skip
    except (OSError, subprocess.CalledProcessError):
        return None
    return done.stdout.strip()


def header(dtype):
    commit = git("rev-parse", "--short", "HEAD") or "unknown"
    if git("status", "--porcelain", "--", ":(top)src"):
        commit += " + uncommitted changes in src/"
    print(f"date      {datetime.datetime.now().isoformat(timespec='seconds')}")
    print(f"machine   {platform.machine()}, {os.cpu_count()} cores, {platform.processor() or platform.platform()}")
    print(f"python    {platform.python_version()}  numpy {np.__version__}  scipy {scipy.__version__}")
    print(f"rigidkit  {rk.__version__} at commit {commit}")
    print(f"dtype     {np.dtype(dtype).name}")


def run_timings(sizes, dtype, repeats, min_time):
    """Print the side-by-side table; return {(case name, n): {variant: seconds}}."""
    print()
    print("Per-call times (min of repeats).  ratio = scipy time / rigidkit time;")
    print("'*' marks the scipy variant the throughput target compares with.")
    cols = f"{'op':<15} {'N':>8} | {'rigidkit':>10} {'raw gufunc':>10} | {'scipy full':>10} {'ratio':>6} | "
    print()
    print(cols + f"{'scipy core':>10} {'ratio':>6}   core variant")
    print("-" * (len(cols) + 40))
    results = {}
    for n in sizes:
        ns = make_data(n, dtype)
        check_agreement(ns)
        for case in CASES:
            stmts = (case.rigidkit, case.raw, case.scipy_full, case.scipy_core)
            t_rk, t_raw, t_full, t_core = time_stmts(stmts, ns, repeats, min_time)
            results[case.name, n] = dict(rigidkit=t_rk, raw=t_raw, full=t_full, core=t_core)
            mark_full, mark_core = ("*", " ") if case.target == "full" else (" ", "*")
            print(
                f"{case.name:<15} {n:>8} | {fmt_time(t_rk):>10} {fmt_time(t_raw):>10} | "
                f"{fmt_time(t_full):>10} {t_full / t_rk:5.1f}{mark_full} | "
                f"{fmt_time(t_core):>10} {t_core / t_rk:5.1f}{mark_core}  {case.core_label}"
            )
        print()
    return results


def run_bandwidth(n, dtype, repeats, min_time):
    """At batch size n: NumPy's time to move each op's bytes, against rigidkit."""
    ns = make_data(n, dtype)
    print(f"Memory bandwidth at N = {n}: t_bw = np.copyto of (inputs + output) bytes,")
    print("read half and write half, into a preallocated buffer.  fraction = t_bw / t.")
    print("'raw, out=' is the gufunc writing into a preallocated output (no allocation, no page faults).")
    print()
    print(f"{'op':<15} {'bytes moved':>12} {'t_bw':>10} {'GB/s':>6} | {'rigidkit':>10} {'fraction':>8} | "
          f"{'raw, out=':>10} {'fraction':>8}")  # fmt: skip
    print("-" * 95)
    for case in CASES:
        nbytes = sum(ns[name].nbytes for name in case.inputs + case.output)
        ns["src"] = np.ones(nbytes // 16)  # nbytes / 2 bytes of float64
        ns["dst"] = np.zeros_like(ns["src"])
        stmts = ("np.copyto(dst, src)", case.rigidkit, case.raw_out)
        t_bw, t_rk, t_out = time_stmts(stmts, ns, repeats, min_time)
        print(
            f"{case.name:<15} {nbytes / 1e6:9.1f} MB {fmt_time(t_bw):>10} {nbytes / t_bw / 1e9:6.1f} | "
            f"{fmt_time(t_rk):>10} {t_bw / t_rk:8.2f} | {fmt_time(t_out):>10} {t_bw / t_out:8.2f}"
        )
    print()


def run_memory(n, dtype):
    """Peak traced memory of one rigidkit call at batch size n, against the
    output size.  (scipy is not shown: part of its allocations are not made
    through NumPy's allocator, so tracemalloc does not see them.)"""
    ns = make_data(n, dtype)
    print(f"Peak memory traced by tracemalloc during one rigidkit call at N = {n}")
    print("(allocations above what existed before the call; the output is included).")
    print()
    print(f"{'op':<15} {'output':>12} {'peak':>12} {'peak - output':>14} {'peak/output':>12}")
    print("-" * 69)
    for case in CASES:
        peak, out_nbytes = peak_traced(case.rigidkit, ns)
        print(
            f"{case.name:<15} {fmt_bytes(out_nbytes):>12} {fmt_bytes(peak):>12} "
            f"{peak - out_nbytes:>12d} B {peak / out_nbytes:12.4f}"
        )
    print()


def print_targets(sizes, results):
    """One line per op: batch and single-call ratio against the targets."""
    print(f"Targets: ratio >= {TARGET_BATCH:g} at N = {max(sizes)}, >= {TARGET_SINGLE:g} at N = 1 (the '*' variant).")
    for case in CASES:
        parts = []
        for n, target in ((max(sizes), TARGET_BATCH), (1, TARGET_SINGLE)):
            if (case.name, n) in results:
                times = results[case.name, n]
                ratio = times[case.target] / times["rigidkit"]
                verdict = "meets" if ratio >= target else "BELOW"
                parts.append(f"N={n}: {ratio:5.1f}x ({verdict} {target:g}x)")
        print(f"  {case.name:<15} " + "   ".join(parts))
    print()


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true", help="fewer, shorter repeats (smoke run)")
    parser.add_argument(
        "--sizes", type=int, nargs="+", default=[1, 1000, 1_000_000], help="batch sizes N (default: 1 1000 1000000)"
    )
    parser.add_argument("--dtype", choices=["float64", "float32"], default="float64")
    parser.add_argument("--repeats", type=int, help="repeats per measurement (default 7, 3 with --quick)")
    parser.add_argument(
        "--group", choices=["all", *sorted({c.group for c in CASES})], default="all",
        help="which operations: the foundation four, the axis-angle four, or all",
    )  # fmt: skip
    args = parser.parse_args(argv)
    if args.group != "all":
        CASES[:] = [c for c in ALL_CASES if c.group == args.group]

    repeats = args.repeats or (3 if args.quick else 7)
    min_time = 0.02 if args.quick else 0.2
    dtype = np.dtype(args.dtype)
    sizes = sorted(set(args.sizes))

    header(dtype)
    results = run_timings(sizes, dtype, repeats, min_time)
    print_targets(sizes, results)
    big = max(sizes)
    run_bandwidth(big, dtype, repeats, min_time)
    run_memory(big, dtype)


if __name__ == "__main__":
    main()
