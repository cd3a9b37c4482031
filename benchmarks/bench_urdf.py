"""Forward kinematics of every link of the Panda: rigidkit against Pinocchio
and pytransform3d, in this one process, as ratios.

rigidkit: ``graph.set_joints(Q)`` for an array Q (N, 8) of configurations,
which builds every joint transform and the pose of every link for the whole
batch (one batched product per depth level), then ``graph.link_transforms()``
(a view, (N, 13, 4, 4)).  Pinocchio has no batched forward kinematics in
Python: its row is the loop a user writes, ``forwardKinematics`` +
``updateFramePlacements`` per configuration (C++ inside; the poses are left
in ``data.oMf``, not copied out, which favours Pinocchio).  pytransform3d's
``UrdfTransformManager``: ``set_joint`` per joint and ``get_transform`` per
link, per configuration (timed on fewer configurations and scaled, as its
time is linear in N).

Before timing, the three results are checked to agree on 100 configurations
within the bound of tests/test_urdf.py (4 eps (depth + 1) (1 + lever arm));
a failure exits with status 1.  Times are the minimum over repeats.  Nothing
here asserts a speed.

    python benchmarks/bench_urdf.py            # N = 1e4
    python benchmarks/bench_urdf.py --quick    # N = 1e3, fewer repeats
"""

from __future__ import annotations

import argparse
import os
import importlib.metadata
import pathlib
import platform
import sys
import time

import numpy as np

import rigidkit as rk

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

EPS = np.finfo(float).eps


def best(f, repeats):
    t = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        f()
        t.append(time.perf_counter() - t0)
    return min(t)


