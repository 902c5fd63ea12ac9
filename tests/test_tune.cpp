// biped tune (docs/TUNING.md): the tune section's checks, common random numbers
// (an evaluation is the campaign's own runs of samples 0..robots-1), a seed
// reproducing the search, a stopped search resumed to the same result, the
// Pareto front, and the CLI end to end (best.yaml rerun by `biped run`).
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "biped/campaign/campaign.hpp"
#include "biped/io/yaml_read.hpp"
#include "biped/tune/tune_output.hpp"
#include "cli_support.hpp"

namespace fs = std::filesystem;
using namespace biped;
using namespace biped::test_support;

namespace {

// Four robots of paper_mc's kind (two factors drawn), CTC on a short step: cheap.
const char* kTune = R"(name: tune_test
campaign: {seed: 3}
tune:
  controller: ctc
  robots: 4
  algorithm: pso
  budget: 32
  seed: 1
  population: 8
  parameters:
    ctc.kp: {min: 100, max: 100000, scale: log}
    ctc.kd: {min: 10, max: 2000, scale: log}
  objectives: [p95(max_abs_error)]
  constraints: {contact_valid: true, max_torque_Nm: 400}
uncertainty:
  mass_factor:
    - {uniform: [1.5, 2.5]}
    - {uniform: [1.5, 2.5]}
    - 1
    - 2
    - 2
  torso_mass_amplitude: {uniform: [0.0, 0.4]}
sim: {duration_s: 0.1}
controllers:
  - {name: smc, kind: smc}
  - {name: ctc, kind: ctc, ctc: {kp: 1000, kd: 500}}
)";

YAML::Node tree(const std::string& text = kTune) { return YAML::Load(text); }
tune::TuneProblem problem(const std::string& text = kTune) {
  return tune::tune_problem_from_yaml(tree(text), "t.yaml");
}

// The problems a tune file with `edit` applied reports (empty when it loads).
std::string problems_of(const std::function<void(YAML::Node&)>& edit) {
  YAML::Node t = tree();
  edit(t);
  try {
    tune::tune_problem_from_yaml(t, "t.yaml");
  } catch (const io::ScenarioError& e) {
    return e.what();
  }
  return "";
}

bool bitwise_equal(const std::vector<tune::Evaluation>& a, const std::vector<tune::Evaluation>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].x != b[i].x || a[i].objectives != b[i].objectives || a[i].feasible != b[i].feasible) return false;
  return true;
}

}  // namespace

TEST(TuneSpec, ReadsTheSection) {
  const auto p = problem();
  EXPECT_EQ(p.spec.controller, "ctc");
  ASSERT_EQ(p.spec.parameters.size(), 2u);
  EXPECT_EQ(p.spec.parameters[0].key, "ctc.kp");
  EXPECT_EQ(p.spec.parameters[0].initial, 1000.0);  // the file's value: the first candidate
  EXPECT_EQ(p.spec.parameters[1].initial, 500.0);
  EXPECT_EQ(p.spec.parameters[0].scale, tune::Scale::Log);
  EXPECT_EQ(p.spec.objectives.front().text(), "p95(max_abs_error)");
  EXPECT_EQ(p.spec.constraints.max_torque_Nm, 400.0);
  // Only the tuned controller runs, on campaign samples 0..robots-1.
  EXPECT_EQ(p.campaign.controllers, std::vector<std::string>{"ctc"});
  EXPECT_EQ(p.campaign.runs, 4u);
  EXPECT_EQ(p.campaign.seed, 3u);
}

