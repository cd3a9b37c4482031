"""The fuzz families of tests/fuzz.py, run longer than CI runs them.

    python benchmarks/fuzz_long.py                    # 20 seeds x 512 elements per function and dtype
    python benchmarks/fuzz_long.py --seeds 200 --n 2048

For every public gufunc-backed function, float32 and float64, each seed's
family is called element by element and as one batch, with warnings turned
into errors.  It reports every call that raised anything but ValueError or
TypeError, warned, printed the generic "a kernel rejected an element" or an
internal kernel's name, or whose batch differs from its elements called
alone; and exits non-zero if there was any.  Thread counts are compared by
tests/test_fuzz.py (one process per count); run this script under
RIGIDKIT_NUM_THREADS=1 and =8 and compare the digests it prints to do the
same at this size.
"""

from __future__ import annotations

import argparse
import hashlib
import pathlib
import sys
import time
import warnings

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "tests"))
import fuzz  # noqa: E402


def run_family(case, seed, n, dtype):
    """(problems, calls, digest) for one family."""
    args = fuzz.family(case, seed, n, dtype)
    problems, calls = [], 0
    alone = []
    for i in range(n):
        calls += 1
        try:
            o = fuzz.outcome(case.func, tuple(a[i] for a in args))
        except Exception as err:  # noqa: BLE001 - the point is to catch anything else
            problems.append(f"{case.name} seed {seed} element {i}: {type(err).__name__}: {err}")
            o = ("crash",)
        if o[0] == "error":
            finite = all(np.isfinite(a[i]).all() for a in args)
            problems += fuzz.check_message(case.name, o[2], finite)
        alone.append(o)
    good = [i for i, o in enumerate(alone) if o[0] == "ok"]
    calls += 1
    batch = fuzz.outcome(case.func, tuple(a[good] for a in args))
    expect = b"".join(alone[i][3] for i in good)
    if batch[0] != "ok" or batch[3] != expect:
        problems.append(f"{case.name} seed {seed}: the batch of valid elements differs from its elements alone")
    return problems, calls, fuzz.digest(batch)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=20)
    parser.add_argument("--n", type=int, default=512)
    args = parser.parse_args(argv)
    warnings.simplefilter("error")
    start = time.perf_counter()
    problems, calls = [], 0
    total = hashlib.sha256()
    for case in fuzz.CASES:
        for dtype in (np.float32, np.float64):
            for seed in range(args.seeds):
                p, c, d = run_family(case, seed, args.n, dtype)
                problems += p
                calls += c
                total.update(d.encode())
    print(f"{calls} calls over {len(fuzz.CASES)} functions x 2 dtypes x {args.seeds} seeds in {time.perf_counter() - start:.0f} s")
    print(f"digest of every batch result: {total.hexdigest()[:16]}")
    for line in problems[:50]:
        print(line)
    print(f"{len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
