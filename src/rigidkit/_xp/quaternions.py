"""Unit quaternions (w, x, y, z) on the Array API: the same functions and
the same maths as ``_kernels/quat.hpp``.  Branches of the kernels become
``where`` selections; operands of the branches not taken are kept finite so
that NumPy raises no warnings."""

from __future__ import annotations

from ._common import all_finite, common, nan_where, normalize, scaled_norm2

def canonicalize(xp, q):
    w, x, y, z = (q[..., i] for i in range(4))
    flip = xp.where(
        w != 0, w < 0, xp.where(x != 0, x < 0, xp.where(y != 0, y < 0, z < 0))
    )
    q = xp.where(flip[..., None], 0.0 - q, q)  # 0 − x, not −x: zeros stay +0
    return xp.concat([q[..., :1] + 0.0, q[..., 1:]], axis=-1)


def _components(q):
    return tuple(q[..., i] for i in range(q.shape[-1]))


def matrix_from_quat(q):
    xp, (q,) = common(q)
    ok = all_finite(xp, q, 1)
    q = xp.where(ok[..., None], q, xp.ones_like(q))
    qs, n2, _ = scaled_norm2(xp, q)
    ok = ok & (n2 > 0)
    n = xp.where(n2 > 0, n2, xp.ones_like(n2))
    h = 0.5 * n
    w, x, y, z = _components(qs)
    # Each entry its numerator divided once by |q|² or |q|²/2, as the kernel
    # (quat.hpp): exact for the quaternions of multiples of 90°.
    wx, wy, wz = w * x, w * y, w * z
    xy, xz, yz = x * y, x * z, y * z
    ww, xx, yy, zz = w * w, x * x, y * y, z * z
    d0 = ((ww + xx) - (yy + zz)) / n
    d1 = ((ww + yy) - (xx + zz)) / n
    d2 = ((ww + zz) - (xx + yy)) / n
    rows = [d0, (xy - wz) / h, (xz + wy) / h, (xy + wz) / h, d1, (yz - wx) / h, (xz - wy) / h, (yz + wx) / h, d2]
    R = xp.stack([xp.stack(rows[3 * i : 3 * i + 3], axis=-1) for i in range(3)], axis=-2)
    return nan_where(xp, ok, R, 2)


def quat_from_matrix(R, tol):
    from .matrices import is_rotation

    xp, (R,) = common(R)
    ok = is_rotation(R, tol)
    R = xp.where(ok[..., None, None], R, xp.eye(3, dtype=R.dtype))
    r00, r01, r02 = R[..., 0, 0], R[..., 0, 1], R[..., 0, 2]
    r10, r11, r12 = R[..., 1, 0], R[..., 1, 1], R[..., 1, 2]
    r20, r21, r22 = R[..., 2, 0], R[..., 2, 1], R[..., 2, 2]
    t = r00 + r11 + r22
    use_w = (t >= r00) & (t >= r11) & (t >= r22)
    use_x = ~use_w & (r00 >= r11) & (r00 >= r22)
    use_y = ~use_w & ~use_x & (r11 >= r22)
    # The pivot of the chosen branch (as in quat.hpp); ≥ 1 for a rotation.
    arg = xp.where(
        use_w,
        1.0 + t,
        xp.where(use_x, ((1.0 + r00) - r11) - r22, xp.where(use_y, ((1.0 + r11) - r00) - r22, ((1.0 + r22) - r00) - r11)),
    )
    r = xp.sqrt(xp.maximum(arg, xp.ones_like(arg)))
    f = 0.5 / r
    h = 0.5 * r
    dw = (r21 - r12) * f, (r02 - r20) * f, (r10 - r01) * f  # w-branch x, y, z; also w of x, y, z branches
    sxy, sxz, syz = (r01 + r10) * f, (r02 + r20) * f, (r12 + r21) * f
    qw = xp.stack([h, dw[0], dw[1], dw[2]], axis=-1)
    qx = xp.stack([dw[0], h, sxy, sxz], axis=-1)
    qy = xp.stack([dw[1], sxy, h, syz], axis=-1)
    qz = xp.stack([dw[2], sxz, syz, h], axis=-1)
    q = xp.where(use_w[..., None], qw, xp.where(use_x[..., None], qx, xp.where(use_y[..., None], qy, qz)))
    q = q / xp.sqrt(xp.sum(q * q, axis=-1))[..., None]
    return nan_where(xp, ok, canonicalize(xp, q), 1)


