#include "biped/tune/tune_output.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "biped/campaign/campaign.hpp"
#include "biped/io/gnuplot.hpp"
#include "biped/io/json_util.hpp"
#include "biped/io/output.hpp"
#include "biped/io/yaml_read.hpp"
#include "biped/scenario/results.hpp"
#include "biped/scenario/scenario_yaml.hpp"

namespace biped::tune {

namespace {
namespace gp = io::gnuplot;

std::string g17(double v) { return fmt::format("{:.17g}", v); }

// A reason as one CSV field: no comma, quote or line break.
std::string field(std::string s) {
  for (auto& ch : s)
    if (ch == ',' || ch == '"' || ch == '\n' || ch == '\r') ch = ch == ',' ? ';' : ' ';
  return s;
}

// A row without its check: index, x, objectives, feasible, violating, best so far, why.
std::string row_fields(std::uint64_t index, const Evaluation& e, double best_so_far) {
  std::string r = std::to_string(index);
  for (const double x : e.x) r += "," + g17(x);
  for (const double o : e.objectives) r += "," + g17(o);
  return r + fmt::format(",{},{},{},{}", e.feasible ? 1 : 0, e.violating, g17(best_so_far), field(e.why));
}

std::string next_check(const std::string& previous, const std::string& fields) {
  return campaign::sha256_hex(previous + "\n" + fields).substr(0, 16);
}

// A count as written in history.csv: digits only, at most `max`.
bool parse_count(const std::string& t, std::uint64_t max, std::uint64_t& out) {
  if (t.empty() || t.size() > 19 || t.find_first_not_of("0123456789") != std::string::npos) return false;
  out = std::stoull(t);
  return out <= max;
}

nlohmann::ordered_json point_json(const TuneSpec& s, const Evaluation& e) {
  nlohmann::ordered_json j;
  nlohmann::ordered_json params = nlohmann::ordered_json::object();
  for (std::size_t i = 0; i < s.parameters.size(); ++i) params[s.parameters[i].key] = e.x[i];
  j["parameters"] = params;
  nlohmann::ordered_json obj = nlohmann::ordered_json::object();
  for (std::size_t i = 0; i < s.objectives.size(); ++i)
    obj[s.objectives[i].text()] = e.feasible ? io::finite_or_null(e.objectives[i]) : nullptr;
  j["objectives"] = obj;
  j["cost"] = e.feasible ? io::finite_or_null(e.cost()) : nullptr;
  j["feasible"] = e.feasible;
  j["violating_robots"] = e.violating;
  if (!e.why.empty()) j["first_violation"] = e.why;
  return j;
}

}  // namespace

std::string history_header(const TuneSpec& s, bool with_check) {
  std::string h = "evaluation";
  for (const auto& p : s.parameters) h += "," + p.key;
  for (const auto& o : s.objectives) h += "," + o.text();
  return h + ",feasible,violating_robots,best_cost,why" + (with_check ? ",check\n" : "\n");
}

std::string history_chain_start(const TuneSpec& s) { return campaign::sha256_hex(history_header(s)).substr(0, 16); }

std::string history_row(std::uint64_t index, const Evaluation& e, double best_so_far, std::string& chain) {
  const std::string fields = row_fields(index, e, best_so_far);
  chain = next_check(chain, fields);
  return fields + "," + chain + "\n";
}

History read_history(const std::filesystem::path& path, const TuneSpec& s, std::uint64_t max_rows) {
  const std::string file = io::display_path(path);
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  if (!std::filesystem::is_regular_file(st))
    throw std::invalid_argument(file + (std::filesystem::exists(st)
                                            ? ": is not a regular file (a device, pipe or folder "
                                              "cannot be a tuning's history)"
                                            : ": cannot be read"));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument(file + ": cannot be read");
  constexpr std::size_t kMaxLine = 1u << 16;       // a row is a few hundred bytes; `why` is one message
  const auto read_line = [&](std::string& line) {  // false at the end or on a line cut by a hard stop
    line.clear();
    for (int ch; (ch = in.get()) != EOF;) {
      if (ch == '\n') return true;
      line.push_back(static_cast<char>(ch));
      if (line.size() > kMaxLine)
        throw std::invalid_argument(
            fmt::format("{}: a line of more than {} bytes: not a history.csv "
                        "biped tune wrote",
                        file, kMaxLine));
    }
    return false;
  };
  const std::string header = history_header(s);
  std::string line;
  if (!read_line(line) || line + "\n" != header)
    throw std::invalid_argument(file + ":1: the columns differ from this tune file's (" +
                                header.substr(0, header.size() - 1) + ")");
  History h;
  h.complete_bytes = header.size();
  h.chain = history_chain_start(s);
  const std::size_t np = s.parameters.size(), no = s.objectives.size();
  std::vector<std::string> f;  // a row's fields (field() keeps quotes and commas out of them)
  double best = std::nan("");
  for (std::size_t lineno = 2; read_line(line); ++lineno) {
    const auto bad = [&](const std::string& what) {
      return std::invalid_argument(fmt::format("{}:{}: {}", file, lineno, what));
    };
    if (h.rows.size() >= max_rows)
      throw bad(fmt::format("more rows than the {} evaluations of the tuning's budget", max_rows));
    campaign::split_csv_line(line, f);
    if (f.size() != 1 + np + no + 5) throw bad(fmt::format("{} fields, expected {}", f.size(), 1 + np + no + 5));
    const std::string fields = line.substr(0, line.rfind(','));
    if (f.back() != next_check(h.chain, fields))
      throw bad(
          "the row is not what biped tune wrote (its check does not follow from it and the rows before): the file "
          "was edited; restore it, or start a new tuning in another folder");
    if (f[0] != std::to_string(h.rows.size()))
      throw bad(fmt::format("evaluation {} where {} was expected", f[0], h.rows.size()));
    Evaluation e;
    const auto number = [&](const std::string& t) {
      double v = 0;
      if (!io::yaml::parse_number(t, v) || !std::isfinite(v))
        throw bad("not a finite number: '" + io::yaml::printable(t) + "'");
      return v;
    };
    for (std::size_t i = 0; i < np; ++i) e.x.push_back(number(f[1 + i]));
    for (std::size_t i = 0; i < no; ++i) e.objectives.push_back(number(f[1 + np + i]));
    const std::string& feas = f[1 + np + no];
    if (feas != "0" && feas != "1") throw bad("feasible must be 0 or 1, got '" + io::yaml::printable(feas) + "'");
    e.feasible = feas == "1";
    if (!parse_count(f[2 + np + no], s.robots, e.violating))
      throw bad(fmt::format("violating_robots must be an integer in 0..{}, got '{}'", s.robots,
                            io::yaml::printable(f[2 + np + no])));
    if (e.feasible != (e.violating == 0)) throw bad("feasible and violating_robots disagree");
    if (e.feasible && !(best <= e.cost())) best = e.cost();
    if (f[3 + np + no] != g17(best)) throw bad("best_cost is not the lowest feasible cost of the rows so far");
    e.why = f[4 + np + no];
    h.rows.push_back(std::move(e));
    h.chain = f.back();
    h.complete_bytes += line.size() + 1;
  }
  return h;
}

std::string best_yaml_text(const TuneProblem& p, const Evaluator& ev, const std::vector<double>& x) {
  YAML::Node tree = YAML::Clone(p.tree);
  YAML::Node list(YAML::NodeType::Sequence);
  list.push_back(io::controller_to_yaml(ev.robot_scenario(x, 0).controllers.front()));
  tree["controllers"] = list;
  YAML::Emitter out;
  io::emit_yaml(out, tree);
  std::string head = fmt::format(
      "# Written by biped tune from {}: the tuned {} on the {} robots it was tuned on\n"
      "# (campaign samples 0..{}). `biped run` or `biped mc` on this file reruns them;\n"
      "# summary.json in this folder says which statistic of which metric is the cost.\n",
      io::yaml::printable(p.source), io::yaml::printable(p.spec.controller), p.spec.robots, p.spec.robots - 1);
  return head + out.c_str() + "\n";
}

nlohmann::ordered_json summary_json(const TuneProblem& p, const TuneResult& r, const TuneMeta& m) {
  const TuneSpec& s = p.spec;
  nlohmann::ordered_json t;
  t["file"] = m.file;
  t["file_sha256"] = m.file_sha256;
  t["controller"] = s.controller;
  t["algorithm"] = to_string(s.algorithm);
  if (!p.overrides.empty()) t["overrides"] = p.overrides;  // --set (only when given)
  t["seed"] = r.seed;
  t["budget"] = r.budget;
  t["population"] = r.population;
  t["generations"] = r.generations;
  t["robots"] = s.robots;
  t["robot_seed"] = p.campaign.seed;
  t["evaluations"] = r.history.size();
  t["status"] = r.interrupted ? "interrupted" : r.converged ? "converged" : "complete";
  t["threads"] = m.threads;
  // How each candidate's robots ran: lanes4 / lanes8 (robots per step, sim/batch.hpp) or one_robot.
  t["engine"] = campaign::runs_in_lanes(p.campaign) ? fmt::format("lanes{}", batch_width()) : "one_robot";
  t["wall_time_s"] = m.wall_time_s;
  nlohmann::ordered_json objs = nlohmann::ordered_json::array();
  for (const auto& o : s.objectives) objs.push_back(o.text());
  t["objectives"] = objs;
  nlohmann::ordered_json params = nlohmann::ordered_json::array();
  for (const auto& q : s.parameters)
    params.push_back({{"key", q.key}, {"min", q.min}, {"max", q.max}, {"scale", to_string(q.scale)}});
  t["parameters"] = params;
  nlohmann::ordered_json c;
  c["contact_valid"] = s.constraints.contact_valid;
  c["max_torque_Nm"] = io::finite_or_null(s.constraints.max_torque_Nm);
  t["constraints"] = c;
  if (!r.history.empty()) {
    const Evaluation& first = r.history.front();
    t["initial_cost"] = first.feasible ? io::finite_or_null(first.cost()) : nullptr;
    t["best_cost"] = r.history[r.best].feasible ? io::finite_or_null(r.history[r.best].cost()) : nullptr;
    t["initial"] = point_json(s, first);
    nlohmann::ordered_json best = point_json(s, r.history[r.best]);
    best["evaluation"] = r.best;
    t["best"] = best;
    if (r.history[r.best].feasible) t["best_yaml"] = kBestFile;
  }
  if (s.objectives.size() > 1) t["pareto_points"] = r.pareto.size();
  nlohmann::ordered_json j;
  j["tune"] = t;
  j["build"] = io::build_info();
  return j;
}

std::string pareto_csv(const TuneSpec& s, const TuneResult& r) {
  std::string out = history_header(s, /*with_check=*/false);
  for (const std::size_t i : r.pareto) out += row_fields(i, r.history[i], r.history[i].cost()) + "\n";
  return out;
}

std::vector<std::string> tune_output_files() {
  return {kHistoryFile,     kBestFile,         kSummaryFile, kParetoFile, kResumeFile, "convergence.dat",
          "convergence.gp", "convergence.png", "pareto.dat", "pareto.gp", "pareto.png"};
}

std::vector<std::filesystem::path> render_tune_figures(const std::filesystem::path& dir, const TuneSpec& s,
                                                       const TuneResult& r) {
  std::vector<std::filesystem::path> out;
  std::string dat = "# evaluation cost(feasible) best_so_far\n";
  double best = std::nan("");
  for (std::size_t i = 0; i < r.history.size(); ++i) {
    const Evaluation& e = r.history[i];
    if (e.feasible && !(best <= e.cost())) best = e.cost();
    dat += fmt::format("{} {} {}\n", i, e.feasible ? g17(e.cost()) : "NaN", std::isnan(best) ? "NaN" : g17(best));
  }
  io::write_file_atomic(dir / "convergence.dat", dat);
  std::size_t infeasible = 0;
  for (const Evaluation& e : r.history) infeasible += e.feasible ? 0 : 1;
  const std::string title =
      fmt::format("{} tuned by {}: {} over {} robots, {} evaluations ({} infeasible)", s.controller,
                  to_string(s.algorithm), s.objectives.front().text(), s.robots, r.history.size(), infeasible);
  io::write_file_atomic(
      dir / "convergence.gp",
      fmt::format("set terminal pngcairo size 1000,600 enhanced font 'Sans,12'\nset output 'convergence.png'\n"
                  "set title {}\nset grid\nset key top right box\nset logscale y\nset format y '10^{{%L}}'\nset xlabel "
                  "'evaluation'\n"
                  "set ylabel {}\n"
                  "plot 'convergence.dat' u 1:2 w p pt 7 ps 0.6 lc rgb '#8080a0' t 'each feasible candidate', "
                  "'' u 1:3 w steps lw 2.5 lc rgb '#c03030' t 'best so far'\n",
                  gp::quote(gp::enhanced_literal(title)),
                  gp::quote(gp::enhanced_literal(s.objectives.front().text() + " (infeasible candidates not drawn)"))));
  out.push_back(gp::render(dir, "convergence.gp", "convergence.png"));
  if (s.objectives.size() < 2) return out;
  std::string pd = "# objective1 objective2 [objective3]: feasible candidates, then (index 1) the front\n";
  for (const Evaluation& e : r.history)
    if (e.feasible) {
      for (const double o : e.objectives) pd += g17(o) + " ";
      pd += "\n";
    }
  pd += "\n\n";
  for (const std::size_t i : r.pareto) {
    for (const double o : r.history[i].objectives) pd += g17(o) + " ";
    pd += "\n";
  }
  io::write_file_atomic(dir / "pareto.dat", pd);
  const bool three = s.objectives.size() == 3;
  io::write_file_atomic(
      dir / "pareto.gp",
      fmt::format("set terminal pngcairo size 1000,700 enhanced font 'Sans,12'\nset output 'pareto.png'\n"
                  "set title {}\nset grid\nset key top right box\nset logscale xy\nset xlabel {}\nset ylabel {}\n{}"
                  "plot 'pareto.dat' index 0 u 1:2{} w p pt 7 ps 0.6 {} t 'feasible candidates', "
                  "'' index 1 u 1:2 w lp pt 5 ps 1.2 lw 2 lc rgb '#c03030' t 'non-dominated'\n",
                  gp::quote(gp::enhanced_literal(s.controller + ": the Pareto front over " + std::to_string(s.robots) +
                                                 " robots")),
                  gp::quote(gp::enhanced_literal(s.objectives[0].text())),
                  gp::quote(gp::enhanced_literal(s.objectives[1].text())),
                  three ? fmt::format("set cblabel {}\nset palette rgb 33,13,10\n",
                                      gp::quote(gp::enhanced_literal(s.objectives[2].text())))
                        : "",
                  three ? ":3" : "", three ? "lc palette" : "lc rgb '#8080a0'"));
  out.push_back(gp::render(dir, "pareto.gp", "pareto.png"));
  return out;
}

}  // namespace biped::tune
