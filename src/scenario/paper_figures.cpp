// The paper's figures in the paper's form, beside the diagnostic versions of
// figures.cpp, and the learning curve of a repeated-step run:
//   fig4_stick_diagram  the robot at evenly spaced instants of the reference step
//   fig6_paper_form     sum_l |e_l| of the hybrid SMC, linear axis (classical SMC beside it)
//   fig7_paper_form     sum_l |e_l| of CTC, linear axis, the hybrid SMC beside it in a zoomed panel
//   learning_curve      per trial: worst-joint max |e| and RMS e, and the WNN's corr(Upsilon_hat, Upsilon)
// Each writes the numbers it draws into figures/<name>.dat (comma-separated,
// one block per controller, `index k` in gnuplot), so they can be checked.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>

#include "biped/io/gnuplot.hpp"
#include "biped/model/model.hpp"
#include "biped/model/relative.hpp"
#include "figure_model.hpp"

namespace biped::io::figure_model {

namespace {

constexpr int kStickInstants = 9;
// Above this ratio of the largest to the smallest peak, a linear axis draws the
// smaller as a flat line at zero: a second panel zooms to it.
constexpr double kZoomRatio = 20.0;
const char* const kJointColor[4] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7"};

std::string num(double v) { return std::isfinite(v) ? fmt::format("{:.17g}", v) : "NaN"; }

double finite_max(const std::vector<double>& v) {
  double m = 0;
  for (double x : v)
    if (std::isfinite(x)) m = std::max(m, x);
  return m;
}

// A plot item reading block `index` of one of the figure's data files.
std::string dat_item(const std::string& file, int index, const std::string& using_expr, const std::string& with,
                     const std::string& title) {
  return fmt::format("{} index {} using {} with {} {}", gq(file), index, using_expr, with,
                     title.empty() ? "notitle" : "title " + gq(title));
}

// sum_l |e_l| (l = 1..4) at every sample; NaN where a joint's error is not finite.
std::vector<double> sum_abs_error(const Ctrl& c) {
  std::vector<double> s(c.table.rows(), 0.0);
  for (int l = 1; l <= 4; ++l) {
    const auto& e = c.table.col(fmt::format("e{}", l));
    for (std::size_t i = 0; i < s.size(); ++i) s[i] += std::isfinite(e[i]) ? std::abs(e[i]) : std::nan("");
  }
  return s;
}

// --------------------------------------------------------------- Figs. 6, 7

Figure sum_abs_error_figure(const Ctrl& subject, const std::vector<const Ctrl*>& others, const std::string& name,
                            const std::string& paper) {
  std::vector<const Ctrl*> cs{&subject};
  cs.insert(cs.end(), others.begin(), others.end());
  Figure f;
  f.name = name;
  const std::string file = name + ".dat";
  f.title = fmt::format("Sum of absolute tracking errors of {}, linear axis ({} form)", subject.label, paper);
  f.what = fmt::format("sum over joints 1..4 of |e_l| of {} vs t, linear axis", subject.name);
  set_xrange(f, cs);
  f.left = 0.125;  // tic labels like 5x10^-5

  std::string dat = "# " + file + ": t [s], sum_abs_e = |e1|+|e2|+|e3|+|e4| [rad]; one block per controller\n";
  std::vector<double> peak;
  std::vector<std::vector<double>> sums;
  for (std::size_t k = 0; k < cs.size(); ++k) {
    const auto& sum = sums.emplace_back(sum_abs_error(*cs[k]));
    const auto& t = cs[k]->table.col("t");
    dat += fmt::format("{}# index {}: controller {}\nt,sum_abs_e\n", k ? "\n\n" : "", k, gnuplot::comment(cs[k]->name));
    for (std::size_t i = 0; i < sum.size(); ++i) dat += num(t[i]) + "," + num(sum[i]) + "\n";
    peak.push_back(finite_max(sum));
  }
  f.data.emplace_back(file, std::move(dat));

  auto panel = [&](double ymax) {
    Panel p;
    p.ylabel = "Σ_l |e_l| [rad]";
    p.yrange = ymax > 0 ? fmt::format("[0:{:.6g}]", ymax) : "[0:*]";
    // The figure's own controller first, the others over it (a dotted SMC stays
    // visible where it coincides with the hybrid).
    for (std::size_t k = 0; k < cs.size(); ++k)
      p.items.push_back(dat_item(file, static_cast<int>(k), "1:2", "lines " + style_of(*cs[k]),
                                 fmt::format("{}: Σ|e|, peak {:.2e} rad", cs[k]->label, peak[k])));
    return p;
  };
  const double big = *std::max_element(peak.begin(), peak.end());
  double small = big;
  for (double p : peak)
    if (p > 0) small = std::min(small, p);
  f.panels.push_back(panel(1.08 * big));
  // Curves drawn over each other (the hybrid SMC with the paper's gains is the
  // classical SMC): say so, else the reader looks for the missing one.
  for (std::size_t k = 1; k < cs.size(); ++k) {
    if (sums[k].size() != sums[0].size() || cs[k]->table.col("t") != subject.table.col("t")) continue;
    double d = 0;
    for (std::size_t i = 0; i < sums[0].size(); ++i) d = std::max(d, std::abs(sums[k][i] - sums[0][i]));
    if (std::isfinite(d) && d <= 1e-3 * peak[0])
      f.panels.front().title += fmt::format("{}{} and {} coincide (they differ by at most {:.1e} rad)",
                                            f.panels.front().title.empty() ? "" : "; ", subject.label, cs[k]->label, d);
  }
  if (small > 0 && big > kZoomRatio * small) {
    Panel z = panel(1.15 * small);
    for (auto& it : z.items) it = it.substr(0, it.rfind(" title \"")) + " notitle";
    z.title = fmt::format("the same, y axis zoomed {:.0f}x (0 to {:.3g} rad): the larger error leaves the panel",
                          big / small, 1.15 * small);
    f.panels.front().title = "full range" + (f.panels.front().title.empty() ? "" : "; " + f.panels.front().title);
    f.panels.push_back(std::move(z));
    f.rows = 2;
  }
  return f;
}

void add_sum_abs_error_figures(const Run& run, std::vector<Figure>& figs) {
  const std::initializer_list<std::string> e{"e1", "e2", "e3", "e4"};
  const auto smc = with_cols(run, run.of_kind("smc"), e);
  const auto hybrid = with_cols(run, run.of_kind("hybrid_smc"), e);
  const auto ctc = with_cols(run, run.of_kind("ctc"), e);
  int n = 0;
  for (const Ctrl* c : hybrid)
    figs.push_back(sum_abs_error_figure(*c, smc, n++ ? "fig6_paper_form_" + file_safe(c->name) : "fig6_paper_form",
                                        "paper Fig. 6"));
  n = 0;
  for (const Ctrl* c : ctc)
    figs.push_back(sum_abs_error_figure(*c, hybrid, n++ ? "fig7_paper_form_" + file_safe(c->name) : "fig7_paper_form",
                                        "paper Fig. 7"));
}

// --------------------------------------------------------------- Fig. 4

// The points of the robot in the order of a row of block 0 of the data file.
constexpr Point kStickPoints[6] = {Point::StanceFoot, Point::StanceKnee, Point::Hip,
                                   Point::TorsoTop,   Point::SwingKnee,  Point::SwingFoot};

std::optional<Figure> stick_diagram(const Run& run) {
  const Ctrl* ref = nullptr;
  for (const auto& c : run.ctrls)
    if (has_cols(c, {"qd0", "qd1", "qd2", "qd3", "qd4"})) {
      ref = &c;
      break;
    }
  if (!ref) return std::nullopt;
  std::optional<Model> model;
  try {
    model.emplace(run.model);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  const auto& t = ref->table.col("t");
  auto qd_at = [&](std::size_t i, Vec5& q) {
    for (int j = 0; j < 5; ++j) q[j] = ref->table.col(fmt::format("qd{}", j))[i];
    return q.allFinite();
  };
  const std::string file = "fig4_stick_diagram.dat";
  std::string dat = "# " + file + ": the reference q_d of controller " + gnuplot::comment(ref->name) +
                    " through the model's forward kinematics, stance foot at the origin [m]\n"
                    "# index 0: the robot at evenly spaced instants\n"
                    "t,stance_foot_x,stance_foot_y,stance_knee_x,stance_knee_y,hip_x,hip_y,torso_top_x,torso_top_y,"
                    "swing_knee_x,swing_knee_y,swing_foot_x,swing_foot_y\n";
  double xmin = 0, xmax = 0, ymax = 0;
  auto extend = [&](const Vec2& p) {
    xmin = std::min(xmin, p[0]);
    xmax = std::max(xmax, p[0]);
    ymax = std::max(ymax, p[1]);
  };
  const double t0 = t.front(), t1 = t.back();
  int drawn = 0;
  std::size_t row = 0;
  for (int k = 0; k < kStickInstants; ++k) {
    const double target = t0 + (t1 - t0) * k / (kStickInstants - 1);
    while (row + 1 < t.size() && std::abs(t[row + 1] - target) <= std::abs(t[row] - target)) ++row;
    Vec5 q;
    if (!qd_at(row, q)) continue;
    const Vec5 theta = to_absolute(q);
    dat += num(t[row]);
    for (Point pt : kStickPoints) {
      const Vec2 p = model->position(pt, theta);
      extend(p);
      dat += "," + num(p[0]) + "," + num(p[1]);
    }
    dat += "\n";
    ++drawn;
  }
  if (drawn == 0) return std::nullopt;
  dat += "\n\n# index 1: the swing-foot path at every sample\nt,swing_foot_x,swing_foot_y\n";
  for (std::size_t i = 0; i < t.size(); ++i) {
    Vec5 q;
    if (!qd_at(i, q)) continue;
    const Vec2 p = model->position(Point::SwingFoot, to_absolute(q));
    dat += num(t[i]) + "," + num(p[0]) + "," + num(p[1]) + "\n";
  }

  Figure f;
  f.name = "fig4_stick_diagram";
  f.title = "Reference step: the robot at evenly spaced instants (paper Fig. 4 form)";
  f.what = fmt::format("stick diagram of the reference q_d at {} instants, t = {:g} to {:g} s", drawn, t0, t1);
  // At equal scales the robot is tall and narrow: x spans at least the height.
  const double span = std::max(1.2 * (xmax - xmin), 1.1 * ymax), mid = 0.5 * (xmin + xmax);
  f.xmin = mid - 0.5 * span;
  f.xmax = mid + 0.5 * span;
  f.cols = 2;
  Panel p;
  p.title = fmt::format("{} instants, t = {:g} … {:g} s (equal scales)", drawn, t0, t1);
  p.xlabel = "x [m]";
  p.ylabel = "y [m]";
  p.yrange = fmt::format("[{:.6g}:{:.6g}]", -0.06 * ymax, 1.06 * ymax);
  p.setup = {"set size ratio -1", "set xtics 0.2"};
  auto link = [&](int a, int b, const std::string& colour, const std::string& title) {
    const int xa = 2 + 2 * a, xb = 2 + 2 * b;
    p.items.push_back(dat_item(file, 0, fmt::format("{}:{}:(${}-${}):(${}-${})", xa, xa + 1, xb, xa, xb + 1, xa + 1),
                               fmt::format("vectors nohead lw 2.2 lc rgb {}", gq(colour)), title));
  };
  p.items.push_back(fmt::format("0 with lines lw 2.5 lc rgb {} title {}", gq("#555555"), gq("ground y = 0")));
  p.items.push_back(dat_item(file, 1, "2:3", "lines dt 2 lw 1.8 lc rgb \"#D55E00\"", "swing-foot path"));
  link(0, 1, "#0072B2", "stance leg (shank, thigh)");
  link(1, 2, "#0072B2", "");
  link(2, 3, "#222222", "torso");
  link(2, 4, "#D55E00", "swing leg (thigh, shank)");
  link(4, 5, "#D55E00", "");
  p.items.push_back(dat_item(file, 0, "2:3", "points pt 7 ps 1.6 lc rgb \"black\"", "stance foot (origin)"));
  f.panels.push_back(std::move(p));

  // The swing foot's clearance, invisible at equal scales.
  Panel c;
  c.title = "swing-foot path, height magnified";
  c.xlabel = "swing-foot x [m]";
  c.ylabel = "swing-foot y [m]";
  c.setup = {"set size noratio", "set xtics autofreq",
             fmt::format("set xrange [{:.6g}:{:.6g}]", xmin - 0.05, xmax + 0.05)};
  c.items.push_back(fmt::format("0 with lines lw 2.5 lc rgb {} notitle", gq("#555555")));
  c.items.push_back(dat_item(file, 1, "2:3", "lines dt 2 lw 1.8 lc rgb \"#D55E00\"", ""));
  c.items.push_back(dat_item(file, 0, "12:13", "points pt 7 ps 1.2 lc rgb \"#D55E00\"", "swing foot at the instants"));
  c.key = "inside top center";
  f.panels.push_back(std::move(c));
  f.data.emplace_back(file, std::move(dat));
  return f;
}

// --------------------------------------------------------------- learning curve

double json_num(const nlohmann::json& v) { return v.is_number() ? v.get<double>() : std::nan(""); }

// The largest entry of a per-joint array; NaN when one is missing or not finite.
double worst_joint(const nlohmann::json& a) {
  if (!a.is_array() || a.empty()) return std::nan("");
  double m = 0;
  for (const auto& v : a) {
    const double x = json_num(v);
    if (!std::isfinite(x)) return std::nan("");
    m = std::max(m, x);
  }
  return m;
}

std::optional<Figure> learning_curve(const Run& run) {
  std::vector<const Ctrl*> cs;
  for (const auto& c : run.ctrls)
    if (c.per_trial.is_array() && c.per_trial.size() > 1) cs.push_back(&c);
  if (cs.empty()) return std::nullopt;
  const std::string file = "learning_curve.dat";
  std::string dat = "# " + file +
                    ": per trial, max_abs_error = max over joints of max_t |e_l| [rad], rms_error = max over joints "
                    "of RMS e_l [rad], corr1..4 = corr(Upsilon_hat_l, Upsilon_l) (NaN without a WNN); one block per "
                    "controller, from summary.json per_trial\n";
  std::vector<std::vector<double>> maxes, rmss;
  std::vector<bool> has_corr;
  double corr_min = 1;
  std::size_t trials = 0;
  for (std::size_t k = 0; k < cs.size(); ++k) {
    const auto& pt = cs[k]->per_trial;
    trials = std::max(trials, pt.size());
    dat += fmt::format("{}# index {}: controller {}\ntrial,max_abs_error,rms_error,corr1,corr2,corr3,corr4\n",
                       k ? "\n\n" : "", k, gnuplot::comment(cs[k]->name));
    maxes.emplace_back();
    rmss.emplace_back();
    bool corr = false;
    for (std::size_t i = 0; i < pt.size(); ++i) {
      const auto& tr = pt[i];
      const bool obj = tr.is_object();
      const double mx = obj && tr.contains("max_abs_error") ? worst_joint(tr["max_abs_error"]) : std::nan("");
      const double rms = obj && tr.contains("rms_error") ? worst_joint(tr["rms_error"]) : std::nan("");
      maxes.back().push_back(mx);
      rmss.back().push_back(rms);
      dat += fmt::format("{},{},{}", i + 1, num(mx), num(rms));
      const nlohmann::json none;
      const nlohmann::json& oc = obj && tr.contains("observer_correlation") ? tr["observer_correlation"] : none;
      for (std::size_t l = 0; l < 4; ++l) {
        const double v = oc.is_array() && l < oc.size() ? json_num(oc[l]) : std::nan("");
        corr = corr || std::isfinite(v);
        if (std::isfinite(v)) corr_min = std::min(corr_min, v);
        dat += "," + num(v);
      }
      dat += "\n";
    }
    has_corr.push_back(corr);
  }
  Figure f;
  f.name = "learning_curve";
  f.title = fmt::format("Learning over {} repeated steps: tracking error per trial", trials);
  f.what = "per trial: worst-joint max |e| and RMS e per controller (log scale), corr(Upsilon_hat, Upsilon) per joint";
  f.xmin = 1;
  f.xmax = static_cast<double>(std::max<std::size_t>(trials, 2));
  auto error_panel = [&](const std::string& title, const std::string& ylabel, int column,
                         const std::vector<std::vector<double>>& vals) {
    Panel p;
    p.title = title;
    p.xlabel = "trial";
    p.ylabel = ylabel;
    p.logy = true;
    p.log_floor = log_floor(vals);
    for (std::size_t k = 0; k < cs.size(); ++k)
      p.items.push_back(dat_item(file, static_cast<int>(k), fmt::format("1:(absc(${}))", column),
                                 "linespoints pt 7 ps 0.4 " + style_of(*cs[k]), cs[k]->label));
    return p;
  };
  f.panels.push_back(error_panel("max_t |e_l|, worst joint", "max |e| [rad]", 2, maxes));
  f.panels.push_back(error_panel("RMS e_l over the step, worst joint", "RMS e [rad]", 3, rmss));
  std::size_t with_corr = 0;
  for (bool b : has_corr) with_corr += b;
  if (with_corr > 0) {
    Panel p;
    p.title = "WNN observer: corr(Υ̂_l, Υ_l) per joint";
    p.xlabel = "trial";
    p.ylabel = "correlation [1]";
    // From a tenth below the lowest correlation to 1, tics every 0.05..0.25.
    const double lo = std::max(-1.0, std::floor(10 * corr_min - 1e-9) / 10);
    p.yrange = fmt::format("[{:g}:1.02]", lo);
    const double span = 1 - lo;
    p.setup = {fmt::format("set ytics {:g}", span <= 0.3 ? 0.05 : span <= 0.6 ? 0.1 : 0.25)};
    p.key = "inside bottom right";
    for (std::size_t k = 0; k < cs.size(); ++k) {
      if (!has_corr[k]) continue;
      for (int l = 1; l <= 4; ++l)
        p.items.push_back(dat_item(file, static_cast<int>(k), fmt::format("1:{}", 3 + l),
                                   fmt::format("lines lw 2 {} lc rgb {}", cs[k]->dash, gq(kJointColor[l - 1])),
                                   with_corr > 1 ? fmt::format("{}: joint {}", cs[k]->label, l)
                                                 : fmt::format("joint {} ({})", l, kJointName[l])));
    }
    f.panels.push_back(std::move(p));
  }
  f.rows = static_cast<int>(f.panels.size());
  f.data.emplace_back(file, std::move(dat));
  return f;
}

}  // namespace

std::vector<Figure> paper_figures(const Run& run) {
  std::vector<Figure> figs;
  if (auto f = stick_diagram(run)) figs.push_back(std::move(*f));
  add_sum_abs_error_figures(run, figs);
  if (auto f = learning_curve(run)) figs.push_back(std::move(*f));
  return figs;
}

}  // namespace biped::io::figure_model
