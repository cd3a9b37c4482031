"""align_vectors (issue 14, item 1): Wahba's problem against a 50-digit
mpmath oracle computed from the same float inputs, in every regime
(general sets, nearly parallel sets, exact solutions, one pair, an infinite
weight with a nearly antiparallel primary), scipy's special cases and
results, the errors, the backends (torch, JAX under jit, array_api_strict,
Dask) and the gradients."""

from __future__ import annotations

import mpmath as mp
import numpy as np
import pytest

import rigidkit as rk

EPS = np.finfo(np.float64).eps
mp.mp.dps = 50

# --------------------------------------------------------------------------
# The oracle.
# --------------------------------------------------------------------------


def _mpv(v):
    return [mp.mpf(float(x)) for x in v]


def _quat_of_matrix_mp(R):
    """Canonical quaternion of the exact rotation matrix R (mpmath)."""
    t = R[0][0] + R[1][1] + R[2][2]
    cands = [
        [1 + t, R[2][1] - R[1][2], R[0][2] - R[2][0], R[1][0] - R[0][1]],
        [R[2][1] - R[1][2], 1 + 2 * R[0][0] - t, R[0][1] + R[1][0], R[0][2] + R[2][0]],
        [R[0][2] - R[2][0], R[0][1] + R[1][0], 1 + 2 * R[1][1] - t, R[1][2] + R[2][1]],
        [R[1][0] - R[0][1], R[0][2] + R[2][0], R[1][2] + R[2][1], 1 + 2 * R[2][2] - t],
    ]
    q = max(cands, key=lambda c: sum(x * x for x in c))
    n = mp.sqrt(sum(x * x for x in q))
    q = [x / n for x in q]
    return q if q[0] > 0 else [-x for x in q]


def oracle_svd(a, b, w):
    """(quaternion, σ₁/(σ₂ + sign·σ₃)) of Kabsch's solution in 50 digits."""
    B = mp.matrix(3, 3)
    for ai, bi, wi in zip(a, b, w):
        ai, bi, wi = _mpv(ai), _mpv(bi), mp.mpf(float(wi))
        for j in range(3):
            for k in range(3):
                B[j, k] += wi * ai[j] * bi[k]
    U, S, V = mp.svd_r(B)
    d = mp.sign(mp.det(U * V))
    D = mp.diag([1, 1, d])
    R = U * D * V
    q = _quat_of_matrix_mp([[R[i, j] for j in range(3)] for i in range(3)])
    return q, S[0] / (S[1] + d * S[2])


def angle_err_eps(q, ref):
    """The angle between q and the unit ref (either sign), in eps: 2 asin of
    the vector part of ref⁻¹·q over |q| (accurate near 0, unlike acos)."""
    q = _mpv(q)
    rw, rv, qw, qv = ref[0], ref[1:], q[0], q[1:]
    c = [rv[1] * qv[2] - rv[2] * qv[1], rv[2] * qv[0] - rv[0] * qv[2], rv[0] * qv[1] - rv[1] * qv[0]]
    v = [rw * qv[i] - qw * rv[i] - c[i] for i in range(3)]
    n = mp.sqrt(sum(x * x for x in q))
    s = min(mp.mpf(1), mp.sqrt(sum(x * x for x in v)) / n)
    ang = 2 * mp.asin(s)
    return float(ang / EPS)  # q and −q are the same rotation: asin of |v| covers both


def _random_sets(rng, n_samples, n_vec, spread):
    """Sets of n_vec vectors within ``spread`` of one direction (nearly
    parallel for a small spread), their images under a random rotation with
    noise of the same size, and random weights."""
    base = rng.normal(size=(n_samples, 1, 3))
    b = base + spread * rng.normal(size=(n_samples, n_vec, 3)) * np.linalg.norm(base, axis=-1, keepdims=True)
    q = rng.normal(size=(n_samples, 4))
    a = rk.quat_apply(q[:, None, :], b) + spread * 1e-3 * rng.normal(size=b.shape)
    w = rng.uniform(0.1, 2.0, size=(n_samples, n_vec))
    return a, b, w


