"""Time rigidkit's objects against scipy's, one object at a time.

Single-object calls are where an object layer's overhead shows: every
operation here works on one rotation or one pose, so the time is almost all
Python and dispatch.  rigidkit.Rotation / Pose against
scipy.spatial.transform.Rotation / RigidTransform, side by side in this one
process, reported as ratios (scipy time / rigidkit time; > 1 means rigidkit
is faster).  The FrameGraph lookups are timed against pytransform3d's
TransformManager when it is installed (``pip install pytransform3d``): the
uncached lookup is the comparison, the cached one (an LRU hit) has none.
``--write-tables`` regenerates the marked sections of benchmarks/README.md and
docs/speed.md from this run.

Times are the minimum over repeats of the mean over enough loops to fill a
repeat, with the repeats of the two libraries interleaved
(``bench_foundation.time_stmts``).  Nothing here asserts anything.

    python benchmarks/bench_objects.py            # full run
    python benchmarks/bench_objects.py --quick    # smoke run
    python benchmarks/bench_objects.py --write-tables
    python benchmarks/bench_objects.py --check-only --mutate "inverse"   # must exit 1

Before timing, every row's two results are checked to be the same thing:
rebuilt as rotation matrices (and translations, for poses) by one rule for
both libraries, the angle between the rotations and the relative difference
of the vectors are at most AGREE_EPS eps; a failure names the row and exits
with status 1 (``--mutate ROW`` spoils one row on purpose to show it).
"""

from __future__ import annotations

import argparse
import os
import sys

import numpy as np
from scipy.spatial.transform import RigidTransform, Rotation as SR

import rigidkit as rk
from bench_foundation import (
    DOCS, MUTATE_EPS, _matrix_of_quat, fmt_time, header, mtime, run_info, time_stmts, write_section,
)  # fmt: skip

# (name, rigidkit statement, scipy statement, target ratio or None, kind of
# rigidkit's result, kind of scipy's): the kinds say how check_agreement
# rebuilds each result (see rebuild).
CASES = [
    ("compose two rotations", "a @ b", "sa * sb", 4.0, "object", "object"),
    ("construct from a matrix", "Rotation.from_matrix(M)", "SR.from_matrix(M)", 4.0, "object", "object"),
    ("apply to one vector", "a @ v", "sa.apply(v)", 4.0, "vector", "vector"),
    ("read the quaternion (native order)", "a.as_quat_wxyz()", "sa.as_quat()", 4.0, "quat_wxyz", "quat_xyzw"),
    ("read the quaternion, xyzw", "a.as_quat_xyzw()", "sa.as_quat()", None, "quat_xyzw", "quat_xyzw"),
    ("read the quaternion, wxyz", "a.as_quat_wxyz()", "sa.as_quat(scalar_first=True)", None, "quat_wxyz", "quat_wxyz"),
    ("construct from a quaternion", "Rotation.from_quat_wxyz(q)", "SR.from_quat(q, scalar_first=True)", None,
     "object", "object"),  # fmt: skip
    ("inverse", "a.inv()", "sa.inv()", None, "object", "object"),
    ("read the matrix", "a.as_matrix()", "sa.as_matrix()", None, "matrix", "matrix"),
    ("compose, labelled frames", "a_AB @ b_BC", "sa * sb", None, "object", "object"),
    ("compose two poses", "T @ U", "sT * sU", None, "object", "object"),
    ("pose applied to one point", "T @ v", "sT.apply(v)", None, "vector", "vector"),
    ("pose from a 4x4 matrix", "Pose.from_matrix(H)", "RigidTransform.from_matrix(H)", None, "object", "object"),
    ("pose inverse", "T.inv()", "sT.inv()", None, "object", "object"),
]
ROWS = [c[0] for c in CASES]

def make_namespace():
    a, b = rk.Rotation.random((), 1), rk.Rotation.random((), 2)
    T, U = rk.Pose.random((), 3), rk.Pose.random((), 4)
    ns = dict(
        Rotation=rk.Rotation,
        Pose=rk.Pose,
        SR=SR,
        RigidTransform=RigidTransform,
        a=a,
        b=b,
        a_AB=rk.Rotation.from_quat_wxyz(a.as_quat_wxyz(), frames=("A", "B")),
        b_BC=rk.Rotation.from_quat_wxyz(b.as_quat_wxyz(), frames=("B", "C")),
        sa=SR.from_quat(a.as_quat_xyzw()),
        sb=SR.from_quat(b.as_quat_xyzw()),
        M=a.as_matrix(),
        q=a.as_quat_wxyz(),
        v=np.array([0.3, -1.2, 2.5]),
        T=T,
        U=U,
        sT=RigidTransform.from_matrix(T.as_matrix()),
        sU=RigidTransform.from_matrix(U.as_matrix()),
        H=T.as_matrix(),
    )
    return ns


