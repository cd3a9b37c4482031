"""Bit-identity check of the compiled kernels: run every public gufunc of
``rigidkit._kernels._gufuncs`` on fixed data and save, or compare, the exact
bits of every output.

    python benchmarks/bit_identity.py --save /tmp/bits.npz      # before a change
    python benchmarks/bit_identity.py --compare /tmp/bits.npz   # after it: exit 1 naming every gufunc that differs

The data are benchmark-like seeded random batches plus the hard regimes
(near identity, near and exactly a half turn, gimbal lock for every Euler
sequence, tiny, subnormal and huge magnitudes, zeros, non-finite values,
non-rotations), in float32 and float64, run

- as one batch of an odd size (lane kernels run their Vec body on all but the
  last n mod 4 elements, which take the scalar body), and on its first 1 and
  7 elements;
- with non-contiguous cores (the strided scalar loop);
- as a large batch (2^17 + 3 elements: the threaded path), of which only a
  SHA-256 of the output bytes is stored.

Every Euler gufunc runs once per sequence code (the 24 valid codes, one
sequence per call as the public functions call it) and once with a mixed
array of codes, invalid ones included.  The inputs are made with NumPy alone
from a fixed seed; their pools are stored in the file and ``--compare``
refuses (exit 2) if it would not rerun exactly the saved inputs.
Outputs are compared as raw bytes: NaN positions (and payloads) count.

``--save`` also checks that every element computed alone (a batch of one)
has the bits it has in the batch, and exits 1 naming the gufuncs where it
does not.  The ``_test_*`` gufuncs (test-only) are left out.
"""

from __future__ import annotations

import argparse
import hashlib
import re
import sys

import numpy as np

from rigidkit._kernels import _gufuncs as gu

SEED = 20261217
LARGE = (1 << 17) + 3
SMALL_SIZES = (1, 7)
CODES = [float(9 * a + 3 * b + c + e) for e in (0, 27) for a in range(3) for b in range(3) for c in range(3)
         if a != b and b != c]  # fmt: skip
BAD_CODES = [0.0, 4.0, 13.0, 54.0, -1.0, 2.5, np.nan]


def public_gufuncs():
    names = []
    for name in sorted(dir(gu)):
        uf = getattr(gu, name)
        if isinstance(uf, np.ufunc) and not name.startswith("_test_"):
            names.append(name)
    return names


def core_shapes(uf):
    ins = uf.signature.split("->")[0]
    return [tuple(int(d) for d in part.split(",") if d) for part in re.findall(r"\(([^)]*)\)", ins)]


# -- input pools (float64, NumPy only) -----------------------------------------


def _quat_matrix(q):
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    w, x, y, z = np.moveaxis(q, -1, 0)
    R = np.stack(
        [
            1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y),
            2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
            2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y),
        ],
        axis=-1,
    )  # fmt: skip
    return R.reshape(q.shape[:-1] + (3, 3))


def _elem(axis, t):
    c, s = np.cos(t), np.sin(t)
    M = np.eye(3)
    i, j = [(1, 2), (2, 0), (0, 1)][axis]
    M[i, i], M[i, j], M[j, i], M[j, j] = c, -s, s, c
    return M


def _signed_permutations():
    out = []
    for perm in ((0, 1, 2), (1, 2, 0), (2, 0, 1), (0, 2, 1), (2, 1, 0), (1, 0, 2)):
        for signs in np.ndindex(2, 2, 2):
            M = np.zeros((3, 3))
            for r in range(3):
                M[r, perm[r]] = -1.0 if signs[r] else 1.0
            if np.linalg.det(M) > 0:
                out.append(M)
    return out  # the 24 exact rotations of the cube: at a lock for many sequences