# The budget: the computed B is exact for inputs within a few eps (backward
# stable), and the polar factor of B moves by at most 2‖δB‖/(σ₂ + sign·σ₃)
# (R.-C. Li, SIAM J. Matrix Anal. Appl. 16, 1995): so the error is bounded
# by a small multiple of eps times σ₁/(σ₂ + sign·σ₃), the problem's
# condition number; 16 covers the sum of N products, the SVD's own backward
# error and the quaternion's extraction.
ALIGN_ULPS = 16


@pytest.mark.parametrize(
    "spread, n_samples",
    [(1.0, 2000), (1e-3, 2000), (1e-5, 2000)],
    ids=["general", "parallel-1e-3", "parallel-1e-5"],
)
def test_svd_path_against_the_oracle(spread, n_samples):
    rng = np.random.default_rng(int(-np.log10(spread)) + 1400)
    a, b, w = _random_sets(rng, n_samples, 3, spread)
    worst = 0.0
    for i in range(n_samples):
        got = rk.align_vectors(a[i], b[i], w[i]).quat
        ref, cond = oracle_svd(a[i], b[i], w[i])
        ratio = angle_err_eps(got, ref) / float(cond)
        worst = max(worst, ratio)
    assert worst <= ALIGN_ULPS, worst


def test_parallel_to_rounding_is_reported():
    # vectors 1e-9 apart: σ₂, σ₃ are their spread squared, 1e-18 of σ₁, far
    # below B's rounding: no rotation about the common direction can be
    # told from another, and the error says so (scipy warns, returns one)
    rng = np.random.default_rng(1407)
    a, b, w = _random_sets(rng, 20, 3, 1e-9)
    for i in range(20):
        with pytest.raises(ValueError, match="align_vectors: the rotation is not determined"):
            rk.align_vectors(a[i], b[i], w[i])


def test_exact_solutions_within_a_few_eps():
    # b_i = R a_i rounded: well-conditioned sets (random directions) give the
    # rotation to within a few eps of the oracle of the same float inputs,
    # and to within a few eps of R itself (the rounding of a is 0.5 eps).
    rng = np.random.default_rng(1401)
    for _ in range(2000):
        q = rk.quat_canonical(rng.normal(size=4))
        b = rng.normal(size=(4, 3))
        a = rk.quat_apply(q, b)
        fit = rk.align_vectors(a, b)
        ref, cond = oracle_svd(a, b, np.ones(4))
        assert angle_err_eps(fit.quat, ref) <= ALIGN_ULPS * float(cond)
        assert angle_err_eps(fit.quat, _mpv(q)) <= ALIGN_ULPS * float(cond)
        # the rssd from the residuals, not from Σw(|a|²+|b|²) − 2Σσ (which
        # cancels to √eps): a few eps of the vectors' size.
        assert fit.rssd <= ALIGN_ULPS * EPS * np.abs(b).max() * 4


def oracle_primary(a, b, w):
    """scipy's infinite-weight solution in 50 digits: the minimal rotation
    of b₀ onto a₀, then the best rotation about a₀ for the other pairs."""
    ap, bp = _mpv(a[0]), _mpv(b[0])
    na, nb = mp.sqrt(sum(x * x for x in ap)), mp.sqrt(sum(x * x for x in bp))
    ap, bp = [x / na for x in ap], [x / nb for x in bp]
    cr = [bp[1] * ap[2] - bp[2] * ap[1], bp[2] * ap[0] - bp[0] * ap[2], bp[0] * ap[1] - bp[1] * ap[0]]
    q = [1 + sum(x * y for x, y in zip(ap, bp)), *cr]
    n = mp.sqrt(sum(x * x for x in q))
    q = [x / n for x in q]
    R = _mat_mp(q)
    s = c = mp.mpf(0)
    for ai, bi, wi in zip(a[1:], b[1:], w[1:]):
        ai, bi = _mpv(ai), _mpv(bi)
        ci = [sum(R[j][k] * bi[k] for k in range(3)) for j in range(3)]
        x = [ci[1] * ai[2] - ci[2] * ai[1], ci[2] * ai[0] - ci[0] * ai[2], ci[0] * ai[1] - ci[1] * ai[0]]
        s += mp.mpf(float(wi)) * sum(u * v for u, v in zip(x, ap))
        c += mp.mpf(float(wi)) * (
            sum(u * v for u, v in zip(ci, ai)) - sum(u * v for u, v in zip(ci, ap)) * sum(u * v for u, v in zip(ai, ap))
        )
    phi = mp.atan2(s, c)
    qs = [mp.cos(phi / 2), *(mp.sin(phi / 2) * x for x in ap)]
    w0, x0, y0, z0 = qs
    w1, x1, y1, z1 = q
    out = [
        w0 * w1 - x0 * x1 - y0 * y1 - z0 * z1,
        w0 * x1 + x0 * w1 + y0 * z1 - z0 * y1,
        w0 * y1 - x0 * z1 + y0 * w1 + z0 * x1,
        w0 * z1 + x0 * y1 - y0 * x1 + z0 * w1,
    ]
    out = out if out[0] > 0 else [-x for x in out]
    # condition: the minimal rotation's axis is b×a/|b×a|, known to eps/sin θ,
    # and phi to eps Σwᵢ|aᵢ||bᵢ| over the length of its (sin, cos) sums
    sin_t = mp.sqrt(sum(x * x for x in cr))
    size = sum(mp.mpf(float(wi)) * mp.norm(_mpv(ai)) * mp.norm(_mpv(bi)) for ai, bi, wi in zip(a[1:], b[1:], w[1:]))
    return out, 1 + 1 / max(sin_t, mp.mpf(1e-300)) + size / mp.sqrt(s * s + c * c)


