// treemesh._core: the C++ side of the Python package (treemesh/__init__.py is the public face).
#include "common.h"

NB_MODULE(_core, m) {
  m.doc() = "treemesh's C++ library (use the treemesh package, not this module)";
  treemesh::python::register_errors(m);
  treemesh::python::bind_mesh(m);
  treemesh::python::bind_tree(m);
}
