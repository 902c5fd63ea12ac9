#pragma once
// A reference indexed by the robot's own progress, for walking (docs/MODEL.md §8).
//
// A clock reference restarted every step does not walk for long with a free
// ankle: when the robot runs late, the clock still drives the legs to their
// landing posture and the robot falls. Here the reference is a function of the
// phase
//     tau = (x_hip + S/2) / S,
// x_hip the hip's horizontal position relative to the stance foot (a function
// of the configuration only), 0 at the start of a nominal step, 1 at its end.
// The shape is the clock gait's, re-parameterised by tau:
//     hip:        x_h = -S/2 + S tau,   y_h = hip height + b sin(pi tau)
//                 (b = hip_bob_m, default 0: constant height; b > 0 vaults like an
//                 inverted pendulum and lands with the hip moving down, which
//                 makes the impact remove angular momentum: docs/WALKING.md)
//     swing foot: x_e = -S + 2S (tau - sin(2 pi tau) / (2 pi))   (cycloid: lands without sliding)
//                 y_e = 4 h tau (1 - tau)                          (parabola: lands moving down)
//                 with a double-support fraction f > 0 (the hip's middle f S around each
//                 touchdown is walked with both feet down, walk/double_support.hpp) the
//                 swing foot's curves run on s = (tau - f/2) / (1 - f) instead of tau, and
//                 its height is y_e = 3125/108 h s^2 (1 - s)^3 (leaves the ground at rest,
//                 accelerating up, and lands at rest without acceleration): the single-support phase runs from
//                 tau = f/2 to 1 - f/2, the hip from -(1 - f) S/2 to (1 - f) S/2, symmetric
//                 about the stance foot (f = 0: the gait above, bit for bit)
//     torso:      theta3 = torso angle (default -0.07 rad, a slight backward lean)
//     legs:       the same two-link inverse kinematics as ClockGait.
// q_d(tau), dq_d/dtau and d2q_d/dtau2 are exact (Jet).
//
// Unlike the clock gait, the swing foot reaches the ground with a downward
// velocity, so every step ends in an impact (model/impact.hpp).
#include <string>
#include <vector>

#include "biped/gait/jet.hpp"
#include "biped/model/model.hpp"

namespace biped {

struct PhaseGaitParams {
  double step_length_m = 0.30;  // S
  double hip_height_m = 0.60;   // y_h
  double clearance_m = 0.04;    // h: peak of the swing-foot parabola
  double torso_angle_rad = -0.07;
  double hip_bob_m = 0.0;                // b: hip rises by b at mid-step (y_h + b sin(pi tau))
  double double_support_fraction = 0.0;  // f in [0, 0.5): share of the step's hip travel in double support
  // The hip's horizontal speed at the end of double support (m/s, walk/double_support.hpp);
  // 0: the touchdown's (no speed regulation).
  double double_support_hip_speed_mps = 0.0;
  std::vector<std::string> problems(const std::string& prefix = "") const;
};

// Reference and its derivatives with respect to tau, relative coordinates.
struct PhaseSample {
  double tau = 0.0;
  Vec5 q, dq_dtau, ddq_dtau2;
  Vec5 theta;
};

class PhaseGait {
 public:
  // Checks both legs can reach for tau in [-0.1, 1.1 - f/2]; throws std::invalid_argument.
  PhaseGait(const PhaseGaitParams& p, const ModelParams& model);
  const PhaseGaitParams& params() const { return p_; }
  PhaseSample at(double tau) const;
  Vec2 hip(double tau) const;
  Vec2 swing_foot(double tau) const;

 private:
  // Why the legs cannot follow p's points (its first unreachable phase), "" when they can.
  std::string unreachable(const PhaseGaitParams& p) const;
  PhaseGaitParams p_;
  double l_[5];
};

// The phase of a state and what its derivatives need: tau_dot = grad_q . dq,
// tau_ddot = grad_q . ddq + kappa.
struct PhaseState {
  double tau = 0.0, dtau = 0.0, kappa = 0.0;
  Vec5 grad_q = Vec5::Zero();
};
PhaseState phase_of(const Model& model, double step_length_m, const Vec5& q, const Vec5& dq);

}  // namespace biped
