"""Compiled kernels: NumPy generalized ufuncs with float32 and float64 loops.

``_gufuncs`` holds one gufunc per table row of ``gu_<family>.cpp``.  They are
an implementation detail: the public functions in :mod:`rigidkit` call them
(through :mod:`rigidkit._dispatch`) and turn invalid elements into errors.
The ``_test_*`` gufuncs (``gu_testing.cpp``) are for tests only: each is one
call of a hand-written function of ``trig.hpp``, scored in ulps by
tests/test_trig.py and benchmarks/measure_trig_ulp.py; no public function
uses them.
"""
