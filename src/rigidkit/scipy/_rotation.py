"""``Rotation`` and ``Slerp`` with scipy.spatial.transform's interface, over
rigidkit's functional API.

The names, signatures, argument orders, defaults, return types, error types
and messages and warnings are those of scipy 1.17's
``scipy.spatial.transform.Rotation`` and ``Slerp`` (read there; none of its
code is used), so that ``from rigidkit.scipy import Rotation`` is the one
line a scipy user changes.  Every number comes from a rigidkit function
(``quat_mul``, ``quat_apply``, ``euler_from_quat``, ``align_vectors``,
``quat_pow``, ...): this module converts scipy's conventions (scalar-last
quaternions, ``from_euler(seq, angles)``, ``r1 * r2``) and checks scipy's
argument rules, and does no maths of its own.

What is stored: ``_q``, the quaternions of the batch, scalar first
(w, x, y, z) as rigidkit's functions take them, shape ``shape + (4,)``;
a single rotation has shape ``()`` (``_q.ndim == 1``).  Like scipy's, the
stored quaternion keeps the sign it was given (``as_quat(canonical=False)``
returns it) and products keep their sign.  NumPy input is read as float64,
as scipy does.  The hot paths (construction, conversions, ``*``, ``apply``)
call the compiled gufuncs through ``rigidkit._dispatch.call`` directly, as
rigidkit's own wrappers do, and fall back to the public function only to
raise its named error.

Where the two differ on purpose (see ``DEVIATIONS`` in
``rigidkit.scipy``): rigidkit's Euler angles are exact near and at gimbal
lock (scipy's are not), conversions that produce a quaternion return the
canonical one (w ≥ 0), and ``align_vectors`` raises on a set of vectors that
does not determine the rotation instead of warning.

Examples
--------
>>> import numpy as np
>>> from rigidkit.scipy import Rotation, Slerp
>>> keys = Rotation.from_euler("z", [[0.0], [90.0]], degrees=True)
>>> Slerp([0.0, 1.0], keys)(0.5).as_euler("zyx", degrees=True).round(9) + 0.0
array([45.,  0.,  0.])
>>> Rotation.from_quat([0.0, 0.0, 1.0, 1.0]).as_quat().round(6)   # scalar last, normalised
array([0.      , 0.      , 0.707107, 0.707107])
"""

from __future__ import annotations

import warnings

import numpy as np

import rigidkit as _rk

from .. import _dispatch, _registry
from .._kernels._gufuncs import EULER_SEQUENCE_CODES
from .. import alignment as _al
from .. import axis_angle as _aa
from .. import euler as _eu
from .. import matrices as _mx
from .. import quaternions as _qt

__all__ = ["Rotation", "Slerp"]

_call = _dispatch.call
_trap, _untrap = _dispatch.trap_invalid, _dispatch.untrap
_Invalid = _dispatch.InvalidInput
_ROWS = _registry.ROWS
_ndarray = np.ndarray
_f64 = np.float64

# Index arrays that reorder the last axis: scalar-last -> scalar-first and back.
_TO_WXYZ = np.array([3, 0, 1, 2])
_TO_XYZW = np.array([1, 2, 3, 0])

_uf_from_xyzw = _ROWS["quat_from_xyzw"].uf
_xp_from_xyzw = _ROWS["quat_from_xyzw"].xp
_uf_to_xyzw = _ROWS["quat_to_xyzw"].uf
_uf_normalize = _ROWS["quat_normalize"].uf
_xp_normalize = _ROWS["quat_normalize"].xp
_uf_mul = _ROWS["quat_mul"].uf
_xp_mul = _ROWS["quat_mul"].xp
_uf_apply = _ROWS["quat_apply"].uf
_xp_apply = _ROWS["quat_apply"].xp
_uf_conj = _ROWS["quat_conj"].uf
_xp_conj = _ROWS["quat_conj"].xp
_uf_matrix = _ROWS["matrix_from_quat"].uf
_xp_matrix = _ROWS["matrix_from_quat"].xp
_uf_axis_angle = _ROWS["axis_angle_from_quat"].uf
_xp_axis_angle = _ROWS["axis_angle_from_quat"].xp
_uf_canonical = _ROWS["quat_canonical"].uf
_xp_canonical = _ROWS["quat_canonical"].xp

_r = _ROWS["quat_from_euler"]
_EULER_TO_QUAT = {False: (_r.uf, _r.xp), True: (_r.uf_deg, _r.xp_deg)}
_r = _ROWS["euler_from_quat"]
_QUAT_TO_EULER = {False: (_r.uf, _r.xp), True: (_r.uf_deg, _r.xp_deg)}
_r = _ROWS["quat_from_rotvec"]
_ROTVEC_TO_QUAT = {False: (_r.uf, _r.xp), True: (_r.uf_deg, _r.xp_deg)}
_r = _ROWS["rotvec_from_quat"]
_QUAT_TO_ROTVEC = {False: (_r.uf, _r.xp), True: (_r.uf_deg, _r.xp_deg)}
del _r
# The kernels' code of each three-axis sequence: the same 24 that scipy accepts
# (uppercase intrinsic, lowercase extrinsic, consecutive axes different).
_SEQ3 = {name: float(code) for name, code in EULER_SEQUENCE_CODES.items()}

