"""Gradients through the Array API path (``rigidkit._xp``): torch.autograd
and jax.jacrev/jacfwd, float32 and float64, against central finite
differences of the compiled kernels in float64, or against an exact
reference where differences are unusable (inverse pairs, whose composition
has the identity as its Jacobian; the derivative at the identity).  The
points: identities, tiny and huge rotation vectors, θ near π, neighbourhoods
of gimbal lock, the series threshold θ = 1/4 on both sides, and batches with
one degenerate element.  Where a function is not differentiable (the log
map at θ = π, Euler angles at the lock, the origin and the axis of the
coordinate systems) the gradient is finite (the choice is in
docs/conventions.md, "Gradients")."""

from __future__ import annotations

import numpy as np
import pytest

import rigidkit as rk

DTYPES = [np.float64, np.float32]
EPS = {np.float64: float(np.finfo(np.float64).eps), np.float32: float(np.finfo(np.float32).eps)}
# Central differences of the float64 kernels with step h = 2⁻¹⁷: rounding
# about eps·|f|/h ≈ 2⁻³⁵ and truncation h²|f'''|/6 ≈ 2⁻³⁶ for the O(1)
# derivatives here, so 2¹⁹ eps (2⁻³³) bounds the reference's own error.
H = 2.0**-17
FD_TOL = 2.0**19 * EPS[np.float64]
# The autodiff gradient in the dtype: a few roundings per term, and up to
# 4/θ₀ = 16 (θ₀ = 1/4, the series threshold of _xp/_common.py) above the
# series where the regular formulas divide by θ, so 64 eps relative to the
# Jacobian's scale.  Derivatives of sin and cos at a large angle θ are off by
# about eps·θ from the rounding of θ itself: the scale is max(1, |x|).
AD_ULPS = 64


def _backends():
    return [pytest.param(name, marks=pytest.mark.skipif(not _has(name), reason=f"{name} not installed")) for name in ("torch", "jax")]


def _has(name):
    try:
        __import__(name)
    except ImportError:
        return False
    return True


def jacobians(backend, f, x, dtype, forward=False):
    """The Jacobians of f at each element of the batch x (N, n...) (each
    array (N,) + f(x)[0].shape + x[0].shape, float64 NumPy): torch.autograd's,
    or JAX's reverse mode (and forward mode with ``forward``).  The elements are independent, so the
    Jacobian of the sum over the batch holds every element's."""
    x = np.asarray(x, dtype=dtype)
    nout = None

    def total(X):
        nonlocal nout
        out = f(X)
        nout = out.ndim - 1
        return out.sum(0) if out.ndim else out

    if backend == "torch":
        import torch

        xt = torch.asarray(x.copy(), dtype=torch.float64 if dtype == np.float64 else torch.float32)
        Js = [torch.autograd.functional.jacobian(total, xt).detach().numpy()]
    else:
        import jax
        import jax.numpy as jnp

        with jax.enable_x64(dtype == np.float64):
            xj = jnp.asarray(x, dtype=jnp.float64 if dtype == np.float64 else jnp.float32)
            # jit: eager JAX compiles each primitive on its own (seconds per call).
            Js = [np.asarray(jax.jit(jax.jacrev(total))(xj))]
            if forward:  # forward mode too where the series branches are (a compile each: seconds)
                Js.append(np.asarray(jax.jit(jax.jacfwd(total))(xj)))
    # (out..., N, n...) → (N, out..., n...)
    return [np.moveaxis(J.astype(np.float64), nout, 0) for J in Js]


def like(x, a):
    """a (NumPy) as an array of x's backend and dtype: constants in the functions differentiated."""
    from array_api_compat import array_namespace

    return array_namespace(x).asarray(np.asarray(a), dtype=x.dtype)


