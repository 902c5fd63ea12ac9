#include "biped/scenario/figures.hpp"

#include "figure_model.hpp"

#include "biped/control/registry.hpp"
#include "biped/io/gnuplot.hpp"
#include "biped/io/output.hpp"
#include "biped/model/defaults.hpp"
#include "biped/scenario/scenario_yaml.hpp"

#include <fmt/format.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <yaml-cpp/yaml.h>

namespace biped::io {

namespace fs = std::filesystem;

const char* to_string(FigureFormat f) {
  switch (f) {
    case FigureFormat::Png: return "png";
    case FigureFormat::Svg: return "svg";
    case FigureFormat::Both: return "both";
  }
  return "both";
}

bool figure_format_from_string(const std::string& s, FigureFormat& out) {
  if (s == "png")
    out = FigureFormat::Png;
  else if (s == "svg")
    out = FigureFormat::Svg;
  else if (s == "both")
    out = FigureFormat::Both;
  else
    return false;
  return true;
}

namespace figure_model {

const char* const kJointName[5] = {"ankle", "stance knee", "stance hip", "swing hip", "swing knee"};

std::string data_item(const Ctrl& c, const std::string& using_expr, const std::string& style_str,
                      const std::string& title, const std::string& axes = "") {
  return fmt::format("{} skip 1 using {}{} with lines {} {}", gq(c.csv_rel), using_expr,
                     axes.empty() ? "" : " axes " + axes, style_str, title.empty() ? "notitle" : "title " + gq(title));
}

std::string col_expr(const Ctrl& c, const std::string& name) { return fmt::format("{}:{}", c.col("t"), c.col(name)); }
std::string abs_expr(const Ctrl& c, const std::string& name) {
  return fmt::format("{}:(absc(${}))", c.col("t"), c.col(name));
}

// A legend-only entry (no data drawn).
std::string key_only(const std::string& style_str, const std::string& title) {
  return fmt::format("NaN with lines {} title {}", style_str, gq(title));
}

bool has_cols(const Ctrl& c, std::initializer_list<std::string> names) {
  for (const auto& n : names)
    if (!c.table.usable(n)) return false;
  return true;
}

void set_xrange(Figure& f, const std::vector<const Ctrl*>& cs) {
  double lo = INFINITY, hi = -INFINITY;
  for (const Ctrl* c : cs)
    for (double t : c->table.col("t"))
      if (std::isfinite(t)) {
        lo = std::min(lo, t);
        hi = std::max(hi, t);
      }
  if (!(lo < hi)) {
    lo = std::isfinite(lo) ? lo : 0.0;
    hi = lo + 1.0;
  }
  f.xmin = lo;
  f.xmax = hi;
}

// Lower end of a log axis: a decade at or below the 1st percentile of the
// plotted |values| (t > t0, where the errors start at exactly zero), never
// below the clamp.
double log_floor(const std::vector<std::vector<double>>& series) {
  std::vector<double> v;
  double vmax = 0;
  for (const auto& s : series)
    for (std::size_t i = 1; i < s.size(); ++i) {
      const double a = std::abs(s[i]);
      if (std::isfinite(a) && a > kLogClamp) {
        v.push_back(a);
        vmax = std::max(vmax, a);
      }
    }
  if (v.empty()) return kLogClamp;
  std::sort(v.begin(), v.end());
  const double p = v[v.size() / 100];
  double fl = std::pow(10.0, std::floor(std::log10(p)));
  fl = std::min(fl, std::pow(10.0, std::floor(std::log10(vmax)) - 1));
  return std::max(fl, kLogClamp);
}

std::vector<const Ctrl*> with_cols(const Run& run, const std::vector<const Ctrl*>& cs,
                                   std::initializer_list<std::string> names) {
  std::vector<const Ctrl*> out;
  for (const Ctrl* c : cs)
    if (has_cols(*c, names)) out.push_back(c);
  (void)run;
  return out;
}

// Every controller, drawn in the order hybrid SMC (solid), CTC, SMC (dotted, on
// top, so it stays visible where it coincides with the hybrid), then the rest.
std::vector<const Ctrl*> all_of(const Run& run) {
  std::vector<const Ctrl*> v;
  for (const char* k : {"hybrid_smc", "ctc", "smc"})
    for (const Ctrl* c : run.of_kind(k)) v.push_back(c);
  for (const auto& c : run.ctrls)
    if (c.kind != "hybrid_smc" && c.kind != "ctc" && c.kind != "smc") v.push_back(&c);
  return v;
}

std::string joint_title(int l, const std::string& sym) { return fmt::format("{}_{} ({})", sym, l, kJointName[l]); }

// The key titles of a panel's items (for the legend's layout).
std::vector<std::string> key_titles(const Panel& p) {
  std::vector<std::string> v;
  for (const auto& it : p.items) {
    // Items end in "title \"...\"" (gq); only the length matters here, so an
    // escape inside the title is left as it is.
    const auto a = it.rfind(" title \"");
    if (a == std::string::npos) continue;
    const auto b = it.rfind('"');
    v.push_back(it.substr(a + 8, b > a + 8 ? b - a - 8 : 0));
  }
  return v;
}

// ---------------------------------------------------------------- the figures

std::vector<Figure> build_figures(const Run& run) {
  std::vector<Figure> figs;
  const std::vector<std::string> joint_color{"#0072B2", "#D55E00", "#009E73", "#CC79A7"};

  // Fig. 5: tracking.
  {
    std::vector<const Ctrl*> cs;
    for (const char* k : {"hybrid_smc", "ctc", "smc"})
      for (const Ctrl* c : with_cols(run, run.of_kind(k), {"q1", "q2", "q3", "q4"})) cs.push_back(c);
    if (!cs.empty()) {
      Figure f;
      f.name = "fig5_tracking";
      f.title = "Joint tracking: reference and controllers (paper Fig. 5)";
      f.what = "q1..q4 vs t: reference (dashed), hybrid SMC (solid), CTC (dash-dot), SMC (dotted)";
      f.rows = f.cols = 2;
      set_xrange(f, cs);
      const Ctrl* ref = nullptr;
      for (const Ctrl* c : cs)
        if (has_cols(*c, {"qd1", "qd2", "qd3", "qd4"})) {
          ref = c;
          break;
        }
      for (int l = 1; l <= 4; ++l) {
        Panel p;
        p.title = joint_title(l, "q");
        p.ylabel = fmt::format("q_{} [rad]", l);
        for (const Ctrl* c : cs)
          p.items.push_back(data_item(*c, col_expr(*c, fmt::format("q{}", l)), style_of(*c), c->label));
        if (ref)
          p.items.push_back(data_item(*ref, col_expr(*ref, fmt::format("qd{}", l)), "lw 1.5 dt (8,5) lc rgb \"black\"",
                                      "reference q_d"));
        f.panels.push_back(std::move(p));
      }
      figs.push_back(std::move(f));
    }
  }

  // Figs. 6, 7: |e| of one controller, log scale.
  auto abs_error_figure = [&](const Ctrl& c, const std::string& name, const std::string& paper) {
    Figure f;
    f.name = name;
    f.title = fmt::format("Absolute tracking error of {} ({})", c.label, paper);
    f.what = fmt::format("|e1..e4| of {} vs t, log scale", c.name);
    set_xrange(f, {&c});
    Panel p;
    p.ylabel = "|e_l| = |q_l - q_{d,l}| [rad]";
    p.logy = true;
    std::vector<std::vector<double>> vals;
    for (int l = 1; l <= 4; ++l) {
      const std::string e = fmt::format("e{}", l);
      p.items.push_back(data_item(c, abs_expr(c, e), fmt::format("lw 2 lc rgb {}", gq(joint_color[l - 1])),
                                  fmt::format("|e_{}| ({})", l, kJointName[l])));
      vals.push_back(c.table.col(e));
    }
    p.log_floor = log_floor(vals);
    f.panels.push_back(std::move(p));
    return f;
  };
  {
    int n = 0;
    for (const Ctrl* c : with_cols(run, run.of_kind("hybrid_smc"), {"e1", "e2", "e3", "e4"}))
      figs.push_back(abs_error_figure(*c, n++ ? "fig6_abs_error_hybrid_" + file_safe(c->name) : "fig6_abs_error_hybrid",
                                      "paper Fig. 6"));
    n = 0;
    for (const Ctrl* c : with_cols(run, run.of_kind("ctc"), {"e1", "e2", "e3", "e4"}))
      figs.push_back(abs_error_figure(*c, n++ ? "fig7_abs_error_ctc_" + file_safe(c->name) : "fig7_abs_error_ctc",
                                      "paper Fig. 7"));
  }

  // errors_all: per joint, every controller.
  {
    const auto cs = with_cols(run, all_of(run), {"e1", "e2", "e3", "e4"});
    if (!cs.empty()) {
      Figure f;
      f.name = "errors_all";
      f.title = "Absolute tracking error per joint, all controllers";
      f.what = "|e_l| of every controller per joint, log scale";
      f.rows = f.cols = 2;
      set_xrange(f, cs);
      for (int l = 1; l <= 4; ++l) {
        Panel p;
        const std::string e = fmt::format("e{}", l);
        p.title = joint_title(l, "e");
        p.ylabel = fmt::format("|e_{}| [rad]", l);
        p.logy = true;
        std::vector<std::vector<double>> vals;
        for (const Ctrl* c : cs) {
          p.items.push_back(data_item(*c, abs_expr(*c, e), style_of(*c), c->label));
          vals.push_back(c->table.col(e));
        }
        p.log_floor = log_floor(vals);
        f.panels.push_back(std::move(p));
      }
      figs.push_back(std::move(f));
    }
  }

  // torques.
  {
    const auto cs = with_cols(run, all_of(run), {"u1", "u2", "u3", "u4"});
    if (!cs.empty()) {
      Figure f;
      f.name = "torques";
      f.title = "Applied joint torques";
      f.what = "u1..u4 of every controller";
      f.rows = f.cols = 2;
      set_xrange(f, cs);
      for (int l = 1; l <= 4; ++l) {
        Panel p;
        p.title = joint_title(l, "u");
        p.ylabel = fmt::format("u_{} [N m]", l);
        for (const Ctrl* c : cs)
          p.items.push_back(data_item(*c, col_expr(*c, fmt::format("u{}", l)), style_of(*c), c->label));
        f.panels.push_back(std::move(p));
      }
      figs.push_back(std::move(f));
    }
  }

  // sliding variables with the boundary layer.
  {
    std::vector<const Ctrl*> cs;
    for (const Ctrl* c : all_of(run))
      if ((c->kind == "smc" || c->kind == "hybrid_smc") && has_cols(*c, {"s1", "s2", "s3", "s4"})) cs.push_back(c);
    if (!cs.empty()) {
      Figure f;
      f.name = "sliding";
      bool same_phi = true;
      for (const Ctrl* c : cs) same_phi = same_phi && c->phi == cs.front()->phi;
      f.title = same_phi
                    ? fmt::format("Sliding variables s_l and the boundary layer |s| < Φ = {:g} rad/s", cs.front()->phi)
                    : std::string("Sliding variables s_l and each controller's boundary layer |s| < Φ");
      f.what = "s1..s4 of the SMC-family controllers with the boundary layer ±Phi";
      f.rows = f.cols = 2;
      set_xrange(f, cs);
      for (int l = 1; l <= 4; ++l) {
        Panel p;
        p.title = joint_title(l, "s");
        p.ylabel = fmt::format("s_{} [rad/s]", l);
        double smax = 0;
        for (const Ctrl* c : cs) {
          smax = std::max(smax, c->phi);
          for (double v : c->table.col(fmt::format("s{}", l)))
            if (std::isfinite(v)) smax = std::max(smax, std::abs(v));
        }
        p.yrange = fmt::format("[{:.6g}:{:.6g}]", -1.2 * smax, 1.2 * smax);
        for (const Ctrl* c : cs)
          p.items.push_back(data_item(*c, col_expr(*c, fmt::format("s{}", l)), style_of(*c), c->label));
        if (same_phi) {
          const double phi = cs.front()->phi;
          p.items.push_back(fmt::format("{:.17g} with lines lw 1.5 dt (8,5) lc rgb \"black\" title {}", phi,
                                        gq(fmt::format("±Φ = ±{:g} rad/s", phi))));
          p.items.push_back(fmt::format("{:.17g} with lines lw 1.5 dt (8,5) lc rgb \"black\" notitle", -phi));
        } else {
          for (const Ctrl* c : cs) {
            p.items.push_back(
                fmt::format("{:.17g} with lines lw 1.2 dt (8,5) lc rgb {} notitle", c->phi, gq(c->color)));
            p.items.push_back(
                fmt::format("{:.17g} with lines lw 1.2 dt (8,5) lc rgb {} notitle", -c->phi, gq(c->color)));
          }
          p.items.push_back(key_only("lw 1.2 dt (8,5) lc rgb \"black\"", "±Φ (dashed, controller colour)"));
        }
        f.panels.push_back(std::move(p));
      }
      figs.push_back(std::move(f));
    }
  }

  // observer: one figure per hybrid controller.
  {
    int n = 0;
    for (const Ctrl* c : run.of_kind("hybrid_smc")) {
      if (!has_cols(*c, {"ups_hat1", "ups_hat2", "ups_hat3", "ups_hat4", "ups1", "ups2", "ups3", "ups4"})) continue;
      Figure f;
      f.name = n++ ? "observer_" + file_safe(c->name) : "observer";
      f.title = fmt::format("WNN observer of {}: estimate Υ̂_l vs true uncertainty Υ_l", c->label);
      f.what = fmt::format("ups_hat_l vs ups_l of {}", c->name);
      f.rows = f.cols = 2;
      set_xrange(f, {c});
      for (int l = 1; l <= 4; ++l) {
        Panel p;
        const auto& hat = c->table.col(fmt::format("ups_hat{}", l));
        const auto& tru = c->table.col(fmt::format("ups{}", l));
        double mh = 0, mt = 0;
        for (double v : hat)
          if (std::isfinite(v)) mh = std::max(mh, std::abs(v));
        for (double v : tru)
          if (std::isfinite(v)) mt = std::max(mt, std::abs(v));
        // An estimate orders of magnitude below the truth would be a flat line at
        // zero: draw it scaled by a power of ten, stated in the panel title.
        const int exp10 = mh > 0 && mh < 0.01 * mt ? static_cast<int>(std::lround(std::log10(mt / mh))) : 0;
        p.title = fmt::format("Υ_{} ({})", l, kJointName[l]);
        if (static_cast<std::size_t>(l - 1) < c->corr.size() && std::isfinite(c->corr[l - 1]))
          p.title += fmt::format(", corr = {:.3f}", c->corr[l - 1]);
        if (mh == 0) p.title += ", estimate ≡ 0";
        if (exp10 != 0) p.title += fmt::format(", estimate ×10^{{{}}}", exp10);
        p.ylabel = fmt::format("Υ_{} [rad/s^2]", l);
        p.items.push_back(data_item(*c, col_expr(*c, fmt::format("ups{}", l)), "lw 2 lc rgb \"black\"", "true Υ_l"));
        p.items.push_back(
            data_item(*c, fmt::format("{}:(1e{}*${})", c->col("t"), exp10, c->col(fmt::format("ups_hat{}", l))),
                      fmt::format("lw 2.5 lc rgb {}", gq(c->color)), "WNN estimate Υ̂_l (scaled)"));
        f.panels.push_back(std::move(p));
      }
      figs.push_back(std::move(f));
    }
  }

  // ground reaction with the friction cone.
  {
    const auto cs = with_cols(run, all_of(run), {"grf_x", "grf_y"});
    if (!cs.empty()) {
      Figure f;
      f.name = "ground_reaction";
      f.title = fmt::format("Stance-foot ground reaction and friction cone |F_x| ≤ μ F_y (μ = {:g})", run.mu);
      f.what = "grf_y and grf_x per controller with the friction cone ±mu*grf_y";
      f.rows = 2;
      f.cols = 1;
      set_xrange(f, cs);
      Panel py, px;
      py.title = "normal force F_y (must stay > 0)";
      py.ylabel = "F_y [N]";
      px.title = fmt::format("tangential force F_x inside the cone ±μ F_y (μ = {:g})", run.mu);
      px.ylabel = "F_x [N]";
      for (const Ctrl* c : cs) {
        py.items.push_back(data_item(*c, col_expr(*c, "grf_y"), style_of(*c), c->label));
        px.items.push_back(data_item(*c, col_expr(*c, "grf_x"), style_of(*c), c->label));
        const std::string cone = fmt::format("lw 1.2 dt (8,5) lc rgb {}", gq(c->color));
        px.items.push_back(
            data_item(*c, fmt::format("{}:({:.17g}*${})", c->col("t"), run.mu, c->col("grf_y")), cone, ""));
        px.items.push_back(
            data_item(*c, fmt::format("{}:({:.17g}*${})", c->col("t"), -run.mu, c->col("grf_y")), cone, ""));
      }
      py.items.push_back("0 with lines lw 1 lc rgb \"#888888\" notitle");
      py.items.push_back(key_only("lw 1.2 dt (8,5) lc rgb \"black\"", "±μ F_y (cone, lower panel)"));
      f.panels.push_back(std::move(py));
      f.panels.push_back(std::move(px));
      figs.push_back(std::move(f));
    }
  }

  // WNN weight norm.
  {
    const auto cs = with_cols(run, run.of_kind("hybrid_smc"), {"wnn_norm"});
    if (!cs.empty()) {
      Figure f;
      f.name = "wnn_weights";
      f.left = 0.125;  // tic labels like 4.5x10^-5
      f.title = "WNN weights: Frobenius norm ‖W‖_F over the step";
      f.what = "wnn_norm over time for the hybrid controllers";
      set_xrange(f, cs);
      Panel p;
      p.ylabel = "‖W‖_F [1]";
      for (const Ctrl* c : cs) p.items.push_back(data_item(*c, col_expr(*c, "wnn_norm"), style_of(*c), c->label));
      f.panels.push_back(std::move(p));
      figs.push_back(std::move(f));
    }
  }

  for (auto& f : paper_figures(run)) figs.push_back(std::move(f));

  for (auto& f : figs) {
    if (f.panels.empty()) continue;
    const auto titles = key_titles(f.panels.front());
    f.key_entries = static_cast<int>(titles.size());
    for (const auto& t : titles) f.key_chars = std::max(f.key_chars, static_cast<int>(t.size()));
  }
  return figs;
}

}  // namespace figure_model

}  // namespace biped::io
