"""Wahba's problem: the rotation that best aligns two sets of vectors.

One public function, :func:`align_vectors`, with the argument order and the
results of scipy's ``Rotation.align_vectors`` (``a`` the target, ``b`` the
vectors rotated) in rigidkit's conventions: the rotation is returned as the
canonical scalar-first quaternion ``q_AB`` (``a_i ≈ R_AB b_i``), in a named
tuple :class:`Alignment` with the root sum of squared distances and the
sensitivity matrix.  A whole-set reduction, not a per-element gufunc: NumPy
goes through LAPACK (``np.linalg.svd``), the Array API libraries through
their own ``linalg.svd``, Dask in one final task.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from . import _errors, _policy

__all__ = ["Alignment", "align_vectors"]

_F = "align_vectors"


class Alignment(NamedTuple):
    """What :func:`align_vectors` returns.

    quat : array, shape (4,)
        The canonical unit quaternion q_AB (w ≥ 0) of the rotation R_AB that
        best maps the b_i onto the a_i.
    rssd : array, shape ()
        √(Σ wᵢ ‖aᵢ − R bᵢ‖²), the infinite weight's term counted as 0.
    sensitivity : array, shape (3, 3), or None
        scipy's sensitivity matrix (only with ``return_sensitivity=True``).
    """

    quat: object
    rssd: object
    sensitivity: object


def _pow2_below(xp, x):
    """A power of two near the positive ``x`` (exact scaling)."""
    return xp.pow(xp.asarray(2.0, dtype=x.dtype), xp.floor(xp.log2(x)))


def _device(like):
    return {"device": like.device} if hasattr(like, "device") and not isinstance(like, np.ndarray) else {}


def _constant(xp, x):
    """``x`` without its derivative (torch's detach, JAX's stop_gradient;
    NumPy and array_api_strict have none)."""
    if xp is np:
        return x
    if hasattr(x, "detach"):
        return x.detach()
    if type(x).__module__.startswith("jax"):
        import jax

        return jax.lax.stop_gradient(x)
    return x


def _cross(xp, u, v):
    return xp.stack(
        [
            u[..., 1] * v[..., 2] - u[..., 2] * v[..., 1],
            u[..., 2] * v[..., 0] - u[..., 0] * v[..., 2],
            u[..., 0] * v[..., 1] - u[..., 1] * v[..., 0],
        ],
        axis=-1,
    )


def _dot(xp, u, v):
    return xp.sum(u * v, axis=-1)


def _qmul(xp, p, q):
    pw, px, py, pz = p[0], p[1], p[2], p[3]
    qw, qx, qy, qz = q[0], q[1], q[2], q[3]
    return xp.stack(
        [
            pw * qw - px * qx - py * qy - pz * qz,
            pw * qx + px * qw + py * qz - pz * qy,
            pw * qy - px * qz + py * qw + pz * qx,
            pw * qz + px * qy - py * qx + pz * qw,
        ]
    )


def _qapply(xp, q, v):
    """R(q) v for a unit q and vectors v (N, 3): v + 2w (u×v) + 2 u×(u×v)."""
    u = q[1:]
    t = 2 * _cross(xp, xp.broadcast_to(u, v.shape), v)
    return v + q[0] * t + _cross(xp, xp.broadcast_to(u, v.shape), t)


def _solve(xp, a, b, w):
    """Both solutions of Wahba's problem for one set (a, b: (N, 3), w: (N,)
    finite ≥ 0 or +inf), without a value-dependent Python branch (so that
    it traces), and the flags that say which holds and whether it is
    determined.  Returns (q, rssd, sensitivity, flags)."""
    eps = float(xp.finfo(a.dtype).eps)
    n = a.shape[0]
    is_inf = xp.isinf(w)
    zero = xp.zeros_like(w)
    wf = xp.where(is_inf, zero, w)  # the finite weights
    # The solution does not change when every weight is scaled: by a power
    # of two (exact) bringing the largest finite weight near 1, so that B
    # neither overflows (weights of 1e300) nor underflows.
    big = xp.max(wf)
    ws = wf / _pow2_below(xp, xp.where(big > 0, big, xp.ones_like(big)))
    na = xp.sqrt(_dot(xp, a, a))
    nb = xp.sqrt(_dot(xp, b, b))
    # B is known to within a few eps of Σ wᵢ|aᵢ||bᵢ| (each product rounds
    # once, the sum n times): the scale of "rounding noise" for the checks.
    scale = xp.sum(ws * na * nb)

    # --- finite weights: Kabsch / the orthogonal Procrustes solution.
    B = xp.sum((ws[:, None] * a)[:, :, None] * b[:, None, :], axis=0)
    # The SVD of B as a constant (no derivative through it: the SVD's is
    # 0/0 at equal singular values, e.g. orthonormal pairs) gives R₀; one
    # Newton step from R₀ then gives the rotation, its accuracy and its
    # derivative (that of the solution, Newton's map being stationary in R₀
    # at its fixed point).
    U, _, Vt = xp.linalg.svd(_constant(xp, B))
    s = xp.linalg.svdvals(B)
    d = xp.linalg.det(xp.matmul(U, Vt))
    one = xp.ones_like(d)
    sign = xp.where(d < 0, -one, one)
    R = xp.matmul(U * xp.stack([one, one, sign])[None, :], Vt)
    s3 = sign * s[2]
    # The optimum is unique iff σ₂ + sign(det)·σ₃ > 0 (all vectors
    # parallel, or a reflection-like set, makes it 0); 64 eps of the
    # noise scale, as quat_mean's test of the same condition.
    unique = (s[1] + s3) > 64 * eps * scale
    zeta = (s[0] + s[1]) * (s[1] + s3) * (s3 + s[0])
    kappa = s[0] * s[1] + s[1] * s3 + s3 * s[0]
    zeta = xp.where(unique, zeta, xp.ones_like(zeta))
    sens = (xp.mean(ws) / zeta) * (kappa * xp.eye(3, dtype=a.dtype) + xp.matmul(B, B.T))
    from . import quaternions as _qt

    # Newton's step: R = R₀ exp([ω]×) makes Rᵀ B symmetric to first order
    # when (tr S·I − S) ω = 2 vee(skew M), M = R₀ᵀ B, S = sym M (the matrix's
    # eigenvalues are σᵢ + σⱼ with σ₃ signed: invertible iff unique).  M is
    # formed to a few eps of ‖B‖, so ω and the rotation are within a few eps
    # times σ₁/(σ₂ + sign·σ₃), whatever R₀'s rounding (LAPACK's singular
    # vectors, the product U D Vᵀ, the matrix's quaternion).
    M = xp.matmul(R.T, B)
    S = (M + M.T) / 2
    A = (S[0, 0] + S[1, 1] + S[2, 2]) * xp.eye(3, dtype=a.dtype) - S
    rhs = xp.stack([M[2, 1] - M[1, 2], M[0, 2] - M[2, 0], M[1, 0] - M[0, 1]])
    A = xp.where(unique, A, xp.eye(3, dtype=a.dtype))
    omega = xp.linalg.solve(A, rhs[:, None])[:, 0]
    e = xp.concat([xp.ones_like(omega[:1]), omega / 2])
    e = e / xp.sqrt(_dot(xp, e, e))
    q_svd = _qt.quat_canonical(_qmul(xp, _qt.quat_from_matrix(R), e))

    # --- one infinite weight, or one pair: the primary pair aligned exactly
    # by the minimal rotation, the rest best-fit about the primary.
    idx = xp.argmax(xp.astype(is_inf, xp.int8)) if n > 1 else 0
    pick = xp.astype(xp.arange(n) == idx, a.dtype)
    ap = xp.sum(pick[:, None] * a, axis=0)
    bp = xp.sum(pick[:, None] * b, axis=0)
    nap, nbp = xp.sum(pick * na), xp.sum(pick * nb)
    pri_ok = (nap > 0) & (nbp > 0)
    ap = ap / xp.where(pri_ok, nap, xp.ones_like(nap))
    bp = bp / xp.where(pri_ok, nbp, xp.ones_like(nbp))
    cr = _cross(xp, bp, ap)
    h = ap + bp
    # q ∝ (1 + cos θ, b × a), with 1 + cos θ = |a + b|²/2 for unit vectors
    # (no cancellation near θ = π).  Antiparallel to within rounding (the
    # cross product at 4 eps, its own rounding level for unit vectors): the
    # axis is undetermined; scipy's choice, an axis ⟂ a from a's smallest
    # component, is taken (documented).
    anti = (xp.sqrt(_dot(xp, cr, cr)) <= 4 * eps) & (_dot(xp, ap, bp) < 0)
    i = xp.argmin(xp.abs(ap))
    za = xp.zeros_like(ap[0])
    r = xp.stack(
        [
            xp.where(i == 1, ap[2], xp.where(i == 2, -ap[1], za)),
            xp.where(i == 2, ap[0], xp.where(i == 0, -ap[2], za)),
            xp.where(i == 0, ap[1], xp.where(i == 1, -ap[0], za)),
        ]
    )
    v = xp.concat([xp.reshape(_dot(xp, h, h) / 2, (1,)), cr])
    v = xp.where(anti, xp.concat([xp.reshape(za, (1,)), r]), v)
    # (v = 0 only for a zero primary vector, reported by the caller; the
    # identity keeps this unused branch free of 0/0.)
    vn = xp.sqrt(_dot(xp, v, v))
    v = xp.where(vn > 0, v, xp.asarray([1.0, 0.0, 0.0, 0.0], dtype=v.dtype, **_device(v)))
    q_pri = v / xp.where(vn > 0, vn, xp.ones_like(vn))
    c = _qapply(xp, q_pri, b)
    wsec = ws * (1 - pick)
    sin_t = xp.sum(wsec * _dot(xp, _cross(xp, c, a), xp.broadcast_to(ap, a.shape)))
    cos_t = xp.sum(wsec * (_dot(xp, c, a) - _dot(xp, c, xp.broadcast_to(ap, a.shape)) * (a @ ap)))
    # The secondaries say nothing about the rotation about the primary when
    # both sums are at the noise level: then the minimal rotation (phi = 0,
    # scipy's result for that case).
    informative = xp.sqrt(sin_t * sin_t + cos_t * cos_t) > 64 * eps * scale
    phi = xp.where(informative, xp.atan2(sin_t, cos_t), xp.zeros_like(sin_t))
    q_sec = xp.concat([xp.reshape(xp.cos(phi / 2), (1,)), xp.sin(phi / 2) * ap])
    q_inf = _qt.quat_canonical(_qmul(xp, q_sec, q_pri))

    inf_branch = xp.any(is_inf) if n > 1 else xp.asarray(True)
    q = xp.where(inf_branch, q_inf, q_svd)
    # rssd with the caller's weights (an infinite one's term counted as 0).
    res = a - _qapply(xp, q, b)
    w_rssd = xp.where(is_inf, zero, w)
    rssd = xp.sqrt(xp.sum(w_rssd * _dot(xp, res, res)))
    flags = {"inf": inf_branch, "unique": unique, "primary": pri_ok}
    return q, rssd, sens, flags


def align_vectors(a_A, b_B, /, weights=None, return_sensitivity=False):
    """The rotation R_AB that best maps the vectors ``b_B`` onto ``a_A``.

    Wahba's problem: R minimising ½ Σ wᵢ ‖aᵢ − R bᵢ‖² over the rotations,
    solved by the SVD of B = Σ wᵢ aᵢ bᵢᵀ (Kabsch; Markley, "Attitude
    determination using vector observations and the singular value
    decomposition", J. Astronaut. Sci. 36, 1988): R = U diag(1, 1, d) Vᵀ,
    d = det(U Vᵀ).  The arguments, their order and the results are those of
    scipy's ``Rotation.align_vectors(a, b, weights, return_sensitivity)``;
    the rotation is the canonical quaternion q_AB.

    One pair, or one infinite weight: the primary pair is aligned exactly by
    the minimal rotation (about b × a) and the other pairs fit best by a
    rotation about the primary a (scipy's method).  The rotation is
    returned even where the other pairs do not fix the rotation about the
    primary (all parallel to it): then it is the minimal rotation, as
    scipy's; an exactly antiparallel primary pair is turned half a turn
    about scipy's axis (⟂ a, from its smallest component).  A zero vector in
    the least-squares set contributes nothing and is allowed (a point at a
    cloud's centroid), a zero primary vector is not.

    Parameters
    ----------
    a_A : array_like, shape (N, 3) or (3,)
        The target vectors, in frame A; finite.
    b_B : array_like, shape (N, 3) or (3,)
        The same directions observed in frame B; finite; a's shape.
    weights : array_like, shape (N,), optional
        Finite, non-negative, not all zero, except for at most one ``inf``
        (the primary pair).  Equal weights when omitted.
    return_sensitivity : bool, optional
        Also return scipy's sensitivity matrix, mean(w) (κI + BBᵀ)/ζ with
        ζ = (σ₁+σ₂)(σ₂+σ₃)(σ₃+σ₁), κ = σ₁σ₂ + σ₂σ₃ + σ₃σ₁ (σ₃ with the sign
        of det): the covariance of the rotation vector's error, for unit
        vectors with errors of variance 1/wᵢ.  Not defined with an infinite
        weight or one pair.

    Returns
    -------
    Alignment
        ``(quat, rssd, sensitivity)``: quat (4,) the canonical q_AB, rssd ()
        √(Σ wᵢ ‖aᵢ − R bᵢ‖²) computed from the residuals (the infinite
        weight's term is 0), sensitivity (3, 3) or None.

    Raises
    ------
    ValueError
        For non-finite vectors, shapes other than (N, 3) and (3,), bad
        weights (negative, NaN, all zero, wrong shape, more than one
        infinite), a zero primary vector, a sensitivity asked with an
        infinite weight or one pair, and when the rotation is not
        determined: finite weights whose vectors are all parallel (the
        rotation about them is free; σ₂ + sign(det)·σ₃ at rounding level).
        Under ``jax.jit`` the values cannot be checked: the quaternion is
        then NaN where an error would be raised.

    Examples
    --------
    >>> import numpy as np, rigidkit as rk
    >>> q = rk.quat_from_axis_angle(0.5, [0.0, 0.0, 1.0])
    >>> b = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
    >>> fit = rk.align_vectors(rk.quat_apply(q, b), b)
    >>> bool(np.allclose(fit.quat, q)), bool(fit.rssd < 1e-15)
    (True, True)
    >>> rk.align_vectors([0.0, 1.0, 0.0], [1.0, 0.0, 0.0]).quat.round(6)
    array([0.707107, 0.      , 0.      , 0.707107])
    """
    return_sensitivity = _errors.flag(_F, "return_sensitivity", return_sensitivity)
    if _policy.is_dask(a_A) or _policy.is_dask(b_B) or _policy.is_dask(weights):
        return _align_dask(a_A, b_B, weights, return_sensitivity)
    a = _errors.as_array(_F, "a_A", a_A)
    b = _errors.as_array(_F, "b_B", b_B)
    xp = _policy.namespace(a, b)
    if xp is not np and not _policy.is_foreign(b):
        b = xp.asarray(np.asarray(b), dtype=a.dtype, **({"device": a.device} if hasattr(a, "device") else {}))
    if xp is not np and not _policy.is_foreign(a):
        a = xp.asarray(np.asarray(a), dtype=b.dtype, **({"device": b.device} if hasattr(b, "device") else {}))
    if tuple(a.shape) != tuple(b.shape) or a.ndim not in (1, 2) or a.shape[-1] != 3:
        raise ValueError(
            f"{_F}: a_A and b_B must both have shape (N, 3) or (3,); got {tuple(a.shape)} and {tuple(b.shape)}"
        )
    if a.dtype != b.dtype:
        dt = xp.result_type(a.dtype, b.dtype)
        a, b = xp.astype(a, dt), xp.astype(b, dt)
    if a.ndim == 1:
        a, b = a[None, :], b[None, :]
    n = a.shape[0]
    if n == 0:
        raise ValueError(f"{_F}: no vectors (a_A and b_B have shape (0, 3))")
    w = _weights(xp, weights, n, a)
    fin = xp.all(xp.isfinite(a)) & xp.all(xp.isfinite(b))
    if not _policy.concrete_all(xp, fin):
        raise ValueError(f"{_F}: a_A and b_B must be finite (NaN or inf found)")
    n_inf = xp.sum(xp.astype(xp.isinf(w), xp.int32))
    if not _policy.concrete_all(xp, n_inf <= 1):
        raise ValueError(f"{_F}: weights has more than one infinite weight (at most one primary pair)")
    if return_sensitivity and (n == 1 or not _policy.concrete_all(xp, n_inf == 0)):
        raise ValueError(f"{_F}: the sensitivity matrix is not defined with an infinite weight or one vector pair")
    q, rssd, sens, flags = _solve(xp, a, b, w)
    pri = flags["primary"] | ~flags["inf"]
    det = flags["unique"] | flags["inf"]
    if not _policy.concrete_all(xp, pri):
        raise ValueError(f"{_F}: the primary vector pair has a zero vector (its direction is undefined)")
    if not _policy.concrete_all(xp, det):
        raise ValueError(
            f"{_F}: the rotation is not determined: the weighted vectors are all parallel (the rotation "
            "about them is free) or the set is symmetric under a half turn (σ₂ + sign(det B)·σ₃ ≈ 0)"
        )
    if _policy.is_traced(q):
        ok = fin & (n_inf <= 1) & pri & det & _weights_ok(xp, w)
        q = xp.where(ok, q, xp.full_like(q, float("nan")))
    if xp is np:
        rssd = rssd[()]
    return Alignment(q, rssd, sens if return_sensitivity else None)


def _weights_ok(xp, w):
    return xp.all((w >= 0) & ~xp.isnan(w)) & xp.any(w > 0)


def _weights(xp, weights, n, like):
    """The weights as a float array of ``like``'s library, or the named error."""
    if weights is None:
        return xp.ones(n, dtype=like.dtype, **({"device": like.device} if hasattr(like, "device") and xp is not np else {}))
    if xp is np or not _policy.is_foreign(weights):
        w = np.asarray(weights)
        if w.dtype.kind not in "biuf" or w.dtype.kind == "b":
            raise TypeError(f"{_F}: weights must be real numbers; got dtype {w.dtype}")
        w = w.astype(like.dtype) if xp is np else xp.asarray(
            w, dtype=like.dtype, **({"device": like.device} if hasattr(like, "device") else {})
        )
    else:
        w = weights
        if not (xp.isdtype(w.dtype, "real floating") or xp.isdtype(w.dtype, "integral")):
            raise TypeError(f"{_F}: weights must be real numbers; got dtype {w.dtype}")
        w = xp.astype(w, like.dtype)
    if tuple(w.shape) != (n,):
        raise ValueError(f"{_F}: weights must have shape ({n},), one per vector pair; got {tuple(w.shape)}")
    if not _policy.concrete_all(xp, _weights_ok(xp, w)):
        raise ValueError(f"{_F}: weights must be non-negative, not NaN, and not all zero")
    return w


def _align_dask(a, b, weights, return_sensitivity):
    """Dask: lazily, the whole set in one final task (the NumPy path; its
    errors are raised when the graph is computed)."""
    import dask.array as da

    a = da.asarray(a)
    b = da.asarray(b)
    if a.ndim == 1:
        a, b = a[None, :], b[None, :]
    if a.ndim != 2 or b.shape != a.shape or a.shape[-1] != 3:
        raise ValueError(
            f"{_F}: a_A and b_B must both have shape (N, 3) or (3,); got {tuple(a.shape)} and {tuple(b.shape)}"
        )
    dt = np.result_type(a.dtype, b.dtype, np.float32 if a.dtype == np.float32 else np.float64)
    w = da.ones(a.shape[0], dtype=dt, chunks=a.chunks[0]) if weights is None else da.asarray(weights)

    def finish(a, b, w):
        fit = align_vectors(a, b, w, return_sensitivity)
        parts = [fit.quat, np.reshape(fit.rssd, (1,))]
        if return_sensitivity:
            parts.append(fit.sensitivity.reshape(9))
        return np.concatenate(parts)

    k = 14 if return_sensitivity else 5
    a1, b1, w1 = (x.rechunk(-1) for x in (a, b, w))
    out = da.apply_gufunc(finish, "(n,i),(n,i),(n)->(k)", a1, b1, w1, output_dtypes=dt, output_sizes={"k": k})
    sens = out[5:].reshape(3, 3) if return_sensitivity else None
    return Alignment(out[:4], out[4], sens)
