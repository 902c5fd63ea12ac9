// The run a figure script draws: the controllers' CSVs (read with their
// header and every number checked), the summary's observer correlation and
// per-trial metrics, the nominal robot of scenario.resolved.yaml, and each
// controller's line style (figures.cpp builds the figures from it).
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
  if (!std::getline(in, line) || trim(line).empty())
    throw std::runtime_error(display_path(p) + ": empty file (no header)");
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
      throw std::runtime_error(fmt::format("{}:{}: {} fields, the header has {} (truncated file?)", display_path(p),
                                           lineno, f.size(), t.names.size()));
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
        throw std::runtime_error(
            fmt::format("{}:{}: column 't' must be a finite number, got '{}'", display_path(p), lineno, trim(cell)));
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

std::string style_of(const Ctrl& c) { return fmt::format("lw {} {} lc rgb {}", c.lw, c.dash, gq(c.color)); }

Run load_run(const fs::path& dir, const Warn& warn) {
  Run run;
  run.dir = dir;
  const fs::path summary_path = dir / "summary.json";
  if (!fs::is_directory(dir)) throw std::runtime_error(fmt::format("{}: no such run directory", display_path(dir)));
  if (!fs::exists(summary_path))
    throw std::runtime_error(
        fmt::format("{}: not found (is {} a finished run?)", display_path(summary_path), display_path(dir)));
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
      warn(fmt::format("{}: {}; using Phi = {} and mu = {}", display_path(yaml_path), e.what(), kDefaultPhi,
                       kDefaultMu));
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
      for (const auto& v : entry["observer_correlation"])
        c.corr.push_back(v.is_number() ? v.get<double>() : std::nan(""));
    if (auto it = phi_by_name.find(name); it != phi_by_name.end())
      c.phi = it->second;
    else if (i < phi_by_index.size() && std::isfinite(phi_by_index[i]))
      c.phi = phi_by_index[i];
    if (entry.is_object() && entry.contains("phi") && entry["phi"].is_number()) c.phi = entry["phi"].get<double>();
    if (entry.is_object() && entry.contains("per_trial") && entry["per_trial"].is_array())
      c.per_trial = entry["per_trial"];

    const fs::path csv = dir / (name + ".csv");
    c.csv_rel = "../" + (name + ".csv");
    std::string problem;
    if (name.empty() || name == "." || name == ".." || name.find('/') != std::string::npos) {
      problem =
          fmt::format("{}: controller name {} is not a file name", display_path(summary_path), display_path(name));
    } else if (!fs::exists(csv)) {
      problem = fmt::format("{}: missing", display_path(csv));
    } else {
      try {
        c.table = read_csv(csv);
        if (!c.table.has("t"))
          problem = display_path(csv) + ": no 't' column";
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

}  // namespace figure_model

}  // namespace biped::io
