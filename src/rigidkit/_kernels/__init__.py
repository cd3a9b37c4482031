"""Compiled kernels: NumPy generalized ufuncs with float32 and float64 loops.

``_gufuncs`` holds one gufunc per table row of ``gu_<family>.cpp``.  They are
an implementation detail: the public functions in :mod:`rigidkit` call them
(through :mod:`rigidkit._dispatch`) and turn invalid elements into errors.
The ``_test_*`` gufuncs (``gu_testing.cpp``) are for tests only: each is one
call of a hand-written function of ``trig.hpp``, scored in ulps by
tests/test_trig.py and benchmarks/measure_trig_ulp.py; no public function
uses them.

``_gufuncs`` also exports the constants whose one definition is in the
kernel headers, for the Python side to read: ``STATUS_CODES`` (name -> code,
status.hpp; rigidkit.Status), ``LOCK_EPS``, ``EULER_NEAR_LOCK``,
``EULER_SEQUENCE_CODES`` (name -> code), ``EULER_DECODED`` (code -> (i, j,
k, proper, extrinsic, parity)) and ``EULER_LOCK_SIGMA`` (name -> (σ at
β = π/2 or 0, σ at β = −π/2 or π)) of euler.hpp, ``HALF_TURN_EPS``
(axis_angle.hpp), ``ROTATION_ENTRY_BOUND`` (matrix.hpp), ``FLOAT32_OVERFLOW``
(numerics.hpp) and the pose series ``POSE_SIN_SERIES``, ``POSE_COT_SERIES``
with their ranges ``POSE_SIN_SERIES_BELOW``, ``POSE_COT_SERIES_BELOW``
(pose.hpp).  ``_signature_error(name, signature)`` is the check module
import makes of every row's signature string against its kernel's core
shapes (for tests).
"""
