"""quat_group and quat_reduce (issue 14): the finite rotation groups from their
closed forms, checked against mpmath, scipy's sets and the group axioms; the
reduction against a brute-force search over every pair."""

from __future__ import annotations

import itertools

import mpmath as mp
import numpy as np
import pytest

import rigidkit as rk
from rigidkit import groups as _groups
import oracle

mp.mp.dps = 50

NS = range(1, 13)
NAMES = ["I", "O", "T"] + [f"C{n}" for n in NS] + [f"D{n}" for n in NS]
SIZES = [60, 24, 12] + list(NS) + [2 * n for n in NS]
FLOATS = [np.float64, np.float32]
# Where NumPy's longdouble is wider than float64 the components are rounded
# once from 64 significant bits: correctly rounded (≤ 1/2 ulp) but for a
# value within 2^-64 of a halfway point, which none of these is (the test
# would show it).  float32 is rounded from the float64 value (a double
# rounding: ≤ 1/2 ulp + 2^-29 ulp).  Elsewhere (longdouble = float64) the
# reduced cos/sin are within 1 ulp.
WIDE = np.finfo(np.longdouble).nmant > 52
ULP_BUDGET = 0.5 + 1e-6 if WIDE else 1.0


def _exact(name, axis="z"):
    """The group's elements as mpmath quaternions, from the definitions
    (independently of the module's construction), as a set of canonical
    tuples; for C_n and D_n in scipy's order."""
    a = "xyz".index(axis)
    e = [[mp.mpf(0)] * 3 for _ in range(3)]
    for i in range(3):
        e[i][i] = mp.mpf(1)
    if name[0] in "CD":
        n = int(name[1:])
        out = []
        for k in range(n):
            t = mp.mpf(k) / n  # half of 2πk/n, over π (cospi is exactly 0 at 1/2)
            out.append([mp.cospi(t)] + [mp.sinpi(t) * c for c in e[a]])
        if name[0] == "D":
            for j in range(n):
                t = mp.mpf(j) / n
                u = [mp.mpf(0)] * 3
                u[(a + 1) % 3], u[(a + 2) % 3] = mp.cospi(t), mp.sinpi(t)
                out.append([mp.mpf(0)] + u)  # the half turn about u
        return [oracle.canonical(q) for q in out]
    h, phi = mp.mpf(1) / 2, (1 + mp.sqrt(5)) / 2
    T = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]
    T += [[h, s1 * h, s2 * h, s3 * h] for s1 in (1, -1) for s2 in (1, -1) for s3 in (1, -1)]
    if name == "T":
        return [[mp.mpf(c) for c in q] for q in T]
    if name == "O":
        c = 1 / mp.sqrt(2)
        extra = []
        for i, j in itertools.combinations(range(4), 2):  # (e_i ± e_j)/√2: quarter turns and edge half turns
            for s in (1, -1):
                q = [mp.mpf(0)] * 4
                q[i], q[j] = c, s * c
                extra.append(oracle.canonical(q))
        return [[mp.mpf(c) for c in q] for q in T] + extra
    vals = (mp.mpf(0), h, 1 / (2 * phi), phi / 2)
    extra = []
    for p in itertools.permutations(range(4)):
        if sum(p[i] > p[j] for i in range(4) for j in range(i + 1, 4)) % 2:
            continue
        for s in itertools.product((1, -1), repeat=3):
            v = [vals[0], s[0] * vals[1], s[1] * vals[2], s[2] * vals[3]]
            q = [mp.mpf(0)] * 4
            for src, dst in enumerate(p):
                q[dst] = v[src]
            q = oracle.canonical(q)
            if all(any(abs(x - y) > mp.mpf(10) ** -40 for x, y in zip(q, r)) for r in extra):
                extra.append(q)
    return [[mp.mpf(c) for c in q] for q in T] + extra


def _ulps(got, ref, dtype):
    """|got − ref| in ulps of ref (the spacing of the dtype at |ref|; at 0
    the smallest subnormal, so a zero must be exact)."""
    worst = 0.0
    for g, r in zip(np.asarray(got, dtype=np.float64).ravel(), ref):
        spacing = np.spacing(dtype(abs(float(r)))) if r != 0 else np.finfo(dtype).smallest_subnormal
        worst = max(worst, float(abs(mp.mpf(float(g)) - r) / mp.mpf(float(spacing))))
    return worst


# -- the elements -----------------------------------------------------------------