def fd_jacobian(f, x):
    """Central differences of f (the NumPy path, float64) at each element
    of the batch x, step H: (N,) + out + in."""
    x = np.asarray(x, dtype=np.float64)
    n = x[0].size
    cols = []
    for i in range(n):
        e = np.zeros(n)
        e[i] = H
        e = e.reshape(x.shape[1:])
        cols.append((np.asarray(f(x + e)) - np.asarray(f(x - e))) / (2 * H))
    return np.stack(cols, axis=-1).reshape(np.shape(f(x)) + x.shape[1:])


def check(backend, f, x, dtype, reference, tol=None, scale=None, forward=False):
    """Every Jacobian of f at each element of x finite and within tol of
    ``reference`` (tol: AD_ULPS eps of the dtype, plus the reference's own
    error ``FD_TOL`` when it is a finite difference), relative to the
    element's scale (max(1, |x|) unless given) and to the reference's largest entry."""
    x = np.asarray(x, dtype=dtype)
    n = len(x)
    flat = np.abs(x.reshape(n, -1)).max(axis=1)
    size = np.maximum(1.0, flat) if scale is None else np.broadcast_to(np.asarray(scale, dtype=np.float64), (n,))
    for J in jacobians(backend, f, x, dtype, forward):
        ref = np.broadcast_to(reference, J.shape)
        big = np.maximum(1.0, np.abs(ref).reshape(n, -1).max(axis=1))
        bound = (AD_ULPS * EPS[dtype] if tol is None else tol) * size * big
        err = np.abs(J - ref).reshape(n, -1).max(axis=1)
        bad = ~(err <= bound)  # NaN fails
        assert not bad.any(), f"gradient at {x[bad]} off by {err[bad]} (bound {bound[bad]}):\n{J[bad]}\nreference\n{ref[bad]}"


def check_fd(backend, f, x, dtype, scale=None, forward=False):
    """f's Jacobian against central differences of the float64 kernels at
    x rounded to the dtype (the point itself is exact in float64)."""
    x = np.asarray(x, dtype=dtype)
    ref = fd_jacobian(f, x.astype(np.float64))
    check(backend, f, x, dtype, ref, AD_ULPS * EPS[dtype] + FD_TOL, scale, forward)


RNG = np.random.default_rng(1313)
UNIT = RNG.standard_normal(3)
UNIT /= np.linalg.norm(UNIT)
# |v| across the regimes: zero, tiny (where the issue measured 0.5 relative
# error at 1e-20 and 1e-2 at 1e-14), either side of the series threshold
# 1/4, moderate, near π, beyond π, large; along a generic axis and along z.
NORMS = np.array([0.0, 1e-20, 1e-14, 1e-8, 1e-6, 1e-3, 0.2499, 0.25, 0.2501, 1.0, np.pi - 1e-6, np.pi, 3.5, 10.0, 1e3])
ROTVECS = np.concatenate([NORMS[:, None] * UNIT, NORMS[:, None] * np.array([0.0, 0.0, 1.0])])
# torch for every case; JAX (whose compilations take seconds each) for the
# reproductions of the issue, in test_jax_reproductions.
BACKEND = pytest.mark.parametrize("backend", [b for b in _backends() if b.values[0] == "torch"])
DTYPE = pytest.mark.parametrize("dtype", DTYPES)


# -- the rotation-vector family: finite differences ---------------------------


@BACKEND
@DTYPE
@pytest.mark.parametrize("name", ["matrix_from_rotvec", "quat_from_rotvec", "transform_exp"])
def test_exponentials(backend, dtype, name):
    x = ROTVECS
    if name == "quat_from_rotvec":
        # the canonical quaternion changes sign at θ = π (w = 0): not
        # differentiable there, and differences straddling it are no reference
        x = x[np.abs(np.linalg.norm(x, axis=-1) - np.pi) > 1e-3]
    if name == "transform_exp":
        x = np.concatenate([x, np.broadcast_to([0.3, -1.2, 2.0], x.shape)], axis=-1)
    check_fd(backend, getattr(rk, name), x, dtype, scale=np.maximum(1.0, np.linalg.norm(x[:, :3], axis=-1)), forward=True)


