"""rigidkit: the position and orientation of rigid bodies.

Rotation matrices, unit quaternions, axis-angle and rotation vectors, Euler
angles in all 24 conventions,
cylindrical and spherical coordinates, and the change of coordinates between
frames, as NumPy gufuncs that broadcast over any batch shape, keep float32 and
float64, report singular cases with a per-element Status, and reject bad input
instead of returning garbage.  Conventions are
in ``docs/conventions.md``: matrices act on column vectors, ``R_AB`` is the
orientation of frame B in frame A, quaternions are Hamilton and scalar-first
(w, x, y, z).
"""

from ._status import Status
from .axis_angle import (
    AxisAngle,
    AxisAngleSolutions,
    axis_angle_apply,
    axis_angle_from_matrix,
    axis_angle_from_quat,
    axis_angle_solutions,
    matrix_from_axis_angle,
    matrix_from_rotvec,
    quat_from_rotvec,
    rotvec_from_matrix,
    rotvec_from_quat,
)
from .coordinates import (
    Coordinates,
    cartesian_from_cylindrical,
    cartesian_from_spherical,
    cylindrical_from_cartesian,
    spherical_from_cartesian,
)
from .davenport import (
    davenport_from_matrix,
    davenport_from_quat,
    davenport_solutions,
    matrix_from_davenport,
    quat_from_davenport,
)
from .euler import (
    EulerSolutions,
    euler_from_matrix,
    euler_from_quat,
    euler_solutions,
    matrix_from_euler,
    quat_from_euler,
)
from .matrices import (
    chain_apply,
    chain_cost,
    direction_cosines,
    is_rotation,
    matrix_apply,
    matrix_from_axes,
    matrix_inv,
    matrix_mul,
    numerical_rank,
    orthonormality,
    project_to_rotation,
    rotation_tolerance,
    rotx,
    roty,
    rotz,
    skew,
    sym_skew,
    vee,
)
from .quaternions import (
    matrix_from_quat,
    quat_apply,
    quat_canonical,
    quat_conj,
    quat_from_axis_angle,
    quat_from_matrix,
    quat_from_xyzw,
    quat_identity,
    quat_interpolate,
    quat_inv,
    quat_mean,
    quat_mul,
    quat_norm,
    quat_normalize,
    quat_to_xyzw,
    slerp,
)
from .poses import (
    TransformParts,
    is_transform,
    transform_apply,
    transform_exp,
    transform_from,
    transform_interp,
    transform_inv,
    transform_log,
    transform_mul,
    transform_parts,
    transform_from_pq,
    pq_from_transform,
    transform_from_dual_quat,
    dual_quat_from_transform,
)

# Issue 14 (align): Wahba's problem.
from .alignment import Alignment, align_vectors
# Issue 14 (groups): the finite rotation groups and the reduction by them.
from .groups import Reduction, quat_group, quat_reduce

# The objects, thin over the functional API above.
from .frames import FrameGraph, FrameGraphError, FrameMismatchError, Point, Vector
# Issue 15: the FrameGraph errors, each a FrameGraphError.
from .frames import ExtrapolationError, LoopError, NoPathError, NotRigidError, UnknownFrameError
from .pose import Pose
from .rotation import Rotation
from .spline import RotationSpline

__version__ = "0.1.0"

# issue 14 (mrp): modified Rodrigues parameters and powers
from .quaternions import mrp_from_quat, quat_from_mrp, quat_pow, shadow_mrp_from_quat

__all__ = [
    "Status",
    "AxisAngle",
    "AxisAngleSolutions",
    "axis_angle_apply",
    "axis_angle_from_matrix",
    "axis_angle_from_quat",
    "axis_angle_solutions",
    "matrix_from_axis_angle",
    "matrix_from_rotvec",
    "quat_from_rotvec",
    "rotvec_from_matrix",
    "rotvec_from_quat",
    "chain_apply",
    "chain_cost",
    "direction_cosines",
    "is_rotation",
    "matrix_apply",
    "matrix_from_axes",
    "matrix_inv",
    "matrix_mul",
    "numerical_rank",
    "orthonormality",
    "project_to_rotation",
    "rotation_tolerance",
    "rotx",
    "roty",
    "rotz",
    "skew",
    "sym_skew",
    "vee",
    "matrix_from_quat",
    "quat_apply",
    "quat_canonical",
    "quat_conj",
    "quat_from_axis_angle",
    "quat_from_matrix",
    "quat_from_xyzw",
    "quat_identity",
    "quat_interpolate",
    "quat_mean",
    "quat_inv",
    "quat_mul",
    "quat_norm",
    "quat_normalize",
    "quat_to_xyzw",
    "slerp",
    "TransformParts",
    "transform_from",
    "transform_parts",
    "is_transform",
    "transform_mul",
    "transform_inv",
    "transform_apply",
    "transform_exp",
    "transform_log",
    "transform_interp",
    "EulerSolutions",
    "matrix_from_euler",
    "quat_from_euler",
    "euler_from_matrix",
    "euler_from_quat",
    "euler_solutions",
    "matrix_from_davenport",
    "quat_from_davenport",
    "davenport_from_matrix",
    "davenport_from_quat",
    "davenport_solutions",
    "Coordinates",
    "cylindrical_from_cartesian",
    "cartesian_from_cylindrical",
    "spherical_from_cartesian",
    "cartesian_from_spherical",
    "FrameGraph",
    "FrameGraphError",
    "UnknownFrameError",
    "NoPathError",
    "ExtrapolationError",
    "NotRigidError",
    "LoopError",
    "FrameMismatchError",
    "Point",
    "Pose",
    "Rotation",
    "RotationSpline",
    "Vector",
    # Issue 14: modified Rodrigues parameters and powers.
    "mrp_from_quat",
    "shadow_mrp_from_quat",
    "quat_from_mrp",
    "quat_pow",
    # Issue 14 (align): Wahba's problem.
    "Alignment",
    "align_vectors",
    # Issue 14 (groups): point groups, reduction, (p, q) and dual-quaternion poses.
    "Reduction",
    "quat_group",
    "quat_reduce",
    "transform_from_pq",
    "pq_from_transform",
    "transform_from_dual_quat",
    "dual_quat_from_transform",
]
