"""Time FrameGraph lookups at times against pytransform3d's TemporalTransformManager.

Issue 15's targets: a lookup at one time faster than pytransform3d's, and a
batch of 1e4 times at least 50× faster.  The graph is a chain of stamped
edges (world -> odom -> base -> camera, ``--edges`` of them, each
``--stamps`` poses at 100 Hz with the same stamps), built identically in
both libraries, in this one process; times are the minimum over repeats of
the mean over enough loops to fill a repeat, the repeats of the two
libraries interleaved (``bench_foundation.time_stmts``), reported as ratios
(pytransform3d's time / rigidkit's; > 1 means rigidkit is faster).  Nothing
here asserts anything about times.

What the two compute differs between stamps: rigidkit interpolates each
edge by slerp of the rotation and linear interpolation of the translation
(tf2's choice), pytransform3d by screw linear interpolation (ScLERP) of the
dual quaternions.  The rotations agree (ScLERP's rotation is slerp), the
translations do not.  So before timing the results are checked to agree at
the stamps (the whole pose, within AGREE_EPS eps per edge on the path) and,
between stamps, in rotation only; a failure exits with status 1
(``--mutate`` spoils rigidkit's result on purpose to show it).

    python benchmarks/bench_frames.py                 # full run
    python benchmarks/bench_frames.py --quick         # smoke run
    python benchmarks/bench_frames.py --write-tables  # the section of benchmarks/README.md
    python benchmarks/bench_frames.py --check-only --mutate   # must exit 1
"""

from __future__ import annotations

import argparse
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

import rigidkit as rk  # noqa: E402
from bench_foundation import fmt_time, run_info, time_stmts, write_section  # noqa: E402

# Both sides compose the same matrices at a stamp (pytransform3d by way of
# its position-quaternion form: a quaternion round trip of a few eps), one
# product per edge: 32 eps per edge bounds the difference.
AGREE_EPS = 32
FRAMES = ["world", "odom", "base", "camera", "tool", "tip"]
BATCH = 10_000


def chain(n_edges, n_stamps, seed=0):
    """The edges: (parent, child, times, Pose batch), the same stamps on every edge."""
    rng = np.random.default_rng(seed)
    times = np.arange(n_stamps) * 0.01
    edges = []
    for k in range(n_edges):
        # A smooth trajectory: a random rotation vector walk, a random translation walk.
        rv = np.cumsum(rng.normal(scale=0.02, size=(n_stamps, 3)), axis=0)
        p = np.cumsum(rng.normal(scale=0.01, size=(n_stamps, 3)), axis=0)
        edges.append((FRAMES[k], FRAMES[k + 1], times, rk.Pose(rk.Rotation.from_rotvec(rv), p)))
    return edges


def build_rk(edges):
    g = rk.FrameGraph(buffer=None)
    for a, b, t, T in edges:
        g.set_transform(a, b, T, times=t)
    return g


def build_p3d(edges):
    from pytransform3d.transform_manager import NumpyTimeseriesTransform, TemporalTransformManager

    tm = TemporalTransformManager(check=False)
    for a, b, t, T in edges:
        # pytransform3d: add_transform(from, to, A2B) is T_to_from; pqs are (x, y, z, qw, qx, qy, qz).
        tm.add_transform(b, a, NumpyTimeseriesTransform(t, T.as_pq(scalar_first=True)))
    return tm


def agree_or_exit(g, tm, edges, mutate=False):
    target, source = edges[0][0], edges[-1][1]
    times = edges[0][2]
    rng = np.random.default_rng(1)
    at = rng.choice(times[1:-1], 50, replace=False)
    between = rng.uniform(times[0], times[-1], 50)
    ours_at = g.get(target, source, at).as_matrix()
    ours_between = g.get(target, source, between).as_matrix()
    if mutate:
        ours_at = ours_at.copy()
        ours_at[7, 0, 3] += 1e-9
    theirs_at = tm.get_transform_at_time(source, target, at)
    theirs_between = tm.get_transform_at_time(source, target, between)
    bound = AGREE_EPS * len(edges) * np.finfo(np.float64).eps
    scale = 1 + np.abs(theirs_at[:, :3, 3]).max()
    err_at = max(np.abs(ours_at[:, :3, :3] - theirs_at[:, :3, :3]).max(), np.abs(ours_at[:, :3, 3] - theirs_at[:, :3, 3]).max() / scale)
    err_rot = np.abs(ours_between[:, :3, :3] - theirs_between[:, :3, :3]).max()
    if not (err_at <= bound and err_rot <= bound):
        sys.exit(
            f"FAILED: FrameGraph.get({target!r}, {source!r}, t) and pytransform3d disagree: at the stamps "
            f"{err_at / np.finfo(float).eps:.3g} eps, rotations between stamps {err_rot / np.finfo(float).eps:.3g} eps "
            f"(bound {AGREE_EPS * len(edges)} eps)"
        )
    return err_at, err_rot


