"""RotationSpline: a C²-continuous cubic spline through timed rotations.

The method is scipy's ``scipy.spatial.transform.RotationSpline`` (read in
``scipy/spatial/transform/_rotation_spline.py``; the maths is N. Mayorov,
"Smooth Attitude Interpolation", https://github.com/scipy/scipy/files/2932755/attitude_interpolation.pdf),
written here on rigidkit's own functions:

- on each interval [tᵢ, tᵢ₊₁] the rotation is R(t) = Rᵢ exp([θ(t)]×), with
  θ a cubic in s = t − tᵢ, θ(0) = 0 and θ(hᵢ) = rᵢ, the rotation vector of
  the increment Rᵢᵀ Rᵢ₊₁ (so the spline passes through every key);
- the angular rate is the body rate ω = J(θ) θ̇ (J the right Jacobian of
  SO(3), R(t)ᵀ Ṙ(t) = [ω]×), the acceleration α = ω̇ = J(θ) θ̈ + (dJ/dt) θ̇;
- θ̇ at both ends of each interval comes from the knot rates ωₖ (θ̇(0) = ωᵢ,
  θ̇(hᵢ) = J(rᵢ)⁻¹ ωᵢ₊₁), which makes ω continuous; the inner ωₖ solve the
  n − 2 equations "α from the left = α from the right" at the inner knots,
  with ω₀ = r₀/h₀ and ωₙ₋₁ = rₙ₋₂/hₙ₋₂ at the ends, as scipy.

Those equations are a block-tridiagonal linear system plus a term quadratic
in ω.  scipy solves them by a fixed-point iteration (at most 10 steps, to a
relative 1e-9); here they are solved by Newton's method with the exact
Jacobian, to rounding, so that the acceleration is continuous at the knots to
a few eps (scipy's agrees with it to about its 1e-9 where its iteration
converges; with increments near π and uneven intervals it does not in 10
steps, and scipy's acceleration then jumps at the knots).  The series of the
coefficient functions are written out to the dtype's precision (scipy's
two-term series below |θ| = 1e-4 and direct formulas above lose up to 1e-7).

One code path, written on the Array API: NumPy (in float64), torch, JAX,
CuPy, array_api_strict (in the keys' dtype and device).
"""

from __future__ import annotations

import math

import numpy as np

from . import _policy
from .axis_angle import quat_from_rotvec, rotvec_from_quat
from .quaternions import quat_conj, quat_mul, quat_normalize

__all__ = ["RotationSpline"]


# --------------------------------------------------------------------------
# The coefficient functions of |θ|, written once.  Each is an even entire
# function; below |θ| = 3 its Taylor series in θ² (cut where the next term is
# under 1e-20 of the first at |θ| = 3: 16 terms) is evaluated by Horner, above
# it the closed form, whose cancellation there costs at most about 3 eps
# (the numerators are >= 0.5 of their largest term for |θ| >= 3).

_SERIES_CUT = 3.0
_TERMS = 16

#   f2 = (θ − sin θ)/θ³             = Σ (−1)ⁿ θ²ⁿ / (2n+3)!
#   g1 = (2(1 − cos θ) − θ sin θ)/θ⁴ = Σ (−1)ⁿ (2n+2) θ²ⁿ / (2n+4)!   (= −f1'/θ)
#   g2 = (3 sin θ − θ cos θ − 2θ)/θ⁵ = Σ (−1)ⁿ⁺¹ (2n+2) θ²ⁿ / (2n+5)!  (= f2'/θ)
_F2 = tuple((-1) ** n / math.factorial(2 * n + 3) for n in range(_TERMS))
_G1 = tuple((-1) ** n * (2 * n + 2) / math.factorial(2 * n + 4) for n in range(_TERMS))
_G2 = tuple((-1) ** (n + 1) * (2 * n + 2) / math.factorial(2 * n + 5) for n in range(_TERMS))


def _horner(coef, x2):
    out = x2 * 0.0 + coef[-1]
    for c in coef[-2::-1]:
        out = out * x2 + c
    return out


def _cross(xp, a, b):
    a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    return xp.stack([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0], axis=-1)