TEST(TuneSpec, EveryProblemNamesItsPath) {
  const struct {
    std::function<void(YAML::Node&)> edit;
    std::string expect;
  } cases[] = {
      {[](YAML::Node& t) { t["tune"]["budjet"] = 3; }, "tune.budjet: unknown key"},
      {[](YAML::Node& t) { t["tune"]["controller"] = "ctcc"; },
       "tune.controller: no controller named 'ctcc' (did you mean 'ctc'?)"},
      {[](YAML::Node& t) { t["tune"]["algorithm"] = "psso"; },
       "tune.algorithm: unknown algorithm 'psso' (did you mean 'pso'?)"},
      {[](YAML::Node& t) { t["tune"]["objectives"][0] = "p95(max_abs_eror)"; },
       "tune.objectives[0]: unknown metric 'max_abs_eror'"},
      {[](YAML::Node& t) { t["tune"]["objectives"][0] = "p99(max_abs_error)"; },
       "tune.objectives[0]: unknown statistic 'p99'"},
      {[](YAML::Node& t) { t["tune"]["objectives"][0] = "max_abs_error"; },
       "tune.objectives[0]: must be STATISTIC(METRIC)"},
      {[](YAML::Node& t) { t["tune"]["objectives"][0] = "mean(ise[1])"; },
       "'ise' is one number per run, not per joint"},
      {[](YAML::Node& t) { t["tune"]["objectives"].push_back("mean(chattering)"); },
       "tune.objectives: 2 objectives need algorithm nsga2"},
      {[](YAML::Node& t) { t["tune"]["parameters"]["ctc.kp"]["min"] = -1; },
       "tune.parameters.ctc.kp.min: must be > 0 for scale log, got -1"},
      {[](YAML::Node& t) { t["tune"]["parameters"]["ctc.kp"]["max"] = 50; },
       "tune.parameters.ctc.kp: min must be < max"},
      {[](YAML::Node& t) { t["tune"]["parameters"]["ctc.kp"]["min"] = 2000; },
       "the file's value 1000 lies outside [min, max]"},
      {[](YAML::Node& t) { t["tune"]["parameters"]["ctc.kq"] = YAML::Load("{min: 1, max: 2}"); },
       "tune.parameters.ctc.kq: not a number key"},
      {[](YAML::Node& t) { t["tune"]["parameters"]["ctc.kp"]["scale"] = "log2"; },
       "tune.parameters.ctc.kp.scale: must be linear or log"},
      {[](YAML::Node& t) { t["tune"]["parameters"]["ctc.kd"].remove("max"); }, "tune.parameters.ctc.kd.max: required"},
      {[](YAML::Node& t) { t["tune"]["constraints"]["max_torque_Nm"] = -5; },
       "tune.constraints.max_torque_Nm: must be > 0"},
      {[](YAML::Node& t) { t["tune"]["budget"] = 10; }, "tune.budget: must be at least 2 x population = 16"},
      {[](YAML::Node& t) { t["tune"]["robots"] = 0; }, "tune.robots: must lie in 1..100000, got 0"},
      {[](YAML::Node& t) { t["controllers"][1]["ctc"]["kp"] = YAML::Load("{uniform: [900, 1100]}"); },
       "controllers[1].ctc.kp: a tuned controller's parameter cannot also be drawn"},
      {[](YAML::Node& t) { t["tune"].remove("parameters"); }, "tune.parameters: required"},
      {[](YAML::Node& t) { t["sim"]["dt_s"] = -1; }, "sim.dt_s"},
  };
  for (const auto& c : cases) {
    const std::string what = problems_of(c.edit);
    EXPECT_NE(what.find(c.expect), std::string::npos) << "expected '" << c.expect << "' in:\n" << what;
  }
  // No distributions: every robot would be the same.
  std::string fixed = kTune;
  fixed.replace(fixed.find("    - {uniform: [1.5, 2.5]}\n    - {uniform: [1.5, 2.5]}\n"), 56, "    - 2\n    - 2\n");
  fixed.replace(fixed.find("{uniform: [0.0, 0.4]}"), 21, "0.2");
  try {
    problem(fixed);
    ADD_FAILURE() << "robots: 4 without distributions loaded";
  } catch (const io::ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("tune.robots: the file has no distributions"), std::string::npos) << e.what();
  }
}

