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
"""

from __future__ import annotations

import argparse
import os

import numpy as np
from scipy.spatial.transform import RigidTransform, Rotation as SR

import rigidkit as rk
from bench_foundation import DOCS, fmt_time, header, mtime, run_info, time_stmts, write_section

# (name, rigidkit statement, scipy statement, target ratio or None)
CASES = [
    ("compose two rotations", "a @ b", "sa * sb", 4.0),
    ("construct from a matrix", "Rotation.from_matrix(M)", "SR.from_matrix(M)", 4.0),
    ("apply to one vector", "a @ v", "sa.apply(v)", 4.0),
    ("read the quaternion (native order)", "a.as_quat_wxyz()", "sa.as_quat()", 4.0),
    ("read the quaternion, xyzw", "a.as_quat_xyzw()", "sa.as_quat()", None),
    ("read the quaternion, wxyz", "a.as_quat_wxyz()", "sa.as_quat(scalar_first=True)", None),
    ("construct from a quaternion", "Rotation.from_quat_wxyz(q)", "SR.from_quat(q)", None),
    ("inverse", "a.inv()", "sa.inv()", None),
    ("read the matrix", "a.as_matrix()", "sa.as_matrix()", None),
    ("compose, labelled frames", "a_AB @ b_BC", "sa * sb", None),
    ("compose two poses", "T @ U", "sT * sU", None),
    ("pose applied to one point", "T @ v", "sT.apply(v)", None),
    ("pose from a 4x4 matrix", "Pose.from_matrix(H)", "RigidTransform.from_matrix(H)", None),
    ("pose inverse", "T.inv()", "sT.inv()", None),
]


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


def check_agreement(ns):
    """The two libraries compute the same things (else the timing is moot)."""
    e = ns
    tol = 1e-12
    assert np.allclose((e["a"] @ e["b"]).as_matrix(), (e["sa"] * e["sb"]).as_matrix(), atol=tol)
    assert np.allclose(e["a"] @ e["v"], e["sa"].apply(e["v"]), atol=tol)
    assert np.allclose((e["T"] @ e["U"]).as_matrix(), (e["sT"] * e["sU"]).as_matrix(), atol=tol)
    assert np.allclose(e["T"] @ e["v"], e["sT"].apply(e["v"]), atol=tol)


def run_objects(repeats, min_time):
    """Times of every CASES row; returns [(name, ours, theirs, target, t_ours, t_theirs)]."""
    ns = make_namespace()
    check_agreement(ns)
    rows = []
    print(f"\n{'operation (one object)':38s} {'rigidkit':>10s} {'scipy':>10s} {'ratio':>7s} {'target':>7s}")
    for name, ours, theirs, target in CASES:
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
        for a, b in pairs[:20]:
            assert np.allclose(tm.get_transform(b, a), ns["g"].get(a, b).as_matrix(), atol=1e-9)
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
    args = parser.parse_args(argv)
    repeats = args.repeats or (3 if args.quick else 7)
    min_time = args.min_time or (0.02 if args.quick else 0.2)
    header(np.float64)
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