def _dot(xp, a, b):
    return xp.sum(a * b, axis=-1)


def _matvec(A, v):
    return (A @ v[..., None])[..., 0]


def _norm(xp, v):
    """|v| (..., 3) -> (...), with a finite derivative at v = 0 (the
    "double where" of jaxlie: sqrt is never taken of 0)."""
    x2 = _dot(xp, v, v)
    pos = x2 > 0
    return xp.where(pos, xp.sqrt(xp.where(pos, x2, xp.ones_like(x2))), xp.zeros_like(x2))


def _coefficients(xp, th):
    """f1, f2, g1, g2 of the norms ``th`` (any shape), in th's dtype.

    f1 = (1 − cos θ)/θ² is computed as ½ (sin(θ/2)/(θ/2))², which has no
    cancellation anywhere (θ/2 is exact, and sin keeps its relative accuracy
    up to its zeros at θ = 2πk).  Each branch is evaluated on an argument
    safe for it (double where), so that no NaN appears, in values or
    derivatives, on the branch not taken."""
    one = xp.ones_like(th)
    small = th < _SERIES_CUT
    ts = xp.where(small, th, 0.0 * one)  # the series' argument
    tb = xp.where(small, _SERIES_CUT * one, th)  # the closed forms'
    x2 = ts * ts
    pos = th > 0
    half = 0.5 * xp.where(pos, th, one)
    f1 = xp.where(pos, 0.5 * (xp.sin(half) / half) ** 2, 0.5 * one)
    s, c, b2 = xp.sin(tb), xp.cos(tb), tb * tb
    f2 = xp.where(small, _horner(_F2, x2), (tb - s) / (b2 * tb))
    g1 = xp.where(small, _horner(_G1, x2), (2 * (1 - c) - tb * s) / (b2 * b2))
    g2 = xp.where(small, _horner(_G2, x2), (3 * s - tb * c - 2 * tb) / (b2 * b2 * tb))
    return f1, f2, g1, g2


def _skew(xp, v):
    """[v]× for v of shape (..., 3)."""
    z = xp.zeros_like(v[..., 0])
    x, y, w = v[..., 0], v[..., 1], v[..., 2]
    return xp.stack(
        [xp.stack([z, -w, y], axis=-1), xp.stack([w, z, -x], axis=-1), xp.stack([-y, x, z], axis=-1)], axis=-2
    )


def _eye(xp, like):
    return xp.eye(3, dtype=like.dtype, device=getattr(like, "device", None))


def _jacobian(xp, r):
    """The right Jacobian J(r) = I − f1 [r]× + f2 [r]×² (θ̇ ↦ body rate) and
    its inverse J⁻¹(r) = I + ½[r]× + k [r]×² with k = (1 − (θ/2)cot(θ/2))/θ²
    = g1/(2 f1) (no cancellation: both are series or exact closed forms);
    r of shape (..., 3), results (..., 3, 3)."""
    f1, f2, g1, _ = _coefficients(xp, _norm(xp, r))
    S = _skew(xp, r)
    S2 = S @ S
    eye = _eye(xp, r)
    J = eye - f1[..., None, None] * S + f2[..., None, None] * S2
    k = g1 / (2 * f1)  # f1 > 0 for |r| < 2π: the increments have |r| ≤ π
    Jinv = eye + 0.5 * S + k[..., None, None] * S2
    return J, Jinv


def _nonlinear(xp, r, v, coefficients=None):
    """(dJ/dt) θ̇ at θ = r, θ̇ = v (both (..., 3)):
    (r·v)(g1 r×v + g2 r×(r×v)) + f2 v×(r×v), with g1 = −f1'/θ, g2 = f2'/θ
    (differentiate J = I − f1 [r]× + f2 [r]×² along the path; the terms
    [v]× v and [r]×[v]× v vanish)."""
    if coefficients is None:
        coefficients = _coefficients(xp, _norm(xp, r))
    _, f2, g1, g2 = coefficients
    c = _cross(xp, r, v)
    cc = _cross(xp, r, c)
    dp = _dot(xp, r, v)[..., None]
    return dp * (g1[..., None] * c + g2[..., None] * cc) + f2[..., None] * _cross(xp, v, c)


