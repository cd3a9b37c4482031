"""Euler angles, all 24 conventions: agreement with scipy's reading of the
sequence, round trips on random rotations and in every hard regime (the
middle angle at, and 10⁻ᵏ from, the lock), both branches of the solution
set, the gimbal-lock family, degrees, bad sequences, and the mpmath oracle."""

from __future__ import annotations

import itertools
import math
import warnings

import mpmath as mp
import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import oracle
import rigidkit as rk
from rigidkit import Status

EPS = {np.float64: float(np.finfo(np.float64).eps), np.float32: float(np.finfo(np.float32).eps)}
DTYPES = [np.float64, np.float32]
_TRIPLES = ["".join(p) for p in itertools.product("xyz", repeat=3) if p[0] != p[1] and p[1] != p[2]]
SEQS = [s for t in _TRIPLES for s in (t, t.upper())]  # all 24 conventions
K = np.arange(1, 16)
HP = math.pi / 2

# The round trip matrix → angles → matrix, max-abs entry error in eps of the
# dtype: within 4 eps in every regime (the acceptance), for a matrix
# rounded entry by entry from an exact rotation (matrix_from_euler's, or the
# oracle's).  Measured with benchmarks/euler_round_trip_error.py (all 24
# conventions, 300 draws per middle angle of the sweep below and 3000
# random): worst 2.5 eps (first branch) and 2.75 (second) in float64, where
# the angles through Shepperd's quaternion gave 4.25 and 4.75; 1.21 and 1.96
# in float32 (was 2.53).  With 2000 draws per angle: 2.75 and 3.0 in float64,
# 1.21 and 2.0 in float32.  What remains: each angle correctly rounded is
# still off by up to half an ulp (1 eps near ±π), which moves R by up to
# about that per angle (correctly rounded angles rebuilt exactly: 2.0 eps),
# and the rebuild rounds (up to 1.3 eps).
ROUND_TRIP = 4


def is_proper(seq):
    return seq[0].lower() == seq[2].lower()


def middle_sweep(seq, dtype):
    """The middle angles of the hard regimes: exactly at the lock, at the lock
    rounded to the dtype, one ulp off, and 10⁻ᵏ away, k = 1…15."""
    if is_proper(seq):
        pi = float(dtype(math.pi))
        return np.concatenate([[0.0, 5e-324, math.pi, pi, np.nextafter(pi, 0)], 10.0**-K, math.pi - 10.0**-K])
    f = float(dtype(HP))
    lock = [HP, -HP, f, -f, np.nextafter(f, 0), -np.nextafter(f, 0)]
    return np.concatenate([lock, HP - 10.0**-K, -HP + 10.0**-K])


def random_angles(rng, seq, n):
    a = rng.uniform(-math.pi, math.pi, (n, 3))
    a[:, 1] = rng.uniform(0, math.pi, n) if is_proper(seq) else rng.uniform(-HP, HP, n)
    return a


def _two_prod(a, b):
    """a·b = p + e exactly (Dekker, with Veltkamp's split; float64)."""
    p = a * b
    c = 134217729.0
    ah = c * a - (c * a - a)
    bh = c * b - (c * b - b)
    return p, ((ah * bh - p) + ah * (b - bh) + (a - ah) * bh) + (a - ah) * (b - bh)


def _dd_sum(*terms):
    """Σ of (hi, lo) pairs as (hi, lo), to about 2⁻¹⁰⁰ relative here."""
    hi, lo = terms[0]
    for h, low in terms[1:]:
        s = hi + h
        bb = s - hi
        lo = lo + low + ((hi - (s - bb)) + (h - bb))
        hi = s + lo
        lo = lo - (hi - s)
    return hi, lo