# scipy reports gimbal lock when the middle angle is within 1e-7 rad of its
# singular value (its _get_angles); the layer warns by the same rule so that
# scipy code that catches the warning keeps working.  The angles themselves
# are rigidkit's, exact at and near the lock.
_SCIPY_LOCK_ANGLE = 1e-7
_LOCK_MESSAGE = (
    "Gimbal lock detected. Setting third angle to zero since it is not possible to uniquely determine all angles."
)


def _asarray(x):
    """NumPy input as float64 (scipy promotes every NumPy dtype to float64);
    another Array API library's array is kept (rigidkit dispatches it)."""
    if type(x) is _ndarray:
        return x if x.dtype is _DT64 or x.dtype == _f64 else x.astype(_f64)
    if hasattr(x, "__array_namespace__") and not isinstance(x, np.generic):
        return x
    return np.asarray(x, dtype=_f64)


_DT64 = np.dtype(np.float64)


def _reorder(q, order):
    if isinstance(q, _ndarray):
        return q.take(order) if q.ndim == 1 else q.take(order, axis=-1)  # faster than q[..., order]
    k = int(order[0])  # both orders are a cyclic shift of the last axis
    xp = q.__array_namespace__()
    return xp.concat([q[..., k:], q[..., :k]], axis=-1)


# From this many quaternions on, as_quat reorders with the threaded kernel
# (quat_to_xyzw: about 2x np.take at N = 1e6 on one thread); below it np.take,
# whose call costs less.  Either copies the components exactly.
_KERNEL_REORDER = 4096


def _to_xyzw(q):
    """Stored (w, x, y, z) as a new (x, y, z, w) array, exactly."""
    if type(q) is _ndarray and q.size >= _KERNEL_REORDER:
        return _uf_to_xyzw(q)  # a stored quaternion is valid: no error state needed (_direct)
    return _reorder(q, _TO_XYZW)


def _from_xyzw(q):
    """Scalar-last input as unit (w, x, y, z), sign kept, in one pass
    (:func:`rigidkit.quat_from_xyzw`), or scipy's error."""
    try:
        return _call(_uf_from_xyzw, _xp_from_xyzw, q)
    except _Invalid:
        return _normalize(_reorder(q, _TO_WXYZ))  # raises the error below


def _normalize(q):
    """q/|q| (sign kept), or scipy's error."""
    try:
        return _call(_uf_normalize, _xp_normalize, q)
    except _Invalid:
        n = np.linalg.norm(np.asarray(q), axis=-1)
        if (n == 0).any():
            raise ValueError("Found zero norm quaternions in `quat`.") from None
        _qt.quat_normalize(q)  # raises rigidkit's named error (NaN, inf)
        raise  # pragma: no cover


def _new(q):
    r = object.__new__(Rotation)
    r._q = q
    return r


def _check_stored(q):
    """A NumPy ``_q`` that was not normalised here (``normalize=False``, a
    pickled state) must still be finite and non-zero: the conversions of a
    stored NumPy quaternion call the gufunc without the error state that
    turns a kernel's invalid flag into an exception (``_direct``), which
    holds only if no stored element is invalid.  Other backends go through
    ``_call`` every time and are kept as given."""
    if type(q) is _ndarray and q.size:
        if not np.isfinite(q).all():
            raise ValueError("Found non-finite quaternions in `quat`.")
        if (q == 0).all(axis=-1).any():
            raise ValueError("Found zero norm quaternions in `quat`.")
    return q


def _direct(uf, xpf, *qs):
    """``uf`` on stored quaternions: called straight when they are NumPy
    arrays (every stored NumPy quaternion is finite and non-zero, so no
    kernel can flag one: no error state is needed, and 0.3-0.6 µs is saved
    on a single rotation), through ``_call`` otherwise."""
    for q in qs:
        if type(q) is not _ndarray:
            return _call(uf, xpf, *qs)
    return uf(*qs)


def _broadcastable(s1, s2):
    return all(a == b or a == 1 or b == 1 for a, b in zip(s1[::-1], s2[::-1]))


def _check_seq3(seq):
    if not isinstance(seq, str) or len(seq) != 3:
        raise ValueError(f"Expected 3 axes, got {seq}.")
    _check_seq_letters(seq)


def _check_seq_letters(seq):
    intrinsic = all(c in "XYZ" for c in seq)
    extrinsic = all(c in "xyz" for c in seq)
    if not (intrinsic or extrinsic):
        raise ValueError(f"Expected axes from `seq` to be from ['x', 'y', 'z'] or ['X', 'Y', 'Z'], got {seq}")
    if any(a == b for a, b in zip(seq, seq[1:])):
        raise ValueError(f"Expected consecutive axes to be different, got {seq}")


def _as_index(indexer):
    """scipy indexes ``quat[indexer, ...]``: the quaternion axis is never indexed."""
    if isinstance(indexer, tuple):
        return indexer + ((slice(None),) if Ellipsis in indexer else (Ellipsis,))
    return (indexer, Ellipsis)


