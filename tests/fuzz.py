"""Fuzz families for every public gufunc-backed function and the objects.

A family is a deterministic batch of inputs for one function (one row of
``test_shapes.CASES``) that mixes, element by element, the regimes where
libraries fail: valid data at unit scale, the same data scaled by any power
of two the dtype holds (1e-300 … 1e308 in float64, subnormals included),
components of independent random magnitude and sign, signed zeros, exact
half turns and signed permutations, matrices just off and far off SO(3),
reflections, and NaN and inf.  ``tests/test_fuzz.py`` checks the rules of
issue 10 on them (only ValueError/TypeError with a named reason, no warning,
the same answer alone, in a batch, in any layout and on any number of
threads); ``benchmarks/fuzz_long.py`` runs the same families longer.

Everything here is a pure function of the seed, so a subprocess (another
thread count) rebuilds exactly the same inputs.
"""

from __future__ import annotations

import hashlib
import re

import numpy as np

import rigidkit as rk
from test_shapes import CASES, CORE, TAKES_TOL  # noqa: F401  (CASES is the table every family comes from)

# The sentence the error layer used when it could not say why a kernel
# rejected an element; no public function may print it (issue 10, item 5).
GENERIC = "a kernel rejected an element"
# Names of internal gufuncs that once leaked into messages (item 19): a
# message names the public function, never the kernel behind it.
INTERNAL_NAMES = re.compile(r"\b(matrix_transpose|rotation_deviation|transform_deviation|\w+_deg):")
_INDEX = re.compile(r" at batch index \([0-9, ]*\)")


def _exponents(rng, shape, dtype):
    """Uniform random exponents over the whole range of ``dtype``, subnormals included."""
    fi = np.finfo(dtype)
    return rng.integers(fi.minexp - fi.nmant, fi.maxexp, size=shape)


def _wild(rng, shape, dtype):
    """Components of independent random magnitude (any exponent of ``dtype``)
    and sign, with signed zeros, the largest finite value and the smallest
    subnormal mixed in.  Computed in float64 and exactly representable in
    ``dtype``."""
    fi = np.finfo(dtype)
    v = np.ldexp(rng.uniform(1.0, 2.0, size=shape), _exponents(rng, shape, dtype))
    v = np.minimum(v, float(fi.max))
    sign = rng.choice([-1.0, 1.0], size=shape)
    u = rng.random(shape)
    v = np.where(u < 0.06, 0.0, v)
    v = np.where((u >= 0.06) & (u < 0.09), float(fi.max), v)
    v = np.where((u >= 0.09) & (u < 0.12), float(fi.smallest_subnormal), v)
    return (sign * v).astype(dtype)


def _scale_rows(rng, x, dtype, core_ndim):
    """``x`` with each element scaled by its own power of two, anywhere in the
    range of ``dtype`` that keeps its largest component finite."""
    fi = np.finfo(dtype)
    batch = x.shape[: x.ndim - core_ndim]
    axes = tuple(range(x.ndim - core_ndim, x.ndim))
    top = np.frexp(np.abs(x).max(axis=axes) if core_ndim else np.abs(x))[1] if x.size else np.zeros(batch, int)
    e = _exponents(rng, batch, dtype)
    e = np.minimum(e, fi.maxexp - 1 - top)  # largest component stays below max
    e = e.reshape(batch + (1,) * core_ndim)
    with np.errstate(under="ignore"):
        return np.ldexp(x, e).astype(dtype)


def _special(rng, x):
    """``x`` with one random component per element made NaN, inf or -inf."""
    x = x.copy()
    flat = x.reshape(x.shape[0], -1)
    where = rng.integers(0, flat.shape[1], size=flat.shape[0])
    flat[np.arange(flat.shape[0]), where] = rng.choice([np.nan, np.inf, -np.inf], size=flat.shape[0])
    return flat.reshape(x.shape)


def _exact_rotations(rng, n):
    """Rotations with exact entries: signed permutations and half turns about
    axes with exactly representable entries."""
    perms = np.array([np.eye(3)[list(p)] for p in [(0, 1, 2), (1, 2, 0), (2, 0, 1), (0, 2, 1), (2, 1, 0), (1, 0, 2)]])
    signs = np.array([[a, b, c] for a in (1, -1) for b in (1, -1) for c in (1, -1)], float)
    cand = (perms[:, None, :, :] * signs[None, :, :, None]).reshape(-1, 3, 3)
    cand = cand[np.linalg.det(cand) > 0]
    return cand[rng.integers(0, len(cand), size=n)]


def _rotation_family(rng, n, dtype):
    """(n, 3, 3): valid, exact, nearly valid, scaled, reflected, wild, NaN."""
    q = rng.standard_normal((n, 4))
    R = rk.matrix_from_quat(q)
    pick = rng.random(n)
    out = R.copy()
    exact = _exact_rotations(rng, n)
    out = np.where((pick < 0.15)[:, None, None], exact, out)
    eps = float(np.finfo(dtype).eps)
    noise = rng.standard_normal((n, 3, 3)) * np.ldexp(eps, rng.integers(-4, 40, size=n))[:, None, None]
    out = np.where(((pick >= 0.15) & (pick < 0.3))[:, None, None], R + noise, out)
    out = np.where(((pick >= 0.3) & (pick < 0.42))[:, None, None], _scale_rows(rng, R, dtype, 2), out)
    out = np.where(((pick >= 0.42) & (pick < 0.5))[:, None, None], -R, out)
    out = np.where(((pick >= 0.5) & (pick < 0.6))[:, None, None], _wild(rng, (n, 3, 3), dtype), out)
    out = np.where(((pick >= 0.6) & (pick < 0.65))[:, None, None], _special(rng, R), out)
    return out.astype(dtype)


