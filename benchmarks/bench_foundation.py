"""Time rigidkit against scipy.spatial.transform.Rotation, side by side.

Twelve operations (quat <-> matrix, composition, rotating vectors, the
axis-angle and rotation-vector conversions, Euler angles <-> matrix) at
several batch sizes N, with both libraries in one process, so that both see
the same machine state.  Every time is the minimum over several repeats of
the mean over enough loops to fill a repeat (timeit's autorange), i.e. the
least-disturbed estimate of one call.

Before timing, at every N, every row's results are checked to be the same
rotations in both libraries (rebuilt as matrices, to AGREE_EPS eps); a
failure prints the row and exits with status 1 (``--mutate ROW`` spoils one
row on purpose to show it).  rigidkit reads RIGIDKIT_NUM_THREADS once per
process, so the largest N is timed in one child process per thread count
(1 and all processors), each timing scipy (single-threaded) beside it and
the STREAM-style memory-bandwidth limit (Copy and Add over the op's own
bytes, on the same number of threads, into fresh and reused outputs).  The
peak memory traced by ``tracemalloc`` during one call is printed too.

Nothing here asserts anything about the times: it measures and prints, and
``--write-tables`` writes the tables into the marked sections of
benchmarks/README.md, docs/speed.md and README.md.

    python benchmarks/bench_foundation.py            # full run
    python benchmarks/bench_foundation.py --quick    # smoke run
    python benchmarks/bench_foundation.py --sizes 1 1000 --dtype float32
    python benchmarks/bench_foundation.py --check-only --mutate "R -> rotvec"   # must exit 1
"""

from __future__ import annotations

import argparse
import datetime
import json
import os
import platform
import subprocess
import sys
import timeit
import tracemalloc
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass

import numpy as np
import scipy
from scipy.spatial.transform import Rotation

import rigidkit as rk
from rigidkit._kernels import _gufuncs as gu
from rigidkit.euler import _SEQ_CODES  # the numeric seq argument of the Euler gufuncs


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
    rk_out: str  # what rigidkit's statement returns, for check_agreement (see REBUILD)
    sp_out: str  # what scipy's full statement returns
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
        rk_out="matrix", sp_out="matrix",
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
        rk_out="quat_wxyz", sp_out="quat_xyzw",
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
        rk_out="quat_wxyz", sp_out="rotation",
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
        rk_out="vector", sp_out="vector",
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
        rk_out="matrix", sp_out="matrix",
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
        rk_out="axis_angle", sp_out="rotvec",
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
        rk_out="matrix", sp_out="matrix",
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
        rk_out="rotvec", sp_out="rotvec",
        group="axis-angle",
    ),
]