def matrix_of_quat_rounded(q):
    """R(q/|q|) rounded to q's dtype (to about half an ulp): the homogeneous
    form in double-double (float64 for float32 q)."""
    dtype = q.dtype
    w, x, y, z = np.moveaxis(q.astype(np.float64), -1, 0)
    sq = [_two_prod(v, v) for v in (w, x, y, z)]
    n2 = _dd_sum(*sq)
    neg = lambda t: (-t[0], -t[1])  # noqa: E731
    pr = {k: _two_prod(*v) for k, v in dict(xy=(x, y), wz=(w, z), xz=(x, z), wy=(w, y), yz=(y, z), wx=(w, x)).items()}
    ww, xx, yy, zz = sq
    num = [
        _dd_sum(ww, xx, neg(yy), neg(zz)), _dd_sum(pr["xy"], neg(pr["wz"])), _dd_sum(pr["xz"], pr["wy"]),
        _dd_sum(pr["xy"], pr["wz"]), _dd_sum(ww, neg(xx), yy, neg(zz)), _dd_sum(pr["yz"], neg(pr["wx"])),
        _dd_sum(pr["xz"], neg(pr["wy"])), _dd_sum(pr["yz"], pr["wx"]), _dd_sum(ww, neg(xx), neg(yy), zz),
    ]  # fmt: skip
    out = []
    for n, (a, b) in enumerate(num):
        f = 1.0 if n in (0, 4, 8) else 2.0
        r1 = f * a / n2[0]  # one Newton correction of the quotient
        p, e = _two_prod(r1, n2[0])
        out.append(r1 + ((((f * a - p) - e) + f * b) - r1 * n2[1]) / n2[0])
    return np.stack(out, axis=-1).reshape(q.shape[:-1] + (3, 3)).astype(dtype)


def angle_condition(beta, seq):
    """The condition number of the inverse problem at middle angle β,
    1/|cos β| (Tait–Bryan) or 1/|sin β| (proper Euler): an error of δ in R's
    entries moves the outer angles by up to about δ times this."""
    return 1.0 / np.abs(np.sin(beta) if is_proper(seq) else np.cos(beta))


# Two solutions of the same inverse problem (rigidkit against scipy, or the
# degree kernel against the radian one): each is within about 2 eps of R's
# rounding times the condition number of the exact angles, so they agree to
# 8 eps times it (measured: 4.3 against scipy, 1.2 in degrees, in these tests).
AGREE = 8


def rebuild_err(R, angles, seq):
    """max |R(angles) − R| in eps of R's dtype, per element."""
    back = rk.matrix_from_euler(angles, seq).astype(np.float64)
    return np.abs(back - R.astype(np.float64)).max(axis=(-2, -1)) / EPS[R.dtype.type]


@pytest.mark.parametrize("seq", SEQS)
def test_matches_scipy_from_euler(seq):
    rng = np.random.default_rng(sum(map(ord, seq)))
    a = np.concatenate([rng.uniform(-7, 7, (200, 3)), random_angles(rng, seq, 100)])
    ref = Rotation.from_euler(seq, a).as_matrix()
    # Both within about 1 eps of the exact matrix (see the oracle test).
    np.testing.assert_allclose(rk.matrix_from_euler(a, seq), ref, rtol=0, atol=4 * EPS[np.float64])
    np.testing.assert_allclose(rk.matrix_from_quat(rk.quat_from_euler(a, seq)), ref, rtol=0, atol=4 * EPS[np.float64])
    d = np.rad2deg(a)
    # 8 eps: scipy converts degrees to radians first, a rounding of the angle of up to 2 eps at 7 rad.
    ref = Rotation.from_euler(seq, d, degrees=True).as_matrix()
    np.testing.assert_allclose(rk.matrix_from_euler(d, seq, degrees=True), ref, rtol=0, atol=8 * EPS[np.float64])
    # The inverse agrees with scipy's as_euler off the lock (the same branch and ranges).
    R = rk.matrix_from_euler(random_angles(rng, seq, 100), seq)
    ours = rk.euler_from_matrix(R, seq)
    theirs = Rotation.from_matrix(R).as_euler(seq)
    diff = np.angle(np.exp(1j * (ours - theirs)))  # modulo 2π
    bound = AGREE * EPS[np.float64] * angle_condition(ours[:, 1], seq)
    assert (np.abs(diff).max(axis=1) <= bound).all(), (np.abs(diff).max(axis=1) / bound).max()


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("seq", SEQS)
def test_round_trip_random(seq, dtype):
    rng = np.random.default_rng(sum(map(ord, seq)) + 1)
    a = random_angles(rng, seq, 2000).astype(dtype)
    R = rk.matrix_from_euler(a, seq)
    angles = rk.euler_from_matrix(R, seq)
    assert angles.dtype == dtype
    assert rebuild_err(R, angles, seq).max() <= ROUND_TRIP
    # Off the lock the angles are the ones R was built from (well conditioned here).
    far = np.abs(np.cos(a[:, 1].astype(float))) > 0.1 if not is_proper(seq) else np.abs(np.sin(a[:, 1].astype(float))) > 0.1
    diff = np.angle(np.exp(1j * (angles[far].astype(float) - a[far].astype(float))))
    # R(a) is within ROUND_TRIP eps of the exact matrix (each entry rounded in
    # the dtype), and off the lock the condition number is at most 10 (measured: 2 eps).
    assert np.abs(diff).max() <= 10 * ROUND_TRIP * EPS[dtype]
    # Quaternions: the round trip against R(q) correctly rounded.  (Not
    # against matrix_from_quat(q): that is itself up to 3.2 eps from R(q), its
    # oracle budget 4, and not orthogonal to better, so no angles rebuild it
    # to 4 eps: measured 4.5 with correctly rounded angles.)
    q = rk.quat_from_euler(a, seq)
    Rq = matrix_of_quat_rounded(q)
    assert rebuild_err(Rq, rk.euler_from_quat(q, seq), seq).max() <= ROUND_TRIP
    assert rebuild_err(Rq, rk.euler_from_quat(-3.0 * q, seq), seq).max() <= ROUND_TRIP