def _vector_family(rng, n, core, dtype, *, nonneg_first=False):
    """(n, *core): unit-scale data, the same scaled by any power of two, wild
    components, signed zeros, NaN and inf."""
    shape = (n, *core)
    base = rng.standard_normal(shape)
    pick = rng.random(n).reshape((n,) + (1,) * len(core))
    out = base
    out = np.where((pick >= 0.25) & (pick < 0.5), _scale_rows(rng, base, dtype, len(core)), out)
    out = np.where((pick >= 0.5) & (pick < 0.75), _wild(rng, shape, dtype), out)
    zeros = np.where(rng.random(shape) < 0.5, np.copysign(0.0, rng.standard_normal(shape)), base)
    out = np.where((pick >= 0.75) & (pick < 0.85), zeros, out)
    out = np.where((pick >= 0.85) & (pick < 0.9), _special(rng, base.reshape(n, -1)).reshape(shape), out)
    # Exact quarter and half turns for angles, exact multiples of 90 in degrees.
    out = np.where((pick >= 0.9), np.round(base * 2) / 2, out)
    if nonneg_first and core:
        out[..., 0] = np.abs(out[..., 0]) if rng.random() < 0.9 else out[..., 0]
    return out.astype(dtype)


def _transform_family(rng, n, dtype, *, exact_last_row=True):
    R = _rotation_family(rng, n, dtype).astype(np.float64)
    p = _vector_family(rng, n, (3,), dtype).astype(np.float64)
    T = np.zeros((n, 4, 4))
    T[:, :3, :3], T[:, :3, 3], T[:, 3, 3] = R, p, 1.0
    if not exact_last_row:
        off = rng.random(n) < 0.2
        T[off, 3, rng.integers(0, 4)] += np.ldexp(1.0, -rng.integers(1, 60))
    return T.astype(dtype)


def operand(kind, rng, n, dtype):
    """A fuzz batch of ``n`` elements of one operand kind of test_shapes."""
    core = CORE[kind]
    if kind in ("rot", "maybe_rot"):
        return _rotation_family(rng, n, dtype)
    if kind in ("tf", "maybe_tf"):
        return _transform_family(rng, n, dtype, exact_last_row=kind == "tf")
    if kind == "deg":
        x = _vector_family(rng, n, core, dtype)
        return np.where(rng.random(n) < 0.5, 90.0 * np.round(rng.uniform(-9, 9, n)), x).astype(dtype)
    return _vector_family(rng, n, core, dtype, nonneg_first=kind in ("cyl", "sph"))


def family(case, seed, n=256, dtype=np.float64):
    """The fuzz inputs of one case: a tuple of (n, ...) arrays."""
    rng = np.random.default_rng([seed, _stable(case.name), np.dtype(dtype).itemsize])
    return tuple(operand(k, rng, n, dtype) for k in case.kinds)


def _stable(text):
    return int.from_bytes(hashlib.sha256(text.encode()).digest()[:4], "little")


def outcome(func, args):
    """What a call gives: ("ok", result bytes and shape) or ("error", type
    name, message).  Anything but ValueError/TypeError propagates."""
    try:
        out = func(*args)
    except (ValueError, TypeError) as err:
        return ("error", type(err).__name__, str(err))
    out = np.asarray(out)
    return ("ok", out.dtype.str, out.shape, out.tobytes())


def result_reason(message):
    """Whether an error is about what the kernel computed (the result
    overflows) rather than a check of the input."""
    return "overflow" in message or GENERIC in message


def strip_index(message):
    """A batch error's message without its "at batch index (i,)" part."""
    return _INDEX.sub("", message)


def check_message(name, message, finite):
    """The reasons a message breaks the rules, as a list of strings."""
    bad = []
    if GENERIC in message:
        bad.append(f"{name}: generic message{' on finite input' if finite else ''}: {message}")
    if INTERNAL_NAMES.search(message):
        bad.append(f"{name}: names an internal function: {message}")
    if not message.strip():
        bad.append(f"{name}: empty message")
    return bad


def padded(case, args, size):
    """The family followed by copies of one valid element of the same case
    up to ``size`` elements, so that batch index i is element i and the rest
    of a large (threaded) batch is ordinary work."""
    fill = case.sample(np.random.default_rng(0), [()] * len(args), args[0].dtype)
    return tuple(np.concatenate([a, np.broadcast_to(f, (size - len(a), *a.shape[1:]))]) for a, f in zip(args, fill))


def digest(item):
    """A short hash of an outcome (its bytes hashed as they are)."""
    h = hashlib.sha256()
    for part in item:
        h.update(part if isinstance(part, bytes) else repr(part).encode())
    return h.hexdigest()[:16]