# The agreement bound, in eps of float64.  Each row is one operation on
# single objects made from unit quaternions (Rotation.random, Pose.random):
# each library's result is within a few eps of the exact one (rigidkit's
# budgets are 4 eps, docs/accuracy.md; scipy's of the same order), a pose
# composition or inverse rounds the translation once more (R p + t: ≤ 3 eps
# of |R p| + |t|), and rebuilding a quaternion or a scipy object as a matrix
# rounds a few times more (≤ 3 eps for R(q)).  So two correct results differ
# by at most about 2·(4 + 3) + 3 = 17 eps, as rotations or relative to the
# vector; 32 (bench_foundation.py's bound) leaves room for scipy's worst
# case.  A real defect (a transposed matrix, a wrong sign, a scalar-first
# quaternion read as scalar-last, a formula off by 1e-12) is orders of
# magnitude larger: --mutate spoils one row by 256 eps and must fail.
AGREE_EPS = 32.0
EPS = float(np.finfo(np.float64).eps)


def rebuild(kind, out):
    """(rotation matrix (3, 3), translation (3,) or None) that a statement's
    result stands for, by one rule whichever library produced it, so the sign
    of a quaternion or the order of its components cannot make two equal
    rotations differ; for ``vector`` (a rotated or transformed vector)
    (None, the vector).  ``object`` is a rotation or a pose of either library,
    read through ``as_matrix()`` (3x3 or 4x4)."""
    if kind == "object":
        out = out.as_matrix()
        kind = "matrix"
    out = np.asarray(out, dtype=np.float64)
    if kind == "vector":
        return None, out
    if kind == "matrix":
        return (out[:3, :3], out[:3, 3]) if out.shape == (4, 4) else (out, None)
    if kind == "quat_wxyz":
        return _matrix_of_quat(out), None
    if kind == "quat_xyzw":
        return _matrix_of_quat(np.roll(out, 1)), None
    raise AssertionError(kind)


def discrepancy(a, b):
    """The largest discrepancy between two rebuilt results, in eps: for the
    rotations ‖A − B‖_F / √2 (the angle between them, to within θ³/24, as in
    bench_foundation.discrepancy, and any departure of either from a
    rotation); for the vectors or translations ‖u − v‖ / ‖v‖.  A missing
    part on one side only (a rotation against a pose) is infinite."""
    err = 0.0
    for x, y, rotation in ((a[0], b[0], True), (a[1], b[1], False)):
        if x is None and y is None:
            continue
        if x is None or y is None or x.shape != y.shape:
            return float("inf")
        if rotation:
            err = max(err, float(np.linalg.norm(x - y)) / np.sqrt(2.0))
        else:
            err = max(err, float(np.linalg.norm(x - y) / np.linalg.norm(y)))
    return err / EPS


def mutated(part):
    """A rebuilt part with every third entry scaled by 1 + MUTATE_EPS·eps
    (a copy): the deliberate defect of ``--mutate ROW``."""
    if part is None:
        return None
    spoilt = np.array(part, copy=True)
    spoilt.reshape(-1)[::3] *= 1 + MUTATE_EPS * EPS
    return spoilt


def check_agreement(ns, mutate=None):
    """Every CASES row: the two libraries' results, rebuilt by
    :func:`rebuild`, differ by at most AGREE_EPS eps (NaN fails too).
    ``mutate`` names a row whose rigidkit result is spoilt first.  Returns
    {row: discrepancy in eps}; exits with status 1, naming each failing row,
    if any fails.  Not a timing check."""
    errs, failed = {}, []
    for name, ours, theirs, _, rk_kind, sp_kind in CASES:
        a = rebuild(rk_kind, eval(ours, ns))
        if name == mutate:
            a = tuple(mutated(part) for part in a)
        errs[name] = err = discrepancy(a, rebuild(sp_kind, eval(theirs, ns)))
        if not err <= AGREE_EPS:
            failed.append(name)
    for name in failed:
        print(
            f"FAILED: rigidkit and scipy disagree on {name!r}: {errs[name]:.3g} eps > {AGREE_EPS:g} eps "
            "(as rotations, and relative for vectors and translations)",
            file=sys.stderr,
        )
    if failed:
        sys.exit(1)
    return errs


