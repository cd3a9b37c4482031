"""Dask beyond one chunk-by-chunk gufunc call (issue 13, item 5).

tests/test_backends.py checks that the gufuncs stay lazy on Dask and give
the NumPy bits; tests/test_coverage.py that every public function and
method returns Dask arrays and computes nothing on the way.  Here: the
functions that need more than one element at a time (an SVD of a whole 3×3
block, a reduction over the batch, a search in the key times), their errors
when the graph runs, core axes split by an earlier operation, and a
pipeline on a ``dask.distributed`` cluster of worker processes (the gufuncs
travel to them by name).
"""

from __future__ import annotations

import pickle

import numpy as np
import pytest

import rigidkit as rk
from rigidkit import Point, Pose, Rotation, Vector
from rigidkit._registry import ROWS

da = pytest.importorskip("dask.array")


def _clustered(rng, n):
    """n rotations within 0.35 rad of one another (a well-conditioned mean)."""
    base = rk.quat_from_rotvec(rng.normal(size=3))
    return rk.quat_mul(base, rk.quat_from_rotvec(rng.uniform(-0.2, 0.2, (n, 3))))


def _eps(dtype=np.float64):
    return float(np.finfo(dtype).eps)


# --------------------------------------------------------------------------
# Whole-block functions: lazy, and the NumPy answer.
# --------------------------------------------------------------------------


def test_project_to_rotation_and_rank_block_by_block():
    rng = np.random.default_rng(1301)
    M = rng.normal(size=(10, 3, 3))
    M[3] = np.diag([1.0, 1.0, 0.0])  # rank 2
    d = da.from_array(M, chunks=(4, 3, 3))
    R = rk.project_to_rotation(d)
    R2, dist = rk.project_to_rotation(d, return_distance=True)
    rank = rk.numerical_rank(d)
    assert all(isinstance(x, da.Array) for x in (R, R2, dist, rank))
    assert rank.dtype == np.int8 and R.dtype == np.float64
    # Block by block through the same NumPy code: the same bits.
    assert R.compute().tobytes() == rk.project_to_rotation(M).tobytes()
    np.testing.assert_array_equal(rank.compute(), rk.numerical_rank(M))
    np.testing.assert_allclose(dist.compute(), rk.project_to_rotation(M, return_distance=True)[1], rtol=4 * _eps(), atol=0)


def test_numerical_rank_of_nan_raises_when_computed():
    M = np.stack([np.eye(3), np.full((3, 3), np.nan)])
    rank = rk.numerical_rank(da.from_array(M, chunks=(1, 3, 3)))  # lazy: no error yet
    with pytest.raises(ValueError, match="numerical_rank: .*NaN"):
        rank.compute()


def test_project_to_rotation_of_nan_is_nan():
    M = np.stack([np.eye(3), np.full((3, 3), np.inf)])
    R = rk.project_to_rotation(da.from_array(M, chunks=(1, 3, 3))).compute()
    assert R[0].tobytes() == np.eye(3).tobytes() and np.isnan(R[1]).all()


@pytest.mark.parametrize("weighted", [False, True])
@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_quat_mean_reduces_over_the_chunks(weighted, dtype):
    rng = np.random.default_rng(1302)
    q = _clustered(rng, 50).astype(dtype)
    w = rng.uniform(0.5, 2.0, 50) if weighted else None
    dq = da.from_array(q, chunks=(7, 4))
    dw = None if w is None else da.from_array(w, chunks=(9,))
    for weights in ({w} if w is None else (w, dw)):
        out = rk.quat_mean(dq, weights)
        assert isinstance(out, da.Array) and out.shape == (4,) and out.dtype == dtype
        got, want = out.compute(), rk.quat_mean(q, w)
        # Σ wᵢRᵢ summed in another order (chunk sums, then their sum): each
        # entry within n·eps of Σ|wᵢ|; the polar factor of a clustered sum
        # (condition Σwᵢ/(σ₂+σ₃) ≈ 1) moves the quaternion by as much.
        assert np.max(np.abs(got - want)) <= 50 * _eps(dtype)
    r = Rotation.from_quat_wxyz(dq).mean(None if w is None else dw)
    assert isinstance(r.as_quat_wxyz(), da.Array)


@pytest.mark.parametrize(
    "weights, match",
    [
        (lambda n: -np.ones(n), "non-negative"),
        (lambda n: np.zeros(n), "not all zero"),
        (lambda n: np.r_[np.nan, np.ones(n - 1)], "finite"),
    ],
)
def test_quat_mean_bad_weights_raise_when_computed(weights, match):
    q = _clustered(np.random.default_rng(1303), 6)
    out = rk.quat_mean(da.from_array(q, chunks=(3, 4)), da.from_array(weights(6), chunks=3))
    with pytest.raises(ValueError, match=match):
        out.compute()


def test_quat_mean_not_unique_and_invalid_raise_when_computed():
    two = rk.quat_from_axis_angle([0.0, np.pi], [0.0, 0.0, 1.0])  # half a turn apart, equal weights
    with pytest.raises(ValueError, match="not unique"):
        rk.quat_mean(da.from_array(two, chunks=(1, 4))).compute()
    bad = np.array([[1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0]])
    # (The gufunc's NaN for the zero quaternion comes with NumPy's warning.)
    with pytest.raises(ValueError, match="zero norm"), pytest.warns(RuntimeWarning, match="invalid value"):
        rk.quat_mean(da.from_array(bad, chunks=(1, 4))).compute()
    # What needs no values is checked at once, as for NumPy.
    with pytest.raises(ValueError, match="batch shape"):
        rk.quat_mean(da.from_array(two, chunks=(1, 4)), np.ones(3))
    with pytest.raises(ValueError, match="empty"):
        rk.quat_mean(da.zeros((0, 4), chunks=(1, 4)))