class Rotation:
    """Rotations in 3 dimensions, with scipy.spatial.transform.Rotation's
    interface (scalar-last quaternions, ``from_euler(seq, angles)``, ``*``
    composes), computed by rigidkit.

    See scipy's documentation for every method; the differences are listed
    in ``rigidkit.scipy.DEVIATIONS``.  Any batch shape is supported; a
    single rotation has ``shape == ()`` and ``single`` True.
    """

    __slots__ = ("_q",)

    def __init__(self, quat, normalize=True, copy=True, scalar_first=False):
        q = _asarray(quat)
        if q.shape[-1:] != (4,):
            raise ValueError(f"Expected `quat` to have shape (..., 4), got {tuple(q.shape)}.")
        if not scalar_first:
            if normalize:
                self._q = _from_xyzw(q)  # a new array
                return
            q = _reorder(q, _TO_WXYZ)  # a new array
        elif copy and not normalize:
            q = q.copy() if isinstance(q, _ndarray) else q.__array_namespace__().asarray(q, copy=True)
        self._q = _normalize(q) if normalize else _check_stored(q)

    # -- constructors ---------------------------------------------------------

    @staticmethod
    def from_quat(quat, *, scalar_first=False):
        """From quaternions, scalar last (x, y, z, w) unless ``scalar_first``;
        normalised, their sign kept (scipy's)."""
        if type(quat) is _ndarray and quat.dtype is _DT64 and not scalar_first and quat.shape[-1:] == (4,):
            # The common case, with _call inlined (a single rotation's
            # construction is about 1 µs of gufunc and little else).
            token = _trap()
            try:
                r = object.__new__(Rotation)
                r._q = _uf_from_xyzw(quat)
                return r
            except _Invalid:
                pass
            finally:
                _untrap(token)
        q = _asarray(quat)
        if q.shape[-1:] != (4,):
            raise ValueError(f"Expected `quat` to have shape (..., 4), got {tuple(q.shape)}.")
        r = object.__new__(Rotation)
        r._q = _normalize(q) if scalar_first else _from_xyzw(q)
        return r

    @staticmethod
    def from_matrix(matrix, *, assume_valid=False):
        """From rotation matrices (..., 3, 3).  A matrix that is not
        orthogonal is replaced by the nearest rotation
        (:func:`rigidkit.project_to_rotation`), as scipy does; a
        non-positive determinant is an error.  The quaternion is rigidkit's
        canonical one (w ≥ 0)."""
        M = _asarray(matrix)
        if M.ndim < 2 or tuple(M.shape[-2:]) != (3, 3):
            raise ValueError(f"Expected `matrix` to have shape (..., 3, 3), got {tuple(M.shape)}")
        if assume_valid:
            # scipy skips its orthogonality test: rigidkit's is skipped by a
            # tolerance no matrix exceeds.
            return _new(_pivot_sign(_qt.quat_from_matrix(M, tol=1e300)))
        try:
            # scipy uses a matrix as given when its Gram matrix is within
            # 1e-12 of I (rigidkit's rotation test with that tolerance, which
            # also requires det > 0), and its nearest rotation (the
            # orthogonal polar factor: project_to_rotation) otherwise.
            return _new(_pivot_sign(_qt.quat_from_matrix(M, tol=1e-12)))
        except ValueError:
            pass
        det = np.linalg.det(np.asarray(M))
        bad = ~(det > 0)
        if bad.any():
            ind = int(np.flatnonzero(bad)[0])
            flat = np.asarray(M).reshape(-1, 3, 3)
            raise ValueError(
                "Non-positive determinant (left-handed or null coordinate frame) in "
                f"rotation matrix {ind}: {flat[ind]}."
            )
        return _new(_pivot_sign(_qt.quat_from_matrix(_mx.project_to_rotation(M))))

    @staticmethod
    def from_rotvec(rotvec, degrees=False):
        """From rotation vectors (..., 3) (radians unless ``degrees``)."""
        v = _asarray(rotvec)
        if v.shape[-1:] != (3,):
            raise ValueError(f"Expected `rot_vec` to have shape (..., 3), got {tuple(v.shape)}")
        uf, xf = _ROTVEC_TO_QUAT[bool(degrees)]
        try:
            q = _call(uf, xf, v)
        except _Invalid:
            q = _aa.quat_from_rotvec(v, degrees=bool(degrees))  # raises its named error
        return _new(q)

    @staticmethod
    def from_mrp(mrp):
        """From modified Rodrigues parameters (..., 3)."""
        p = _asarray(mrp)
        if p.shape[-1:] != (3,):
            raise ValueError(f"Expected `mrp` to have shape (..., 3), got {tuple(p.shape)}")
        q = _qt.quat_from_mrp(p)
        # scipy's quaternion of an MRP of norm > 1 (the shadow set) has w < 0;
        # rigidkit's is the canonical one of the same rotation: -q is scipy's.
        flip = np.sum(np.asarray(p) ** 2, axis=-1) > 1
        return _new(np.where(flip[..., None], -q, q) if flip.any() else q)

    @staticmethod
    def from_euler(seq, angles, degrees=False):
        """From Euler angles about 1 to 3 axes: ``seq`` uppercase intrinsic,
        lowercase extrinsic, as scipy's; angles (..., len(seq)), or (...)
        for one axis."""
        code = _SEQ3.get(seq) if type(seq) is str else None
        if code is not None and type(angles) is _ndarray and angles.dtype is _DT64 and angles.shape[-1:] == (3,):
            # The common case: the gufunc, as quat_from_euler calls it.
            uf, xf = _EULER_TO_QUAT[bool(degrees)]
            try:
                return _new(_call(uf, xf, angles, code))
            except _Invalid:
                pass  # quat_from_euler below names the problem
        if not isinstance(seq, str) or not 1 <= len(seq) <= 3:
            raise ValueError(f"Expected axis specification to be a non-empty string of up to 3 characters, got {seq}")
        _check_seq_letters(seq)
        a = _asarray(angles)
        n = len(seq)
        if a.ndim == 0:
            a = a[None]  # scipy: at least 1-d, the last axis the sequence's
        if a.ndim == 0 or a.shape[-1] != n:
            raise ValueError(
                "Expected last dimension of `angles` to match number of sequence axes "
                f"specified, got {a.shape[-1] if a.ndim else 0}."
            )
        if n < 3:
            # A shorter sequence is a three-axis one with zero angles on the
            # axes it lacks: exact, since a zero angle is the identity.
            lower = seq.lower()
            extra = "".join(c for c in "xyz" if c not in lower)[: 3 - n] if n == 2 else (
                "".join(c for c in "xyz" if c != lower)
            )
            seq = seq + (extra.upper() if seq.isupper() else extra)
            a = np.concatenate([np.asarray(a), np.zeros(a.shape[:-1] + (3 - n,))], axis=-1)
        return _new(_eu.quat_from_euler(a, seq, degrees=bool(degrees)))

    @staticmethod
    def from_davenport(axes, order, angles, degrees=False):
        """From Davenport angles about 1 to 3 axes (consecutive axes
        orthogonal), ``order`` 'e'/'extrinsic' or 'i'/'intrinsic':
        :func:`rigidkit.quat_from_davenport` for three axes; fewer axes are
        the product of their elementary rotations
        (:func:`rigidkit.quat_from_axis_angle`, :func:`rigidkit.quat_mul`)."""
        extrinsic = _davenport_order(order)
        ax = np.asarray(axes, dtype=_f64)
        if ax.shape[-1:] != (3,):
            raise ValueError("Axes must be vectors of length 3.")
        ax = ax[None, :] if ax.ndim == 1 else ax
        k = ax.shape[-2]
        if k > 3:
            raise ValueError(f"Expected up to 3 axes, got {k}")
        _check_orthogonal(ax)
        a = np.asarray(angles, dtype=_f64)
        a = a[None] if a.ndim == 0 else a  # scipy: at least 1-d, the last axis the axes'
        if a.shape[-1] != k:
            raise ValueError(
                f"Expected `angles` to match number of axes, got {a.shape} angles and {ax.shape} axes."
            )
        if degrees:
            a = np.deg2rad(a)
        if k == 3:
            order = "extrinsic" if extrinsic else "intrinsic"
            return _new(_per_axes(lambda x, aa: _rk.quat_from_davenport(aa, x, order), ax, a, 1, 4))
        q = _qt.quat_from_axis_angle(a[..., 0], ax[..., 0, :])
        for i in range(1, k):
            qi = _qt.quat_from_axis_angle(a[..., i], ax[..., i, :])
            q = _qt.quat_mul(qi, q) if extrinsic else _qt.quat_mul(q, qi)
        return _new(q)

    @staticmethod
    def identity(num=None, *, shape=None):
        """The identity: one (``num`` and ``shape`` None), ``num`` of them,
        or a batch of ``shape``."""
        if num is not None and shape is not None:
            raise ValueError("Only one of `num` or `shape` can be specified.")
        shape = _batch_shape(num, shape)
        return _new(_qt.quat_identity(shape))

    @staticmethod
    def random(num=None, rng=None, *, shape=None, random_state=None):
        """Uniformly distributed rotations: the direction of a quaternion of
        four independent standard normal components is uniform on S³
        (Shoemake, Graphics Gems III, 1992), drawn as scipy draws it, so the
        same ``rng`` gives scipy's rotations."""
        if num is not None and shape is not None:
            raise ValueError("Only one of `num` or `shape` can be specified.")
        if random_state is not None:
            if rng is not None:
                raise TypeError("random() got both `rng` and `random_state`")
            rng = random_state
        shape = _batch_shape(num, shape)
        if isinstance(rng, (np.random.Generator, np.random.RandomState)):
            gen = rng
        else:
            gen = np.random.default_rng(rng)
        sample = gen.normal(size=shape + (4,))
        return Rotation(sample, normalize=True, copy=False)

    @staticmethod
    def concatenate(rotations):
        """One Rotation of the rotations of ``rotations`` (a Rotation or an
        iterable of them), along the first axis."""
        if isinstance(rotations, Rotation):
            return _new(_copy(rotations._q))
        rotations = list(rotations)
        if not all(isinstance(x, Rotation) for x in rotations):
            raise TypeError("input must contain Rotation objects only")
        qs = [x._q[None, :] if x._q.ndim == 1 else x._q for x in rotations]
        if all(isinstance(q, _ndarray) for q in qs):
            return _new(np.concatenate(qs, axis=0))
        xp = qs[0].__array_namespace__()
        return _new(xp.concat(qs, axis=0))

    @staticmethod
    def align_vectors(a, b, weights=None, return_sensitivity=False):
        """The rotation that best maps ``b`` onto ``a`` (Wahba's problem),
        its RSSD and optionally the sensitivity matrix:
        :func:`rigidkit.align_vectors`, with scipy's argument checks."""
        a0, b0 = _asarray(a), _asarray(b)
        a2 = a0[None, :] if a0.ndim == 1 else a0
        b2 = b0[None, :] if b0.ndim == 1 else b0
        if a2.shape[-1] != 3:
            raise ValueError(f"Expected input `a` to have shape (3,) or (N, 3), got {tuple(a0.shape)}")
        if b2.shape[-1] != 3:
            raise ValueError(f"Expected input `b` to have shape (3,) or (N, 3), got {tuple(b0.shape)}")
        if a2.shape != b2.shape:
            raise ValueError(
                "Expected inputs `a` and `b` to have same shapes"
                f", got {tuple(a0.shape)} and {tuple(b0.shape)} respectively."
            )
        if a2.ndim != 2:
            raise ValueError(
                "Expected inputs `a` and `b` to have shape (3,) or (N, 3), got "
                f"{tuple(a0.shape)} and {tuple(b0.shape)} respectively."
            )
        n = a2.shape[0]
        if weights is not None:
            w = _asarray(weights)
            w = w[None] if w.ndim == 0 else w
            if w.ndim != 1:
                raise ValueError(f"Expected `weights` to be 1 dimensional, got shape {tuple(w.shape)}.")
            if n > 1 and w.shape[0] != n:
                raise ValueError(
                    "Expected `weights` to have number of values equal to number of input "
                    f"vectors, got {w.shape[0]} values and {n} vectors."
                )
            if (np.asarray(w) < 0).any():
                raise ValueError("`weights` may not contain negative values")
            n_inf = int(np.isinf(np.asarray(w)).sum())
            if n_inf > 1:
                raise ValueError("Only one infinite weight is allowed")
            if n_inf == 1 and return_sensitivity:
                raise ValueError("Cannot return sensitivity matrix with an infinite weight or one vector pair")
            weights = w
        else:
            n_inf = 0
        if return_sensitivity and n == 1:
            raise ValueError("Cannot return sensitivity matrix with an infinite weight or one vector pair")
        if n == 1 or n_inf == 1:
            # The primary pair is aligned exactly: a zero vector there has no direction.
            k = 0 if n == 1 else int(np.flatnonzero(np.isinf(np.asarray(weights)))[0])
            if not (np.asarray(a2[k]).any() and np.asarray(b2[k]).any()):
                raise ValueError("Cannot align zero length primary vectors")
        fit = _al.align_vectors(a2, b2, weights, bool(return_sensitivity))
        rssd = fit.rssd
        if isinstance(rssd, np.ndarray) and rssd.ndim == 0:
            rssd = rssd[()]
        if return_sensitivity:
            return _new(_pivot_sign(fit.quat)), rssd, fit.sensitivity
        return _new(_pivot_sign(fit.quat)), rssd

    # -- readers --------------------------------------------------------------

    def as_quat(self, canonical=False, *, scalar_first=False):
        """Quaternions (..., 4), scalar last (x, y, z, w) unless
        ``scalar_first``; with ``canonical`` the one with w ≥ 0
        (:func:`rigidkit.quat_canonical`), else as stored."""
        q = self._q
        if canonical:
            q = _call(_uf_canonical, _xp_canonical, q)
            return q if scalar_first else _to_xyzw(q)
        if scalar_first:
            return _copy(q)
        return _to_xyzw(q)

    def as_matrix(self):
        """Rotation matrices (..., 3, 3)."""
        return _direct(_uf_matrix, _xp_matrix, self._q)

    def as_rotvec(self, degrees=False):
        """Rotation vectors (..., 3), norm in [0, π] (degrees: [0, 180])."""
        uf, xf = _QUAT_TO_ROTVEC[bool(degrees)]
        return _direct(uf, xf, self._q)

    def as_mrp(self):
        """Modified Rodrigues parameters (..., 3), norm ≤ 1."""
        return _qt.mrp_from_quat(self._q)

    def as_euler(self, seq, degrees=False, *, suppress_warnings=False):
        """Euler angles (..., 3) in ``seq`` (3 axes): rigidkit's, exact in
        every regime; at gimbal lock the third angle is 0 and a UserWarning
        is emitted (unless ``suppress_warnings``)."""
        code = _SEQ3.get(seq) if type(seq) is str else None
        if code is None:
            _check_seq3(seq)
        uf, xf = _QUAT_TO_EULER[bool(degrees)]
        try:
            angles = _call(uf, xf, self._q, code)
        except _Invalid:
            angles = _eu.euler_from_quat(self._q, seq, degrees=bool(degrees))  # raises its named error
        if not suppress_warnings:
            _warn_lock(angles, seq, degrees)
        return angles

    def as_davenport(self, axes, order, degrees=False, *, suppress_warnings=False):
        """Davenport angles (..., 3) about the three ``axes`` (rows;
        consecutive ones orthogonal): :func:`rigidkit.davenport_from_quat`,
        exact in every regime.  At gimbal lock
        (:func:`rigidkit.davenport_solutions`' status) a UserWarning is
        emitted unless ``suppress_warnings``."""
        extrinsic = _davenport_order(order)
        ax = np.asarray(axes, dtype=_f64)
        if ax.ndim < 2 or ax.shape[-2] != 3:
            raise ValueError(f"Expected 3 axes, got {ax.shape}.")
        if ax.shape[-1] != 3:
            raise ValueError("Axes must be vectors of length 3.")
        _check_orthogonal(ax)
        order = "extrinsic" if extrinsic else "intrinsic"
        q = self._q
        angles = _per_axes(lambda x, qq: _rk.davenport_from_quat(qq, x, order, degrees=bool(degrees)), ax, q, 1, 3)
        if not suppress_warnings:
            st = _per_axes(lambda x, RR: _rk.davenport_solutions(RR, x, order).status, ax, self.as_matrix(), 2, None)
            if (np.asarray(st) == int(_rk.Status.GIMBAL_LOCK)).any():
                warnings.warn(_LOCK_MESSAGE, UserWarning, stacklevel=2)
        return angles

    def magnitude(self):
        """The rotation angle of each element, in [0, π]."""
        return _direct(_uf_axis_angle, _xp_axis_angle, self._q)[0]

    # -- group operations -----------------------------------------------------

    def apply(self, vectors, inverse=False):
        """Rotate ``vectors`` (..., 3) (by the inverse if ``inverse``);
        batch shapes broadcast."""
        v = _asarray(vectors)
        if v.shape[-1:] != (3,):
            raise ValueError(f"Expected input of shape (..., 3), got {tuple(v.shape)}.")
        q = self._q
        if inverse:
            q = _direct(_uf_conj, _xp_conj, q)
        try:
            return _call(_uf_apply, _xp_apply, q, v)
        except ValueError:
            if not _broadcastable(q.shape[:-1], v.shape[:-1]):
                raise ValueError(
                    f"Cannot broadcast {tuple(q.shape[:-1])} rotations to {tuple(v.shape[:-1])} vectors."
                ) from None
            raise

    def __mul__(self, other):
        if not isinstance(other, Rotation):
            return NotImplemented
        p, q = self._q, other._q
        try:
            r = _direct(_uf_mul, _xp_mul, p, q)
        except ValueError:
            if not _broadcastable(p.shape[:-1], q.shape[:-1]):
                raise ValueError(
                    f"Cannot broadcast {tuple(p.shape[:-1])} rotations in first to "
                    f"{tuple(q.shape[:-1])} rotations in second object."
                ) from None
            raise
        out = object.__new__(Rotation)
        out._q = _direct(_uf_normalize, _xp_normalize, r)  # as scipy: the product renormalised
        return out

    def __pow__(self, n, modulus=None):
        if modulus is not None:
            raise NotImplementedError("modulus not supported")
        if not isinstance(n, (int, float, np.integer, np.floating)):
            n = _asarray(n)
            if n.shape == (1,):
                n = n[0]
            elif n.ndim != 0:
                raise ValueError("Array exponent must be a scalar")
        q = self._q
        if n == 0:
            return _new(_qt.quat_identity(q.shape[:-1]))
        if n == 1:
            return _new(_copy(q))
        if n == -1:
            return _new(_call(_uf_conj, _xp_conj, q))
        # scipy's power is from_rotvec(n * as_rotvec()): the rotation of
        # quat_pow, canonical as from_rotvec's.
        return _new(_qt.quat_canonical(_qt.quat_pow(q, n)))

    def inv(self):
        """The inverse rotations (the conjugates, sign kept)."""
        return _new(_direct(_uf_conj, _xp_conj, self._q))

    def approx_equal(self, other, atol=None, degrees=False):
        """Whether each rotation is within the angle ``atol`` (default 1e-8
        rad) of ``other``'s."""
        if atol is None:
            if degrees:
                warnings.warn("atol must be set to use the degrees flag, defaulting to 1e-8 radians.", stacklevel=2)
            atol = 1e-8
        elif degrees:
            atol = np.deg2rad(atol)
        p, q = self._q, other._q
        if not _broadcastable(p.shape, q.shape):
            raise ValueError(
                f"Expected broadcastable shapes in both rotations, got {tuple(p.shape[:-1])} "
                f"rotations in first and {tuple(q.shape[:-1])} rotations in second object."
            )
        d = _qt.quat_mul(q, _qt.quat_conj(p))
        return _aa.axis_angle_from_quat(d)[0] < atol

    def mean(self, weights=None, axis=None):
        """The mean rotation (chordal L2, :func:`rigidkit.quat_mean`) over
        ``axis`` (all axes by default)."""
        q = self._q
        batch = tuple(q.shape[:-1])
        if q.ndim == 1:
            q = q[None, :]
            batch = (1,)
        if batch[0] == 0:
            raise ValueError("Mean of an empty rotation set is undefined.")
        nd = len(batch)
        if axis is None:
            axis = tuple(range(nd))
        elif isinstance(axis, (int, np.integer)) and not isinstance(axis, bool):
            axis = (int(axis),)
        if not isinstance(axis, tuple):
            raise ValueError("`axis` must be None, int, or tuple of ints.")
        if axis != () and (min(axis) < -nd or max(axis) > nd - 1):
            raise ValueError(f"axis {axis} is out of bounds for rotation with shape {batch}.")
        axis = tuple(sorted(set(a % nd for a in axis)))
        if weights is not None:
            w = np.asarray(weights, dtype=_f64)
            if (w < 0).any():
                raise ValueError("`weights` must be non-negative.")
            if not _broadcastable(batch, w.shape) or w.ndim > nd:
                raise ValueError(
                    "Expected `weights` to be broadcastable to rotation shape, got shape "
                    f"{w.shape} for {batch} rotations."
                )
            w = np.broadcast_to(w, batch)
        else:
            w = None
        keep = tuple(i for i in range(nd) if i not in axis)
        order = keep + axis
        qa = np.moveaxis(np.asarray(q), order + (nd,), tuple(range(nd + 1)))
        kept_shape = tuple(batch[i] for i in keep)
        qa = qa.reshape(kept_shape + (-1, 4))
        wa = None if w is None else np.moveaxis(w, order, tuple(range(nd))).reshape(kept_shape + (-1,))
        out = np.empty(kept_shape + (4,))
        for idx in np.ndindex(*kept_shape):
            out[idx] = _qt.quat_mean(qa[idx], None if wa is None else wa[idx])
        return _new(out)

    def reduce(self, left=None, right=None, return_indices=False):
        """The rotation ``l * self * r`` of smallest angle over the
        rotations l of ``left`` and r of ``right`` (scipy's reduction by a
        symmetry group): :func:`rigidkit.quat_reduce`."""
        if left is None and right is None:
            reduced = _new(_copy(self._q))
            return (reduced, None, None) if return_indices else reduced
        lq = None if left is None else _atleast_2d(left._q)
        rq = None if right is None else _atleast_2d(right._q)
        red = _rk.quat_reduce(self._q, left=lq, right=rq)
        rot = _new(red.quat)
        if return_indices:
            return (rot, red.left_index if left is not None else None, red.right_index if right is not None else None)
        return rot

    @classmethod
    def create_group(cls, group, axis="Z"):
        """The rotations of a point group: 'I', 'O', 'T', 'Cn' or 'Dn' (n ≥ 1)
        with its main axis ``axis``: :func:`rigidkit.quat_group`."""
        if not isinstance(group, str):
            raise ValueError("`group` argument must be a string")
        permitted = ["x", "y", "z", "X", "Y", "Z"]
        if axis not in permitted:
            raise ValueError("`axis` must be one of " + ", ".join(permitted))
        if not (group in ("I", "O", "T") or (group[:1] in ("C", "D") and group[1:].isdigit())):
            raise ValueError("`group` must be one of 'I', 'O', 'T', 'Dn', 'Cn'")
        if group[:1] in ("C", "D") and int(group[1:]) < 1:
            raise ValueError("Group order must be positive")
        return _new(_rk.quat_group(group, axis.lower()))

    # -- container protocol -----------------------------------------------------

    @property
    def _quat(self):
        # scipy's private attribute, which some of its tests read for the
        # array type: the quaternions scalar last.
        return _to_xyzw(self._q)

    @property
    def single(self):
        """Whether this is one rotation (shape ``()``)."""
        return self._q.ndim == 1

    @property
    def shape(self):
        """The batch shape (``()`` for a single rotation)."""
        return tuple(self._q.shape[:-1])

    def __bool__(self):
        return True

    def __len__(self):
        if self._q.ndim == 1:
            raise TypeError("Single rotation has no len().")
        return self._q.shape[0]

    def __getitem__(self, indexer):
        q = self._q
        if q.ndim == 1:
            raise TypeError("Single rotation is not subscriptable.")
        if isinstance(indexer, _ndarray) and indexer.dtype.kind in "iu" and q.shape[0] == 0:
            raise IndexError("cannot do a non-empty take from an empty axes.")
        return _new(_copy(q[_as_index(indexer)]))

    def __setitem__(self, indexer, value):
        q = self._q
        if q.ndim == 1:
            raise TypeError("Single rotation is not subscriptable.")
        if not isinstance(value, Rotation):
            raise TypeError("value must be a Rotation object")
        q[_as_index(indexer)] = value._q

    def __iter__(self):
        if self._q.ndim == 1:
            raise TypeError("Single rotation is not iterable.")
        for i in range(self._q.shape[0]):
            yield _new(self._q[i])

    def __getstate__(self):
        return (self._q,)

    def __setstate__(self, state):
        self._q = _check_stored(_copy(state[0]))

    def __copy__(self):
        return _new(_copy(self._q))

    def __deepcopy__(self, memo):
        return _new(_copy(self._q))

    def __repr__(self):
        m = f"{self.as_matrix()!r}".splitlines()
        m[1:] = [" " * 21 + line for line in m[1:]]
        return "Rotation.from_matrix(" + "\n".join(m) + ")"


