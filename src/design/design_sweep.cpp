#include "biped/design/design_sweep.hpp"

#include <chrono>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "biped/io/gnuplot.hpp"
#include "biped/io/output.hpp"

namespace biped {

namespace gp = io::gnuplot;

bool SweepDesigns::all_converged() const {
  for (const auto& r : results)
    if (!r.converged) return false;
  return !results.empty();
}

SweepDesigns design_sweep(const DesignScenario& sc, bool warm,
                          const std::function<void(std::size_t, const DesignResult&)>& done) {
  const auto t0 = std::chrono::steady_clock::now();
  SweepDesigns out;
  out.warm = warm;
  out.results.reserve(sc.sweep.values.size());  // `previous` points into it
  const DesignResult* previous = nullptr;
  for (std::size_t i = 0; i < sc.sweep.values.size(); ++i) {
    out.warm_started.push_back(previous != nullptr);
    out.results.push_back(design_gait(sweep_spec(sc.spec, sc.sweep, i), previous));
    const DesignResult& r = out.results.back();
    // A value that did not converge is no start for the next: it starts from the last one that did.
    if (warm && r.converged) previous = &r;
    if (done) done(i, r);
  }
  out.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

std::string sweep_csv(const DesignScenario& sc, const SweepDesigns& s) {
  std::string csv = sc.sweep.key +
                    ",converged,warm_started,ipopt_iterations,time_s,cost,torque_sq_per_m,cost_of_transport,"
                    "peak_torque_Nm,step_length_m,step_time_s,speed_mps,map_slope,min_normal_force_N,"
                    "max_friction_ratio,max_constraint_violation\n";
  for (std::size_t i = 0; i < s.results.size(); ++i) {
    const DesignResult& r = s.results[i];
    const DesignSummary& m = r.summary;
    csv += fmt::format(
        "{},{},{},{},{:.6f},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},"
        "{:.17g},{:.6g}\n",
        sc.sweep.values[i], r.converged ? 1 : 0, s.warm_started[i] ? 1 : 0, r.iterations, r.time_s, m.cost,
        m.torque_sq_per_m, m.cost_of_transport, m.peak_torque_Nm, m.step_length_m, m.step_time_s, m.speed_mps,
        m.zd.slope, m.min_normal_force_N, m.max_friction_ratio, m.max_violation);
  }
  return csv;
}

std::string sweep_summary_json(const DesignScenario& sc, const SweepDesigns& s) {
  nlohmann::ordered_json j;
  int iterations = 0;
  for (const auto& r : s.results) iterations += r.iterations;
  j["sweep"] = {{"name", sc.name},
                {"key", "design." + sc.sweep.key},
                {"values", sc.sweep.values},
                {"start", s.warm ? "each value from the previous converged value's solution (the first from the "
                                   "fitted start)"
                                 : "every value from the fitted start (--cold)"},
                {"all_converged", s.all_converged()},
                {"ipopt_iterations", iterations},
                {"time_s", s.time_s}};
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < s.results.size(); ++i) {
    const DesignResult& r = s.results[i];
    const DesignSummary& m = r.summary;
    rows.push_back({{"value", sc.sweep.values[i]},
                    {"folder", sweep_folder_name(sc.sweep, i)},
                    {"converged", r.converged},
                    {"status", r.status},
                    {"warm_started", static_cast<bool>(s.warm_started[i])},
                    {"ipopt_iterations", r.iterations},
                    {"time_s", r.time_s},
                    {"cost", m.cost},
                    {"torque_sq_per_m", m.torque_sq_per_m},
                    {"cost_of_transport", m.cost_of_transport},
                    {"step_length_m", m.step_length_m},
                    {"step_time_s", m.step_time_s},
                    {"speed_mps", m.speed_mps},
                    {"map_slope", m.zd.slope}});
  }
  j["designs"] = rows;
  return io::json_text(j) + "\n";
}

std::vector<std::string> sweep_figure_files() { return {"figures/sweep.dat", "figures/sweep.gp", "figures/sweep.png"}; }

std::filesystem::path render_sweep_figure(const std::filesystem::path& dir, const DesignScenario& sc,
                                          const SweepDesigns& s) {
  const std::filesystem::path fig = dir / "figures";
  io::prepare_output_dir(fig);
  io::record_outputs(dir, sweep_figure_files(), "figures/");
  std::string dat = fmt::format("# {} cost_of_transport torque_sq_per_m (converged designs)\n", sc.sweep.key);
  for (std::size_t i = 0; i < s.results.size(); ++i)
    if (s.results[i].converged)
      dat += fmt::format("{:.17g} {:.17g} {:.17g}\n", sc.sweep.values[i], s.results[i].summary.cost_of_transport,
                         s.results[i].summary.torque_sq_per_m);
  io::write_file_atomic(fig / "sweep.dat", dat);
  const std::string xlabel = sc.sweep.key == "speed_mps" ? "design speed (m/s)" : "design step length (m)";
  io::write_file_atomic(
      fig / "sweep.gp",
      fmt::format("set terminal pngcairo size 1000,600 enhanced font 'Sans,12'\nset output 'sweep.png'\n"
                  "set title {}\nset grid\nset key top left box\nset xlabel {}\n"
                  "set ylabel 'cost of transport'\nset y2label 'int |u|^2 dt / step length (N^2 m s)'\n"
                  "set ytics nomirror\nset y2tics\n"
                  "plot 'sweep.dat' u 1:2 w lp pt 7 lw 2 lc rgb '#c03030' t 'cost of transport', "
                  "'' u 1:3 axes x1y2 w lp pt 5 lw 2 dt 2 lc rgb '#3060c0' t 'int |u|^2 dt per metre'\n",
                  gp::quote(gp::enhanced_literal(sc.name + ": designed gaits along the sweep")),
                  gp::quote(gp::enhanced_literal(xlabel))));
  return gp::render(fig, "sweep.gp", "sweep.png");
}

}  // namespace biped