def run(n_edges, n_stamps, repeats, min_time):
    edges = chain(n_edges, n_stamps)
    g, tm = build_rk(edges), build_p3d(edges)
    target, source = edges[0][0], edges[-1][1]
    rng = np.random.default_rng(2)
    t_end = edges[0][2][-1]
    ns = dict(g=g, tm=tm, a=target, b=source, t1=float(rng.uniform(0, t_end)), tn=rng.uniform(0, t_end, BATCH))
    ns.update(edges=edges, build_rk=build_rk, build_p3d=build_p3d)
    rows = [
        ("one lookup at one time", "g.get(a, b, t1)", "tm.get_transform_at_time(b, a, t1)", 1, 1.0),
        (f"one lookup at {BATCH} times", "g.get(a, b, tn)", "tm.get_transform_at_time(b, a, tn)", BATCH, 50.0),
        ("build the graph", "build_rk(edges)", "build_p3d(edges)", 1, None),
    ]
    stmts = [s for _, ours, theirs, _, _ in rows for s in (ours, theirs)]
    times = time_stmts(stmts, ns, repeats, min_time)
    out = []
    for k, (name, ours, theirs, per, target_ratio) in enumerate(rows):
        out.append((name, ours, theirs, per, target_ratio, times[2 * k], times[2 * k + 1]))
    return out


def table(info, results, n_edges, n_stamps, errs):
    lines = [
        f"Generated by `python benchmarks/bench_frames.py {info['config']} --write-tables` on {info['date']}, "
        f"rigidkit commit `{info['commit']}`, float64, {info['machine']}, {info['versions']}, pytransform3d "
        f"{pytransform3d_version()} (shared machine, load average {info['load']} over 1 / 5 / 15 min at the end: "
        "ratios measured side by side, repeats interleaved, minimum over the repeats).",
        "",
        f"A chain of {n_edges} stamped edges ({' -> '.join(FRAMES[: n_edges + 1])}), each {n_stamps} poses at "
        f"100 Hz; the lookup composes the whole chain. rigidkit: `FrameGraph.get(target, source, t)`; "
        "pytransform3d: `TemporalTransformManager.get_transform_at_time(source, target, t)` over "
        "`NumpyTimeseriesTransform` edges. Checked before timing: the same poses at the stamps "
        f"({errs[0] / np.finfo(float).eps:.1f} eps), the same rotations between stamps "
        f"({errs[1] / np.finfo(float).eps:.1f} eps; the translations differ there by design: "
        "slerp + lerp against ScLERP).",
        "",
        "| operation | rigidkit | pytransform3d | rigidkit per time | ratio | target |",
        "|---|---:|---:|---:|---:|---|",
    ]
    for name, ours, theirs, per, target, t_ours, t_theirs in results:
        ratio = t_theirs / t_ours
        goal = "—" if target is None else f"{target:g}× {'met' if ratio >= target else 'missed'}"
        per_time = fmt_time(t_ours / per).strip() if per > 1 else ""
        lines.append(
            f"| {name} | {fmt_time(t_ours).strip()} | {fmt_time(t_theirs).strip()} | {per_time} | **{ratio:.1f}×** | {goal} |"
        )
    lines.append("")
    lines.append("(`python benchmarks/bench_frames.py --write-tables` regenerates this section.)")
    return "\n".join(lines)


def pytransform3d_version():
    import pytransform3d

    return getattr(pytransform3d, "__version__", "?")


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--quick", action="store_true", help="smoke run: short repeats")
    p.add_argument("--edges", type=int, default=3, help="stamped edges in the chain (≤ 5)")
    p.add_argument("--stamps", type=int, default=1000, help="stamps per edge")
    p.add_argument("--repeats", type=int, default=5)
    p.add_argument("--min-time", type=float, default=0.1)
    p.add_argument("--check-only", action="store_true")
    p.add_argument("--mutate", action="store_true", help="spoil rigidkit's result before the check (must exit 1)")
    p.add_argument("--write-tables", action="store_true")
    args = p.parse_args(argv)
    try:
        import pytransform3d  # noqa: F401
    except ImportError:
        sys.exit("bench_frames.py compares against pytransform3d: pip install pytransform3d")
    edges = chain(args.edges, args.stamps)
    errs = agree_or_exit(build_rk(edges), build_p3d(edges), edges, args.mutate)
    print(f"agreement: at the stamps {errs[0] / np.finfo(float).eps:.2f} eps, rotations between stamps "
          f"{errs[1] / np.finfo(float).eps:.2f} eps (bound {AGREE_EPS * args.edges} eps)")  # fmt: skip
    if args.check_only:
        return 0
    repeats, min_time = (2, 0.02) if args.quick else (args.repeats, args.min_time)
    results = run(args.edges, args.stamps, repeats, min_time)
    print(f"\n{'operation':28s} {'rigidkit':>10s} {'pytransform3d':>14s} {'ratio':>8s}")
    for name, _, _, _, _, t_ours, t_theirs in results:
        print(f"{name:28s} {fmt_time(t_ours):>10s} {fmt_time(t_theirs):>14s} {t_theirs / t_ours:7.1f}x")
    if args.write_tables:
        config = f"--edges {args.edges} --stamps {args.stamps} --repeats {repeats} --min-time {min_time:g}"
        info = run_info(np.float64, config)
        write_section(os.path.join(HERE, "README.md"), "bench_frames-time", table(info, results, args.edges, args.stamps, errs))
        print("\nwrote benchmarks/README.md (section bench_frames-time)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
