#pragma once
// The double-support phase of a walking step (docs/WALKING.md, "Double support"):
// its reference and how the controllers' command is turned into torques when
// both feet are down. The dynamics are model/double_support.hpp's; the walker
// (walk/walk.hpp) runs the phase in its loop between the touchdown and the
// rear foot's lift-off.
#include <string>

#include "biped/control/controller.hpp"
#include "biped/gait/phase_gait.hpp"
#include "biped/model/relative.hpp"

namespace biped {

// The reference from the touchdown (t = 0) to the scheduled lift-off (t = T),
// on the controller's (nominal) kinematics, the rear foot at the origin and the
// front foot where the nominal model puts it at the touchdown:
//   hip x:  constant acceleration from (x0, v0) to (x1, v1), x1 = x_front + (f/2 - 1/2) S
//           (the hip at the phase tau = f/2 of the next step, where its single support
//           starts, gait/phase_gait.hpp), v1 = gait.double_support_hip_speed_mps (0:
//           v1 = v0, the straight line x0 + v0 t), T = 2 (x1 - x0) / (v0 + v1) with
//           v0 floored at 0.1 m/s. The robot is fully actuated here, so this is where
//           the walk's speed is set: with a landing at rest (no impact loss) nothing
//           else takes out the energy each step gains. The total horizontal force is
//           M a = M (v1^2 - v0^2) / (2 (x1 - x0)), what friction must carry;
//   hip y and torso: quintic from the touchdown's value and rate (acceleration 0)
//           to the gait's hip height and torso angle at rest (rate and acceleration 0);
//   legs:   the closed chain's inverse kinematics (gait/closed_chain.hpp).
// At t = 0 it is the post-touchdown state itself (posture and rates of the
// closed chain), so the controller starts with no error.
class DoubleSupportReference {
 public:
  // From the post-touchdown state q, dq (relative angles, the rear foot the
  // stance foot). False (with the reason) when the touchdown's posture or the
  // path is out of the legs' reach.
  bool start(const Model& nominal, const PhaseGaitParams& gait, const Vec5& q, const Vec5& dq, std::string& why);
  double duration_s() const { return T_; }
  // The reference at t in [0, T] (clamped), as a clock reference (time derivatives).
  void at(double t, GaitSample& out) const;

 private:
  ModelParams model_;
  Vec2 front_ = Vec2::Zero();
  double T_ = 0.0;
  double x0_ = 0.0, vx_ = 0.0, x1_ = 0.0, vx1_ = 0.0;
  double y_[3] = {0, 0, 0}, th_[3] = {0, 0, 0};  // start value, start rate, end value
};

// The torque that realises a single-support controller's command with both feet
// down (the nominal model, relative angles, the rear foot the origin):
//  1. the accelerations: the closed chain's q_dd nearest to the command U in the
//     actuated joints, min |q_dd,1..4 - U_1..4|^2 subject to J_q q_dd = -Jdot_q dq
//     (J_q the front foot's Jacobian in q; q_dd,0 is free: the ankle is not
//     actuated), a 7x7 KKT system;
//  2. the front foot's force lambda: the ankle row of H_q q_dd + B_q + G_q =
//     tau_q + J_q^T lambda with tau_q,0 = 0 is the moment balance about the rear
//     foot, J_q[:,0] . lambda = (H_q q_dd + B_q + G_q)_0, which with the feet level
//     fixes lambda_y: the motion decides how the weight is shared. The one free
//     direction (four torques, three accelerations) is the internal force along
//     the ground between the feet; it is chosen so that both feet have the same
//     friction ratio, lambda_x F_y = lambda_y F_x with F = M (a_com + g e_y) the
//     total, which is the split with the smallest largest ratio |F_x| / F_y;
//  3. tau_q = H_q q_dd + B_q + G_q - J_q^T lambda (tau_q,0 = 0 exactly).
struct DoubleSupportTorque {
  Vec5 ddq = Vec5::Zero();                                     // the realised accelerations (nominal model)
  Vec5 tau_q = Vec5::Zero();                                   // [0, u]
  Vec2 front_force = Vec2::Zero(), rear_force = Vec2::Zero();  // what the nominal model expects (N)
};
DoubleSupportTorque double_support_torque(const Model& nominal, const Vec5& q, const Vec5& dq,
                                          const RelativeDynamics& dyn, const Vec5& U);

}  // namespace biped
