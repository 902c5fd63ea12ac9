#pragma once
// Both feet unilateral with Coulomb friction: the floating robot's contact modes,
// its dynamics and impacts in each, and the friction LCP solved by enumerating
// them (docs/MODEL.md §8, "Contact with friction").
//
// Extended coordinates q_e = (theta, x_b, y_b): theta the five absolute angles,
// (x_b, y_b) the rear foot (the single-support model's stance foot, the origin of
// theta's kinematics). The front foot is at (x_b, y_b) + p(theta), p the model's
// swing foot. Lagrange's equations of the free robot (the terms in v_b cancel:
// d/dt (M J_com^T v_b) = M J_com^T a_b + d(M v_b^T J_com theta_d)/d theta):
//   De q_e_dd + h_e = [tau_theta; 0] + sum_f A_f^T F_f,
//   De = [[H, M J_com^T], [M J_com, M I2]],   h_e = [B + G; M Jdot_com theta_d + M g e_y],
// with the feet's Jacobians A_rear = [0, I2] and A_front = [J_p, I2]. Each foot is
//   air    no force;
//   stick  at rest on the ground, the force F = (F_x, F_y) two unknowns, its
//          acceleration (velocity, in an impact) zero;
//   slide  on the ground moving along it in direction s = +1 (forward) or -1 (back),
//          F = F_n (-mu s, 1), its normal acceleration (velocity) zero.
// An impact (perfectly plastic) is the same linear system in velocities:
//   De (q_e_d+ - q_e_d-) = sum_f A_f^T P_f,  the constrained feet's velocities zero after.
// A mode is consistent when every force (impulse) pushes, a stuck foot's inside the
// cone (|F_x| <= mu F_y), a sliding foot's motion is not reversed by its friction
// (s v_x >= 0 after an impact; in the continuous problem s v_x > 0, or v_x = 0 and
// s a_x >= 0), and a foot in the air on the ground does not go into it (normal
// velocity >= 0 after an impact; normal acceleration >= 0 for a foot at rest on it).
// A force below 1e-9 N (an impulse below 1e-12 N s) counts as zero in these signs:
// the rounding of a foot that meets the ground at (nearly) zero speed.
//
// The single-support model (rear stick, front air), double support (both stick),
// impact_map (rear air, front stick), double_support_impact (both stick) and
// model/sliding_foot.hpp (rear stick, front slide) are special cases, tested equal.
#include <array>
#include <string>

#include "biped/model/model.hpp"

namespace biped {

// The sign tolerances of the consistency checks (see above).
inline constexpr double kForceZero_N = 1e-9, kImpulseZero_Ns = 1e-12;
// A force the checks accept, brought exactly onto the cone and the half-plane
// F_y >= 0 (a stuck foot's force within kForceZero_N outside them): what the
// contact statistics sample.
Vec2 onto_cone(const Vec2& f, double mu);

enum class FootMode { Air, Stick, SlideForward, SlideBack };
const char* to_string(FootMode m);

using Vec7 = Eigen::Matrix<double, 7, 1>;

// The state of the free robot: absolute angles, their rates, the rear foot's velocity.
struct FloatingState {
  Vec5 theta = Vec5::Zero(), dtheta = Vec5::Zero();
  Vec2 rear_velocity = Vec2::Zero();  // m/s, world axes
};

struct FootResult {
  FootMode mode = FootMode::Air;
  Vec2 force = Vec2::Zero();         // N (continuous) or N s (impact): the ground on the foot
  Vec2 velocity = Vec2::Zero();      // m/s: before (continuous) or after (impact)
  Vec2 acceleration = Vec2::Zero();  // m/s^2 (continuous only)
};

struct ContactSolution {
  bool solvable = false;  // the mode's linear system is regular
  FootResult rear, front;
  Vec7 solution = Vec7::Zero();                // q_e_dd (continuous) or q_e_d+ (impact)
  double ke_before_J = 0.0, ke_after_J = 0.0;  // impact only
  bool consistent = false;
  std::string problem;  // why the mode is not consistent; empty when it is
};

// The continuous dynamics with the feet in the given modes; tau_theta in absolute
// angles. base_force: an external force's share in the rear foot's rows (a force F
// at a point p adds J_p^T F to tau_theta and F here).
ContactSolution contact_dynamics(const Model& m, const FloatingState& x, const Vec5& tau_theta, FootMode rear,
                                 FootMode front, double mu, const Vec2& base_force = Vec2::Zero());
// The plastic impact with the feet in the given modes (the feet constrained after it).
ContactSolution contact_impact(const Model& m, const FloatingState& x, FootMode rear, FootMode front, double mu);

// The friction LCP by enumeration: every mode pair of the feet on the ground (a foot
// not on the ground is in the air; one that may not lift is never given the air
// mode: a landing made at once), in a fixed order (more contact first: stick before
// slide forward, slide back, air, the rear foot's mode varying slowest); the first
// consistent pair, and how many were consistent (the LCP with friction need not have
// a unique solution). None consistent: chosen.consistent = false, problems lists them.
struct LcpFeet {
  bool on_ground[2] = {true, true};  // rear, front
  bool may_lift[2] = {true, true};
  // A mode an event has just found inconsistent (a force or a slide's speed past its
  // bound): not tried for that foot; FootMode::Air is never excluded this way.
  bool exclude[2] = {false, false};
  FootMode excluded[2] = {FootMode::Air, FootMode::Air};
};
struct ContactLcp {
  ContactSolution chosen;
  int consistent_modes = 0;
  std::string problems;  // every tried pair's reason, when none holds
};
ContactLcp contact_impact_lcp(const Model& m, const FloatingState& x, double mu, const LcpFeet& feet);
// rest_tol_mps: a foot slower than this along the ground may stick (the resolution
// of the event that found a slide's stop).
ContactLcp contact_dynamics_lcp(const Model& m, const FloatingState& x, const Vec5& tau_theta, double mu,
                                const LcpFeet& feet, double rest_tol_mps = 1e-8, const Vec2& base_force = Vec2::Zero());

}  // namespace biped