def hamilton(xp, p, q):
    pw, px, py, pz = _components(p)
    qw, qx, qy, qz = _components(q)
    return xp.stack(
        [
            pw * qw - px * qx - py * qy - pz * qz,
            # In pairs, as the kernel (quat.hpp, hamilton): the terms that
            # cancel for q* ⊗ q cancel exactly.
            (pw * qx + px * qw) + (py * qz - pz * qy),
            (pw * qy + py * qw) + (pz * qx - px * qz),
            (pw * qz + pz * qw) + (px * qy - py * qx),
        ],
        axis=-1,
    )


def quat_mul(p, q):
    xp, (p, q) = common(p, q)
    ok = all_finite(xp, p, 1) & all_finite(xp, q, 1)
    p = xp.where(all_finite(xp, p, 1)[..., None], p, xp.ones_like(p))
    q = xp.where(all_finite(xp, q, 1)[..., None], q, xp.ones_like(q))
    ps, pn, _ = scaled_norm2(xp, p)
    qs, qn, _ = scaled_norm2(xp, q)
    r, rok = normalize(xp, hamilton(xp, ps, qs))
    return nan_where(xp, ok & (pn > 0) & (qn > 0) & rok, r, 1)


def quat_conj(q):
    xp, (q,) = common(q)
    ok = all_finite(xp, q, 1) & xp.any(q != 0, axis=-1)
    c = xp.concat([q[..., :1], -q[..., 1:]], axis=-1)
    return nan_where(xp, ok, c, 1)


def quat_inv(q):
    xp, (q,) = common(q)
    ok = all_finite(xp, q, 1)
    q = xp.where(ok[..., None], q, xp.ones_like(q))
    qs, n2, scale = scaled_norm2(xp, q)
    ok = ok & (n2 > 0)
    f = 1.0 / (xp.where(n2 > 0, n2, xp.ones_like(n2)) * scale)
    c = xp.concat([qs[..., :1], -qs[..., 1:]], axis=-1) * f[..., None]
    return nan_where(xp, ok & all_finite(xp, c, 1), c, 1)


def quat_normalize(q):
    xp, (q,) = common(q)
    ok = all_finite(xp, q, 1)
    u, nz = normalize(xp, xp.where(ok[..., None], q, xp.ones_like(q)))
    return nan_where(xp, ok & nz, u, 1)


def quat_from_xyzw(q):
    xp, (q,) = common(q)
    return quat_normalize(xp.concat([q[..., 3:], q[..., :3]], axis=-1))


def quat_to_xyzw(q):
    xp, (q,) = common(q)
    ok = all_finite(xp, q, 1) & xp.any(q != 0, axis=-1)
    return nan_where(xp, ok, xp.concat([q[..., 1:], q[..., :1]], axis=-1), 1)


def quat_canonical(q):
    xp, (q,) = common(q)
    ok = all_finite(xp, q, 1)
    u, nz = normalize(xp, xp.where(ok[..., None], q, xp.ones_like(q)))
    return nan_where(xp, ok & nz, canonicalize(xp, u), 1)


def quat_apply(q, v):
    """R(q/|q|) v through the matrix, as quat_apply in quat.hpp (1.75 eps of
    |v| against 4.3 for v + η t + ε × t)."""
    xp, (q, v) = common(q, v)
    okv = all_finite(xp, v, 1)
    R = matrix_from_quat(q)  # NaN where q is invalid
    v = xp.where(okv[..., None], v, xp.zeros_like(v))
    v0, v1, v2 = v[..., 0], v[..., 1], v[..., 2]
    out = xp.stack([R[..., i, 0] * v0 + R[..., i, 1] * v1 + R[..., i, 2] * v2 for i in range(3)], axis=-1)
    return nan_where(xp, okv, out, 1)


def quat_from_axis_angle(angle, axis):
    return _quat_from_axis_angle(angle, axis, False)


def quat_from_axis_angle_deg(angle, axis):
    return _quat_from_axis_angle(angle, axis, True)


def half_sincos(xp, angle, degrees):
    """(sin θ/2, cos θ/2), θ in radians or degrees (sincos_deg: exact at 180°)."""
    from .matrices import sincos_deg

    h = 0.5 * angle
    return sincos_deg(xp, h) if degrees else (xp.sin(h), xp.cos(h))


