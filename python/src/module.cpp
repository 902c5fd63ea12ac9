// The extension module biped._biped; the package biped (python/biped/) is its public face.
#include "bindings.hpp"
#include "python_controller.hpp"
#include "view_bindings.hpp"

PYBIND11_MODULE(_biped, m) {
  namespace pb = biped::py_bind;
  m.doc() = "C++ core of the biped package (docs/PYTHON.md)";
  m.attr("__version__") = BIPED_PY_VERSION;  // the project version (CMakeLists.txt)
  pb::register_python_controller_kind();
  pb::bind_errors(m);
  pb::bind_model(m);
  pb::bind_scenario(m);
  pb::bind_python_reference(m);
  pb::bind_run(m);
  pb::bind_mc(m);
  pb::bind_view(m);
  m.def(
      "_short_repr", [](const pybind11::handle& v) { return pb::short_repr(v); },
      "repr() cut for a message (the helper every message of the package uses).");
}
