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
a few eps (scipy's agrees with it to about its 1e-9).  The series of the
coefficient functions are written out to the dtype's precision (scipy's
two-term series below |θ| = 1e-4 and direct formulas above lose up to 1e-7).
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
    out = np.full_like(x2, coef[-1])
    for c in coef[-2::-1]:
        out = out * x2 + c
    return out


def _coefficients(theta):
    """f1, f2, g1, g2 of the norms ``theta`` (any shape), float64.

    f1 = (1 − cos θ)/θ² is computed as ½ (sin(θ/2)/(θ/2))², which has no
    cancellation anywhere."""
    th = np.asarray(theta, dtype=np.float64)
    x2 = th * th
    small = th < _SERIES_CUT
    with np.errstate(divide="ignore", invalid="ignore"):
        half = 0.5 * th  # exact: sin(θ/2) keeps its relative accuracy up to its zeros at 2πk
        f1 = np.where(th > 0, 0.5 * (np.sin(half) / half) ** 2, 0.5)
        s, c = np.sin(th), np.cos(th)
        f2 = np.where(small, _horner(_F2, x2), (th - s) / (x2 * th))
        g1 = np.where(small, _horner(_G1, x2), (2 * (1 - c) - th * s) / (x2 * x2))
        g2 = np.where(small, _horner(_G2, x2), (3 * s - th * c - 2 * th) / (x2 * x2 * th))
    return f1, f2, g1, g2


def _skew(v):
    """[v]× for v of shape (..., 3)."""
    z = np.zeros_like(v[..., 0])
    x, y, w = v[..., 0], v[..., 1], v[..., 2]
    return np.stack(
        [np.stack([z, -w, y], -1), np.stack([w, z, -x], -1), np.stack([-y, x, z], -1)], -2
    )


def _jacobian(r):
    """The right Jacobian J(r) = I − f1 [r]× + f2 [r]×² (θ̇ ↦ body rate) and
    its inverse J⁻¹(r) = I + ½[r]× + k [r]×² with k = (1 − (θ/2)cot(θ/2))/θ²
    = g1/(2 f1) (no cancellation: both are series or exact closed forms);
    r of shape (..., 3), results (..., 3, 3)."""
    th = np.linalg.norm(r, axis=-1)
    f1, f2, g1, _ = _coefficients(th)
    S = _skew(r)
    S2 = S @ S
    eye = np.eye(3)
    J = eye - f1[..., None, None] * S + f2[..., None, None] * S2
    k = g1 / (2 * f1)  # f1 > 0 for |r| < 2π: the increments have |r| ≤ π
    Jinv = eye + 0.5 * S + k[..., None, None] * S2
    return J, Jinv


def _nonlinear(r, v, coefficients=None):
    """(dJ/dt) θ̇ at θ = r, θ̇ = v (both (..., 3)):
    (r·v)(g1 r×v + g2 r×(r×v)) + f2 v×(r×v), with g1 = −f1'/θ, g2 = f2'/θ
    (differentiate J = I − f1 [r]× + f2 [r]×² along the path; the terms
    [v]× v and [r]×[v]× v vanish)."""
    if coefficients is None:
        coefficients = _coefficients(np.linalg.norm(r, axis=-1))
    _, f2, g1, g2 = coefficients
    c = np.cross(r, v)
    cc = np.cross(r, c)
    dp = np.sum(r * v, axis=-1)[..., None]
    return dp * (g1[..., None] * c + g2[..., None] * cc) + f2[..., None] * np.cross(v, c)


def _nonlinear_jacobian(r, v):
    """∂/∂v of :func:`_nonlinear` (..., 3, 3): with c = r×v, S = [r]×,
    (a c + b S c) rᵀ + (r·v)(a S + b S²) + f2 (−[c]× + [v]× S)."""
    th = np.linalg.norm(r, axis=-1)
    _, f2, g1, g2 = _coefficients(th)
    a, b, f2 = g1[..., None, None], g2[..., None, None], f2[..., None, None]
    S = _skew(r)
    c = np.cross(r, v)
    u = g1[..., None] * c + g2[..., None] * np.cross(r, c)
    dp = np.sum(r * v, axis=-1)[..., None, None]
    return u[..., :, None] * r[..., None, :] + dp * (a * S + b * (S @ S)) + f2 * (_skew(v) @ S - _skew(c))