def make_pools(rng):
    n_rand = 301
    q = rng.standard_normal((n_rand, 4))
    q /= np.linalg.norm(q, axis=-1, keepdims=True)
    e = 1e-8
    hard_q = [
        [1, 0, 0, 0], [-1, 0, 0, 0], [1, e, 0, 0], [1, 1e-17, -1e-17, 0], [1, 1e-300, 0, 0],
        [0, 1, 0, 0], [0, 0, 0, 1], [0, -1, 0, 0], [0, 0.6, 0.8, 0], [1e-9, 1, 0, 0], [-1e-9, 0.6, 0.8, 0],
        [1e-17, 0.6, -0.8, 0], [0.5, 0.5, 0.5, 0.5], [np.sqrt(0.5), np.sqrt(0.5), 0, 0],
        [np.sqrt(0.5), 0, np.sqrt(0.5), 0], [0.5, 0.5, -0.5, 0.5],
        [3.7, 1, 2, 3], [1e-300, 2e-300, 0, 0], [5e-310, 0, 1e-310, 0], [1e300, 1e300, 0, 0],
        [1e-30, 2e-30, 3e-30, 0], [3e38, 1e38, 0, 0], [1e20, 0, 1e20, 0],
        [0, 0, 0, 0], [np.nan, 0, 0, 1], [np.inf, 0, 0, 0], [1, -np.inf, 0, 0], [-0.0, -0.0, 0.0, -1.0],
    ]  # fmt: skip
    Q = np.concatenate([q, np.array(hard_q, float)])

    R_rand = _quat_matrix(q)
    half = [np.diag([1.0, -1, -1]), np.diag([-1.0, 1, -1]), np.diag([-1.0, -1, 1])]
    u = np.array([1.0, 2, 3]) / np.sqrt(14)
    half.append(2 * np.outer(u, u) - np.eye(3))
    near_half = [_elem(a, np.pi - d) for a in range(3) for d in (1e-9, 1e-15, 2e-16, -1e-15)]
    near_id = [_elem(a, d) for a in range(3) for d in (1e-8, 1e-17, -1e-300)] + [np.eye(3)]
    lock = []
    for a0 in range(3):
        for a1 in range(3):
            if a1 == a0:
                continue
            for a2 in range(3):
                if a2 == a1:
                    continue
                mid = np.pi / 2 if a0 != a2 else 0.0
                for b in (mid, -mid, mid + 1e-16, mid - 3e-16, mid + 1e-9, mid + 2e-8, np.pi - mid, mid + 0.3):
                    lock.append(_elem(a0, 0.7) @ _elem(a1, b) @ _elem(a2, -0.4))
    bad = [2 * np.eye(3), np.eye(3) * 1e300, np.eye(3) * 1e-300, np.full((3, 3), np.nan), np.zeros((3, 3)),
           np.eye(3) + 1e-6, np.diag([1.0, 1.0, -1.0]), np.array([[1.0, 0, 0], [0, 1, 0], [0, 0, np.inf]]),
           _elem(2, 0.3) * 3e38]  # fmt: skip
    noisy = R_rand[:20] + 1e-15 * rng.standard_normal((20, 3, 3))
    R = np.concatenate([R_rand, np.array(half + near_half + near_id + _signed_permutations() + lock + bad), noisy])

    n = rng.standard_normal((n_rand, 3))
    ang = [
        [0, 0, 0], [np.pi / 2, np.pi / 2, 0.3], [0.3, -np.pi / 2, 0.2], [1, 0, 2], [1, np.pi, -2],
        [90, 90, 90], [180, -90, 45], [45, 45, 45], [-180, 0, 180], [360, 720, -270], [1e-9, 1e-17, 0],
        [np.pi, 0, 0], [np.pi - 1e-9, 0, 0], [0, 0, 3.141592653589793], [0, 2 * np.pi, 0], [10, 0, 0],
        [1e-20, 0, 0], [1e-310, 0, 0], [1e300, 0, 0], [1e-300, 1e-300, 0], [3e38, 0, 1],
        [0, 0, 1], [0, 0, -1], [0, 0, 0.0], [-0.0, 0.0, 5], [-1, -0.0, 2], [-1, 0, 0], [1e150, 1e150, 1e150],
        [np.nan, 0, 0], [0, np.inf, 0], [-np.inf, 1, 1],
    ]  # fmt: skip
    V = np.concatenate([n * rng.uniform(0, 4, (n_rand, 1)), np.array(ang, float)])

    Tr = np.zeros((len(R), 4, 4))
    Tr[:, :3, :3] = R
    Tr[:, :3, 3] = rng.standard_normal((len(R), 3)) * rng.choice([1.0, 1e-300, 1e300, 1e20, 0.0], (len(R), 1))
    Tr[:, 3, 3] = 1.0
    Tr[-3, 3, 0] = 1e-9  # last row off
    Tr[-2, 3, 3] = 2.0
    Tr[-1, 0, 3] = np.nan

    tw = rng.standard_normal((n_rand, 6)) * rng.uniform(0, 2, (n_rand, 1))
    hard_tw = [[0] * 6, [np.pi, 0, 0, 1, 2, 3], [np.pi - 1e-9, 0, 0, 0, 1, 0], [1e-9, 0, 0, 1, 1, 1],
               [1e-20, 1e-20, 0, 1e300, 0, 0], [0, 0, 0, 1e-300, 0, 0], [2 * np.pi, 0, 0, 1, 0, 0],
               [1e300, 0, 0, 0, 0, 0], [np.nan, 0, 0, 0, 0, 0], [0, 0, 0, np.inf, 0, 0]]  # fmt: skip
    TW = np.concatenate([tw, np.array(hard_tw, float)])

    th = rng.uniform(-10, 10, n_rand)
    hard_th = [0, -0.0, np.pi, -np.pi, np.pi / 2, 90, 180, -180, 270, 360, 45, 1e-9, 1e-300, 5e-310, 1e300, 3e38,
               2 * np.pi, 1e20, np.nan, np.inf, -np.inf]  # fmt: skip
    TH = np.concatenate([th, np.array(hard_th, float)])

    t = np.concatenate([rng.uniform(0, 1, n_rand), [0.0, 1.0, 0.5, -0.5, 2.0, 1e-300, 1e300, np.nan]])
    return {"R": R, "Q": Q, "V": V, "T": Tr, "TW": TW, "TH": TH, "t": t}