def _mat_mp(q):
    w, x, y, z = q
    return [
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ]


@pytest.mark.parametrize("regime", ["general", "near-antiparallel", "near-parallel"])
def test_infinite_weight_against_the_oracle(regime):
    rng = np.random.default_rng({"general": 1402, "near-antiparallel": 1403, "near-parallel": 1404}[regime])
    worst = 0.0
    for k in range(2000):
        a, b = rng.normal(size=(3, 3)), rng.normal(size=(3, 3))
        if regime != "general":
            delta = 10.0 ** -rng.uniform(1, 12) * rng.normal(size=3)
            b[0] = (-1 if regime == "near-antiparallel" else 1) * a[0] * rng.uniform(0.5, 2) + delta
        w = np.array([np.inf, *rng.uniform(0.1, 2, 2)])
        fit = rk.align_vectors(a, b, w)
        ref, cond = oracle_primary(a, b, w)
        worst = max(worst, angle_err_eps(fit.quat, ref) / float(cond))
        # the primary pair aligned exactly (to rounding of the unit vectors)
        ua = a[0] / np.linalg.norm(a[0])
        ub = rk.quat_apply(fit.quat, b[0] / np.linalg.norm(b[0]))
        assert np.linalg.norm(ua - ub) <= ALIGN_ULPS * EPS * float(cond)
    assert worst <= ALIGN_ULPS, worst


# --------------------------------------------------------------------------
# scipy's semantics.
# --------------------------------------------------------------------------


def test_one_pair_is_the_minimal_rotation():
    fit = rk.align_vectors([0.0, 1.0, 0.0], [2.0, 0.0, 0.0])
    assert np.allclose(fit.quat, [np.sqrt(0.5), 0, 0, np.sqrt(0.5)], rtol=0, atol=4 * EPS)
    # rssd from the residual: |a − R b| = |(0,1,0) − (0,2,0)| = 1 (weight 1)
    assert abs(fit.rssd - 1.0) <= 4 * EPS
    assert fit.sensitivity is None
    # exactly antiparallel: half a turn about scipy's axis ⟂ a
    q = rk.align_vectors([1.0, 2.0, 3.0], [-1.0, -2.0, -3.0]).quat
    assert abs(q[0]) <= 4 * EPS and abs(np.dot(q[1:], [1, 2, 3])) <= 16 * EPS
    assert np.allclose(rk.quat_apply(q, [-1.0, -2.0, -3.0]), [1, 2, 3], rtol=0, atol=16 * EPS)


def test_secondaries_parallel_to_the_primary_give_the_minimal_rotation():
    # scipy's test_align_vectors_parallel: the secondary says nothing about
    # the rotation about the primary (x): the minimal rotation y → x.
    a = [[1.0, 0, 0], [0, 1.0, 0]]
    b = [[0, 1.0, 0], [0, 1.0, 0]]
    fit = rk.align_vectors(a, b, [np.inf, 1.0])
    want = np.array([[0, 1, 0], [-1, 0, 0], [0, 0, 1.0]])
    assert np.allclose(rk.matrix_from_quat(fit.quat), want, rtol=0, atol=4 * EPS)