// Common random numbers: an evaluation's robots are exactly the campaign's
// samples 0..robots-1, and the cost is the statistic of what `biped mc`
// records for them; the same on any thread count.
TEST(TuneEvaluator, IsTheCampaignsRunsOfTheSameRobots) {
  const auto p = problem();
  const tune::Evaluator one(p, 1), two(p, 2);
  const std::vector<double> x{2500.0, 300.0};
  std::vector<tune::RobotRun> runs;
  const tune::Evaluation e = one.evaluate(x, &runs);
  ASSERT_TRUE(e.feasible) << e.why;
  const tune::Evaluation e2 = two.evaluate(x);
  EXPECT_EQ(e.objectives, e2.objectives);

  campaign::Campaign c = p.campaign;
  c.base.controllers.front().params_as<CtcParams>().kp = Vec4::Constant(2500.0);
  c.base.controllers.front().params_as<CtcParams>().kd = Vec4::Constant(300.0);
  std::vector<double> worst;
  for (std::uint64_t k = 0; k < 4; ++k) {
    const campaign::SampleRow row = campaign::run_sample(c, k);
    ASSERT_TRUE(row.controllers.front().succeeded());
    const auto& m = row.controllers.front().metrics;
    worst.push_back(std::max({m[0], m[1], m[2], m[3]}));  // max_abs_error[0..3]
    EXPECT_EQ(worst.back(), runs[k].metrics.max_abs_error.maxCoeff());
  }
  std::sort(worst.begin(), worst.end());
  EXPECT_EQ(e.cost(), campaign::percentile(worst, 0.95));
  // Different gains, different cost, same robots.
  EXPECT_NE(one.evaluate({1000.0, 500.0}).cost(), e.cost());
}

TEST(TuneEvaluator, ConstraintsMakeACandidateInfeasible) {
  std::string text = kTune;
  text.replace(text.find("max_torque_Nm: 400"), 18, "max_torque_Nm: 1");
  const auto p = problem(text);
  const tune::Evaluation e = tune::Evaluator(p, 1).evaluate({1000.0, 500.0});
  EXPECT_FALSE(e.feasible);
  EXPECT_EQ(e.violating, 4u);
  EXPECT_NE(e.why.find("robot 0: peak torque"), std::string::npos) << e.why;
  EXPECT_EQ(e.cost(), tune::kPenalty * 2);  // 4 of 4 robots violate
}

TEST(TuneSearch, ImprovesOnTheFileAndASeedReproducesIt) {
  const auto p = problem();
  const tune::Evaluator ev(p, 2);
  const tune::TuneResult a = tune::run_tune(ev, {});
  ASSERT_EQ(a.history.size(), 32u);
  EXPECT_EQ(a.generations, 3u);
  EXPECT_EQ(a.history.front().x, (std::vector<double>{1000.0, 500.0}));  // evaluation 0: the file's gains
  ASSERT_TRUE(a.history[a.best].feasible);
  EXPECT_LT(a.history[a.best].cost(), a.history.front().cost());
  for (const auto& e : a.history)
    for (std::size_t i = 0; i < e.x.size(); ++i) {
      EXPECT_GE(e.x[i], p.spec.parameters[i].min);
      EXPECT_LE(e.x[i], p.spec.parameters[i].max);
    }
  const tune::TuneResult b = tune::run_tune(tune::Evaluator(p, 1), {});
  EXPECT_TRUE(bitwise_equal(a.history, b.history)) << "the same seed on 1 and 2 threads";
  tune::TuneOptions other;
  other.seed = 2;
  other.seed_given = true;
  EXPECT_FALSE(bitwise_equal(a.history, tune::run_tune(ev, other).history));
}

