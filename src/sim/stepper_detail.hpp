#pragma once
// Shared by the stepper's files (closed_loop.cpp, stepper_sampled.cpp); not installed.
#include "biped/numerics/types.hpp"

namespace biped::stepper_detail {

// theta = S q with S's structure (docs/MODEL.md §3): theta1 = q0, theta2 = theta1 - q1,
// theta3 = theta2 - q2, theta4 = q3 - theta3, theta5 = theta4 - q4.
inline Vec5 absolute_of(const Vec5& q) {
  Vec5 th;
  th[0] = q[0];
  th[1] = q[0] - q[1];
  th[2] = th[1] - q[2];
  th[3] = q[3] - th[2];
  th[4] = th[3] - q[4];
  return th;
}

}  // namespace biped::stepper_detail