def test_matches_scipy():
    Rot = pytest.importorskip("scipy.spatial.transform").Rotation
    rng = np.random.default_rng(1405)
    for n, inf in [(2, False), (5, False), (2, True), (4, True), (1, False)]:
        a, b, w = rng.normal(size=(n, 3)), rng.normal(size=(n, 3)), rng.uniform(0.5, 2, n)
        if inf:
            w[1] = np.inf
        sens = n > 1 and not inf
        want = Rot.align_vectors(a, b, w, return_sensitivity=sens)
        got = rk.align_vectors(a, b, w, return_sensitivity=sens)
        # scipy's rssd is √(Σw(|a|²+|b|²) − 2Σσ): it loses √eps of the
        # total to cancellation, hence its tolerance (ours is from residuals)
        assert np.allclose(got.quat, rk.quat_canonical(np.roll(want[0].as_quat(), 1)), rtol=0, atol=64 * EPS)
        assert np.isclose(got.rssd, want[1], rtol=1e-6, atol=0)
        if sens:
            assert np.allclose(got.sensitivity, want[2], rtol=1e3 * EPS, atol=0)


@pytest.mark.parametrize(
    "args, kw, match",
    [
        (([[0.0, 0, 0]], [[1.0, 0, 0]]), {}, "primary vector pair has a zero vector"),
        (([[1.0, 0, 0], [2.0, 0, 0]], [[0, 1.0, 0], [0, 3.0, 0]]), {}, "not determined"),
        (([[np.nan, 0, 0], [0, 1.0, 0]], np.eye(3)[:2]), {}, "must be finite"),
        ((np.eye(3), np.eye(3)), {"weights": [1.0, -1.0, 1.0]}, "non-negative"),
        ((np.eye(3), np.eye(3)), {"weights": [0.0, 0.0, 0.0]}, "not all zero"),
        ((np.eye(3), np.eye(3)), {"weights": [1.0, np.nan, 1.0]}, "not NaN"),
        ((np.eye(3), np.eye(3)), {"weights": [1.0, 1.0]}, r"shape \(3,\)"),
        ((np.eye(3), np.eye(3)), {"weights": [np.inf, np.inf, 1.0]}, "more than one infinite"),
        ((np.eye(3), np.eye(3)), {"weights": [np.inf, 1.0, 1.0], "return_sensitivity": True}, "sensitivity"),
        (([1.0, 0, 0], [1.0, 0, 0]), {"return_sensitivity": True}, "sensitivity"),
        ((np.eye(3), np.eye(3)[:2]), {}, "must both have shape"),
        ((np.zeros((0, 3)), np.zeros((0, 3))), {}, "no vectors"),
        ((np.eye(3, 4), np.eye(3, 4)), {}, "must both have shape"),
    ],
)
def test_errors(args, kw, match):
    with pytest.raises(ValueError, match="align_vectors: .*" + match):
        rk.align_vectors(*args, **kw)


def test_weights_type_error():
    with pytest.raises(TypeError, match="align_vectors: weights must be real"):
        rk.align_vectors(np.eye(3), np.eye(3), np.array(["a", "b", "c"]))


def test_zero_vector_in_the_set_is_allowed():
    b = np.array([[1.0, 0, 0], [0, 1.0, 0], [0, 0, 0]])
    q = rk.quat_from_axis_angle(0.4, [1.0, 2.0, 3.0])
    fit = rk.align_vectors(rk.quat_apply(q, b), b)
    assert angle_err_eps(fit.quat, _mpv(rk.quat_canonical(q))) <= ALIGN_ULPS


# --------------------------------------------------------------------------
# Backends and gradients.
# --------------------------------------------------------------------------

_RNG = np.random.default_rng(1406)
A3, B3, W3 = _RNG.normal(size=(4, 3)), _RNG.normal(size=(4, 3)), _RNG.uniform(0.5, 2, 4)
WINF = np.array([1.0, np.inf, 0.5, 2.0])


