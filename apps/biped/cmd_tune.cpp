// `biped tune FILE [--out DIR] [--budget N] [--seed S] [--threads K] [--algorithm A] [--objective O]... [--no-plots]`
// and `biped tune --resume DIR [--budget N]`: gain tuning over uncertain robots
// (docs/TUNING.md). The file and the folder are checked before the first
// evaluation (exit 2 / 3 naming them); every evaluation is appended to
// DIR/history.csv as it finishes; at the end, or at a graceful stop on
// SIGINT/SIGTERM, best.yaml, pareto.csv, the figures and summary.json (last)
// are written. --resume replays history.csv (its evaluations are not rerun)
// and goes on to the budget, which --budget may raise.
#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <iostream>

#include "biped/campaign/campaign.hpp"
#include "biped/io/output.hpp"
#include "biped/tune/tune_output.hpp"
#include "biped/io/output_folder.hpp"
#include "commands.hpp"
#include "stop_signals.hpp"

namespace biped::cli {

namespace {
namespace fs = std::filesystem;

struct TuneOpts {
  std::string file, out, budget, seed, threads, resume;
  tune::TuneOverrides overrides;  // --algorithm, --objective
  bool plots = true;
};

void progress(std::uint64_t i, std::uint64_t budget, double best, double rate, bool tty, int& last_decile) {
  const double frac = budget ? static_cast<double>(i) / static_cast<double>(budget) : 1.0;
  const std::string best_text = std::isfinite(best) ? fmt::format("{:.4g}", best) : "none feasible";
  if (tty) {
    const int w = 30, fill = static_cast<int>(frac * w);
    std::fprintf(stderr, "\r[%s%s] %llu/%llu  best %s  %.1f evaluations/s   ", std::string(fill, '#').c_str(),
                 std::string(w - fill, '-').c_str(), static_cast<unsigned long long>(i),
                 static_cast<unsigned long long>(budget), best_text.c_str(), rate);
    std::fflush(stderr);
    return;
  }
  const int decile = static_cast<int>(frac * 10);
  if (decile > last_decile) {
    last_decile = decile;
    std::fprintf(stderr, "biped tune: %llu/%llu evaluations, best %s\n", static_cast<unsigned long long>(i),
                 static_cast<unsigned long long>(budget), best_text.c_str());
  }
}

std::string value_text(double v) { return fmt::format("{:.6g}", v); }

void print_result(const tune::TuneProblem& p, const tune::TuneResult& r, const fs::path& dir) {
  const tune::TuneSpec& s = p.spec;
  const tune::Evaluation &first = r.history.front(), &best = r.history[r.best];
  std::cout << fmt::format("{} tuned by {} over {} robots: {} evaluations, {} generations of {}\n\n", s.controller,
                           tune::to_string(s.algorithm), s.robots, r.history.size(), r.generations, r.population);
  std::cout << fmt::format("{:<24} {:>14} {:>14}\n", "", "file", "best");
  for (std::size_t i = 0; i < s.parameters.size(); ++i)
    std::cout << fmt::format("{:<24} {:>14} {:>14}\n", s.parameters[i].key, value_text(first.x[i]),
                             value_text(best.x[i]));
  for (std::size_t i = 0; i < s.objectives.size(); ++i)
    std::cout << fmt::format("{:<24} {:>14} {:>14}\n", s.objectives[i].text(),
                             first.feasible ? value_text(first.objectives[i]) : "infeasible",
                             best.feasible ? value_text(best.objectives[i]) : "infeasible");
  if (!first.feasible) std::cout << "the file's gains are infeasible: " << first.why << "\n";
  if (!best.feasible) {
    std::cout << "\nno candidate was feasible (every robot completed, the constraints held); the last: "
              << r.history.back().why << "\n";
    return;
  }
  if (s.objectives.size() > 1)
    std::cout << fmt::format("\n{} non-dominated candidates in {}\n", r.pareto.size(), tune::kParetoFile);
  std::cout << fmt::format("\nbest.yaml reruns the best gains on the same robots: biped run {}\n",
                           io::display_path(dir / tune::kBestFile));
}

// replay: the rows of history.csv (a resumed run appends after them); `file` is the tune file as first given.
int run_tune_into(const tune::TuneProblem& p, const std::string& file, const TuneOpts& o, const fs::path& dir,
                  tune::History replay, const std::string& sha, std::uint64_t budget, std::uint64_t seed) {
  const unsigned threads = thread_count(o.threads);
  const tune::Evaluator ev(p, threads);
  const tune::TuneSpec& s = p.spec;
  tune::TuneOptions opt;
  opt.budget = budget;
  opt.seed = seed;
  opt.seed_given = true;
  opt.replay = std::move(replay.rows);

  const std::uint64_t done_before = opt.replay.size();
  campaign::FileAppender history(dir / tune::kHistoryFile, replay.complete_bytes);
  if (replay.complete_bytes == 0) history.append(tune::history_header(s));
  std::string chain = done_before ? replay.chain : tune::history_chain_start(s);
  double best = std::nan("");
  const bool tty = ::isatty(2) != 0;
  int last_decile = -1;
  const auto t0 = std::chrono::steady_clock::now();
  const std::uint64_t total = tune::planned_evaluations(budget, tune::population_of(s));
  opt.on_evaluation = [&](std::uint64_t i, const tune::Evaluation& e, bool replayed) {
    if (e.feasible && !(best <= e.cost())) best = e.cost();
    if (!replayed) {
      history.append(tune::history_row(i, e, best, chain));
      history.flush();
    }
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double rate = el > 0 && i + 1 > done_before ? static_cast<double>(i + 1 - done_before) / el : 0.0;
    if (!StopOnSignals::stopping()) progress(i + 1, total, best, rate, tty, last_decile);
  };
  const StopOnSignals signals("\nbiped tune: stopping after the evaluation in progress (again to exit at once)\n");
  opt.stop = &StopOnSignals::token();
  std::cerr << fmt::format("biped tune: {} ({} parameters) by {} on {} robots of {}, {} evaluations, {} threads{}\n",
                           s.controller, s.parameters.size(), tune::to_string(s.algorithm), s.robots,
                           io::display_path(file), total, threads,
                           done_before ? fmt::format(", replaying {} evaluations", done_before) : "");
  const tune::TuneResult r = tune::run_tune(ev, opt);
  if (tty) std::fprintf(stderr, "\n");
  history.close();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  tune::TuneMeta meta;
  meta.file = file;
  meta.file_sha256 = sha;
  meta.threads = threads;
  meta.wall_time_s = wall;
  if (!r.history.empty() && r.history[r.best].feasible)
    io::write_file_atomic(dir / tune::kBestFile, tune::best_yaml_text(p, ev, r.history[r.best].x));
  if (s.objectives.size() > 1) io::write_file_atomic(dir / tune::kParetoFile, tune::pareto_csv(s, r));
  bool figures_ok = true;
  if (o.plots && !r.history.empty()) {
    try {
      tune::render_tune_figures(dir, s, r);
    } catch (const io::OutputError&) {
      throw;
    } catch (const std::runtime_error& e) {
      std::cerr << "biped tune: warning: " << e.what() << "\n";
      figures_ok = false;
    }
  }
  io::write_file_atomic(dir / tune::kSummaryFile, io::json_text(tune::summary_json(p, r, meta)) + "\n");
  if (const int code = signals.exit_code()) {
    std::cerr << fmt::format(
        "biped tune: {} after {} of {} evaluations; wrote {}/history.csv and summary.json; continue "
        "with: biped tune --resume {}\n",
        code == kExitTerminated ? "terminated" : "interrupted", r.history.size(), total, io::display_path(dir),
        io::display_path(dir));
    return code;
  }
  if (r.history.empty()) return kExitRunFailed;
  print_result(p, r, dir);
  std::cout << fmt::format(
      "wrote {}/: history.csv, summary.json{}{} ({:.1f} s, {:.1f} evaluations/s)\n", io::display_path(dir),
      r.history[r.best].feasible ? ", best.yaml" : "", s.objectives.size() > 1 ? ", pareto.csv" : "", wall,
      wall > 0 && r.history.size() > done_before ? static_cast<double>(r.history.size() - done_before) / wall : 0.0);
  return r.history[r.best].feasible && figures_ok ? kExitOk : kExitRunFailed;
}

// A path's bytes as hex: JSON strings are UTF-8, a file name need not be.
std::string hex(const std::string& bytes) {
  std::string out;
  for (const unsigned char ch : bytes) out += fmt::format("{:02x}", ch);
  return out;
}
std::string unhex(const std::string& text, const std::string& where) {
  if (text.size() % 2 != 0 || text.find_first_not_of("0123456789abcdef") != std::string::npos)
    throw std::invalid_argument(where + ": path_hex: not lower-case hex digits");
  std::string out;
  for (std::size_t i = 0; i < text.size(); i += 2) out += static_cast<char>(std::stoi(text.substr(i, 2), nullptr, 16));
  return out;
}

// `file` as the user gave it, `path` the file it names (what --resume opens).
void write_resume(const fs::path& dir, const std::string& file, const std::string& path, const std::string& sha,
                  std::uint64_t budget, std::uint64_t seed, const tune::TuneOverrides& ov) {
  nlohmann::ordered_json j;
  j["format"] = "biped tune resume 1";
  j["file"] = file;
  j["path"] = fs::canonical(path).string();           // for a reader (bytes that are not UTF-8 shown as U+FFFD)
  j["path_hex"] = hex(fs::canonical(path).string());  // what --resume opens
  j["sha256"] = sha;
  j["budget"] = budget;
  j["seed"] = seed;
  j["algorithm"] = ov.algorithm;
  j["objectives"] = ov.objectives;
  if (!ov.sets.empty()) j["sets"] = ov.sets;  // --set: a resume applies them again
  io::write_file_atomic(dir / tune::kResumeFile, io::json_text(j) + "\n");
}

// The outputs of an earlier tuning run in the folder go first, so a new run
// never leaves another's files beside its own (other files are left alone).
void clear_tune_outputs(const fs::path& dir) {
  for (const auto& f : tune::tune_output_files()) {
    std::error_code ec;
    fs::remove(dir / f, ec);
    if (ec) throw io::OutputError(dir / f, "cannot remove the earlier run's file", ec.value());
  }
}

// The budget of this session: --budget, else `recorded` (the file's, or resume.json's), checked against the search.
std::uint64_t session_budget(const tune::TuneProblem& p, const std::string& option, std::uint64_t recorded) {
  const std::uint64_t budget = option.empty() ? recorded : parse_count("--budget", option, 1, 10000000);
  if (const std::string why = tune::budget_problem(p.spec, budget, option.empty() ? "the recorded budget" : "--budget");
      !why.empty())
    throw std::invalid_argument(why);
  return budget;
}

// Everything is checked (the file, the search's preconditions, every robot, the
// budget, the folder's owner) before the folder is touched.
int tune_file(const TuneOpts& o) {
  if (o.file.empty()) throw std::invalid_argument("tune: a tune FILE is required (or --resume DIR)");
  const std::string sha = campaign::file_sha256(o.file);
  const tune::TuneProblem p = tune::load_tune_file(o.file, o.overrides);  // ScenarioError: exit 2
  const std::uint64_t budget = session_budget(p, o.budget, p.spec.budget);
  const std::uint64_t seed = o.seed.empty() ? p.spec.seed : parse_count("--seed", o.seed, 0, UINT64_MAX);
  (void)thread_count(o.threads);  // a bad value fails now
  const fs::path dir = o.out.empty() ? fs::path("out") / (p.campaign.base.name + "_tune") : fs::path(o.out);
  io::claim_output_dir(dir, io::FolderKind::Tune,
                       "biped tune");  // an unfinished tuning or another command's folder: exit 2
  clear_tune_outputs(dir);
  write_resume(dir, o.file, o.file, sha, budget, seed, o.overrides);
  return run_tune_into(p, o.file, o, dir, {}, sha, budget, seed);
}

int resume_tune(const TuneOpts& o) {
  for (const auto& [opt, v] : {std::pair{"--seed", o.seed}, {"--out", o.out}})
    if (!v.empty())
      throw std::invalid_argument(fmt::format("--resume: {} cannot be given: it comes from {}", opt,
                                              io::display_path(fs::path(o.resume) / tune::kResumeFile)));
  const fs::path dir(o.resume);
  const std::string rfile = io::display_path(dir / tune::kResumeFile);
  io::require_folder_kind(dir, io::FolderKind::Tune, "biped tune --resume", "--resume " + io::display_path(dir));
  if (!fs::exists(dir / tune::kResumeFile))
    throw std::invalid_argument(fmt::format("--resume {}: no {} there: not a folder written by biped tune",
                                            io::display_path(dir), tune::kResumeFile));
  const auto rec = campaign::read_json_file(dir / tune::kResumeFile);
  TuneOpts run = o;
  run.file = o.file.empty() ? unhex(campaign::json_string(rec, "path_hex", rfile), rfile) : o.file;
  const std::string want = campaign::json_string(rec, "sha256", rfile), sha = campaign::file_sha256(run.file);
  if (sha != want)
    throw std::invalid_argument(fmt::format("{}: changed since the tuning in {} started (sha256 {} then, {} now)",
                                            io::display_path(run.file), io::display_path(dir), want, sha));
  if (!o.overrides.empty())
    throw std::invalid_argument("--resume: --algorithm, --objective and --set cannot be given: they come from " +
                                rfile);
  run.overrides.algorithm = campaign::json_string(rec, "algorithm", rfile);
  if (!rec.contains("objectives") || !rec["objectives"].is_array())
    throw std::invalid_argument(rfile + ": objectives: missing or not a list");
  for (const auto& obj : rec["objectives"]) {
    if (!obj.is_string()) throw std::invalid_argument(rfile + ": objectives: not a list of strings");
    run.overrides.objectives.push_back(obj.get<std::string>());
  }
  run.overrides.sets = campaign::json_strings(rec, "sets", rfile);
  tune::TuneProblem p = tune::load_tune_file(run.file, run.overrides);
  const std::string file =
      campaign::json_string(rec, "file", rfile);  // as first given: best.yaml and summary.json name it
  p.source = io::display_path(file);
  const std::uint64_t seed = campaign::json_u64(rec, "seed", rfile);
  const std::uint64_t recorded = campaign::json_u64(rec, "budget", rfile);
  const std::uint64_t budget = session_budget(p, o.budget, recorded);
  (void)thread_count(o.threads);
  const std::uint64_t population = tune::population_of(p.spec);
  // The history may hold the evaluations of an earlier, larger --budget: every one of them is read.
  const std::uint64_t most = std::max(tune::planned_evaluations(budget, population),
                                      tune::planned_evaluations(std::max(budget, recorded), population));
  tune::History replay;
  if (fs::exists(fs::symlink_status(dir / tune::kHistoryFile)))
    replay = tune::read_history(dir / tune::kHistoryFile, p.spec, most);
  if (replay.rows.size() > tune::planned_evaluations(budget, population))
    throw std::invalid_argument(
        fmt::format("--budget {}: {} holds {} evaluations already, more than this budget buys ({}): give a budget of "
                    "at least {}, or "
                    "none to go on to the recorded {}",
                    budget, io::display_path(dir / tune::kHistoryFile), replay.rows.size(),
                    tune::planned_evaluations(budget, population), replay.rows.size(), recorded));
  io::prepare_output_dir(dir);
  write_resume(dir, file, run.file, sha, budget, seed, run.overrides);
  return run_tune_into(p, file, run, dir, std::move(replay), sha, budget, seed);
}

}  // namespace

Command register_tune(CLI::App& root) {
  auto* app = root.add_subcommand("tune", "Tune a controller's gains over uncertain robots (docs/TUNING.md)");
  auto o = std::make_shared<TuneOpts>();
  app->add_option("file", o->file, "tune YAML file (a campaign file + a tune: section)");
  app->add_option("--out", o->out, "output directory (default out/<name>_tune)");
  app->add_option("--budget", o->budget, "evaluations, the file's gains included (default tune.budget)");
  app->add_option("--seed", o->seed,
                  "the optimiser's seed, 0..2^64-1 (default tune.seed; the robots keep campaign.seed)");
  app->add_option("--threads", o->threads, "worker threads per evaluation, 1..256 (default: hardware threads)");
  app->add_option("--set", o->overrides.sets,
                  "override path=value in the file, as for `biped mc --set` (repeatable; recorded in summary.json "
                  "and resume.json)");
  app->add_option("--algorithm", o->overrides.algorithm, "replaces tune.algorithm: pso, cmaes, sade or nsga2");
  app->add_option("--objective", o->overrides.objectives,
                  "replaces tune.objectives (repeatable, in order), e.g. --objective 'p95(max_abs_error)' "
                  "--objective 'p95(chattering)' --algorithm nsga2")
      ->allow_extra_args(false);
  app->add_option("--resume", o->resume, "continue the stopped tuning in DIR (replays its history.csv)");
  app->add_flag("!--no-plots", o->plots, "skip the figures");
  return {app, [o]() { return o->resume.empty() ? tune_file(*o) : resume_tune(*o); }};
}

}  // namespace biped::cli
