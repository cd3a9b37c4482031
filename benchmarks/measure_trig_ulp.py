"""The ulp errors of trig.hpp's hand-written lane functions, at full size.

Reproduces the figures that src/rigidkit/_kernels/trig.hpp, docs/speed.md and
benchmarks/README.md state: vatan2 and vatan2_q1 (atan2) and vsincos (sin,
cos), reached through the test-only gufuncs ``_test_atan2``,
``_test_atan2_q1`` and ``_test_sincos`` (one call per element).  The regimes
are those of tests/trig_cases.py, which tests/test_trig.py runs at a few
thousand points.

Every element is scored against long double (x87, 64-bit significand:
``np.arctan2``, ``np.sin``, ``np.cos`` on ``np.longdouble`` call glibc's
atan2l, sinl, cosl, within an ulp of long double, i.e. 1/2048 ulp of
double), in ulps of the exact value; then the worst 20 elements of each
regime are rescored against mpmath at 200 bits, and the table gives that
mpmath figure (it must agree with the long-double one to 0.01 ulp).  Where
long double is no wider than double, every element is scored with mpmath
(slow: use a small --n).

    python benchmarks/measure_trig_ulp.py            # 1.2e7 atan2 pairs (1.5e6 per regime), 1.2e7 sin/cos inputs: 15-35 s
    python benchmarks/measure_trig_ulp.py --n 20000  # per regime

It prints a Markdown table and checks nothing about timings.
"""

from __future__ import annotations

import argparse
import pathlib
import sys
import time

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "tests"))
import trig_cases as tc  # noqa: E402

from rigidkit._kernels import _gufuncs as gu  # noqa: E402

LD = np.longdouble
WIDE = np.finfo(LD).nmant >= 63
CHUNK = 500_000


def ulps_ld(got, ref):
    """|got − ref| in ulps of ref (long double), element-wise."""
    ref = np.asarray(ref, LD)
    _, e = np.frexp(ref)
    ulp = np.ldexp(LD(1), np.maximum(e.astype(np.int64) - 53, -1074))
    err = np.abs(got.astype(LD) - ref) / ulp
    return np.where(np.isfinite(got), err, np.inf).astype(np.float64)


def score(kind, args, got):
    """(long-double ulps of every element, mpmath ulps of the worst 20, worst input)."""
    if kind == "atan2":
        y, x = args
        ld = ulps_ld(got, np.arctan2(y.astype(LD), x.astype(LD))) if WIDE else None
        exact = lambda i: tc.exact_atan2(y[i], x[i])  # noqa: E731
    else:
        x = args[0]
        f = np.sin if kind == "sin" else np.cos
        ld = ulps_ld(got, f(x.astype(LD))) if WIDE else None
        exact = lambda i: tc.exact_sincos(x[i])[0 if kind == "sin" else 1]  # noqa: E731
    if ld is None:
        ld = np.array([tc.ulps(got[i], exact(i)) for i in range(got.size)])
    worst = np.argsort(ld)[-20:]
    mp_ulps = [(tc.ulps(got[i], exact(i)), i) for i in worst]
    m, i = max(mp_ulps)
    return float(ld.max()), m, tuple(float(a[i]) for a in args)


def run(kind, regimes, n, rng):
    rows = []
    for name, regime in regimes.items():
        ld_max, mp_max, where = 0.0, 0.0, None
        for start in range(0, n, CHUNK):
            m = min(CHUNK, n - start)
            if kind == "atan2":
                y, x = regime(rng, m)
                args, got = (y, x), gu._test_atan2(y, x)
            elif kind == "atan2_q1":
                y, x = regime(rng, m)
                y, x = np.abs(y), np.abs(x)
                keep = (y > 0) | (x > 0)  # vatan2_q1 is not defined at (0, 0)
                y, x = y[keep], x[keep]
                args, got = (y, x), gu._test_atan2_q1(y, x)
            else:
                x = regime(rng, m)
                s, c = gu._test_sincos(x)
                args, got = (x,), (s if kind == "sin" else c)
            a, b, w = score("atan2" if kind.startswith("atan2") else kind, args, got)
            if abs(a - b) > 0.01 and a < 1e6:  # long double and mpmath must agree on the worst elements
                print(f"warning: {kind} {name}: long double {a:.4f} ulp, mpmath {b:.4f} ulp", file=sys.stderr)
            ld_max = max(ld_max, a)
            if b >= mp_max:
                mp_max, where = b, w
        rows.append((name, n, mp_max, where))
    return rows


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--n", type=int, default=1_500_000, help="inputs per regime (default 1.5e6)")
    ap.add_argument("--seed", type=int, default=2026)
    args = ap.parse_args(argv)
    rng = np.random.default_rng(args.seed)
    t0 = time.perf_counter()
    n_sc = args.n * 8 // len(tc.SINCOS_REGIMES)  # the same total for sin/cos as for atan2
    tables = [
        ("vatan2(y, x)", run("atan2", tc.ATAN2_REGIMES, args.n, rng)),
        ("vatan2_q1(|y|, |x|)", run("atan2_q1", tc.ATAN2_REGIMES, args.n, rng)),
        ("vsincos: sin x", run("sin", tc.SINCOS_REGIMES, n_sc, rng)),
        ("vsincos: cos x", run("cos", tc.SINCOS_REGIMES, n_sc, rng)),
    ]
    took = time.perf_counter() - t0
    reference = "long double (x87), worst 20 per regime rescored with mpmath" if WIDE else "mpmath, every element"
    print(f"# trig.hpp ulp errors ({reference}; seed {args.seed}; {took:.0f} s)\n")
    for title, rows in tables:
        total = sum(r[1] for r in rows)
        print(f"## {title}: worst {max(r[2] for r in rows):.3f} ulp over {total:.3g} inputs\n")
        print("| regime | inputs | worst ulp | at |")
        print("|---|---|---|---|")
        for name, n, m, where in rows:
            print(f"| {name} | {n:.3g} | {m:.3f} | {', '.join(f'{v:.17g}' for v in where)} |")
        print()


if __name__ == "__main__":
    main()
