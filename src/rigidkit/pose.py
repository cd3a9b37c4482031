"""``Pose``: a batch of rigid transforms ᴬT_B with frame labels.

A Pose holds one array, the 4×4 homogeneous matrices ``T_AB = [[R_AB, p_AB],
[0, 0, 0, 1]]`` (p_AB the origin of B expressed in A), and a frame pair
``(A, B)``.  All maths is in :mod:`rigidkit.poses` (the functional API).
"""

from __future__ import annotations

import numpy as np

from . import matrices as _mx
from ._policy import tolerance as _tol
from . import poses as _ps
from ._frames import (
    FramedBatch,
    apply_frame,
    check_frames,
    compose_frames,
    origin_distance,
    param_array,
    renamed,
    same_frames,
)
from ._frames import all_true, result_dtype
from ._policy import concat_arrays, copy_array, default_tolerance, dtype_namespace, is_dask, is_foreign
from .quaternions import matrix_from_quat, quat_from_matrix
from .rotation import Rotation
from .vectors import Point, Vector

__all__ = ["Pose"]


_LAST_ROW = np.array([0.0, 0.0, 0.0, 1.0])


def _rigid(T, tol):
    """``T`` as a Pose stores it: a rigid transform to its dtype's default
    tolerance.  A matrix accepted under a looser ``tol`` has its rotation
    block replaced by the rotation of its quaternion (the map
    Rotation.from_matrix applies), so that everything done with the Pose
    later (inv, rotation, log) sees a rotation; within the default it is
    kept bit for bit."""
    if tol is None or _tol("Pose.from_matrix", T, tol) <= _tol("Pose.from_matrix", T, None):
        return T
    numpy = isinstance(T, np.ndarray)
    ok = _mx.is_rotation(T[..., :3, :3]) if numpy else None
    if numpy and ok.all():
        return T
    fixed = _join(matrix_from_quat(quat_from_matrix(T[..., :3, :3], tol=tol)), T[..., :3, 3])
    return np.where(ok[..., None, None], T, fixed) if numpy else fixed  # other libraries: every element


def _join(R, p):
    """``[[R, p], [0, 0, 0, 1]]`` from parts already validated (those of
    :func:`rigidkit.transform_parts`), in their own array library."""
    if isinstance(R, np.ndarray):
        T = np.zeros((*R.shape[:-2], 4, 4), dtype=R.dtype)
        T[..., :3, :3] = R
        T[..., :3, 3] = p
        T[..., 3, 3] = 1
        return T
    # Dask and Array API arrays: the last row made from p itself (0·p + 0 is
    # +0 for finite p; an element the backend returned as NaN stays NaN), so
    # it has p's library, dtype, device and chunks.
    zero = p[..., None, :1] * 0.0 + 0.0
    last = concat_arrays([zero, zero, zero, zero + 1.0], -1)
    return concat_arrays([concat_arrays([R, p[..., None]], -1), last], -2)


