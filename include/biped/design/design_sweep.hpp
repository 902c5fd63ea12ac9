#pragma once
// A design sweep (`sweep: {key, values}` in a design file, docs/DESIGN.md): one HZD
// design per value of design.step_length_m or design.speed_mps, in the order given,
// each warm-started from the previous converged value's solution (or, `--cold`, every
// one from the fitted start: the baseline the warm start is measured against), and
// what a sweep writes besides each value's own gait.yaml, walk.yaml and summary.json:
// sweep.csv, summary.json and the cost-of-transport figure.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "biped/design/design_scenario.hpp"

namespace biped {

struct SweepDesigns {
  bool warm = true;
  std::vector<DesignResult> results;  // one per sweep value, in order
  std::vector<bool> warm_started;     // value i started from value i - 1's solution
  double time_s = 0.0;                // the whole sweep's wall time
  bool all_converged() const;
};

// Designs every value; `done(i, result)` after each (printing, writing its folder).
SweepDesigns design_sweep(const DesignScenario& sc, bool warm,
                          const std::function<void(std::size_t, const DesignResult&)>& done = {});

// sweep.csv: a row per value (the value, convergence, iterations, time, cost, the orbit's numbers).
std::string sweep_csv(const DesignScenario& sc, const SweepDesigns& s);
// summary.json of a sweep: the key, the warm start, the total time and each value's row and folder.
std::string sweep_summary_json(const DesignScenario& sc, const SweepDesigns& s);
// figures/sweep.gp, .dat and .png: cost of transport and integral of |u|^2 per metre against the
// swept value (converged designs). Returns the PNG; throws std::runtime_error if gnuplot fails.
std::filesystem::path render_sweep_figure(const std::filesystem::path& dir, const DesignScenario& sc,
                                          const SweepDesigns& s);
// The figure's files, relative to the sweep's folder (for its manifest).
std::vector<std::string> sweep_figure_files();

}  // namespace biped