def _copy(q):
    if isinstance(q, _ndarray):
        return q.copy()
    return q.__array_namespace__().asarray(q, copy=True)


def _pivot_sign(q):
    """scipy's quaternion of a matrix (Shepperd's method) has its largest
    component positive, where rigidkit's canonical one has w ≥ 0: the same
    rotation, and this picks scipy's sign."""
    if q.ndim == 1:
        w, x, y, z = q.tolist()  # w >= 0: the largest is negative iff min(x, y, z) < -max
        return -q if min(x, y, z) < -max(w, x, y, z) else q
    k = np.abs(q).argmax(axis=-1)[..., None]
    neg = np.take_along_axis(q, k, axis=-1) < 0
    return np.where(neg, -q, q)


def _atleast_2d(q):
    return q[None, :] if q.ndim == 1 else q


def _per_axes(f, axes, data, core, out_core):
    """``f(axes, data)`` where rigidkit's Davenport functions take one (3, 3)
    set of axes per call and scipy's take a batch (..., 3, 3) that
    broadcasts with the data's batch: one call per set of axes."""
    if axes.ndim == 2:
        return f(axes, data)
    data = np.asarray(data)
    batch = np.broadcast_shapes(axes.shape[:-2], data.shape[: data.ndim - core])
    ax = np.broadcast_to(axes, batch + (3, 3))
    d = np.broadcast_to(data, batch + data.shape[data.ndim - core :])
    out = None
    for idx in np.ndindex(*batch):
        r = np.asarray(f(ax[idx], d[idx]))
        if out is None:
            out = np.empty(batch + r.shape, dtype=r.dtype)
        out[idx] = r
    if out is None:  # an empty batch
        out = np.empty(batch + ((out_core,) if out_core else ()))
    return out


