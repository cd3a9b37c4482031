"""rigidkit.scipy.Rotation against scipy.spatial.transform.Rotation (issue 14 item 4).

The same scipy code, run once with ``from scipy.spatial.transform import
Rotation`` and once with ``from rigidkit.scipy import Rotation``, in one
process, float64: single rotations (construction + one conversion, compose,
apply, inverse, Euler angles) and batches of N (default 1e6).  Times are the
minimum over repeats of the mean over enough loops to fill a repeat, the two
libraries' repeats interleaved, so a machine that gets busier slows both.
Threads: rigidkit's kernels run on ``--threads`` threads (default 1, set
before rigidkit is imported); scipy's Cython runs on one.  Before timing,
each case's results are compared (as rotations: within 1e-12 of each other,
quaternions up to sign)
and a mismatch exits with status 1.  Nothing here asserts anything about
times.

    python benchmarks/bench_scipy.py                 # N = 1 and N = 1e6, 1 thread
    python benchmarks/bench_scipy.py --threads 4 --n 100000
"""

from __future__ import annotations

import argparse
import os
import sys
import timeit


def _arg(argv, name, default):
    for i, a in enumerate(argv):
        if a == name and i + 1 < len(argv):
            return argv[i + 1]
        if a.startswith(name + "="):
            return a.partition("=")[2]
    return default


os.environ["RIGIDKIT_NUM_THREADS"] = str(_arg(sys.argv[1:], "--threads", "1"))

import numpy as np  # noqa: E402
from scipy.spatial.transform import Rotation as SR  # noqa: E402

from rigidkit.scipy import Rotation as KR  # noqa: E402


def cases(R, N):
    rng = np.random.default_rng(0)
    shape = () if N == 1 else (N,)
    q = rng.normal(size=shape + (4,))
    e = rng.uniform(-1, 1, size=shape + (3,))
    v = rng.normal(size=shape + (3,))
    M = SR.from_quat(q).as_matrix()
    a, b = R.from_quat(q), R.from_quat(q[::-1] if N > 1 else q * [1, -1, 1, 1])
    return {
        "from_quat + as_matrix": lambda: R.from_quat(q).as_matrix(),
        "from_euler + as_quat": lambda: R.from_euler("xyz", e).as_quat(),
        "from_matrix + as_rotvec": lambda: R.from_matrix(M).as_rotvec(),
        "from_rotvec + as_quat": lambda: R.from_rotvec(v).as_quat(),
        "compose r1 * r2": lambda: a * b,
        "apply": lambda: a.apply(v),
        "apply(inverse=True)": lambda: a.apply(v, inverse=True),
        "inv": lambda: a.inv(),
        "as_euler": lambda: a.as_euler("zyx"),
    }


def _same(x, y):
    """The same rotations (quaternions up to sign: rigidkit.scipy returns the
    canonical one where scipy's may be its negative) or the same arrays."""
    x = x.as_matrix() if hasattr(x, "as_matrix") else np.asarray(x)
    y = y.as_matrix() if hasattr(y, "as_matrix") else np.asarray(y)
    if x.shape != y.shape:
        return False
    if x.shape[-1] == 4:
        return np.allclose(np.abs(np.sum(x * y, axis=-1)), 1.0, rtol=0, atol=1e-12)
    return np.allclose(x, y, rtol=0, atol=1e-12)


def time_pair(f, g, min_time, repeats):
    n = 1
    while timeit.timeit(f, number=n) < min_time / 4:
        n *= 2
    tf, tg = [], []
    for _ in range(repeats):
        tf.append(timeit.timeit(f, number=n) / n)
        tg.append(timeit.timeit(g, number=n) / n)
    return min(tf), min(tg)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--n", type=int, default=10**6, help="batch size of the batch cases")
    p.add_argument("--threads", type=int, default=1)
    p.add_argument("--repeats", type=int, default=5)
    p.add_argument("--min-time", type=float, default=0.05)
    args = p.parse_args(argv)
    print(f"rigidkit threads: {args.threads}; float64; min of {args.repeats} repeats\n")
    print("| case | N | scipy | rigidkit.scipy | speed-up |")
    print("|---|---:|---:|---:|---:|")
    bad = False
    for N in (1, args.n):
        sc, kc = cases(SR, N), cases(KR, N)
        for name in sc:
            if not _same(sc[name](), kc[name]()):
                print(f"MISMATCH: {name}, N = {N}", file=sys.stderr)
                bad = True
                continue
            ts, tk = time_pair(sc[name], kc[name], args.min_time, args.repeats)
            unit, k = ("us", 1e6) if N == 1 else ("ms", 1e3)
            print(f"| {name} | {N} | {ts * k:.2f} {unit} | {tk * k:.2f} {unit} | {ts / tk:.1f}x |")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