def _nonlinear_jacobian(xp, r, v):
    """∂/∂v of :func:`_nonlinear` (..., 3, 3): with c = r×v, S = [r]×,
    (a c + b S c) rᵀ + (r·v)(a S + b S²) + f2 (−[c]× + [v]× S)."""
    _, f2, g1, g2 = _coefficients(xp, _norm(xp, r))
    a, b, f2 = g1[..., None, None], g2[..., None, None], f2[..., None, None]
    S = _skew(xp, r)
    c = _cross(xp, r, v)
    u = g1[..., None] * c + g2[..., None] * _cross(xp, r, c)
    dp = _dot(xp, r, v)[..., None, None]
    return u[..., :, None] * r[..., None, :] + dp * (a * S + b * (S @ S)) + f2 * (_skew(xp, v) @ S - _skew(xp, c))


def _block_tridiagonal_solve(xp, L, D, U, b):
    """Solve the block-tridiagonal system with sub-diagonal blocks L[k]
    (row k, column k − 1; L[0] unused), diagonal D[k], super-diagonal U[k]
    (row k, column k + 1; U[-1] unused), right-hand side b (m, 3).

    Block cyclic reduction (Hockney 1965; Heller, "Some aspects of the cyclic
    reduction algorithm for block tridiagonal linear systems", SIAM J. Numer.
    Anal. 13, 1976): the odd unknowns are eliminated from the even equations,
    all at once with batched 3×3 solves, log₂ m times.  No pivoting is needed
    because the system is block diagonally dominant, which the reduction
    preserves (Heller): ‖D⁻¹‖ ≤ 1/(4(1/hₖ₋₁ + 1/hₖ)) while ‖L‖ ≤ 2/hₖ₋₁
    (‖J‖ ≤ 1) and ‖U‖ ≤ (π/2)·2/hₖ (‖J⁻¹‖ ≤ θ/(2 sin(θ/2)) ≤ π/2 for
    |r| ≤ π), up to the small nonlinear correction of D."""
    zero = xp.zeros_like(L[:1, ...])
    L = xp.concat([zero, L[1:, ...]], axis=0)
    U = xp.concat([U[:-1, ...], zero], axis=0)
    return _cyclic_reduction(xp, L, D, U, b)


def _cyclic_reduction(xp, L, D, U, b):
    m = b.shape[0]
    if m == 1:
        return xp.linalg.solve(D, b[..., None])[..., 0]
    Le, De, Ue, be = L[0::2, ...], D[0::2, ...], U[0::2, ...], b[0::2, ...]
    ke, ko = Le.shape[0], m // 2
    # D⁻¹ [L U b] of the odd equations, in one batched solve.
    P = xp.linalg.solve(D[1::2, ...], xp.concat([L[1::2, ...], U[1::2, ...], b[1::2, ...][..., None]], axis=-1))
    zero = xp.zeros_like(P[:1, ...])
    left = xp.concat([zero, P], axis=0)[:ke, ...]  # odd equation 2e − 1 (none for e = 0)
    right = xp.concat([P, zero], axis=0)[:ke, ...]  # odd equation 2e + 1 (none past the end)
    x_even = _cyclic_reduction(
        xp,
        -Le @ left[..., 0:3],
        De - Le @ left[..., 3:6] - Ue @ right[..., 0:3],
        -Ue @ right[..., 3:6],
        be - (Le @ left[..., 6:7])[..., 0] - (Ue @ right[..., 6:7])[..., 0],
    )
    after = xp.concat([x_even, xp.zeros_like(x_even[:1, ...])], axis=0)[1 : ko + 1, ...]  # x_{2o+2} (0 past the end)
    x_odd = P[..., 6] - _matvec(P[..., 0:3], x_even[:ko, ...]) - _matvec(P[..., 3:6], after)
    x = xp.reshape(xp.stack([x_even[:ko, ...], x_odd], axis=1), (2 * ko, 3))
    return xp.concat([x, x_even[ko:, ...]], axis=0)  # the last even unknown when m is odd


_MAX_NEWTON = 50


