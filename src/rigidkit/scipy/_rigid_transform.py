"""``RigidTransform`` with scipy.spatial.transform's interface, over
rigidkit's functional API.

The names, signatures, defaults, return types and error types and messages
are those of scipy 1.17's ``scipy.spatial.transform.RigidTransform`` (read
there; none of its code is used).  Every number comes from a rigidkit
function (``transform_mul``, ``transform_inv``, ``transform_apply``,
``transform_exp``/``transform_log``, ``transform_from_dual_quat``,
``dual_quat_from_transform``, and :class:`rigidkit.scipy.Rotation` for the
rotation block): this module converts scipy's conventions (``tf1 * tf2``,
scalar-last dual quaternions by default, ``from_components(translation,
rotation)``) and checks scipy's argument rules, and does no maths of its own.

What is stored: ``_matrix``, the 4×4 matrices of the batch, shape
``shape + (4, 4)`` (scipy's attribute name, which its tests read); a single
transform has shape ``()``.  NumPy input is read as float64, as scipy does.

Where the two differ on purpose: ``from_dual_quat`` rejects a zero real part
(scipy silently takes the identity rotation), and ``as_dual_quat``'s real
part is the canonical quaternion (w ≥ 0) where scipy's has the sign of its
matrix-to-quaternion conversion (the same transform).

Examples
--------
>>> import numpy as np
>>> from rigidkit.scipy import Rotation
>>> from rigidkit.scipy._rigid_transform import RigidTransform as Tf
>>> tf = Tf.from_components([1.0, 2.0, 3.0], Rotation.from_euler("z", 90, degrees=True))
>>> np.round(tf.apply([1.0, 0.0, 0.0]), 12) + 0.0
array([1., 3., 3.])
>>> np.round((tf * tf.inv()).as_matrix(), 12) + 0.0
array([[1., 0., 0., 0.],
       [0., 1., 0., 0.],
       [0., 0., 1., 0.],
       [0., 0., 0., 1.]])
>>> tf.as_dual_quat(scalar_first=True).round(6) + 0.0
array([ 0.707107,  0.      ,  0.      ,  0.707107, -1.06066 ,  1.06066 ,
        0.353553,  1.06066 ])
"""

from __future__ import annotations

import numpy as np

from .. import poses as _ps
from .. import quaternions as _qt
from .._policy import copy_array as _copy
from ._rotation import Rotation

__all__ = ["RigidTransform"]

_f64 = np.float64
_LAST_ROW = np.array([0.0, 0.0, 0.0, 1.0])


def _asarray(x):
    """NumPy input as float64 (scipy promotes every NumPy dtype to float64);
    another Array API library's array is kept (rigidkit dispatches it)."""
    if isinstance(x, np.ndarray):
        return x if x.dtype == _f64 else x.astype(_f64)
    if hasattr(x, "__array_namespace__") and not isinstance(x, np.generic):
        return x
    return np.asarray(x, dtype=_f64)


def _broadcastable(s1, s2):
    return all(a == b or a == 1 or b == 1 for a, b in zip(s1[::-1], s2[::-1]))


def _new(matrix):
    tf = object.__new__(RigidTransform)
    tf._matrix = matrix
    return tf


def _join(R, t):
    """``[[R, t], [0, 0, 0, 1]]`` for rotation matrices and translations whose
    batch shapes broadcast (NumPy, or another library through rigidkit)."""
    if isinstance(R, np.ndarray) and isinstance(t, np.ndarray):
        batch = np.broadcast_shapes(R.shape[:-2], t.shape[:-1])
        M = np.zeros(batch + (4, 4))
        M[..., :3, :3] = R
        M[..., :3, 3] = t
        M[..., 3, 3] = 1.0
        return M
    # Another Array API library: the blocks joined in it (its dtype and device).
    xp = _xp_of(R if not isinstance(R, np.ndarray) else t)
    R, t = xp.asarray(R), xp.asarray(t)
    batch = tuple(np.broadcast_shapes(tuple(R.shape[:-2]), tuple(t.shape[:-1])))
    R = xp.broadcast_to(R, batch + (3, 3))
    t = xp.broadcast_to(xp.astype(t, R.dtype), batch + (3,))
    top = xp.concat([R, t[..., None]], axis=-1)
    last = xp.zeros(batch + (1, 4), dtype=R.dtype) + xp.asarray([0.0, 0.0, 0.0, 1.0], dtype=R.dtype)
    return xp.concat([top, last], axis=-2)


def _xp_of(a):
    return np if isinstance(a, np.ndarray) else a.__array_namespace__()


