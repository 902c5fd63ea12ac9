#pragma once
// The files of a tuning folder (docs/TUNING.md):
//   history.csv   every evaluation in order: parameters, objectives, feasible,
//                 violating robots, best cost so far (%.17g: reads back exactly);
//                 streamed, so a stopped run keeps what it did (--resume reads it)
//   best.yaml     the file with the best gains and without tune:, a campaign of
//                 the tuned controller on the same robots: `biped run best.yaml`
//                 (or `biped mc`) reruns every robot of the best cost
//   summary.json  initial_cost, best_cost, evaluations, wall time, algorithm,
//                 seed, the best and initial parameters and objectives
//   convergence.png, pareto.csv and pareto.png (several objectives)
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "biped/tune/optimise.hpp"

namespace biped::tune {

inline constexpr const char* kHistoryFile = "history.csv";
inline constexpr const char* kBestFile = "best.yaml";
inline constexpr const char* kSummaryFile = "summary.json";
inline constexpr const char* kParetoFile = "pareto.csv";
inline constexpr const char* kResumeFile = "resume.json";

// history.csv's header; with_check: its last column, `check`, chains every row
// to those before it (the first 16 hex digits of SHA-256 of the previous row's
// check and this row's other fields; the header's hash before the first row),
// so --resume finds any row edited since it was written. pareto.csv has no check.
std::string history_header(const TuneSpec& s, bool with_check = true);
// The check chain's start for spec s (what the first row's check follows).
std::string history_chain_start(const TuneSpec& s);
// One row; `chain` is the previous row's check, replaced by this row's.
std::string history_row(std::uint64_t index, const Evaluation& e, double best_so_far, std::string& chain);

struct History {
  std::vector<Evaluation> rows;      // in order
  std::uint64_t complete_bytes = 0;  // where the complete rows end (a resumed run appends there)
  std::string chain;                 // the last row's check (the chain's start when there is none)
};
// The rows of a history.csv written for spec s, in order: a regular file, lines
// of bounded length, at most max_rows rows, every check matching. A last line
// without its newline (a hard stop while writing it) is dropped. Throws
// std::invalid_argument naming the file and line for anything else wrong.
History read_history(const std::filesystem::path& path, const TuneSpec& s, std::uint64_t max_rows);

// best.yaml's text: the problem's tree with x set on the tuned controller and
// campaign.runs = robots (a comment on top says what it reproduces).
std::string best_yaml_text(const TuneProblem& p, const Evaluator& ev, const std::vector<double>& x);

struct TuneMeta {
  std::string file, file_sha256;
  unsigned threads = 1;
  double wall_time_s = 0.0;
};
nlohmann::ordered_json summary_json(const TuneProblem& p, const TuneResult& r, const TuneMeta& m);
std::string pareto_csv(const TuneSpec& s, const TuneResult& r);

// convergence.png (and pareto.png for two or more objectives); the files written.
std::vector<std::filesystem::path> render_tune_figures(const std::filesystem::path& dir, const TuneSpec& s,
                                                       const TuneResult& r);
// Every file a tuning run writes (what a new run clears first).
std::vector<std::string> tune_output_files();

}  // namespace biped::tune