class Pose(FramedBatch):
    """A batch of poses ᴬT_B: the orientation ᴬR_B and position ᴬp_B of frame
    B relative to frame A (any batch shape, possibly a single one).

    ``Pose(R_AB, p_AB)`` builds one from a :class:`~rigidkit.Rotation` (or
    rotation matrices (..., 3, 3)) and translations (..., 3); frames come from
    ``frames=`` or, if not given, from the Rotation.  ``T_AB @ T_BC`` composes
    (frames ("A", "C"), checked as for Rotation); ``T_AB @ p_B`` moves points
    (a :class:`~rigidkit.Point` or a plain array (..., 3), read as points),
    and ``T_AB @ v_B`` only rotates a :class:`~rigidkit.Vector`.  Poses are
    immutable.

    Examples
    --------
    >>> import rigidkit as rk
    >>> T_AB = rk.Pose(rk.Rotation.from_euler([90.0, 0, 0], "ZYX", degrees=True), [1.0, 0, 0], frames=("A", "B"))
    >>> p_A = T_AB @ rk.Point([1.0, 0.0, 0.0], frame="B")      # moved and turned
    >>> p_A.frame, p_A.coords.round(12) + 0.0
    ('A', array([1., 1., 0.]))
    >>> v_A = T_AB @ rk.Vector([1.0, 0.0, 0.0], frame="B")     # only turned
    >>> v_A.frame, v_A.coords.round(12) + 0.0
    ('A', array([0., 1., 0.]))
    """

    __slots__ = ()
    _CORE = 2
    _KIND = "Pose"

    def __init__(self, rotation, translation, *, frames=None):
        if type(rotation) is Rotation:
            if frames is None:
                frames = rotation.frames
            else:
                frames = same_frames(check_frames(frames, "Pose"), rotation.frames, "Pose(rotation, translation)")
            R = rotation.as_matrix()
            p = translation._coords if type(translation) is Vector else translation
            if (
                isinstance(R, np.ndarray)
                and R.dtype == np.float32
                and not is_foreign(p)
                and np.result_type(np.asarray(p), np.float32) == np.float64
            ):
                # A float32 Rotation in a float64 pose: its matrix rounded to
                # float32 is no rotation to float64's tolerance, the float64
                # matrix of its quaternion is (and is what it stands for).
                R = matrix_from_quat(rotation.as_quat_wxyz().astype(np.float64))
        else:
            R = rotation
        if type(translation) is Vector:
            if translation.frame is not None and frames is not None and frames[0] not in (None, translation.frame):
                raise ValueError(
                    f"Pose: the translation is a Vector in {translation.frame!r}, but p_AB is expressed in "
                    f"A = {frames[0]!r}"
                )
            translation = translation._coords
        try:
            self._data = _ps.transform_from(R, translation)
        except ValueError as err:
            raise renamed("Pose", err) from None
        self._frames = check_frames(frames, "Pose")

    @classmethod
    def from_matrix(cls, T_AB, *, tol=None, frames=None):
        """From homogeneous matrices (..., 4, 4), validated: the last row
        (0, 0, 0, 1) and the rotation block by the library's one policy,
        within ``tol`` (default :func:`rigidkit.rotation_tolerance`)."""
        frames = check_frames(frames, "Pose.from_matrix")
        T = T_AB
        if not (isinstance(T, np.ndarray) or is_foreign(T) or is_dask(T)):
            T = np.asarray(T)
        if isinstance(T, np.ndarray) and T.ndim >= 2 and T.shape[-2:] == (4, 4):
            # One validating pass, at ``tol``: transform_from checks the
            # rotation block and writes the exact last row in one loop; the
            # input's last row is held to (0, 0, 0, 1) within ``tol`` here,
            # is_transform's rule (max |Δ| ≤ tol).  Any failure takes the
            # path below, for transform_parts' message.
            try:
                out = _ps.transform_from(T[..., :3, :3], T[..., :3, 3], tol=tol)
            except ValueError:
                out = None
            if out is not None and (np.abs(T[..., 3, :] - _LAST_ROW) <= _tol("Pose.from_matrix", out, tol)).all():
                return cls._new(_rigid(out, tol), frames)
        try:
            R, p = _ps.transform_parts(T, tol=tol)
        except ValueError as err:
            raise renamed("Pose.from_matrix", err) from None
        return cls._new(_rigid(_join(R, p), tol), frames)

    @classmethod
    def from_components(cls, translation, rotation, *, frames=None):
        """From translations ᴬp_B (..., 3) and rotations ᴬR_B (a
        :class:`~rigidkit.Rotation` or matrices (..., 3, 3)), scipy's
        argument order (``RigidTransform.from_components``); the same as
        ``Pose(rotation, translation, frames=frames)``."""
        try:
            return cls(rotation, translation, frames=frames)
        except ValueError as err:
            raise renamed("Pose.from_components", err) from None

    @classmethod
    def from_pq(cls, pq, *, scalar_first=True, frames=None):
        """From position-quaternion 7-vectors ``(p_AB, q_AB)`` (..., 7), the
        translation first, the quaternion (any non-zero norm) in
        (w, x, y, z) order, or (x, y, z, w) with ``scalar_first=False``: see
        :func:`rigidkit.transform_from_pq`."""
        frames = check_frames(frames, "Pose.from_pq")
        try:
            return cls._new(_ps.transform_from_pq(pq, scalar_first=scalar_first), frames)
        except ValueError as err:
            raise renamed("Pose.from_pq", err) from None

    @classmethod
    def from_dual_quat(cls, dual_quat, *, scalar_first=True, frames=None):
        """From unit dual quaternions (..., 8), the real part then the dual
        part, each (w, x, y, z) (or (x, y, z, w) with ``scalar_first=False``,
        scipy's default); not unit ones are normalised as scipy's: see
        :func:`rigidkit.transform_from_dual_quat`."""
        frames = check_frames(frames, "Pose.from_dual_quat")
        try:
            return cls._new(_ps.transform_from_dual_quat(dual_quat, scalar_first=scalar_first), frames)
        except ValueError as err:
            raise renamed("Pose.from_dual_quat", err) from None

    @classmethod
    def identity(cls, shape=(), *, dtype=None, like=None, frames=None):
        """The identity pose, in a batch of ``shape``.  ``dtype`` is NumPy's
        (default float64) or another array library's, ``like`` an array
        whose library (and dtype) to take (see :func:`rigidkit.quat_identity`)."""
        xp, dtype = dtype_namespace(dtype, like, "Pose.identity")
        frames = check_frames(frames, "Pose.identity")
        shape = (shape,) if isinstance(shape, int) else tuple(shape)
        if xp is np:
            T = np.zeros((*shape, 4, 4), dtype=dtype)
            T[..., [0, 1, 2, 3], [0, 1, 2, 3]] = 1
            return cls._new(T, frames)
        kw = {"device": like.device} if like is not None and hasattr(like, "device") else {}
        return cls._new(xp.zeros((*shape, 4, 4), dtype=dtype, **kw) + xp.eye(4, dtype=dtype, **kw), frames)

    @classmethod
    def random(cls, shape=(), rng=None, *, scale=1.0, dtype=None, like=None, frames=None):
        """Poses with uniformly random rotations (see
        :meth:`Rotation.random`) and translations whose components are
        normal with standard deviation ``scale``; ``dtype`` and ``like`` as
        for :meth:`Rotation.random`."""
        xp, dtype = dtype_namespace(dtype, like, "Pose.random")
        gen = rng if isinstance(rng, np.random.Generator) else np.random.default_rng(rng)
        shape = (shape,) if isinstance(shape, int) else tuple(shape)
        R = Rotation.random(shape, gen, dtype=dtype, like=like).as_matrix()
        p = (scale * gen.standard_normal((*shape, 3)))
        if xp is np:
            p = p.astype(dtype, copy=False)
        else:
            kw = {"device": like.device} if like is not None and hasattr(like, "device") else {}
            p = xp.astype(xp.asarray(p, **kw), dtype)
        return cls._new(_ps.transform_from(R, p), check_frames(frames, "Pose.random"))

    @classmethod
    def exp(cls, xi, *, frames=None):
        """The pose exp([ξ]) of twists ξ = (ω, v) (..., 6), rotation first:
        see :func:`rigidkit.transform_exp`."""
        frames = check_frames(frames, "Pose.exp")
        try:
            return cls._new(_ps.transform_exp(xi), frames)
        except ValueError as err:
            raise renamed("Pose.exp", err) from None

    # -- readers --------------------------------------------------------------

    def as_matrix(self):
        """Homogeneous matrices ᴬT_B, shape (..., 4, 4)."""
        return copy_array(self._data)

    @property
    def rotation(self):
        """The orientation ᴬR_B, a :class:`~rigidkit.Rotation` with the same frames."""
        return Rotation.from_matrix(self._data[..., :3, :3], frames=self._frames)

    @property
    def translation(self):
        """ᴬp_B, the origin of B expressed in A, an array (..., 3)."""
        return copy_array(self._data[..., :3, 3])

    def as_pq(self, *, scalar_first=True):
        """Position-quaternion 7-vectors ``(p_AB, q_AB)`` (..., 7), the
        canonical quaternion (w ≥ 0) in (w, x, y, z) order (or (x, y, z, w)
        with ``scalar_first=False``): see :func:`rigidkit.pq_from_transform`."""
        return _ps.pq_from_transform(self._data, scalar_first=scalar_first)

    def as_dual_quat(self, *, scalar_first=True):
        """Unit dual quaternions (..., 8), the real part (canonical, w ≥ 0)
        then the dual part, each (w, x, y, z) (or (x, y, z, w) with
        ``scalar_first=False``): see :func:`rigidkit.dual_quat_from_transform`."""
        return _ps.dual_quat_from_transform(self._data, scalar_first=scalar_first)

    def log(self):
        """Twists ξ = (ω, v) (..., 6) with |ω| ≤ π such that exp([ξ]) is this
        pose: see :func:`rigidkit.transform_log`."""
        return _ps.transform_log(self._data)

    # -- group operations -----------------------------------------------------

    def inv(self):
        """The inverse ᴮT_A = (R_ABᵀ, −R_ABᵀ p_AB), frames swapped."""
        return self._new(_ps.transform_inv(self._data), (self._frames[1], self._frames[0]))

    def __mul__(self, other):
        # scipy composes with r1 * r2: here that is @, and * would be
        # ambiguous (elementwise? scaling?), so it is refused with the fix.
        raise TypeError(
            f"Pose * {type(other).__name__} is not defined: use @ (T_AB @ T_BC composes, T_AB @ p_B moves points; "
            "scipy's r1 * r2 is r1 @ r2)"
        )

    def __rmul__(self, other):
        raise TypeError(
            f"{type(other).__name__} * Pose is not defined: use @ (T_AB @ T_BC composes, T_AB @ p_B moves points; "
            "scipy's r1 * r2 is r1 @ r2)"
        )

    def __matmul__(self, other):
        t = type(other)
        if t is Pose:
            frames = self._frames
            if frames != (None, None) or other._frames != (None, None):
                frames = compose_frames(frames, other._frames, "Pose")
            return self._new(_ps.transform_mul(self._data, other._data), frames)
        if t is Point:
            frame = apply_frame(self._frames, other._frame, "Pose", "Point")
            return Point._new(_ps.transform_apply(self._data, other._coords), frame)
        if t is Vector:
            frame = apply_frame(self._frames, other._frame, "Pose", "Vector")
            return Vector._new(_mx.matrix_apply(self._data[..., :3, :3], other._coords), frame)
        if isinstance(other, FramedBatch):
            return NotImplemented
        try:
            return _ps.transform_apply(self._data, other)
        except ValueError as err:
            raise renamed("Pose @ p", err) from None

    def interp(self, other, t):
        """Screw interpolation from ``self`` (t = 0) to ``other`` (t = 1):
        ``T0 exp(t log(T0⁻¹ T1))``, a constant twist, so the origin moves
        along a helix about the screw axis while the frame turns at constant
        speed (see :func:`rigidkit.transform_interp`).  Frames must agree and
        are kept."""
        if type(other) is not Pose:
            raise TypeError("Pose.interp takes a Pose")
        frames = same_frames(self._frames, other._frames, "Pose.interp")
        a, b = self._data, other._data
        dtype = np.result_type(a.dtype, b.dtype, np.float32) if isinstance(a, np.ndarray) else result_dtype(a, b)
        t = param_array(t, dtype, "Pose.interp", like=a)
        return self._new(_ps.transform_interp(self._data, other._data, t), frames)

    def difference(self, other, *, degrees=False):
        """``(angle, distance)``: the rotation angle between the two
        orientations (in [0, π]; degrees: [0, 180]) and the distance between
        the two origins, element by element (frames must agree)."""
        angle, dist = self._difference(other, "Pose.difference", degrees=degrees)
        if isinstance(dist, np.ndarray) and np.isinf(dist).any():
            raise ValueError(
                f"Pose.difference: the distance between the origins overflows {dist.dtype} "
                "(the translations are finite, their difference is beyond the dtype's range)"
            )
        return angle, dist

    def _difference(self, other, where, *, degrees=False):
        """(angle, distance), the distance inf where it is beyond the dtype's range."""
        if type(other) is not Pose:
            raise TypeError(f"{where} takes a Pose")
        same_frames(self._frames, other._frames, where)
        angle = self.rotation.angle_between(other.rotation, degrees=degrees)
        p0, p1 = self._data[..., :3, 3], other._data[..., :3, 3]
        if isinstance(p0, np.ndarray) and isinstance(p1, np.ndarray):
            return angle, origin_distance(p0, p1)
        from ._xp._common import namespace, norm

        return angle, norm(namespace(p0, p1), p0 - p1)

    def isclose(self, other, *, atol=None):
        """Whether each element is within ``atol`` of ``other``'s: rotation
        angle of the difference and distance between origins both ≤ ``atol``
        (default :func:`rigidkit.rotation_tolerance` of the dtype; scale
        ``atol`` with your translations' magnitude).  Origins too far apart
        for their distance to be a finite number are not close."""
        angle, dist = self._difference(other, "Pose.isclose")
        if atol is None:  # that of the dtype the two promote to: the smaller
            atol = min(default_tolerance(self._data), default_tolerance(other._data))
        return (angle <= atol) & (dist <= atol)

    def allclose(self, other, *, atol=None):
        """Whether every element is close (see :meth:`isclose`)."""
        return all_true(self.isclose(other, atol=atol), "Pose.allclose")

    def __repr__(self):
        frames = "" if self._frames == (None, None) else f", frames={self._frames!r}"
        if self.shape:
            return f"Pose(shape={self.shape}{frames}, dtype={self.dtype})"
        try:
            M = np.asarray(self._data)
        except Exception:  # a traced, lazy or gradient-carrying array: not converted for a repr
            return f"Pose(matrix={self._data!r}{frames})"
        body = np.array2string(M, precision=4, suppress_small=True, separator=", ", prefix="Pose(matrix=")
        return f"Pose(matrix={body}{frames})"