def _solve_rates(xp, h, r, J, Jinv):
    """The knot rates ω (n, 3) that make the acceleration continuous.

    Unknowns ω₁ … ωₙ₋₂; equation k (an inner knot), with A = J⁻¹:
      2 J(rₖ₋₁) ωₖ₋₁/hₖ₋₁ + 4(1/hₖ₋₁ + 1/hₖ) ωₖ + 2 A(rₖ) ωₖ₊₁/hₖ
        + N(rₖ₋₁, A(rₖ₋₁) ωₖ) = 6 (rₖ₋₁/hₖ₋₁² + rₖ/hₖ²),
    α from the left (J(r) θ̈(h) + N) equal to α from the right (θ̈(0)) for the
    Hermite cubic of each interval.  Newton's method from scipy's start
    (ωₖ = rₖ/hₖ), with a halving line search on the residual; it stops when
    the residual is at the rounding of its terms (4 eps of the largest right
    side), or when no step shrinks it and it is within 1e3 eps of that."""
    n = r.shape[0] + 1
    rate0 = r / h[:, None]
    first, last = rate0[:1, ...], rate0[-1:, ...]  # ω₀ and ωₙ₋₁ (scipy's end conditions)
    if n == 2:
        return xp.concat([first, last], axis=0)
    hl, hr = h[:-1], h[1:]
    Lb = 2 * J[:-1, ...] / hl[:, None, None]  # coefficient of ω_{k−1}
    Ub = 2 * Jinv[1:, ...] / hr[:, None, None]  # coefficient of ω_{k+1}
    d = 4 * (1 / hl + 1 / hr)
    rhs = 6 * (r[:-1, ...] / hl[:, None] ** 2 + r[1:, ...] / hr[:, None] ** 2)
    rl, Al = r[:-1, ...], Jinv[:-1, ...]
    eye = _eye(xp, r)

    def residual(inner):
        om = xp.concat([first, inner, last], axis=0)
        v = _matvec(Al, inner)
        return _matvec(Lb, om[:-2, ...]) + d[:, None] * inner + _matvec(Ub, om[2:, ...]) + _nonlinear(xp, rl, v) - rhs

    def size(F):  # a Python number, for the control flow only
        F = F.detach() if hasattr(F, "detach") else F
        return float(xp.max(xp.abs(F)))

    eps = float(xp.finfo(r.dtype).eps)
    scale = size(rhs) or 1.0
    inner = rate0[1:, ...]
    F = residual(inner)
    norm = size(F)
    converged = False
    for _ in range(_MAX_NEWTON):
        if norm <= 4 * eps * scale:
            converged = True
            break
        D = d[:, None, None] * eye + _nonlinear_jacobian(xp, rl, _matvec(Al, inner)) @ Al
        step = _block_tridiagonal_solve(xp, Lb, D, Ub, -F)
        lam = 1.0
        for _ in range(30):
            trial = inner + lam * step
            Ft = residual(trial)
            nt = size(Ft)
            if nt < norm:
                break
            lam *= 0.5
        if not nt < norm:
            # No step decreases the residual: it is at rounding level (the
            # residual's own error is a few eps of its largest term), or
            # Newton has failed.
            converged = norm <= 1e3 * eps * scale
            break
        inner, F, norm = trial, Ft, nt
    else:
        converged = norm <= 1e3 * eps * scale
    if not converged:
        raise ValueError("RotationSpline: the equations for the angular rates at the knots did not converge")
    return xp.concat([first, inner, last], axis=0)


def _as_times(times, where, name, ndim=None):
    a = np.asarray(times)
    if a.dtype.kind not in "biuf":
        raise TypeError(f"{where}: {name} must be real numbers; got dtype {a.dtype}")
    a = a.astype(np.float64)
    if ndim is not None and a.ndim != ndim:
        raise ValueError(f"{where}: {name} must be {ndim}-dimensional; got shape {a.shape}")
    if not np.isfinite(a).all():
        raise ValueError(f"{where}: {name} must be finite (no NaN or inf)")
    return a