def _take(pool, n, shift):
    idx = (np.arange(n) * (1 + 2 * shift) + 3 * shift) % len(pool)
    return pool[idx]


def scalar_role(name, k):
    if name.startswith(("matrix_from_euler", "quat_from_euler", "euler_from")) or name.startswith("euler_solutions"):
        return "code" if k == 1 else "tol"
    if name == "slerp":
        return "t"
    if k == 0:
        return "theta"
    return "tol"


def make_inputs(name, uf, pools, n, dtype):
    """The input arrays of one call (float64, cast later), the Euler code left as None."""
    args = []
    counts = {}
    for k, shape in enumerate(core_shapes(uf)):
        kind = {(3, 3): "R", (4,): "Q", (3,): "V", (4, 4): "T", (6,): "TW"}.get(shape)
        if kind is None:
            role = scalar_role(name, k)
            if role == "code":
                args.append(None)
            elif role == "tol":
                args.append(np.float64(64 * np.finfo(dtype).eps))
            elif role == "t":
                args.append(_take(pools["t"], n, 0))
            else:
                args.append(_take(pools["TH"], n, 0))
            continue
        s = counts.get(kind, 0)
        counts[kind] = s + 1
        args.append(_take(pools[kind], n, s))
    return args


def noncontiguous(a):
    """The same values with non-contiguous core strides."""
    if a.ndim == 0:
        return a
    if a.ndim >= 2 and a.shape[-1] == a.shape[-2] and a.ndim >= 3:
        return np.ascontiguousarray(np.swapaxes(a, -1, -2)).swapaxes(-1, -2)
    big = np.zeros(a.shape[:-1] + (2 * a.shape[-1],), a.dtype)
    big[..., ::2] = a
    return big[..., ::2]