@pytest.mark.parametrize("name, size", list(zip(NAMES, SIZES)))
def test_order(name, size):
    for axis in "xyzXYZ":
        assert rk.quat_group(name, axis).shape == (size, 4)


@pytest.mark.parametrize("dtype", FLOATS)
@pytest.mark.parametrize("name", NAMES)
@pytest.mark.parametrize("axis", "xyz")
def test_components_are_the_closed_forms(name, axis, dtype):
    """Every component within ULP_BUDGET ulp of its exact value (zeros exact),
    matched element to element (C_n, D_n: in scipy's order; T, O, I: as
    sets, each element to the exact element nearest to it)."""
    if name in "TOI" and axis != "z":
        pytest.skip("axis is ignored for T, O and I")
    G = rk.quat_group(name, axis, dtype=dtype)
    assert G.dtype == dtype
    exact = _exact(name, axis)
    assert len(exact) == len(G)
    matched = set()
    for k, q in enumerate(G):
        if name[0] in "CD":
            j = k
        else:
            j = min(range(len(exact)), key=lambda i: sum(abs(mp.mpf(float(a)) - b) for a, b in zip(q, exact[i])))
        matched.add(j)
        assert _ulps(q, exact[j], dtype) <= ULP_BUDGET, (k, q, exact[j])
    assert len(matched) == len(G)  # a bijection: no element matched twice


@pytest.mark.parametrize("name", NAMES)
def test_canonical_and_identity_first(name):
    G = rk.quat_group(name)
    assert (G[0] == [1, 0, 0, 0]).all()
    for q in G:
        first = q[np.flatnonzero(q)[0]]
        assert first > 0  # w > 0, or at w = 0 the first non-zero of x, y, z
    assert (np.abs(rk.quat_canonical(G) - G) <= np.finfo(G.dtype).eps).all()


@pytest.mark.parametrize("dtype", FLOATS)
@pytest.mark.parametrize("name", NAMES)
def test_closed_under_products_and_inverses(name, dtype):
    """Every product g h and inverse g⁻¹ is an element, to rounding: a
    product of unit quaternions whose components are within 1/2 ulp is within
    about 2 eps per component (four products summed, each rounded) and its
    canonical form 1 eps more: 4 eps.  Each element is hit |G| times (the
    multiplication table is a Latin square)."""
    G = rk.quat_group(name, "y", dtype=dtype)
    eps = np.finfo(dtype).eps
    P = rk.quat_canonical(rk.quat_mul(G[:, None, :], G[None, :, :])).reshape(-1, 4)
    # Up to sign: a half turn's product may have w = ±1e-17, not 0, and its
    # canonical sign then follows w instead of the first of x, y, z.
    P64 = P[:, None, :].astype(np.float64)
    d = np.minimum(np.abs(P64 - G[None]).max(axis=-1), np.abs(P64 + G[None]).max(axis=-1))  # (|G|², |G|)
    nearest = d.argmin(axis=1)
    assert d.min(axis=1).max() <= 4 * eps
    assert (np.bincount(nearest, minlength=len(G)) == len(G)).all()
    inv = rk.quat_conj(G)[:, None, :]  # exact
    d = np.minimum(np.abs(inv - G[None]).max(axis=-1), np.abs(inv + G[None]).max(axis=-1))
    assert (d.min(axis=1) == 0).all()


def _polyhedron(name, axis):
    """Vertices the group maps onto themselves (scipy's test shapes)."""
    phi = (1 + np.sqrt(5)) / 2
    a = "xyz".index(axis)
    if name == "I":
        x = np.array([[0, -1, -phi], [0, -1, phi], [0, 1, -phi], [0, 1, phi]])
        return np.concatenate([np.roll(x, i, axis=1) for i in range(3)])
    if name == "O":
        return np.concatenate([np.eye(3), -np.eye(3)])
    if name == "T":
        return np.array([[1, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]], dtype=float)
    n = int(name[1:])
    t = 2 * np.pi * np.arange(n) / n
    ring = np.stack([np.zeros(n), np.cos(t), np.sin(t)], axis=1)
    if name[0] == "C":  # a pyramid: the ring and an apex on the axis
        P = np.concatenate([ring, [[1.0, 0.0, 0.0]]])
    else:  # a prism: two rings
        P = np.concatenate([ring + [1, 0, 0], ring - [1, 0, 0]])
    return np.roll(P, a, axis=1)