@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("seq", SEQS)
def test_round_trip_lock_sweep(seq, dtype):
    rng = np.random.default_rng(sum(map(ord, seq)) + 2)
    mids = middle_sweep(seq, dtype)
    a = rng.uniform(-math.pi, math.pi, (len(mids) * 20, 3))
    a[:, 1] = np.repeat(mids, 20)
    R = rk.matrix_from_euler(a.astype(dtype), seq)
    angles = rk.euler_from_matrix(R, seq)
    assert rebuild_err(R, angles, seq).max() <= ROUND_TRIP
    sol = rk.euler_solutions(R, seq)
    for b in range(2):
        assert rebuild_err(R, sol.angles[:, b], seq).max() <= ROUND_TRIP
    # Row 0 is euler_from_matrix.
    np.testing.assert_array_equal(sol.angles[:, 0], angles)
    # The exact locks and the locks rounded to the dtype are reported (the first four).
    at_lock = np.repeat(np.arange(len(mids)) < 4, 20)
    assert (sol.status[at_lock] == Status.GIMBAL_LOCK).all()
    # 10⁻ᵏ off the lock for k ≤ 6 (float64) or k ≤ 3 (float32) is regular.
    kmax = 6 if dtype == np.float64 else 3
    off = np.repeat(np.concatenate([np.zeros(len(mids) - 30, bool), K <= kmax, K <= kmax]), 20)
    assert (sol.status[off] == Status.REGULAR).all()


def _ranges_ok(angles, seq, dtype):
    pi = float(dtype(math.pi))
    a = angles.astype(np.float64)
    ok = (a[..., 0] > -pi) & (a[..., 0] <= pi) & (a[..., 2] > -pi) & (a[..., 2] <= pi)
    if is_proper(seq):
        return ok & (a[..., 1] >= 0) & (a[..., 1] <= pi)
    hp = float(dtype(HP))
    return ok & (a[..., 1] >= -hp) & (a[..., 1] <= hp)