def _davenport_order(order):
    """True for extrinsic, False for intrinsic, scipy's error otherwise."""
    if order in ("e", "extrinsic"):
        return True
    if order in ("i", "intrinsic"):
        return False
    raise ValueError(
        "order should be 'e'/'extrinsic' for extrinsic sequences or 'i'/"
        f"'intrinsic' for intrinsic sequences, got {order}"
    )


def _check_orthogonal(axes):
    """scipy's rule for Davenport axes: consecutive ones orthogonal to 1e-7
    (of the unit vectors' dot product)."""
    n = np.linalg.norm(axes, axis=-1, keepdims=True)
    u = axes / n
    dots = np.abs(np.sum(u[..., :-1, :] * u[..., 1:, :], axis=-1))
    if (dots > 1e-7).any():
        raise ValueError("Consecutive axes must be orthogonal.")


def _batch_shape(num, shape):
    if shape is None:
        return () if num is None else (num,)
    if isinstance(shape, (int, np.integer)) and not isinstance(shape, bool):
        return (int(shape),)
    if isinstance(shape, tuple) and all(isinstance(s, (int, np.integer)) for s in shape):
        return tuple(int(s) for s in shape)
    raise ValueError("`shape` must be an int or a tuple of ints.")


# (lower bound, upper bound) of the middle angle outside which scipy warns,
# for (proper Euler?, degrees?).
_LOCK_BOUNDS = {
    (True, False): (_SCIPY_LOCK_ANGLE, np.pi - _SCIPY_LOCK_ANGLE),
    (True, True): (np.rad2deg(_SCIPY_LOCK_ANGLE), 180.0 - np.rad2deg(_SCIPY_LOCK_ANGLE)),
    (False, False): (_SCIPY_LOCK_ANGLE - np.pi / 2, np.pi / 2 - _SCIPY_LOCK_ANGLE),
    (False, True): (np.rad2deg(_SCIPY_LOCK_ANGLE) - 90.0, 90.0 - np.rad2deg(_SCIPY_LOCK_ANGLE)),
}


