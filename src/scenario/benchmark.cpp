#include "biped/scenario/benchmark.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "biped/io/gnuplot.hpp"
#include "biped/io/json_util.hpp"
#include "biped/io/output.hpp"
#include "biped/scenario/results.hpp"

namespace biped {

std::vector<BenchmarkRow> benchmark_rows(const ScenarioResult& result, const Scenario& sc, const std::string& file) {
  std::vector<BenchmarkRow> rows;
  for (const auto& run : result.runs) {
    const RunMetrics& m = run.metrics;
    BenchmarkRow r;
    r.scenario = sc.name;
    r.file = file;
    r.controller = run.spec.name;
    r.kind = run.spec.kind;
    r.mode = to_string(result.mode);
    r.status = to_string(run.result.status);
    r.reason = run.result.reason;
    r.completed = run.result.ok();
    r.end_time_s = run.result.end_time_s;
    r.contact_valid = m.contact_valid;
    r.swing_foot_clear = m.swing_foot_clear;
    if (!r.completed) {  // the metrics of part of a run are not comparable with the others'
      const double none = std::nan("");
      r.max_error = r.rms_error = r.final_error = r.ise = r.itae = r.peak_torque = r.chattering = r.energy_J = none;
      rows.push_back(r);
      continue;
    }
    r.max_error = m.max_abs_error.maxCoeff();
    r.rms_error = m.rms_error.maxCoeff();
    r.final_error = m.final_abs_error.maxCoeff();
    r.ise = m.ise;
    r.itae = m.itae;
    r.peak_torque = m.max_abs_torque.maxCoeff();
    r.chattering = m.chattering.maxCoeff();
    r.energy_J = m.energy_J;
    rows.push_back(r);
  }
  return rows;
}

namespace {
// A table cell of a number, "—" when there is none (a run that did not complete).
std::string cell(double v, const char* spec) { return std::isfinite(v) ? fmt::format(fmt::runtime(spec), v) : "—"; }
}  // namespace

std::string benchmark_markdown(const std::vector<BenchmarkRow>& rows) {
  std::string s =
      "| scenario | controller | mode | status | max \\|e\\| (rad) | RMS e (rad) | final \\|e\\| (rad) | ISE (rad² s) "
      "| "
      "ITAE (rad s²) | peak \\|u\\| (N m) | RMS Δu per step (N m) | work ∫\\|u q̇\\| (J) | stance contact | swing foot "
      "|\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  bool any_failed = false;
  for (const auto& r : rows) {
    any_failed = any_failed || !r.completed;
    const std::string status = r.completed ? r.status : fmt::format("{} at t = {:.4g} s", r.status, r.end_time_s);
    const char* contact = !r.contact_valid ? "VIOLATED" : r.completed ? "valid" : "—";
    const char* swing = !r.swing_foot_clear ? "below ground" : r.completed ? "clear" : "—";
    s += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", r.scenario,
                     r.controller, r.mode, status, cell(r.max_error, "{:.3e}"), cell(r.rms_error, "{:.3e}"),
                     cell(r.final_error, "{:.3e}"), cell(r.ise, "{:.3e}"), cell(r.itae, "{:.3e}"),
                     cell(r.peak_torque, "{:.1f}"), cell(r.chattering, "{:.3f}"), cell(r.energy_J, "{:.2f}"), contact,
                     swing);
  }
  s += "\nPer-joint metrics are the worst joint (q1..q4); ISE, ITAE and the work are summed over the joints. "
       "RMS Δu per step is the chattering measure (the RMS change of the torque between integration steps).\n";
  if (any_failed)
    s += "A run that did not complete has no metrics here (—): its status says when it ended; benchmark.json has its "
         "reason.\n";
  return s;
}

nlohmann::ordered_json benchmark_json(const std::vector<BenchmarkRow>& rows) {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (const auto& r : rows)
    a.push_back({{"scenario", r.scenario},
                 {"file", r.file},
                 {"controller", r.controller},
                 {"kind", r.kind},
                 {"mode", r.mode},
                 {"status", r.status},
                 {"reason", r.reason},
                 {"end_time_s", r.end_time_s},
                 {"max_abs_error_rad", io::finite_or_null(r.max_error)},
                 {"rms_error_rad", io::finite_or_null(r.rms_error)},
                 {"final_abs_error_rad", io::finite_or_null(r.final_error)},
                 {"ise_rad2s", io::finite_or_null(r.ise)},
                 {"itae_rads2", io::finite_or_null(r.itae)},
                 {"peak_torque_Nm", io::finite_or_null(r.peak_torque)},
                 {"chattering_Nm", io::finite_or_null(r.chattering)},
                 {"energy_J", io::finite_or_null(r.energy_J)},
                 {"contact_valid", r.completed || !r.contact_valid ? nlohmann::ordered_json(r.contact_valid) : nullptr},
                 {"swing_foot_clear",
                  r.completed || !r.swing_foot_clear ? nlohmann::ordered_json(r.swing_foot_clear) : nullptr}});
  return {{"rows", a}, {"build", io::build_info()}};
}

std::vector<ChatteringPoint> chattering_points(const std::vector<BenchmarkRow>& rows) {
  std::vector<ChatteringPoint> p;
  for (const auto& r : rows)
    if (r.completed) p.push_back({r.scenario + "/" + r.controller, r.chattering, r.max_error});
  return p;
}

std::filesystem::path write_benchmark_figure(const std::filesystem::path& dir, const std::vector<ChatteringPoint>& in) {
  // Rows at the same point (to 3 digits) share one label: "paper/smc, paper/hybrid_smc".
  std::vector<std::pair<std::string, std::string>> points;  // "x y" -> label
  for (const auto& r : in) {
    if (!(std::isfinite(r.chattering) && std::isfinite(r.max_error) && r.chattering > 0 && r.max_error > 0)) continue;
    const std::string at = fmt::format("{:.3g} {:.3g}", r.chattering, r.max_error);
    auto it = std::find_if(points.begin(), points.end(), [&](const auto& p) { return p.first == at; });
    if (it == points.end())
      points.emplace_back(at, r.label);
    else
      it->second += ", " + r.label;
  }
  std::string dat = "# chattering(N m) max_error(rad) label\n";
  for (const auto& [at, label] : points) dat += fmt::format("{} \"{}\"\n", at, label);
  io::write_file_atomic(dir / "error_vs_chattering.dat", dat);
  const std::string gp =
      "set terminal pngcairo size 1000,700 noenhanced font 'Sans,11'\n"
      "set output 'error_vs_chattering.png'\n"
      "set logscale xy\nset grid\nset key off\n"
      "set xlabel 'chattering: RMS torque change per step, worst joint (N m)'\n"
      "set ylabel 'max |e| (walks: max |y|), worst joint (rad)'\n"
      "set title 'biped compare: tracking error against chattering'\n"
      "plot 'error_vs_chattering.dat' using 1:2 with points pt 7 ps 1.5, "
      "'' using 1:2:3 with labels offset 1,0.6 left font 'Sans,9'\n"
      "unset output\n";
  io::write_file_atomic(dir / "error_vs_chattering.gp", gp);
  return io::gnuplot::render(dir, "error_vs_chattering.gp", "error_vs_chattering.png");
}

}  // namespace biped