def fmt(s):
    return f"{s * 1e3:9.2f} ms" if s >= 1e-3 else f"{s * 1e6:9.1f} µs"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("-n", type=int, default=None, help="configurations (default 1e4; 1e3 with --quick)")
    ap.add_argument("--mutate", action="store_true",
                    help="spoil one entry of rigidkit's result by 1e-12 (about 4500 eps) before the agreement check (must exit 1)")
    ap.add_argument("--write-tables", action="store_true", help="write the section of benchmarks/README.md")
    args = ap.parse_args(argv)
    n = args.n or (1000 if args.quick else 10_000)
    repeats = 3 if args.quick else 7

    import pinocchio as pin

    robots = pathlib.Path(
        importlib.metadata.distribution("example-robot-data").locate_file("cmeel.prefix/share/example-robot-data/robots")
    )
    path = robots / "panda_description/urdf/panda.urdf"
    g = rk.FrameGraph.from_urdf(path)
    rng = np.random.default_rng(0)
    lims = np.array([g.joints[j].limits for j in g.joint_names])
    Q = rng.uniform(lims[:, 0], lims[:, 1], (n, len(g.joint_names)))

    model = pin.buildModelFromUrdf(str(path))
    data = model.createData()
    fids = [model.getFrameId(link, pin.BODY) for link in g.links]
    # Pinocchio's q: our coordinates by joint name (the mimic finger set by its rule)
    Qp = np.zeros((n, model.nq))
    for jid in range(1, model.njoints):
        name, jm = model.names[jid], model.joints[jid]
        j = g.joints[name]
        src = j.mimic.joint if j.mimic is not None else name
        col = Q[:, g.joint_slices[src].start]
        Qp[:, jm.idx_q] = col if j.mimic is None else j.mimic.multiplier * col + j.mimic.offset
    Qp = [np.ascontiguousarray(q) for q in Qp]

    def rigidkit_fk():
        g.set_joints(Q)
        return g.link_transforms()

    def pin_fk():
        for q in Qp:
            pin.forwardKinematics(model, data, q)
            pin.updateFramePlacements(model, data)

    # -- agreement, before any timing --
    X = rigidkit_fk()
    if args.mutate:
        X = X.copy()
        X[0, -1, 0, 3] += 1e-12
    depth = {g.root_link: (0, 0.0)}
    for link in g.links[1:]:
        j = next(j for j in g.joints.values() if j.child == link)
        d, L = depth[j.parent]
        depth[link] = (d + 1, L + float(np.linalg.norm(j.origin[:3, 3])))
    bound = np.array([4 * EPS * (d + 1) * (1 + L) for d, L in (depth[link] for link in g.links)])
    worst = 0.0
    for k in range(min(n, 100)):
        pin.forwardKinematics(model, data, Qp[k])
        pin.updateFramePlacements(model, data)
        M = np.array([data.oMf[f].homogeneous for f in fids])
        err = np.abs(M - X[k]).max(axis=(1, 2))
        worst = max(worst, float((err / bound).max()))
    if worst > 1:
        print(f"rigidkit and Pinocchio disagree: {worst:.2f} × the bound", file=sys.stderr)
        return 1

    rows = [("rigidkit set_joints + link_transforms (batched)", best(rigidkit_fk, repeats), n)]
    rows.append(("Pinocchio forwardKinematics + updateFramePlacements (loop)", best(pin_fk, repeats), n))

    try:
        from pytransform3d.urdf import UrdfTransformManager
    except ImportError:
        UrdfTransformManager = None
    if UrdfTransformManager is not None:
        tm = UrdfTransformManager()
        tm.load_urdf(path.read_text())
        movable = [j for j in g.joints.values() if j.type != "fixed"]
        m = min(n, 20)

        def p3d_fk():
            out = np.empty((m, len(g.links), 4, 4))
            for k in range(m):
                for j in movable:
                    src = j.mimic.joint if j.mimic is not None else j.name
                    v = Q[k, g.joint_slices[src].start]
                    tm.set_joint(j.name, v if j.mimic is None else j.mimic.multiplier * v + j.mimic.offset)
                for i, link in enumerate(g.links):
                    out[k, i] = tm.get_transform(link, g.root_link)
            return out

        P = p3d_fk()
        err = np.abs(P - X[:m]).max(axis=(2, 3))
        if (err > bound).any():
            print("rigidkit and pytransform3d disagree", file=sys.stderr)
            return 1
        rows.append((f"pytransform3d UrdfTransformManager (loop; {m} configurations, scaled)",
                     best(p3d_fk, max(1, repeats // 3)) * n / m, n))

    print(f"Forward kinematics of all {len(g.links)} links of the Panda ({len(g.joint_names)} joint coordinates), "
          f"N = {n} configurations")
    print(f"numpy {np.__version__}, pinocchio {pin.__version__}, python {platform.python_version()}, "
          f"{platform.machine()}; agreement with Pinocchio: worst {worst:.3f} × the bound")
    base = rows[0][1]
    print(f"{'':64s} {'total':>12s} {'per config':>12s} {'ratio to rigidkit':>18s}")
    for name, t, k in rows:
        print(f"{name:64s} {fmt(t):>12s} {fmt(t / k):>12s} {t / base:17.1f}x")
    if args.write_tables:
        from bench_foundation import run_info, write_section

        info = run_info(np.float64, f"-n {n}")
        ratio = rows[1][1] / base  # Pinocchio's time / rigidkit's
        lines = [
            f"Generated by `python benchmarks/bench_urdf.py {info['config']} --write-tables` on {info['date']}, "
            f"rigidkit commit `{info['commit']}`, {info['machine']}, {info['versions']}, Pinocchio {pin.__version__} "
            f"(shared machine, load average {info['load']} at the end; each time the minimum over {repeats} repeats).",
            "",
            f"Forward kinematics of all {len(g.links)} links of the Panda for N = {n} random configurations within "
            f"the limits, every link's pose in the root link's frame. Checked before timing: rigidkit within "
            f"{worst:.3f} of the bound 4 eps (depth + 1)(1 + lever arm) of Pinocchio on the first 100 configurations "
            "(`--mutate` spoils one entry by 1e-12: exit 1).",
            "",
            "| implementation | total | per configuration | time / rigidkit's |",
            "|---|---:|---:|---:|",
        ]
        for name, t, k in rows:
            lines.append(f"| {name} | {fmt(t).strip()} | {fmt(t / k).strip()} | {t / base:.1f}× |")
        verdict = "met" if ratio >= 1 / 3 else "missed"
        lines += ["", f"Target (issue 15): within 3× of Pinocchio's batched FK: {verdict} (rigidkit "
                  f"{'faster' if ratio > 1 else 'slower'}, Pinocchio's time / rigidkit's = {ratio:.2f}). "
                  "(`python benchmarks/bench_urdf.py --write-tables` regenerates this section.)"]
        write_section(os.path.join(os.path.dirname(os.path.abspath(__file__)), "README.md"), "bench_urdf-fk",
                      "\n".join(lines))
        print("\nwrote benchmarks/README.md (section bench_urdf-fk)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