@pytest.mark.parametrize("seq", SEQS)
def test_canonical_ranges_and_second_branch(seq):
    rng = np.random.default_rng(sum(map(ord, seq)) + 3)
    a = np.concatenate([random_angles(rng, seq, 300), rng.integers(-4, 5, (100, 3)) * HP])
    R = rk.matrix_from_euler(a, seq)
    sol = rk.euler_solutions(R, seq)
    assert _ranges_ok(sol.angles[:, 0], seq, np.float64).all()
    reg = sol.status == Status.REGULAR
    first, second = sol.angles[reg, 0], sol.angles[reg, 1]
    # The second branch, as documented, modulo 2π.
    if is_proper(seq):
        want = first + [math.pi, 0, math.pi]
        want[:, 1] = -first[:, 1]
    else:
        want = first + [math.pi, 0, math.pi]
        want[:, 1] = math.pi - first[:, 1]
    diff = np.angle(np.exp(1j * (second - want)))
    assert np.abs(diff).max() <= 4 * EPS[np.float64]
    assert ((second > -math.pi) & (second <= math.pi)).all()
    for b in range(2):
        assert rebuild_err(R, sol.angles[:, b], seq).max() <= ROUND_TRIP


def _sigma(seq, beta):
    """σ of the lock family (euler_solutions' docstring)."""
    if is_proper(seq):
        return 1 if abs(beta) < 1 else -1
    p = 1 if seq.lower() in ("xyz", "yzx", "zxy") else -1
    s = p if beta > 0 else -p
    return s if seq.isupper() else -s


@pytest.mark.parametrize("seq", SEQS)
def test_gimbal_lock_family(seq):
    rng = np.random.default_rng(sum(map(ord, seq)) + 4)
    locks = [0.0, math.pi] if is_proper(seq) else [HP, -HP]
    for beta in locks:
        a = rng.uniform(-3, 3, (50, 3))
        a[:, 1] = beta
        R = rk.matrix_from_euler(a, seq)
        sol = rk.euler_solutions(R, seq)
        assert (sol.status == Status.GIMBAL_LOCK).all()
        s = _sigma(seq, beta)
        c = a[:, 0] + s * a[:, 2]  # the determined combination
        np.testing.assert_array_equal(sol.angles[:, 0, 2], 0.0)  # row 0: third angle 0
        np.testing.assert_array_equal(sol.angles[:, 1, 0], 0.0)  # row 1: first angle 0
        assert np.abs(np.angle(np.exp(1j * (sol.angles[:, 0, 0] - c)))).max() < 16 * EPS[np.float64]
        assert np.abs(np.angle(np.exp(1j * (s * sol.angles[:, 1, 2] - c)))).max() < 16 * EPS[np.float64]
        # Any member of the family (u1 + t, β, u3 − σt) is the same rotation.
        t = rng.uniform(-3, 3, 50)
        member = sol.angles[:, 0] + np.stack([t, 0 * t, -s * t], axis=-1)
        assert rebuild_err(R, member, seq).max() <= 8  # + the rounding of t and the sums


def test_lock_threshold_scales_with_dtype():
    # 10⁻⁵ from the lock is 80 float32 eps: regular in both dtypes; 10⁻⁸ is
    # 0.08 float32 eps (within its 1 eps threshold), a lock there only.
    for d, want32 in [(1e-5, Status.REGULAR), (1e-8, Status.GIMBAL_LOCK)]:
        R = rk.matrix_from_euler([0.4, HP - d, -0.3], "ZYX")
        assert rk.euler_solutions(R, "ZYX").status == Status.REGULAR
        assert rk.euler_solutions(R.astype(np.float32), "ZYX").status == want32


def test_rpy_and_intrinsic_extrinsic_relation():
    roll, pitch, yaw = 0.1, -0.4, 2.0
    R = rk.rotz(yaw) @ rk.roty(pitch) @ rk.rotx(roll)
    np.testing.assert_allclose(rk.matrix_from_euler([yaw, pitch, roll], "ZYX"), R, rtol=0, atol=4 * EPS[np.float64])
    np.testing.assert_allclose(rk.matrix_from_euler([roll, pitch, yaw], "xyz"), R, rtol=0, atol=4 * EPS[np.float64])
    np.testing.assert_allclose(rk.euler_from_matrix(R, "xyz"), [roll, pitch, yaw], rtol=0, atol=8 * EPS[np.float64])
    np.testing.assert_allclose(rk.euler_from_matrix(R, "ZYX"), [yaw, pitch, roll], rtol=0, atol=8 * EPS[np.float64])


