"""``rigidkit.scipy``: scipy.spatial.transform's interface, computed by rigidkit.

Change one import line::

    from scipy.spatial.transform import Rotation, Slerp   # before
    from rigidkit.scipy import Rotation, Slerp            # after

and the same code runs on rigidkit's kernels: scipy's names, signatures,
argument orders, defaults, return types, errors and warnings, with rigidkit's
accuracy (exact Euler angles near gimbal lock) and speed.  The proof is
scipy's own test suite, run unmodified against this package by
``tests/test_scipy_suite.py``; what it does differently on purpose, and why,
is :data:`DEVIATIONS` (test name -> reason).
"""

from ._rotation import Rotation, Slerp

__all__ = ["Rotation", "Slerp", "DEVIATIONS"]

# scipy test (file::name, parameters stripped) -> why rigidkit.scipy differs
# on purpose.  tests/test_scipy_suite.py reads this table: a listed test may
# fail, and docs/switching-from-scipy.md shows it.
DEVIATIONS: dict[str, str] = {}
