"""``Rotation``: a batch of rotations with frame labels, over the functional API.

A Rotation holds one array, the canonical unit quaternion (w, x, y, z) of
each element (``w ≥ 0``; see :func:`rigidkit.quat_canonical`), and a frame
pair ``(A, B)`` meaning ᴬR_B.  Every operation is one or two calls of the
functional API, so a Rotation has its accuracy, its batching and broadcasting,
its dtypes (float32 stays float32) and its backends (a Rotation built from a
Dask or torch array stays one).
"""

from __future__ import annotations

import numpy as np

from . import axis_angle as _aa
from . import davenport as _dv
from . import euler as _eu
from . import groups as _gr
from . import quaternions as _qt
from ._frames import (
    FrameMismatchError,
    FramedBatch,
    all_true,
    apply_frame,
    check_frames,
    compose_frames,
    fmt_frames,
    param_array,
    renamed,
    result_dtype,
    same_frames,
)
from ._policy import concat_arrays, copy_array, default_tolerance, dtype_namespace, is_dask, is_foreign
from .vectors import Point, Vector

__all__ = ["Rotation"]

_XYZW = np.array([1, 2, 3, 0])
_WXYZ = np.array([3, 0, 1, 2])


def _reorder(q, order):
    if isinstance(q, np.ndarray):
        # Fancy indexing of a single quaternion is the fastest reorder; take
        # beats q[..., order] on batches.
        return q[order] if q.ndim == 1 else q.take(order, axis=-1)
    # Other libraries: both orders are a cyclic shift of the last axis.
    k = int(order[0])
    return concat_arrays([q[..., k:], q[..., :k]], -1)


