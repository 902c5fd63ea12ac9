#pragma once
// Several starts for one gait design (`starts:` in a design file, docs/DESIGN.md
// §12): IPOPT finds a local optimum, and which one depends on the start. Start 0
// is design.start; start k = 1..count draws its torso angle and hip height
// uniformly within +- the spreads around design.start's (numerics::StreamRng of
// (seed, k): the same starts for the same seed). Each is fitted and solved as a
// single design; the best is the converged one of lowest cost (start 0 when none
// converged; a cost within kSameCostRel of the best so far keeps the earlier start).
// A drawn start the legs cannot follow is recorded, not solved.
#include <cstdint>
#include <string>
#include <vector>

#include "biped/design/hzd_design.hpp"

namespace biped {

inline constexpr double kSameCostRel = 1e-8;  // costs this close (relative) are one optimum (IPOPT's tol 1e-9)

struct DesignStarts {
  int count = 0;  // starts beside design.start (0: that one alone)
  std::uint64_t seed = 1;
  double torso_angle_spread_rad = 0.15;
  double hip_height_spread_m = 0.02;
  bool active() const { return count > 0; }
};

// The start gait of start k (0: spec.start itself).
PhaseGaitParams design_start(const DesignSpec& spec, const DesignStarts& starts, int k);

struct StartOutcome {
  PhaseGaitParams start;
  bool solved = false;  // false: the start was refused (problem says why), result is empty
  std::string problem;
  DesignResult result;
};

struct MultistartDesign {
  std::vector<StartOutcome> starts;  // 0..count
  std::size_t best = 0;
  const DesignResult& best_result() const { return starts.at(best).result; }
};

// on_start(k, outcome) after each start (progress lines).
template <typename OnStart>
MultistartDesign design_multistart(const DesignSpec& spec, const DesignStarts& starts, OnStart&& on_start);

// Start k solved (or refused) on its own.
StartOutcome design_one_start(const DesignSpec& spec, const DesignStarts& starts, int k);
// The best of the outcomes so far (the rule above).
std::size_t best_start(const std::vector<StartOutcome>& starts);

template <typename OnStart>
MultistartDesign design_multistart(const DesignSpec& spec, const DesignStarts& starts, OnStart&& on_start) {
  MultistartDesign m;
  for (int k = 0; k <= starts.count; ++k) {
    m.starts.push_back(design_one_start(spec, starts, k));
    on_start(k, m.starts.back());
  }
  m.best = best_start(m.starts);
  return m;
}

}  // namespace biped
