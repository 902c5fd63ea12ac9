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

// repr(v) for a message, cut after kReprChars characters ("... (N characters)"): a
// huge argument must not become a huge message. A repr that raises is described by its type.
inline constexpr Py_ssize_t kReprChars = 80;
std::string short_repr(const py::handle& v);

// What is wrong with a value that should hold n numbers: its shape (not a sequence or
// 1-d array of n), or the entry at `index` (None, a string, what float() refuses).
struct NumbersProblem {
  bool shape = false;
  std::size_t index = 0;
  py::object item;  // the entry that is not a number
  explicit operator bool() const { return shape || item; }
};
// n numbers (a list, tuple or anything numpy makes a 1-d array of) into out.
NumbersProblem read_numbers(const py::handle& v, std::size_t n, double* out);
// "WHAT: expected N numbers, got ..." or "WHAT[i]: must be a number, got None".
std::string numbers_message(const NumbersProblem& p, const py::handle& v, std::size_t n, const std::string& what);
// Five numbers as a Vec5; ValueError naming `what` (and the index of an entry that is not a number).
Vec5 to_vec5(const py::handle& v, const char* what);
// A finite number (not a bool, string or None); ValueError naming `what`.
double to_finite(const py::handle& v, const char* what);
// A str; TypeError naming `what` (pybind11's own message would dump every argument's repr).
std::string to_str(const py::handle& v, const char* what);
// A fresh numpy array holding a copy of an Eigen vector or matrix (row-major shape).
py::array_t<double> to_numpy(const Eigen::Ref<const Eigen::MatrixXd>& m, bool vector);
// JSON (summary.json's entries) as Python objects: dict, list, float, int, bool, None.
py::object to_python(const nlohmann::ordered_json& j);
// A Python value (dict, list, tuple, str, bool, int, float, None, numpy scalars and
// arrays) as a YAML tree; numbers are written as Python's repr (the shortest text that
// reads back exactly). Within an input file's bounds (io::kMaxYamlDepth, io::kMaxYamlNodes):
// beyond them io::ScenarioError under `source`, naming the path (`path` is the value's
// own, "" for a whole scenario); a value that contains itself is a TypeError.
YAML::Node to_yaml(const py::handle& v, const std::string& path, const std::string& source);
// A Python value as the value text of the override "path=value" (`--set`); `path` names it in errors.
std::string override_text(const py::handle& v, const std::string& path, const std::string& source);

}  // namespace biped::py_bind
