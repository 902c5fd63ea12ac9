#pragma once
// Files of a walking run: run.csv (every recorded sample, world coordinates),
// steps.csv (one row per step), summary.json; written atomically
// (io::write_file_atomic). Columns: docs/WALKING.md.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "biped/scenario/walk_scenario.hpp"

namespace biped {

// With double_support (a gait with a double-support fraction) the tables gain
// their double-support columns (docs/OUTPUTS.md); without, they are as before.
std::string walk_rows_csv(const WalkResult& r, bool double_support = false);
std::string walk_steps_csv(const WalkResult& r, bool double_support = false);
// The walk's gait has a double-support phase (gait.double_support_fraction > 0).
bool walk_has_double_support(const WalkScenario& sc);
// summary.json's "double_support": the time fraction, both feet's contact, the transitions.
nlohmann::ordered_json walk_double_support_json(const WalkScenario& sc, const WalkResult& r);
// The stance-contact verdict: extremes, first violation {step, t_s, tau, which,
// value}, the steps with a violation, and one entry per step.
nlohmann::ordered_json walk_contact_json(const WalkResult& r, double mu);
// One line for the terminal: "valid in every step (...)" or "VIOLATED in k of n step(s), first at ...".
std::string walk_contact_verdict(const WalkResult& r, double mu);
// The tracking over the last n completed steps (fewer when the walk has fewer):
// count, first_step, last_step, per joint the max |e| over them, the RMS error
// over their time, and (with an observer) the lowest and the mean of the
// per-step corr(Upsilon_hat, Upsilon). summary.json's "last_steps", n = kLastSteps.
inline constexpr std::size_t kLastSteps = 10;
nlohmann::ordered_json last_steps_json(const std::vector<StepStats>& steps, std::size_t n, bool has_observer);
// One line for the terminal: max |e| and RMS e per joint over the walk and
// over the last kLastSteps steps, with the lowest per-step corr there.
std::string walk_tracking_line(const WalkResult& r, bool has_observer);
nlohmann::ordered_json walk_summary_json(const WalkScenario& sc, const WalkResult& r);
// Before/after figure of the stance contact of two recorded walks of the same
// scenario (e.g. the paper's approach and the post-impact blend): per-step min
// F_y and max |F_x|/F_y over the whole walk, and F_x, F_y and u1..u4 around the
// touchdown that starts the first run's worst step. Writes DIR/contact_*.dat,
// DIR/contact_before_after.gp and runs gnuplot; returns the PNG. Throws
// std::runtime_error when gnuplot is missing or fails (the script is kept).
struct ContactFigureText {
  std::string title, before, after;
};
std::filesystem::path write_walk_contact_figure(const std::filesystem::path& dir, const WalkResult& before,
                                                const WalkResult& after, const ContactFigureText& text, double mu);
// The files of write_walk_contact_figure(), relative to its folder.
std::vector<std::string> walk_contact_figure_files();
// DIR/run.csv, steps.csv, summary.json (last: a folder with a summary.json
// holds a complete walk) and scenario.resolved.yaml. Removes the files of a
// previous run in DIR that it does not rewrite (io::start_outputs).
std::vector<std::filesystem::path> write_walk_results(const std::filesystem::path& dir, const WalkScenario& sc,
                                                      const WalkResult& r);

}  // namespace biped
