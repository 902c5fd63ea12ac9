#pragma once
// result.view() (docs/PYTHON.md): a biped.run result written as the folder
// `biped run` / `biped walk` writes, and the page `biped view` makes of it.
#include <memory>
#include <utility>
#include <vector>

#include "bindings.hpp"
#include "biped/scenario/walk_scenario.hpp"
#include "biped/sim/scenario.hpp"

namespace biped::py_bind {

// f(dir): writes a single step's <controller>.csv, summary.json and scenario.resolved.yaml into dir.
py::cpp_function single_step_writer(std::shared_ptr<const ScenarioResult> result, Scenario sc);
// f(dir): writes the walks (one controller: run.csv ... in dir; several: dir/<name>/ each).
using WalkPart = std::pair<WalkScenario, std::shared_ptr<const WalkRun>>;
py::cpp_function walk_writer(std::vector<WalkPart> walks);

void bind_view(py::module_& m);  // biped._biped._view_html(dir)

}  // namespace biped::py_bind