def _quat_from_axis_angle(angle, axis, degrees):
    xp, (angle, axis) = common(angle, axis)
    # The batch shapes broadcast first (a 0-d angle with axes (2, 3)), as the
    # gufunc's do: the concat below needs equal ranks.
    angle, a0 = xp.broadcast_arrays(angle, axis[..., 0])
    axis = xp.broadcast_to(axis, (*a0.shape, 3))
    ok = xp.isfinite(angle) & all_finite(xp, axis, 1)
    r, nz = normalize(xp, xp.where(all_finite(xp, axis, 1)[..., None], axis, xp.ones_like(axis)))
    angle = xp.where(xp.isfinite(angle), angle, xp.zeros_like(angle))
    s, c = half_sincos(xp, angle, degrees)
    q = xp.concat([c[..., None], s[..., None] * r], axis=-1)
    q = canonicalize(xp, q)
    identity = xp.zeros_like(q) + xp.asarray([1.0, 0.0, 0.0, 0.0], dtype=q.dtype)
    q = xp.where(nz[..., None], q, identity)
    return nan_where(xp, ok & (nz | (angle == 0)), q, 1)


def slerp(p, q, t):
    """Spherical linear interpolation, as quat_slerp in quat.hpp."""
    xp, (p, q, t) = common(p, q, t)
    ok = all_finite(xp, p, 1) & all_finite(xp, q, 1) & xp.isfinite(t)
    p = xp.where(all_finite(xp, p, 1)[..., None], p, xp.ones_like(p))
    q = xp.where(all_finite(xp, q, 1)[..., None], q, xp.ones_like(q))
    t = xp.where(xp.isfinite(t), t, xp.zeros_like(t))
    p, okp = normalize(xp, p)
    q, okq = normalize(xp, q)
    ok = ok & okp & okq
    d = xp.sum(p * q, axis=-1)
    q = xp.where((d < 0)[..., None], 0.0 - q, q)
    pc = xp.concat([p[..., :1], -p[..., 1:]], axis=-1)
    r = hamilton(xp, pc, q)
    e, n2, scale = scaled_norm2(xp, r[..., 1:])
    nonzero = n2 > 0
    s = xp.sqrt(xp.where(nonzero, n2, xp.ones_like(n2))) * scale
    phi = xp.atan2(s, r[..., 0])
    f = xp.where(nonzero, xp.sin(t * phi) / s, xp.zeros_like(s))
    c = xp.where(nonzero, xp.cos(t * phi), xp.ones_like(s))
    rt = xp.concat([c[..., None], f[..., None] * r[..., 1:]], axis=-1)
    out, nz = normalize(xp, hamilton(xp, p, rt))
    return nan_where(xp, ok & nz, out, 1)


# --------------------------------------------------------------------------
# issue 14 (mrp): modified Rodrigues parameters and powers, as quat.hpp
# --------------------------------------------------------------------------


def mrp_from_quat(q):
    """ε/(1 + η) of the canonical unit quaternion, as mrp_from_quat in quat.hpp."""
    xp, (q,) = common(q)
    u = quat_canonical(q)  # NaN where q is invalid
    ok = xp.isfinite(u[..., 0])
    u = xp.where(ok[..., None], u, xp.zeros_like(u) + 1.0)
    return nan_where(xp, ok, u[..., 1:] / (1.0 + u[..., :1]), 1)


def shadow_mrp_from_quat(q):
    """−(1 + η) ε/|ε|² at unit scale, as shadow_mrp_from_quat in quat.hpp
    (NaN at the identity and where it overflows)."""
    xp, (q,) = common(q)
    u = quat_canonical(q)
    ok = xp.isfinite(u[..., 0])
    u = xp.where(ok[..., None], u, xp.zeros_like(u) + 0.5)
    b, n2, scale = scaled_norm2(xp, u[..., 1:])
    ok = ok & (n2 > 0)
    safe = xp.where(ok, n2, xp.ones_like(n2))
    f = (0.0 - (1.0 + u[..., 0])) / safe
    p = (f[..., None] * b) / scale[..., None]
    return nan_where(xp, ok & all_finite(xp, p, 1), p, 1)