def _block_tridiagonal_solve(L, D, U, b):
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
    L = L.copy()
    U = U.copy()
    L[0] = 0.0
    U[-1] = 0.0
    return _cyclic_reduction(L, D, U, b)


def _cyclic_reduction(L, D, U, b):
    m = b.shape[0]
    if m == 1:
        return np.linalg.solve(D[0], b[0])[None]
    Le, De, Ue, be = L[0::2], D[0::2], U[0::2], b[0::2]
    # D⁻¹ [L U b] of the odd equations, in one batched solve.
    P = np.linalg.solve(D[1::2], np.concatenate([L[1::2], U[1::2], b[1::2, :, None]], axis=-1))
    zero = np.zeros((1, 3, 7))
    left = np.concatenate([zero, P])[: Le.shape[0]]  # odd equation 2e − 1 (none for e = 0)
    right = np.concatenate([P, zero])[: Le.shape[0]]  # odd equation 2e + 1 (none past the end)
    x_even = _cyclic_reduction(
        -Le @ left[..., 0:3],
        De - Le @ left[..., 3:6] - Ue @ right[..., 0:3],
        -Ue @ right[..., 3:6],
        be - (Le @ left[..., 6:7])[..., 0] - (Ue @ right[..., 6:7])[..., 0],
    )
    x = np.empty_like(b)
    x[0::2] = x_even
    ko = m // 2
    after = np.concatenate([x_even, np.zeros((1, 3))])[1 : ko + 1]  # x_{2o+2} (0 past the end)
    x[1::2] = P[..., 6] - (P[..., 0:3] @ x_even[:ko, :, None])[..., 0] - (P[..., 3:6] @ after[..., None])[..., 0]
    return x


_MAX_NEWTON = 50