@pytest.mark.parametrize("seq", ["ZYX", "xyz", "ZXZ", "yzy"])
def test_degrees(seq):
    rng = np.random.default_rng(5)
    k = rng.integers(-8, 9, (200, 3))
    # Multiples of 90 degrees: exact matrices (entries 0, ±1), equal to the radian ones to rounding.
    R = rk.matrix_from_euler(90.0 * k, seq, degrees=True)
    assert set(np.unique(R)) <= {-1.0, 0.0, 1.0}
    # 8 eps: k·fl(π/2) is off k·π/2 by up to 8 · 0.28 eps, which the radian sines carry.
    np.testing.assert_allclose(R, rk.matrix_from_euler(k * HP, seq), rtol=0, atol=8 * EPS[np.float64])
    a = random_angles(rng, seq, 200)
    d = np.rad2deg(a)
    Rd = rk.matrix_from_euler(d, seq, degrees=True)
    np.testing.assert_allclose(Rd, rk.matrix_from_euler(a, seq), rtol=0, atol=4 * EPS[np.float64])
    back = rk.euler_from_matrix(Rd, seq, degrees=True)
    # Degrees against radians·180/π: AGREE eps of 180° times the condition number.
    bound = AGREE * 180 * EPS[np.float64] * angle_condition(np.deg2rad(back[:, 1]), seq)[:, None]
    assert (np.abs(back - rk.euler_from_matrix(Rd, seq) * (180 / math.pi)) <= bound).all()
    assert rebuild_err(Rd, np.deg2rad(back), seq).max() <= ROUND_TRIP + 2  # + the degree conversion
    q = rk.quat_from_euler(d, seq, degrees=True)
    np.testing.assert_allclose(rk.matrix_from_quat(q), Rd, rtol=0, atol=4 * EPS[np.float64])
    assert (np.abs(rk.euler_from_quat(q, seq, degrees=True) - back) <= bound).all()
    # Exact answers at multiples of 90 degrees off the lock.
    assert (rk.euler_from_matrix(rk.matrix_from_euler([90.0, 0.0 if not is_proper(seq) else 90.0, -90.0], seq, degrees=True), seq, degrees=True) == [90.0, 0.0 if not is_proper(seq) else 90.0, -90.0]).all()


@pytest.mark.parametrize("bad", ["", "xy", "xyzx", "XyZ", "xxy", "zyy", "abc", "XYW", 3, None, b"xyz"])
def test_bad_seq(bad):
    for f, arg in [(rk.matrix_from_euler, [0.1, 0.2, 0.3]), (rk.quat_from_euler, [0.1, 0.2, 0.3]),
                   (rk.euler_from_matrix, np.eye(3)), (rk.euler_from_quat, [1.0, 0, 0, 0]), (rk.euler_solutions, np.eye(3))]:  # fmt: skip
        with pytest.raises(ValueError, match="uppercase .intrinsic.*lowercase .extrinsic.*xyz, xzy.*xyx, xzx"):
            f(arg, bad)


def test_bad_input_and_no_warnings():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(ValueError, match="angles contains NaN"):
            rk.matrix_from_euler([0.1, np.nan, 0.0], "ZYX")
        with pytest.raises(ValueError, match="not a rotation"):
            rk.euler_from_matrix(np.full((3, 3), 0.5), "ZYX")
        with pytest.raises(ValueError, match="zero"):
            rk.euler_from_quat([0.0, 0.0, 0.0, 0.0], "zxz")
        with pytest.raises(ValueError, match="det"):
            rk.euler_solutions(np.diag([1.0, 1.0, -1.0]), "XYX")
        # Locks raise no warning (scipy's as_euler does): a status instead.
        rk.euler_from_matrix(rk.roty(HP), "ZYX")
        assert rk.euler_solutions(rk.roty(HP), "ZYX").status == Status.GIMBAL_LOCK