def test_matrix_from_rotvec_zero_torch():
    # The reproduction: at v = 0 the derivative is the small-angle
    # limit, dR = [dv]× (NaN before the series branch); exact in the series.
    torch = pytest.importorskip("torch")
    v = torch.zeros(3, dtype=torch.float64, requires_grad=True)
    J = torch.autograd.functional.jacobian(rk.matrix_from_rotvec, v).numpy()
    expected = np.stack([rk.skew(np.eye(3)[i]) for i in range(3)], axis=-1)
    assert (J == expected).all(), J


@BACKEND
@DTYPE
@pytest.mark.parametrize("name", ["matrix_from_rotvec", "quat_from_rotvec", "transform_exp"])
def test_shared_parameter_with_a_zero_element(backend, dtype, name):
    # One zero rotation vector in a batch must not make the gradient of a
    # parameter that scales every element NaN (it did: 0 · inf in the
    # discarded branch of the zero element).
    V = np.array([[0.3, -0.2, 0.5], [0.0, 0.0, 0.0], [1e-9, 0.0, 0.0], [2.0, 1.0, -1.0]])
    if name == "transform_exp":
        V = np.concatenate([V, np.ones((4, 3))], axis=-1)
    f = getattr(rk, name)
    check_fd(backend, lambda s: f(s[..., None, None] * like(s, V)).sum(1), np.array([0.7]), dtype)


# -- the logarithms: inverse pairs and the identity ----------------------------

LOG_NORMS = np.array([0.0, 1e-20, 1e-14, 1e-8, 1e-3, 0.2499, 0.25, 0.2501, 1.0, 3.0, np.pi - 1e-3])
LOG_ROTVECS = np.concatenate([LOG_NORMS[:, None] * UNIT, LOG_NORMS[:, None] * np.array([0.0, 0.0, 1.0])])


@BACKEND
@DTYPE
@pytest.mark.parametrize("pair", ["matrix", "quat", "pose"])
def test_log_of_exp_is_the_identity(backend, dtype, pair):
    # For θ < π, rotvec_from_matrix(matrix_from_rotvec(v)) = v (and the quat
    # and pose pairs): the Jacobian of the composition is exactly I, which
    # exposes a logarithm whose gradient is 0 at the identity (as it was for
    # rotvec_from_matrix, rotvec_from_quat and transform_log).  Near π the
    # logarithm's derivative grows as 1/(π − θ): the scale.
    x = LOG_ROTVECS
    if pair == "matrix":
        f = lambda v: rk.rotvec_from_matrix(rk.matrix_from_rotvec(v))  # noqa: E731
    elif pair == "quat":
        f = lambda v: rk.rotvec_from_quat(rk.quat_from_rotvec(v))  # noqa: E731
    else:
        f = lambda xi: rk.transform_log(rk.transform_exp(xi))  # noqa: E731
        x = np.concatenate([x, np.broadcast_to([0.3, -1.2, 2.0], x.shape)], axis=-1)
    scale = np.maximum(2.0, 1.0 / (np.pi - np.linalg.norm(LOG_ROTVECS, axis=-1)))
    check(backend, f, x, dtype, np.eye(x.shape[-1]), scale=scale, forward=True)


def _skew_projection():
    """d vee((R − Rᵀ)/2)/dR as an array (3, 3, 3): the derivative of the
    rotation vector at R = I (its skew part)."""
    J = np.zeros((3, 3, 3))
    for k, (i, j) in enumerate([(2, 1), (0, 2), (1, 0)]):
        J[k, i, j], J[k, j, i] = 0.5, -0.5
    return J


