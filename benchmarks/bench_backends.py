"""Time torch and JAX CPU arrays through the gufuncs against the pure _xp path and NumPy.

A torch CPU tensor that needs no gradient and a concrete JAX CPU array run
the compiled gufuncs on a zero-copy view of their memory
(rigidkit._dispatch's bridges); before, they took the Array API code
(rigidkit._xp), which is what tensors that require grad, tracers and GPU
arrays still take.  This script times, in one process, float64, for a few
core functions at N = 1 and N = 1e6:

- NumPy: the function on ndarrays (the gufunc);
- torch, gufunc: the function on CPU tensors without grad (the bridge);
- torch, _xp: the same tensors with the bridge switched off for the call
  (what every torch call did before; the switch costs well under 1 us);
- JAX, gufunc / JAX, _xp: the same for concrete JAX CPU arrays (the _xp
  time is eager JAX, waited for with block_until_ready).

Ratios are to NumPy's time (1.0 = as fast as NumPy).  Times are the minimum
over repeats of the mean over enough loops to fill a repeat, the repeats of
all variants interleaved (bench_foundation.time_stmts).  Threads: the
kernels, torch and XLA all run on ``--threads`` threads (default 1), set
before they are imported.  Before timing, each variant's result is checked
against NumPy's (bit for bit on the gufunc path, within 8 eps on _xp) and a
mismatch exits with status 1.  Nothing here asserts anything about times.

    python benchmarks/bench_backends.py                  # full run
    python benchmarks/bench_backends.py --quick          # smoke run
    python benchmarks/bench_backends.py --write-tables   # regenerate the marked sections of docs/speed.md and benchmarks/README.md
"""

from __future__ import annotations

import argparse
import os
import sys


def _threads_from_argv(argv):
    """--threads, read before NumPy, torch or JAX start their pools."""
    for i, a in enumerate(argv):
        if a == "--threads" and i + 1 < len(argv):
            return int(argv[i + 1])
        if a.startswith("--threads="):
            return int(a.partition("=")[2])
    return 1


THREADS = _threads_from_argv(sys.argv[1:])
os.environ["RIGIDKIT_NUM_THREADS"] = str(THREADS)
os.environ["XLA_FLAGS"] = (
    os.environ.get("XLA_FLAGS", "")
    + f" --xla_cpu_multi_thread_eigen={'true' if THREADS > 1 else 'false'} intra_op_parallelism_threads={THREADS}"
)

import numpy as np  # noqa: E402

import rigidkit as rk  # noqa: E402
from rigidkit import _dispatch  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bench_foundation import DOCS, fmt_time, git, time_stmts, write_section  # noqa: E402

# (name, the call on the operands a, b, the operand kinds)
CASES = [
    ("matrix_from_quat", lambda a: rk.matrix_from_quat(a), ("quat",)),
    ("quat_mul", lambda a, b: rk.quat_mul(a, b), ("quat", "quat")),
    ("quat_apply", lambda a, b: rk.quat_apply(a, b), ("quat", "vec")),
    ("matrix_from_rotvec", lambda a: rk.matrix_from_rotvec(a), ("vec",)),
    ("euler_from_matrix ZYX", lambda a: rk.euler_from_matrix(a, "ZYX"), ("rot",)),
]
VARIANTS = ["NumPy", "torch, gufunc", "torch, _xp", "JAX, gufunc", "JAX, _xp"]


def sample(kind, n, rng):
    shape = () if n == 1 else (n,)
    if kind == "quat":
        q = rng.normal(size=(*shape, 4))
        return q / np.linalg.norm(q, axis=-1, keepdims=True)
    if kind == "vec":
        return rng.normal(size=(*shape, 3))
    return rk.matrix_from_quat(rng.normal(size=(*shape, 4)))


class NoBridge:
    """The _xp path for the arrays of one type: its bridge switched off."""

    def __init__(self, t):
        self.t = t

    def __call__(self, f, *args):
        saved = _dispatch._BRIDGES.get(self.t, False)
        _dispatch._BRIDGES[self.t] = None
        try:
            return f(*args)
        finally:
            if saved is False:
                del _dispatch._BRIDGES[self.t]
            else:
                _dispatch._BRIDGES[self.t] = saved


def check(name, variant, out, expected, exact):
    got = np.asarray(out)
    if got.shape != expected.shape or got.dtype != expected.dtype:
        sys.exit(f"{name}, {variant}: shape/dtype {got.shape} {got.dtype}, NumPy {expected.shape} {expected.dtype}")
    if exact:
        ok = got.tobytes() == expected.tobytes()
    else:  # _xp against the kernels: different formulas, each within a few eps of unit-scale outputs
        ok = np.max(np.abs(got - expected), initial=0.0) <= 8 * np.finfo(expected.dtype).eps
    if not ok:
        sys.exit(f"{name}, {variant}: result differs from NumPy's")


