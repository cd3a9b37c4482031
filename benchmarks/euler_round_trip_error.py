"""Where the Euler round trip matrix → angles → matrix loses accuracy.

For every one of the 24 conventions, on random rotations and on the lock
sweep of tests/test_euler.py (the middle angle exactly at the lock, at the
lock rounded to the dtype, one ulp off, and 10⁻ᵏ away, k = 1…15, with random
first and third angles), it measures, in eps of the dtype, max-abs entry
errors of

  total   fl-rebuild(θ̂) − R        what the tests check (θ̂ = euler_from_matrix(R))
  angles  exact-rebuild(θ̂) − R     the angles' own share (how far R(θ̂) is from R)
  rebuild fl-rebuild(θ̂) − exact-rebuild(θ̂)   the rebuild's rounding
  cr      exact-rebuild(fl(θ*)) − R  θ* the exact angles of the rotation nearest
                                     to R (the same split near the lock):
                                     the floor of correctly rounded angles
  cr+fl   fl(exact-rebuild(fl(θ*))) − R   ... with a correctly rounded rebuild
  best    min over θ within one ulp of fl(θ*), per angle, of
          fl(exact-rebuild(θ)) − R: the floor of any angles with a correctly
          rounded rebuild (the 27 neighbours)

"Exact" is x87 extended precision (np.longdouble, 64-bit significand, 2⁻¹¹
of a float64 eps), enough to split errors of a fraction of an eps.

  python benchmarks/euler_round_trip_error.py [--draws 300] [--dtype float64] [--seqs ZYX xyz] [--worst 3]
"""

from __future__ import annotations

import argparse
import itertools
import math

import numpy as np

import rigidkit as rk

LD = np.longdouble
if np.finfo(LD).nmant < 63:
    raise SystemExit("needs np.longdouble with a 64-bit significand (x87 extended precision, e.g. Linux on x86-64)")
HP = math.pi / 2
K = np.arange(1, 16)
_TRIPLES = ["".join(p) for p in itertools.product("xyz", repeat=3) if p[0] != p[1] and p[1] != p[2]]
SEQS = [s for t in _TRIPLES for s in (t, t.upper())]


def is_proper(seq):
    return seq[0].lower() == seq[2].lower()


def middle_sweep(seq, dtype):
    """As tests/test_euler.py: (label, value) of each hard middle angle."""
    if is_proper(seq):
        pi = float(dtype(math.pi))
        lock = [("0", 0.0), ("tiny", 5e-324), ("pi", math.pi), ("fl(pi)", pi), ("fl(pi)-ulp", float(np.nextafter(dtype(pi), dtype(0))))]
        return lock + [(f"1e-{k}", 10.0**-k) for k in K] + [(f"pi-1e-{k}", math.pi - 10.0**-k) for k in K]
    f = float(dtype(HP))
    n = float(np.nextafter(dtype(f), dtype(0)))
    lock = [("pi/2", HP), ("-pi/2", -HP), ("fl(pi/2)", f), ("-fl(pi/2)", -f), ("fl(pi/2)-ulp", n), ("-fl(pi/2)+ulp", -n)]
    return lock + [(f"pi/2-1e-{k}", HP - 10.0**-k) for k in K] + [(f"-pi/2+1e-{k}", -HP + 10.0**-k) for k in K]


def intrinsic_axes(seq):
    ax = ["xyz".index(ch) for ch in seq.lower()]
    return ax[::-1] if seq.islower() else ax


def elementary_ld(axis, t):
    t = np.asarray(t, dtype=LD)
    c, s = np.cos(t), np.sin(t)
    M = np.zeros(t.shape + (3, 3), dtype=LD)
    i, j = [(1, 2), (2, 0), (0, 1)][axis]
    M[..., axis, axis] = 1
    M[..., i, i] = c
    M[..., j, j] = c
    M[..., i, j] = -s
    M[..., j, i] = s
    return M


