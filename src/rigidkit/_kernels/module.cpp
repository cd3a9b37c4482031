// The extension module rigidkit._kernels._gufuncs: walks every family's table
// and registers one gufunc per row, after checking the row's signature
// string against its kernel's core shapes; and exports the constants the
// Python side needs (status codes, thresholds, the Euler sequence codes and
// lock signs), so that each has its one definition in the kernel headers.
#define RIGIDKIT_IMPORT_NUMPY
#include <string>

#include "axis_angle.hpp"
#include "euler.hpp"
#include "gufunc.hpp"
#include "matrix.hpp"
#include "numerics.hpp"
#include "pose.hpp"
#include "status.hpp"

namespace rigidkit {
extern const GufuncTable matrix_table;
extern const GufuncTable quat_table;
extern const GufuncTable axis_angle_table;
extern const GufuncTable coords_table;
extern const GufuncTable euler_table;
extern const GufuncTable pose_table;
extern const GufuncTable testing_table;  // test-only _test_* gufuncs (gu_testing.cpp)
}  // namespace rigidkit

namespace {

using rigidkit::GufuncTable;

const GufuncTable* const tables[] = {
    &rigidkit::matrix_table,
    &rigidkit::quat_table,
    &rigidkit::axis_angle_table,
    &rigidkit::coords_table,
    &rigidkit::euler_table,
    &rigidkit::pose_table,
    &rigidkit::testing_table,
};

// No loop takes extra data.
void* const no_data[2] = {nullptr, nullptr};

/// The gufunc signature of a row's core shapes: "(3,3),()->(4)".
std::string core_signature(const rigidkit::GufuncDef& d) {
  std::string sig;
  for (int a = 0; a < d.nin + d.nout; ++a) {
    if (a == d.nin) sig += "->";
    else if (a > 0) sig += ",";
    const rigidkit::Core c = d.core[a];
    sig += "(";
    if (c.rank() >= 1) sig += std::to_string(c.d0);
    if (c.rank() == 2) sig += "," + std::to_string(c.d1);
    sig += ")";
  }
  return sig;
}

/// "" if `signature` (spaces ignored) is the one of the row's core shapes,
/// else the message of the ImportError.
std::string signature_error(const rigidkit::GufuncDef& d, const char* signature) {
  std::string given;
  for (const char* p = signature; *p; ++p)
    if (*p != ' ') given += *p;
  const std::string core = core_signature(d);
  if (given == core) return "";
  return std::string("rigidkit._kernels._gufuncs: the table row of ") + d.name + " gives the signature '" + signature +
         "', but its kernel's core shapes (K::core) are '" + core + "'";
}

const rigidkit::GufuncDef* find_row(const char* name) {
  for (const GufuncTable* t : tables)
    for (int i = 0; i < t->count; ++i)
      if (std::string(t->rows[i].name) == name) return &t->rows[i];
  return nullptr;
}

/// _signature_error(name, signature): the check add_table makes, for tests:
/// None if `signature` matches the registered gufunc's core shapes, else the
/// message import would fail with.
PyObject* py_signature_error(PyObject*, PyObject* args) {
  const char *name, *signature;
  if (!PyArg_ParseTuple(args, "ss", &name, &signature)) return nullptr;
  const rigidkit::GufuncDef* d = find_row(name);
  if (d == nullptr) {
    PyErr_Format(PyExc_KeyError, "no gufunc %s", name);
    return nullptr;
  }
  const std::string err = signature_error(*d, signature);
  if (err.empty()) Py_RETURN_NONE;
  return PyUnicode_FromString(err.c_str());
}

PyMethodDef methods[] = {
    {"_signature_error", py_signature_error, METH_VARARGS, "The registration check of a gufunc signature (tests)."},
    {nullptr, nullptr, 0, nullptr},
};

int add_table(PyObject* module, const GufuncTable& table) {
  for (int i = 0; i < table.count; ++i) {
    const rigidkit::GufuncDef& d = table.rows[i];
    const std::string err = signature_error(d, d.signature);
    if (!err.empty()) {
      PyErr_SetString(PyExc_ImportError, err.c_str());
      return -1;
    }
    // NumPy keeps these pointers: they live as long as the module (static tables).
    PyObject* uf = PyUFunc_FromFuncAndDataAndSignature(
        const_cast<PyUFuncGenericFunction*>(d.loops), const_cast<void**>(no_data), const_cast<char*>(d.types), 2, d.nin, d.nout,
        PyUFunc_None, d.name, d.doc, 0, d.signature);
    if (uf == nullptr) return -1;
    if (PyModule_AddObject(module, d.name, uf) < 0) {
      Py_DECREF(uf);
      return -1;
    }
  }
  return 0;
}

PyModuleDef moduledef = {PyModuleDef_HEAD_INIT, "_gufuncs", "rigidkit's compiled gufunc kernels.", -1, methods, nullptr, nullptr, nullptr, nullptr};

// -- exported constants ------------------------------------------------------

/// module.name = value, stealing the reference; false on error.
bool add(PyObject* m, const char* name, PyObject* value) {
  if (value == nullptr) return false;
  if (PyModule_AddObject(m, name, value) < 0) {
    Py_DECREF(value);
    return false;
  }
  return true;
}

/// d[key] = value, stealing value's reference; false on error.
bool set_item(PyObject* d, PyObject* key, PyObject* value) {
  if (key == nullptr || value == nullptr) {
    Py_XDECREF(key);
    Py_XDECREF(value);
    return false;
  }
  const int r = PyDict_SetItem(d, key, value);
  Py_DECREF(key);
  Py_DECREF(value);
  return r == 0;
}

template <int N>
PyObject* float_tuple(const double (&c)[N]) {
  PyObject* t = PyTuple_New(N);
  if (t == nullptr) return nullptr;
  for (int k = 0; k < N; ++k) {
    PyObject* x = PyFloat_FromDouble(c[k]);
    if (x == nullptr) {
      Py_DECREF(t);
      return nullptr;
    }
    PyTuple_SET_ITEM(t, k, x);
  }
  return t;
}

/// The Euler sequences: EULER_SEQUENCE_CODES (name -> code, by
/// euler_seq_code), EULER_DECODED (code -> (i, j, k, proper, extrinsic,
/// parity) of the intrinsic product, by decode_euler_code) and
/// EULER_LOCK_SIGMA (name -> (σ at β = π/2 or 0, σ at β = −π/2 or π), by
/// lock_sigma).
bool add_euler(PyObject* m) {
  PyObject* codes = PyDict_New();
  PyObject* decoded = PyDict_New();
  PyObject* sigma = PyDict_New();
  bool ok = codes && decoded && sigma;
  for (int ext = 0; ok && ext < 2; ++ext)
    for (int a0 = 0; ok && a0 < 3; ++a0)
      for (int a1 = 0; ok && a1 < 3; ++a1)
        for (int a2 = 0; ok && a2 < 3; ++a2) {
          const int code = rigidkit::euler_seq_code(a0, a1, a2, ext != 0);
          rigidkit::EulerSeq s{};
          if (!rigidkit::decode_euler_code(code, s)) continue;
          char name[4] = {char((ext ? 'x' : 'X') + a0), char((ext ? 'x' : 'X') + a1), char((ext ? 'x' : 'X') + a2), 0};
          ok = set_item(codes, PyUnicode_FromString(name), PyLong_FromLong(code)) &&
               set_item(decoded, PyLong_FromLong(code),
                        Py_BuildValue("(iiiOOi)", s.i, s.j, s.k, s.proper ? Py_True : Py_False,
                                      s.extrinsic ? Py_True : Py_False, s.parity)) &&
               set_item(sigma, PyUnicode_FromString(name),
                        Py_BuildValue("(ii)", rigidkit::lock_sigma(s, true), rigidkit::lock_sigma(s, false)));
        }
  if (!ok) {
    Py_XDECREF(codes);
    Py_XDECREF(decoded);
    Py_XDECREF(sigma);
    return false;
  }
  const bool a = add(m, "EULER_SEQUENCE_CODES", codes);
  const bool b = add(m, "EULER_DECODED", decoded);
  const bool c = add(m, "EULER_LOCK_SIGMA", sigma);
  return a && b && c;
}

bool add_constants(PyObject* m) {
  namespace rk = rigidkit;
  PyObject* status = PyDict_New();
  if (status == nullptr) return false;
  for (const rk::StatusName& s : rk::kStatusNames)
    if (!set_item(status, PyUnicode_FromString(s.name), PyLong_FromLong(static_cast<int>(s.code)))) {
      Py_DECREF(status);
      return false;
    }
  return add(m, "STATUS_CODES", status) && add(m, "LOCK_EPS", PyFloat_FromDouble(rk::kLockEps)) &&
         add(m, "EULER_NEAR_LOCK", PyFloat_FromDouble(rk::kNearLock)) &&
         add(m, "HALF_TURN_EPS", PyFloat_FromDouble(rk::kHalfTurnEps)) &&
         add(m, "ROTATION_ENTRY_BOUND", PyFloat_FromDouble(rk::kRotationEntryBound)) &&
         add(m, "FLOAT32_OVERFLOW", PyFloat_FromDouble(rk::kFloat32Overflow)) &&
         add(m, "POSE_SIN_SERIES", float_tuple(rk::pose_detail::kSinSeries)) &&
         add(m, "POSE_SIN_SERIES_BELOW", PyFloat_FromDouble(rk::pose_detail::kSinSeriesBelow)) &&
         add(m, "POSE_COT_SERIES", float_tuple(rk::pose_detail::kCotSeries)) &&
         add(m, "POSE_COT_SERIES_BELOW", PyFloat_FromDouble(rk::pose_detail::kCotSeriesBelow)) && add_euler(m);
}

}  // namespace

PyMODINIT_FUNC PyInit__gufuncs(void) {
  import_array();
  import_umath();
  PyObject* m = PyModule_Create(&moduledef);
  if (m == nullptr) return nullptr;
  for (const GufuncTable* t : tables) {
    if (add_table(m, *t) < 0) {
      Py_DECREF(m);
      return nullptr;
    }
  }
  if (!add_constants(m)) {
    Py_DECREF(m);
    return nullptr;
  }
  return m;
}