def _as_times_xp(xp, times, where, name, like, ndim=None):
    """Times as an array of ``like``'s library, dtype and device."""
    if _policy.is_foreign(times):
        if not (xp.isdtype(times.dtype, "real floating") or xp.isdtype(times.dtype, "integral")):
            raise TypeError(f"{where}: {name} must be real numbers; got dtype {times.dtype}")
        a = xp.astype(times, like.dtype)
    else:
        a = np.asarray(times)
        if a.dtype.kind not in "biuf":
            raise TypeError(f"{where}: {name} must be real numbers; got dtype {a.dtype}")
        a = xp.asarray(a.astype(np.float64), dtype=like.dtype, device=getattr(like, "device", None))
    if ndim is not None and a.ndim != ndim:
        raise ValueError(f"{where}: {name} must be {ndim}-dimensional; got shape {tuple(a.shape)}")
    if not _policy.concrete_all(xp, xp.isfinite(a)):
        raise ValueError(f"{where}: {name} must be finite (no NaN or inf)")
    return a


class RotationSpline:
    """A cubic spline through rotations at strictly increasing times, with
    continuous angular rate and angular acceleration (C²).

    The method of scipy's ``RotationSpline`` (N. Mayorov, "Smooth Attitude
    Interpolation", 2019): on [tᵢ, tᵢ₊₁] the rotation is
    ``q_i ⊗ exp(θ(t))`` with θ a cubic rotation vector, θ(tᵢ) = 0 and
    θ(tᵢ₊₁) the increment from ``q_i`` to ``q_i+1`` (the shorter way), so
    the path passes through every key.  The rates at the inner knots solve
    the equations of continuity of the acceleration (nonlinear; solved by
    Newton's method to rounding, where scipy stops its fixed-point iteration
    at a relative 1e-9), and at the first and last knot they are the mean
    rates of the first and last interval, as scipy's.

    Parameters
    ----------
    times : array_like, shape (n,)
        n ≥ 2 finite, strictly increasing times (any real dtype; kept as
        float64).
    q_AB : array_like, shape (n, 4), or rigidkit.Rotation of shape (n,)
        The key rotations ``q_AB`` (w, x, y, z), any finite non-zero norm
        (they are normalised); NumPy or any Array API array.

    Attributes
    ----------
    times : array, shape (n,)
        The key times (float64 for NumPy keys, else the keys' dtype).
    quats : array, shape (n, 4)
        The key rotations as unit quaternions (w, x, y, z), in the keys' dtype.
    rates : array, shape (n, 3)
        The angular rates ω_B at the knots.

    Raises
    ------
    ValueError
        For fewer than 2 keys, keys not of shape (n, 4), times not of shape
        (n,), not finite or not strictly increasing, NaN or inf in the keys,
        or if the rate equations do not converge.
    TypeError
        For times or keys that are not real numbers, or Dask arrays.

    Notes
    -----
    **Frames.**  The angular rate ``spline(t, 1)`` is ω_B, the angular
    velocity of frame B relative to A expressed in B (the body rate):
    Ṙ_AB = R_AB [ω_B]×, as scipy's (its ``RotationSpline`` returns the
    rate in the rotating frame).  The acceleration ``spline(t, 2)`` is
    its time derivative ω̇_B (which is also R_ABᵀ times the derivative of
    ω_A = R_AB ω_B, since ω_A × ω_A = 0).

    **Outside [times[0], times[-1]]** the first or last cubic is continued
    (extrapolation), as scipy's.

    **Backends.**  NumPy keys are computed in float64 (float32 keys give
    float32 results, rounded once).  torch, JAX, CuPy and array_api_strict
    keys are computed in their own library, dtype and device (times and t
    join them), so the spline runs on a GPU and is differentiable (torch
    autograd, JAX grad in eager mode).  The construction reads the size of
    the Newton residual to stop, so it cannot run under ``jax.jit``; the
    evaluation can.  Dask arrays are refused (the solve needs every key at
    once).  The rate solve is block cyclic reduction: O(n) work in
    O(log n) batched steps, 3–6 Newton steps.

    Examples
    --------
    >>> import numpy as np, rigidkit as rk
    >>> q = rk.quat_from_rotvec([[0.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 0.5, 1.0]])
    >>> spline = rk.RotationSpline([0.0, 1.0, 3.0], q)
    >>> bool(np.allclose(spline([0.0, 1.0, 3.0]), rk.quat_normalize(q)))
    True
    >>> spline(0.5).shape, spline([0.5, 2.0], order=1).shape
    ((4,), (2, 3))
    """

    def __init__(self, times, q_AB, /):
        where = "RotationSpline"
        from .rotation import Rotation

        # A Rotation's quaternions are unit already: used as they are
        # (normalising a rounded unit quaternion again may move its last bit,
        # so that the spline of Rotation(q) would differ from that of q).
        unit = isinstance(q_AB, Rotation)
        if unit:
            q_AB = q_AB.as_quat_wxyz()
        if _policy.is_dask(q_AB) or _policy.is_dask(times):
            raise TypeError(f"{where}: Dask arrays are not supported (the rate solve needs all the keys at once)")
        foreign = [a for a in (q_AB, times) if _policy.is_foreign(a)]
        xp = _policy.namespace(foreign[0]) if foreign else np
        if xp is np:
            q = np.asarray(q_AB)
            if q.dtype.kind not in "biuf":
                raise TypeError(f"{where}: the key rotations must be real numbers; got dtype {q.dtype}")
            dtype = np.dtype(_policy.float_dtype_for(q.dtype))
            q = q.astype(dtype)
        else:
            if _policy.is_foreign(q_AB):
                q = q_AB
                if not (xp.isdtype(q.dtype, "real floating") or xp.isdtype(q.dtype, "integral")):
                    raise TypeError(f"{where}: the key rotations must be real numbers; got dtype {q.dtype}")
                if not xp.isdtype(q.dtype, "real floating"):
                    q = xp.astype(q, xp.float64)
            else:  # NumPy keys with times of another library: the keys join it
                q = xp.asarray(np.asarray(q_AB, dtype=np.float64), device=getattr(foreign[0], "device", None))
            dtype = q.dtype
        if q.ndim != 2 or q.shape[1] != 4:
            raise ValueError(f"{where}: the key rotations must have shape (n, 4); got {tuple(q.shape)}")
        if q.shape[0] < 2:
            raise ValueError(f"{where}: at least 2 key rotations are needed; got {q.shape[0]}")
        if not _policy.concrete_all(xp, xp.isfinite(q)):
            raise ValueError(f"{where}: the key rotations must be finite (no NaN or inf)")
        if xp is np:
            t = _as_times(times, where, "times", ndim=1)
        else:
            t = _as_times_xp(xp, times, where, "times", q, ndim=1)
        if t.shape[0] != q.shape[0]:
            raise ValueError(
                f"{where}: times must have one entry per key rotation: {q.shape[0]} rotations, {t.shape[0]} times"
            )
        h = t[1:] - t[:-1]
        if not _policy.concrete_all(xp, h > 0):
            raise ValueError(f"{where}: times must be strictly increasing")

        self._xp = xp
        self._dtype = dtype
        self.times = t
        self.quats = q if unit else quat_normalize(q)  # raises for a zero-norm key
        # NumPy computes in float64 (float32 keys give float32 results, rounded
        # once); another library computes in the keys' dtype.
        qc = self.quats.astype(np.float64) if xp is np else self.quats
        self._q = qc
        # The increments rᵢ: rotation vectors (norm ≤ π) of q_i* ⊗ q_i+1.
        r = rotvec_from_quat(quat_mul(quat_conj(qc[:-1, ...]), qc[1:, ...]))
        J, Jinv = _jacobian(xp, r)
        omega = _solve_rates(xp, h, r, J, Jinv)
        # The Hermite cubic of each interval in its own basis, u = s/h:
        #   θ = r (3u² − 2u³) + h ω₀ (u − 2u² + u³) + h ω₁ (u³ − u²),
        # θ(0) = 0, θ(h) = r, θ̇(0) = ωᵢ, θ̇(h) = ω₁ = J(r)⁻¹ ωᵢ₊₁.  At u = 0 and
        # u = 1 the basis functions are exactly 0 or 1, so both ends of every
        # interval are met exactly (scipy's power form c3 s³ + c2 s² + c1 s
        # rounds at s = h by a few eps of its largest term).
        self._h = h
        self._r = r
        self._w0 = omega[:-1, ...]
        self._w1 = _matvec(Jinv, omega[1:, ...])
        self.rates = omega.astype(dtype) if xp is np else omega

    def __call__(self, t, order=0):
        """The spline at times ``t``.

        Parameters
        ----------
        t : array_like, any shape
            Finite times; outside [times[0], times[-1]] the end cubics are
            continued (extrapolation).  For keys of another library, NumPy
            arrays and numbers join it (in the keys' dtype and device).
        order : {0, 1, 2}
            0: the rotations (unit quaternions (w, x, y, z), not
            canonicalised: the sign follows the key of each interval);
            1: the angular rate ω_B (rad per unit of time, body frame, see
            the class notes); 2: the angular acceleration ω̇_B.

        Returns
        -------
        array, shape (*t.shape, 4) for order 0, (*t.shape, 3) otherwise
            In the keys' library and dtype.
        """
        where = "RotationSpline"
        if isinstance(order, bool) or order not in (0, 1, 2):
            raise ValueError(f"{where}: order must be 0, 1 or 2; got {order!r}")
        xp = self._xp
        if xp is np:
            if _policy.is_foreign(t) or _policy.is_dask(t):
                raise TypeError(f"{where}: this spline has NumPy keys: t must be NumPy too")
            tt = _as_times(t, where, "t")
        else:
            tt = _as_times_xp(xp, t, where, "t", self._q)
        shape = tuple(tt.shape)
        tt = xp.reshape(tt, (-1,))
        n = self.times.shape[0]
        i = xp.clip(xp.searchsorted(self.times, tt, side="right") - 1, min=0, max=n - 2)
        out = self._eval(i, tt - xp.take(self.times, i, axis=0), order)
        if xp is np:
            out = out.astype(self._dtype, copy=False)
        return xp.reshape(out, (*shape, out.shape[-1]))

    def _eval(self, i, s, order):
        """The spline on interval(s) ``i`` at offsets ``s`` = t − tᵢ (1-D),
        in the compute dtype: one side of a knot can be asked for exactly."""
        xp = self._xp
        h = xp.take(self._h, i, axis=0)[:, None]
        u = s[:, None] / h
        r = xp.take(self._r, i, axis=0)
        w0 = xp.take(self._w0, i, axis=0) * h  # h ω: rotation vectors
        w1 = xp.take(self._w1, i, axis=0) * h
        u2 = u * u
        theta = r * (u2 * (3 - 2 * u)) + w0 * (u * (1 - u) ** 2) + w1 * (u2 * (u - 1))
        if order == 0:
            return quat_mul(xp.take(self._q, i, axis=0), quat_from_rotvec(theta))
        # d/ds = (1/h) d/du
        dtheta = (r * (6 * u * (1 - u)) + w0 * ((1 - u) * (1 - 3 * u)) + w1 * (u * (3 * u - 2))) / h
        coefficients = _coefficients(xp, _norm(xp, theta))
        f1, f2 = coefficients[0][:, None], coefficients[1][:, None]

        def J(v):  # J(θ) v = v − f1 θ×v + f2 θ×(θ×v)
            c = _cross(xp, theta, v)
            return v - f1 * c + f2 * _cross(xp, theta, c)

        if order == 1:
            return J(dtheta)
        # θ̈ in the power form 6 c3 u + 2 c2 (c3 = hω₀ + hω₁ − 2r, c2 = 3r − 2hω₀ − hω₁):
        # the cancellation happens once, in the coefficients, at the size of
        # r, instead of in terms growing with u (at a constant rate c3 = c2
        # = 0 up to the rounding of r, and θ̈ stays ~eps·|r|/h²).
        ddtheta = (6 * (w0 + w1 - 2 * r) * u + 2 * (3 * r - 2 * w0 - w1)) / (h * h)
        return J(ddtheta) + _nonlinear(xp, theta, dtheta, coefficients)

    def __repr__(self):
        lo, hi = float(self.times[0]), float(self.times[-1])
        return f"RotationSpline({self.times.shape[0]} keys on [{lo!r}, {hi!r}], {self._dtype})"
