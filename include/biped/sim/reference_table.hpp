#pragma once
// The clock reference of one run, evaluated once at every time the fixed-step
// closed loop asks for it: t_k = (k / 2) h for even k (the step starts) and
// (k / 2) h + h / 2 for odd k (the RK4 midpoints), k = 0 .. 2 * steps.
//
// A run needs it at exactly these times (RK4 stages 1, 2 = 3, and 4 = the next
// step's stage 1), so a table built once serves every controller of a scenario
// and every Monte Carlo sample with the same gait, nominal model and step,
// instead of the Jet inverse kinematics being redone twice per step per run.
// Sampled mode needs only the step starts (`midpoints = false`).
#include <cstddef>
#include <vector>

#include "biped/gait/clock_gait.hpp"

namespace biped {

class ReferenceTable {
 public:
  ReferenceTable(const ClockGait& gait, double dt_s, std::size_t steps, bool midpoints);

  // Step start n (t = n h), n = 0 .. steps.
  const GaitSample& start(std::size_t n) const { return v_[n * stride_]; }
  // RK4 midpoint of step n (t = n h + h / 2), n = 0 .. steps - 1; needs midpoints.
  const GaitSample& midpoint(std::size_t n) const { return v_[2 * n + 1]; }

  double dt_s() const { return dt_; }
  std::size_t steps() const { return steps_; }
  bool has_midpoints() const { return stride_ == 2; }
  // True when this table serves a run of `steps` steps of dt_s (and midpoints if needed).
  bool serves(double dt_s, std::size_t steps, bool midpoints) const {
    return dt_s == dt_ && steps <= steps_ && (!midpoints || has_midpoints());
  }

 private:
  double dt_ = 0.0;
  std::size_t steps_ = 0, stride_ = 1;
  std::vector<GaitSample> v_;
};

}  // namespace biped
