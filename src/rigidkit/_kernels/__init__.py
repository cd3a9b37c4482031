"""Compiled kernels: NumPy generalized ufuncs with float32 and float64 loops.

``_gufuncs`` holds one gufunc per table row of ``gu_<family>.cpp``.  They are
an implementation detail: the public functions in :mod:`rigidkit` call them
(through :mod:`rigidkit._dispatch`) and turn invalid elements into errors.
"""
