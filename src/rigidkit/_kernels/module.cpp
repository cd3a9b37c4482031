// The extension module rigidkit._kernels._gufuncs: walks every family's table
// and registers one gufunc per row.
#define RIGIDKIT_IMPORT_NUMPY
#include "gufunc.hpp"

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

int add_table(PyObject* module, const GufuncTable& table) {
  for (int i = 0; i < table.count; ++i) {
    const rigidkit::GufuncDef& d = table.rows[i];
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

PyModuleDef moduledef = {PyModuleDef_HEAD_INIT, "_gufuncs", "rigidkit's compiled gufunc kernels.", -1, nullptr};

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
  return m;
}