// A stop after 13 evaluations, then the recorded ones replayed: the same search,
// bit for bit, as one that was never stopped; a larger budget continues it.
TEST(TuneSearch, AStoppedSearchResumesToTheSameResult) {
  const auto p = problem();
  const tune::Evaluator ev(p, 2);
  const tune::TuneResult whole = tune::run_tune(ev, {});
  std::atomic<bool> stop{false};
  tune::TuneOptions first;
  first.stop = &stop;
  first.on_evaluation = [&](std::uint64_t i, const tune::Evaluation&, bool) {
    if (i == 12) stop = true;
  };
  const tune::TuneResult part = tune::run_tune(ev, first);
  EXPECT_TRUE(part.interrupted);
  ASSERT_EQ(part.history.size(), 13u);
  tune::TuneOptions again;
  again.replay = part.history;
  std::uint64_t replayed = 0;
  again.on_evaluation = [&](std::uint64_t, const tune::Evaluation&, bool r) { replayed += r; };
  const tune::TuneResult resumed = tune::run_tune(ev, again);
  EXPECT_EQ(replayed, 13u);
  EXPECT_TRUE(bitwise_equal(resumed.history, whole.history));
  EXPECT_EQ(resumed.best, whole.best);

  tune::TuneOptions longer;
  longer.budget = 48;
  longer.replay = whole.history;
  const tune::TuneResult extended = tune::run_tune(ev, longer);
  tune::TuneOptions fresh48;
  fresh48.budget = 48;
  EXPECT_TRUE(bitwise_equal(extended.history, tune::run_tune(ev, fresh48).history));

  tune::TuneOptions wrong;
  wrong.replay = part.history;
  wrong.replay[5].x[0] *= 1.0000001;
  EXPECT_THROW(tune::run_tune(ev, wrong), std::invalid_argument);
}

TEST(TuneSearch, EveryAlgorithmRunsAndNsga2GivesANonDominatedFront) {
  for (const char* algo : {"cmaes", "sade"}) {
    YAML::Node t = tree();
    t["tune"]["algorithm"] = algo;
    const auto p = tune::tune_problem_from_yaml(t, "t.yaml");
    const tune::TuneResult r = tune::run_tune(tune::Evaluator(p, 2), {});
    EXPECT_EQ(r.history.size(), 32u) << algo;
    EXPECT_LE(r.history[r.best].cost(), r.history.front().cost()) << algo;
  }
  YAML::Node t = tree();
  t["tune"]["algorithm"] = "nsga2";
  t["tune"]["objectives"] = YAML::Load("[p95(max_abs_error), mean(max_abs_torque)]");
  const auto p = tune::tune_problem_from_yaml(t, "t.yaml");
  const tune::TuneResult r = tune::run_tune(tune::Evaluator(p, 2), {});
  ASSERT_GE(r.pareto.size(), 2u);
  const auto dominates = [](const tune::Evaluation& a, const tune::Evaluation& b) {
    bool strictly = false;
    for (std::size_t i = 0; i < a.objectives.size(); ++i) {
      if (a.objectives[i] > b.objectives[i]) return false;
      strictly = strictly || a.objectives[i] < b.objectives[i];
    }
    return strictly;
  };
  for (const std::size_t i : r.pareto) {
    EXPECT_TRUE(r.history[i].feasible);
    for (const auto& other : r.history) {
      if (other.feasible) {
        EXPECT_FALSE(dominates(other, r.history[i])) << "front point " << i << " is dominated";
      }
    }
  }
  // Sorted by the first objective: the trade-off runs from accurate to gentle.
  for (std::size_t k = 1; k < r.pareto.size(); ++k)
    EXPECT_LT(r.history[r.pareto[k - 1]].objectives[0], r.history[r.pareto[k]].objectives[0]);
}

