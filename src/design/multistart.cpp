#include "biped/design/multistart.hpp"

#include <cmath>
#include <stdexcept>

#include "biped/numerics/random.hpp"

namespace biped {

PhaseGaitParams design_start(const DesignSpec& spec, const DesignStarts& starts, int k) {
  PhaseGaitParams p = spec.start;
  if (k == 0) return p;
  numerics::StreamRng rng(starts.seed, static_cast<std::uint64_t>(k));
  p.torso_angle_rad += rng.uniform(-starts.torso_angle_spread_rad, starts.torso_angle_spread_rad);
  p.hip_height_m += rng.uniform(-starts.hip_height_spread_m, starts.hip_height_spread_m);
  return p;
}

StartOutcome design_one_start(const DesignSpec& spec, const DesignStarts& starts, int k) {
  StartOutcome o;
  o.start = design_start(spec, starts, k);
  DesignSpec s = spec;
  s.start = o.start;
  try {
    o.result = design_gait(s);
    o.solved = true;
  } catch (const std::invalid_argument& e) {  // a drawn start the legs cannot follow
    o.problem = e.what();
  }
  return o;
}

std::size_t best_start(const std::vector<StartOutcome>& starts) {
  std::size_t best = 0;
  bool found = false;
  for (std::size_t k = 0; k < starts.size(); ++k) {
    const StartOutcome& o = starts[k];
    if (!o.solved || !o.result.converged) continue;
    // A tie within the solver's tolerance keeps the earlier start (the file's own first).
    const double incumbent = starts[best].result.summary.cost;
    if (!found || o.result.summary.cost < incumbent - kSameCostRel * std::abs(incumbent)) best = k;
    found = true;
  }
  return best;
}

}  // namespace biped
