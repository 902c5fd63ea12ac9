#pragma once
// The per-step comparison of the controllers of one walking file: every
// controller's tracking error per step (the worst joint's max |e| and RMS e,
// log scale) and, for the controllers with an observer, each joint's
// corr(Upsilon_hat, Upsilon) per step: the learning curve of learning while
// walking (docs/WALKING.md).
#include <filesystem>
#include <string>
#include <vector>

#include "biped/walk/walk.hpp"

namespace biped {

struct WalkCurve {
  std::string name;
  bool has_observer = false;
  const WalkResult* result = nullptr;
};

// The files of write_walk_steps_figure(), relative to its folder.
std::vector<std::string> walk_steps_figure_files();
// DIR/steps_by_controller.dat (one block per controller: step, worst-joint max
// |e|, worst-joint RMS e, corr1..4), .gp and .png. Throws std::runtime_error
// when gnuplot is missing or fails (the data and script are kept) and
// std::invalid_argument when no controller completed a step.
std::filesystem::path write_walk_steps_figure(const std::filesystem::path& dir, const std::vector<WalkCurve>& curves,
                                              const std::string& title);

}  // namespace biped