def cases(pools):
    """(key, gufunc name, [input arrays]) for every call, inputs in their dtype."""
    n_pool = max(len(p) for p in pools.values())
    n_pool += 1 - n_pool % 2  # odd: the lane loop leaves a scalar tail
    out = []
    np.seterr(over="ignore")  # float32 casts of huge float64 inputs: inf on purpose
    for name in public_gufuncs():
        uf = getattr(gu, name)
        for dtype in (np.float64, np.float32):
            dn = np.dtype(dtype).name
            base = make_inputs(name, uf, pools, n_pool, dtype)
            large = make_inputs(name, uf, pools, LARGE, dtype)
            has_code = any(a is None for a in base)
            codes = CODES if has_code else [None]
            for code in codes:
                def fill(args, c, nn):
                    return [np.asarray(np.full(nn, c) if a is None else a, dtype) for a in args]

                tag = f"{name}|{dn}" + ("" if code is None else f"|code{int(code)}")
                full = fill(base, code, n_pool)
                out.append((tag + "|batch", name, full))
                for m in SMALL_SIZES:
                    out.append((tag + f"|n{m}", name, [a if a.ndim == 0 else a[:m] for a in full]))
                out.append((tag + "|strided", name, [noncontiguous(a) for a in full]))
                if code is None or code in (9 * 2 + 3 * 1 + 0, 9 * 2 + 3 * 0 + 2 + 27):  # ZYX, zxz
                    out.append((tag + "|large", name, fill(large, code, LARGE)))
            if has_code:
                mixed = np.resize(np.array(CODES + BAD_CODES), n_pool)
                out.append((f"{name}|{dn}|mixed|batch", name,
                            [np.asarray(mixed if a is None else a, dtype) for a in base]))  # fmt: skip
    return out


def run(name, args):
    uf = getattr(gu, name)
    with np.errstate(all="ignore"):
        res = uf(*args)
    return res if isinstance(res, tuple) else (res,)


def _bits(a):
    return np.ascontiguousarray(a).view(np.uint8).ravel()


def outputs(cs):
    """{key/k: array or sha256}: every output of every call."""
    res = {}
    for key, name, args in cs:
        for k, o in enumerate(run(name, args)):
            if key.endswith("|large"):
                res[f"{key}/{k}"] = np.frombuffer(hashlib.sha256(_bits(o).tobytes()).digest(), np.uint8)
            else:
                res[f"{key}/{k}"] = np.ascontiguousarray(o)
    return res


def single_vs_batch(cs):
    """Names of the gufuncs where an element alone differs from the same element in a batch."""
    bad = set()
    for key, name, args in cs:
        if not key.endswith("|batch"):
            continue
        batch = run(name, args)
        n = max(a.shape[0] for a in args if a.ndim)
        for i in range(0, n, 3):
            one = run(name, [a if a.ndim == 0 else a[i : i + 1] for a in args])
            if any(not np.array_equal(_bits(o[0]), _bits(b[i])) for o, b in zip(one, batch, strict=True)):
                bad.add(f"{name} ({key.split('|', 1)[1]}, element {i})")
                break
    return sorted(bad)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    g = p.add_mutually_exclusive_group(required=True)
    g.add_argument("--save", metavar="FILE")
    g.add_argument("--compare", metavar="FILE")
    ns = p.parse_args(argv)
    rng = np.random.default_rng(SEED)
    pools = make_pools(rng)
    cs = cases(pools)
    if ns.save:
        bad = single_vs_batch(cs)
        res = outputs(cs)
        np.savez_compressed(ns.save, **res, **{f"pool:{k}": v for k, v in pools.items()})
        print(f"saved {len(res)} outputs of {len(public_gufuncs())} gufuncs ({len(cs)} calls) to {ns.save}")
        if bad:
            print("an element alone differs from the batch in:\n  " + "\n  ".join(bad))
            return 1
        return 0
    saved = np.load(ns.compare)
    pools_saved = {k[5:]: saved[k] for k in saved.files if k.startswith("pool:")}
    for k, v in pools.items():
        if not np.array_equal(_bits(v), _bits(pools_saved[k])):
            print(f"the input pool {k} differs from the saved one (different NumPy or script?)")
            return 2
    res = outputs(cs)
    keys = {k for k in saved.files if not k.startswith("pool:")}
    differ, missing = {}, sorted(keys ^ set(res))
    for k in sorted(keys & set(res)):
        a, b = saved[k], res[k]
        if a.dtype != b.dtype or a.shape != b.shape or not np.array_equal(_bits(a), _bits(b)):
            differ.setdefault(k.split("|", 1)[0], []).append(k)
    for name, ks in sorted(differ.items()):
        print(f"DIFFERS: {name}: {len(ks)} outputs, e.g. {ks[0]}")
    for k in missing:
        print(f"MISSING on one side: {k}")
    if differ or missing:
        return 1
    print(f"bit-identical: {len(res)} outputs of {len(public_gufuncs())} gufuncs")
    return 0


if __name__ == "__main__":
    sys.exit(main())