class Rotation(FramedBatch):
    """A batch of rotations ᴬR_B (any batch shape, possibly a single one).

    Build one with a ``from_*`` constructor, :meth:`identity` or
    :meth:`random`; read it with the ``as_*`` methods.  Quaternion order is
    always in the name (``from_quat_wxyz``, ``as_quat_xyzw``): there is no
    plain ``from_quat``, so a scalar-last habit is never silently misread.

    ``R_AB @ R_BC`` composes (frames ``("A", "C")``; known inner frames that
    differ raise :class:`~rigidkit.FrameMismatchError`), ``R_AB @ v_B``
    changes the coordinates of vectors (an array ``(..., 3)`` or a
    :class:`~rigidkit.Vector`), batch shapes broadcast.  Rotations are
    immutable.

    Examples
    --------
    The lecture's chain rule, with labels:

    >>> import rigidkit as rk
    >>> R_AB = rk.Rotation.from_euler([30.0, 0.0, 0.0], "ZYX", degrees=True, frames=("A", "B"))
    >>> R_BC = rk.Rotation.from_euler([0.0, 45.0, 0.0], "ZYX", degrees=True, frames=("B", "C"))
    >>> (R_AB @ R_BC).frames
    ('A', 'C')
    >>> R_AB @ R_AB
    Traceback (most recent call last):
    ...
    rigidkit.frames.FrameMismatchError: cannot compose Rotations with frames ('A', 'B') @ ('A', 'B'): the inner frames 'B' and 'A' differ (a product of frames (A, B) @ (B, C) needs the same B)
    """

    __slots__ = ()
    _CORE = 1
    _KIND = "Rotation"

    def __init__(self, *args, **kwargs):
        raise TypeError(
            "build a Rotation with Rotation.from_matrix, from_quat_wxyz, from_quat_xyzw, from_axis_angle, "
            "from_rotvec, from_mrp, from_euler, identity or random"
        )

    # -- constructors ---------------------------------------------------------

    @classmethod
    def from_quat_wxyz(cls, q_AB, *, frames=None):
        """From quaternions in scalar-first order (w, x, y, z), shape (..., 4).

        Any finite non-zero quaternion is accepted and normalised (the
        library's quaternion policy); zero, NaN and inf raise ValueError."""
        frames = check_frames(frames, "Rotation.from_quat_wxyz")
        try:
            return cls._new(_qt.quat_canonical(q_AB), frames)
        except ValueError as err:
            raise renamed("Rotation.from_quat_wxyz", err) from None

    @classmethod
    def from_quat_xyzw(cls, q_AB, *, frames=None):
        """From quaternions in scalar-last order (x, y, z, w), shape (..., 4),
        the order of scipy, ROS and Eigen's coefficient storage."""
        frames = check_frames(frames, "Rotation.from_quat_xyzw")
        # Arrays of other libraries (torch tensors too, which have no
        # __array_namespace__) are kept as they are; the rest is read by NumPy.
        q = q_AB if isinstance(q_AB, np.ndarray) or is_foreign(q_AB) or is_dask(q_AB) else np.asarray(q_AB)
        if q.ndim < 1 or q.shape[-1] != 4:
            raise ValueError(f"Rotation.from_quat_xyzw: q_AB must have shape (..., 4); got {q.shape}")
        try:
            return cls._new(_qt.quat_canonical(_reorder(q, _WXYZ)), frames)
        except ValueError as err:
            raise renamed("Rotation.from_quat_xyzw", err) from None

    @classmethod
    def from_matrix(cls, R_AB, *, tol=None, frames=None):
        """From rotation matrices (..., 3, 3), validated by the library's one
        policy: max |RᵀR − I| within ``tol`` (default
        :func:`rigidkit.rotation_tolerance`) and det R > 0, else ValueError
        (:func:`rigidkit.project_to_rotation` gives the nearest rotation)."""
        frames = check_frames(frames, "Rotation.from_matrix")
        try:
            return cls._new(_qt.quat_from_matrix(R_AB, tol=tol), frames)
        except ValueError as err:
            raise renamed("Rotation.from_matrix", err) from None

    @classmethod
    def from_axis_angle(cls, angle, axis, *, degrees=False, frames=None):
        """From an angle (...) and an axis (..., 3), the lecture's R(θ, r),
        counter-clockwise about the axis.  The axis need not be unit; a zero
        axis is a ValueError unless the angle is zero.  With ``degrees=True``
        the angle is in degrees, reduced exactly (:func:`rigidkit.quat_from_axis_angle`):
        180° gives w = 0 and multiples of 90° exact matrices."""
        frames = check_frames(frames, "Rotation.from_axis_angle")
        try:
            return cls._new(_qt.quat_from_axis_angle(angle, axis, degrees=degrees), frames)  # already canonical
        except ValueError as err:
            raise renamed("Rotation.from_axis_angle", err) from None

    @classmethod
    def from_rotvec(cls, rotvec, *, degrees=False, frames=None):
        """From rotation vectors θr (..., 3) (any norm; θ in degrees with
        ``degrees=True``)."""
        frames = check_frames(frames, "Rotation.from_rotvec")
        try:
            return cls._new(_aa.quat_from_rotvec(rotvec, degrees=degrees), frames)  # already canonical
        except ValueError as err:
            raise renamed("Rotation.from_rotvec", err) from None

    @classmethod
    def from_mrp(cls, p, *, frames=None):
        """From modified Rodrigues parameters p = tan(θ/4) r (..., 3), either
        set (|p| ≤ 1 or its shadow −p/|p|², the same rotation), as scipy's
        ``from_mrp``: see :func:`rigidkit.quat_from_mrp`."""
        frames = check_frames(frames, "Rotation.from_mrp")
        try:
            return cls._new(_qt.quat_from_mrp(p), frames)  # already canonical
        except ValueError as err:
            raise renamed("Rotation.from_mrp", err) from None

    @classmethod
    def from_euler(cls, angles, seq, *, degrees=False, frames=None):
        """From Euler angles (..., 3) in sequence ``seq`` (uppercase intrinsic,
        lowercase extrinsic, read as :func:`rigidkit.matrix_from_euler`)."""
        frames = check_frames(frames, "Rotation.from_euler")
        try:
            return cls._new(_eu.quat_from_euler(angles, seq, degrees=degrees), frames)
        except ValueError as err:
            raise renamed("Rotation.from_euler", err) from None

    @classmethod
    def from_davenport(cls, angles, axes, order, *, degrees=False, frames=None):
        """From Davenport angles (..., 3) about the rows of ``axes`` (3, 3),
        ``order`` "intrinsic" or "extrinsic" (read as
        :func:`rigidkit.matrix_from_davenport`; the data first, unlike
        scipy's ``from_davenport(axes, order, angles)``)."""
        frames = check_frames(frames, "Rotation.from_davenport")
        try:
            return cls._new(_dv.quat_from_davenport(angles, axes, order, degrees=degrees), frames)
        except ValueError as err:
            raise renamed("Rotation.from_davenport", err) from None

    @classmethod
    def identity(cls, shape=(), *, dtype=None, like=None, frames=None):
        """The identity, in a batch of ``shape``.  With frames ("A", "A") it
        is ᴬR_A.  ``dtype`` is NumPy's (default float64) or another array
        library's (``torch.float32``), ``like`` an array whose library (and
        dtype) to take: see :func:`rigidkit.quat_identity`."""
        frames = check_frames(frames, "Rotation.identity")
        return cls._new(_qt.quat_identity(shape, dtype, like=like), frames)

    @classmethod
    def random(cls, shape=(), rng=None, *, dtype=None, like=None, frames=None):
        """Rotations drawn uniformly (Haar measure) on SO(3).

        A quaternion with four independent standard normal components has a
        uniformly distributed direction on S³, and the double cover maps the
        uniform measure on S³ to the Haar measure on SO(3) (Shoemake,
        "Uniform random rotations", Graphics Gems III, 1992).

        Parameters
        ----------
        shape : int or tuple of int
            The batch shape.
        rng : numpy.random.Generator or int, optional
            A generator, or a seed for ``numpy.random.default_rng``.
        dtype, like : optional
            The dtype (NumPy's, default float64, or another library's) and an
            array whose library to take, as :func:`rigidkit.quat_identity`;
            the draws are NumPy's, the same for every library.
        """
        xp, dtype = dtype_namespace(dtype, like, "Rotation.random")
        gen = rng if isinstance(rng, np.random.Generator) else np.random.default_rng(rng)
        shape = (shape,) if isinstance(shape, int) else tuple(shape)
        while True:
            g = gen.standard_normal((*shape, 4))
            # A norm below 1e-150 has probability far below 1e-300: redraw
            # rather than ever hand a zero quaternion to the normaliser.
            if (np.einsum("...i,...i", g, g) > 1e-300).all():
                break
        frames = check_frames(frames, "Rotation.random")
        if xp is np:
            return cls._new(_qt.quat_canonical(g.astype(dtype, copy=False)), frames)
        kw = {"device": like.device} if like is not None and hasattr(like, "device") else {}
        return cls._new(_qt.quat_canonical(xp.astype(xp.asarray(g, **kw), dtype)), frames)

    @classmethod
    def create_group(cls, name, axis="z", *, dtype=None, like=None, frames=None):
        """The elements of a finite rotation group as a 1-D batch: ``"C<n>"``,
        ``"D<n>"`` (about ``axis``, "x", "y" or "z"), ``"T"``, ``"O"`` or
        ``"I"``, scipy's ``Rotation.create_group`` (see
        :func:`rigidkit.quat_group`).  A symmetry group of frame A acts as
        ᴬR_A: give ``frames=("A", "A")`` to label it."""
        frames = check_frames(frames, "Rotation.create_group")
        try:
            return cls._new(_gr.quat_group(name, axis, dtype=dtype, like=like), frames)
        except ValueError as err:
            raise renamed("Rotation.create_group", err) from None

    def reduce(self, left=None, right=None, return_indices=False):
        """The rotations ``l @ self @ r`` of smallest angle over every ``l``
        of ``left`` and ``r`` of ``right`` (Rotations, 1-D batches or single;
        the identity when omitted), scipy's ``Rotation.reduce``: see
        :func:`rigidkit.quat_reduce`.  Frames: those of ``left @ self @
        right`` (symmetry groups labelled ("A", "A") and ("B", "B") keep
        ᴬR_B's).  With ``return_indices=True``, returns ``(reduced,
        left_index, right_index)``, an index None for a set not given."""
        frames = self._frames
        sets = []
        for name, s in (("left", left), ("right", right)):
            if s is not None and type(s) is not Rotation:
                raise TypeError(f"Rotation.reduce: {name} must be a Rotation or None; got {type(s).__name__}")
            sets.append(None if s is None else s._data)
        if left is not None:
            frames = compose_frames(left._frames, frames, "Rotation")
        if right is not None:
            frames = compose_frames(frames, right._frames, "Rotation")
        try:
            red = _gr.quat_reduce(self._data, left=sets[0], right=sets[1])
        except ValueError as err:
            raise renamed("Rotation.reduce", err) from None
        out = self._new(red.quat, frames)
        return (out, red.left_index, red.right_index) if return_indices else out

    # -- readers --------------------------------------------------------------

    def as_quat_wxyz(self):
        """Canonical unit quaternions (w, x, y, z), ``w ≥ 0``, shape (..., 4)."""
        return copy_array(self._data)

    def as_quat_xyzw(self):
        """Canonical unit quaternions in scalar-last order (x, y, z, w)."""
        return _reorder(self._data, _XYZW)

    def as_matrix(self):
        """Rotation matrices ᴬR_B, shape (..., 3, 3): columns are B's axes in A."""
        return _qt.matrix_from_quat(self._data)

    def as_axis_angle(self, *, degrees=False):
        """``(angle, axis)`` with angle in [0, π] (degrees: [0, 180]; shape
        (...)) and a unit axis (..., 3); at a half turn θ = π exactly and the
        axis's first non-zero component positive
        (:func:`rigidkit.axis_angle_from_quat`).  For every solution, the
        undefined axis at θ = 0 and the two at θ = π, use
        :func:`rigidkit.axis_angle_solutions` on :meth:`as_matrix`."""
        return _aa.axis_angle_from_quat(self._data, degrees=degrees)

    def as_rotvec(self, *, degrees=False):
        """Rotation vectors θr, norm in [0, π] (degrees: [0, 180]), shape (..., 3)."""
        return _aa.rotvec_from_quat(self._data, degrees=degrees)

    def as_mrp(self):
        """Modified Rodrigues parameters tan(θ/4) r, |p| ≤ 1 (θ ∈ [0, π]),
        shape (..., 3), as scipy's ``as_mrp``: see :func:`rigidkit.mrp_from_quat`
        (the shadow set: :func:`rigidkit.shadow_mrp_from_quat` on
        :meth:`as_quat_wxyz`)."""
        return _qt.mrp_from_quat(self._data)

    def as_euler(self, seq, *, degrees=False):
        """Euler angles (..., 3) in ``seq``, in the canonical ranges of
        :func:`rigidkit.euler_from_quat`.  Both branches and the gimbal-lock
        status: :func:`rigidkit.euler_solutions` on :meth:`as_matrix`."""
        return _eu.euler_from_quat(self._data, seq, degrees=degrees)

    def as_davenport(self, axes, order, *, degrees=False):
        """Davenport angles (..., 3) about the rows of ``axes``, in the
        canonical ranges of :func:`rigidkit.davenport_from_quat` (scipy's).
        Both branches and the gimbal-lock status:
        :func:`rigidkit.davenport_solutions` on :meth:`as_matrix`."""
        return _dv.davenport_from_quat(self._data, axes, order, degrees=degrees)

    def magnitude(self, *, degrees=False):
        """The rotation angle of each element, in [0, π] (degrees: [0, 180])."""
        return _aa.axis_angle_from_quat(self._data, degrees=degrees)[0]

    # -- group operations -----------------------------------------------------

    def inv(self):
        """The inverse ᴮR_A (frames swapped): the conjugate, made canonical
        as every stored quaternion is (at a half turn, w = 0, the conjugate
        is −q, and the canonical form is q itself: a half turn is its own
        inverse)."""
        return self._new(_qt.quat_canonical(_qt.quat_conj(self._data)), (self._frames[1], self._frames[0]))

    def __mul__(self, other):
        # scipy composes with r1 * r2: here that is @, and * would be
        # ambiguous (elementwise? scaling?), so it is refused with the fix.
        raise TypeError(
            f"Rotation * {type(other).__name__} is not defined: use @ "
            "(R_AB @ R_BC composes, R_AB @ v_B rotates vectors; "
            "scipy's r1 * r2 is r1 @ r2)"
        )

    def __rmul__(self, other):
        raise TypeError(
            f"{type(other).__name__} * Rotation is not defined: use @ "
            "(R_AB @ R_BC composes, R_AB @ v_B rotates vectors; "
            "scipy's r1 * r2 is r1 @ r2)"
        )

    def __pow__(self, t):
        """``R ** t``: the rotation by t·θ about the axis of each element,
        θ ∈ [0, π] its angle (the shorter arc), as scipy's ``__pow__``
        (:func:`rigidkit.quat_pow`): ``R ** 0`` is the identity, ``R ** -1``
        the inverse, ``R ** 2`` is ``R @ R``.  ``t`` is a number or an array
        that broadcasts with the batch shape, in the rotations' dtype and
        library.  The power composes the rotation with itself, so the frames
        follow ``R @ R``: (A, A) stays (A, A); known frames A ≠ B raise
        :class:`~rigidkit.FrameMismatchError` (``inv()`` gives ᴮR_A)."""
        f = self._frames
        if f[0] is not None and f[1] is not None and f[0] != f[1]:
            raise FrameMismatchError(
                f"Rotation ** t: a power of a Rotation with frames {fmt_frames(f)} composes it with itself, "
                f"which needs the same frames on both sides (use inv() for the inverse)"
            )
        frames = compose_frames(f, f, "Rotation")
        a = self._data
        dtype = np.result_type(a.dtype, np.float32) if isinstance(a, np.ndarray) else a.dtype
        t = param_array(t, dtype, "Rotation ** t", like=a)
        try:
            return self._new(_qt.quat_canonical(_qt.quat_pow(a, t)), frames)
        except ValueError as err:
            raise renamed("Rotation ** t", err) from None

    def __matmul__(self, other):
        t = type(other)
        if t is Rotation:
            frames = self._frames
            if frames != (None, None) or other._frames != (None, None):
                frames = compose_frames(frames, other._frames, "Rotation")
            return self._new(_qt.quat_canonical(_qt.quat_mul(self._data, other._data)), frames)
        if t is Vector:
            frame = apply_frame(self._frames, other._frame, "Rotation", "Vector")
            return Vector._new(_qt.quat_apply(self._data, other._coords), frame)
        if t is Point:
            raise TypeError(
                "a Rotation does not act on a Point: where the point goes depends on the frames' origins; "
                "use a Pose (a Pose with zero translation if the origins coincide)"
            )
        if isinstance(other, FramedBatch):
            return NotImplemented
        try:
            return _qt.quat_apply(self._data, other)
        except ValueError as err:
            raise renamed("Rotation @ v", err) from None

    def angle_between(self, other, *, degrees=False):
        """The geodesic distance to ``other``: the angle in [0, π] (degrees:
        [0, 180]) of ``self.inv() @ other`` (frames must agree)."""
        if type(other) is not Rotation:
            raise TypeError("angle_between takes a Rotation")
        same_frames(self._frames, other._frames, "Rotation.angle_between")
        return _aa.axis_angle_from_quat(_qt.quat_mul(_qt.quat_conj(self._data), other._data), degrees=degrees)[0]

    def isclose(self, other, *, atol=None):
        """Whether each element is within the angle ``atol`` of ``other``'s
        (broadcast), as a bool array.  Default ``atol``:
        :func:`rigidkit.rotation_tolerance` of the dtype (√eps), the library's
        one tolerance for "is a rotation"."""
        if type(other) is not Rotation:
            raise TypeError("Rotation.isclose takes a Rotation")
        if atol is None:  # that of the dtype the two promote to: the smaller
            atol = min(default_tolerance(self._data), default_tolerance(other._data))
        return self.angle_between(other) <= atol

    def allclose(self, other, *, atol=None):
        """Whether every element is within the angle ``atol`` of ``other``'s
        and the frames agree (see :meth:`isclose`)."""
        return all_true(self.isclose(other, atol=atol), "Rotation.allclose")

    # -- statistics and interpolation -----------------------------------------

    def mean(self, weights=None):
        """The chordal L2 mean of the whole batch: the rotation R minimising
        Σ wᵢ ‖R − Rᵢ‖²_F, which is the rotation nearest to Σ wᵢ Rᵢ
        (Hartley, Trumpf, Dai & Li, "Rotation averaging", IJCV 2013, §5.3),
        computed with :func:`rigidkit.project_to_rotation`.

        Raises ValueError when the mean is not unique (the weighted sum of
        matrices has a degenerate nearest rotation, e.g. two rotations half a
        turn apart with equal weights)."""
        try:
            return self._new(_qt.quat_mean(self._data, weights), self._frames)
        except (ValueError, TypeError) as err:
            raise type(err)(str(renamed("Rotation.mean", err))) from None

    def slerp(self, other, t):
        """Spherical linear interpolation from ``self`` (t = 0) to ``other``
        (t = 1) along the shorter arc, at constant angular speed; ``t``
        broadcasts with the batch shapes.  Frames must agree and are kept.
        See :func:`rigidkit.slerp`."""
        if type(other) is not Rotation:
            raise TypeError("Rotation.slerp takes a Rotation")
        frames = same_frames(self._frames, other._frames, "Rotation.slerp")
        a, b = self._data, other._data
        dtype = np.result_type(a.dtype, b.dtype, np.float32) if isinstance(a, np.ndarray) else result_dtype(a, b)
        t = param_array(t, dtype, "Rotation.slerp", like=a)
        return self._new(_qt.quat_canonical(_qt.slerp(self._data, other._data, t)), frames)

    def interpolate(self, times, t):
        """Piecewise slerp through this 1-D batch of key rotations at strictly
        increasing ``times``, evaluated at ``t`` (any shape, within
        [times[0], times[-1]]).  Returns a Rotation of shape ``t.shape``."""
        if self.ndim != 1 or len(self) < 2:
            raise ValueError("Rotation.interpolate: the key rotations must be a 1-D batch of at least 2")
        try:
            return self._new(_qt.quat_interpolate(times, self._data, t), self._frames)
        except (ValueError, TypeError) as err:
            raise type(err)(str(renamed("Rotation.interpolate", err))) from None

    # -- display --------------------------------------------------------------

    def __repr__(self):
        frames = "" if self._frames == (None, None) else f", frames={self._frames!r}"
        if self.shape:
            return f"Rotation(shape={self.shape}{frames}, dtype={self.dtype})"
        try:
            M = np.asarray(self.as_matrix())
        except Exception:  # a lazy backend: do not compute for a repr
            return f"Rotation(quat_wxyz={self._data!r}{frames})"
        body = np.array2string(M, precision=4, suppress_small=True, separator=", ", prefix="Rotation(matrix=")
        return f"Rotation(matrix={body}{frames})"
