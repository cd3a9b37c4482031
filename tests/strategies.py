"""Hypothesis strategies and fixed samples that always mix in the hard
regimes of rotations: the identity, θ ≈ 1e-8, θ ≈ π, exactly π (w = 0),
w ≈ 0, coordinate axes and axes with zero components, and quaternions of
tiny and huge magnitude (which rigidkit normalises)."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import strategies as st

# -- fixed samples, for the oracle and parity tests -------------------------

COORD_AXES = np.array([[1.0, 0, 0], [0, 1.0, 0], [0, 0, 1.0], [-1.0, 0, 0], [0, 0, -1.0]])
ZERO_COMPONENT_AXES = np.array([[1.0, 1.0, 0], [0, 3.0, -4.0], [1.0, 0, -1.0]]) / np.array([[math.sqrt(2)], [5.0], [math.sqrt(2)]])


def random_axes(rng, n):
    a = rng.standard_normal((n, 3))
    return a / np.linalg.norm(a, axis=-1, keepdims=True)


def quats_from_angles(theta, axes):
    """Unit quaternions (w, x, y, z) for angles θ about unit axes, in float64."""
    theta = np.asarray(theta, dtype=np.float64)
    h = 0.5 * theta
    return np.concatenate([np.cos(h)[..., None], np.sin(h)[..., None] * axes], axis=-1)


def uniform_quats(rng, n):
    """Uniform on SO(3): normalised Gaussian 4-vectors (Shoemake)."""
    q = rng.standard_normal((n, 4))
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def regimes(rng, n=64):
    """Named batches of unit quaternions, one per hard regime."""
    axes = np.concatenate([random_axes(rng, n), COORD_AXES, ZERO_COMPONENT_AXES])
    m = len(axes)
    small_k = np.arange(1, 16)
    out = {
        "uniform": uniform_quats(rng, 4 * n),
        "identity": np.array([[1.0, 0, 0, 0]]),
        "theta=1e-8": quats_from_angles(np.full(m, 1e-8), axes),
        "theta=1e-k": quats_from_angles(
            np.repeat(10.0 ** -small_k, 4), np.tile(axes[:4], (len(small_k), 1))
        ),
        "near pi": quats_from_angles(
            np.repeat(math.pi - 10.0 ** -small_k, 4), np.tile(axes[:4], (len(small_k), 1))
        ),
        "pi - 1e-8": quats_from_angles(np.full(m, math.pi - 1e-8), axes),
        "exact pi": np.concatenate([np.zeros((m, 1)), axes], axis=-1),
        "w ~ 0": quats_from_angles(np.full(m, math.pi) + rng.uniform(-1e-6, 1e-6, m), axes),
    }
    return out


# -- hypothesis strategies ---------------------------------------------------

_finite = dict(allow_nan=False, allow_infinity=False)


@st.composite
def unit_axes(draw):
    kind = draw(st.sampled_from(["random", "coordinate", "zero component"]))
    if kind == "coordinate":
        return COORD_AXES[draw(st.integers(0, len(COORD_AXES) - 1))]
    if kind == "zero component":
        return ZERO_COMPONENT_AXES[draw(st.integers(0, len(ZERO_COMPONENT_AXES) - 1))]
    v = np.array(draw(st.lists(st.floats(-1, 1, **_finite), min_size=3, max_size=3)))
    n = np.linalg.norm(v)
    if n < 1e-3:
        return COORD_AXES[0]
    return v / n


@st.composite
def angles(draw):
    """θ in [0, 2π) with the hard values drawn often."""
    return draw(
        st.one_of(
            st.sampled_from([0.0, 1e-8, 1e-15, math.pi, math.pi - 1e-8, math.nextafter(math.pi, 0), math.pi / 2]),
            st.floats(1e-12, 1e-4),
            st.floats(math.pi - 1e-4, math.pi),
            st.floats(0, 2 * math.pi, exclude_max=True),
        )
    )


@st.composite
def unit_quats(draw):
    """Unit quaternions (w, x, y, z) over every regime, exact half turns included."""
    theta = draw(angles())
    axis = draw(unit_axes())
    if theta == math.pi and draw(st.booleans()):
        return np.concatenate([[0.0], axis])  # exactly π: w = 0
    q = quats_from_angles(theta, axis)
    return -q if draw(st.booleans()) else q


@st.composite
def scaled_quats(draw):
    """Non-unit quaternions: a unit one times a scale from 1e-150 to 1e150."""
    return draw(unit_quats()) * 10.0 ** draw(st.integers(-150, 150))


@st.composite
def vectors(draw):
    v = np.array(draw(st.lists(st.floats(-1e3, 1e3, **_finite), min_size=3, max_size=3)))
    return v


# -- points, for the position coordinates ------------------------------------


def point_regimes(rng, dtype=np.float64, n=32):
    """Named batches of points (x, y, z), one per hard regime of cylindrical
    and spherical coordinates: the z axis (azimuth undefined) and the origin,
    the neighbourhood of the z axis and of the poles, the cut of atan2 on the
    negative x axis (y = ±0 and tiny), the coordinate planes and axes, and
    norms whose squares underflow or overflow the dtype."""
    tiny, huge = (1e-300, 1e300) if dtype == np.float64 else (1e-35, 1e35)
    sub = float(np.finfo(dtype).smallest_subnormal)
    d = random_axes(rng, n)
    small = 10.0 ** -np.arange(1.0, 17.0)  # 1e-1 ... 1e-16
    near_axis = np.stack([small * d[:16, 0], small * d[:16, 1], np.sign(d[:16, 2])], axis=-1)
    signs = np.array([[sx, sy, 0.5] for sx in (1.0, -1.0) for sy in (1.0, -1.0)])
    out = {
        "uniform": d * 10.0 ** rng.uniform(-3, 3, (n, 1)),
        "quadrants": np.concatenate([signs * [1.0, 2.0, 1.0], signs * [2.0, 1.0, 1.0], signs * [3.0, 3.0, 1.0]]),
        "axes": np.concatenate(
            [np.eye(3), -np.eye(3), 2.5 * np.eye(3), [[-0.0, 1.0, 0.0], [-0.0, -1.0, 0.0], [1.0, -0.0, 0.0]]]
        ),
        "z axis": np.array(
            [[0.0, 0.0, 1.0], [0.0, 0.0, -2.5], [-0.0, 0.0, 3.0], [0.0, -0.0, -1.0], [0.0, 0.0, tiny], [0.0, 0.0, -huge],
             [0.0, 0.0, sub], [-0.0, 0.0, -3 * sub]]
        ),  # fmt: skip
        "origin": np.array([[0.0, 0.0, 0.0], [-0.0, 0.0, 0.0], [0.0, -0.0, -0.0]]),
        "near z axis": np.concatenate(
            [near_axis, [[tiny, 0.0, 1.0], [0.0, -tiny, -1.0], [tiny, tiny, huge], [sub, 0.0, -1.0]]]
        ),
        "near xy plane": np.concatenate([d[:16, :2], small[:, None] * d[:16, 2:]], axis=-1),
        "negative x axis": np.array(
            [[-1.0, 0.0, 0.0], [-1.0, -0.0, 0.0], [-2.0, -0.0, 1.0], [-1.0, -tiny, 0.0], [-1.0, tiny, 0.0],
             [-1.0, -1e-17, 0.0], [-1.0, 1e-17, 0.0], [-1.0, -sub, 0.0], [-huge, -1.0, 0.0], [-tiny, -0.0, 1.0],
             [-1.0, -1e-8, 0.0], [-1.0, 1e-8, 0.0]]  # ±1e-8: within half a float32 ulp of the cut
        ),  # fmt: skip
        "tiny": d * tiny,
        "huge": d * huge,
        "mixed scales": np.array([[tiny, 2 * tiny, huge], [huge, tiny, -tiny], [tiny, -huge, 0.0], [sub, sub, 1.0]]),
        "subnormal": np.array([[sub, 0.0, 0.0], [3 * sub, -2 * sub, sub], [-sub, -sub, 0.0]]),
    }
    return {k: v.astype(dtype) for k, v in out.items()}


@st.composite
def points(draw):
    """Points (x, y, z) over every regime of the position coordinates."""
    kind = draw(st.sampled_from(["random", "axis", "near axis", "cut", "scaled"]))
    v = np.array(draw(st.lists(st.floats(-1e3, 1e3, **_finite), min_size=3, max_size=3)))
    if kind == "axis":  # on the z axis, or on a coordinate plane
        v[draw(st.sampled_from([[0, 1], [0], [1], [2]]))] = draw(st.sampled_from([0.0, -0.0]))
    elif kind == "near axis":
        v[:2] *= 10.0 ** draw(st.integers(-300, -1))
    elif kind == "cut":  # the negative x axis, where atan2 jumps from π to −π
        v[0] = -abs(v[0]) - 1.0
        v[1] = draw(st.sampled_from([0.0, -0.0, 1e-300, -1e-300, -1e-17, 1e-17]))
    elif kind == "scaled":
        v *= 10.0 ** draw(st.integers(-300, 300))
    return v