@BACKEND
@DTYPE
def test_logarithms_at_the_identity(backend, dtype):
    # Differences are unusable in R (a step leaves the rotations, which the
    # tolerance test rejects), so the analytic derivative: at R = I the
    # rotation vector moves with the skew part of dR (it was exactly 0).
    check(backend, rk.rotvec_from_matrix, np.eye(3)[None], dtype, _skew_projection())
    J = np.zeros((6, 4, 4))
    J[:3, :3, :3] = _skew_projection()
    J[3:, :3, 3] = np.eye(3)  # v = p at the identity rotation
    check(backend, rk.transform_log, np.eye(4)[None], dtype, J)
    # the quaternion (unconstrained): 2 de/w at q = (1, 0, 0, 0)
    Jq = np.zeros((3, 4))
    Jq[:, 1:] = 2.0 * np.eye(3)
    check(backend, rk.rotvec_from_quat, np.array([[1.0, 0.0, 0.0, 0.0]]), dtype, Jq)


QUATS = np.array([
    [1.0, 0.0, 0.0, 0.0],  # identity
    [1.0, 1e-12, -2e-12, 3e-13],  # tiny
    [np.cos(0.125), np.sin(0.125), 0.0, 0.0],  # at the series threshold
    [0.6, -0.3, 0.5, 0.2],
    [2.0, 0.4, -1.0, 0.6],  # not normalised
    [-0.3, 0.4, -0.1, 0.7],  # w < 0
    [1e-3, 0.6, -0.7, 0.3],  # near the half turn
])  # fmt: skip


@BACKEND
@DTYPE
@pytest.mark.parametrize("name", ["rotvec_from_quat", "matrix_from_quat", "quat_normalize", "quat_canonical", "quat_inv", "quat_conj"])
def test_quaternion_functions(backend, dtype, name):
    scale = np.where(QUATS[:, 0] == 1e-3, 1e3, 1.0) if name == "rotvec_from_quat" else None  # 1/w near the half turn
    check_fd(backend, getattr(rk, name), QUATS, dtype, scale)


@BACKEND
@DTYPE
def test_half_turn_gradient_is_finite(backend, dtype):
    # θ = π: the logarithm is not differentiable (±r); the gradient is the
    # derivative of the branch the value takes, finite.
    for f, x in [
        (rk.rotvec_from_matrix, np.diag([1.0, -1.0, -1.0])),
        (rk.rotvec_from_quat, np.array([0.0, 0.0, 1.0, 0.0])),
        (rk.transform_log, np.diag([-1.0, 1.0, -1.0, 1.0])),
    ]:
        for J in jacobians(backend, f, x[None], dtype):
            assert np.isfinite(J).all(), (f.__name__, J)


# -- Euler angles --------------------------------------------------------------

EULER = {
    "ZXZ": [[0.3, 1e-9, -0.4], [0.3, 1e-3, -0.4], [0.3, 1.0, -0.4], [0.3, np.pi - 1e-3, -0.4], [-2.0, 2.5, 3.0]],
    "XYZ": [[0.3, np.pi / 2 - 1e-3, -0.4], [0.3, 0.2, -0.4], [0.3, -np.pi / 2 + 1e-6, 2.0]],
    "zyx": [[-1.0, 0.7, 2.0], [-1.0, -np.pi / 2 + 1e-4, 2.0]],
}
LOCKED = {"ZXZ": [[0.3, 0.0, 0.0], [0.3, np.pi, 0.0]], "XYZ": [[0.3, np.pi / 2, 0.0]], "zyx": [[0.0, -np.pi / 2, 2.0]]}


@BACKEND
@DTYPE
@pytest.mark.parametrize("seq", list(EULER))
def test_euler_angles(backend, dtype, seq):
    # euler_from_X(X_from_euler(a)) = a off the lock: the Jacobian is I,
    # to within eps/sin²β (proper) or eps/cos²β (Tait–Bryan) near the lock.
    a = np.asarray(EULER[seq])
    s = np.abs(np.sin(a[:, 1])) if seq[0].lower() == seq[2].lower() else np.abs(np.cos(a[:, 1]))
    # The angles' derivatives are 1/s, and their rounding errors (about
    # eps/s in the values) move with another 1/s: the gradient is good to
    # about eps/s².
    scale = np.maximum(1.0, 1.0 / s**2)
    check(backend, lambda t: rk.euler_from_matrix(rk.matrix_from_euler(t, seq), seq), a, dtype, np.eye(3), scale=scale)
    check(backend, lambda t: rk.euler_from_quat(rk.quat_from_euler(t, seq), seq), a, dtype, np.eye(3), scale=scale)
    check_fd(backend, lambda t: rk.matrix_from_euler(t, seq), a, dtype)
    check_fd(backend, lambda t: rk.quat_from_euler(t, seq), a, dtype)


