#pragma once
// The Poincaré (return) map of walking at impact and its fixed point.
//
// Section: the post-impact state after relabelling, the old stance foot on the
// ground. Coordinates z = (q1..q4, dq0..dq4) (9 numbers); q0 is fixed by the
// section (swing-foot height 0 for the true robot's kinematics). P(z) runs one
// step of the closed loop from the lifted state to the next impact and returns
// the next z.
//
// The map of an adaptive controller depends on its state too; here each
// evaluation starts the controller from its initial state (integral, WNN
// weights, E-hat zero) and the plant's time at 0, so P is autonomous. For a
// time-varying plant (torso mass, disturbance) the analysis is therefore of
// the "frozen phase" map, an approximation (documented in docs/WALKING.md).
#include <optional>

#include "biped/walk/walk.hpp"

namespace biped {

using Vec9 = Eigen::Matrix<double, 9, 1>;
using Mat9 = Eigen::Matrix<double, 9, 9>;

struct ReturnMap {
  const WalkSetup* setup = nullptr;
  WalkOptions options{};  // max_steps and record are overridden
  // Lift z to a full state on the section; false if the foot cannot reach the ground.
  bool lift(const Vec9& z, Vec5& q, Vec5& dq) const;
  static Vec9 project(const Vec5& q, const Vec5& dq);
  // One step; nullopt when the step fails (fall, invalid impact...).
  std::optional<Vec9> operator()(const Vec9& z, StepStats* stats = nullptr) const;
};

struct FixedPointResult {
  bool converged = false;
  int iterations = 0;
  double residual = 0.0;  // |P(z*) - z*|
  Vec9 z = Vec9::Zero();
  Mat9 jacobian = Mat9::Zero();  // dP/dz at z*
  Eigen::Matrix<std::complex<double>, 9, 1> eigenvalues;
  double spectral_radius = 0.0;
  StepStats step;  // the periodic step
  std::string message;
  bool stable() const { return converged && spectral_radius < 1.0; }
};

// Newton on P(z) - z from z0 with a central finite-difference Jacobian.
FixedPointResult find_fixed_point(const ReturnMap& map, const Vec9& z0, int max_iter = 12, double tol = 1e-9,
                                  double fd_step = 1e-6);

}  // namespace biped
