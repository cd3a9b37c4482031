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