@BACKEND
@DTYPE
@pytest.mark.parametrize("seq", list(LOCKED))
def test_euler_at_the_lock(backend, dtype, seq):
    # The reproduction: euler_from_matrix(ZXZ) at β = 0 gave NaN.  At
    # the lock the angles of the locked member are (combination, β, 0): the
    # gradient is its derivative, finite, with no part in the third angle.
    a = np.asarray(LOCKED[seq])
    for f in (lambda t: rk.euler_from_matrix(rk.matrix_from_euler(t, seq), seq), lambda t: rk.euler_from_quat(rk.quat_from_euler(t, seq), seq)):
        for J in jacobians(backend, f, a, dtype):
            assert np.isfinite(J).all(), J
            assert (J[:, 2] == 0).all(), J


# -- coordinates ------------------------------------------------------------------

POINTS = np.array([[0.3, -1.2, 2.0], [1e-9, 2e-9, 1.5], [-0.4, -0.1, -2.0], [3e5, -1e5, 2e5], [-1.0, 1e-3, 0.5]])  # not on the azimuth's cut (y = 0, x < 0)


@BACKEND
@DTYPE
def test_coordinates(backend, dtype):
    rho = np.hypot(POINTS[:, 0], POINTS[:, 1])
    size = np.maximum(1.0, np.abs(POINTS).max(axis=1))
    scale = np.maximum(size, 1.0 / rho)  # the azimuth's derivative is 1/ρ
    regular = rho > 1e-6  # differences of step H need ρ ≫ H
    for fwd, inv in [(rk.spherical_from_cartesian, rk.cartesian_from_spherical), (rk.cylindrical_from_cartesian, rk.cartesian_from_cylindrical)]:
        check(backend, lambda x: inv(fwd(x)), POINTS, dtype, np.eye(3), scale=scale)
        check_fd(backend, fwd, POINTS[regular], dtype, scale[regular])
        check_fd(backend, inv, fwd(POINTS[regular]), dtype, size[regular])  # r ≫ H too


@BACKEND
@DTYPE
def test_coordinates_on_the_axis_and_at_the_origin(backend, dtype):
    # Not differentiable there (ρ = |(x, y)| and the azimuth); the gradient is
    # finite: the radius's and the angles' derivatives in x, y are 0, the
    # height's and (on the axis) r's derivative in z is the exact one.
    p = np.array([[0.0, 0.0, 2.0], [0.0, 0.0, 0.0]])
    for f in (rk.spherical_from_cartesian, rk.cylindrical_from_cartesian):
        for J in jacobians(backend, f, p, dtype):
            assert np.isfinite(J).all(), (f.__name__, J)
            assert (J[..., :2] == 0).all(), (f.__name__, J)
    J = jacobians(backend, rk.spherical_from_cartesian, p[:1], dtype)[0]
    assert J[0, 0, 2] == 1.0, J


# -- the other differentiable functions: generic points ---------------------------

