// NumPy's C API, included the same way by every translation unit of the
// extension: module.cpp imports it, the family tables only refer to it.
#pragma once

#define PY_SSIZE_T_CLEAN
#include <Python.h>

#define NPY_NO_DEPRECATED_API NPY_2_0_API_VERSION
#define NPY_TARGET_VERSION NPY_2_0_API_VERSION
#define PY_ARRAY_UNIQUE_SYMBOL rigidkit_ARRAY_API
#define PY_UFUNC_UNIQUE_SYMBOL rigidkit_UFUNC_API
#ifndef RIGIDKIT_IMPORT_NUMPY
#define NO_IMPORT_ARRAY
#define NO_IMPORT_UFUNC
#endif
#include <numpy/arrayobject.h>
#include <numpy/ufuncobject.h>