@pytest.mark.parametrize("name", NAMES)
@pytest.mark.parametrize("axis", "xyz")
def test_elements_are_symmetries(name, axis):
    """Each element maps the polyhedron's vertices onto themselves (to a few
    eps of their size: a rotation applied within 2 eps of |v|)."""
    P = _polyhedron(name, axis)
    scale = np.abs(P).max()
    for g in rk.quat_group(name, axis):
        Q = rk.quat_apply(g, P)
        d = np.abs(Q[:, None, :] - P[None, :, :]).max(axis=-1).min(axis=1)
        assert d.max() <= 8 * np.finfo(float).eps * scale


@pytest.mark.parametrize("name", NAMES)
@pytest.mark.parametrize("axis", "xyz")
def test_same_elements_as_scipy(name, axis):
    """scipy's create_group gives the same rotations (C_n, D_n: in the same
    order); scipy's are within a few eps of the exact ones."""
    R = pytest.importorskip("scipy.spatial.transform").Rotation
    s = R.create_group(name, axis.upper()).as_quat()[:, [3, 0, 1, 2]]
    G = rk.quat_group(name, axis)
    overlap = np.abs(s @ G.T)  # |⟨q_i, q_j⟩| = 1 for the same rotation
    if name[0] in "CD":
        assert np.abs(np.diag(overlap) - 1).max() < 1e-14
    assert np.abs(overlap.max(axis=0) - 1).max() < 1e-14
    assert np.abs(overlap.max(axis=1) - 1).max() < 1e-14


@pytest.mark.parametrize(
    "name, axis, match",
    [
        (-1, "z", "must be a string"),
        (None, "z", "must be a string"),
        (True, "z", "must be a string"),
        (np.array(["C3"]), "z", "must be a string"),
        ("Q", "z", "must be one of 'I', 'O', 'T', 'Dn', 'Cn'"),
        ("", "z", "must be one of 'I', 'O', 'T', 'Dn', 'Cn'"),
        ("C ", "z", "must be one of 'I', 'O', 'T', 'Dn', 'Cn'"),
        ("D-2", "z", "must be one of 'I', 'O', 'T', 'Dn', 'Cn'"),
        ("I2", "z", "must be one of 'I', 'O', 'T', 'Dn', 'Cn'"),
        ("C\u0663", "z", "must be one of 'I', 'O', 'T', 'Dn', 'Cn'"),  # an Arabic-Indic 3: not n
        ("C0", "z", "Group order must be positive"),
        ("D0", "z", "Group order must be positive"),
        ("C1", "A", "`axis` must be one of"),
        ("C1", 2, "`axis` must be one of"),
        ("C1", None, "`axis` must be one of"),
        ("T", False, "`axis` must be one of"),
    ],
)
def test_errors(name, axis, match):
    """scipy's messages (its tests match them), named by the function."""
    with pytest.raises(ValueError, match=match) as info:
        rk.quat_group(name, axis)
    assert str(info.value).startswith("quat_group: ")


def test_dtype_and_like():
    torch = pytest.importorskip("torch")
    G = rk.quat_group("O", dtype=torch.float32)
    assert isinstance(G, torch.Tensor) and G.dtype == torch.float32
    assert np.array_equal(G.numpy(), rk.quat_group("O", dtype=np.float32))
    like = torch.zeros(2, dtype=torch.float64)
    assert rk.quat_group("C3", like=like).dtype == torch.float64


# -- the reduction ------------------------------------------------------------


def _brute(q, left, right):
    """(smallest angle, [(l, r) pairs within 1e-30 of it]) in mpmath."""
    angles = {}
    L = [None] if left is None else list(range(len(left)))
    R = [None] if right is None else list(range(len(right)))
    for i in L:
        for j in R:
            p = [mp.mpf(float(c)) for c in q]
            if j is not None:
                p = oracle.quat_mul(p, right[j])
            if i is not None:
                p = oracle.quat_mul(left[i], p)
            p = oracle.quat_unit(p)
            angles[i, j] = 2 * mp.atan2(mp.sqrt(p[1] ** 2 + p[2] ** 2 + p[3] ** 2), abs(p[0]))
    low = min(angles.values())
    return low, angles