def _solve_rates(h, r, J, Jinv):
    """The knot rates ω (n, 3) that make the acceleration continuous.

    Unknowns ω₁ … ωₙ₋₂; equation k (an inner knot), with A = J⁻¹:
      2 J(rₖ₋₁) ωₖ₋₁/hₖ₋₁ + 4(1/hₖ₋₁ + 1/hₖ) ωₖ + 2 A(rₖ) ωₖ₊₁/hₖ
        + N(rₖ₋₁, A(rₖ₋₁) ωₖ) = 6 (rₖ₋₁/hₖ₋₁² + rₖ/hₖ²),
    α from the left (J(r) θ̈(h) + N) equal to α from the right (θ̈(0)) for the
    Hermite cubic of each interval.  Newton's method from scipy's start
    (ωₖ = rₖ/hₖ), with a halving line search on the residual; it stops when
    a step no longer shrinks the residual at rounding level."""
    n = r.shape[0] + 1
    rate0 = r / h[:, None]
    omega = np.concatenate([rate0, rate0[-1:]], axis=0)  # ω₀ … ωₙ₋₁
    if n == 2:
        return omega
    m = n - 2
    hl, hr = h[:-1], h[1:]
    Lb = 2 * J[:-1] / hl[:, None, None]  # coefficient of ω_{k−1}
    Ub = 2 * Jinv[1:] / hr[:, None, None]  # coefficient of ω_{k+1}
    d = 4 * (1 / hl + 1 / hr)
    rhs = 6 * (r[:-1] / hl[:, None] ** 2 + r[1:] / hr[:, None] ** 2)
    rl, Al = r[:-1], Jinv[:-1]

    def residual(om):
        v = np.einsum("kij,kj->ki", Al, om[1:-1])
        return (
            np.einsum("kij,kj->ki", Lb, om[:-2])
            + d[:, None] * om[1:-1]
            + np.einsum("kij,kj->ki", Ub, om[2:])
            + _nonlinear(rl, v)
            - rhs
        )

    scale = float(np.max(np.abs(rhs))) or 1.0
    F = residual(omega)
    norm = float(np.max(np.abs(F)))
    eps = np.finfo(np.float64).eps
    for _ in range(_MAX_NEWTON):
        if norm <= 4 * eps * scale:
            break
        v = np.einsum("kij,kj->ki", Al, omega[1:-1])
        D = d[:, None, None] * np.eye(3) + _nonlinear_jacobian(rl, v) @ Al
        step = _block_tridiagonal_solve(Lb, D, Ub, -F)
        lam = 1.0
        for _ in range(30):
            trial = omega.copy()
            trial[1:-1] += lam * step
            Ft = residual(trial)
            nt = float(np.max(np.abs(Ft)))
            if nt < norm or not np.isfinite(nt):
                break
            lam *= 0.5
        if not (nt < norm):
            # No step decreases the residual: it is at rounding level (the
            # residual's own error is a few eps of its largest term).
            if norm <= 1e3 * eps * scale:
                break
            raise ValueError("RotationSpline: the equations for the angular rates at the knots did not converge")
        omega, F, norm = trial, Ft, nt
    else:
        if norm > 1e3 * eps * scale:
            raise ValueError("RotationSpline: the equations for the angular rates at the knots did not converge")
    return omega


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
        (they are normalised), NumPy arrays.  float32 keys give float32
        results (computed in float64).

    Attributes
    ----------
    times : ndarray, shape (n,)
        The key times (float64).
    quats : ndarray, shape (n, 4)
        The key rotations as unit quaternions (w, x, y, z), in the keys' dtype.

    Raises
    ------
    ValueError
        For fewer than 2 keys, keys not of shape (n, 4), times not of shape
        (n,), not finite or not strictly increasing, NaN or inf in the keys,
        or if the rate equations do not converge.
    TypeError
        For times or keys that are not real numbers.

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

    **Backends.**  NumPy only: the keys and times are converted to NumPy
    (torch/JAX/CuPy arrays are not accepted, since the rate solve is a
    sequential elimination over the knots written in NumPy).  The solve costs
    O(n) small 3×3 operations per Newton step in Python (about 3–6 steps).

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

        if isinstance(q_AB, Rotation):
            q_AB = q_AB.as_quat_wxyz()
        if _policy.is_foreign(q_AB) or _policy.is_foreign(times) or _policy.is_dask(q_AB) or _policy.is_dask(times):
            raise TypeError(f"{where}: NumPy arrays only (times and key rotations)")
        q = np.asarray(q_AB)
        if q.dtype.kind not in "biuf":
            raise TypeError(f"{where}: the key rotations must be real numbers; got dtype {q.dtype}")
        if q.ndim != 2 or q.shape[1] != 4:
            raise ValueError(f"{where}: the key rotations must have shape (n, 4); got {q.shape}")
        if q.shape[0] < 2:
            raise ValueError(f"{where}: at least 2 key rotations are needed; got {q.shape[0]}")
        dtype = _policy.float_dtype_for(q.dtype)
        q = q.astype(dtype)
        if not np.isfinite(q).all():
            raise ValueError(f"{where}: the key rotations must be finite (no NaN or inf)")
        t = _as_times(times, where, "times", ndim=1)
        if t.shape[0] != q.shape[0]:
            raise ValueError(
                f"{where}: times must have one entry per key rotation: {q.shape[0]} rotations, {t.shape[0]} times"
            )
        h = np.diff(t)
        if not (h > 0).all():
            raise ValueError(f"{where}: times must be strictly increasing")

        self._dtype = np.dtype(dtype)
        self.times = t
        self.quats = quat_normalize(q)  # raises for a zero-norm key
        q64 = self.quats.astype(np.float64)
        self._q = q64
        # The increments rᵢ: rotation vectors (norm ≤ π) of q_i* ⊗ q_i+1.
        r = rotvec_from_quat(quat_mul(quat_conj(q64[:-1]), q64[1:]))
        J, Jinv = _jacobian(r)
        omega = _solve_rates(h, r, J, Jinv)
        # The Hermite cubic of each interval in its own basis, u = s/h:
        #   θ = r (3u² − 2u³) + h ω₀ (u − 2u² + u³) + h ω₁ (u³ − u²),
        # θ(0) = 0, θ(h) = r, θ̇(0) = ωᵢ, θ̇(h) = ω₁ = J(r)⁻¹ ωᵢ₊₁.  At u = 0 and
        # u = 1 the basis functions are exactly 0 or 1, so both ends of every
        # interval are met exactly (scipy's power form c3 s³ + c2 s² + c1 s
        # rounds at s = h by a few eps of its largest term).
        self._h = h
        self._r = r
        self._w0 = omega[:-1]
        self._w1 = np.einsum("kij,kj->ki", Jinv, omega[1:])
        self.rates = omega.astype(dtype)

    def __call__(self, t, order=0):
        """The spline at times ``t``.

        Parameters
        ----------
        t : array_like, any shape
            Finite times; outside [times[0], times[-1]] the end cubics are
            continued (extrapolation).
        order : {0, 1, 2}
            0: the rotations (unit quaternions (w, x, y, z), not
            canonicalised: the sign follows the key of each interval);
            1: the angular rate ω_B (rad per unit of time, body frame, see
            the class notes); 2: the angular acceleration ω̇_B.

        Returns
        -------
        ndarray, shape (*t.shape, 4) for order 0, (*t.shape, 3) otherwise
            In the keys' dtype.
        """
        where = "RotationSpline"
        if isinstance(order, bool) or order not in (0, 1, 2):
            raise ValueError(f"{where}: order must be 0, 1 or 2; got {order!r}")
        tt = _as_times(t, where, "t")
        shape = tt.shape
        tt = tt.reshape(-1)
        n = self.times.shape[0]
        i = np.clip(np.searchsorted(self.times, tt, side="right") - 1, 0, n - 2)
        out = self._eval(i, tt - self.times[i], order)
        return out.astype(self._dtype, copy=False).reshape(*shape, out.shape[-1])

    def _eval(self, i, s, order):
        """The spline on interval(s) ``i`` at offsets ``s`` = t − tᵢ (1-D,
        float64), in float64: one side of a knot can be asked for exactly."""
        h = self._h[i][:, None]
        u = s[:, None] / h
        r, w0, w1 = self._r[i], self._w0[i] * h, self._w1[i] * h  # h ω: rotation vectors
        u2 = u * u
        theta = r * (u2 * (3 - 2 * u)) + w0 * (u * (1 - u) ** 2) + w1 * (u2 * (u - 1))
        if order == 0:
            return quat_mul(self._q[i], quat_from_rotvec(theta))
        # d/ds = (1/h) d/du
        dtheta = (r * (6 * u * (1 - u)) + w0 * ((1 - u) * (1 - 3 * u)) + w1 * (u * (3 * u - 2))) / h
        coefficients = _coefficients(np.linalg.norm(theta, axis=-1))
        f1, f2 = coefficients[0][:, None], coefficients[1][:, None]

        def J(v):  # J(θ) v = v − f1 θ×v + f2 θ×(θ×v)
            c = np.cross(theta, v)
            return v - f1 * c + f2 * np.cross(theta, c)

        if order == 1:
            return J(dtheta)
        # θ̈ in the power form 6 c3 u + 2 c2 (c3 = hω₀ + hω₁ − 2r, c2 = 3r − 2hω₀ − hω₁):
        # the cancellation happens once, in the coefficients, at the size of
        # r, instead of in terms growing with u (at a constant rate c3 = c2
        # = 0 up to the rounding of r, and θ̈ stays ~eps·|r|/h²).
        ddtheta = (6 * (w0 + w1 - 2 * r) * u + 2 * (3 * r - 2 * w0 - w1)) / (h * h)
        return J(ddtheta) + _nonlinear(theta, dtheta, coefficients)

    def __repr__(self):
        return f"RotationSpline({self.times.shape[0]} keys on [{self.times[0]!r}, {self.times[-1]!r}], {self._dtype})"