class RigidTransform:
    """Rigid transforms (rotation and translation) in 3 dimensions, with
    scipy.spatial.transform.RigidTransform's interface, computed by rigidkit.

    See scipy's documentation for every method.  ``tf1 * tf2`` composes
    (``tf2`` applied first), ``apply`` moves points; any batch shape is
    supported and a single transform has ``shape == ()``.
    """

    __slots__ = ("_matrix", "__weakref__")

    def __init__(self, matrix, normalize=True, copy=True):
        M = _asarray(matrix)
        if M.ndim < 2 or tuple(M.shape[-2:]) != (4, 4):
            raise ValueError(f"Expected `matrix` to have shape (..., 4, 4), got {tuple(M.shape)}.")
        if normalize:
            M = _normalized(M)
        elif copy:
            M = _copy(M)
        self._matrix = M

    def __repr__(self):
        m = f"{self.as_matrix()!r}".splitlines()
        m[1:] = [" " * 27 + line for line in m[1:]]
        return "RigidTransform.from_matrix(" + "\n".join(m) + ")"

    # -- constructors ---------------------------------------------------------

    @staticmethod
    def from_matrix(matrix):
        """From 4×4 homogeneous matrices (..., 4, 4): the last row must be
        exactly (0, 0, 0, 1); the rotation block is replaced by the nearest
        rotation where it is not one (a non-positive determinant is an
        error), as scipy's."""
        return RigidTransform(matrix, normalize=True, copy=True)

    @staticmethod
    def from_rotation(rotation):
        """From a :class:`rigidkit.scipy.Rotation` (zero translation)."""
        if not isinstance(rotation, Rotation):
            raise TypeError(f"Expected `rotation` to be a `Rotation` instance, got {type(rotation)}.")
        R = rotation.as_matrix()
        xp = _xp_of(R)
        return _new(_join(R, xp.zeros(tuple(R.shape[:-2]) + (3,), dtype=R.dtype)))

    @staticmethod
    def from_translation(translation):
        """From translations (..., 3) (identity rotation)."""
        t = _asarray(translation)
        if t.ndim < 1 or t.shape[-1] != 3:
            raise ValueError(f"Expected `translation` to have shape (..., 3), got {tuple(t.shape)}.")
        xp = _xp_of(t)
        if not xp.isdtype(t.dtype, "real floating"):
            t = xp.astype(t, xp.float64)
        eye = xp.zeros(tuple(t.shape[:-1]) + (3, 3), dtype=t.dtype) + xp.eye(3, dtype=t.dtype)
        return _new(_join(eye, t))

    @staticmethod
    def from_components(translation, rotation):
        """From translations (..., 3) and a Rotation (batch shapes broadcast):
        the rotation applied first, then the translation."""
        t = _asarray(translation)
        if t.ndim < 1 or t.shape[-1] != 3:
            raise ValueError(f"Expected `translation` to have shape (..., 3), got {tuple(t.shape)}.")
        if not isinstance(rotation, Rotation):
            raise TypeError(f"Expected `rotation` to be a `Rotation` instance, got {type(rotation)}.")
        R = rotation.as_matrix()
        xp = _xp_of(t)
        if not xp.isdtype(t.dtype, "real floating"):
            t = xp.astype(t, R.dtype)
        if not _broadcastable(tuple(R.shape[:-2]), tuple(t.shape[:-1])):
            raise ValueError(
                f"Expected `translation` and `rotation` to have broadcastable shapes, got "
                f"{tuple(t.shape[:-1])} and {tuple(R.shape[:-2])}."
            )
        return _new(_join(R, t))

    @staticmethod
    def from_exp_coords(exp_coords):
        """From exponential coordinates (..., 6), rotation vector first:
        :func:`rigidkit.transform_exp`."""
        xi = _asarray(exp_coords)
        if xi.ndim < 1 or xi.shape[-1] != 6:
            raise ValueError(f"Expected `exp_coords` to have shape (..., 6), got {tuple(xi.shape)}.")
        return _new(_ps.transform_exp(xi))

    @staticmethod
    def from_dual_quat(dual_quat, *, scalar_first=False):
        """From unit dual quaternions (..., 8), the real part then the dual
        part, each scalar last unless ``scalar_first``; not unit ones are
        normalised as scipy's (:func:`rigidkit.transform_from_dual_quat`)."""
        dq = _asarray(dual_quat)
        if dq.ndim < 1 or dq.shape[-1] != 8:
            raise ValueError(f"Expected `dual_quat` to have shape (..., 8), got {tuple(dq.shape)}.")
        return _new(_ps.transform_from_dual_quat(dq, scalar_first=bool(scalar_first)))

    @staticmethod
    def identity(num=None, *, shape=None):
        """Identity transforms: one (``num`` and ``shape`` None), ``num`` of
        them, or a batch of ``shape``."""
        if num is not None and shape is not None:
            raise ValueError("Only one of `num` and `shape` can be specified.")
        if num is None and shape is None:
            shape = ()
        elif num is not None:
            shape = (num,)
        elif isinstance(shape, (int, np.integer)):
            shape = (int(shape),)
        if not isinstance(shape, tuple) or not all(isinstance(s, (int, np.integer)) for s in shape):
            raise ValueError("`shape` must be an int or a tuple of ints or None.")
        return _new(np.tile(np.eye(4), shape + (1, 1)))

    @staticmethod
    def concatenate(transforms):
        """One batch from a sequence of transforms (single ones count as one)."""
        if isinstance(transforms, RigidTransform):
            return _new(_copy(transforms._matrix))
        if not all(isinstance(t, RigidTransform) for t in transforms):
            raise TypeError("input must contain RigidTransform objects only")
        ms = [t._matrix[None] if t.single else t._matrix for t in transforms]
        xp = _xp_of(ms[0])
        return _new(xp.concat(ms, axis=0) if xp is not np else np.concatenate(ms, axis=0))

    # -- readers --------------------------------------------------------------

    def as_matrix(self):
        """The 4×4 matrices (..., 4, 4), a copy."""
        return _copy(self._matrix)

    def as_components(self):
        """``(translation (..., 3), rotation)``."""
        return self.translation, self.rotation

    def as_exp_coords(self):
        """Exponential coordinates (..., 6), rotation vector first, |ω| ≤ π:
        :func:`rigidkit.transform_log`."""
        return _ps.transform_log(self._matrix)

    def as_dual_quat(self, *, scalar_first=False):
        """Unit dual quaternions (..., 8), the real part (canonical, w ≥ 0)
        then the dual part, each scalar last unless ``scalar_first``."""
        return _ps.dual_quat_from_transform(self._matrix, scalar_first=bool(scalar_first))

    @property
    def rotation(self):
        """The rotation of each transform, a :class:`rigidkit.scipy.Rotation`."""
        q = _qt.quat_from_matrix(self._matrix[..., :3, :3])
        return Rotation.from_quat(q, scalar_first=True)

    @property
    def translation(self):
        """The translation of each transform (..., 3), a copy."""
        return _copy(self._matrix[..., :3, 3])

    @property
    def single(self):
        """Whether this is one transform (shape ``()``)."""
        return self._matrix.ndim == 2

    @property
    def shape(self):
        """The batch shape (``()`` for a single transform)."""
        return tuple(self._matrix.shape[:-2])

    # -- group operations -----------------------------------------------------

    def __mul__(self, other):
        if not isinstance(other, RigidTransform):
            return NotImplemented
        a, b = self._matrix, other._matrix
        if not _broadcastable(tuple(a.shape), tuple(b.shape)):
            raise ValueError(
                f"Cannot broadcast {tuple(a.shape[:-2])} transforms in first to "
                f"{tuple(b.shape[:-2])} transforms in second object."
            )
        return _new(_ps.transform_mul(a, b))

    def __pow__(self, n):
        """The transform to the power ``n``: ``exp(n log T)`` (screw motion
        along the transform's screw axis), exact shortcuts for n = 0, ±1."""
        if not isinstance(n, (int, float, np.integer, np.floating)):
            n = _asarray(n)
            if n.shape == (1,):
                n = n[0]
            elif n.ndim != 0:
                raise ValueError("Array exponent must be a scalar")
        M = self._matrix
        if n == 0:
            xp = _xp_of(M)
            return _new(xp.zeros(M.shape, dtype=M.dtype) + xp.eye(4, dtype=M.dtype))
        if n == 1:
            return _new(_copy(M))
        if n == -1:
            return self.inv()
        return _new(_ps.transform_exp(_ps.transform_log(M) * n))

    def inv(self):
        """The inverse transforms: :func:`rigidkit.transform_inv`."""
        return _new(_ps.transform_inv(self._matrix))

    def apply(self, vector, inverse=False):
        """Move points (..., 3): ``R v + t`` (with ``inverse``, ``Rᵀ (v − t)``);
        batch shapes broadcast."""
        v = _asarray(vector)
        if v.ndim < 1 or v.shape[-1] != 3:
            raise ValueError(f"Expected vector to have shape (..., 3), got {tuple(v.shape)}.")
        M = self.inv()._matrix if inverse else self._matrix
        if not _broadcastable(tuple(M.shape[:-2]), tuple(v.shape[:-1])):
            raise ValueError(
                f"operands could not be broadcast together with shapes {tuple(M.shape[:-2])} and "
                f"{tuple(v.shape[:-1])}"
            )
        return _ps.transform_apply(M, v)

    def mean(self, weights=None, axis=None):
        """The mean transform over ``axis`` (all by default): the chordal L2
        mean of the rotations (:func:`rigidkit.quat_mean`) and the weighted
        mean of the translations."""
        M = self._matrix
        batch = tuple(M.shape[:-2])
        if M.ndim == 2:
            M = M[None]
            batch = (1,)
        if batch[0] == 0:
            raise ValueError("Mean of an empty rotation set is undefined.")
        if weights is not None:
            w = np.asarray(weights, dtype=_f64)
            if (w < 0).any():
                raise ValueError("`weights` must be non-negative.")
            if w.shape != batch:
                raise ValueError(
                    f"Expected `weights` to match transform shape, got shape {w.shape} for "
                    f"{batch} transformations."
                )
        else:
            w = None
        rot = Rotation.from_quat(_qt.quat_from_matrix(M[..., :3, :3]), scalar_first=True).mean(w, axis=axis)
        nd = len(batch)
        axes = tuple(range(nd)) if axis is None else (axis,) if isinstance(axis, (int, np.integer)) else axis
        axes = tuple(sorted(set(int(a) % nd for a in axes)))
        t = np.asarray(M[..., :3, 3])
        if w is None:
            tm = t.mean(axis=axes) if axes else t
        else:
            ww = w[..., None]
            tm = (ww * t).sum(axis=axes) / ww.sum(axis=axes) if axes else t
        return RigidTransform.from_components(tm, rot)

    # -- container protocol -----------------------------------------------------

    def __len__(self):
        if self.single:
            raise TypeError("Single transform has no len")
        return self._matrix.shape[0]

    def __getitem__(self, indexer):
        if self.single:
            raise TypeError("Single transform is not subscriptable.")
        M = self._matrix
        if isinstance(indexer, (np.ndarray, list)) and np.asarray(indexer).dtype.kind in "iu" and M.shape[0] == 0:
            raise IndexError("cannot take from an empty array")
        key = indexer + (Ellipsis,) if isinstance(indexer, tuple) and Ellipsis not in indexer else indexer
        if isinstance(key, tuple):
            return _new(_copy(M[key]))
        return _new(_copy(M[key, ...]))

    def __setitem__(self, indexer, value):
        if self.single:
            raise TypeError("Single transform is not subscriptable.")
        if not isinstance(value, RigidTransform):
            raise TypeError("value must be a RigidTransform object")
        M = self._matrix
        if not M.flags.writeable:
            M = M.copy()
        M[indexer] = value._matrix
        self._matrix = M

    def __iter__(self):
        if self.single:
            raise TypeError("Single transform is not iterable.")
        for i in range(self._matrix.shape[0]):
            yield _new(_copy(self._matrix[i]))

    def __getstate__(self):
        return (self._matrix,)

    def __setstate__(self, state):
        self._matrix = _copy(state[0])

    def __copy__(self):
        return _new(_copy(self._matrix))

    def __deepcopy__(self, memo):
        return _new(_copy(self._matrix))