# -- JAX pytrees ---------------------------------------------------------------
#
# Rotation, Pose, Vector and Point are JAX pytrees: the stored array is the one
# leaf, the frame labels are static auxiliary data (compared by jit's cache, so
# a change of labels retraces, and never traced), as jaxlie's groups are.  Then
# jax.jit, vmap and grad take and return the objects themselves.
#
# rigidkit does not import JAX (NumPy is its only dependency, and importing JAX
# costs a second): the classes are registered when rigidkit is imported if JAX
# already is, else right after JAX's own import finishes, by a one-shot finder
# on sys.meta_path that wraps the loader of the module "jax" and removes
# itself.  Registering from the constructors instead would put a check on the
# NumPy hot path and miss objects built before JAX was imported.


def _flatten(obj):
    return (obj._data,), obj._frames


def _flatten_located(obj):
    return (obj._coords,), obj._frame


def register_pytrees(jax):
    """Register the four classes with ``jax.tree_util`` (once)."""
    tu = jax.tree_util
    for cls in (Rotation, Pose):
        try:
            tu.register_pytree_node(cls, _flatten, lambda frames, leaves, cls=cls: cls._new(leaves[0], frames))
        except ValueError:  # already registered (a reload of rigidkit)
            pass
    for cls in (Vector, Point):
        try:
            tu.register_pytree_node(
                cls, _flatten_located, lambda frame, leaves, cls=cls: cls._new(leaves[0], frame)
            )
        except ValueError:
            pass


class _JaxImportHook:
    """A sys.meta_path finder that registers the pytrees once ``jax`` has been
    imported (its loader's exec_module wrapped), then leaves sys.meta_path."""

    def find_spec(self, name, path=None, target=None):
        if name != "jax":
            return None
        import importlib.util
        import sys

        sys.meta_path.remove(self)  # one shot; the other finders find jax
        spec = importlib.util.find_spec(name)
        if spec is None or spec.loader is None or not hasattr(spec.loader, "exec_module"):
            return spec
        loader = spec.loader
        exec_module = loader.exec_module

        def exec_and_register(module):
            exec_module(module)
            register_pytrees(module)

        loader.exec_module = exec_and_register
        return spec


def _install_pytrees():
    import sys

    jax = sys.modules.get("jax")
    if jax is not None and hasattr(jax, "tree_util"):
        register_pytrees(jax)
    elif not any(isinstance(f, _JaxImportHook) for f in sys.meta_path):
        sys.meta_path.insert(0, _JaxImportHook())


_install_pytrees()
