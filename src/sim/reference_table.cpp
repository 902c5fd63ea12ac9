#include "biped/sim/reference_table.hpp"

namespace biped {

ReferenceTable::ReferenceTable(const ClockGait& gait, double dt_s, std::size_t steps, bool midpoints)
    : dt_(dt_s), steps_(steps), stride_(midpoints ? 2 : 1) {
  v_.reserve(stride_ * steps + 1);
  for (std::size_t n = 0; n <= steps; ++n) {
    // The same expressions as the stepper's times, so the table holds exactly
    // what evaluating the gait there gives.
    const double t = static_cast<double>(n) * dt_s;
    v_.push_back(gait.at(t));
    if (midpoints && n < steps) v_.push_back(gait.at(t + 0.5 * dt_s));
  }
}

}  // namespace biped
