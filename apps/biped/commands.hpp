#pragma once
// Each subcommand of the `biped` CLI lives in its own cmd_*.cpp and registers
// itself here. The CLI holds no physics: it parses, calls the library, prints.
#include <CLI/CLI.hpp>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace biped {
struct WalkScenario;
}

namespace biped::cli {

// Exit codes (README, docs/OUTPUTS.md):
//   0 ok; 1 a run failed (numerical event, fall, contact lost, a figure not drawn);
//   2 bad input (a scenario, an option or an input file, named in the message);
//   3 an output could not be written (the path and the cause are named: no
//     permission, a full disk, a file where a folder is expected; stdout closed);
//   130 / 143 interrupted by SIGINT / SIGTERM (what was finished is written).
inline constexpr int kExitOk = 0;
inline constexpr int kExitRunFailed = 1;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitOutputError = 3;
inline constexpr int kExitInterrupted = 130;  // 128 + SIGINT
inline constexpr int kExitTerminated = 143;   // 128 + SIGTERM

// A subcommand: registers its options on `app` and sets `action`, run when the
// subcommand was chosen; the action returns the process exit code.
struct Command {
  CLI::App* app = nullptr;
  std::function<int()> action;
};

Command register_model(CLI::App& root);
Command register_gait(CLI::App& root);
Command register_reproduce(CLI::App& root);
Command register_run(CLI::App& root);
Command register_validate(CLI::App& root);
Command register_plot(CLI::App& root);
Command register_walk(CLI::App& root);
Command register_gait_analysis(CLI::App& root);
Command register_animate(CLI::App& root);
Command register_mc(CLI::App&);
Command register_mc_merge(CLI::App&);
Command register_schema(CLI::App&);
Command register_compare(CLI::App&);
Command register_tune(CLI::App&);
Command register_view(CLI::App&);
Command register_design(CLI::App&);

// Draw RUN_DIR/figures/ (io/figures). print_list: list the files written on
// stdout (else one line on stderr). Without gnuplot: a warning, and true. When
// gnuplot fails: why on stderr, and false (exit 1). io::OutputError (the folder
// cannot be written) is thrown (exit 3).
bool render_figures_cli(const std::filesystem::path& dir, bool print_list);

// `biped --version`: the fields of io::build_info(), one per line.
int print_version();

// The paper's experiment; also what `biped` with no arguments runs.
int run_reproduce(const std::string& mode, const std::string& out_dir, bool json, bool plots);

// `biped walk` (and `biped run` on a walking scenario): an unset optional is
// the file's value; out empty: nothing written (out_by_name: out/<name>).
struct WalkArgs {
  std::string file, out, kind;
  std::vector<std::string> overrides;  // --set path=value
  bool out_by_name = false, quiet = false, plots = true;
  std::optional<int> steps;
  std::optional<double> blend, compare;
};
int walk_file(const WalkArgs& a);
// Walks every controller of sc (one after the other, each on the same robot),
// prints each walk's table and summary line and, with `write`, its files into
// dir (several controllers: dir/<name>/ each). True when every walk completed.
bool walk_each_controller(const WalkScenario& sc, const std::filesystem::path& dir, bool write, bool quiet,
                          bool plots = true);

// `biped mc FILE --out OUT` with the file's runs and seed (and `biped run` on a
// campaign file); out empty: out/<name>_mc.
int run_campaign_file(const std::string& file, const std::string& out, bool plots);

// Parse "a,b,c,d,e" style vectors; throws CLI::ValidationError naming the option.
std::vector<double> parse_doubles(const std::string& option, const std::string& text, std::size_t expected);
// A non-negative integer option: plain digits only (no sign, no spaces), in lo..hi;
// throws std::invalid_argument naming the option (CLI11's range messages are unreadable).
std::uint64_t parse_count(const std::string& option, const std::string& text, std::uint64_t lo, std::uint64_t hi);
// --threads: 1..kMaxThreads; empty: the hardware's threads.
inline constexpr std::uint64_t kMaxThreads = 256;
unsigned thread_count(const std::string& text);

}  // namespace biped::cli
