#pragma once
// A foot that touches the ground while sliding, the other foot pinned
// (docs/MODEL.md §8, "Sliding contact"). The single-support model on the pinned
// foot (its origin), the other foot (the model's swing foot, Jacobian J = [J_x; J_y])
// held on the ground, y = 0, and sliding along it with Coulomb friction: the ground's
// force on it is F = F_n (-mu s, 1), s = +1 or -1 the direction it slides in (x).
//
// Continuous (sliding_foot_dynamics): with w = (J_y - mu s J_x)^T,
//   H theta_dd + B + G = tau + w F_n,   J_y theta_dd + (Jdot theta_d)_y = 0,
// so theta_dd = a0 + F_n H^-1 w with a0 = H^-1 (tau - B - G) and
//   F_n = -((Jdot theta_d)_y + J_y a0) / (J_y H^-1 w).
// The contact holds while F_n >= 0; J_y H^-1 w <= 0 is Painleve's case (no
// consistent force), reported as not solvable.
//
// Impulsive (sliding_landing): the foot lands (J_y theta_d- < 0) and the stick
// impact would need an impulse outside the cone: the plastic impact with the
// impulse on the cone's edge, P = P_n (-mu s, 1), s the sign of the landing foot's
// tangential velocity before the impact,
//   theta_d+ = theta_d- + P_n H^-1 w,   J_y theta_d+ = 0
//   => P_n = -J_y theta_d- / (J_y H^-1 w).
// Consistent when P_n >= 0 and the foot still slides the same way or has stopped
// (s J_x theta_d+ >= 0: friction cannot reverse it). The pinned foot's force or
// impulse follows from the whole robot's linear momentum, M (a_com + g e_y) - F
// (impulse: M (v_com+ - v_com-) - P), and must push inside its cone for the
// pinned model to hold.
//
// The walker uses the general form, model/contact_lcp.hpp (both feet, every mode);
// these are its independent twin for one foot pinned and the other sliding, derived
// in the pinned foot's coordinates, and the tests hold the two equal.
#include <string>

#include "biped/model/model.hpp"

namespace biped {

struct SlidingFootDynamics {
  bool solvable = false;              // J_y H^-1 w > 0 (otherwise Painleve's case: not computed)
  Vec5 ddtheta = Vec5::Zero();        // rad/s^2, absolute angles, the pinned foot the origin
  double normal_force_N = 0.0;        // F_n on the sliding foot
  Vec2 sliding_force = Vec2::Zero();  // F_n (-mu s, 1)
  Vec2 pinned_force = Vec2::Zero();   // the ground on the pinned foot
};
SlidingFootDynamics sliding_foot_dynamics(const Model& m, const Vec5& theta, const Vec5& dtheta, const Vec5& tau_theta,
                                          double mu, int s);

struct SlidingLanding {
  int s = 0;                              // the direction the foot slides in (+1 forward, -1 back)
  bool solvable = false;                  // s != 0 and J_y H^-1 w > 0 (else Painleve's case: not computed)
  Vec5 dtheta_plus = Vec5::Zero();        // rad/s, the pinned foot the origin
  Vec2 landing_impulse = Vec2::Zero();    // N s, P_n (-mu s, 1)
  Vec2 pinned_impulse = Vec2::Zero();     // N s, the ground on the pinned foot
  double tangential_velocity_plus = 0.0;  // m/s, the landing foot's x velocity after the impact
  double ke_before_J = 0.0, ke_after_J = 0.0;
  bool normal_ok = false;     // P_n >= 0 (and J_y H^-1 w > 0)
  bool direction_ok = false;  // s J_x theta_d+ >= 0
  bool pinned_ok = false;     // the pinned foot's impulse pushes, inside the cone
  bool valid() const { return normal_ok && direction_ok && pinned_ok; }
  std::string problem() const;  // empty when valid
};
// theta, dtheta_minus: the landing state, the pinned foot the origin and at rest,
// the other (swing) foot on the ground moving down.
SlidingLanding sliding_landing(const Model& m, const Vec5& theta, const Vec5& dtheta_minus, double mu);

}  // namespace biped