def run_objects(repeats, min_time):
    """Times of every CASES row; returns [(name, ours, theirs, target, t_ours, t_theirs)]."""
    ns = make_namespace()
    rows = []
    print(f"\n{'operation (one object)':38s} {'rigidkit':>10s} {'scipy':>10s} {'ratio':>7s} {'target':>7s}")
    for name, ours, theirs, target, *_ in CASES:
        t_ours, t_theirs = time_stmts([ours, theirs], ns, repeats, min_time)
        rows.append((name, ours, theirs, target, t_ours, t_theirs))
        ratio = t_theirs / t_ours
        goal = "" if target is None else f"{target:.0f}x {'met' if ratio >= target else 'MISSED'}"
        print(f"{name:38s} {fmt_time(t_ours):>10s} {fmt_time(t_theirs):>10s} {ratio:6.1f}x {goal:>7s}")
        print(f"{'':38s}   {ours}  vs  {theirs}")
    return rows


def random_tree(n, rng):
    """A random tree of n frames: frame i's parent is uniform among 0..i-1
    (depth grows like log n, as in a real scene graph)."""
    poses = rk.Pose.random((n - 1,), rng)
    parents = [int(rng.integers(0, i)) for i in range(1, n)]
    return [(f"f{p}", f"f{i}", poses[i - 1]) for i, p in zip(range(1, n), parents)]


def graph_agree_or_exit(edges, pairs, peer_get, graph):
    """pytransform3d's and rigidkit's lookups are the same poses: for each
    pair, the rotations within AGREE_EPS eps of each other and the
    translations within AGREE_EPS eps relative, per transform on the path
    (each composition along a path of L edges adds at most about one
    composition's error, so the bound scales with L ≤ depth(a) + depth(b));
    exits with status 1 naming the pair otherwise."""
    parent = {child: par for par, child, _ in edges}

    def depth(f):
        d = 0
        while f in parent:
            f, d = parent[f], d + 1
        return d

    for a, b in pairs:
        ours = rebuild("matrix", graph.get(a, b).as_matrix())
        err = discrepancy(ours, rebuild("matrix", peer_get(a, b)))
        bound = AGREE_EPS * max(1, depth(a) + depth(b))
        if not err <= bound:
            sys.exit(f"FAILED: FrameGraph.get({a!r}, {b!r}) and pytransform3d disagree: {err:.3g} eps > {bound:g} eps")


def run_graph(n, lookups, repeats, min_time):
    rng = np.random.default_rng(5)
    edges = random_tree(n, rng)
    pairs = [(f"f{int(i)}", f"f{int(j)}") for i, j in rng.integers(0, n, size=(lookups, 2))]
    ns = dict(rk=rk, edges=edges, pairs=pairs)
    ns["g"] = rk.FrameGraph(rk.Pose.from_matrix(T.as_matrix(), frames=(a, b)) for a, b, T in edges)
    ns["cold"] = rk.FrameGraph(rk.Pose.from_matrix(T.as_matrix(), frames=(a, b)) for a, b, T in edges)
    stmts = {
        "build the graph": "rk.FrameGraph(rk.Pose.from_matrix(T.as_matrix(), frames=(a, b)) for a, b, T in edges)",
        "lookup, uncached (path composed)": "cold._cache.clear()\nfor a, b in pairs: cold.get(a, b)",
        "lookup, cached (an LRU hit)": "for a, b in pairs: g.get(a, b)",
    }
    # pytransform3d's get_transform walks its precomputed shortest path and
    # composes the transforms on every call (it has no cache of results), so
    # the like-for-like comparison is the uncached lookup; the cached one is
    # reported as what it is, with no ratio.
    peer_stmt = None
    try:
        from pytransform3d.transform_manager import TransformManager

        tm = TransformManager(check=False)
        for a, b, T in edges:
            tm.add_transform(b, a, T.as_matrix())  # pytransform3d: add_transform(from, to, A2B) = T_to_from
        ns["tm"] = tm
        peer_stmt = "for a, b in pairs: tm.get_transform(b, a)"
        graph_agree_or_exit(edges, pairs[:20], lambda a, b: tm.get_transform(b, a), ns["g"])
    except ImportError:
        pass
    for a, b in pairs:  # fill the cached graph's LRU
        ns["g"].get(a, b)
    names = list(stmts)
    timed = [stmts[k] for k in names] + ([peer_stmt] if peer_stmt else [])
    times = dict(zip(names + ["peer"], time_stmts(timed, ns, repeats, min_time)))
    print(f"\nFrameGraph, random tree of {n} frames, {lookups} random lookups per call")
    print(f"{'operation':38s} {'rigidkit':>10s} {'per lookup':>11s} {'pytransform3d':>14s} {'ratio':>7s}")
    for name in names:
        t = times[name]
        per = fmt_time(t / lookups) if "lookup" in name else ""
        line = f"{name:38s} {fmt_time(t):>10s} {per:>11s}"
        if "uncached" in name and peer_stmt:
            line += f" {fmt_time(times['peer'] / lookups):>14s} {times['peer'] / t:6.1f}x"
        print(line)
    return times


