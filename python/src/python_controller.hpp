#pragma once
// A controller written in Python (a biped.Controller subclass) in the C++ loop:
// a registered kind "python" whose parameters hold the Python object, so
// run_scenario and the walks build and run it as any other kind, with the same
// metrics. compute() takes the GIL for each call (the run releases it).
#include <memory>
#include <pybind11/pybind11.h>

#include "biped/control/registry.hpp"

namespace biped::py_bind {

// The Python object, released under the GIL whichever thread drops the last reference.
struct PyObjectHandle {
  explicit PyObjectHandle(pybind11::object o) : obj(std::move(o)) {}
  ~PyObjectHandle();
  PyObjectHandle(const PyObjectHandle&) = delete;
  PyObjectHandle& operator=(const PyObjectHandle&) = delete;
  pybind11::object obj;
};

struct PythonControllerParams {
  std::shared_ptr<PyObjectHandle> handle;  // null in a scenario file's `kind: python`: an error when built
};

inline constexpr const char* kPythonKind = "python";

// Registers the kind (once, at import).
void register_python_controller_kind();
// A spec of kind "python" named `name` running `obj` (anything with compute(t, q, dq, ref)).
ControllerSpec python_controller_spec(const std::string& name, pybind11::object obj);

}  // namespace biped::py_bind