def quat_from_mrp(p):
    """(1 − |p|², 2p)/(1 + |p|²) on the set with |p| ≤ 1, as quat_from_mrp in quat.hpp."""
    xp, (p,) = common(p)
    ok = all_finite(xp, p, 1)
    p = xp.where(ok[..., None], p, xp.zeros_like(p))
    b, n2, scale = scaled_norm2(xp, p)
    # |p|² without overflow (NumPy would warn): a scale > 1 means max|p| ≥ 2
    sc = xp.where(scale > 1.0, xp.ones_like(scale), scale)
    m2 = (n2 * sc) * sc
    big = (scale > 1.0) | (m2 > 1.0)
    ib = 1.0 / xp.where(big, n2, xp.ones_like(n2))
    sb = xp.where(big, scale, xp.ones_like(scale))  # the branch not taken: finite (a tiny p's scale)
    shadow = (0.0 - b * ib[..., None]) / sb[..., None]
    s = xp.where(big[..., None], shadow, p)
    s2 = xp.where(big, (ib / sb) / sb, m2)  # |p'|² = 1/|p|² (underflows to 0 far out)
    d = 1.0 / (1.0 + s2)
    q = xp.concat([((1.0 - s2) * d)[..., None], (2.0 * s) * d[..., None]], axis=-1)
    return nan_where(xp, ok, canonicalize(xp, q), 1)


_POW_SAFE = [0.5, 0.5, 0.5, 0.5]  # unit, θ = 120°: the regular branch's input where the series is taken


def quat_pow(q, t):
    """(cos tφ, sin tφ/|ε| · ε) of the canonical unit q, φ = atan2(|ε|, η), as
    quat_pow in quat.hpp.  Where |ε| < (θ₀/2) η and |t||ε| < (θ₀/2) η (θ₀ = SERIES_BELOW:
    τ = |ε|/η = tan φ and tφ both small) the same as series, smooth at the
    identity: φ² = τ² atanc(τ²)², cos tφ = HALF_COS(4t²φ²), sin tφ/|ε| =
    t sinc(tφ) atanc(τ²)/η; the regular branch gets a safe quaternion there
    (the double where)."""
    from ._common import ATANC, HALF_COS, SERIES_BELOW, SINC, horner

    xp, (q, t) = common(q, t)
    finite_q, finite_t = all_finite(xp, q, 1), xp.isfinite(t)
    q = xp.where(finite_q[..., None], q, xp.ones_like(q))
    t = xp.where(finite_t, t, xp.zeros_like(t))
    u, nz = normalize(xp, q)
    u = canonicalize(xp, xp.where(nz[..., None], u, xp.zeros_like(u) + 0.5))  # the zero quaternion: any unit
    w, e = u[..., 0], u[..., 1:]
    e2 = xp.sum(e * e, axis=-1)
    lim = 0.25 * SERIES_BELOW * SERIES_BELOW
    # |t|·|ε| rather than t²|ε|²: finite for every finite t (|ε| ≤ 1), 0 at ε = 0
    small = (e2 < lim * (w * w)) & (xp.abs(t) * xp.sqrt(e2) < (0.5 * SERIES_BELOW) * w)
    # series
    ws = xp.where(small, w, xp.ones_like(w))
    es = xp.where(small[..., None], e, xp.zeros_like(e))
    ts = xp.where(small, t, xp.zeros_like(t))
    tau2 = xp.sum(es * es, axis=-1) / (ws * ws)
    a = horner(ATANC, tau2)
    x = (ts * ts) * (tau2 * a * a)  # (tφ)²
    c_ser = horner(HALF_COS, 4.0 * x)
    f_ser = ts * horner(SINC, x) * a / ws
    # regular
    safe = xp.zeros_like(u) + xp.asarray(_POW_SAFE, dtype=u.dtype)
    ur = xp.where(small[..., None], safe, u)
    tr = xp.where(small, xp.zeros_like(t), t)
    er = ur[..., 1:]
    sr = xp.sqrt(xp.sum(er * er, axis=-1))
    tphi = tr * xp.atan2(sr, ur[..., 0])
    big = ~xp.isfinite(tphi)
    tphi = xp.where(big, xp.zeros_like(tphi), tphi)
    c = xp.where(small, c_ser, xp.cos(tphi))
    f = xp.where(small, f_ser, xp.sin(tphi) / sr)
    out = xp.concat([c[..., None], f[..., None] * xp.where(small[..., None], es, er) + 0.0], axis=-1)
    ok = finite_q & finite_t & nz & ~big
    return nan_where(xp, ok, out, 1)
