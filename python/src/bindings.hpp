#pragma once
// The pieces of the extension biped._biped (docs/PYTHON.md), one file each:
// conversions (convert.cpp), the model (model_bindings.cpp), scenarios and
// their errors (scenario_bindings.cpp), runs and their zero-copy result
// arrays (run_bindings.cpp), Python controllers in the C++ loop
// (python_controller.cpp) and Monte Carlo campaigns (mc_bindings.cpp).
// The bindings use the library; nothing of the library uses them.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <nlohmann/json.hpp>
#include <string>
#include <yaml-cpp/yaml.h>

#include "biped/model/types.hpp"

namespace biped::py_bind {
namespace py = pybind11;

void bind_errors(py::module_& m);
void bind_model(py::module_& m);
void bind_scenario(py::module_& m);
void bind_run(py::module_& m);
void bind_mc(py::module_& m);
void bind_python_reference(py::module_& m);  // biped.Reference, what a Python controller is given

// Five numbers (a sequence or an array of shape (5,)) as a Vec5; ValueError naming `what`.
Vec5 to_vec5(const py::handle& v, const char* what);
// A fresh numpy array holding a copy of an Eigen vector or matrix (row-major shape).
py::array_t<double> to_numpy(const Eigen::Ref<const Eigen::MatrixXd>& m, bool vector);
// JSON (summary.json's entries) as Python objects: dict, list, float, int, bool, None.
py::object to_python(const nlohmann::ordered_json& j);
// A Python value (dict, list, tuple, str, bool, int, float, None) as a YAML tree;
// numbers are written as Python's repr (the shortest text that reads back exactly).
YAML::Node to_yaml(const py::handle& v, const std::string& path);
// A Python value as the value text of the override "path=value" (`--set`); `path` names it in errors.
std::string override_text(const py::handle& v, const std::string& path);

}  // namespace biped::py_bind