@pytest.mark.parametrize("dtype", FLOATS)
@pytest.mark.parametrize("left, right", [("O", None), (None, "D3"), ("T", "C4"), ("I", "I"), ("C2", "D1")])
def test_reduce_is_the_smallest_and_is_l_q_r(left, right, dtype):
    """The chosen pair has the smallest angle (exact, mpmath, over every
    pair), up to the 16-eps tie rule; the result is canonical(l ⊗ q ⊗ r)
    within 4 eps (two products, each within 2 eps of the exact one: the
    quat_mul budget is per product)."""
    rng = np.random.default_rng([7, len(str(left)), len(str(right))])
    n = 2 if (left, right) == ("I", "I") else 6  # I × I: 3600 exact products per rotation
    q = rk.quat_canonical(rng.normal(size=(n, 4))).astype(dtype)
    Ls = None if left is None else rk.quat_group(left, dtype=dtype)
    Rs = None if right is None else rk.quat_group(right, "x", dtype=dtype)
    red = rk.quat_reduce(q, left=Ls, right=Rs)
    assert red.quat.dtype == dtype and red.quat.shape == (n, 4)
    assert (red.left_index is None) == (left is None) and (red.right_index is None) == (right is None)
    eps = np.finfo(dtype).eps
    for k in range(len(q)):
        i = None if left is None else int(red.left_index[k])
        j = None if right is None else int(red.right_index[k])
        low, angles = _brute(q[k], Ls, Rs)
        assert float(angles[i, j] - low) <= 16 * eps
        ref = [mp.mpf(float(c)) for c in q[k]]
        if j is not None:
            ref = oracle.quat_mul(ref, Rs[j])
        if i is not None:
            ref = oracle.quat_mul(Ls[i], ref)
        assert oracle.abs_err_eps(red.quat[k], oracle.canonical(oracle.quat_unit(ref)), dtype) <= 4


def test_reduce_by_a_group_maps_its_elements_to_the_identity():
    """scipy's test_reduction: g.reduce(g) is the identity, for every group."""
    for name in NAMES:
        G = rk.quat_group(name)
        red = rk.quat_reduce(G, left=G)
        assert np.abs(red.quat - [1, 0, 0, 0]).max() <= 4 * np.finfo(float).eps, name
        # l = g⁻¹ exactly: the left index is the inverse's
        inv = rk.quat_canonical(rk.quat_conj(G))
        assert np.abs(G[red.left_index] - inv).max() <= 4 * np.finfo(float).eps


def test_small_angles_are_told_apart():
    """Angles of 2e-8 and 1e-8 rad have the same |w| = cos(θ/2) in float64
    (1 − 5e-17 and 1 − 1.25e-17 both round to 1), so scipy's |w| criterion
    takes the first; the angle itself picks the smaller (index 1)."""
    left = rk.quat_from_axis_angle(np.array([2e-8, 1e-8]), np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]))
    assert left[0, 0] == left[1, 0] == 1.0
    red = rk.quat_reduce(rk.quat_identity(), left=left)
    assert int(red.left_index) == 1
    assert oracle.abs_err_eps(red.quat, oracle.canonical(oracle.quat_unit(left[1])), np.float64) <= 1


def test_reduce_matches_scipy_indices():
    """scipy's test_reduction_scalar_calculation: random sets (no near ties),
    the same indices as scipy's argmax."""
    R = pytest.importorskip("scipy.spatial.transform").Rotation
    rng = np.random.default_rng(146972845698875399755764481408308808739)
    l, r, p = R.random(5, rng=rng), R.random(10, rng=rng), R.random(7, rng=rng)
    _, li, ri = p.reduce(l, r, return_indices=True)
    wxyz = lambda x: x.as_quat()[:, [3, 0, 1, 2]]  # noqa: E731
    red = rk.quat_reduce(wxyz(p), left=wxyz(l), right=wxyz(r))
    assert (red.left_index == li).all() and (red.right_index == ri).all()


def test_reduce_without_sets_and_shapes():
    q = np.array([-2.0, 0.0, 0.0, 0.0])
    red = rk.quat_reduce(q)
    assert red.left_index is None and red.right_index is None
    assert (red.quat == [1, 0, 0, 0]).all()
    rng = np.random.default_rng(3)
    q = rng.normal(size=(2, 3, 4))
    G = rk.quat_group("O")
    red = rk.quat_reduce(q, left=G, right=G[5])  # a (4,) set is a set of one
    assert red.quat.shape == (2, 3, 4) and red.left_index.shape == (2, 3) and (red.right_index == 0).all()
    single = rk.quat_reduce(q[1, 2], left=G)
    assert single.quat.shape == (4,) and single.left_index.shape == ()