# -- the mpmath oracle ---------------------------------------------------------------


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("seq", ["ZYX", "xyz", "YXZ", "zxy", "ZXZ", "yzy", "XZX", "zyz"])
def test_oracle(seq, dtype):
    rng = np.random.default_rng(sum(map(ord, seq)) + 6)
    mids = middle_sweep(seq, dtype)
    a = rng.uniform(-math.pi, math.pi, (len(mids) + 20, 3))
    a[: len(mids), 1] = mids
    a[len(mids) :, 1] = random_angles(rng, seq, 20)[:, 1]
    a = a.astype(dtype)
    eps = EPS[dtype]
    R = rk.matrix_from_euler(a, seq)
    worst_R = max(oracle.abs_err_eps(R[i], oracle.matrix_from_euler(a[i], seq), dtype) for i in range(len(a)))
    oracle.check("matrix_from_euler", worst_R, dtype)  # the budget and the ratchet
    # The input of the inverse: the exact matrix of the angles, rounded.
    Rx = np.array([np.array(oracle.matrix_from_euler(x, seq), dtype=np.float64) for x in a]).astype(dtype)
    angles = rk.euler_from_matrix(Rx, seq)
    worst_mid = 0.0
    for i in range(len(a)):
        beta = oracle.euler_middle_angle(oracle.quat_of_nearest_rotation(Rx[i]), seq)
        worst_mid = max(worst_mid, float(abs(mp.mpf(float(angles[i, 1])) - beta) / eps))
    oracle.check("euler_middle_angle", worst_mid, dtype)
    assert rebuild_err(Rx, angles, seq).max() <= ROUND_TRIP


def test_matrix_of_quat_rounded_is_the_rounded_exact_matrix():
    # The reference of the quaternion round trips above, against mpmath.
    rng = np.random.default_rng(8)
    q = np.concatenate([rng.normal(size=(200, 4)), 1e-3 * rng.normal(size=(20, 4)), [[1.0, 1e-9, -2e-9, 0.0]]])
    for dtype in DTYPES:
        qd = q.astype(dtype)
        R = matrix_of_quat_rounded(qd)
        nmant = np.finfo(dtype).nmant
        for n in range(len(q)):
            ref = oracle.matrix_from_quat(qd[n])
            for k in range(9):
                # correctly rounded: within half an ulp of the exact entry
                # (50 digits, whose own error is some 1e-34 of that ulp)
                exact = ref[k // 3][k % 3]
                half_ulp = mp.ldexp(1, int(mp.frexp(exact)[1]) - nmant - 2) if exact != 0 else mp.mpf(0)
                assert abs(mp.mpf(float(R[n].flat[k])) - exact) <= half_ulp, (dtype, n, k)



@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("seq", ["ZYX", "xyx", "zyz", "XZY"])
def test_batch_lanes_equal_single_elements(seq, dtype):
    """euler_from_matrix runs contiguous float batches four at a time (lanes,
    with the scalar path for a block with a lock or mixed sequences): every
    bit must be that of the scalar path, whatever an element's position."""
    rng = np.random.default_rng(sum(map(ord, seq)) + 7)
    mids = middle_sweep(seq, dtype)
    a = np.concatenate([random_angles(rng, seq, 4000), rng.uniform(-math.pi, math.pi, (len(mids) * 7, 3))])
    a[4000:, 1] = np.repeat(mids, 7)
    a = a[rng.permutation(len(a))]  # locks scattered among regular blocks
    R = rk.matrix_from_euler(a, seq).astype(dtype)
    batch = rk.euler_from_matrix(R, seq)
    padded = np.zeros(R.shape[:-1] + (6,), dtype)
    padded[..., ::2] = R
    strided = rk.euler_from_matrix(padded[..., ::2], seq)  # non-contiguous: the scalar loop
    assert batch.tobytes() == strided.tobytes()
    for shift in (1, 2, 3):  # other lane positions
        assert rk.euler_from_matrix(R[shift:], seq).tobytes() == batch[shift:].tobytes()
    single = np.array([rk.euler_from_matrix(R[n], seq) for n in range(0, len(R), 97)])
    assert single.tobytes() == batch[::97].tobytes()
    np.testing.assert_array_equal(rk.euler_solutions(R, seq).angles[:, 0], batch)