for _seq in ("ZYX", "zxz"):
    # The raw columns call the gufunc object itself, with the sequence as its
    # numeric code (what rk.matrix_from_euler passes it after checking seq).
    ALL_CASES += [
        Case(
            name=f"euler {_seq} -> R",
            rigidkit=f"rk.matrix_from_euler(euler, {_seq!r})",
            scipy_full=f"Rotation.from_euler({_seq!r}, euler).as_matrix()",
            scipy_core=f"Rotation.from_euler({_seq!r}, euler)",
            core_label="from_euler only",
            target="full",
            raw=f"gu.matrix_from_euler(euler, seq_code[{_seq!r}])",
            raw_out=f"gu.matrix_from_euler(euler, seq_code[{_seq!r}], out=out_R)",
            inputs=("euler",),
            output=("out_R",),
            rk_out="matrix", sp_out="matrix",
            group="euler",
        ),
        Case(
            name=f"R -> euler {_seq}",
            rigidkit=f"rk.euler_from_matrix(R, {_seq!r})",
            scipy_full=f"Rotation.from_matrix(R, assume_valid=True).as_euler({_seq!r})",
            scipy_core=f"r.as_euler({_seq!r})",
            core_label="as_euler only",
            target="full",
            raw=f"gu.euler_from_matrix(R, seq_code[{_seq!r}], tol)",
            raw_out=f"gu.euler_from_matrix(R, seq_code[{_seq!r}], tol, out=out_v)",
            inputs=("R",),
            output=("out_v",),
            rk_out=f"euler:{_seq}", sp_out=f"euler:{_seq}",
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
        seq_code=_SEQ_CODES,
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


def _matrix_of_quat(q):
    """R(q) of scalar-first quaternions, in float64, *without* normalising:
    a quaternion off the unit sphere by δ gives a matrix off by about 2δ, so
    a wrong norm is caught as well as a wrong rotation.  (Either sign of q
    gives the same matrix.)"""
    w, x, y, z = np.moveaxis(np.asarray(q, dtype=np.float64), -1, 0)
    return np.stack([
        np.stack([w * w + x * x - y * y - z * z, 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
        np.stack([2 * (x * y + w * z), w * w - x * x + y * y - z * z, 2 * (y * z - w * x)], -1),
        np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), w * w - x * x - y * y + z * z], -1),
    ], -2)  # fmt: skip


def rebuild(kind, out):
    """The rotation matrices (float64) that a statement's result stands for,
    by one rule for both libraries: each kind of output is rebuilt the same
    way whichever library produced it, so the sign of a quaternion, the
    ±π branch of a rotation vector at a half turn or the branch of a set of
    Euler angles cannot make two equal rotations differ.  ``vector`` (rotated
    vectors) is returned as it is."""
    if kind in ("matrix", "vector"):
        return np.asarray(out, dtype=np.float64)
    if kind == "quat_wxyz":
        return _matrix_of_quat(out)
    if kind == "quat_xyzw":
        return _matrix_of_quat(np.roll(np.asarray(out), 1, axis=-1))
    if kind == "rotation":  # a scipy Rotation object
        return _matrix_of_quat(out.as_quat(scalar_first=True))
    if kind == "rotvec":
        return Rotation.from_rotvec(np.asarray(out, dtype=np.float64)).as_matrix()
    if kind == "axis_angle":  # (angle, unit axis): a non-unit axis changes the angle of angle * axis
        angle, axis = (np.asarray(part, dtype=np.float64) for part in out)
        return Rotation.from_rotvec(angle[..., None] * axis).as_matrix()
    if kind.startswith("euler:"):
        return Rotation.from_euler(kind[6:], np.asarray(out, dtype=np.float64)).as_matrix()
    raise AssertionError(kind)


def discrepancy(kind, a, b):
    """Largest discrepancy over the batch between two rebuilt results, in
    units of the input dtype's eps.  For rotations, ‖A − B‖_F / √2: for two
    rotation matrices ‖A − B‖_F = 2√2 sin(θ/2), so this is the angle θ
    between them (to within θ³/24), and it also counts any departure of
    either from a rotation.  For vectors, ‖u − v‖ / ‖v‖."""
    d = a - b
    if kind == "vector":
        err = np.linalg.norm(d, axis=-1) / np.linalg.norm(b, axis=-1)
    else:
        err = np.linalg.norm(d, axis=(-2, -1)) / np.sqrt(2.0)
    return float(np.max(err))


# The agreement bound, in eps of the input dtype.  Each library's result is
# within a few eps of the exact one (rigidkit's budgets are 4 eps, see
# docs/accuracy.md; scipy's are of the same order), and rebuilding a result
# as a matrix rounds a few more times (≤ 3 eps for R(q), a few for scipy's
# from_rotvec / from_euler).  The inputs are matrix_from_quat's matrices,
# orthogonal only to about 4 eps, which the two libraries may project onto
# slightly different rotations (≤ 2·4 eps).  So two correct results differ
# by at most about 2·(4 + 3) + 8 = 22 eps; 32 leaves room for scipy's worst
# case.  (Measured with --check-only: at most about 10 eps, for R -> axis-angle
# and R -> rotvec at N = 1e6, float64; about 2 eps in float32.)  A real defect (a wrong sign, a swapped axis, a lost branch, a
# formula off by 1e-12) is orders of magnitude larger: see --mutate, which
# spoils one row by 256 eps and must fail.
AGREE_EPS = 32.0
MUTATE_EPS = 256.0


def mutate(out, eps):
    """rigidkit's result with every third entry scaled by 1 + MUTATE_EPS·eps
    (a copy; for a tuple, its first array): the deliberate defect of
    ``--mutate ROW``."""
    parts = list(out) if isinstance(out, tuple) else [out]
    first = np.array(parts[0], copy=True)
    flat = first.reshape(-1)
    flat[::3] *= 1 + MUTATE_EPS * eps
    parts[0] = first
    return tuple(parts) if isinstance(out, tuple) else parts[0]


def check_agreement(ns, mutated=None):
    """Every row of ALL_CASES (whichever group is timed): rigidkit's result
    and scipy's full call, each rebuilt as rotation matrices by
    :func:`rebuild`, differ by at most AGREE_EPS eps.  Returns a list of
    (row, discrepancy in eps) for the rows that fail; ``mutated`` names a row
    whose rigidkit result is spoilt first (see :func:`mutate`).  Not a timing
    check."""
    eps = float(np.finfo(ns["q"].dtype).eps)
    failures = []
    for case in ALL_CASES:
        ours = eval(case.rigidkit, ns)
        if case.name == mutated:
            ours = mutate(ours, eps)
        theirs = eval(case.scipy_full, ns)
        a, b = rebuild(case.rk_out, ours), rebuild(case.sp_out, theirs)
        err = discrepancy(case.rk_out, a, b) / eps
        ns.setdefault("_agreement", {})[case.name] = err
        if not err <= AGREE_EPS:  # (NaN fails too)
            failures.append((case.name, err))
    return failures


def agree_or_exit(ns, n, mutated=None, verbose=False):
    """check_agreement at batch size n; exit with status 1 if any row fails."""
    failures = check_agreement(ns, mutated)
    if verbose:
        for name, err in ns["_agreement"].items():
            print(f"  agreement at N = {n:<8} {name:<16} {err:8.2f} eps (bound {AGREE_EPS:g})")
    if failures:
        for name, err in failures:
            print(
                f"FAILED: rigidkit and scipy disagree on {name} at N = {n}: "
                f"{err:.3g} eps > {AGREE_EPS:g} eps (as rotations)",
                file=sys.stderr,
            )
        sys.exit(1)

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
    """Side-by-side times at the sizes below the threading threshold (this
    process, whatever RIGIDKIT_NUM_THREADS says: a call of fewer than 2¹⁷
    elements runs on one thread).  Returns {(case name, n): {variant: s}}."""
    results = {}
    for n in sizes:
        ns = make_data(n, dtype)
        for case in CASES:
            stmts = (case.rigidkit, case.raw, case.scipy_full, case.scipy_core)
            t_rk, t_raw, t_full, t_core = time_stmts(stmts, ns, repeats, min_time)
            results[case.name, n] = dict(rigidkit=t_rk, raw=t_raw, full=t_full, core=t_core)
    return results


class Stream:
    """STREAM-style memory-bandwidth kernels on ``threads`` threads.  NumPy
    releases the GIL in ``copyto`` and ``add`` on large arrays, so the chunks
    (one contiguous slice per thread, as the gufunc loop splits its batch)
    run in parallel.  For an op that reads and writes B bytes in all:

    - Copy: dst[:] = src, src and dst of B/2 bytes each;
    - Add: a[:] = b + c, each of B/3 bytes (STREAM's Add: two reads, one write);

    each either into a reused buffer, or into one freshly allocated per call
    (np.empty, then faulted in by the threads' writes, which is what a
    public function's output costs)."""

    def __init__(self, threads, nbytes):
        self.threads = threads
        self.pool = ThreadPoolExecutor(threads) if threads > 1 else None
        n2, n3 = nbytes // 16, nbytes // 24  # float64 elements of B/2 and B/3 bytes
        self.src, self.dst = np.ones(n2), np.zeros(n2)
        self.b, self.c, self.a = np.ones(n3), np.ones(n3), np.zeros(n3)

    def _run(self, fn, n):
        edges = [n * k // self.threads for k in range(self.threads + 1)]
        if self.pool is None:
            fn(0, n)
            return
        for f in [self.pool.submit(fn, lo, hi) for lo, hi in zip(edges[:-1], edges[1:])]:
            f.result()

    def copy(self, fresh):
        dst = np.empty_like(self.src) if fresh else self.dst
        self._run(lambda lo, hi: np.copyto(dst[lo:hi], self.src[lo:hi]), dst.size)
        return dst

    def add(self, fresh):
        a = np.empty_like(self.b) if fresh else self.a
        self._run(lambda lo, hi: np.add(self.b[lo:hi], self.c[lo:hi], out=a[lo:hi]), a.size)
        return a

    def close(self):
        if self.pool is not None:
            self.pool.shutdown()


def run_large(n, dtype, repeats, min_time):
    """In a worker process (RIGIDKIT_NUM_THREADS fixed by the parent): at
    batch size n, per op, rigidkit's public function, the raw gufunc, the raw
    gufunc into ``out=``, scipy's target variant, and the STREAM kernels of
    the op's bytes on as many threads as the kernels use, all interleaved.
    Returns a JSON-able dict."""
    threads = int(os.environ.get("RIGIDKIT_NUM_THREADS", "0")) or os.cpu_count()
    ns = make_data(n, dtype)
    rows = {}
    for case in CASES:
        nbytes = sum(ns[name].nbytes for name in case.inputs + case.output)
        stream = Stream(threads, nbytes)
        ns["stream"] = stream
        target = case.scipy_full if case.target == "full" else case.scipy_core
        stmts = (
            case.rigidkit, case.raw, case.raw_out, target,
            "stream.copy(True)", "stream.add(True)", "stream.copy(False)", "stream.add(False)",
        )  # fmt: skip
        t = time_stmts(stmts, ns, repeats, min_time)
        stream.close()
        rows[case.name] = dict(
            bytes=nbytes, rigidkit=t[0], raw=t[1], raw_out=t[2], scipy=t[3],
            copy_fresh=t[4], add_fresh=t[5], copy_reused=t[6], add_reused=t[7],
        )  # fmt: skip
    return dict(threads=threads, rows=rows)


def large_in_subprocess(threads, args):
    """run_large in a fresh interpreter with RIGIDKIT_NUM_THREADS=threads
    (the kernels read it once per process)."""
    env = dict(os.environ, RIGIDKIT_NUM_THREADS=str(threads))
    cmd = [
        sys.executable, os.path.abspath(__file__), "--worker", str(args.big), "--dtype", args.dtype,
        "--repeats", str(args.repeats_), "--min-time", str(args.min_time_), "--group", args.group,
    ]  # fmt: skip
    done = subprocess.run(cmd, env=env, capture_output=True, text=True, check=False)
    if done.returncode != 0:
        sys.stderr.write(done.stderr)
        sys.exit(done.returncode)
    return json.loads(done.stdout.strip().splitlines()[-1])


def fmt_ratio(x):
    return f"{x:.0f}" if x >= 100 else f"{x:.1f}"


def fmt_n(n):
    if n >= 1000 and str(n).strip("0") == "1":
        return f"10{str(len(str(n)) - 1).translate(str.maketrans('0123456789', '⁰¹²³⁴⁵⁶⁷⁸⁹'))}"
    return str(n)


def mtime(t):
    """A time for a markdown table (µs, not us)."""
    return fmt_time(t).strip().replace("us", "µs")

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


def cpu_model():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def run_info(dtype, config):
    commit = git("rev-parse", "--short", "HEAD") or "unknown"
    if git("status", "--porcelain", "--", ":(top)src"):
        commit += " + uncommitted changes in src/"
    return dict(
        date=datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
        commit=commit, dtype=np.dtype(dtype).name, config=config,
        machine=f"{platform.machine()}, {os.cpu_count()} logical processors ({cpu_model()})",
        versions=f"Python {platform.python_version()}, NumPy {np.__version__}, SciPy {scipy.__version__}",
        load=" / ".join(f"{x:.1f}" for x in os.getloadavg()),
    )  # fmt: skip


def limit(row, fresh):
    """The STREAM-style limit for a row: the faster of Copy and Add over the
    op's bytes, into fresh or reused output."""
    key = "fresh" if fresh else "reused"
    return min(row[f"copy_{key}"], row[f"add_{key}"])


def tables(info, sizes, small, large):
    """The generated markdown: run description, per-call table, bandwidth
    tables, the targets.  ``large`` maps thread count -> run_large's rows."""
    big = info["big"]
    tcounts = sorted(large)
    tall = max(tcounts)
    out = [
        f"Generated by `python benchmarks/bench_foundation.py {info['config']} --write-tables` "
        f"on {info['date']}, rigidkit commit `{info['commit']}`, {info['dtype']}. "
        f"Machine: {info['machine']}, {info['versions']}; shared with other jobs (load average "
        f"{info['load']} over 1 / 5 / 15 min when the run ended), so "
        "absolute times are noisy: the ratios are measured side by side in one process, "
        "with the repeats of the two libraries interleaved (minimum over the repeats of "
        "the mean per call).",
        "",
        "**Threads.** scipy is single-threaded in every column. rigidkit is single-threaded "
        f"below 2¹⁷ elements per call, so at N ≤ {fmt_n(max([n for n in sizes if n < big] or [1]))} "
        f"both sides use 1 thread. At N = {fmt_n(big)} rigidkit ran in separate processes with "
        + " and ".join(f"`RIGIDKIT_NUM_THREADS={t}`" for t in tcounts)
        + f" ({tall} = all the machine's processors); each process timed scipy again beside it.",
        "",
        "Per call (ratio = scipy time / rigidkit time, against scipy's full call, or for "
        "quat_mul and quat_apply the call on prebuilt `Rotation` objects):",
        "",
    ]
    head = "| op |"
    rule = "|---|"
    for n in sizes:
        if n == big:
            continue
        head += f" N = {fmt_n(n)}, 1 thr. each: rigidkit | scipy | ratio |"
        rule += "---:|---:|---:|"
    for t in tcounts:
        head += f" N = {fmt_n(big)}, rigidkit {t} thr.: rigidkit | scipy (1 thr.) | ratio |"
        rule += "---:|---:|---:|"
    out += [head, rule]
    for case in CASES:
        line = f"| {case.name} |"
        for n in sizes:
            if n == big:
                continue
            r = small[case.name, n]
            ratio = fmt_ratio(r[case.target] / r["rigidkit"])
            line += f" {mtime(r['rigidkit'])} | {mtime(r[case.target])} | **{ratio}** |"
        for t in tcounts:
            r = large[t]["rows"][case.name]
            line += f" {mtime(r['rigidkit'])} | {mtime(r['scipy'])} | **{fmt_ratio(r['scipy'] / r['rigidkit'])}** |"
        out.append(line)
    out += [
        "",
        f"Memory bandwidth at N = {fmt_n(big)}. The limit is STREAM's method on the op's own bytes "
        "(its inputs plus its outputs): the faster of Copy (`dst[:] = src`, B/2 bytes each) and "
        "Add (`a[:] = b + c`, B/3 each), split over as many threads as rigidkit used, into a "
        "freshly allocated output (as the public function pays) or a reused one (as the raw "
        "gufunc with `out=` does). *fraction* = limit time / op time: 1.0 is the speed of "
        "STREAM on the same bytes.",
        "",
    ]
    for t in tcounts:
        rows = large[t]["rows"]
        out += [
            f"rigidkit and the STREAM kernels on {t} thread{'s' if t > 1 else ''}, scipy on 1:",
            "",
            "| op | bytes | limit, fresh out | public function | fraction | limit, reused out | "
            "raw gufunc, `out=` | fraction | raw gufunc, fresh out | scipy (1 thr.) | ratio |",
            "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|",
        ]
        for case in CASES:
            r = rows[case.name]
            lf, lr = limit(r, True), limit(r, False)
            out.append(
                f"| {case.name} | {r['bytes'] / 1e6:.0f} MB | {mtime(lf)} ({r['bytes'] / lf / 1e9:.0f} GB/s) | "
                f"{mtime(r['rigidkit'])} | {lf / r['rigidkit']:.2f} | {mtime(lr)} ({r['bytes'] / lr / 1e9:.0f} GB/s) | "
                f"{mtime(r['raw_out'])} | {lr / r['raw_out']:.2f} | {mtime(r['raw'])} | {mtime(r['scipy'])} | "
                f"**{fmt_ratio(r['scipy'] / r['rigidkit'])}** |"
            )
        out.append("")
    out.append(summary(sizes, small, large, big, markdown=True))
    return "\n".join(out).rstrip() + "\n"


def summary(sizes, small, large, big, markdown=False):
    """The headline figures, as one paragraph (also the README's sentence)."""
    b = (lambda x: f"**{x}**") if markdown else (lambda x: x)
    lines = []
    if 1 in sizes:
        t1 = [small[c.name, 1]["rigidkit"] for c in CASES]
        r1 = [small[c.name, 1][c.target] / small[c.name, 1]["rigidkit"] for c in CASES]
        met = all(r >= TARGET_SINGLE for r in r1)
        lines.append(
            f"One rotation (N = 1, 1 thread each): {min(t1) * 1e6:.2f}–{max(t1) * 1e6:.2f} µs per call, "
            f"{fmt_ratio(min(r1))}–{fmt_ratio(max(r1))}× scipy's single-rotation call "
            f"(target ≥ {TARGET_SINGLE:g}×: {b('met') if met else b('not met for every op')})."
        )
    for t in sorted(large):
        rows = large[t]["rows"]
        rr = [rows[c.name]["scipy"] / rows[c.name]["rigidkit"] for c in CASES]
        fr = [limit(rows[c.name], False) / rows[c.name]["raw_out"] for c in CASES]
        ff = [limit(rows[c.name], True) / rows[c.name]["rigidkit"] for c in CASES]
        met = all(r >= TARGET_BATCH for r in rr)
        lines.append(
            f"N = {fmt_n(big)}, rigidkit on {t} thread{'s' if t > 1 else ''} (scipy on 1): "
            f"{fmt_ratio(min(rr))}–{fmt_ratio(max(rr))}× scipy (target ≥ {TARGET_BATCH:g}×: "
            f"{b('met') if met else b('not met for every op')}); "
            f"{min(ff):.2f}–{max(ff):.2f} of the STREAM limit for the public functions (fresh output), "
            f"{min(fr):.2f}–{max(fr):.2f} for the raw gufuncs into `out=`."
        )
    return " ".join(lines) if not markdown else "\n\n".join(lines)


def headline(info, sizes, small, large, big):
    """The README's speed sentence."""
    t1 = [small[c.name, 1]["rigidkit"] for c in CASES]
    r1 = [small[c.name, 1][c.target] / small[c.name, 1]["rigidkit"] for c in CASES]
    parts = [
        f"{min(t1) * 1e6:.1f}–{max(t1) * 1e6:.1f} µs for one rotation "
        f"({fmt_ratio(min(r1))}–{fmt_ratio(max(r1))}× scipy)"
    ]
    for t in sorted(large):
        rows = large[t]["rows"]
        rr = [rows[c.name]["scipy"] / rows[c.name]["rigidkit"] for c in CASES]
        threads = f"{t} thread{'s' if t > 1 else ''}"
        parts.append(f"{fmt_ratio(min(rr))}–{fmt_ratio(max(rr))}× scipy at N = {fmt_n(big)} on {threads}")
    return (
        ", ".join(parts[:-1]) + " and " + parts[-1]
        + f" (scipy on one; {info['machine'].split(' (')[0]}, {info['date'][:10]}, `benchmarks/bench_foundation.py`)"
    )


def write_section(path, name, text):
    """Replace what lies between ``<!-- BEGIN generated:name -->`` and
    ``<!-- END generated:name -->`` in path (markers kept) with text."""
    begin, end = f"<!-- BEGIN generated:{name} -->", f"<!-- END generated:{name} -->"
    with open(path, encoding="utf-8") as f:
        doc = f.read()
    i, j = doc.find(begin), doc.find(end)
    if i < 0 or j < i:
        sys.exit(f"{path}: markers {begin} ... {end} not found")
    inline = "\n" not in text
    new = begin + (text if inline else "\n" + text) + doc[j:]
    with open(path, "w", encoding="utf-8") as f:
        f.write(doc[:i] + new)


ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DOCS = [os.path.join(ROOT, "benchmarks", "README.md"), os.path.join(ROOT, "docs", "speed.md")]


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true", help="fewer, shorter repeats (smoke run)")
    parser.add_argument(
        "--sizes", type=int, nargs="+", default=[1, 1000, 1_000_000], help="batch sizes N (default: 1 1000 1000000)"
    )
    parser.add_argument("--dtype", choices=["float64", "float32"], default="float64")
    parser.add_argument("--repeats", type=int, help="repeats per measurement (default 7, 3 with --quick)")
    parser.add_argument("--min-time", type=float, help="seconds per repeat (default 0.2, 0.02 with --quick)")
    parser.add_argument(
        "--group", choices=["all", *sorted({c.group for c in CASES})], default="all",
        help="which operations: the foundation four, the axis-angle four, the Euler four, or all",
    )  # fmt: skip
    parser.add_argument("--check-only", action="store_true", help="only the agreement check, at every size")
    parser.add_argument(
        "--mutate", metavar="ROW", choices=[c.name for c in ALL_CASES],
        help="spoil rigidkit's result of one row before the agreement check (which must then fail)",
    )  # fmt: skip
    parser.add_argument(
        "--write-tables", action="store_true",
        help="regenerate the marked sections of benchmarks/README.md, docs/speed.md and README.md",
    )  # fmt: skip
    parser.add_argument("--worker", type=int, help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.group != "all":
        CASES[:] = [c for c in ALL_CASES if c.group == args.group]
    args.repeats_ = args.repeats or (3 if args.quick else 7)
    args.min_time_ = args.min_time or (0.02 if args.quick else 0.2)
    dtype = np.dtype(args.dtype)

    if args.worker is not None:  # a child of large_in_subprocess
        print(json.dumps(run_large(args.worker, dtype, args.repeats_, args.min_time_)))
        return

    sizes = sorted(set(args.sizes))
    header(dtype)
    for n in sizes:
        agree_or_exit(make_data(n, dtype), n, args.mutate, verbose=args.check_only or args.mutate is not None)
    print(f"agreement: every row within {AGREE_EPS:g} eps of scipy, as rotations, at N = {sizes}")
    if args.check_only:
        return

    big = max(sizes)
    threaded = big >= 2 * 65536
    small = run_timings([n for n in sizes if n < big or not threaded], dtype, args.repeats_, args.min_time_)
    large = {}
    if threaded:
        args.big = big
        for t in sorted({1, os.cpu_count() or 1}):
            large[t] = large_in_subprocess(t, args)
    config = f"--dtype {args.dtype} --repeats {args.repeats_} --min-time {args.min_time_:g}"
    if sizes != [1, 1000, 1_000_000]:
        config += " --sizes " + " ".join(map(str, sizes))
    if args.group != "all":
        config += f" --group {args.group}"
    info = run_info(dtype, config)
    info["big"] = big
    text = tables(info, sizes, small, large) if large else None
    if text is None:
        for (name, n), r in small.items():
            print(f"{name:<16} N={n:<8} rigidkit {fmt_time(r['rigidkit'])}  raw {fmt_time(r['raw'])}  "
                  f"scipy {fmt_time(r['full'])} / {fmt_time(r['core'])}")  # fmt: skip
        return
    print()
    print(text)
    run_memory(big, dtype)
    if args.write_tables:
        if args.group != "all" or 1 not in sizes:
            sys.exit("--write-tables needs every op (--group all) and N = 1 among the sizes")
        for path in DOCS:
            write_section(path, "bench_foundation", text)
        write_section(os.path.join(ROOT, "README.md"), "speed", headline(info, sizes, small, large, big))
        print("wrote the tables into " + ", ".join(os.path.relpath(p, ROOT) for p in [*DOCS, "README.md"]))


if __name__ == "__main__":
    main()
