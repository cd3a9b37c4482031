"""``rigidkit.scipy``: scipy.spatial.transform's interface, computed by rigidkit.

Change one import line::

    from scipy.spatial.transform import Rotation, Slerp   # before
    from rigidkit.scipy import Rotation, Slerp            # after

and the same code runs on rigidkit's kernels: scipy's names, signatures,
argument orders, defaults, return types, errors and warnings, with rigidkit's
accuracy (exact Euler angles near gimbal lock) and speed.  The proof is
scipy's own test suite, run unmodified against this package by
``tests/test_scipy_suite.py``; what it does differently on purpose, and why,
is :data:`DEVIATIONS` (test name -> reason) and :data:`DIFFERENCES`
(behaviour -> reason).

Examples
--------
>>> import numpy as np
>>> from rigidkit.scipy import Rotation
>>> r = Rotation.from_euler("zyx", [90, 0, 0], degrees=True)
>>> r.apply([1.0, 0.0, 0.0]).round(12) + 0.0
array([0., 1., 0.])
>>> (r * r.inv()).magnitude().round(12) + 0.0
np.float64(0.0)

Near gimbal lock (where scipy's warning is emitted, here suppressed) the
angles still rebuild the rotation to a few eps:

>>> R = Rotation.from_euler("zyx", [0.3, np.pi / 2 - 1e-9, 0.2])
>>> angles = R.as_euler("zyx", suppress_warnings=True)
>>> err = np.abs(Rotation.from_euler("zyx", angles).as_matrix() - R.as_matrix()).max()
>>> bool(err < 8 * np.finfo(float).eps)
True
"""

from ._rigid_transform import RigidTransform
from ._rotation import Rotation, Slerp
from ._spline import RotationSpline

__all__ = ["Rotation", "Slerp", "RotationSpline", "RigidTransform", "DEVIATIONS", "DIFFERENCES"]

# scipy test (file::name, parameters stripped) -> why rigidkit.scipy differs
# on purpose.  tests/test_scipy_suite.py reads this table: a listed test may
# fail, and docs/switching-from-scipy.md shows it.
DEVIATIONS: dict[str, str] = {
    "test_rigid_transform.py::test_from_dual_quat": (
        "RigidTransform.from_dual_quat rejects a dual quaternion whose real part is zero (ValueError: it has no "
        "rotation, and normalising it divides by zero), where scipy silently takes the identity rotation and its "
        "test expects that; every other case of the test is scipy's result to rounding."
    ),
}

# What rigidkit.scipy does differently from scipy on purpose where no test of
# scipy's fails for it (behaviour -> reason), for docs/switching-from-scipy.md.
DIFFERENCES: dict[str, str] = {
    "as_euler near gimbal lock": (
        "rigidkit's angles are exact: they rebuild the rotation to a few eps in every regime, where "
        "scipy's lose up to 1e6 eps within 1e-7 rad of the lock (it sets the third angle to zero there; "
        "rigidkit only at the lock itself, to about an eps).  The UserWarning is emitted by scipy's rule "
        "(middle angle within 1e-7 rad of the lock), so code that catches it keeps working."
    ),
    "as_davenport": "rigidkit.davenport_from_quat, exact in every regime, as as_euler; the warning follows "
    "rigidkit.davenport_solutions' GIMBAL_LOCK status (within about an eps of the lock).",
    "quaternion sign after from_euler, from_rotvec, **, Slerp, from_davenport, mean": (
        "the canonical quaternion (w >= 0) of the same rotation, where scipy's product of elementary "
        "rotations may give -q: as_quat(canonical=False) can differ in sign, as_quat(canonical=True), "
        "matrices, angles and vectors do not (scipy's from_rotvec gives w = cos(θ/2) < 0 for θ > π).  from_quat, "
        "from_mrp, from_matrix, align_vectors (largest component positive, as scipy's), products and inv keep "
        "scipy's sign."
    ),
    "align_vectors with a set that does not determine the rotation": (
        "ValueError (rigidkit.align_vectors: all vectors parallel, or a half-turn-symmetric set), where scipy "
        "warns and returns one of the infinitely many rotations."
    ),
    "Rotation.random": "the same draws as scipy's for the same rng (four standard normals per rotation), "
    "normalised by rigidkit.",
    "array types": "NumPy input is read as float64, as scipy does; other Array API arrays go through "
    "rigidkit's dispatch (the NumPy backend is the one scipy's suite is run with here).",
}