def _warn_lock(angles, seq, degrees):
    """scipy's gimbal-lock warning, by scipy's rule: the middle angle within
    1e-7 rad of ±π/2 (Tait–Bryan) or of 0 or π (proper Euler).  Two
    reductions over the middle angles, no temporaries."""
    lo_ok, hi_ok = _LOCK_BOUNDS[(seq[0] == seq[2], bool(degrees))]
    if angles.ndim == 1:
        lo = hi = float(angles[1])
    else:
        mid = angles[..., 1]
        if mid.size == 0:
            return
        lo, hi = float(mid.min()), float(mid.max())
    if lo <= lo_ok or hi >= hi_ok:
        warnings.warn(_LOCK_MESSAGE, UserWarning, stacklevel=3)


class Slerp:
    """Spherical linear interpolation of rotations at strictly increasing
    times (scipy's ``Slerp``), by :func:`rigidkit.quat_interpolate`: on each
    interval the shorter arc between its two key rotations, at constant
    angular speed."""

    def __init__(self, times, rotations):
        if not isinstance(rotations, Rotation):
            raise TypeError("`rotations` must be a `Rotation` instance.")
        if rotations.single or len(rotations) <= 1:
            raise ValueError("`rotations` must be a sequence of at least 2 rotations.")
        q = rotations._q
        if q.ndim > 2:
            raise ValueError("Rotations with more than 1 leading dimension are not supported.")
        times = np.asarray(times, dtype=_f64)
        if times.ndim != 1:
            raise ValueError(f"Expected times to be specified in a 1 dimensional array, got {times.ndim} dimensions.")
        if times.shape[0] != len(rotations):
            raise ValueError(
                "Expected number of rotations to be equal to number of timestamps given, "
                f"got {len(rotations)} rotations and {times.shape[0]} timestamps."
            )
        self.times = times
        self.timedelta = np.diff(times)
        if np.any(self.timedelta <= 0):
            raise ValueError("Times must be in strictly increasing order.")
        self.rotations = rotations[:-1]
        self._keys = _copy(q)

    def __call__(self, times):
        t = np.asarray(times, dtype=_f64)
        if t.ndim > 1:
            raise ValueError("`times` must be at most 1-dimensional.")
        if t.size and not ((t >= self.times[0]) & (t <= self.times[-1])).all():
            raise ValueError(
                f"Interpolation times must be within the range [{self.times[0]}, {self.times[-1]}], both inclusive."
            )
        return _new(_qt.quat_interpolate(self.times, self._keys, t))
