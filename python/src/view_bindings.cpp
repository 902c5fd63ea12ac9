// The files of a biped.run result, as the CLI writes them (the same writers, so
// `biped view` and biped.Result.view() read one format), and the page itself.
#include "view_bindings.hpp"

#include <fmt/format.h>

#include "biped/io/output.hpp"
#include "biped/io/output_folder.hpp"
#include "biped/scenario/results.hpp"
#include "biped/scenario/scenario_yaml.hpp"
#include "biped/scenario/walk_output.hpp"
#include "biped/view/view.hpp"

namespace biped::py_bind {
namespace fs = std::filesystem;

namespace {
constexpr const char* kCommand = "biped.run (Python)";
}

py::cpp_function single_step_writer(std::shared_ptr<const ScenarioResult> result, Scenario sc) {
  return py::cpp_function(
      [result, sc](const std::string& folder) {
        const fs::path dir(folder);  // the GIL held: a Python controller in the scenario may be asked for its form
        io::claim_output_dir(dir, io::FolderKind::Run, kCommand);
        auto planned = io::result_files(*result);
        std::string yaml;
        try {  // a scenario with a Python controller has no file form: the page then draws the paper's robot
          yaml = io::scenario_to_yaml_text(sc);
          planned.push_back("scenario.resolved.yaml");
        } catch (const std::exception&) {
        }
        io::start_outputs(dir, planned);
        if (!yaml.empty()) io::write_file_atomic(dir / "scenario.resolved.yaml", yaml);
        io::write_results(dir, *result);
      },
      py::arg("folder"));
}

py::cpp_function walk_writer(std::vector<WalkPart> walks) {
  return py::cpp_function(
      [walks](const std::string& folder) {
        const fs::path dir(folder);  // the GIL held: a Python controller in the scenario may be asked for its form
        io::claim_output_dir(dir, io::FolderKind::Run, kCommand);
        if (walks.size() == 1) {
          write_walk_results(dir, walks.front().first, walks.front().second->result);
          return;
        }
        std::vector<std::string> planned;
        for (const auto& w : walks) planned.push_back(w.first.controllers.front().name + "/");
        io::start_outputs(dir, planned);
        for (const auto& w : walks)
          write_walk_results(dir / w.first.controllers.front().name, w.first, w.second->result);
      },
      py::arg("folder"));
}

void bind_view(py::module_& m) {
  m.def(
      "_view_html",
      [](const std::string& folder) {
        const fs::path dir(folder);
        py::gil_scoped_release release;
        return view::page_html(view::folder_data(dir, dir));
      },
      py::arg("folder"), "The HTML page `biped view FOLDER` writes (the page's links relative to FOLDER).");
}

}  // namespace biped::py_bind
