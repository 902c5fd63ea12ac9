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
  if (s == "png") out = FigureFormat::Png;
  else if (s == "svg") out = FigureFormat::Svg;
  else if (s == "both") out = FigureFormat::Both;
  else return false;
  return true;
}

namespace figure_model {


// ---------------------------------------------------------------- small helpers

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

// Every string in a script that is not fixed text is a literal from
// gnuplot::quote (io/gnuplot.hpp: nothing in it runs).
std::string gq(const std::string& s) { return gnuplot::quote(s); }

// Text taken from data (controller names) shown in enhanced-text mode: escape
// the markup characters so "hybrid_smc" is not drawn with a subscript.
std::string enh(const std::string& s) { return gnuplot::enhanced_literal(s); }

std::string file_safe(const std::string& s) {
  std::string o;
  for (char c : s) o += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.') ? c : '_';
  return o.empty() ? "unnamed" : o;
}

// ---------------------------------------------------------------- CSV


std::vector<std::string> split_commas(const std::string& line) {
  std::vector<std::string> f;
  std::size_t start = 0;
  while (true) {
    const auto p = line.find(',', start);
    f.push_back(line.substr(start, p == std::string::npos ? std::string::npos : p - start));
    if (p == std::string::npos) break;
    start = p + 1;
  }
  return f;
}

// Throws std::runtime_error "FILE: ..." / "FILE:LINE: ...".
Table read_csv(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot open ({})", display_path(p), std::strerror(errno)));
  Table t;
  std::string line;
  if (!std::getline(in, line) || trim(line).empty()) throw std::runtime_error(display_path(p) + ": empty file (no header)");
  if (!line.empty() && line.back() == '\r') line.pop_back();
  t.names = split_commas(line);
  for (auto& n : t.names) n = trim(n);
  t.cols.assign(t.names.size(), {});
  const int ti = t.index("t");
  std::size_t lineno = 1;
  while (std::getline(in, line)) {
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (trim(line).empty()) continue;
    const auto f = split_commas(line);
    if (f.size() != t.names.size())
      throw std::runtime_error(fmt::format("{}:{}: {} fields, the header has {} (truncated file?)", display_path(p), lineno,
                                           f.size(), t.names.size()));
    for (std::size_t i = 0; i < f.size(); ++i) {
      const std::string v = trim(f[i]);
      char* end = nullptr;
      const double d = std::strtod(v.c_str(), &end);
      if (v.empty() || end != v.c_str() + v.size())
        throw std::runtime_error(
            fmt::format("{}:{}: column '{}' is not a number: '{}'", display_path(p), lineno, t.names[i], v));
      t.cols[i].push_back(d);
    }
    // The x axis of every figure: finite, never going back (an impact may repeat a time).
    if (ti >= 0) {
      const auto& tc = t.cols[static_cast<std::size_t>(ti)];
      const std::string& cell = f[static_cast<std::size_t>(ti)];
      if (!std::isfinite(tc.back()))
        throw std::runtime_error(fmt::format("{}:{}: column 't' must be a finite number, got '{}'", display_path(p),
                                             lineno, trim(cell)));
      if (tc.size() > 1 && tc.back() < tc[tc.size() - 2])
        throw std::runtime_error(fmt::format("{}:{}: column 't' goes back in time: {} after {}", display_path(p),
                                             lineno, trim(cell), tc[tc.size() - 2]));
    }
  }
  return t;
}

// ---------------------------------------------------------------- the run



// The kind's display name and style come from the controller registry; a kind
// it does not know (a summary.json from elsewhere) is drawn in a neutral style.
std::string pretty_kind(const std::string& k) {
  const ControllerType* t = find_controller_type(k);
  return t ? t->display_name : k;
}

void style(Ctrl& c, int index_in_kind) {
  static const ControllerStyle other{{"#CC79A7", "#7F7F7F", "#B8860B", "#6A3D9A"}, "dt (7,4)", 2.0};
  const ControllerType* t = find_controller_type(c.kind);
  const ControllerStyle& st = t ? t->style : other;
  c.color = st.colors[static_cast<std::size_t>(index_in_kind) % st.colors.size()];
  c.dash = st.dash;
  c.lw = st.line_width;
}

std::string style_of(const Ctrl& c) {
  return fmt::format("lw {} {} lc rgb {}", c.lw, c.dash, gq(c.color));
}


Run load_run(const fs::path& dir, const Warn& warn) {
  Run run;
  run.dir = dir;
  const fs::path summary_path = dir / "summary.json";
  if (!fs::is_directory(dir)) throw std::runtime_error(fmt::format("{}: no such run directory", display_path(dir)));
  if (!fs::exists(summary_path))
    throw std::runtime_error(fmt::format("{}: not found (is {} a finished run?)", display_path(summary_path), display_path(dir)));
  nlohmann::json summary;
  {
    std::ifstream in(summary_path);
    if (!in) throw std::runtime_error(display_path(summary_path) + ": cannot open");
    try {
      summary = nlohmann::json::parse(in);
    } catch (const nlohmann::json::exception& e) {
      throw std::runtime_error(fmt::format("{}: invalid JSON: {}", display_path(summary_path), e.what()));
    }
  }
  if (!summary.is_object() || !summary.contains("controllers") || !summary["controllers"].is_object())
    throw std::runtime_error(display_path(summary_path) + ": no 'controllers' object");

  // Boundary layer and friction from the resolved scenario, when the run wrote one.
  std::map<std::string, double> phi_by_name;
  std::vector<double> phi_by_index;
  const fs::path yaml_path = dir / "scenario.resolved.yaml";
  if (fs::exists(yaml_path)) {
    try {
      const YAML::Node root = YAML::LoadFile(yaml_path.string());
      const YAML::Node cs = root["controllers"];
      if (cs && cs.IsSequence())
        for (std::size_t i = 0; i < cs.size(); ++i) {
          const YAML::Node c = cs[i];
          double phi = std::nan("");
          if (c["smc"] && c["smc"]["phi"]) phi = c["smc"]["phi"].as<double>();
          phi_by_index.push_back(phi);
          if (c["name"] && std::isfinite(phi)) phi_by_name[c["name"].as<std::string>()] = phi;
        }
      const YAML::Node sim = root["sim"];
      if (sim && sim["contact"] && sim["contact"]["mu"]) run.mu = sim["contact"]["mu"].as<double>();
    } catch (const YAML::Exception& e) {
      warn(fmt::format("{}: {}; using Phi = {} and mu = {}", display_path(yaml_path), e.what(), kDefaultPhi, kDefaultMu));
    }
    // The nominal robot of the stick diagram (Fig. 4).
    try {
      run.model = scenario_from_yaml(YAML::LoadFile(yaml_path.string()), yaml_path.string()).model;
    } catch (const std::exception& e) {
      warn(fmt::format("{}: {}; the stick diagram uses the paper's robot", display_path(yaml_path), e.what()));
    }
  }

  std::vector<std::string> problems;
  std::map<std::string, int> kind_count;
  std::size_t index = 0;
  for (const auto& [name, entry] : summary["controllers"].items()) {
    const std::size_t i = index++;
    Ctrl c;
    c.name = name;
    c.kind = entry.is_object() && entry.contains("kind") && entry["kind"].is_string() ? entry["kind"].get<std::string>()
                                                                                     : "unknown";
    c.status = entry.is_object() && entry.contains("status") && entry["status"].is_string()
                   ? entry["status"].get<std::string>()
                   : "";
    if (entry.is_object() && entry.contains("observer_correlation") && entry["observer_correlation"].is_array())
      for (const auto& v : entry["observer_correlation"]) c.corr.push_back(v.is_number() ? v.get<double>() : std::nan(""));
    if (auto it = phi_by_name.find(name); it != phi_by_name.end()) c.phi = it->second;
    else if (i < phi_by_index.size() && std::isfinite(phi_by_index[i])) c.phi = phi_by_index[i];
    if (entry.is_object() && entry.contains("phi") && entry["phi"].is_number()) c.phi = entry["phi"].get<double>();
    if (entry.is_object() && entry.contains("per_trial") && entry["per_trial"].is_array()) c.per_trial = entry["per_trial"];

    const fs::path csv = dir / (name + ".csv");
    c.csv_rel = "../" + (name + ".csv");
    std::string problem;
    if (name.empty() || name == "." || name == ".." || name.find('/') != std::string::npos) {
      problem = fmt::format("{}: controller name {} is not a file name", display_path(summary_path), display_path(name));
    } else if (!fs::exists(csv)) {
      problem = fmt::format("{}: missing", display_path(csv));
    } else {
      try {
        c.table = read_csv(csv);
        if (!c.table.has("t")) problem = display_path(csv) + ": no 't' column";
        else if (c.table.rows() < 2)
          problem = fmt::format("{}: {} data row{} (need at least 2 to draw a line)", display_path(csv), c.table.rows(),
                                c.table.rows() == 1 ? "" : "s");
      } catch (const std::exception& e) {
        problem = e.what();
      }
    }
    if (!problem.empty()) {
      warn(problem + fmt::format("; controller {} left out of the figures", display_path(name)));
      problems.push_back(problem);
      continue;
    }
    // Enhanced-text markup: the name is escaped so "my_ctc" keeps its underscore.
    c.label = c.name == c.kind ? pretty_kind(c.kind) : fmt::format("{} ({})", enh(c.name), pretty_kind(c.kind));
    if (!c.status.empty() && c.status != "completed") c.label += " [" + enh(c.status) + "]";
    style(c, kind_count[c.kind]++);
    run.ctrls.push_back(std::move(c));
  }
  if (run.ctrls.empty()) {
    std::string msg = fmt::format("{}: no controller with data to plot", display_path(dir));
    for (const auto& p : problems) msg += "\n  " + p;
    throw std::runtime_error(msg);
  }
  return run;
}

// ---------------------------------------------------------------- figure model



const char* const kJointName[5] = {"ankle", "stance knee", "stance hip", "swing hip", "swing knee"};

std::string data_item(const Ctrl& c, const std::string& using_expr, const std::string& style_str,
                      const std::string& title, const std::string& axes = "") {
  return fmt::format("{} skip 1 using {}{} with lines {} {}", gq(c.csv_rel), using_expr,
                     axes.empty() ? "" : " axes " + axes, style_str,
                     title.empty() ? "notitle" : "title " + gq(title));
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
        for (const Ctrl* c : cs) p.items.push_back(data_item(*c, col_expr(*c, fmt::format("q{}", l)), style_of(*c), c->label));
        if (ref)
          p.items.push_back(data_item(*ref, col_expr(*ref, fmt::format("qd{}", l)),
                                      "lw 1.5 dt (8,5) lc rgb \"black\"", "reference q_d"));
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
      figs.push_back(
          abs_error_figure(*c, n++ ? "fig7_abs_error_ctc_" + file_safe(c->name) : "fig7_abs_error_ctc", "paper Fig. 7"));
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
        for (const Ctrl* c : cs) p.items.push_back(data_item(*c, col_expr(*c, fmt::format("u{}", l)), style_of(*c), c->label));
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
      f.title = same_phi ? fmt::format("Sliding variables s_l and the boundary layer |s| < Φ = {:g} rad/s", cs.front()->phi)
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
        for (const Ctrl* c : cs) p.items.push_back(data_item(*c, col_expr(*c, fmt::format("s{}", l)), style_of(*c), c->label));
        if (same_phi) {
          const double phi = cs.front()->phi;
          p.items.push_back(fmt::format("{:.17g} with lines lw 1.5 dt (8,5) lc rgb \"black\" title {}", phi,
                                        gq(fmt::format("±Φ = ±{:g} rad/s", phi))));
          p.items.push_back(fmt::format("{:.17g} with lines lw 1.5 dt (8,5) lc rgb \"black\" notitle", -phi));
        } else {
          for (const Ctrl* c : cs) {
            p.items.push_back(fmt::format("{:.17g} with lines lw 1.2 dt (8,5) lc rgb {} notitle", c->phi, gq(c->color)));
            p.items.push_back(fmt::format("{:.17g} with lines lw 1.2 dt (8,5) lc rgb {} notitle", -c->phi, gq(c->color)));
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
        p.items.push_back(data_item(*c, fmt::format("{}:(1e{}*${})", c->col("t"), exp10, c->col(fmt::format("ups_hat{}", l))),
                                    fmt::format("lw 2.5 lc rgb {}", gq(c->color)),
                                    "WNN estimate Υ̂_l (scaled)"));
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
        px.items.push_back(data_item(*c, fmt::format("{}:({:.17g}*${})", c->col("t"), run.mu, c->col("grf_y")), cone, ""));
        px.items.push_back(data_item(*c, fmt::format("{}:({:.17g}*${})", c->col("t"), -run.mu, c->col("grf_y")), cone, ""));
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

std::string formats_word(FigureFormat f) {
  switch (f) {
    case FigureFormat::Png: return "png";
    case FigureFormat::Svg: return "svg";
    case FigureFormat::Both: return "png svg";
  }
  return "png svg";
}

std::string script_text(const Figure& f, const Run& run, const FigureOptions& opt) {
  std::string s;
  auto out = [&](const std::string& line) { s += line + "\n"; };
  out(fmt::format("# {}: {}", f.name, gnuplot::comment(f.what)));
  out(fmt::format("# Written by biped from the run in {}; edit and redraw from this directory:",
                  gnuplot::comment(run.dir.string())));
  out(fmt::format("#   gnuplot {}.gp                        (PNG and SVG)", f.name));
  out(fmt::format("#   gnuplot -e 'formats=\"svg\"' {}.gp     (one format)", f.name));
  out("set encoding utf8");
  out(fmt::format("if (!exists('formats')) formats = {}", gq(formats_word(opt.format))));
  out(fmt::format("eps = {:g}  # |x| below eps is drawn at eps on log axes", kLogClamp));
  out("absc(x) = (x == x) ? (abs(x) > eps ? abs(x) : eps) : NaN");
  out("do for [fmt in formats] {");
  out("reset");
  out("if (fmt eq \"png\") {");
  out(fmt::format("  set terminal pngcairo size {},{} enhanced font \"Sans,{}\"", opt.width_px, opt.height_px,
                  opt.font_size));
  out(fmt::format("  set output {}", gq(f.name + ".png")));
  out("} else { if (fmt eq \"svg\") {");
  out(fmt::format("  set terminal svg size {},{} dynamic enhanced font \"Sans,{}\" background rgb \"white\"",
                  opt.width_px, opt.height_px, opt.font_size));
  out(fmt::format("  set output {}", gq(f.name + ".svg")));
  out("} else {");
  out("  print \"unknown format \".fmt.\" (use png or svg)\"");
  out("  continue");
  out("} }");
  out("set datafile separator comma");
  out("set grid lc rgb \"#dddddd\" lw 1");
  out("set border lw 1.2");
  out("set samples 200");
  out(fmt::format("set xrange [{:.17g}:{:.17g}]", f.xmin, f.xmax));
  out("set tics font \",11\"");

  // Layout (screen fractions): the figure title, under it the legend shared by
  // all panels (panel 1's titled items), then the panels with their own titles.
  // Entries per legend row: as many as fit across one panel, as gnuplot requires
  // (gnuplot reckons ~9 px per character at 12 pt, plus the line sample).
  const double left = f.left, right = 0.975, bottom = f.rows > 1 ? 0.075 : 0.1;
  const double hspace = 0.095;
  const double panel_px = opt.width_px * (right - left - hspace * (f.cols - 1)) / f.cols;
  const double entry_px = 9.0 * f.key_chars * opt.font_size / 13.0 + 70.0;
  const int per_row = std::clamp(static_cast<int>(panel_px / entry_px), 1, 4);
  const int key_rows = std::max(1, (f.key_entries + per_row - 1) / per_row);
  const bool panel_titles = !f.panels.empty() && !f.panels.front().title.empty();
  const double key_top = 0.925;
  const double key_h = 0.034 * key_rows + 0.016;
  const double top = key_top - key_h - (panel_titles ? 0.065 : 0.025);
  const double vspace = panel_titles ? 0.15 : 0.11;
  s += fmt::format("set multiplot layout {},{} title {} font \",16\" margins {:.3f},{:.3f},{:.3f},{:.3f} spacing {:.3f},{:.3f}\n",
                   f.rows, f.cols, gq(f.title), left, right, bottom, top, hspace, vspace);
  for (std::size_t i = 0; i < f.panels.size(); ++i) {
    const Panel& p = f.panels[i];
    out(fmt::format("# --- panel {}", i + 1));
    out("unset logscale y; set yrange [*:*]; set format y \"% h\"");
    out(p.title.empty() ? "unset title" : fmt::format("set title {} font \",13\"", gq(p.title)));
    out(fmt::format("set xlabel {}", gq(p.xlabel)));
    out(fmt::format("set ylabel {}", gq(p.ylabel)));
    if (!p.yrange.empty()) out("set yrange " + p.yrange);
    for (const auto& line : p.setup) out(line);
    if (p.logy) {
      out("set logscale y");
      out("set format y \"10^{%L}\"");
      out(fmt::format("set yrange [{:g}:*]", p.log_floor));
    }
    if (i == 0)
      out(fmt::format("set key at screen 0.5,{:.3f} center top horizontal maxcols {} reverse Left samplen 4 "
                      "spacing 1.1 width 1 box lc rgb \"#bbbbbb\" font \",12\"",
                      key_top, per_row));
    else if (!p.key.empty())
      out(fmt::format("set key {} horizontal maxcols 2 samplen 3 spacing 1.0 box lc rgb \"#bbbbbb\" opaque font \",11\"",
                      p.key));
    else
      out("unset key");
    std::string plot = "plot \\\n";
    for (std::size_t k = 0; k < p.items.size(); ++k) plot += "  " + p.items[k] + (k + 1 < p.items.size() ? ", \\\n" : "\n");
    s += plot;
  }
  out("unset multiplot");
  out("unset output");
  out("}");
  return s;
}

Warn default_warn(const FigureOptions& opt) {
  if (opt.warn) return opt.warn;
  return [](const std::string& m) { std::cerr << "biped: warning: " << m << "\n"; };
}

struct Planned {
  fs::path script;
  std::string name;
};

std::vector<Planned> write_scripts(const fs::path& run_dir, const FigureOptions& opt, const Warn& warn) {
  const Run run = load_run(run_dir, warn);
  const auto figs = build_figures(run);
  const fs::path dir = run_dir / "figures";
  // The figures of this run replace every figure biped drew here before (a
  // rerun with fewer controllers leaves none of the old ones).
  std::vector<std::string> files;
  for (const auto& f : figs) {
    for (const char* e : {".gp", ".png", ".svg"}) files.push_back("figures/" + f.name + e);
    for (const auto& d : f.data) files.push_back("figures/" + d.first);
  }
  record_outputs(run_dir, files, "figures/");
  prepare_output_dir(dir);
  std::vector<Planned> out;
  for (const auto& f : figs) {
    for (const auto& d : f.data) write_file_atomic(dir / d.first, d.second);
    const fs::path p = dir / (f.name + ".gp");
    write_file_atomic(p, script_text(f, run, opt));
    out.push_back({p, f.name});
  }
  return out;
}

}  // namespace figure_model

using namespace figure_model;

bool gnuplot_available(const std::string& exe) { return gnuplot::available(exe); }

std::vector<fs::path> write_figure_scripts(const fs::path& run_dir, const FigureOptions& opt) {
  std::vector<fs::path> v;
  for (const auto& p : write_scripts(run_dir, opt, default_warn(opt))) v.push_back(p.script);
  return v;
}

std::vector<fs::path> render_figures(const fs::path& run_dir, const FigureOptions& opt) {
  const Warn warn = default_warn(opt);
  const auto planned = write_scripts(run_dir, opt, warn);
  if (!gnuplot::available(opt.gnuplot)) throw std::runtime_error(gnuplot::kMissing);

  std::vector<std::string> exts;
  if (opt.format != FigureFormat::Svg) exts.push_back(".png");
  if (opt.format != FigureFormat::Png) exts.push_back(".svg");
  const fs::path dir = run_dir / "figures";
  std::vector<fs::path> images;
  std::vector<std::string> failures;
  for (const auto& pl : planned) {
    for (const auto& e : exts) {
      std::error_code ec;
      fs::remove(dir / (pl.name + e), ec);  // a stale image must not pass for this run's
    }
    const gnuplot::Run r = gnuplot::run_script(dir, pl.script.filename().string(),
                                               {"-e", "formats=" + gq(formats_word(opt.format))}, opt.gnuplot);
    const std::string output = trim(r.output);
    std::vector<std::string> missing;
    for (const auto& e : exts) {
      const fs::path img = dir / (pl.name + e);
      std::error_code ec;
      if (fs::exists(img) && fs::file_size(img, ec) > 0) images.push_back(img);
      else missing.push_back(img.filename().string());
    }
    if (!r.ok() || !missing.empty()) {
      std::string msg = fmt::format("gnuplot failed on {} (exit status {})", display_path(pl.script), r.exit_code);
      if (!missing.empty()) {
        msg += "; not written:";
        for (const auto& m : missing) msg += " " + m;
      }
      if (!output.empty()) msg += ":\n" + output;
      warn(msg);
      failures.push_back(pl.script.filename().string());
    } else if (!output.empty()) {
      warn(fmt::format("gnuplot on {}: {}", display_path(pl.script), output));
    }
  }
  if (!failures.empty()) {
    std::string msg = fmt::format("gnuplot failed on {} of {} figure scripts in {}:", failures.size(), planned.size(),
                                  display_path(dir));
    for (const auto& f : failures) msg += " " + f;
    throw std::runtime_error(msg);
  }
  return images;
}

}  // namespace biped::io