def rebuild_ld(angles, seq):
    """R(angles) in extended precision (angles as given, in the caller's order)."""
    ax = ["xyz".index(ch) for ch in seq.lower()]
    a = np.asarray(angles).astype(LD)
    E = [elementary_ld(ax[n], a[..., n]) for n in range(3)]
    return (E[2] @ E[1]) @ E[0] if seq.islower() else (E[0] @ E[1]) @ E[2]


def polar_ld(R):
    """The rotation nearest to R (its orthogonal polar factor), by Newton's
    iteration Q ← (Q + Q⁻ᵀ)/2 in extended precision."""
    Q = np.asarray(R).astype(LD)
    for _ in range(4):
        inv_t = np.linalg.inv(Q.astype(np.float64)).astype(LD)  # a start, then refined:
        # one Newton–Schulz step for the inverse in extended precision
        inv_t = inv_t @ (2 * np.eye(3, dtype=LD) - Q @ inv_t)
        Q = (Q + np.swapaxes(inv_t, -1, -2)) / 2
    return Q


def exact_angles(Q, seq, third):
    """Angles (caller's order) of the rotation Q in extended precision, for
    the canonical branch; the third angle of the intrinsic product is taken
    as `third` (a float, the split chosen by the library) and the other two
    solved exactly for it, so that the split near the lock is the library's."""
    i, j, k = intrinsic_axes(seq)
    g = np.asarray(third).astype(LD)
    # M = R_i(α) R_j(β) = Q R_k(γ)ᵀ
    M = Q @ np.swapaxes(elementary_ld(k, g), -1, -2)
    # M e_j = R_i(α) e_j: α from the (j, m) plane components; Mᵀ e_i = R_j(−β) e_i.
    m = 3 - i - j
    eps = 1 if (j - i) % 3 == 1 else -1  # e_i × e_j = eps e_m
    # R_i(α) e_j = cos α e_j + eps sin α e_m
    alpha = np.arctan2(eps * M[..., m, j], M[..., j, j])
    # row i of M: e_iᵀ R_i(α) R_j(β) = e_iᵀ R_j(β): (R_j(β))_{i,i} = cos β, (R_j(β))_{i,m}
    # R_j(β) e_m = cos β e_m + eps' sin β e_i with e_j × e_m = eps e_i
    beta = np.arctan2(eps * M[..., i, m], M[..., i, i])
    out = np.stack([alpha, beta, g], axis=-1)
    return out[..., ::-1] if seq.islower() else out


def err_eps(A, B, dtype):
    return (np.abs(np.asarray(A, dtype=LD) - np.asarray(B, dtype=LD)).max(axis=(-2, -1)) / LD(np.finfo(dtype).eps)).astype(np.float64)


def to_dtype(x, dtype):
    """Round extended-precision values to dtype (through float64 for float64:
    longdouble → float64 rounds correctly)."""
    return np.asarray(x).astype(dtype)


def third_index(seq):
    return 0 if seq.islower() else 2


def solutions(R, seq):
    """Both branches (N, 2, 3) of the library."""
    return rk.euler_solutions(R, seq).angles


def measure(seq, dtype, R, ang, do_best=True):
    """The error decomposition of the angles ang (N, 3) for R (N, 3, 3)."""
    back = rk.matrix_from_euler(ang, seq)
    Rl = R.astype(LD)
    ex = rebuild_ld(ang, seq)
    res = {
        "total": err_eps(back, Rl, dtype),
        "angles": err_eps(ex, Rl, dtype),
        "rebuild": err_eps(back, ex, dtype),
    }
    Q = polar_ld(R)
    star = exact_angles(Q, seq, ang[..., third_index(seq)])
    cr = to_dtype(star, dtype)
    exr = rebuild_ld(cr, seq)
    res["cr"] = err_eps(exr, Rl, dtype)
    res["cr+fl"] = err_eps(to_dtype(exr, dtype), Rl, dtype)
    res["cr+lib"] = err_eps(rk.matrix_from_euler(cr, seq), Rl, dtype)
    if do_best:
        best = np.full(len(R), np.inf)
        up = np.nextafter(cr, dtype(np.inf))
        dn = np.nextafter(cr, dtype(-np.inf))
        choices = [dn, cr, up]
        for c in itertools.product(range(3), repeat=3):
            th = np.stack([choices[c[n]][..., n] for n in range(3)], axis=-1)
            best = np.minimum(best, err_eps(to_dtype(rebuild_ld(th, seq), dtype), Rl, dtype))
        res["best"] = best
    return res


