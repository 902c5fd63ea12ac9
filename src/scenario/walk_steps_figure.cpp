#include "biped/scenario/walk_steps_figure.hpp"

#include <fmt/format.h>
#include <stdexcept>

#include "biped/io/gnuplot.hpp"
#include "biped/io/output.hpp"

namespace biped {

namespace {

namespace gp = io::gnuplot;

constexpr const char* kColours[] = {"#c03030", "#2050a0", "#208020", "#8040a0", "#d08000", "#404040"};

std::string colour(std::size_t i) { return kColours[i % (sizeof kColours / sizeof kColours[0])]; }

std::string steps_data(const std::vector<WalkCurve>& curves) {
  std::string d;
  for (const auto& c : curves) {
    d += "# " + gp::comment(c.name) + ": step max|e|_worst(rad) rms_e_worst(rad) corr1 corr2 corr3 corr4\n";
    for (const StepStats& s : c.result->steps) {
      const RunMetrics& m = s.tracking;
      d += fmt::format("{} {:.6g} {:.6g}", s.index, m.max_abs_error.maxCoeff(), m.rms_error.maxCoeff());
      for (int l = 0; l < 4; ++l) d += fmt::format(" {:.6g}", m.observer_correlation[l]);
      d += "\n";
    }
    d += "\n\n";  // the next gnuplot index
  }
  return d;
}

}  // namespace

std::vector<std::string> walk_steps_figure_files() {
  return {"steps_by_controller.dat", "steps_by_controller.gp", "steps_by_controller.png"};
}

std::filesystem::path write_walk_steps_figure(const std::filesystem::path& dir, const std::vector<WalkCurve>& curves,
                                              const std::string& title) {
  bool any_step = false, any_observer = false;
  for (const auto& c : curves) {
    any_step = any_step || !c.result->steps.empty();
    any_observer = any_observer || (c.has_observer && !c.result->steps.empty());
  }
  if (!any_step) throw std::invalid_argument("steps figure: no controller completed a step");
  io::write_file_atomic(dir / "steps_by_controller.dat", steps_data(curves));
  std::string errors, corr;
  for (std::size_t i = 0; i < curves.size(); ++i) {
    const WalkCurve& c = curves[i];
    if (c.result->steps.empty()) continue;
    const std::string name = gp::enhanced_literal(c.name);
    errors += fmt::format(
        "{}'steps_by_controller.dat' index {} u 1:2 w lp pt 7 ps 0.5 lw 2 lc rgb '{}' t {}, "
        "'' index {} u 1:3 w l lw 1.5 dt 2 lc rgb '{}' t {}",
        errors.empty() ? "" : ", ", i, colour(i), gp::quote(name + ": max |e|"), i, colour(i),
        gp::quote(name + ": RMS e"));
    if (!c.has_observer) continue;
    for (int l = 0; l < 4; ++l)
      corr += fmt::format("{}'steps_by_controller.dat' index {} u 1:{} w lp pt {} ps 0.5 lw 1.5 lc rgb '{}' t {}",
                          corr.empty() ? "" : ", ", i, 4 + l, 4 + l, colour(i + static_cast<std::size_t>(l) + 1),
                          gp::quote(fmt::format("{}: joint {}", name, l + 1)));
  }
  std::string script = fmt::format(
      "set terminal pngcairo size 1200,{} enhanced font 'Sans,12'\n"
      "set output 'steps_by_controller.png'\n"
      "set multiplot layout {},1 title {} font 'Sans,14'\n"
      "set grid\nset key outside right top box\nset xlabel 'step'\n"
      "set logscale y\nset format y '10^{{%L}}'\nset ylabel 'tracking error over the step, worst joint (rad)'\n"
      "set title 'per step: max |e| (solid) and RMS e (dashed), e = q_{{1..4}} - reference'\n"
      "plot {}\n",
      any_observer ? 1000 : 560, any_observer ? 2 : 1, gp::quote(gp::enhanced_literal(title)), errors);
  if (any_observer)
    script += fmt::format(
        "unset logscale y\nset format y '%g'\nset yrange [0:1.02]\n"
        "set ylabel 'corr(Υ̂, Υ) over the step'\n"
        "set title 'per step: correlation of the observer output with the true uncertainty, per joint'\n"
        "plot 0.9 w l lc rgb 'black' dt 2 lw 1 t 'corr = 0.9', {}\n",
        corr);
  script += "unset multiplot\nunset output\n";
  io::write_file_atomic(dir / "steps_by_controller.gp", script);
  return gp::render(dir, "steps_by_controller.gp", "steps_by_controller.png");
}

}  // namespace biped
