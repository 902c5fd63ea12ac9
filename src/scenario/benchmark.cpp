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
    r.max_error = m.max_abs_error.maxCoeff();
    r.rms_error = m.rms_error.maxCoeff();
    r.final_error = m.final_abs_error.maxCoeff();
    r.ise = m.ise;
    r.itae = m.itae;
    r.peak_torque = m.max_abs_torque.maxCoeff();
    r.chattering = m.chattering.maxCoeff();
    r.energy_J = m.energy_J;
    r.contact_valid = m.contact_valid;
    r.swing_foot_clear = m.swing_foot_clear;
    rows.push_back(r);
  }
  return rows;
}

std::string benchmark_markdown(const std::vector<BenchmarkRow>& rows) {
  std::string s =
      "| scenario | controller | mode | status | max \\|e\\| (rad) | RMS e (rad) | final \\|e\\| (rad) | ISE (rad² s) | "
      "ITAE (rad s²) | peak \\|u\\| (N m) | RMS Δu per step (N m) | work ∫\\|u q̇\\| (J) | stance contact | swing foot |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : rows)
    s += fmt::format("| {} | {} | {} | {} | {:.3e} | {:.3e} | {:.3e} | {:.3e} | {:.3e} | {:.1f} | {:.3f} | {:.2f} | {} | {} |\n",
                     r.scenario, r.controller, r.mode, r.status, r.max_error, r.rms_error, r.final_error, r.ise, r.itae,
                     r.peak_torque, r.chattering, r.energy_J, r.contact_valid ? "valid" : "VIOLATED",
                     r.swing_foot_clear ? "clear" : "below ground");
  s += "\nPer-joint metrics are the worst joint (q1..q4); ISE, ITAE and the work are summed over the joints. "
       "RMS Δu per step is the chattering measure (the RMS change of the torque between integration steps).\n";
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
                 {"max_abs_error_rad", io::finite_or_null(r.max_error)},
                 {"rms_error_rad", io::finite_or_null(r.rms_error)},
                 {"final_abs_error_rad", io::finite_or_null(r.final_error)},
                 {"ise_rad2s", io::finite_or_null(r.ise)},
                 {"itae_rads2", io::finite_or_null(r.itae)},
                 {"peak_torque_Nm", io::finite_or_null(r.peak_torque)},
                 {"chattering_Nm", io::finite_or_null(r.chattering)},
                 {"energy_J", io::finite_or_null(r.energy_J)},
                 {"contact_valid", r.contact_valid},
                 {"swing_foot_clear", r.swing_foot_clear}});
  return {{"rows", a}, {"build", io::build_info()}};
}

std::vector<ChatteringPoint> chattering_points(const std::vector<BenchmarkRow>& rows) {
  std::vector<ChatteringPoint> p;
  for (const auto& r : rows) p.push_back({r.scenario + "/" + r.controller, r.chattering, r.max_error});
  return p;
}

std::filesystem::path write_benchmark_figure(const std::filesystem::path& dir, const std::vector<ChatteringPoint>& in) {
  // Rows at the same point (to 3 digits) share one label: "paper/smc, paper/hybrid_smc".
  std::vector<std::pair<std::string, std::string>> points;  // "x y" -> label
  for (const auto& r : in) {
    if (!(std::isfinite(r.chattering) && std::isfinite(r.max_error) && r.chattering > 0 && r.max_error > 0)) continue;
    const std::string at = fmt::format("{:.3g} {:.3g}", r.chattering, r.max_error);
    auto it = std::find_if(points.begin(), points.end(), [&](const auto& p) { return p.first == at; });
    if (it == points.end()) points.emplace_back(at, r.label);
    else it->second += ", " + r.label;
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