TEST(TuneOutput, HistoryReadsBackExactly) {
  const auto p = problem();
  const tune::TuneResult r = tune::run_tune(tune::Evaluator(p, 2), {});
  const fs::path dir = fs::temp_directory_path() / ("biped-tune-history-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::string text = tune::history_header(p.spec), chain = tune::history_chain_start(p.spec);
  double best = std::nan("");
  for (std::size_t i = 0; i < r.history.size(); ++i) {
    if (r.history[i].feasible && !(best <= r.history[i].cost())) best = r.history[i].cost();
    text += tune::history_row(i, r.history[i], best, chain);
  }
  std::ofstream(dir / "h.csv") << text << "31,1,2";  // a row cut by a hard stop: dropped
  const tune::History h = tune::read_history(dir / "h.csv", p.spec, 32);
  EXPECT_TRUE(bitwise_equal(h.rows, r.history));
  EXPECT_EQ(h.complete_bytes, text.size());
  EXPECT_EQ(h.chain, chain);
  const auto refused = [&](const std::string& content, std::uint64_t max_rows = 32) -> std::string {
    std::ofstream(dir / "bad.csv", std::ios::trunc) << content;
    try {
      tune::read_history(dir / "bad.csv", p.spec, max_rows);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "accepted";
  };
  EXPECT_NE(refused(text, 31).find("bad.csv:33: more rows than the 31 evaluations"), std::string::npos);
  // Any edit breaks the check chain at the edited row: the cost of the last row, an early row's gains.
  const std::size_t last = text.rfind('\n', text.size() - 2) + 1;
  std::string edited = text;
  edited.replace(edited.find(',', edited.find(',', last) + 1) + 1, 1, "9");
  EXPECT_NE(refused(edited).find("bad.csv:33: the row is not what biped tune wrote"), std::string::npos)
      << refused(edited);
  edited = text;
  const std::size_t row3 = edited.find("\n2,") + 1;
  edited.replace(edited.find(',', row3) + 1, 1, "7");
  EXPECT_NE(refused(edited).find("bad.csv:4: the row is not what biped tune wrote"), std::string::npos)
      << refused(edited);
  // Rows whose check is right (the documented chain) but whose fields are not biped's: each named.
  const auto one_row = [&](const std::string& fields) {
    const std::string check = campaign::sha256_hex(tune::history_chain_start(p.spec) + "\n" + fields).substr(0, 16);
    return tune::history_header(p.spec) + fields + "," + check + "\n";
  };
  const std::string good =
      text.substr(tune::history_header(p.spec).size(),
                  text.find('\n', tune::history_header(p.spec).size()) - tune::history_header(p.spec).size());
  EXPECT_EQ(refused(one_row(good.substr(0, good.rfind(',')))), "accepted");
  EXPECT_NE(refused(one_row("0,1,x,3,1,0,nan,")).find("bad.csv:2: not a finite number: 'x'"), std::string::npos);
  EXPECT_NE(refused(one_row("0,1000,500,0.5,0,-1,nan,")).find("violating_robots must be an integer in 0..4, got '-1'"),
            std::string::npos)
      << refused(one_row("0,1000,500,0.5,0,-1,nan,"));
  EXPECT_NE(refused(one_row("0,1000,500,0.5,1,0,0.25,")).find("best_cost is not the lowest"), std::string::npos);
  EXPECT_NE(refused(one_row("0,1000,500,0.5,1,2,0.5,")).find("feasible and violating_robots disagree"),
            std::string::npos);
  fs::create_directories(dir / "folder");
  for (const fs::path& not_a_file : {dir / "folder", fs::path("/dev/zero")}) {
    try {
      tune::read_history(not_a_file, p.spec, 32);
      ADD_FAILURE() << not_a_file;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("is not a regular file"), std::string::npos) << e.what();
    }
  }
  fs::remove_all(dir);
}

// The CLI end to end: tune, best.yaml rerun by `biped run` reproduces the cost
// from its samples.csv, --resume after a cut history gives the same files.
TEST(TuneCli, BestYamlReproducesTheBestCostAndResumeContinues) {
  const fs::path dir = fs::temp_directory_path() / ("biped-tune-cli-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "t.yaml") << kTune;
  const auto r = run_cli({"tune", (dir / "t.yaml").string(), "--out", (dir / "o").string(), "--threads", "2"});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("best.yaml reruns the best gains"), std::string::npos) << r.out;
  for (const char* f : {"history.csv", "best.yaml", "summary.json", "convergence.png", "resume.json"})
    EXPECT_TRUE(fs::exists(dir / "o" / f)) << f;
  const auto s = nlohmann::json::parse(slurp(dir / "o/summary.json"))["tune"];
  EXPECT_EQ(s["evaluations"], 32);
  EXPECT_EQ(s["status"], "complete");
  EXPECT_LT(s["best_cost"].get<double>(), s["initial_cost"].get<double>());

  const auto run = run_cli({"run", (dir / "o/best.yaml").string(), "--out", (dir / "best_run").string(), "--no-plots"});
  ASSERT_EQ(run.code, 0) << run.out << run.err;
  const campaign::SamplesTable t = campaign::read_samples_csv(dir / "best_run/samples.csv");
  ASSERT_EQ(t.rows.size(), 4u);
  std::vector<double> worst;
  for (const auto& row : t.rows) {
    const auto& m = row.controllers.front().metrics;
    worst.push_back(std::max({m[0], m[1], m[2], m[3]}));
  }
  std::sort(worst.begin(), worst.end());
  EXPECT_EQ(campaign::percentile(worst, 0.95), s["best_cost"].get<double>());

  // A hard stop after 13 evaluations (the 14th row half written), then --resume.
  const std::string full = slurp(dir / "o/history.csv");
  std::size_t cut = 0;
  for (int lines = 0; lines < 14; ++lines) cut = full.find('\n', cut) + 1;
  fs::create_directories(dir / "p");
  fs::copy_file(dir / "o/resume.json", dir / "p/resume.json");
  std::ofstream(dir / "p/history.csv") << full.substr(0, cut) << "13,12";
  const auto res = run_cli({"tune", "--resume", (dir / "p").string(), "--threads", "1"});
  ASSERT_EQ(res.code, 0) << res.out << res.err;
  EXPECT_NE(res.err.find("replaying 13 evaluations"), std::string::npos) << res.err;
  EXPECT_EQ(slurp(dir / "p/history.csv"), full);
  EXPECT_EQ(slurp(dir / "p/best.yaml"), slurp(dir / "o/best.yaml"));

  // Bad input: exit 2 naming the file or key; a tune file given to run points to tune.
  std::ofstream(dir / "bad.yaml") << std::string(kTune).replace(std::string(kTune).find("budget: 32"), 10, "budget: x");
  const auto bad = run_cli({"tune", (dir / "bad.yaml").string(), "--out", (dir / "b").string()});
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("tune.budget"), std::string::npos) << bad.err;
  const auto asrun = run_cli({"run", (dir / "t.yaml").string()});
  EXPECT_EQ(asrun.code, 2);
  EXPECT_NE(asrun.err.find("a tune file (it has tune:): run it with biped tune"), std::string::npos) << asrun.err;
  const auto missing = run_cli({"tune", "--resume", (dir / "nowhere").string()});
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.err.find("nowhere: no such folder"), std::string::npos) << missing.err;
  const auto small = run_cli({"tune", (dir / "t.yaml").string(), "--budget", "5", "--out", (dir / "s").string()});
  EXPECT_EQ(small.code, 2);
  EXPECT_NE(small.err.find("--budget: must be at least 2 x population = 16"), std::string::npos) << small.err;
  fs::remove_all(dir);
}

// The issue's check on the shipped file (Release only: 6 400 runs).
TEST(TuneCli, ShippedTuneSmcImprovesWithBudget200) {
  const fs::path dir = fs::temp_directory_path() / ("biped-tune-smc-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const auto r = run_cli({"tune", std::string(BIPED_SOURCE_DIR) + "/scenarios/tune_smc.yaml", "--budget", "200",
                          "--seed", "1", "--out", dir.string(), "--no-plots"});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const auto s = nlohmann::json::parse(slurp(dir / "summary.json"))["tune"];
  EXPECT_EQ(s["evaluations"], 192);  // 16 + 11 generations of 16: the last 8 would not make a generation
  EXPECT_LT(s["best_cost"].get<double>(), 0.5 * s["initial_cost"].get<double>());
  fs::remove_all(dir);
}
