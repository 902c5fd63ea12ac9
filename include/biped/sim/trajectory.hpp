#pragma once
// What a closed-loop run records, one row per recorded sample. Allocated once
// (reserve) before the run; appending never reallocates during it.
#include <string>
#include <vector>

#include "biped/model/types.hpp"

namespace biped {

struct Sample {
  double t = 0.0;
  Vec5 q, dq;        // plant state (relative angles)
  Vec5 qd, dqd;      // reference
  Vec5 tau_q;        // applied joint-space torque, tau_q[0] == 0
  Vec4 s;            // sliding variable (0 for CTC)
  Vec4 upsilon_hat;  // observer estimate of Upsilon_1..4
  Vec5 upsilon;      // true Upsilon (all rows; rows 1..4 are what the observer estimates)
  Vec4 e_hat;        // compensator gain
  double wnn_weight_norm = 0.0;
  Vec2 grf;                // ground reaction on the stance foot (N): F_x, F_y
  Vec2 hip, swing_foot;    // positions of the true robot (m)
  unsigned saturated = 0;  // bit l set when u_{l+1} was clipped to its torque limit
};

struct Trajectory {
  std::vector<Sample> samples;
  void reserve(std::size_t n) { samples.reserve(n); }
  std::size_t size() const { return samples.size(); }
};

}  // namespace biped
