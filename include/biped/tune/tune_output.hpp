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

std::string history_header(const TuneSpec& s);
std::string history_row(std::uint64_t index, const Evaluation& e, double best_so_far);
// The rows of a history.csv written for spec s, in order. A last line without
// its newline (a hard stop while writing it) is dropped. Throws
// std::invalid_argument naming the file and line for anything else wrong.
// complete_bytes: where the complete rows end (a resumed run appends there).
std::vector<Evaluation> read_history(const std::filesystem::path& path, const TuneSpec& s,
                                     std::uint64_t* complete_bytes = nullptr);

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