def run(sizes, repeats, min_time):
    import jax

    jax.config.update("jax_enable_x64", True)
    import jax.numpy as jnp
    import torch

    torch.set_num_threads(THREADS)
    t_xp, j_xp = NoBridge(torch.Tensor), NoBridge(type(jnp.zeros(1)))
    results = {}
    rng = np.random.default_rng(0)
    for n in sizes:
        for name, f, kinds in CASES:
            args = [sample(k, n, rng) for k in kinds]
            targs = [torch.from_numpy(a) for a in args]
            jargs = [jnp.asarray(a) for a in args]
            ns = dict(f=f, a=args, t=targs, j=jargs, t_xp=t_xp, j_xp=j_xp)
            stmts = {
                "NumPy": "f(*a)",
                "torch, gufunc": "f(*t)",
                "torch, _xp": "t_xp(f, *t)",
                "JAX, gufunc": "f(*j)",
                "JAX, _xp": "j_xp(f, *j).block_until_ready()",
            }
            expected = f(*args)
            check(name, "torch, gufunc", f(*targs), expected, True)
            check(name, "torch, _xp", t_xp(f, *targs), expected, False)
            check(name, "JAX, gufunc", f(*jargs), expected, True)
            check(name, "JAX, _xp", j_xp(f, *jargs), expected, False)
            times = time_stmts(list(stmts.values()), ns, repeats, min_time)
            results[(name, n)] = dict(zip(stmts, times))
            print(f"{name:24s} N={n:<8d} " + "  ".join(f"{v}: {fmt_time(s)}" for v, s in zip(stmts, times)), flush=True)
    return results, dict(torch=torch.__version__, jax=jax.__version__, torch_threads=torch.get_num_threads())


def fmt_ratio(x):
    return f"{x:.2f}x" if x < 10 else f"{x:.0f}x"


def tables(sizes, results, info):
    import platform

    commit = git("rev-parse", "--short", "HEAD") or "unknown"
    if git("status", "--porcelain", "--", ":(top)src"):
        commit += " + uncommitted changes in src/"
    lines = [
        f"Generated by `python benchmarks/bench_backends.py {' '.join(info['argv'])}` at commit {commit}: "
        f"float64, {platform.machine()}, {os.cpu_count()} logical processors, load average "
        f"{' / '.join(f'{x:.1f}' for x in os.getloadavg())} at the end; Python {platform.python_version()}, "
        f"NumPy {np.__version__}, torch {info['torch']}, JAX {info['jax']}. Threads: rigidkit's kernels "
        f"{THREADS} (RIGIDKIT_NUM_THREADS), torch {info['torch_threads']} (torch.set_num_threads), "
        f"XLA {THREADS} (intra_op_parallelism_threads). Time per call; in brackets, the ratio to NumPy's time.",
        "",
    ]
    for n in sizes:
        lines += [f"N = {n:,}:", "", "| function | " + " | ".join(VARIANTS) + " |", "|---" * (len(VARIANTS) + 1) + "|"]
        for name, _, _ in CASES:
            r = results[(name, n)]
            base = r["NumPy"]
            cells = [fmt_time(r[v]).strip() + ("" if v == "NumPy" else f" ({fmt_ratio(r[v] / base)})") for v in VARIANTS]
            lines.append(f"| {name} | " + " | ".join(cells) + " |")
        lines.append("")
    return "\n".join(lines).rstrip("\n")


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true", help="fewer, shorter repeats (smoke run)")
    parser.add_argument("--sizes", type=int, nargs="+", default=[1, 1_000_000])
    parser.add_argument("--repeats", type=int, help="repeats per measurement (default 5, 2 with --quick)")
    parser.add_argument("--min-time", type=float, help="seconds per repeat (default 0.2, 0.02 with --quick)")
    parser.add_argument("--threads", type=int, default=1, help="threads of the kernels, torch and XLA (default 1)")
    parser.add_argument("--write-tables", action="store_true", help="replace the generated:bench_backends sections")
    args = parser.parse_args(argv)
    repeats = args.repeats or (2 if args.quick else 5)
    min_time = args.min_time or (0.02 if args.quick else 0.2)
    results, info = run(args.sizes, repeats, min_time)
    info["argv"] = argv
    text = tables(args.sizes, results, info)
    print()
    print(text)
    if args.write_tables:
        for path in DOCS:
            write_section(path, "bench_backends", text)
            print(f"wrote {path}")


if __name__ == "__main__":
    main()
