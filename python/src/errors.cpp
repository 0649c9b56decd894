// The library's exceptions as Python exceptions of matching types, with the library's messages
// (the CLI prints the same ones, adding its flag names), and the callbacks' bridges.
//
//   treemesh.Error(Exception)
//   +-- ParameterError(Error, ValueError)     CLI exit 2
//   +-- InputError(Error, ValueError)         CLI exit 3
//   |   +-- ParseError(InputError)            .file, .line
//   +-- IoError(Error, OSError)               CLI exit 4
//   +-- CheckError(Error, RuntimeError)       CLI exit 5 (raised by the Python layer)
#include <Python.h>
#include <nanobind/stl/string.h>

#include "common.h"

namespace treemesh::python {

namespace {

PyObject* g_error = nullptr;
PyObject* g_parameter = nullptr;
PyObject* g_input = nullptr;
PyObject* g_parse = nullptr;
PyObject* g_io = nullptr;
PyObject* g_check = nullptr;

/// A new exception class treemesh.NAME with the given bases, added to the module.
PyObject* new_error(nb::module_& m, const char* name, std::initializer_list<PyObject*> bases,
                    const char* doc) {
  PyObject* tuple = PyTuple_New(static_cast<Py_ssize_t>(bases.size()));
  Py_ssize_t i = 0;
  for (PyObject* b : bases) {
    Py_INCREF(b);
    PyTuple_SET_ITEM(tuple, i++, b);
  }
  const std::string qualified = std::string("treemesh.") + name;
  PyObject* type = PyErr_NewExceptionWithDoc(qualified.c_str(), doc, tuple, nullptr);
  Py_DECREF(tuple);
  if (!type) throw nb::python_error();
  m.attr(name) = nb::borrow(type);
  return type;  // kept for the process's life (the module holds a reference as well)
}

void set_parse_error(const ParseError& e) {
  PyObject* inst = PyObject_CallFunction(g_parse, "s", e.what());
  if (!inst) return;
  PyObject* file = PyUnicode_FromString(e.file().c_str());
  PyObject* line = PyLong_FromSize_t(e.line());
  PyObject_SetAttrString(inst, "file", file);
  PyObject_SetAttrString(inst, "line", line);
  Py_XDECREF(file);
  Py_XDECREF(line);
  PyErr_SetObject(g_parse, inst);
  Py_DECREF(inst);
}

}  // namespace

void register_errors(nb::module_& m) {
  g_error = new_error(m, "Error", {PyExc_Exception}, "Any treemesh failure.");
  g_parameter = new_error(m, "ParameterError", {g_error, PyExc_ValueError},
                          "An out-of-range parameter (the CLI's exit code 2).");
  g_input = new_error(m, "InputError", {g_error, PyExc_ValueError},
                      "Unusable input data: empty, NaN, degenerate, not closed, ... (exit 3).");
  g_parse = new_error(m, "ParseError", {g_input},
                      "A malformed file; .file and .line say where (exit 3).");
  g_io = new_error(m, "IoError", {g_error, PyExc_OSError},
                   "A file cannot be opened, read or written (exit 4).");
  g_check = new_error(m, "CheckError", {g_error, PyExc_RuntimeError},
                      "A validator rejected the library's own result: a bug (exit 5).");
  nb::register_exception_translator([](const std::exception_ptr& p, void*) {
    try {
      std::rethrow_exception(p);
    } catch (const ParseError& e) {
      set_parse_error(e);
    } catch (const ParameterError& e) {
      PyErr_SetString(g_parameter, e.what());
    } catch (const InputError& e) {
      PyErr_SetString(g_input, e.what());
    } catch (const IoError& e) {
      PyErr_SetString(g_io, e.what());
    } catch (const CheckFailed& e) {
      PyErr_SetString(g_check, e.what());
    } catch (const Error& e) {
      PyErr_SetString(g_error, e.what());
    }
  });
}

std::vector<int> ints_from(const IntVector& a, std::size_t n, const char* what) {
  if (a.shape(0) != n)
    throw InputError(std::string(what) + " has " + std::to_string(a.shape(0)) +
                     " entries, expected " + std::to_string(n));
  std::vector<int> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::int64_t v = a.data()[i];
    if (v < -2147483648LL || v > 2147483647LL)
      throw InputError(std::string(what) + "[" + std::to_string(i) + "] = " + std::to_string(v) +
                       " is not a 32-bit integer");
    out[i] = static_cast<int>(v);
  }
  return out;
}

ProgressFn progress_bridge(nb::handle callback) {
  return [callback](const ProgressEvent& e) {
    nb::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) throw CallbackRaised{};
    if (callback.is_none()) return;
    try {
      callback(std::string(e.stage), e.done, e.total);
    } catch (nb::python_error& err) {
      err.restore();
      throw CallbackRaised{};
    }
  };
}

template <int Dim>
std::function<double(const Vec<Dim>&)> size_function_bridge(nb::handle f) {
  if (f.is_none()) return {};
  return [f](const Vec<Dim>& x) {
    nb::gil_scoped_acquire gil;
    try {
      double* data = new double[Dim];
      for (int k = 0; k < Dim; ++k) data[k] = x[k];
      nb::capsule owner(data, [](void* p) noexcept { delete[] static_cast<double*>(p); });
      const nb::ndarray<nb::numpy, double, nb::ndim<1>> arg(data, {std::size_t(Dim)}, owner);
      return nb::cast<double>(f(arg));
    } catch (nb::python_error& err) {
      err.restore();
      throw CallbackRaised{};
    } catch (const nb::cast_error&) {
      PyErr_SetString(PyExc_TypeError, "size_function must return a number");
      throw CallbackRaised{};
    }
  };
}

template std::function<double(const Vec<2>&)> size_function_bridge<2>(nb::handle);
template std::function<double(const Vec<3>&)> size_function_bridge<3>(nb::handle);

}  // namespace treemesh::python