def test_quat_interpolate_chunk_by_chunk_of_t():
    rng = np.random.default_rng(1304)
    keys, times = rng.normal(size=(6, 4)), np.cumsum(rng.uniform(0.5, 1.5, 6))
    t = rng.uniform(times[0], times[-1], (9, 2))
    want = rk.quat_interpolate(times, keys, t)
    for args in (
        (times, keys, da.from_array(t, chunks=(4, 1))),
        (da.from_array(times, chunks=2), da.from_array(keys, chunks=(2, 2)), t),
    ):
        out = rk.quat_interpolate(*args)
        assert isinstance(out, da.Array) and out.shape == (9, 2, 4)
        assert out.compute().tobytes() == want.tobytes()
    r = Rotation.from_quat_wxyz(da.from_array(keys, chunks=(3, 4))).interpolate(times, da.from_array(t, chunks=(4, 2)))
    assert r.as_quat_wxyz().compute().tobytes() == want.tobytes()
    outside = rk.quat_interpolate(times, keys, da.from_array(t + times[-1], chunks=(4, 2)))
    with pytest.raises(ValueError, match=r"t must lie within \[\d"):
        outside.compute()


def test_core_axes_split_by_an_earlier_operation():
    """A stack of columns splits the new core axis into chunks of one;
    the next gufunc call merges it (core axes are at most 6 long)."""
    rng = np.random.default_rng(1305)
    R = rk.matrix_from_quat(rng.normal(size=(8, 4)))
    cols = [da.from_array(np.ascontiguousarray(R[..., i]), chunks=(3, 3)) for i in range(3)]
    out = rk.matrix_from_axes(*cols)
    assert isinstance(out, da.Array)
    assert out.compute().tobytes() == rk.matrix_from_axes(*(R[..., i] for i in range(3))).tobytes()
    q = da.from_array(rng.normal(size=(8, 4)), chunks=((3, 5), (1, 3)))  # a core axis in two chunks
    assert rk.quat_normalize(q).compute().tobytes() == rk.quat_normalize(q.compute()).tobytes()


def test_vectors_and_points_stay_lazy():
    rng = np.random.default_rng(1306)
    v, p = rng.normal(size=(10, 3)), rng.normal(size=(10, 3))
    dv, dp = da.from_array(v, chunks=(4, 3)), da.from_array(p, chunks=(4, 3))
    out = (Point(dp, "A") - Point(dv, "A")) * 2.0
    assert isinstance(out.coords, da.Array) and out.frame == "A"
    assert out.coords.compute().tobytes() == ((p - v) * 2.0).tobytes()
    n = Vector(da.from_array(rng.integers(-3, 3, (10, 3)), chunks=(4, 3)), "A").norm()
    assert isinstance(n, da.Array) and n.dtype == np.float64
    with pytest.raises(ValueError, match=r"shape \(\.\.\., 3\)"):
        Vector(da.zeros((4, 2), chunks=2))


# --------------------------------------------------------------------------
# dask.distributed: worker processes.
# --------------------------------------------------------------------------


def test_every_gufunc_pickles_by_name():
    """A gufunc travels to a worker process as a reference (module and
    name), so the worker uses its own compiled loop."""
    ufs = {u for r in ROWS.values() for u in (r.uf, r.uf_deg) if u is not None}
    assert ufs
    for uf in ufs:
        assert pickle.loads(pickle.dumps(uf)) is uf, uf.__name__
        assert len(pickle.dumps(uf)) < 200  # a reference, not a copy


def test_pipeline_on_a_local_cluster_of_processes():
    distributed = pytest.importorskip("distributed")
    rng = np.random.default_rng(1307)
    q, v, p = rng.normal(size=(40, 4)), rng.normal(size=(40, 3)), rng.normal(size=(40, 3))
    qc, w = _clustered(rng, 40), rng.uniform(0.5, 2.0, 40)
    dq, dv, dp = (da.from_array(a, chunks=(9, a.shape[1])) for a in (q, v, p))
    dqc, dw = da.from_array(qc, chunks=(9, 4)), da.from_array(w, chunks=9)

    def pipeline(q, v, p, qc, w):
        T = Pose(Rotation.from_quat_wxyz(q), p, frames=("W", "B"))
        moved = (T @ Point(v, "B")).coords
        R = rk.matrix_from_quat(q)
        euler = rk.euler_from_matrix(R, "ZYX")
        back = rk.matrix_from_euler(euler, "ZYX")
        xi = rk.transform_log(T.as_matrix())
        return moved, euler, back, xi, rk.project_to_rotation(R * 1.5), rk.quat_mean(qc, w)

    lazy = pipeline(dq, dv, dp, dqc, dw)
    assert all(isinstance(x, da.Array) for x in lazy)
    want = pipeline(q, v, p, qc, w)
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None, silence_logs=50
    ) as cluster, distributed.Client(cluster) as client:
        got = client.compute(list(lazy), sync=True)
        pids = client.run(lambda: __import__("os").getpid())
    assert len(set(pids.values())) == 2 and __import__("os").getpid() not in pids.values()
    for g, e in zip(got[:-1], want[:-1]):
        assert g.tobytes() == e.tobytes()  # the same gufuncs, element by element
    assert np.max(np.abs(got[-1] - want[-1])) <= 50 * _eps()  # a reduction in another order
