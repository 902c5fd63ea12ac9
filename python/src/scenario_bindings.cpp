// biped.load_scenario / biped.Scenario / biped.ScenarioError.
#include <fmt/format.h>
#include <pybind11/stl/filesystem.h>

#include "bindings.hpp"
#include "biped/control/registry.hpp"
#include "biped/io/yaml_read.hpp"
#include "py_scenario.hpp"

namespace biped::py_bind {

void bind_errors(py::module_& m) {
  // Every loader's error (scenario, walking, campaign, --set): its message is the CLI's.
  py::register_exception<io::ScenarioError>(m, "ScenarioError", PyExc_ValueError);
}

void bind_scenario(py::module_& m) {
  py::class_<PyScenario>(m, "Scenario", R"(A scenario (single step, walking, or a Monte Carlo campaign), checked
by the CLI's strict loader whenever it changes (docs/SCENARIO.md, WALKING.md, MONTE_CARLO.md).)")
      .def(
          "set",
          [](PyScenario& s, const py::object& path_arg, const py::object& value) {
            const std::string path = to_str(path_arg, "path");
            s.set(path + "=" + override_text(value, path, s.source()));
            return &s;
          },
          py::arg("path"), py::arg("value"), py::return_value_policy::reference_internal,
          "Sets a key as `--set path=value` does (e.g. set(\"sim.mode\", \"sampled\"), set(\"controllers[2].smc.phi\", "
          "0.05)); raises ScenarioError, leaving the scenario unchanged, when the result is invalid. Returns self.")
      .def_property_readonly("name", &PyScenario::name, "The scenario's name.")
      .def_property_readonly(
          "kind",
          [](const PyScenario& s) {
            switch (s.kind()) {
              case ScenarioKind::SingleStep: return "single_step";
              case ScenarioKind::Walking: return "walking";
              case ScenarioKind::Campaign: return "campaign";
            }
            return "";
          },
          "'single_step', 'walking' or 'campaign'.")
      .def_property_readonly("source", &PyScenario::source, "The file it was read from, or <dict>.")
      .def_property_readonly(
          "controllers",
          [](const PyScenario& s) {
            std::vector<std::string> names;
            if (s.kind() == ScenarioKind::Walking)
              for (const auto& c : s.walking().controllers) names.push_back(c.name);
            else if (s.kind() == ScenarioKind::Campaign)
              names = s.campaign().controllers;
            else
              for (const auto& c : s.single_step().controllers) names.push_back(c.name);
            return names;
          },
          "The names of the scenario's controllers.")
      .def("resolved_yaml", &PyScenario::resolved_yaml,
           "Everything the scenario uses, defaults included (scenario.resolved.yaml).")
      .def("yaml", &PyScenario::tree_text, "The tree as given, overrides applied (YAML text).")
      .def(py::pickle([](const PyScenario& s) { return py::make_tuple(s.tree_text(), s.source()); },
                      [](const py::tuple& t) {
                        const std::string source = t[1].cast<std::string>();  // bounded as a file is
                        return PyScenario::from_tree(io::parse_yaml_text(t[0].cast<std::string>(), source), source);
                      }))
      .def("__repr__",
           [](const PyScenario& s) { return fmt::format("<biped.Scenario {} ({})>", s.name(), s.source()); });

  m.def("_load_file", &PyScenario::from_file, py::arg("path"));
  m.def(
      "_load_tree", [](const py::object& tree) { return PyScenario::from_tree(to_yaml(tree, "", "<dict>"), "<dict>"); },
      py::arg("tree"));
  m.def("controller_kinds", &controller_kinds, "The registered controller kinds (`kind:` in a scenario).");
}

}  // namespace biped::py_bind