def source_matrix(a, seq, dtype, source):
    """R of the angles a: from matrix_from_euler (small entries accurate to
    their own size), or through the quaternion (every entry carries an
    absolute rounding of about an eps, as for a general R)."""
    a = a.astype(dtype)
    if source == "quat":
        return rk.matrix_from_quat(rk.quat_from_euler(a, seq))
    return rk.matrix_from_euler(a, seq)


def cases(seq, dtype, draws, rng):
    out = []
    a = rng.uniform(-math.pi, math.pi, (draws * 10, 3))
    a[:, 1] = rng.uniform(0, math.pi, len(a)) if is_proper(seq) else rng.uniform(-HP, HP, len(a))
    out.append(("random", a))
    for label, mid in middle_sweep(seq, dtype):
        a = rng.uniform(-math.pi, math.pi, (draws, 3))
        a[:, 1] = mid
        out.append((label, a))
    return out


def regime(label):
    if label == "random":
        return "random"
    return "lock" if not label[-1].isdigit() or "ulp" in label else "near"


def run(args, inverse=solutions):
    dtype = np.dtype(args.dtype).type
    rng = np.random.default_rng(12345)
    keys = ["total", "angles", "rebuild", "cr", "cr+fl", "cr+lib"] + ([] if args.no_best else ["best"])
    overall, regime_max, worst = {}, {}, []
    for seq in args.seqs:
        seq_max = dict.fromkeys(keys, 0.0)
        for label, a in cases(seq, dtype, args.draws, rng):
            R = source_matrix(a, seq, dtype, args.source)
            sol = inverse(R, seq)
            for b in args.branches:
                ang = sol[:, b]
                res = measure(seq, dtype, R, ang, not args.no_best)
                reg = (regime(label), b)
                for kk in keys:
                    m = float(res[kk].max())
                    seq_max[kk] = max(seq_max[kk], m)
                    overall[kk] = max(overall.get(kk, 0.0), m)
                    regime_max[(reg, kk)] = max(regime_max.get((reg, kk), 0.0), m)
                n = int(np.argmax(res["total"]))
                worst.append((round(float(res["total"][n]), 3), seq, label, b, a[n].tolist(), ang[n].tolist(),
                              {kk: round(float(res[kk][n]), 3) for kk in keys}))
        if args.per_seq:
            print(f"{seq:4s} " + "  ".join(f"{kk} {seq_max[kk]:5.2f}" for kk in keys), flush=True)
    print(f"{args.dtype}, source {args.source}, {args.draws} draws per middle angle (10x random)")
    for reg in ["random", "near", "lock"]:
        for b in args.branches:
            print(f"{reg:6s} branch {b} " + "  ".join(f"{kk} {regime_max.get(((reg, b), kk), 0):5.2f}" for kk in keys))
    print("all             " + "  ".join(f"{kk} {overall[kk]:5.2f}" for kk in keys))
    worst.sort(key=lambda w: -w[0])
    for w in worst[: args.worst]:
        print(w)
    return overall


def parser():
    p = argparse.ArgumentParser()
    p.add_argument("--draws", type=int, default=300)
    p.add_argument("--dtype", default="float64")
    p.add_argument("--seqs", nargs="*", default=SEQS)
    p.add_argument("--source", default="euler", choices=["euler", "quat"])
    p.add_argument("--branches", nargs="*", type=int, default=[0, 1])
    p.add_argument("--worst", type=int, default=0, help="print the N worst cases")
    p.add_argument("--no-best", action="store_true")
    p.add_argument("--per-seq", action="store_true")
    return p


if __name__ == "__main__":
    run(parser().parse_args())
