#include "biped/campaign/campaign_figures.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "biped/campaign/campaign.hpp"
#include "biped/io/gnuplot.hpp"
#include "biped/io/output.hpp"

namespace biped::campaign {

std::vector<std::filesystem::path> render_campaign_figures(const std::filesystem::path& dir, std::size_t np,
                                                           const std::vector<std::string>& controllers,
                                                           const MetricSet& set,
                                                           const std::function<void(const std::string&)>& warn) {
  namespace fs = std::filesystem;
  std::vector<fs::path> out;
  if (!io::gnuplot::available()) {
    warn("gnuplot not found on PATH: no Monte Carlo figures (install gnuplot-nox)");
    return out;
  }
  const fs::path fig = dir / "figures";
  // These figures replace any biped drew in DIR/figures/ before (io/output.hpp).
  std::vector<std::string> files;
  for (const auto& name : set.names)
    for (const char* e : {".gp", ".png"}) files.push_back("figures/" + figure_stem(name) + e);
  io::record_outputs(dir, files, "figures/");
  io::prepare_output_dir(fig);
  const std::size_t group = 3 + set.size();
  for (std::size_t m = 0; m < set.size(); ++m) {
    const MetricInfo& info = set.metrics[m];
    const std::string stem = figure_stem(info.name);
    const bool log = info.log_scale;
    std::string gp = fmt::format(
        "# Box plot of {} over the completed runs of each controller (samples.csv).\n"
        "set terminal pngcairo size 900,600 noenhanced\nset output {}\n"
        "set datafile separator ','\nset style data boxplot\nset style boxplot outliers pointtype 7\n"
        "set pointsize 0.3\nset style fill solid 0.3 border -1\nset key off\nset grid y\n"
        "set title {}\nset ylabel {}\n{}set xtics (",
        info.name, io::gnuplot::quote(stem + ".png"),
        io::gnuplot::quote(fmt::format("Monte Carlo: {} per controller", info.name)), io::gnuplot::quote(info.unit),
        log ? "set logscale y\n" : "");
    for (std::size_t k = 0; k < controllers.size(); ++k)
      gp += fmt::format("{}{} {}", k ? ", " : "", io::gnuplot::quote(controllers[k]), k + 1);
    gp += ")\nset xrange [0.5:" + std::to_string(controllers.size()) + ".5]\nplot ";
    for (std::size_t k = 0; k < controllers.size(); ++k) {
      const std::size_t scol = 2 + np + group * k, mcol = scol + 1 + m;
      gp += fmt::format("{}'../samples.csv' every ::1 using ({}):(strcol({}) eq 'completed' ? column({}) : NaN)",
                        k ? ", " : "", k + 1, scol, mcol);
    }
    gp += "\n";
    io::write_file_atomic(fig / (stem + ".gp"), gp);
    const io::gnuplot::Run r = io::gnuplot::run_script(fig, stem + ".gp");
    if (!r.ok() || !fs::exists(fig / (stem + ".png"))) {
      warn(fmt::format("gnuplot failed on {} (exit status {}){}", io::display_path(fig / (stem + ".gp")), r.exit_code,
                       r.output.empty() ? "" : ": " + r.output));
      continue;
    }
    out.push_back(fig / (stem + ".png"));
  }
  return out;
}

namespace {
// Values that span two decades or more, all positive, are drawn on a log axis (encoder counts, noise levels).
bool log_x(const nlohmann::ordered_json& values) {
  double lo = 0, hi = 0;
  for (std::size_t i = 0; i < values.size(); ++i) {
    const double v = values[i].get<double>();
    if (!(v > 0)) return false;
    lo = i ? std::min(lo, v) : v;
    hi = i ? std::max(hi, v) : v;
  }
  return hi >= 100 * lo;
}
}  // namespace

std::vector<std::filesystem::path> render_fragility_figure(const std::filesystem::path& dir,
                                                           const nlohmann::ordered_json& sweep,
                                                           const std::function<void(const std::string&)>& warn) {
  namespace fs = std::filesystem;
  std::vector<fs::path> out;
  if (!io::gnuplot::available()) {
    warn("gnuplot not found on PATH: no fragility curve (install gnuplot-nox)");
    return out;
  }
  const fs::path fig = dir / "figures";
  // Added to the box plots' set (render_campaign_figures), not replacing it.
  io::record_outputs(dir, {"figures/fragility.dat", "figures/fragility.gp", "figures/fragility.png"}, "");
  io::prepare_output_dir(fig);
  // fragility.dat: the swept value, then per controller the success rate and its Wilson interval.
  const auto& ctrls = sweep["controllers"];
  std::string dat = "# value";
  for (const auto& [name, e] : ctrls.items()) dat += fmt::format(" {0}_rate {0}_lo {0}_hi", name);
  dat += "\n";
  const std::size_t nv = sweep["values"].size();
  // A grid: a block per grid value (gnuplot's `index`), two blank lines apart.
  const bool grid = sweep.contains("grid");
  const std::size_t ng = grid ? sweep["grid"]["values"].size() : 1;
  for (std::size_t i = 0; i < nv * ng; ++i) {
    if (grid && i > 0 && i % nv == 0) dat += "\n\n";
    bool first = true;
    for (const auto& [name, e] : ctrls.items()) {
      const auto& pv = e["per_value"][i];
      if (first) dat += fmt::format("{:.17g}", pv["value"].get<double>());
      first = false;
      const auto& w = pv["success_wilson95"];
      const auto& rate = pv["success_rate"];
      dat += fmt::format(" {} {:.17g} {:.17g}", rate.is_number() ? fmt::format("{:.17g}", rate.get<double>()) : "NaN",
                         w[0].get<double>(), w[1].get<double>());
    }
    dat += "\n";
  }
  io::write_file_atomic(fig / "fragility.dat", dat);
  const std::string key = sweep["key"].get<std::string>();
  std::string gp = fmt::format(
      "# Fragility curve: success rate (completed, contact valid) against {} per controller, Wilson 95% intervals.\n"
      "set terminal pngcairo size 1000,{} noenhanced\nset output 'fragility.png'\nset grid\nset key {}\n"
      "set title {}\nset xlabel {}\nset ylabel 'success rate'\nset yrange [-0.02:1.02]\n"
      "set arrow from graph 0, first {} to graph 1, first {} nohead dashtype 2\n{}plot ",
      key, grid ? 600 + 22 * ((ctrls.size() * ng + 2) / 3) : 600,  // a grid's legend: below, 3 columns
      grid ? fmt::format("below maxcols 3 title {}",
                         io::gnuplot::quote("controller, " + sweep["grid"]["key"].get<std::string>()))
           : std::string("outside right"),
      io::gnuplot::quote(
          grid ? fmt::format("Fragility: success against {} at each {}", key, sweep["grid"]["key"].get<std::string>())
               : fmt::format("Fragility: success against {}", key)),
      io::gnuplot::quote(key), kMarginSuccess, kMarginSuccess, log_x(sweep["values"]) ? "set logscale x\n" : "");
  std::size_t k = 0;
  for (const auto& [name, e] : ctrls.items()) {
    const std::size_t col = 2 + 3 * k;
    if (!grid) {
      // A dash pattern and a point type per controller: lines that coincide stay visible.
      gp += fmt::format("{}'fragility.dat' using 1:{}:{}:{} with yerrorlines lw 2 dt {} pt {} title {}", k ? ", " : "",
                        col, col + 1, col + 2, k % 5 + 1, k % 13 + 1, io::gnuplot::quote(name));
    } else {
      // A colour and a point type per controller, a dash pattern per grid value.
      for (std::size_t g = 0; g < ng; ++g)
        gp +=
            fmt::format("{}'fragility.dat' index {} using 1:{}:{}:{} with yerrorlines lw 2 lc {} dt {} pt {} title {}",
                        k || g ? ", " : "", g, col, col + 1, col + 2, k + 1, g % 5 + 1, k % 13 + 1,
                        io::gnuplot::quote(fmt::format("{}, {:.10g}", name, sweep["grid"]["values"][g].get<double>())));
    }
    ++k;
  }
  gp += "\n";
  io::write_file_atomic(fig / "fragility.gp", gp);
  const io::gnuplot::Run r = io::gnuplot::run_script(fig, "fragility.gp");
  if (!r.ok() || !fs::exists(fig / "fragility.png")) {
    warn(fmt::format("gnuplot failed on {} (exit status {}){}", io::display_path(fig / "fragility.gp"), r.exit_code,
                     r.output.empty() ? "" : ": " + r.output));
    return out;
  }
  out.push_back(fig / "fragility.png");
  return out;
}

}  // namespace biped::campaign