R0 = rk.matrix_from_rotvec([0.3, -0.8, 0.5])
T0 = rk.transform_exp([0.3, -0.8, 0.5, 1.0, 2.0, -0.5])
OTHERS = {
    "matrix_from_axis_angle": (lambda a: rk.matrix_from_axis_angle(a[..., 0], a[..., 1:]), [[0.7, 1.0, 2.0, -0.5], [0.0, 1.0, 2.0, -0.5], [3.0, 0.0, 0.0, 1.0]]),
    "quat_from_axis_angle": (lambda a: rk.quat_from_axis_angle(a[..., 0], a[..., 1:]), [[0.7, 1.0, 2.0, -0.5], [0.0, 1.0, 2.0, -0.5]]),
    "axis_angle_apply": (lambda a: rk.axis_angle_apply(a[..., 0], a[..., 1:4], a[..., 4:]), [[0.7, 1.0, 2.0, -0.5, 0.3, 0.1, -2.0], [3.0, 1.0, 2.0, -0.5, 0.3, 0.1, -2.0]]),
    "axis_angle_from_quat": (lambda q: rk.axis_angle_from_quat(q)[0], [[0.6, -0.3, 0.5, 0.2], [0.99, 0.1, 0.0, 0.0]]),
    "quat_apply": (lambda a: rk.quat_apply(a[..., :4], a[..., 4:]), [[0.6, -0.3, 0.5, 0.2, 1.0, -2.0, 0.5], [1.0, 0.0, 0.0, 0.0, 1.0, -2.0, 0.5]]),
    "quat_mul": (lambda a: rk.quat_mul(a[..., :4], a[..., 4:]), [[0.6, -0.3, 0.5, 0.2, 0.1, 0.9, -0.2, 0.3], [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0]]),
    "slerp": (lambda a: rk.slerp(a[..., :4], a[..., 4:8], a[..., 8]), [[0.6, -0.3, 0.5, 0.2, 0.1, 0.9, -0.2, 0.3, 0.3], [0.6, -0.3, 0.5, 0.2, -0.6, 0.3, -0.5, -0.25, 0.7]]),
    "matrix_apply": (lambda v: rk.matrix_apply(like(v, R0), v), [[1.0, -2.0, 0.5]]),
    "transform_apply": (lambda p: rk.transform_apply(like(p, T0), p), [[1.0, -2.0, 0.5]]),
    "skew": (rk.skew, [[1.0, -2.0, 0.5]]),
    "vee": (lambda a: rk.vee(rk.skew(a)), [[1.0, -2.0, 0.5]]),
    "rotx": (lambda a: rk.rotx(a[..., 0]), [[0.7], [0.0]]),
}


@BACKEND
@DTYPE
@pytest.mark.parametrize("name", list(OTHERS))
def test_other_functions(backend, dtype, name):
    f, x = OTHERS[name]
    check_fd(backend, f, np.asarray(x, dtype=np.float64), dtype)


JAX_CASES = {
    "matrix_from_rotvec": (rk.matrix_from_rotvec, ROTVECS[[0, 1, 2, 4, 7, 8, 9, 13]]),
    "quat_from_rotvec": (rk.quat_from_rotvec, ROTVECS[[0, 1, 2, 4, 7, 8, 9, 13]]),
    "transform_exp": (rk.transform_exp, np.concatenate([ROTVECS[[0, 2, 8, 9]], np.ones((4, 3))], axis=-1)),
    "rotvec_from_quat": (rk.rotvec_from_quat, QUATS[:4]),
}


@pytest.mark.skipif(not _has("jax"), reason="jax not installed")
@DTYPE
@pytest.mark.parametrize("name", list(JAX_CASES))
def test_jax_reproductions(dtype, name):
    # The defects through jax.jacrev and jax.jacfwd: NaN at 0, the
    # loss of accuracy at small |v|, 0 at the identity.
    f, x = JAX_CASES[name]
    check_fd("jax", f, x, dtype, forward=True)


@pytest.mark.skipif(not _has("jax"), reason="jax not installed")
@DTYPE
def test_jax_logarithms_and_lock(dtype):
    check("jax", rk.rotvec_from_matrix, np.eye(3)[None], dtype, _skew_projection())
    J = jacobians("jax", lambda R: rk.euler_from_matrix(R, "ZXZ"), rk.rotz(0.7)[None], dtype)[0]
    assert np.isfinite(J).all(), J