def _normalized(M):
    """scipy's ``from_matrix`` rules: the last row exactly (0, 0, 0, 1), the
    rotation block by :meth:`Rotation.from_matrix` (kept where it is a
    rotation to within 1e-12, else its nearest rotation; a non-positive
    determinant is a ValueError), returned as a new array."""
    xp = _xp_of(M)
    last = M[..., 3, :]
    ok = np.all(np.asarray(last) == _LAST_ROW, axis=-1)
    if not ok.all():
        idx = () if ok.shape == () else tuple(int(i[0]) for i in np.nonzero(~ok))
        raise ValueError(
            f"Expected last row of transformation matrix {idx} to be exactly [0, 0, 0, 1], "
            f"got {np.asarray(M)[idx + (3, Ellipsis)]}"
        )
    R = M[..., :3, :3]
    if R.shape[:-2] and 0 in R.shape[:-2]:
        return _copy(M)
    rot = Rotation.from_matrix(R)
    Rn = rot.as_matrix()
    if xp is np:
        out = np.array(M, dtype=_f64, copy=True)
        # where the block already is a rotation (within 1e-12), keep it bit for bit
        same = np.abs(Rn - R).max(axis=(-2, -1)) <= 1e-12 if R.ndim > 2 else np.abs(Rn - R).max() <= 1e-12
        out[..., :3, :3] = np.where(np.asarray(same)[..., None, None], R, Rn)
        return out
    return _join(Rn, M[..., :3, 3])