def test_reduce_does_not_depend_on_batch_or_chunks(monkeypatch):
    """Element by element, the same bits whatever the batch and the chunking."""
    rng = np.random.default_rng(11)
    q = rng.normal(size=(50, 4))
    G = rk.quat_group("I")
    whole = rk.quat_reduce(q, left=G, right=G)
    monkeypatch.setattr(_groups, "_CHUNK_SCORES", 3 * 60 * 60 + 1)  # chunks of 3
    chunked = rk.quat_reduce(q, left=G, right=G)
    one = [rk.quat_reduce(q[k], left=G, right=G) for k in (0, 17, 49)]
    for a in (chunked,):
        assert np.array_equal(a.quat, whole.quat) and np.array_equal(a.left_index, whole.left_index)
    for k, o in zip((0, 17, 49), one):
        assert np.array_equal(o.quat, whole.quat[k]) and o.left_index == whole.left_index[k]


def test_ties_choose_the_first_pair():
    """The identity reduced by O on both sides: every l = r⁻¹ gives it, and
    the first such pair in (l, r) order is (0, 0)."""
    G = rk.quat_group("O")
    red = rk.quat_reduce(rk.quat_identity(), left=G, right=G)
    assert int(red.left_index) == 0 and int(red.right_index) == 0
    # an element g: the pairs (l, r) with l g r = ±1; the first has l = 0, r = g⁻¹
    red = rk.quat_reduce(G[7], left=G, right=G)
    assert int(red.left_index) == 0
    assert np.abs(rk.quat_canonical(rk.quat_mul(G[7], G[red.right_index])) - [1, 0, 0, 0]).max() < 1e-15


@pytest.mark.parametrize(
    "kw, match",
    [
        ({"q": [0.0, 0.0, 0.0, 0.0], "left": np.eye(4)}, "quat_reduce: "),
        ({"q": [np.nan, 0.0, 0.0, 1.0], "left": np.eye(4)}, "quat_reduce: "),
        ({"q": [1.0, 0.0, 0.0, 0.0], "left": np.zeros((2, 4))}, "quat_reduce: left: "),
        ({"q": [1.0, 0.0, 0.0, 0.0], "right": [[np.inf, 0, 0, 0]]}, "quat_reduce: right: "),
        ({"q": [1.0, 0.0, 0.0, 0.0], "right": np.ones((2, 2, 4))}, r"right must be a non-empty set.*\(2, 2, 4\)"),
        ({"q": [1.0, 0.0, 0.0, 0.0], "left": np.ones((0, 4))}, "left must be a non-empty set"),
        ({"q": [1.0, 0.0, 0.0], "left": np.eye(4)}, "quat_reduce: "),
    ],
)
def test_reduce_errors(kw, match):
    q = kw.pop("q")
    with pytest.raises(ValueError, match=match):
        rk.quat_reduce(q, **kw)


def test_reduce_dask_is_lazy_and_the_same():
    da = pytest.importorskip("dask.array")
    rng = np.random.default_rng(5)
    q = rng.normal(size=(9, 4))
    G = rk.quat_group("T")
    ref = rk.quat_reduce(q, left=G, right=G[:4])
    red = rk.quat_reduce(da.from_array(q, chunks=(4, 2)), left=da.from_array(G, chunks=(5, 4)), right=G[:4])
    assert isinstance(red.quat, da.Array)
    assert np.array_equal(red.quat.compute(), ref.quat)
    assert np.array_equal(red.left_index.compute(), ref.left_index)
    assert np.array_equal(red.right_index.compute(), ref.right_index)


# -- the objects ---------------------------------------------------------------


def test_rotation_create_group_and_reduce():
    G = rk.Rotation.create_group("D4", "x", frames=("A", "A"))
    assert G.shape == (8,) and G.frames == ("A", "A")
    assert np.array_equal(G.as_quat_wxyz(), rk.quat_group("D4", "x"))
    r = rk.Rotation.random(5, 2, frames=("A", "B"))
    red, li, ri = r.reduce(G, return_indices=True)
    assert red.frames == ("A", "B") and ri is None
    ref = rk.quat_reduce(r.as_quat_wxyz(), left=G.as_quat_wxyz())
    assert np.array_equal(red.as_quat_wxyz(), ref.quat) and np.array_equal(li, ref.left_index)
    assert type(r.reduce()) is rk.Rotation
    with pytest.raises(rk.FrameMismatchError):
        r.reduce(right=G)  # ᴬR_B ⊗ ᴬR_A: the inner frames differ
    with pytest.raises(TypeError, match="left must be a Rotation"):
        r.reduce(G.as_quat_wxyz())
    with pytest.raises(ValueError, match="Rotation.create_group: .*Group order must be positive"):
        rk.Rotation.create_group("C0")