def tables(info, rows, graph, n, lookups):
    out = [
        f"Generated by `python benchmarks/bench_objects.py {info['config']} --write-tables` on {info['date']}, "
        f"rigidkit commit `{info['commit']}`, float64, {info['machine']}, {info['versions']} "
        f"(shared machine, load average {info['load']} over 1 / 5 / 15 min at the end: ratios measured "
        "side by side, repeats interleaved, minimum over the repeats). "
        "Single objects: both sides on one thread.",
        "",
        "| operation | rigidkit | scipy | rigidkit time | scipy time | ratio | target |",
        "|---|---|---|---:|---:|---:|---|",
    ]
    for name, ours, theirs, target, t_ours, t_theirs in rows:
        ratio = t_theirs / t_ours
        goal = "—" if target is None else f"{target:.0f}× {'met' if ratio >= target else 'missed'}"
        out.append(f"| {name} | `{ours}` | `{theirs}` | {mtime(t_ours)} | {mtime(t_theirs)} | {ratio:.1f}× | {goal} |")
    out += [
        "",
        f"FrameGraph: a random tree of {n} frames (frame i's parent uniform among the earlier ones), "
        f"{lookups} random lookups per call. pytransform3d's `TransformManager.get_transform` walks the "
        "path (its shortest paths are precomputed when transforms are added) and composes the transforms "
        "on every call, with no cache of results, so the comparison is rigidkit's uncached lookup (its LRU "
        "cleared before each call). rigidkit's cached lookup is a dict hit, reported for what it costs "
        "and compared with nothing.",
        "",
        "| operation | rigidkit per call | per lookup | pytransform3d per lookup | ratio |",
        "|---|---:|---:|---:|---:|",
        f"| build the graph | {mtime(graph['build the graph'])} | | | |",
    ]
    t = graph["lookup, uncached (path composed)"]
    if "peer" in graph:
        out.append(
            f"| lookup, uncached (path composed) | {mtime(t)} | {mtime(t / lookups)} | "
            f"{mtime(graph['peer'] / lookups)} | **{graph['peer'] / t:.1f}×** |"
        )
    else:
        out.append(f"| lookup, uncached (path composed) | {mtime(t)} | {mtime(t / lookups)} | (not installed) | |")
    t = graph["lookup, cached (an LRU hit)"]
    out.append(f"| lookup, cached (an LRU hit; no counterpart) | {mtime(t)} | {mtime(t / lookups)} | — | — |")
    return "\n".join(out) + "\n"


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true", help="fewer, shorter repeats (smoke run)")
    parser.add_argument("--repeats", type=int, help="repeats per measurement (default 7, 3 with --quick)")
    parser.add_argument("--frames", type=int, default=2000, help="frames in the FrameGraph benchmark")
    parser.add_argument("--min-time", type=float, help="seconds per repeat (default 0.2, 0.02 with --quick)")
    parser.add_argument(
        "--write-tables", action="store_true",
        help="regenerate the marked sections of benchmarks/README.md and docs/speed.md",
    )
    parser.add_argument("--check-only", action="store_true", help="only the agreement check (prints every row)")
    parser.add_argument(
        "--mutate", metavar="ROW", choices=ROWS,
        help="spoil rigidkit's result of one row before the agreement check (which must then fail)",
    )  # fmt: skip
    args = parser.parse_args(argv)
    repeats = args.repeats or (3 if args.quick else 7)
    min_time = args.min_time or (0.02 if args.quick else 0.2)
    header(np.float64)
    errs = check_agreement(make_namespace(), args.mutate)
    if args.check_only or args.mutate:
        for name, err in errs.items():
            print(f"  agreement {name:<38} {err:8.2f} eps (bound {AGREE_EPS:g})")
    print(f"agreement: every row within {AGREE_EPS:g} eps of scipy (as rotations; vectors relative)")
    if args.check_only:
        return
    rows = run_objects(repeats, min_time)
    lookups = 200
    graph = run_graph(args.frames, lookups, repeats, min_time)
    config = f"--repeats {repeats} --min-time {min_time:g}"
    if args.frames != 2000:
        config += f" --frames {args.frames}"
    text = tables(run_info(np.float64, config), rows, graph, args.frames, lookups)
    print()
    print(text)
    if args.write_tables:
        for path in DOCS:
            write_section(path, "bench_objects", text)
        print("wrote the tables into " + ", ".join(os.path.relpath(p) for p in DOCS))


if __name__ == "__main__":
    main()