@pytest.mark.parametrize("weights", [W3, WINF], ids=["finite", "infinite"])
@pytest.mark.parametrize("backend", ["torch", "jax", "jax-jit", "array_api_strict"])
def test_backends_agree_with_numpy(backend, weights):
    want = rk.align_vectors(A3, B3, weights)
    name = backend.partition("-")[0]
    pytest.importorskip(name)
    if name == "torch":
        import torch

        conv = lambda x: torch.asarray(x)  # noqa: E731
        run = rk.align_vectors
    elif name == "jax":
        import jax

        jax.config.update("jax_enable_x64", True)
        conv = lambda x: jax.numpy.asarray(x)  # noqa: E731
        run = jax.jit(lambda a, b, w: tuple(rk.align_vectors(a, b, w))[:2]) if backend == "jax-jit" else rk.align_vectors
    else:
        import array_api_strict as xps

        conv = lambda x: xps.asarray(x)  # noqa: E731
        run = rk.align_vectors
    got = run(conv(A3), conv(B3), conv(weights))
    # the same algorithm on another LAPACK: the condition number of this
    # well-conditioned set (< 10) times the oracle budget
    assert np.allclose(np.asarray(got[0]), want.quat, rtol=0, atol=10 * ALIGN_ULPS * EPS)
    assert np.isclose(float(got[1]), float(want.rssd), rtol=10 * ALIGN_ULPS * EPS, atol=0)


def test_jit_gives_nan_for_what_would_raise():
    jax = pytest.importorskip("jax")
    jax.config.update("jax_enable_x64", True)
    f = jax.jit(lambda a, b: rk.align_vectors(a, b).quat)
    parallel = jax.numpy.asarray([[1.0, 0, 0], [2.0, 0, 0]])
    assert np.isnan(np.asarray(f(parallel, parallel))).all()


def test_dask_is_lazy_and_equal():
    da = pytest.importorskip("dask.array")
    out = rk.align_vectors(da.from_array(A3, chunks=2), da.from_array(B3, chunks=2), W3, return_sensitivity=True)
    want = rk.align_vectors(A3, B3, W3, return_sensitivity=True)
    assert np.array_equal(out.quat.compute(), want.quat)
    assert np.array_equal(out.sensitivity.compute(), want.sensitivity)
    bad = rk.align_vectors(da.from_array(np.ones((2, 3)), chunks=1), da.from_array(np.ones((2, 3)), chunks=1))
    with pytest.raises(ValueError, match="align_vectors: the rotation is not determined"):
        bad.quat.compute()


def _loss_np(x, weights):
    a, b = x[:12].reshape(4, 3), x[12:].reshape(4, 3)
    fit = rk.align_vectors(a, b, weights)
    return np.dot(fit.quat, [0.3, -0.2, 0.5, 0.7]) + fit.rssd


@pytest.mark.parametrize("weights", [W3, WINF], ids=["finite", "infinite"])
@pytest.mark.parametrize("backend", ["torch", "jax"])
def test_gradients_match_finite_differences(backend, weights):
    x0 = np.concatenate([A3.ravel(), B3.ravel()])
    h = 1e-6  # central differences: error h² ≈ 1e-12 plus eps/h ≈ 2e-10
    fd = np.array([(_loss_np(x0 + h * e, weights) - _loss_np(x0 - h * e, weights)) / (2 * h) for e in np.eye(24)])
    pytest.importorskip(backend)
    if backend == "torch":
        import torch

        x = torch.asarray(x0.copy(), requires_grad=True)
        fit = rk.align_vectors(x[:12].reshape(4, 3), x[12:].reshape(4, 3), torch.asarray(weights))
        (fit.quat @ torch.asarray([0.3, -0.2, 0.5, 0.7], dtype=torch.float64) + fit.rssd).backward()
        g = x.grad.numpy()
    else:
        import jax

        jax.config.update("jax_enable_x64", True)
        jnp = jax.numpy

        def loss(x):
            fit = rk.align_vectors(x[:12].reshape(4, 3), x[12:].reshape(4, 3), jnp.asarray(weights))
            return fit.quat @ jnp.asarray([0.3, -0.2, 0.5, 0.7]) + fit.rssd

        g = np.asarray(jax.jit(jax.grad(loss))(jnp.asarray(x0)))
    assert np.isfinite(g).all()
    assert np.allclose(g, fd, rtol=0, atol=1e-8), np.abs(g - fd).max()
